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

# rdv-maptool kmeans|render|compare|info (see sil/maps/maptool_main.cpp and docs/ocean-map.md).
add_executable(rdv-maptool maps/maptool_main.cpp)
target_link_libraries(rdv-maptool PRIVATE rdv_sil_maps CLI11::CLI11)
target_compile_options(rdv-maptool PRIVATE -Wall -Wextra)

# Benchmark (not a test): distance-field init time and clearance_m cost on the default map.
add_executable(bench_world_map maps/bench_world_map.cpp)
target_link_libraries(bench_world_map PRIVATE rdv_sil_maps)
target_compile_options(bench_world_map PRIVATE -Wall -Wextra)
# ==== end maps ==================================================================================
