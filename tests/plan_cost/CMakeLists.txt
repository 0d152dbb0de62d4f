rdv_add_cpputest(test_cost SOURCES test_cost.cpp LIBS rdv_fw_plan_cost LABELS plan)
