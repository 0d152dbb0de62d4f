# SIL map tools of sil/maps: the loader (PGM + metadata) on the shipped and malformed masks, the
# loaded map through the firmware's CoastMap, k-means segmentation, and rdv-maptool end to end.
# Host only (sil/ is not built for cross targets). The coast map itself: tests/world_map.
if(RDV_BUILD_SIL)
  rdv_add_cpputest(test_sil_maps SOURCES test_sil_maps.cpp LIBS rdv_sil_maps LABELS sil map)
  target_compile_definitions(test_sil_maps PRIVATE RDV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    RDV_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/tmp")

  # End to end through the CLI: k-means (k = 3) on the Blue Marble crop must agree with the
  # GSHHG mask of the same grid on >= 95 % of pixels (`compare --min-agreement` exits 3 if not).
  set(_km_out ${CMAKE_CURRENT_BINARY_DIR}/bluemarble_kmeans_k3.pgm)
  add_test(NAME sil_maps.maptool_kmeans_agreement
    COMMAND ${CMAKE_COMMAND} -E env
      sh -c "$<TARGET_FILE:rdv-maptool> kmeans --image ${PROJECT_SOURCE_DIR}/sil/data/images/bluemarble_south_australia.png --k 3 --seed 1 --out ${_km_out} && $<TARGET_FILE:rdv-maptool> compare --a ${_km_out} --b ${PROJECT_SOURCE_DIR}/sil/data/images/bluemarble_south_australia_gshhg_water.pgm --min-agreement 0.95")
  set_tests_properties(sil_maps.maptool_kmeans_agreement PROPERTIES LABELS "sil;map")
endif()
