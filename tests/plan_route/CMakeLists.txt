# tests/plan_route: the route front-end (firmware/plan/route) on crafted maps: open-water times and
# the grid bias, uniform currents, a wall with a gap, a closed lagoon, a long detour against a
# deadline, a narrow channel at coarse blocks, slicing invariance, bad input, and no heap.
rdv_add_cpputest(test_route
  SOURCES test_route.cpp
  LIBS rdv_fw_plan_route rdv_test_alloc_counter
  LABELS plan route)
