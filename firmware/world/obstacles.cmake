# firmware/world obstacles: sonar contacts -> tracked obstacles -> forecasts for the planner.
# The tracker reads the chart to reject coast echoes (ObstacleTracker::set_chart).
rdv_firmware_component(world_obstacles SOURCES world/obstacle_tracker.cpp DEPENDS rdv_fw_core rdv_fw_world_map)
