# firmware/world/map: the coast map and its signed distance field (world/coast_map.hpp).
rdv_firmware_component(world_map SOURCES world/coast_map.cpp DEPENDS rdv_fw_core)
