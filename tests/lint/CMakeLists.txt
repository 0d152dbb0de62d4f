# Format and lint of firmware/ and hal/ (scripts/lint.sh), in the host preset only (RDV_LINT):
# lint.clang_format (the root .clang-format, about a second) and lint.clang_tidy (the root
# .clang-tidy over the compile database, two files at a time: minutes, so it is also `slow` and
# `./scripts/test.sh --quick` leaves it out).
if(RDV_LINT)
  find_program(RDV_CLANG_FORMAT NAMES clang-format clang-format-14 REQUIRED)
  find_program(RDV_CLANG_TIDY NAMES clang-tidy clang-tidy-14 REQUIRED)
  add_test(NAME lint.clang_format COMMAND ${PROJECT_SOURCE_DIR}/scripts/lint.sh format)
  set_tests_properties(lint.clang_format PROPERTIES LABELS lint ENVIRONMENT CLANG_FORMAT=${RDV_CLANG_FORMAT})
  add_test(NAME lint.clang_tidy COMMAND ${PROJECT_SOURCE_DIR}/scripts/lint.sh tidy ${CMAKE_BINARY_DIR} 2)
  set_tests_properties(lint.clang_tidy PROPERTIES LABELS "lint;slow" PROCESSORS 2
    ENVIRONMENT CLANG_TIDY=${RDV_CLANG_TIDY})
endif()
