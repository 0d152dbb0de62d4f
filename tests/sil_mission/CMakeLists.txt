# The mission suite. test_mission_window: the firmware Mission alone, fast, every preset.
# test_missions, SIL integration (host only): whole missions through the runner. Label `mission`;
# the 16-run scenario group is also `slow` (the host-asan preset runs only the smoke mission).
rdv_add_cpputest(test_mission_window SOURCES test_mission_window.cpp LIBS rdv_fw_mission LABELS mission)
if(RDV_BUILD_SIL)
  rdv_add_cpputest(test_missions SOURCES test_missions.cpp LIBS rdv_sil_run rdv_test_alloc_counter LABELS sil mission)
  target_compile_definitions(test_missions PRIVATE RDV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    RDV_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/tmp")
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tmp)
  # The scenario's load-time check against its world (sil/run/scenario_check.hpp): loading only,
  # fast; MinimalScenarioFlies flies the one minimal mission (about 2 s).
  rdv_add_cpputest(test_scenario_check SOURCES test_scenario_check.cpp LIBS rdv_sil_run LABELS sil mission)
  target_compile_definitions(test_scenario_check PRIVATE RDV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # rdv-sim's exit codes (README.md, "Exit codes") and `rdv-sim check`, through the CLI.
  add_test(NAME sil_mission.cli_exit_codes
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_exit_codes.sh $<TARGET_FILE:rdv-sim> ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/tmp/cli)
  set_tests_properties(sil_mission.cli_exit_codes PROPERTIES LABELS "sil;mission" TIMEOUT 120)
  # The task-time model: reproducible, and the scheduler's rules act (three scenario 4 runs, ~3 s).
  add_test(NAME sil_mission.cpu_model
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cpu_model.sh $<TARGET_FILE:rdv-sim> ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/cpu_model)
  set_tests_properties(sil_mission.cpu_model PROPERTIES LABELS "sil;mission" TIMEOUT 300)
  # The leader's script (sil/run/leader_script.hpp) in short open-water missions.
  rdv_add_cpputest(test_leader_script SOURCES test_leader_script.cpp LIBS rdv_sil_run LABELS sil mission)
  target_compile_definitions(test_leader_script PRIVATE RDV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    RDV_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/tmp")
  # The verdict from truth (sil/run/truth_monitor.hpp) in short open-water missions.
  rdv_add_cpputest(test_truth_verdict SOURCES test_truth_verdict.cpp LIBS rdv_sil_run LABELS sil mission)
  target_compile_definitions(test_truth_verdict PRIVATE RDV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  foreach(_g MissionScenarios MissionDeterminism MissionFaults MissionEvadeHold MissionNoHeap)
    set_tests_properties(test_missions.${_g} PROPERTIES LABELS "sil;mission;slow")
  endforeach()
endif()
