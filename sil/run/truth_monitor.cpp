#include "sil/run/truth_monitor.hpp"

#include <algorithm>
#include <cmath>

#include "firmware/mission/event_names.hpp"

namespace rdv::sil::run {

TruthMonitor::TruthMonitor(const World& w, const Scenario& s, RunLog& log)
    : w_(w),
      log_(log),
      request_time_s_(s.rendezvous.request_time_s),
      tr_abs_s_(w.tr_abs_s),
      eps_s_(s.rendezvous.eps_s),
      min_per_obstacle_m_(w.obstacles->size(), 1e9),
      touching_(w.obstacles->size(), false) {}

void TruthMonitor::observe(double dt, const sim::VehiclePose& pose, mission::MissionState state) {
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
  if (coast_m_ < 0.0 && !on_land_) ++collisions_;
  on_land_ = coast_m_ < 0.0;
  for (std::size_t i = 0; i < w_.obstacles->size(); ++i) {
    const TruthObstacle& o = (*w_.obstacles)[i];
    const double d = (pose.position_m - o.position_m).norm() - o.nominal_radius_m;
    min_per_obstacle_m_[i] = std::min(min_per_obstacle_m_[i], d);
    min_obstacle_m_ = std::min(min_obstacle_m_, d);
    if (d < 0.0 && !touching_[i]) {
      ++collisions_;
      log_.event("truth", {{"type", "collision"}, {"obstacle", o.id}, {"depth_m", -d}});
    }
    touching_[i] = d < 0.0;
  }
}

bool TruthMonitor::over(double t, mission::MissionState state, bool has_request, bool settled) {
  if (stop_at_s_ >= 0.0) return t >= stop_at_s_;
  if (state == mission::MissionState::Met) {
    met_time_s_ = t;
    stop_at_s_ = t + 10.0;
  } else if (state == mission::MissionState::Failsafe && t > tr_abs_s_ + eps_s_) {
    stop_at_s_ = t + 10.0;
  } else if (state == mission::MissionState::Loiter && has_request && settled) {
    stop_at_s_ = t + 30.0;  // cancelled and delivered: nothing more will happen
  }
  return false;
}

void TruthMonitor::verdict(RunSummary& sum, mission::MissionState final_state) const {
  sum.min_coast_clearance_m = min_coast_m_;
  sum.min_obstacle_clearance_m = min_obstacle_m_;
  sum.min_clearance_per_obstacle_m = min_per_obstacle_m_;
  sum.collisions = collisions_;
  sum.transit_s = transit_s_;
  sum.water_distance_m = water_m_;
  sum.ground_distance_m = ground_m_;
  if (transit_s_ > 0.0) sum.along_track_current_mps = along_integral_m_ / transit_s_;
  sum.met_time_s = met_time_s_;
  for (const auto& e : log_.events()) {
    if (e.value("source", "") == "follower" &&
        e.value("type", "") == mission::to_string(mission::MissionEventType::CancelSent) && sum.cancel_reason.empty())
      sum.cancel_reason = e.value(mission::CancelCauseKeys::kReason.name, "");
  }
  sum.tr_abs_s = tr_abs_s_;
  sum.eps_s = eps_s_;
  if (sum.met_time_s >= 0.0) {
    sum.arrival_error_s = sum.met_time_s - tr_abs_s_;
    sum.tf_s = sum.met_time_s - request_time_s_;
  }
  const bool in_window = sum.met_time_s >= 0.0 && std::fabs(sum.arrival_error_s) <= eps_s_;
  if (sum.collisions > 0)
    sum.outcome = "collision";
  else if (final_state == mission::MissionState::Met)
    sum.outcome = in_window ? "met" : "met_late";
  else if (final_state == mission::MissionState::Failsafe)
    sum.outcome = "failsafe";
  else if (!sum.cancel_reason.empty())
    sum.outcome = "cancelled";
  else
    sum.outcome = "timeout";
  sum.success = sum.outcome == "met";
}

}  // namespace rdv::sil::run
