# The Cortex-M7 link-check image: the firmware library linked bare metal with newlib-nano.
# POST_BUILD: print text/data/bss and fail the build if any heap symbol is in the image.
# The memory map: cortex_m7.ld (the vehicle budget) unless RDV_M7_LD names another script (the
# QEMU board's mps2_an500.ld); both include cortex_m7_sections.ld.
set(_ld ${CMAKE_CURRENT_SOURCE_DIR}/cortex_m7.ld)
set(_sections ${CMAKE_CURRENT_SOURCE_DIR}/cortex_m7_sections.ld)
set(_check ${PROJECT_SOURCE_DIR}/cmake/CheckNoHeap.cmake)

function(rdv_m7_image name)
  if(NOT RDV_M7_LD)
    set(RDV_M7_LD ${_ld})
  endif()
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE rdv_firmware)
  target_link_options(${name} PRIVATE -L${CMAKE_CURRENT_SOURCE_DIR} -T${RDV_M7_LD} -Wl,-Map=$<TARGET_FILE:${name}>.map
                      -Wl,--cref)
  set_target_properties(${name} PROPERTIES SUFFIX ".elf" LINK_DEPENDS "${RDV_M7_LD};${_sections}")
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND ${CMAKE_COMMAND} -DELF=$<TARGET_FILE:${name}> -DNM=${CMAKE_NM} -DSIZE=${CMAKE_SIZE}
            -P ${_check}
    VERBATIM)
endfunction()

rdv_m7_image(rdv_link_check link_check_main.cpp startup.cpp)
rdv_strict_warnings(rdv_link_check)

# The canary: the same image plus one `new int`. Not built by default; the test below builds it
# and requires the heap check to fail naming operator new.
rdv_m7_image(rdv_heap_canary link_check_main.cpp startup.cpp heap_canary.cpp)
target_compile_definitions(rdv_heap_canary PRIVATE RDV_HEAP_CANARY)
set_target_properties(rdv_heap_canary PROPERTIES EXCLUDE_FROM_ALL ON)

add_test(NAME cortex_m7.link_check_heap_free
  COMMAND ${CMAKE_COMMAND} -DELF=$<TARGET_FILE:rdv_link_check> -DNM=${CMAKE_NM} -DSIZE=${CMAKE_SIZE}
          -P ${_check})
add_test(NAME cortex_m7.heap_canary_is_caught
  COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target rdv_heap_canary)
set_tests_properties(cortex_m7.heap_canary_is_caught PROPERTIES
  PASS_REGULAR_EXPRESSION "heap symbol linked: _Znwj \\(operator new")

# The plan check under QEMU (docs/vehicle.md "The Cortex-M7 image"): the fixed problem planned by
# the four algorithms on the mps2-an500 board (Cortex-M7), its "plan_check" lines compared with
# the ones the host and aarch64 programs must print (firmware/port/plan_check/expected_short.txt).
# rdv_plan_check_full (not built by default) runs the paper's budget for the figures.
set(RDV_M7_LD ${CMAKE_CURRENT_SOURCE_DIR}/mps2_an500.ld)
rdv_m7_image(rdv_plan_check plan_check_main.cpp startup.cpp)
target_link_libraries(rdv_plan_check PRIVATE rdv_plan_check_lib)
rdv_strict_warnings(rdv_plan_check)
rdv_m7_image(rdv_plan_check_full plan_check_main.cpp startup.cpp)
target_link_libraries(rdv_plan_check_full PRIVATE rdv_plan_check_lib)
target_compile_definitions(rdv_plan_check_full PRIVATE RDV_PLAN_CHECK_FULL)
set_target_properties(rdv_plan_check_full PROPERTIES EXCLUDE_FROM_ALL ON)
# The record store's power-loss sweep on the M7 (firmware/port/store_check), over the STORE region.
rdv_m7_image(rdv_store_check store_check_main.cpp startup.cpp)
target_link_libraries(rdv_store_check PRIVATE rdv_store_check_lib)
rdv_strict_warnings(rdv_store_check)
unset(RDV_M7_LD)

find_program(RDV_QEMU_SYSTEM_ARM qemu-system-arm)
if(RDV_QEMU_SYSTEM_ARM)
  add_test(NAME cortex_m7.plan_check_same_bits
    COMMAND ${CMAKE_COMMAND} -DQEMU=${RDV_QEMU_SYSTEM_ARM} -DELF=$<TARGET_FILE:rdv_plan_check>
            -DEXPECTED=${RDV_PLAN_CHECK_EXPECTED} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_plan_check.cmake)
  set_tests_properties(cortex_m7.plan_check_same_bits PROPERTIES TIMEOUT 300)
  add_test(NAME cortex_m7.store_power_loss
    COMMAND ${RDV_QEMU_SYSTEM_ARM} -M mps2-an500 -nographic -monitor none -serial none
            -semihosting-config enable=on,target=native -kernel $<TARGET_FILE:rdv_store_check>)
  set_tests_properties(cortex_m7.store_power_loss PROPERTIES TIMEOUT 120
    PASS_REGULAR_EXPRESSION "store_check ok: [0-9]+ cut writes" FAIL_REGULAR_EXPRESSION "store_check error")
else()
  message(WARNING "qemu-system-arm not found (scripts/setup.sh installs it): cortex_m7.plan_check_same_bits not added")
endif()
