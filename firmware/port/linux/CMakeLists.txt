# firmware/port/linux: rdv-vehicle, the vehicle app as a Linux program over the vehicle protocol
# (docs/vehicle.md). Built by the host and aarch64 presets; the SIL drives it with
# `rdv-sim run --vehicle "<command>"`.
add_library(rdv_port_linux STATIC wire_hal.cpp)
target_link_libraries(rdv_port_linux PUBLIC rdv_fw_wire)
target_compile_options(rdv_port_linux PRIVATE -fno-exceptions -fno-rtti)
rdv_strict_warnings(rdv_port_linux)
add_executable(rdv-vehicle vehicle_main.cpp)
target_link_libraries(rdv-vehicle PRIVATE rdv_port_linux)
target_compile_options(rdv-vehicle PRIVATE -fno-exceptions -fno-rtti)
rdv_strict_warnings(rdv-vehicle)
