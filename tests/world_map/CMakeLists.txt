# tests/world_map: the coast map (firmware/world/coast_map) and, on the host, its SIL tools
# (map loader, k-means segmentation).
rdv_add_cpputest(test_coast_map
  SOURCES test_coast_map.cpp
  LIBS rdv_fw_world_map rdv_test_alloc_counter
  LABELS world map)

if(RDV_BUILD_SIL)
  rdv_add_cpputest(test_map_loader SOURCES test_map_loader.cpp LIBS rdv_sil_maps LABELS world map sil)
  target_compile_definitions(test_map_loader PRIVATE RDV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    RDV_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/tmp")

  # End to end through the CLI: k-means (k = 3) on the Blue Marble crop must agree with the
  # GSHHG mask of the same grid on >= 95 % of pixels (`compare --min-agreement` exits 3 if not).
  set(_km_out ${CMAKE_CURRENT_BINARY_DIR}/bluemarble_kmeans_k3.pgm)
  add_test(NAME world_map.maptool_kmeans_agreement
    COMMAND ${CMAKE_COMMAND} -E env
      sh -c "$<TARGET_FILE:rdv-maptool> kmeans --image ${PROJECT_SOURCE_DIR}/sil/data/images/bluemarble_south_australia.png --k 3 --seed 1 --out ${_km_out} && $<TARGET_FILE:rdv-maptool> compare --a ${_km_out} --b ${PROJECT_SOURCE_DIR}/sil/data/images/bluemarble_south_australia_gshhg_water.pgm --min-agreement 0.95")
  set_tests_properties(world_map.maptool_kmeans_agreement PROPERTIES LABELS "world;map;sil")
endif()
