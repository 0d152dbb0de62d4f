# tests/: CppUTest suites, one executable per test file and one CTest entry per TEST_GROUP.
# Standard and Eigen headers come before CppUTest's in every test file (CppUTest's `new` macro
# breaks placement new otherwise).
add_library(rdv_test_support INTERFACE)
target_include_directories(rdv_test_support INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(rdv_test_support INTERFACE rdv_firmware)

# Every folder under tests/ with a CMakeLists.txt is a suite (host-only suites check RDV_BUILD_SIL).
file(GLOB _suites LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT _suites)
foreach(_suite ${_suites})
  if(IS_DIRECTORY ${_suite} AND EXISTS ${_suite}/CMakeLists.txt)
    add_subdirectory(${_suite})
  endif()
endforeach()

