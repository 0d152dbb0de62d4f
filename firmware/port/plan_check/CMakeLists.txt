# The cross-target plan check (plan_check.hpp, docs/vehicle.md "The Cortex-M7 image"): the fixed
# problem and its runs as a library; on Linux (host, aarch64 under qemu-aarch64) the program
# rdv-plan-check; on bare metal the image in ../cortex_m7 (qemu-system-arm). Every preset's test
# compares the run's "plan_check" lines with expected_short.txt, so the three targets agree bit
# for bit. After a change that moves the plans by design, regenerate it with
#   build/host/firmware/port/plan_check/rdv-plan-check | grep '^plan_check ' > firmware/port/plan_check/expected_short.txt
add_library(rdv_plan_check_lib STATIC plan_check.cpp problem_data.cpp)
target_include_directories(rdv_plan_check_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rdv_plan_check_lib PUBLIC rdv_firmware)
target_compile_options(rdv_plan_check_lib PRIVATE -fno-exceptions -fno-rtti)
rdv_strict_warnings(rdv_plan_check_lib)
set(RDV_PLAN_CHECK_EXPECTED ${CMAKE_CURRENT_SOURCE_DIR}/expected_short.txt PARENT_SCOPE)

if(NOT RDV_BAREMETAL)
  add_executable(rdv-plan-check main_linux.cpp)
  target_link_libraries(rdv-plan-check PRIVATE rdv_plan_check_lib)
  rdv_strict_warnings(rdv-plan-check)
  if(RDV_BUILD_TESTS)
    add_test(NAME plan_check.same_bits_as_expected
             COMMAND rdv-plan-check --expect ${CMAKE_CURRENT_SOURCE_DIR}/expected_short.txt)
  endif()
endif()
