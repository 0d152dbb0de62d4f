# firmware/mission: the rendezvous state machine and guidance.
rdv_firmware_component(mission SOURCES mission/mission.cpp mission/guidance.cpp mission/horizon.cpp
  DEPENDS rdv_fw_plan_cost rdv_fw_comms rdv_fw_world_obstacles rdv_fw_core)
