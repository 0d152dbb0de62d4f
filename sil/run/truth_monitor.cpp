#include "sil/run/truth_monitor.hpp"

#include <algorithm>
#include <cmath>

#include "firmware/mission/event_names.hpp"

namespace rdv::sil::run {

TruthMonitor::TruthMonitor(const World& w, const Scenario& s, RunLog& log)
    : w_(w),
      log_(log),
      request_time_s_(s.rendezvous.request_time_s),
      eps_s_(s.rendezvous.eps_s),
      arrive_radius_m_(s.firmware.mission.arrive_radius_m),
      rv_{w.rendezvous_point, w.tr_abs_s},
      min_per_obstacle_m_(w.obstacles->size(), 1e9),
      touching_(w.obstacles->size(), false) {}

void TruthMonitor::contact(double t, const char* with, std::uint32_t obstacle, double depth_m) {
  ++collisions_;
  contacts_.push_back({t, with, obstacle, depth_m});
}

// Where the follower truly is against the rendezvous in force: its first arrival within the
// arrive radius (from the first request on), its closest approach in the window, the first frame
// in the window within the radius with no contact so far (met), and both distances at Tr.
void TruthMonitor::observe_point(double t, const sim::VehiclePose& pose, const Eigen::Vector3d& leader_m,
                                 const Rendezvous& rv) {
  if (rv.point != rv_.point || rv.tr_abs_s != rv_.tr_abs_s) {  // a moved rendezvous: graded afresh
    rv_ = rv;
    arrival_time_s_ = distance_at_tr_m_ = min_in_window_m_ = met_time_s_ = leader_at_met_m_ = -1.0;
  }
  if (t < request_time_s_) return;
  const Eigen::Vector3d point(rv_.point[0], rv_.point[1], rv_.point[2]);
  const double d = (pose.position_m - point).norm();  // as the firmware's Mission::arrived measures it
  const bool inside = d < arrive_radius_m_;
  distance_m_ = d;
  leader_m_ = (pose.position_m - leader_m).norm();
  if (inside && arrival_time_s_ < 0.0) arrival_time_s_ = t;
  if (t >= rv_.tr_abs_s && distance_at_tr_m_ < 0.0) distance_at_tr_m_ = d;
  if (std::fabs(t - rv_.tr_abs_s) > eps_s_) return;
  if (min_in_window_m_ < 0.0 || d < min_in_window_m_) min_in_window_m_ = d;
  if (inside && collisions_ == 0 && met_time_s_ < 0.0) {
    met_time_s_ = t;
    leader_at_met_m_ = leader_m_;
  }
}

void TruthMonitor::observe(double t, double dt, const sim::VehiclePose& pose, const Eigen::Vector3d& leader_m,
                           const Rendezvous& rv, mission::MissionState state) {
  if (state == mission::MissionState::Met && firmware_met_s_ < 0.0) firmware_met_s_ = t;
  // Current use over the transit (truth): through-water and over-ground distance, and the
  // current's component along the ground track, integrated over the frames in transit.
  if (state == mission::MissionState::Transit) {
    const Eigen::Vector3d c = w_.current_at(pose.position_m.x(), pose.position_m.y(), pose.position_m.z());
    const Eigen::Vector2d g = pose.ground_velocity_mps.head<2>();
    const double gs = g.norm();
    transit_s_ += dt;
    water_m_ += pose.water_speed_mps * dt;
    ground_m_ += gs * dt;
    if (gs > 1e-6) along_integral_m_ += c.head<2>().dot(g / gs) * dt;
  }
  // Truth clearances: the follower against the coast and every obstacle's physical sphere.
  coast_m_ =
      w_.truth_coast->clearance_m(static_cast<float>(pose.position_m.x()), static_cast<float>(pose.position_m.y()));
  min_coast_m_ = std::min(min_coast_m_, coast_m_);
  if (coast_m_ < 0.0 && !on_land_) contact(t, "coast", 0, 0.0);
  on_land_ = coast_m_ < 0.0;
  for (std::size_t i = 0; i < w_.obstacles->size(); ++i) {
    const TruthObstacle& o = (*w_.obstacles)[i];
    const double d = (pose.position_m - o.position_m).norm() - o.nominal_radius_m;
    min_per_obstacle_m_[i] = std::min(min_per_obstacle_m_[i], d);
    min_obstacle_m_ = std::min(min_obstacle_m_, d);
    if (d < 0.0 && !touching_[i]) {
      contact(t, "obstacle", o.id, -d);
      log_.event("truth", {{"type", "collision"}, {"obstacle", o.id}, {"depth_m", -d}});
    }
    touching_[i] = d < 0.0;
  }
  observe_point(t, pose, leader_m, rv);
}

bool TruthMonitor::over(double t, mission::MissionState state, bool has_request, bool settled) {
  if (stop_at_s_ >= 0.0) return t >= stop_at_s_;
  if (state == mission::MissionState::Met) {
    stop_at_s_ = t + 10.0;
  } else if (state == mission::MissionState::Failsafe && t > rv_.tr_abs_s + eps_s_) {
    stop_at_s_ = t + 10.0;
  } else if (state == mission::MissionState::Loiter && has_request && settled) {
    stop_at_s_ = t + 30.0;  // cancelled and delivered: nothing more will happen
  }
  return false;
}

namespace {
// The firmware's own claim, from its final state (its navigation estimate decided "met").
std::string firmware_claim(mission::MissionState final_state, double met_s, double tr_s, double eps_s, bool cancelled) {
  if (final_state == mission::MissionState::Met) return std::fabs(met_s - tr_s) <= eps_s ? "met" : "met_late";
  if (final_state == mission::MissionState::Failsafe) return "failsafe";
  return cancelled ? "cancelled" : "timeout";
}
}  // namespace

void TruthMonitor::verdict(RunSummary& sum, mission::MissionState final_state) const {
  sum.min_coast_clearance_m = min_coast_m_;
  sum.min_obstacle_clearance_m = min_obstacle_m_;
  sum.min_clearance_per_obstacle_m = min_per_obstacle_m_;
  sum.collisions = collisions_;
  sum.transit_s = transit_s_;
  sum.water_distance_m = water_m_;
  sum.ground_distance_m = ground_m_;
  if (transit_s_ > 0.0) sum.along_track_current_mps = along_integral_m_ / transit_s_;
  double heard_s = -1.0;
  for (const auto& e : log_.events()) {
    if (e.value("source", "") != "follower") continue;
    const std::string type = e.value("type", "");
    if (type == mission::to_string(mission::MissionEventType::CancelSent) && sum.cancel_reason.empty())
      sum.cancel_reason = e.value(mission::CancelCauseKeys::kReason.name, "");
    if (type == mission::to_string(mission::MissionEventType::RequestReceived) && heard_s < 0.0)
      heard_s = e.value("time_s", -1.0);
  }
  sum.tr_abs_s = rv_.tr_abs_s;
  sum.eps_s = eps_s_;
  sum.met_time_s = met_time_s_;
  sum.truth = {arrival_time_s_,  distance_at_tr_m_, distance_m_, met_time_s_ >= 0.0 ? leader_at_met_m_ : leader_m_,
               min_in_window_m_, contacts_};
  if (arrival_time_s_ >= 0.0) {
    sum.tf_s = arrival_time_s_ - request_time_s_;
    sum.arrival_error_s = arrival_time_s_ - rv_.tr_abs_s;
  }
  const bool cancelled = !sum.cancel_reason.empty();
  sum.firmware = {firmware_claim(final_state, firmware_met_s_, rv_.tr_abs_s, eps_s_, cancelled), firmware_met_s_,
                  mission::to_string(final_state), heard_s};
  // The verdict is truth's; the firmware's state only names how a run that did not meet ended.
  if (sum.collisions > 0)
    sum.outcome = "collision";
  else if (met_time_s_ >= 0.0)
    sum.outcome = "met";
  else if (final_state == mission::MissionState::Failsafe)
    sum.outcome = "failsafe";
  else if (cancelled)
    sum.outcome = "cancelled";
  else if (arrival_time_s_ > rv_.tr_abs_s + eps_s_)
    sum.outcome = "met_late";
  else if (final_state == mission::MissionState::Met)
    sum.outcome = "missed";  // the firmware believed it met; truth was never within the radius in the window
  else
    sum.outcome = "timeout";
  sum.success = sum.outcome == "met";
  sum.verdict_disagrees = sum.success != (sum.firmware.outcome == "met");
}

}  // namespace rdv::sil::run
