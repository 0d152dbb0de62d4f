# Rendezvous planner: firmware library, HAL, SIL host and tests. See docs/building.md.
cmake_minimum_required(VERSION 3.25)
project(rdv VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

if(NOT DEFINED RDV_BAREMETAL)
  set(RDV_BAREMETAL OFF)
endif()

option(RDV_BUILD_TESTS "Build the CppUTest suites (not for bare metal)" ON)
if(RDV_BAREMETAL)
  set(RDV_BUILD_TESTS OFF)
endif()
if(NOT RDV_BAREMETAL AND NOT CMAKE_CROSSCOMPILING)
  set(_rdv_sil_default ON)
else()
  set(_rdv_sil_default OFF)
endif()
option(RDV_BUILD_SIL "Build the SIL host, its tools and benchmarks (host only)" ${_rdv_sil_default})
option(RDV_BUILD_FUZZ "Build the libFuzzer targets of tests/fuzz and their smoke tests (clang; preset fuzz)" OFF)
option(RDV_LINT "Add the format and lint tests of firmware/ and hal/ (clang-format, clang-tidy; preset host)" OFF)

include(Determinism)   # -ffp-contract=off everywhere, refuses fast-math
include(Warnings)      # rdv_strict_warnings(): warnings as errors for firmware/ and hal/
include(Eigen)         # rdv::eigen: fixed-size Eigen with EIGEN_NO_MALLOC

enable_testing()

add_subdirectory(hal)
add_subdirectory(firmware)

# The plan check (firmware/port/plan_check): the same fixed plans on host, aarch64 and Cortex-M7;
# the record store's power-loss sweep (firmware/port/store_check) on the host and the Cortex-M7.
if(NOT RDV_BUILD_FUZZ OR RDV_BUILD_TESTS)
  add_subdirectory(firmware/port/plan_check)
  add_subdirectory(firmware/port/store_check)
endif()
if(RDV_BAREMETAL)
  add_subdirectory(firmware/port/cortex_m7)
else()
  add_subdirectory(firmware/port/linux)  # rdv-vehicle (docs/vehicle.md)
endif()
option(RDV_BUILD_BENCH "Build the SIL's benchmark and plotting programs with the default target" ON)
if(RDV_BUILD_SIL)
  add_subdirectory(sil)
  # Programs that print figures or draw pictures, not tests: the host-asan preset leaves them out
  # of its default build (CI time); `cmake --build <dir> --target bench_cost` still builds one.
  if(NOT RDV_BUILD_BENCH)
    foreach(_t bench_cost bench_plan bench_pagmo bench_world_map bench_world_current rdv-oceanplot rdv-obstacleplot
               rdv-modemplot)
      if(TARGET ${_t})
        set_target_properties(${_t} PROPERTIES EXCLUDE_FROM_ALL ON)
      endif()
    endforeach()
  endif()
endif()
if(RDV_BUILD_TESTS)
  include(CppUTest)
  add_subdirectory(tests)
endif()
if(RDV_BUILD_FUZZ AND NOT RDV_BUILD_TESTS)
  add_subdirectory(tests/fuzz)  # with RDV_BUILD_TESTS, tests/ adds it among the other suites
endif()
