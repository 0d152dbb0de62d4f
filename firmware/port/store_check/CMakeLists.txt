# The record store's power-loss sweep (power_loss.hpp) as a library: the host test
# (tests/store) and the Cortex-M7 image rdv_store_check (../cortex_m7, under qemu-system-arm)
# run the same code.
add_library(rdv_store_check_lib STATIC power_loss.cpp)
target_include_directories(rdv_store_check_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rdv_store_check_lib PUBLIC rdv_fw_store)
target_compile_options(rdv_store_check_lib PRIVATE -fno-exceptions -fno-rtti)
rdv_strict_warnings(rdv_store_check_lib)
