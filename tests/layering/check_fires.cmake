# cmake -DROOT=<repo> -DSCRATCH=<dir> -P check_fires.cmake — runs cmake/CheckLayering.cmake on
# copies of firmware/, hal/ and docs/architecture.md, each with one change that breaks the
# folder table, and fails unless every run fails naming the file and line (or folder) it broke.
cmake_minimum_required(VERSION 3.25)
set(_check ${ROOT}/cmake/CheckLayering.cmake)
set(_failures "")

function(fresh_copy)
  file(REMOVE_RECURSE ${SCRATCH})
  file(MAKE_DIRECTORY ${SCRATCH}/docs)
  file(COPY ${ROOT}/firmware ${ROOT}/hal DESTINATION ${SCRATCH})
  file(COPY ${ROOT}/docs/architecture.md DESTINATION ${SCRATCH}/docs)
endfunction()

# Appends `text` as a new last line of `rel` and returns that line's number in `out`.
function(append_line rel text out)
  file(READ ${SCRATCH}/${rel} _c)
  string(REGEX MATCHALL "\n" _nl "${_c}")
  list(LENGTH _nl _n)
  math(EXPR _n "${_n} + 1")
  file(APPEND ${SCRATCH}/${rel} "${text}\n")
  set(${out} ${_n} PARENT_SCOPE)
endfunction()

# Runs the check on the scratch tree; it must fail and its output must contain `expect`.
function(expect_failure case expect)
  execute_process(COMMAND ${CMAKE_COMMAND} -DROOT=${SCRATCH} -P ${_check}
    RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _err)
  string(FIND "${_out}${_err}" "${expect}" _at)
  if(_rc EQUAL 0)
    set(_failures "${_failures}\n  ${case}: the check passed" PARENT_SCOPE)
  elseif(_at EQUAL -1)
    set(_failures "${_failures}\n  ${case}: the check failed without naming '${expect}':\n${_out}${_err}" PARENT_SCOPE)
  else()
    message(STATUS "${case}: caught (${expect})")
  endif()
endfunction()

fresh_copy()
execute_process(COMMAND ${CMAKE_COMMAND} -DROOT=${SCRATCH} -P ${_check} RESULT_VARIABLE _rc OUTPUT_VARIABLE _out
  ERROR_VARIABLE _err)
if(NOT _rc EQUAL 0)
  set(_failures "${_failures}\n  unchanged copy: the check failed:\n${_out}${_err}")
endif()

fresh_copy()
append_line(firmware/world/coast_map.cpp "#include \"firmware/plan/planner.hpp\"" _n)
expect_failure("world/ includes plan/" "firmware/world/coast_map.cpp:${_n}: #include \"firmware/plan/planner.hpp\"")

fresh_copy()
append_line(firmware/mission/guidance.hpp "#include \"firmware/sched/scheduler.hpp\"" _n)
expect_failure("mission/ includes sched/" "firmware/mission/guidance.hpp:${_n}:")

fresh_copy()
append_line(firmware/core/math.hpp "#include \"hal/types.hpp\"" _n)
expect_failure("core/ includes more of hal/ than limits" "firmware/core/math.hpp:${_n}:")

fresh_copy()
append_line(hal/types.hpp "#include \"firmware/core/status.hpp\"" _n)
expect_failure("hal/ includes firmware/" "hal/types.hpp:${_n}:")

fresh_copy()
append_line(firmware/app/vehicle_app.cpp "#include <sil/sim/sim_clock.hpp>" _n)
expect_failure("firmware/ includes sil/" "firmware/app/vehicle_app.cpp:${_n}:")

fresh_copy()
file(WRITE ${SCRATCH}/firmware/extra/extra.hpp "#pragma once\n")
expect_failure("a folder without a row" "firmware/extra/extra.hpp: folder firmware/extra/ has no row")

# The rule is the document: dropping comms from mission's row makes mission's comms include fail.
fresh_copy()
file(READ ${SCRATCH}/docs/architecture.md _doc)
string(REPLACE "| plan, comms, world |" "| plan, world |" _doc2 "${_doc}")
if(_doc2 STREQUAL _doc)
  set(_failures "${_failures}\n  the mission row '| plan, comms, world |' is not in docs/architecture.md")
endif()
file(WRITE ${SCRATCH}/docs/architecture.md "${_doc2}")
expect_failure("mission/ row without comms" "#include \"firmware/comms/messages.hpp\"  (mission/ may include only")

file(REMOVE_RECURSE ${SCRATCH})
if(_failures)
  message(FATAL_ERROR "cmake/CheckLayering.cmake did not fire as it should:${_failures}")
endif()
message(STATUS "cmake/CheckLayering.cmake caught every broken include")
