// sil/run/truth_monitor.hpp — the referee of a run: what the truth says happened, whatever the
// firmware believes. Each frame: the follower's clearance to the coast (truth map) and to every
// obstacle's physical sphere, contacts with either (one per entry into contact), and how the path
// used the current over the transit. It decides when the run is over and, at the end, its verdict
// (met, met_late, collision, failsafe, cancelled, timeout).
// Owns: the clearances, contacts, current-use integrals, the met time and the outcome. Never:
// changes the world or the firmware (it only reads them), or writes a file but the "collision"
// event in the run's log.
#pragma once
#include <cstdint>
#include <vector>

#include "firmware/mission/mission.hpp"
#include "sil/run/run_log.hpp"
#include "sil/run/runner.hpp"
#include "sil/run/world.hpp"
#include "sil/sim/truth.hpp"

namespace rdv::sil::run {

class TruthMonitor {
 public:
  TruthMonitor(const World& w, const Scenario& s, RunLog& log);
  // After the frame's firmware step: the follower at `pose`, the mission in `state`; dt: the frame.
  void observe(double dt, const sim::VehiclePose& pose, mission::MissionState state);
  double coast_clearance_m() const { return coast_m_; }  // this frame's
  // Whether the run stops now: a while after the rendezvous, a failsafe past the window, or a
  // cancelled mission once nothing more will happen (`settled`: the leader has made every
  // request and both links are idle).
  bool over(double t, mission::MissionState state, bool has_request, bool settled);
  // The truth part of the summary and the verdict; `final_state` is the mission's at the end.
  void verdict(RunSummary& sum, mission::MissionState final_state) const;

 private:
  const World& w_;
  RunLog& log_;
  double request_time_s_, tr_abs_s_, eps_s_;  // the first request's
  double coast_m_ = 0.0;
  double min_coast_m_ = 1e9, min_obstacle_m_ = 1e9;
  std::vector<double> min_per_obstacle_m_;
  std::vector<bool> touching_;
  bool on_land_ = false;
  int collisions_ = 0;
  // Over the transit (mission state Transit): time, distance through the water and over ground,
  // and the integral of the current's component along the ground track (m).
  double transit_s_ = 0.0, water_m_ = 0.0, ground_m_ = 0.0, along_integral_m_ = 0.0;
  double met_time_s_ = -1.0;
  double stop_at_s_ = -1.0;
};

}  // namespace rdv::sil::run
