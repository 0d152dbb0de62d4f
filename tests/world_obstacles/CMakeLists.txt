# Obstacle tracker (firmware; runs on aarch64 under qemu too) and, host-only, the obstacle truth.
rdv_add_cpputest(test_obstacle_tracker SOURCES test_obstacle_tracker.cpp LIBS rdv_fw_world_obstacles
  LABELS world obstacles)
# Zero heap allocations while tracking (the counter of tests/heap, linked into its own executable).
rdv_add_cpputest(test_obstacle_tracker_heap
  SOURCES test_obstacle_tracker_heap.cpp
  LIBS rdv_fw_world_obstacles rdv_test_alloc_counter LABELS world obstacles heap)
