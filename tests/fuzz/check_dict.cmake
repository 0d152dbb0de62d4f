# tests/fuzz/check_dict.cmake — every quoted word of the scenario reader (READER, sil/run/scenario.cpp:
# its keys and choice values) is a word of the fuzzing dictionary (DICT, tests/fuzz/scenario.dict),
# so that a new scenario field reaches fuzz_scenario_parser. Fails naming each missing word and the
# command that regenerates the list (docs/reliability.md, "Fuzzing").
#   cmake -DREADER=<scenario.cpp> -DDICT=<scenario.dict> -P check_dict.cmake
file(READ ${READER} _src)
file(STRINGS ${DICT} _dict)
string(REGEX MATCHALL "\"[A-Za-z_][A-Za-z0-9_]*\"" _quoted "${_src}")
list(REMOVE_DUPLICATES _quoted)
list(SORT _quoted)
set(_missing "")
foreach(_q ${_quoted})
  string(REPLACE "\"" "" _word "${_q}")
  list(FIND _dict "\"\\\"${_word}\\\"\"" _at)
  if(_at EQUAL -1)
    list(APPEND _missing ${_word})
  endif()
endforeach()
if(_missing)
  string(REPLACE ";" ", " _list "${_missing}")
  message(FATAL_ERROR "${DICT} lacks the scenario reader's words: ${_list} "
                      "(add them; the command is in docs/reliability.md, \"Fuzzing\")")
endif()
list(LENGTH _quoted _n)
message(STATUS "all ${_n} quoted words of ${READER} are in ${DICT}")
