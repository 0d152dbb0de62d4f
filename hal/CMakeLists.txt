# hal/: header-only interfaces; the `rdv_hal_check` object library compiles each header alone
# under the strict warnings so a header that does not stand on its own fails the build.
add_library(rdv_hal INTERFACE)
target_include_directories(rdv_hal INTERFACE ${PROJECT_SOURCE_DIR})
add_library(rdv_hal_check OBJECT hal_check.cpp)
target_link_libraries(rdv_hal_check PRIVATE rdv_hal)
rdv_strict_warnings(rdv_hal_check)
