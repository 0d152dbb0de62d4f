# tests/sil_mapimport: site maps (issue 17, docs/maps.md). rdv-maptool import through GDAL on the
# shipped GSHHG extract and on made-up polygons and rasters. Host only.
if(RDV_BUILD_SIL)
  find_package(GDAL CONFIG QUIET)  # the test writes its own GeoTIFFs and Shapefile with GDAL
  if(NOT TARGET GDAL::GDAL)
    find_package(GDAL REQUIRED)
  endif()
  set(_tmp ${CMAKE_CURRENT_BINARY_DIR}/tmp)
  rdv_add_cpputest(test_map_import SOURCES test_map_import.cpp LIBS rdv_sil_mapimport GDAL::GDAL
                   LABELS sil map mapimport)
  target_compile_definitions(test_map_import PRIVATE RDV_SOURCE_DIR="${PROJECT_SOURCE_DIR}" RDV_TEST_TMP_DIR="${_tmp}")

  set(_data ${PROJECT_SOURCE_DIR}/sil/data)
  set(_maptool $<TARGET_FILE:rdv-maptool>)
  # End to end through the CLI: the shipped GSHHG extract imported at the Reevesby window must
  # agree with the shipped mask of that window on >= 99 % of cells (`compare` exits 3 if not).
  set(_reev ${_tmp}/cli_reevesby.pgm)
  add_test(NAME sil_mapimport.cli_import_agrees_with_shipped_mask
    COMMAND sh -c "mkdir -p ${_tmp} && ${_maptool} import --input ${_data}/coast/sa_sjb_reevesby_gshhg_f.gpkg --centre 136.272,-34.535 --size-m 3500 --cell-m 10 --out ${_reev} && ${_maptool} compare --a ${_reev} --b ${_data}/maps/sa_sjb_reevesby.pgm --min-agreement 0.99")
  set_tests_properties(sil_mapimport.cli_import_agrees_with_shipped_mask PROPERTIES LABELS "sil;map;mapimport")

  # A bad window gets a nonzero exit and a message naming the problem.
  add_test(NAME sil_mapimport.cli_refuses_window_above_capacity
    COMMAND sh -c "mkdir -p ${_tmp}; if ${_maptool} import --input ${_data}/coast/sa_sjb_reevesby_gshhg_f.gpkg --centre 136.272,-34.535 --size-m 4000 --cell-m 10 --out ${_tmp}/too_big.pgm 2> ${_tmp}/too_big.err; then exit 1; fi; cat ${_tmp}/too_big.err; grep -q 'rdv-maptool import: window: 400 x 400 = 160000 cells of 10 m is larger than the map capacity' ${_tmp}/too_big.err")
  set_tests_properties(sil_mapimport.cli_refuses_window_above_capacity PROPERTIES LABELS "sil;map;mapimport")

  # The shipped extract is what scripts/gshhg_extract.sh makes, byte for byte (only where GMT,
  # the full-resolution GSHHG and ogr2ogr are installed: the other tests never need GMT).
  find_program(RDV_GMT gmt)
  find_program(RDV_OGR2OGR ogr2ogr)
  find_file(RDV_GSHHG_FULL binned_GSHHS_f.nc PATHS /usr/share/gmt-gshhg NO_DEFAULT_PATH)
  if(RDV_GMT AND RDV_OGR2OGR AND RDV_GSHHG_FULL)
    add_test(NAME sil_mapimport.gshhg_extract_reproducible
      COMMAND sh -c "mkdir -p ${_tmp} && ${PROJECT_SOURCE_DIR}/scripts/gshhg_extract.sh ${_tmp}/extract_again.gpkg 136.18/136.36/-34.63/-34.47 && cmp ${_tmp}/extract_again.gpkg ${_data}/coast/sa_sjb_reevesby_gshhg_f.gpkg")
    set_tests_properties(sil_mapimport.gshhg_extract_reproducible PROPERTIES LABELS "sil;map;mapimport")
  endif()
endif()
