# firmware/sched: the header-only scheduler template, compiled alone under firmware warnings.
rdv_firmware_component(sched SOURCES sched/sched_check.cpp DEPENDS rdv_fw_core)
