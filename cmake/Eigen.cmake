# Eigen 3, fixed-size only. EIGEN_NO_MALLOC turns any dynamic allocation into an assertion;
# vectorisation and static over-alignment are off so that reductions run in the same order on
# x86 (SSE) and Arm (NEON) and fixed-size members need no special alignment.
find_path(RDV_EIGEN_INCLUDE_DIR Eigen/Core
  PATHS /usr/include/eigen3 /usr/local/include/eigen3
  NO_CMAKE_FIND_ROOT_PATH NO_DEFAULT_PATH)
if(NOT RDV_EIGEN_INCLUDE_DIR)
  message(FATAL_ERROR "Eigen 3 not found (expected /usr/include/eigen3): install libeigen3-dev")
endif()
add_library(rdv_eigen INTERFACE)
add_library(rdv::eigen ALIAS rdv_eigen)
target_include_directories(rdv_eigen SYSTEM INTERFACE ${RDV_EIGEN_INCLUDE_DIR})
target_compile_definitions(rdv_eigen INTERFACE
  EIGEN_NO_MALLOC EIGEN_DONT_VECTORIZE EIGEN_MAX_STATIC_ALIGN_BYTES=0 EIGEN_MPL2_ONLY)
