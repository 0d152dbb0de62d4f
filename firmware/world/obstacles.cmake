# firmware/world obstacles: sonar contacts -> tracked obstacles -> forecasts for the planner.
rdv_firmware_component(world_obstacles SOURCES world/obstacle_tracker.cpp DEPENDS rdv_fw_core)
