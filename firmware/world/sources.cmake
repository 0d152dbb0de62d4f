# firmware/world: the vehicle's belief of its surroundings, one component per part:
#   world_map (coast_map), world_current (current_field), world_obstacles (obstacle_tracker).
# Each part declares itself in world/<part>.cmake.
foreach(_part map current obstacles)
  include(${CMAKE_CURRENT_LIST_DIR}/${_part}.cmake OPTIONAL)
endforeach()
