# ==== geo (owner: geo engineer) =================================================================
# Map exports: local NED -> UTM (map metadata) -> WGS84 through PROJ, and the GeoJSON writer of
# the mission's paths and obstacles (docs/geojson.md). Paths are relative to sil/.
find_package(PROJ CONFIG QUIET)
if(NOT TARGET PROJ::proj)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(RDV_PROJ REQUIRED IMPORTED_TARGET proj)
  add_library(PROJ::proj ALIAS PkgConfig::RDV_PROJ)
endif()
find_package(nlohmann_json CONFIG QUIET)

add_library(rdv_sil_geo STATIC
  geo/georef.cpp
  geo/geojson.cpp)
target_include_directories(rdv_sil_geo PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rdv_sil_geo PUBLIC rdv_hal PRIVATE PROJ::proj)
if(TARGET nlohmann_json::nlohmann_json)
  target_link_libraries(rdv_sil_geo PUBLIC nlohmann_json::nlohmann_json)
endif()
target_compile_options(rdv_sil_geo PRIVATE -Wall -Wextra)

# rdv-geojson-demo --map sil/data/maps/no_oygarden_skerries.pgm --out docs/img/example.geojson
add_executable(rdv-geojson-demo geo/geojson_demo_main.cpp)
target_link_libraries(rdv-geojson-demo PRIVATE rdv_sil_geo rdv_sil_maps CLI11::CLI11)
target_compile_options(rdv-geojson-demo PRIVATE -Wall -Wextra)
# ==== end geo ===================================================================================
