# firmware/world current estimate: the gridded current belief with HADCP blending.
rdv_firmware_component(world_current SOURCES world/current_field.cpp DEPENDS rdv_fw_core)
