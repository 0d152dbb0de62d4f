# The firmware's current estimate (runs on the host, under the sanitizers and on aarch64).
rdv_add_cpputest(test_world_current SOURCES test_world_current.cpp LIBS rdv_fw_world_current LABELS world current)
