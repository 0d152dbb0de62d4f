# The Cortex-M7 link-check image: the firmware library linked bare metal with newlib-nano.
# POST_BUILD: print text/data/bss and fail the build if any heap symbol is in the image.
set(_ld ${CMAKE_CURRENT_SOURCE_DIR}/cortex_m7.ld)
set(_check ${PROJECT_SOURCE_DIR}/cmake/CheckNoHeap.cmake)

function(rdv_m7_image name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE rdv_firmware)
  target_link_options(${name} PRIVATE -T${_ld} -Wl,-Map=$<TARGET_FILE:${name}>.map -Wl,--cref)
  set_target_properties(${name} PROPERTIES SUFFIX ".elf" LINK_DEPENDS ${_ld})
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
