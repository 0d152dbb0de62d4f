# ==== maps (owner: map engineer) ================================================================
# Coast masks: loader (PGM + metadata), k-means segmentation of colour images (paper Eq. 15),
# pictures, the rdv-maptool CLI and the map benchmark. Paths are relative to sil/.
find_package(PNG REQUIRED)
add_library(rdv_sil_maps STATIC
  maps/map_loader.cpp
  maps/png_io.cpp
  maps/kmeans.cpp
  maps/map_render.cpp)
target_include_directories(rdv_sil_maps PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rdv_sil_maps PUBLIC rdv_hal rdv_fw_core rdv_fw_world_map PNG::PNG PRIVATE rdv_sil_common rdv_sil_plot)
target_compile_definitions(rdv_sil_maps PRIVATE RDV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(rdv_sil_maps PRIVATE -Wall -Wextra)

# Importing a site's coastline (docs/maps.md): GDAL/OGR (Debian libgdal-dev, scripts/packages.d/
# maps.list) reads vector coastlines and raster land masks; host-only, the firmware never sees it.
# The site scenario writer converts lon/lat through sil/geo (PROJ).
find_package(GDAL CONFIG QUIET)
if(NOT TARGET GDAL::GDAL)
  find_package(GDAL REQUIRED)  # CMake's FindGDAL module
endif()
add_library(rdv_sil_mapimport STATIC
  maps/map_import.cpp
  maps/site_scenario.cpp)
target_include_directories(rdv_sil_mapimport PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rdv_sil_mapimport PUBLIC rdv_sil_maps rdv_sil_geo PRIVATE GDAL::GDAL)
target_compile_options(rdv_sil_mapimport PRIVATE -Wall -Wextra)

# rdv-maptool kmeans|render|compare|info|import|scenario (sil/maps/maptool_main.cpp,
# docs/ocean-map.md, docs/maps.md).
add_executable(rdv-maptool maps/maptool_main.cpp)
target_link_libraries(rdv-maptool PRIVATE rdv_sil_mapimport rdv_sil_maps rdv_fw_plan_cost CLI11::CLI11)
target_compile_options(rdv-maptool PRIVATE -Wall -Wextra)

# Benchmark (not a test): distance-field init time and clearance_m cost on the default map.
add_executable(bench_world_map maps/bench_world_map.cpp)
target_link_libraries(bench_world_map PRIVATE rdv_sil_maps)
target_compile_options(bench_world_map PRIVATE -Wall -Wextra)
# ==== end maps ==================================================================================
