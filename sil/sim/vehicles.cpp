// sil/sim/vehicles.cpp — follower dynamics (Eq. 3 + autopilot) and the leader pattern.
#include "sil/sim/vehicles.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "firmware/core/fmath.hpp"

namespace rdv::sil::sim {
namespace {

constexpr double kDegToRad = fm::kPi / 180.0;

bool finite(double x) { return std::isfinite(x); }

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("sil::sim: ") + what);
}

// Exact discretisation of x' = (target - x) / tau over h: the step does not overshoot for any h.
double first_order_gain(double h, double tau) { return 1.0 - fm::exp(-h / tau); }

double clamp_abs(double x, double limit) { return std::clamp(x, -limit, limit); }

}  // namespace

// ---- Follower --------------------------------------------------------------------------------

Follower::Follower(const FollowerParams& p, const FollowerState& s) : params_(p), state_(s) {
  const double positives[] = {p.u_max_mps,
                              p.yaw_rate_max_dps,
                              p.pitch_max_deg,
                              p.pitch_rate_max_dps,
                              p.heading_time_constant_s,
                              p.speed_time_constant_s,
                              p.pitch_time_constant_s,
                              p.depth_lookahead_m,
                              p.max_substep_s};
  for (double v : positives) require(finite(v) && v > 0.0, "follower parameters must be finite and > 0");
  require(finite(p.depth_min_m) && finite(p.depth_max_m) && p.depth_min_m < p.depth_max_m,
          "follower depth range must be finite and non-empty");
  require(s.position_m.allFinite() && finite(s.heading_rad) && finite(s.pitch_rad) && finite(s.water_speed_mps),
          "follower initial state must be finite");
  state_.heading_rad = fm::wrap_pi(s.heading_rad);
  state_.pitch_rad = clamp_abs(s.pitch_rad, p.pitch_max_deg * kDegToRad);
  state_.water_speed_mps = std::clamp(s.water_speed_mps, 0.0, p.u_max_mps);
  // Until the first setpoint the autopilot holds what the vehicle is doing.
  active_.heading_rad = static_cast<float>(state_.heading_rad);
  active_.speed_mps = static_cast<float>(state_.water_speed_mps);
  active_.depth_m = static_cast<float>(std::clamp(s.position_m.z(), p.depth_min_m, p.depth_max_m));
}

VehiclePose Follower::pose() const {
  VehiclePose v;
  v.position_m = state_.position_m;
  v.heading_rad = state_.heading_rad;
  v.pitch_rad = state_.pitch_rad;
  v.water_speed_mps = state_.water_speed_mps;
  v.ground_velocity_mps = state_.ground_velocity_mps;
  return v;
}

void Follower::accept(const hal::AutopilotSetpoint& sp) {
  if (!std::isfinite(sp.heading_rad) || !std::isfinite(sp.speed_mps) || !std::isfinite(sp.depth_m)) {
    ++rejected_;
    return;
  }
  active_ = sp;
  active_.heading_rad = static_cast<float>(fm::wrap_pi(static_cast<double>(sp.heading_rad)));
  active_.speed_mps = static_cast<float>(std::clamp(static_cast<double>(sp.speed_mps), 0.0, params_.u_max_mps));
  active_.depth_m =
      static_cast<float>(std::clamp(static_cast<double>(sp.depth_m), params_.depth_min_m, params_.depth_max_m));
}

void Follower::substep(double h, const Eigen::Vector3d& c) {
  const FollowerParams& p = params_;
  // Heading: first order towards the setpoint along the shorter way, then the yaw-rate limit.
  const double err = fm::wrap_pi(static_cast<double>(active_.heading_rad) - state_.heading_rad);
  const double dpsi =
      clamp_abs(err * first_order_gain(h, p.heading_time_constant_s), p.yaw_rate_max_dps * kDegToRad * h);
  state_.heading_rad = fm::wrap_pi(state_.heading_rad + dpsi);
  state_.yaw_rate_rps = dpsi / h;

  // Surge speed through the water.
  state_.water_speed_mps +=
      (static_cast<double>(active_.speed_mps) - state_.water_speed_mps) * first_order_gain(h, p.speed_time_constant_s);

  // Depth through pitch: nose down (negative pitch) to go deeper (Eq. 3: z' = -u sin(theta)).
  const double theta_max = p.pitch_max_deg * kDegToRad;
  const double depth_err = static_cast<double>(active_.depth_m) - state_.position_m.z();
  const double theta_cmd = clamp_abs(fm::atan2(-depth_err, p.depth_lookahead_m), theta_max);
  const double dtheta = clamp_abs((theta_cmd - state_.pitch_rad) * first_order_gain(h, p.pitch_time_constant_s),
                                  p.pitch_rate_max_dps * kDegToRad * h);
  state_.pitch_rad = clamp_abs(state_.pitch_rad + dtheta, theta_max);

  // Eq. 3 with the water-referenced velocity along the body x axis, plus the true current.
  const double u = state_.water_speed_mps;
  const double cp = fm::cos(state_.pitch_rad), sp = fm::sin(state_.pitch_rad);
  const double ch = fm::cos(state_.heading_rad), sh = fm::sin(state_.heading_rad);
  const Eigen::Vector3d g(u * ch * cp + c.x(), u * sh * cp + c.y(), -u * sp + c.z());
  state_.ground_velocity_mps = g;
  state_.position_m += g * h;
  if (state_.position_m.z() < 0.0) state_.position_m.z() = 0.0;  // cannot fly above the surface
}

