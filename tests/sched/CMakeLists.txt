rdv_add_cpputest(test_scheduler SOURCES test_scheduler.cpp LABELS sched)
