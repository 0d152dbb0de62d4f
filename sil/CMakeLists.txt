# sil/: the host simulation. An ordinary host program: the standard library, files and a CLI are
# welcome here. It implements hal/ on simulated truth and links the unchanged firmware.
find_package(CLI11 CONFIG QUIET)
if(NOT TARGET CLI11::CLI11)
  find_path(RDV_CLI11_INCLUDE CLI/CLI.hpp REQUIRED)
  add_library(CLI11::CLI11 INTERFACE IMPORTED)
  target_include_directories(CLI11::CLI11 INTERFACE ${RDV_CLI11_INCLUDE})
endif()

# rdv-sim, the command line (sil/src/: the entry point on top of every area; nothing below
# includes it). Each area wires its subcommand in with target_sources(rdv-sim ...).
add_executable(rdv-sim src/main.cpp src/sched_demo.cpp)
target_link_libraries(rdv-sim PRIVATE rdv_sil_sim CLI11::CLI11)
target_compile_options(rdv-sim PRIVATE -Wall -Wextra)

# Each sil/ area adds its library, tools and benchmarks in <area>/sil.cmake (paths relative to
# sil/): add_library(rdv_sil_<area> ...), add_executable(...), target_sources(rdv-sim ...).
file(GLOB _sil_fragments ${CMAKE_CURRENT_SOURCE_DIR}/*/sil.cmake)
list(SORT _sil_fragments)
foreach(_f ${_sil_fragments})
  include(${_f})
endforeach()
