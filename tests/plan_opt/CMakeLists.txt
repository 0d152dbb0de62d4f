# The four optimizers (PSO, BBO, DE, FA) on classic benchmarks, slicing, warm start, records,
# violation tracking and golden determinism hashes (the aarch64 run under qemu is the proof).
rdv_add_cpputest(test_plan_opt SOURCES test_plan_opt.cpp LIBS rdv_fw_plan_opt LABELS plan determinism)
# Not a test: the measurement behind the tolerances (docs/planner-optimizers.md).
add_executable(measure_plan_opt measure_plan_opt.cpp)
target_link_libraries(measure_plan_opt PRIVATE rdv_fw_plan_opt)
