# firmware/app: the vehicle's task table wiring every component to the HAL.
rdv_firmware_component(app SOURCES app/vehicle_app.cpp
  DEPENDS rdv_fw_mission rdv_fw_plan_cost rdv_fw_comms rdv_fw_world_map rdv_fw_world_current rdv_fw_world_obstacles rdv_fw_sched rdv_fw_core)
