# ==== bench (owner: benchmark engineer) =========================================================
# Planner benchmarks (programs, not tests; figures in docs/performance-planner.md): the seeded
# planning instances on the default map, cost evaluations per second, full plans per algorithm
# with cold/warm re-plans, the route front-end on the shipped maps (docs/planner.md), and the
# side-by-side against pagmo2 (optional, never in firmware).
# Paths are relative to sil/.
add_library(rdv_sil_bench STATIC bench/instances.cpp bench/cost_reference.cpp)
target_include_directories(rdv_sil_bench PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rdv_sil_bench PUBLIC rdv_fw_plan_cost rdv_sil_maps rdv_sil_ocean_currents
                                           rdv_sil_ocean_obstacles)
target_compile_options(rdv_sil_bench PRIVATE -Wall -Wextra)

add_executable(bench_cost bench/bench_cost.cpp)
target_link_libraries(bench_cost PRIVATE rdv_sil_bench)
target_compile_options(bench_cost PRIVATE -Wall -Wextra)

add_executable(bench_plan bench/bench_plan.cpp)
target_link_libraries(bench_plan PRIVATE rdv_sil_bench)
target_compile_options(bench_plan PRIVATE -Wall -Wextra)

# The route front-end (firmware/plan/route) on the shipped maps; figures in docs/planner.md.
add_executable(bench_route bench/bench_route.cpp)
target_link_libraries(bench_route PRIVATE rdv_sil_bench rdv_fw_plan_route)
target_compile_options(bench_route PRIVATE -Wall -Wextra)

# The whole app in the SIL with a CPU-timed clock: each task's CPU time per run (docs/app.md budgets).
add_executable(bench_app bench/bench_app.cpp)
target_link_libraries(bench_app PRIVATE rdv_sil_run)
target_compile_options(bench_app PRIVATE -Wall -Wextra)

# The fixed problem of the cross-target plan check (firmware/port/plan_check, docs/vehicle.md):
# writes problem_data.cpp from instance 0; its output is committed.
add_executable(make_plan_check_data bench/make_plan_check_data.cpp)
target_link_libraries(make_plan_check_data PRIVATE rdv_sil_bench)
target_compile_options(make_plan_check_data PRIVATE -Wall -Wextra)

# pagmo2 (Debian libpagmo-dev, scripts/packages.d/bench.list): benchmark-only, optional.
find_package(pagmo CONFIG QUIET)
if(TARGET Pagmo::pagmo)
  add_executable(bench_pagmo bench/bench_pagmo.cpp)
  target_link_libraries(bench_pagmo PRIVATE rdv_sil_bench Pagmo::pagmo)
  target_compile_options(bench_pagmo PRIVATE -Wall -Wextra)
else()
  message(STATUS "bench: pagmo2 not found (apt-get install libpagmo-dev): bench_pagmo not built")
endif()
# ==== end bench =================================================================================
