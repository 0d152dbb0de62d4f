rdv_add_cpputest(test_containers SOURCES test_containers.cpp LABELS core)
rdv_add_cpputest(test_rng SOURCES test_rng.cpp LABELS core determinism)
rdv_add_cpputest(test_fmath SOURCES test_fmath.cpp LABELS core determinism)
rdv_add_cpputest(test_status_text SOURCES test_status_text.cpp LABELS core)
