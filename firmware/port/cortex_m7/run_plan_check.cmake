# cmake -DQEMU=<qemu-system-arm> -DELF=<rdv_plan_check.elf> -DEXPECTED=<file> -P run_plan_check.cmake
# Boots the plan check image on QEMU's mps2-an500 (Cortex-M7) with semihosting and -icount
# shift=0 (one instruction per virtual nanosecond: deterministic, and the instruction counts
# printed), and fails unless QEMU exits 0 and the image's "plan_check" lines equal EXPECTED's
# (the lines the host and aarch64 programs are held to). QEMU writes semihosting text to stderr.
execute_process(
  COMMAND ${QEMU} -M mps2-an500 -nographic -monitor none -serial none -icount shift=0
          -semihosting-config enable=on,target=native -kernel ${ELF}
  OUTPUT_VARIABLE _out ERROR_VARIABLE _out RESULT_VARIABLE _rc TIMEOUT 280)
message(STATUS "qemu-system-arm output:\n${_out}")
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "the plan check image failed under qemu-system-arm (exit ${_rc})")
endif()
string(REPLACE "\n" ";" _lines "${_out}")
set(_got "")
foreach(_l ${_lines})
  if(_l MATCHES "^plan_check ")
    list(APPEND _got "${_l}")
  endif()
endforeach()
file(STRINGS ${EXPECTED} _want REGEX "^plan_check ")
if(NOT _got STREQUAL _want)
  string(REPLACE ";" "\n  " _g "${_got}")
  string(REPLACE ";" "\n  " _w "${_want}")
  message(FATAL_ERROR "the Cortex-M7 plan check differs from ${EXPECTED}\nexpected:\n  ${_w}\ngot:\n  ${_g}")
endif()
list(LENGTH _got _n)
message(STATUS "the Cortex-M7 image printed the ${_n} plan_check lines of ${EXPECTED}")
