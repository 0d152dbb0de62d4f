rdv_add_cpputest(test_planner SOURCES test_planner.cpp LIBS rdv_fw_plan_cost LABELS plan)