void Follower::step(double dt_s, const hal::AutopilotSetpoint& sp, const Eigen::Vector3d& current_mps) {
  accept(sp);
  if (!(dt_s > 0.0) || !finite(dt_s)) return;
  const Eigen::Vector3d c = current_mps.allFinite() ? current_mps : Eigen::Vector3d::Zero();
  const int n = std::max(1, static_cast<int>(std::ceil(dt_s / params_.max_substep_s)));
  const double h = dt_s / n;
  for (int i = 0; i < n; ++i) substep(h, c);
}

void Follower::step(double dt_s, double t_s, const hal::AutopilotSetpoint& sp, const CurrentFn& current) {
  accept(sp);
  if (!(dt_s > 0.0) || !finite(dt_s)) return;
  const int n = std::max(1, static_cast<int>(std::ceil(dt_s / params_.max_substep_s)));
  const double h = dt_s / n;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d& x = state_.position_m;
    Eigen::Vector3d c = current ? current(x.x(), x.y(), x.z(), t_s + i * h) : Eigen::Vector3d::Zero();
    if (!c.allFinite()) c.setZero();
    substep(h, c);
  }
}

// ---- Leader ----------------------------------------------------------------------------------

std::vector<Eigen::Vector2d> LeaderParams::rectangle_corners(const Eigen::Vector2d& centre, double length_m,
                                                             double width_m, double course_rad) {
  const Eigen::Vector2d a(fm::cos(course_rad), fm::sin(course_rad));  // along the first leg
  const Eigen::Vector2d b(-a.y(), a.x());                             // to starboard of it (NED)
  const Eigen::Vector2d c0 = centre - 0.5 * length_m * a - 0.5 * width_m * b;
  const Eigen::Vector2d c1 = c0 + length_m * a;
  const Eigen::Vector2d c2 = c1 + width_m * b;
  const Eigen::Vector2d c3 = c2 - length_m * a;
  return {c0, c1, c2, c3};
}

Leader::Leader(const LeaderParams& p) : params_(p) {
  require(p.corners.size() >= 2, "leader pattern needs at least 2 corners");
  require(finite(p.speed_mps) && p.speed_mps > 0.0, "leader speed must be finite and > 0");
  require(finite(p.depth_m) && finite(p.start_offset_m), "leader depth and start offset must be finite");
  double s = 0.0;
  for (std::size_t i = 0; i < p.corners.size(); ++i) {
    require(p.corners[i].allFinite(), "leader corners must be finite");
    leg_start_m_.push_back(s);
    const double len = (p.corners[(i + 1) % p.corners.size()] - p.corners[i]).norm();
    require(len > 0.0, "leader pattern has a zero-length leg");
    s += len;
  }
  perimeter_m_ = s;
}

LeaderState Leader::state_at(double t_s) const {
  double s = std::fmod(params_.start_offset_m + params_.speed_mps * t_s, perimeter_m_);
  if (s < 0.0) s += perimeter_m_;
  // Last leg whose start is <= s (few corners: a linear scan is clearer than a search).
  std::size_t leg = 0;
  for (std::size_t i = 0; i < leg_start_m_.size(); ++i)
    if (leg_start_m_[i] <= s) leg = i;
  const Eigen::Vector2d& a = params_.corners[leg];
  const Eigen::Vector2d& b = params_.corners[(leg + 1) % params_.corners.size()];
  const Eigen::Vector2d d = b - a;
  const double len = d.norm();
  const Eigen::Vector2d unit = d / len;
  const Eigen::Vector2d p = a + (s - leg_start_m_[leg]) * unit;
  LeaderState st;
  st.position_m = Eigen::Vector3d(p.x(), p.y(), params_.depth_m);
  st.course_rad = fm::atan2(unit.y(), unit.x());
  st.speed_mps = params_.speed_mps;
  st.velocity_mps = Eigen::Vector3d(unit.x(), unit.y(), 0.0) * params_.speed_mps;
  st.leg = static_cast<int>(leg);
  return st;
}

VehiclePose Leader::pose_at(double t_s) const {
  const LeaderState st = state_at(t_s);
  VehiclePose v;
  v.position_m = st.position_m;
  v.heading_rad = st.course_rad;
  v.pitch_rad = 0.0;
  v.water_speed_mps = st.speed_mps;
  v.ground_velocity_mps = st.velocity_mps;
  return v;
}

}  // namespace rdv::sil::sim
