# firmware/wire: the vehicle protocol's codec (docs/vehicle.md): the lockstep messages between a
# simulator and the vehicle program rdv-vehicle (firmware/port/linux), heap-free, used by both ends.
rdv_firmware_component(wire SOURCES wire/wire.cpp DEPENDS rdv_fw_app)
