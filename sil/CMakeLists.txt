# sil/: the host simulation. An ordinary host program: the standard library, files and a CLI are
# welcome here. It implements hal/ on simulated truth and links the unchanged firmware.
find_package(CLI11 CONFIG QUIET)
if(NOT TARGET CLI11::CLI11)
  find_path(RDV_CLI11_INCLUDE CLI/CLI.hpp REQUIRED)
  add_library(CLI11::CLI11 INTERFACE IMPORTED)
  target_include_directories(CLI11::CLI11 INTERFACE ${RDV_CLI11_INCLUDE})
endif()

add_library(rdv_sil STATIC
  src/sim_clock.cpp
  src/console_log.cpp
  plot/svg.cpp)
target_include_directories(rdv_sil PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rdv_sil PUBLIC rdv_firmware)
target_compile_options(rdv_sil PRIVATE -Wall -Wextra)

add_executable(rdv-sim src/main.cpp src/sched_demo.cpp)
target_link_libraries(rdv-sim PRIVATE rdv_sil CLI11::CLI11)
target_compile_options(rdv-sim PRIVATE -Wall -Wextra)

# Each sil/ area adds its sources, tools and benchmarks in <area>/sil.cmake (paths relative to
# sil/): target_sources(rdv_sil PRIVATE ...), add_executable(...), and so on.
file(GLOB _sil_fragments ${CMAKE_CURRENT_SOURCE_DIR}/*/sil.cmake)
list(SORT _sil_fragments)
foreach(_f ${_sil_fragments})
  include(${_f})
endforeach()
