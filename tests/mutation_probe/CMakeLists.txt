# The mutation probe's own check (scripts/mutation-probe.sh, issue 18): the probe run on the tiny
# project in fixture/ (a scratch copy, configure, build and ctest in this build directory, a few
# seconds). Host presets only: the probe drives the host's cmake, ninja and ctest.
if(NOT CMAKE_CROSSCOMPILING)
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_FOUND)
    add_test(NAME mutation_probe.self_check
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/self_check.sh ${PROJECT_SOURCE_DIR}/scripts/mutation-probe.sh
              ${CMAKE_CURRENT_SOURCE_DIR}/fixture ${CMAKE_CURRENT_BINARY_DIR}/work)
    set_tests_properties(mutation_probe.self_check PROPERTIES LABELS scripts TIMEOUT 120)
  else()
    message(STATUS "mutation_probe.self_check: no python3, test not added")
  endif()
endif()
