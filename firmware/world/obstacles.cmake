# firmware/world obstacles: sonar contacts -> tracked obstacles -> forecasts for the planner.
# The tracker reads the chart to reject coast echoes (ObstacleTracker::set_chart) and the current
# belief to forecast obstacles that drift with the water (ObstacleTracker::set_current, Eq. 18).
rdv_firmware_component(world_obstacles SOURCES world/obstacle_tracker.cpp DEPENDS rdv_fw_core rdv_fw_world_map rdv_fw_world_current)
