# firmware/plan: the path planner.
#   plan_opt: the B-spline basis of the path (Eq. 23) and the four optimizers (PSO, BBO, DE, FA;
#   Eq. 26-36) behind one anytime interface.
rdv_firmware_component(plan_opt SOURCES plan/bspline.cpp plan/optimizer.cpp plan/pso.cpp plan/bbo.cpp plan/de.cpp plan/fa.cpp DEPENDS rdv_fw_core)
#   plan_route: the route front-end (issue 15): a block grid of the coast map and a sliced
#   backward Dijkstra from the rendezvous point, in the current estimate (plan/route.hpp).
rdv_firmware_component(plan_route SOURCES plan/route.cpp DEPENDS rdv_fw_world_map rdv_fw_world_current rdv_fw_core)
# plan_cost component (lead) below
#   plan_cost: trajectory kinematics and the rendezvous cost (Eq. 3-14), and the online planner
#   with its re-planning triggers and its route phase (Sec. 3.2, Fig. 3; docs/planner.md).
rdv_firmware_component(plan_cost SOURCES plan/cost.cpp plan/planner.cpp plan/path_check.cpp
  DEPENDS rdv_fw_plan_opt rdv_fw_plan_route rdv_fw_world_map rdv_fw_world_current rdv_fw_core)
