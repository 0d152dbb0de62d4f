# cmake -DAPP_DOC=<app_doc> -DROOT=<repo> -DSCRATCH=<dir> -P check_fires.cmake — runs
# `app_doc check` on copies of docs/app.md and firmware/app/ with one change each, and fails
# unless every run fails naming what changed (the row, the diagram line, the unknown call).
cmake_minimum_required(VERSION 3.25)
set(_failures "")

function(fresh_copy)
  file(REMOVE_RECURSE ${SCRATCH})
  file(MAKE_DIRECTORY ${SCRATCH})
  file(COPY ${ROOT}/docs/app.md DESTINATION ${SCRATCH})
  file(COPY ${ROOT}/firmware/app DESTINATION ${SCRATCH})
endfunction()

# Replaces `from` by `to` in the scratch file `rel`; the original must contain `from`.
function(edit rel from to)
  file(READ ${SCRATCH}/${rel} _c)
  string(FIND "${_c}" "${from}" _at)
  if(_at EQUAL -1)
    message(FATAL_ERROR "check_fires.cmake: '${from}' not found in ${rel} (update this test)")
  endif()
  string(REPLACE "${from}" "${to}" _c "${_c}")
  file(WRITE ${SCRATCH}/${rel} "${_c}")
endfunction()

function(expect_failure case expect)
  execute_process(COMMAND ${APP_DOC} check ${SCRATCH}/app.md ${SCRATCH}/app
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
execute_process(COMMAND ${APP_DOC} check ${SCRATCH}/app.md ${SCRATCH}/app RESULT_VARIABLE _rc
  OUTPUT_VARIABLE _out ERROR_VARIABLE _err)
if(NOT _rc EQUAL 0)
  set(_failures "${_failures}\n  unchanged copy: the check failed:\n${_out}${_err}")
endif()

fresh_copy()
edit(app.md "| planner | 20 Hz | 25000 us |" "| planner | 20 Hz | 20000 us |")
expect_failure("a budget changed in the doc" "doc:  | planner | 20 Hz | 20000 us |")

fresh_copy()
edit(app.md "| sonar | 5 Hz | 500 us | 1 |" "| sonar | 10 Hz | 500 us | 1 |")
expect_failure("a rate changed in the doc" "code: | sonar | 5 Hz | 500 us | 1 |")

fresh_copy()
edit(app.md "| telemetry | 1 Hz | 250 us | 7 | 0.2 ms/s | bench_app: max 31 us | one state line through the HAL log |\n" "")
expect_failure("a row missing from the doc" "code: | telemetry | 1 Hz | 250 us | 7 | 0.2 ms/s |")

fresh_copy()
edit(app.md "  t_planner -->|\"slice\"| m_planner\n" "")
expect_failure("an edge missing from the diagram" "code:   t_planner -->|\"slice\"| m_planner")

fresh_copy()
edit(app/vehicle_app.cpp "(void)a.planner_.slice();" "(void)a.planner_.slice(); (void)a.tracker_.ready();")
expect_failure("a task's new call in the code" "code:   m_tracker -->|\"ready\"| t_planner")

fresh_copy()
edit(app/vehicle_app.cpp "(void)a.planner_.slice();" "(void)a.planner_.slice(); a.planner_.reset();")
expect_failure("a call kFlows does not know" "task_planner calls planner_.reset(): add it to kFlows")

file(REMOVE_RECURSE ${SCRATCH})
if(_failures)
  message(FATAL_ERROR "app_doc check did not fire as it should:${_failures}")
endif()
message(STATUS "app_doc check caught every change")
