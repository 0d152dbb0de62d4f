# sil/run: scenarios (strict JSON, checked against their world: scenario_check.cpp) and one
# mission run: the world built from a scenario, the leader's script, the truth monitor, the run's log and recorder, and the lockstep loop that
# drives them (runner.cpp); wired into rdv-sim as `run`.
find_package(nlohmann_json CONFIG REQUIRED)
add_library(rdv_sil_run STATIC run/json_fields.cpp run/scenario.cpp run/scenario_check.cpp run/run_log.cpp run/fp_traps.cpp run/world.cpp
  run/leader_script.cpp run/truth_monitor.cpp run/run_recorder.cpp run/runner.cpp run/cpu_model.cpp
  run/vehicle_link.cpp run/current_grader.cpp)
target_include_directories(rdv_sil_run PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rdv_sil_run PUBLIC rdv_sil_sim rdv_sil_maps rdv_sil_ocean_currents rdv_sil_ocean_obstacles rdv_sil_geo
  rdv_sil_plot rdv_firmware nlohmann_json::nlohmann_json rdv_sil_report_logs  # report logs: sil/report
  PRIVATE rdv_sil_common)
target_compile_options(rdv_sil_run PRIVATE -Wall -Wextra)
# Floating-point traps in the firmware's code (sil/run/fp_traps.hpp): on by default in Debug
# builds (host-asan), off otherwise; `rdv-sim run --fp-traps/--no-fp-traps` overrides.
set_property(SOURCE run/fp_traps.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  "RDV_SIL_FP_TRAPS_DEFAULT=$<IF:$<CONFIG:Debug>,1,0>")
target_sources(rdv-sim PRIVATE run/run_main.cpp)
target_link_libraries(rdv-sim PRIVATE rdv_sil_run)
