rdv_add_cpputest(test_planner SOURCES test_planner.cpp LIBS rdv_fw_plan_cost LABELS plan)
# The safety adoption (accept_candidate_for_safety): its own file, one rule per test.
rdv_add_cpputest(test_planner_safety SOURCES test_planner_safety.cpp LIBS rdv_fw_plan_cost LABELS plan)
# The planner with the route front-end on crafted maps (point_unreachable, unreachable_in_time,
# the tolerance, the confirming search, seeding and the number of control points).
rdv_add_cpputest(test_planner_route SOURCES test_planner_route.cpp LIBS rdv_fw_plan_cost LABELS plan route)
# What the path ahead breaks besides collisions (plan/path_check.hpp): one test per kind.
rdv_add_cpputest(test_path_check SOURCES test_path_check.cpp LIBS rdv_fw_plan_cost LABELS plan)
