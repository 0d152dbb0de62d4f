# sil/common: what every sil/ area shares and nothing below it provides: the number formatter of
# the SIL's files (sil/common/format.hpp). Standard library only. Paths are relative to sil/.
add_library(rdv_sil_common STATIC common/format.cpp)
target_include_directories(rdv_sil_common PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(rdv_sil_common PRIVATE -Wall -Wextra)
