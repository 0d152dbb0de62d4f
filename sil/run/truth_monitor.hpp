// sil/run/truth_monitor.hpp — the referee of a run: what the truth says happened, whatever the
// firmware believes. Each frame: the follower's clearance to the coast (truth map) and to every
// obstacle's physical sphere, contacts with either (one per entry into contact), and how the path
// used the current over the transit; and where the follower truly was against the rendezvous in
// force (the leader's last request): its true arrival, its distance at Tr, the leader's distance.
// It decides when the run is over and, at the end, the verdict from truth (docs/sil.md "The
// verdict"): met when, at some frame in [Tr - eps, Tr + eps], the true position is within the
// arrive radius of the point and there has been no contact; the firmware's own claim (from its
// state machine, judged on its navigation estimate) is kept beside it and never decides.
// Owns: the clearances, contacts, current-use integrals, the true arrival and met times and the
// outcome. Never: changes the world or the firmware (it only reads them), or writes a file but
// the "collision" event in the run's log.
#pragma once
#include <array>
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
  // The rendezvous the follower is graded against at this frame (the leader's last request).
  struct Rendezvous {
    std::array<double, 3> point{};
    double tr_abs_s = 0.0;
  };
  // After the frame's firmware step at mission time t: the follower at `pose`, the leader at
  // `leader_m`, the mission in `state`; dt: the frame.
  void observe(double t, double dt, const sim::VehiclePose& pose, const Eigen::Vector3d& leader_m, const Rendezvous& rv,
               mission::MissionState state);
  double coast_clearance_m() const { return coast_m_; }  // this frame's
  // Whether the run stops now: a while after the rendezvous, a failsafe past the window, or a
  // cancelled mission once nothing more will happen (`settled`: the leader has made every
  // request and both links are idle).
  bool over(double t, mission::MissionState state, bool has_request, bool settled);
  // The truth part of the summary and the verdict; `final_state` is the mission's at the end.
  void verdict(RunSummary& sum, mission::MissionState final_state) const;

 private:
  void observe_point(double t, const sim::VehiclePose& pose, const Eigen::Vector3d& leader_m, const Rendezvous& rv);
  void contact(double t, const char* with, std::uint32_t obstacle, double depth_m);

  const World& w_;
  RunLog& log_;
  double request_time_s_, eps_s_;  // the first request's time; the tolerance every request carries
  double arrive_radius_m_;         // the firmware's MissionConfig::arrive_radius_m
  Rendezvous rv_{};                // in force (a moved rendezvous replaces it and restarts the grading)
  double arrival_time_s_ = -1.0, distance_at_tr_m_ = -1.0, min_in_window_m_ = -1.0;
  double distance_m_ = -1.0, leader_m_ = -1.0;  // this frame's (the last one's at the end)
  double leader_at_met_m_ = -1.0;
  std::vector<RunSummary::Contact> contacts_;
  double firmware_met_s_ = -1.0;
  double coast_m_ = 0.0;
  double min_coast_m_ = 1e9, min_obstacle_m_ = 1e9;
  std::vector<double> min_per_obstacle_m_;
  std::vector<bool> touching_;
  bool on_land_ = false;
  int collisions_ = 0;
  // Over the transit (mission state Transit): time, distance through the water and over ground,
  // and the integral of the current's component along the ground track (m).
  double transit_s_ = 0.0, water_m_ = 0.0, ground_m_ = 0.0, along_integral_m_ = 0.0;
  double met_time_s_ = -1.0;  // truth's
  double stop_at_s_ = -1.0;
};

}  // namespace rdv::sil::run
