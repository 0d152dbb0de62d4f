# tests/mission_horizon: the receding horizon's leg bookkeeping (firmware/mission/horizon) on
# hand-made routes: engagement, leg ends, the leg's window and margin, re-plans and advances,
# the search volume, bad input. Fast, every preset.
rdv_add_cpputest(test_horizon SOURCES test_horizon.cpp LIBS rdv_fw_mission LABELS mission)
