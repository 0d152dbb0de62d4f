rdv_add_cpputest(test_cost SOURCES test_cost.cpp LIBS rdv_fw_plan_cost LABELS plan)
# The fast cost against the frozen scalar reference of sil/bench (firmware-only dependencies, so
# the cross presets build and run it too; docs/performance-planner.md, issue 12).
rdv_add_cpputest(test_cost_reference SOURCES test_cost_reference.cpp ${PROJECT_SOURCE_DIR}/sil/bench/cost_reference.cpp
  LIBS rdv_fw_plan_cost LABELS plan)
