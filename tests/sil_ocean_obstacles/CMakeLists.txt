# Obstacle truth generators of sil/ocean (host only).
if(RDV_BUILD_SIL)
  rdv_add_cpputest(test_obstacles_truth SOURCES test_obstacles_truth.cpp LIBS rdv_sil_ocean_obstacles
    LABELS sil ocean obstacles)
endif()
