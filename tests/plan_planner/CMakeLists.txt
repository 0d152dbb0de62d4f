rdv_add_cpputest(test_planner SOURCES test_planner.cpp LIBS rdv_fw_plan_cost LABELS plan)
# The safety adoption (accept_candidate_for_safety): its own file, one rule per test.
rdv_add_cpputest(test_planner_safety SOURCES test_planner_safety.cpp LIBS rdv_fw_plan_cost LABELS plan)
