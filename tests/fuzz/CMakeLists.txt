# tests/fuzz: libFuzzer targets, one per untrusted input (docs/reliability.md, "Fuzzing"), built
# by the `fuzz` preset (clang, ASan + UBSan, RDV_BUILD_FUZZ=ON). Each target has a seed corpus in
# corpus/<target>/ and a bounded CTest smoke run that fails on any crash or sanitizer report.
# The scenario dictionary holds every quoted word of the scenario reader (check_dict.cmake): a file
# check, fast, in every preset with tests (the fuzz targets below need the fuzz preset).
add_test(NAME fuzz_dict.scenario_reader_words
  COMMAND ${CMAKE_COMMAND} -DREADER=${PROJECT_SOURCE_DIR}/sil/run/scenario.cpp
          -DDICT=${CMAKE_CURRENT_SOURCE_DIR}/scenario.dict -P ${CMAKE_CURRENT_SOURCE_DIR}/check_dict.cmake)
set_tests_properties(fuzz_dict.scenario_reader_words PROPERTIES LABELS fuzz_dict)

if(NOT RDV_BUILD_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "RDV_BUILD_FUZZ needs clang (libFuzzer): use the fuzz preset")
endif()

# Seconds each smoke run fuzzes (CTest runs two at a time: 4 targets take about 2 x this).
set(RDV_FUZZ_SMOKE_SECONDS 20 CACHE STRING "Duration of each fuzz smoke test, seconds")
add_custom_target(rdv_fuzz_all)

# rdv_add_fuzzer(<name> SOURCES ... LIBS ... [DICT file] [MAX_LEN bytes]): a libFuzzer executable
# and its smoke test (with the dictionary DICT of the input format's words, and inputs of at most
# MAX_LEN bytes, if given). The
# smoke run reads corpus/<name>/ (never written) and keeps what it finds in the build tree;
# any crash, leak, timeout or sanitizer report makes libFuzzer exit non-zero (the test fails),
# leaving the reproducer as artifacts/<name>-crash-<sha1> in the build tree.
function(rdv_add_fuzzer name)
  cmake_parse_arguments(F "" "DICT;MAX_LEN" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${F_SOURCES} asan_options.cpp)
  target_link_libraries(${name} PRIVATE ${F_LIBS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  add_dependencies(rdv_fuzz_all ${name})
  set(_work ${CMAKE_CURRENT_BINARY_DIR}/work/${name})
  set(_seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  file(MAKE_DIRECTORY ${_work}/corpus ${_work}/artifacts)
  set(_dict "")  # extra libFuzzer flags
  if(F_DICT)
    set(_dict -dict=${CMAKE_CURRENT_SOURCE_DIR}/${F_DICT})
  endif()
  if(F_MAX_LEN)
    list(APPEND _dict -max_len=${F_MAX_LEN})
  endif()
  add_test(NAME fuzz.${name}
    COMMAND ${name} -max_total_time=${RDV_FUZZ_SMOKE_SECONDS} -rss_limit_mb=2048 -timeout=10
            -print_final_stats=1 ${_dict} -artifact_prefix=${_work}/artifacts/${name}-
            ${_work}/corpus ${_seeds}
    WORKING_DIRECTORY ${_work})
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz
    TIMEOUT 300 FAIL_REGULAR_EXPRESSION "ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error:")
endfunction()

rdv_add_fuzzer(fuzz_frame_decoder SOURCES fuzz_frame_decoder.cpp LIBS rdv_fw_comms MAX_LEN 512)
rdv_add_fuzzer(fuzz_hadcp_sonar SOURCES fuzz_hadcp_sonar.cpp LIBS rdv_fw_world_current rdv_fw_world_obstacles
               MAX_LEN 2048)
# The vehicle protocol (docs/vehicle.md): the vehicle's decoders of simulator messages, and the
# simulator's of vehicle messages.
rdv_add_fuzzer(fuzz_wire_vehicle SOURCES fuzz_wire_vehicle.cpp LIBS rdv_port_linux MAX_LEN 4096)
rdv_add_fuzzer(fuzz_wire_simulator SOURCES fuzz_wire_simulator.cpp LIBS rdv_fw_wire MAX_LEN 8192)
if(RDV_BUILD_SIL)
  rdv_add_fuzzer(fuzz_scenario_parser SOURCES fuzz_scenario_parser.cpp LIBS rdv_sil_run DICT scenario.dict)
  rdv_add_fuzzer(fuzz_map_loader SOURCES fuzz_map_loader.cpp LIBS rdv_sil_maps DICT map.dict)
endif()

# The seed writer (not a test): build/<dir>/tests/fuzz/fuzz_make_seeds <corpus dir> <source dir>
if(RDV_BUILD_SIL)
  add_executable(fuzz_make_seeds make_seeds.cpp)
  target_link_libraries(fuzz_make_seeds PRIVATE rdv_fw_comms rdv_fw_wire rdv_sil_maps)
  target_include_directories(fuzz_make_seeds PRIVATE ${PROJECT_SOURCE_DIR})
  # The committed seeds are what the writer makes today (check_seeds.cmake); the fuzz build
  # preset builds rdv_fuzz_all, so the writer is part of it.
  add_dependencies(rdv_fuzz_all fuzz_make_seeds)
  add_test(NAME fuzz_seeds.up_to_date
    COMMAND ${CMAKE_COMMAND} -DMAKER=$<TARGET_FILE:fuzz_make_seeds> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/seeds_check
            -DCORPUS=${CMAKE_CURRENT_SOURCE_DIR}/corpus -DSRC=${PROJECT_SOURCE_DIR}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_seeds.cmake)
  set_tests_properties(fuzz_seeds.up_to_date PROPERTIES LABELS fuzz_dict)
endif()
