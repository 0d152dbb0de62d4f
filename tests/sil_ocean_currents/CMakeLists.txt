# The SIL truth current field and forecast grid (host only: needs sil/).
if(RDV_BUILD_SIL)
  rdv_add_cpputest(test_sil_ocean_currents SOURCES test_sil_ocean_currents.cpp
    LIBS rdv_sil_ocean_currents rdv_fw_world_current LABELS sil current)
  target_compile_definitions(test_sil_ocean_currents PRIVATE RDV_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}")
endif()
