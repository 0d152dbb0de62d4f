# The dependency rule (cmake/CheckLayering.cmake, docs/architecture.md's folder table), on the
# real tree, and on scratch copies of it with one forbidden include each, to prove it fires.
add_test(NAME layering.dependency_rule
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/CheckLayering.cmake)
add_test(NAME layering.check_fires
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/scratch
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_fires.cmake)
set_tests_properties(layering.dependency_rule layering.check_fires PROPERTIES LABELS layering)
