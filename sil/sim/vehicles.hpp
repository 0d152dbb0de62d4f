// sil/sim/vehicles.hpp — the true motion of the two vehicles in the SIL (paper Sec. 2, docs/model.md
// "Vehicle and path kinematics", "Rendezvous"): the follower flown by a simple autopilot through
// the true current (Eq. 3), and the leader on its rectangular pattern (closed form in time).
// Host-only truth. Never: read the firmware's estimates, a clock, or any random generator.
#pragma once
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "hal/types.hpp"
#include "sil/sim/truth.hpp"

namespace rdv::sil::sim {

// The follower's low-level autopilot and its limits. Rate limits are docs/model.md's state bounds
// (Eq. 11 defaults); the time constants are those of a small AUV (a few seconds).
struct FollowerParams {
  double u_max_mps = 3.5;                // docs/model.md u_max: commanded water speed is clamped to it
  double yaw_rate_max_dps = 15.0;        // docs/model.md r_max
  double pitch_max_deg = 20.0;           // docs/model.md theta_max
  double pitch_rate_max_dps = 10.0;      // elevator authority
  double heading_time_constant_s = 2.0;  // first-order heading response (before the rate limit)
  double speed_time_constant_s = 3.0;    // first-order surge response
  double pitch_time_constant_s = 1.5;    // first-order pitch response to the pitch command
  // Depth by pitch: pitch command = -atan(depth error / lookahead), clamped to pitch_max. A
  // shorter lookahead dives harder; 20 m gives full pitch beyond ~7 m of depth error.
  double depth_lookahead_m = 20.0;
  double depth_min_m = 0.0;  // depth setpoints are clamped to the volume
  double depth_max_m = 1000.0;
  double max_substep_s = 0.05;  // integration step limit inside step()
};

struct FollowerState {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();           // north, east, depth (down)
  double heading_rad = 0.0;                                       // yaw, 0 = north, positive towards east, in (-pi, pi]
  double pitch_rad = 0.0;                                         // positive nose up
  double water_speed_mps = 0.0;                                   // surge u through the water
  double yaw_rate_rps = 0.0;                                      // over the last substep
  Eigen::Vector3d ground_velocity_mps = Eigen::Vector3d::Zero();  // Eq. 3, over the last substep
};

// Follower AUV: kinematics of Eq. 3 with the water-referenced velocity along the body axis
// (v = w = 0 through the water: no sway or heave relative to the water) plus the true current,
//   x' = u cos(psi) cos(theta) + c_n,  y' = u sin(psi) cos(theta) + c_e,  z' = -u sin(theta) + c_d,
// and an autopilot that tracks heading, speed and depth setpoints (hal::AutopilotSetpoint) with
// exact first-order responses, the yaw-rate, pitch and pitch-rate limits, depth through pitch.
class Follower {
 public:
  // Throws std::invalid_argument on non-positive time constants, limits or a bad initial state.
  Follower(const FollowerParams& params, const FollowerState& initial);

  // Advances dt_s >= 0 towards `setpoint` with the current `current_mps` (NED, m/s) held over
  // the step. A setpoint with a non-finite field is ignored (the previous one is kept) and
  // counted; a speed outside [0, u_max] or a depth outside the volume is clamped.
  void step(double dt_s, const hal::AutopilotSetpoint& setpoint, const Eigen::Vector3d& current_mps);
  // The same with the current sampled at every substep's start position and time (t_s = time
  // at the start of the step).
  void step(double dt_s, double t_s, const hal::AutopilotSetpoint& setpoint, const CurrentFn& current);

  const FollowerState& state() const { return state_; }
  VehiclePose pose() const;
  const FollowerParams& params() const { return params_; }
  // The setpoint being tracked (after clamping), and how many were refused as non-finite.
  const hal::AutopilotSetpoint& active_setpoint() const { return active_; }
  std::uint32_t rejected_setpoints() const { return rejected_; }

 private:
  void accept(const hal::AutopilotSetpoint& sp);
  void substep(double h, const Eigen::Vector3d& c);

  FollowerParams params_;
  FollowerState state_;
  hal::AutopilotSetpoint active_{};
  std::uint32_t rejected_ = 0;
};

// Leader AUV: flies a closed polygon (the paper's rectangular rendezvous pattern, Fig. 1) at
// constant speed and depth, over ground (its own navigation holds the track). Position is a
// closed-form function of time: corners are turned instantly (a kinematic approximation).
struct LeaderParams {
  // Corners (north, east) in flight order; the pattern closes from the last back to the first.
  std::vector<Eigen::Vector2d> corners = rectangle_corners(Eigen::Vector2d(2500.0, 2500.0), 800.0, 400.0, 0.0);
  double speed_mps = 1.5;  // over ground
  double depth_m = 50.0;
  double start_offset_m = 0.0;  // distance along the pattern from corners[0] at t = 0

  // A rectangle centred on `centre` whose first leg (length_m) runs along course_rad, then turns
  // to starboard for width_m: c0 -> c1 (course), c1 -> c2 (course + 90 deg), c2 -> c3, c3 -> c0.
  static std::vector<Eigen::Vector2d> rectangle_corners(const Eigen::Vector2d& centre, double length_m, double width_m,
                                                        double course_rad);
};

struct LeaderState {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // north, east, depth
  double course_rad = 0.0;                               // over ground, 0 = north, positive towards east, in (-pi, pi]
  double speed_mps = 0.0;
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
  int leg = 0;  // index of the corner the current leg starts at
};

class Leader {
 public:
  // Throws std::invalid_argument: fewer than 2 corners, a zero-length leg, speed <= 0,
  // non-finite values.
  explicit Leader(const LeaderParams& params);
  LeaderState state_at(double t_s) const;
  VehiclePose pose_at(double t_s) const;
  double perimeter_m() const { return perimeter_m_; }
  double period_s() const { return perimeter_m_ / params_.speed_mps; }
  const LeaderParams& params() const { return params_; }

 private:
  LeaderParams params_;
  std::vector<double> leg_start_m_;  // cumulative distance at each corner
  double perimeter_m_ = 0.0;
};

}  // namespace rdv::sil::sim
