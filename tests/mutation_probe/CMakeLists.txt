# The mutation probe's own check (scripts/mutation-probe.sh, issue 18): the probe run on the tiny
# project in fixture/ (a scratch copy, configure, build and ctest in this build directory, a few
# seconds), and the check that tests/mutations.txt still matches the code. Host presets only: the
# probe drives the host's cmake, ninja and ctest. The probe itself (minutes) is not a test.
if(NOT CMAKE_CROSSCOMPILING)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)  # scripts/packages.d/probe.list
  add_test(NAME mutation_probe.self_check
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/self_check.sh ${PROJECT_SOURCE_DIR}/scripts/mutation-probe.sh
            ${CMAKE_CURRENT_SOURCE_DIR}/fixture ${CMAKE_CURRENT_BINARY_DIR}/work)
  set_tests_properties(mutation_probe.self_check PROPERTIES LABELS scripts TIMEOUT 120)
  # tests/mutations.txt stays true to the code: every text found exactly once (no build, < 1 s).
  # A change to a mutated line fails here, naming the mutation to update.
  add_test(NAME mutation_probe.list_matches_code COMMAND ${PROJECT_SOURCE_DIR}/scripts/mutation-probe.sh --list)
  set_tests_properties(mutation_probe.list_matches_code PROPERTIES LABELS scripts)
endif()
