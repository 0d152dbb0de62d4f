# tests/sil_mapimport: site maps (issue 17, docs/maps.md). rdv-maptool import through GDAL on the
# shipped GSHHG extract and on made-up polygons and rasters, and rdv-maptool scenario. Host only.
if(RDV_BUILD_SIL)
  find_package(GDAL CONFIG QUIET)  # the test writes its own GeoTIFFs and Shapefile with GDAL
  if(NOT TARGET GDAL::GDAL)
    find_package(GDAL REQUIRED)
  endif()
  set(_tmp ${CMAKE_CURRENT_BINARY_DIR}/tmp)
  rdv_add_cpputest(test_map_import SOURCES test_map_import.cpp LIBS rdv_sil_mapimport GDAL::GDAL
                   LABELS sil map mapimport)
  target_compile_definitions(test_map_import PRIVATE RDV_SOURCE_DIR="${PROJECT_SOURCE_DIR}" RDV_TEST_TMP_DIR="${_tmp}")
  rdv_add_cpputest(test_site_scenario SOURCES test_site_scenario.cpp LIBS rdv_sil_mapimport rdv_sil_run
                   LABELS sil map mapimport)
  target_compile_definitions(test_site_scenario PRIVATE RDV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  set(_data ${PROJECT_SOURCE_DIR}/sil/data)
  set(_maptool $<TARGET_FILE:rdv-maptool>)
  # End to end through the CLI: the shipped GSHHG extract imported at the Reevesby window must
  # agree with the shipped mask of that window on >= 99 % of cells (`compare` exits 1 if not).
  set(_reev ${_tmp}/cli_reevesby.pgm)
  add_test(NAME sil_mapimport.cli_import_agrees_with_shipped_mask
    COMMAND sh -c "mkdir -p ${_tmp} && ${_maptool} import --input ${_data}/coast/sa_sjb_reevesby_gshhg_f.gpkg --centre 136.272,-34.535 --size-m 3500 --cell-m 10 --out ${_reev} && ${_maptool} compare --a ${_reev} --b ${_data}/maps/sa_sjb_reevesby.pgm --min-agreement 0.99")
  set_tests_properties(sil_mapimport.cli_import_agrees_with_shipped_mask PROPERTIES LABELS "sil;map;mapimport")

  # A bad window is an input error: exit 2 (README.md, "Exit codes") and a message naming the problem.
  add_test(NAME sil_mapimport.cli_refuses_window_above_capacity
    COMMAND sh -c "mkdir -p ${_tmp}; ${_maptool} import --input ${_data}/coast/sa_sjb_reevesby_gshhg_f.gpkg --centre 136.272,-34.535 --size-m 4000 --cell-m 10 --out ${_tmp}/too_big.pgm 2> ${_tmp}/too_big.err; rc=$?; cat ${_tmp}/too_big.err; echo exit code $rc; test $rc -eq 2 && grep -q 'rdv-maptool import: window: 400 x 400 = 160000 cells of 10 m is larger than the map capacity' ${_tmp}/too_big.err")
  set_tests_properties(sil_mapimport.cli_refuses_window_above_capacity PROPERTIES LABELS "sil;map;mapimport")

  # A site scenario, written from lon/lat positions on the imported map, loads with the strict
  # reader and flies: `rdv-sim run` exits 0. Tr = 900 s and no obstacles keep the mission short
  # (about 1 s of CPU); the file is flown as written. The map is imported again here so that the
  # test stands alone.
  set(_site ${_tmp}/cli_site.json)
  add_test(NAME sil_mapimport.cli_site_scenario_flies
    COMMAND sh -c "mkdir -p ${_tmp} && ${_maptool} import --input ${_data}/coast/sa_sjb_reevesby_gshhg_f.gpkg --centre 136.272,-34.535 --size-m 3500 --out ${_tmp}/site_map.pgm && ${_maptool} scenario --map ${_tmp}/site_map.pgm --start 136.2600,-34.5400 --point 136.2660,-34.5260 --tr-s 900 --no-obstacles --link-key 00112233445566778899aabbccddeeff --out ${_site} && $<TARGET_FILE:rdv-sim> run --scenario ${_site} --quiet --out ${_tmp}/cli_site_run")
  set_tests_properties(sil_mapimport.cli_site_scenario_flies PROPERTIES LABELS "sil;map;mapimport")

  # --tr-route-factor: Tr is the factor times the planner's route search's earliest arrival (still
  # water; scripts/tight-window.sh): the printed route time, and the scenario's Tr = ceil(factor x it).
  add_test(NAME sil_mapimport.cli_site_scenario_tr_from_route
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tr_from_route.sh ${_maptool} ${_data} ${_tmp})
  set_tests_properties(sil_mapimport.cli_site_scenario_tr_from_route PROPERTIES LABELS "sil;map;mapimport")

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
