# sil/plot: the SVG writer of the SIL's pictures (sil/plot/svg.hpp). Standard library only, so a
# picture tool does not wait for the firmware to build. Paths are relative to sil/.
add_library(rdv_sil_plot STATIC plot/svg.cpp)
target_include_directories(rdv_sil_plot PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(rdv_sil_plot PRIVATE -Wall -Wextra)
