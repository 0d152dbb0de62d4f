# Map exports of sil/geo: UTM -> WGS84 against published values, round trips, GeoJSON documents.
# Host only (sil/ is not built for cross targets).
if(RDV_BUILD_SIL)
  rdv_add_cpputest(test_sil_geo SOURCES test_sil_geo.cpp LIBS rdv_sil_geo rdv_sil_maps LABELS sil geo)
  target_compile_definitions(test_sil_geo PRIVATE RDV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             RDV_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}")
endif()

# Where GDAL's ogrinfo is installed (Debian gdal-bin, from scripts/packages.d/maps.list): the
# example export opens with GDAL's GeoJSON driver, the reader QGIS uses, as one layer of 9
# features whose geometries are all valid (SpatiaLite's ST_IsValid).
find_program(RDV_OGRINFO ogrinfo)
if(RDV_BUILD_SIL AND RDV_OGRINFO)
  set(_ex ${CMAKE_CURRENT_BINARY_DIR}/gdal_example.geojson)
  add_test(NAME test_sil_geo_gdal.ReadsExampleExport
    COMMAND sh -c "$<TARGET_FILE:rdv-geojson-demo> --map ${PROJECT_SOURCE_DIR}/sil/data/maps/no_oygarden_skerries.pgm --name ex --out ${_ex} && ${RDV_OGRINFO} -ro -al -so ${_ex} && ${RDV_OGRINFO} -ro -q -dialect sqlite -sql 'select kind, ST_IsValid(geometry) as valid from ex' ${_ex}")
  set_tests_properties(test_sil_geo_gdal.ReadsExampleExport PROPERTIES LABELS "sil;geo"
    PASS_REGULAR_EXPRESSION "Feature Count: 9"
    FAIL_REGULAR_EXPRESSION "valid \\(Integer\\) = 0;ERROR")
endif()
