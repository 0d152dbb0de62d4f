# tests/fuzz/check_seeds.cmake — the seed corpus is what the real encoders write today: runs the
# seed writer (MAKER, fuzz_make_seeds) into OUT and compares every file it writes with its copy
# under CORPUS (tests/fuzz/corpus). A default that changes (an AppConfig field, a message layout)
# makes a seed stale without any other test noticing; this fails naming each stale or missing
# file and the command that regenerates them (docs/reliability.md, "Seed corpus").
#   cmake -DMAKER=<fuzz_make_seeds> -DOUT=<dir> -DCORPUS=<tests/fuzz/corpus> -DSRC=<source dir> -P check_seeds.cmake
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
execute_process(COMMAND ${MAKER} ${OUT} ${SRC} RESULT_VARIABLE _rc OUTPUT_QUIET)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "${MAKER} ${OUT} ${SRC} failed (${_rc})")
endif()
file(GLOB_RECURSE _made RELATIVE ${OUT} ${OUT}/*)
list(SORT _made)
set(_stale "")
foreach(_f ${_made})
  if(NOT EXISTS ${CORPUS}/${_f})
    list(APPEND _stale "${_f} (missing)")
  else()
    file(SHA256 ${OUT}/${_f} _a)
    file(SHA256 ${CORPUS}/${_f} _b)
    if(NOT _a STREQUAL _b)
      list(APPEND _stale ${_f})
    endif()
  endif()
endforeach()
if(_stale)
  string(REPLACE ";" ", " _list "${_stale}")
  message(FATAL_ERROR "stale seeds in ${CORPUS}: ${_list} (regenerate: "
                      "build/fuzz/tests/fuzz/fuzz_make_seeds tests/fuzz/corpus .)")
endif()
list(LENGTH _made _n)
message(STATUS "all ${_n} written seeds equal the corpus")
