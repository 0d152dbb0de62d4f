# ==== currents (owner: currents engineer) =======================================================
# Truth current field (Lamb vortices, paper Eq. 19-22), the gridded forecast made from it or read
# from a file, the picture tool and the current benchmark. Paths are relative to sil/.
add_library(rdv_sil_ocean_currents STATIC
  ocean/currents_truth.cpp
  ocean/currents_grid.cpp
  ocean/currents_forecast.cpp)
target_include_directories(rdv_sil_ocean_currents PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rdv_sil_ocean_currents PUBLIC rdv_hal rdv_fw_core rdv_fw_world_current)
target_compile_options(rdv_sil_ocean_currents PRIVATE -Wall -Wextra)

# rdv-oceanplot currents|forecast ...: pictures of the field for docs/, forecast files.
add_executable(rdv-oceanplot ocean/currents_plot_main.cpp)
target_link_libraries(rdv-oceanplot PRIVATE rdv_sil_ocean_currents rdv_fw_world_current rdv_sil_plot CLI11::CLI11)
target_compile_options(rdv-oceanplot PRIVATE -Wall -Wextra)

# Benchmark (not a test): cost of one CurrentField::sample, one HADCP profile, one truth sample.
add_executable(bench_world_current ocean/currents_bench.cpp)
target_link_libraries(bench_world_current PRIVATE rdv_sil_ocean_currents rdv_fw_world_current)
target_compile_options(bench_world_current PRIVATE -Wall -Wextra)
# ==== end currents ==============================================================================

# ==== obstacles (owner: obstacles engineer) =====================================================
# Truth obstacles (paper Eq. 16-18: quasi-static, moving, dynamic) and the picture tool that also
# runs the firmware tracker on simulated noisy sonar contacts. Paths are relative to sil/.
add_library(rdv_sil_ocean_obstacles STATIC ocean/obstacles_truth.cpp)
target_include_directories(rdv_sil_ocean_obstacles PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rdv_sil_ocean_obstacles PUBLIC rdv_hal rdv_fw_core)
target_compile_options(rdv_sil_ocean_obstacles PRIVATE -Wall -Wextra)

# rdv-obstacleplot --seed 1 --out docs/img/obstacles.svg
add_executable(rdv-obstacleplot ocean/obstacles_plot_main.cpp)
target_link_libraries(rdv-obstacleplot PRIVATE rdv_sil_ocean_obstacles rdv_fw_world_obstacles rdv_sil_plot CLI11::CLI11)
target_compile_options(rdv-obstacleplot PRIVATE -Wall -Wextra)
# ==== end obstacles =============================================================================
