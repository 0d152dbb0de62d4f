// mission/guidance.hpp — turns the accepted path (or a loiter circle, or a hold point) into
// autopilot setpoints: look-ahead on the sampled spline and crab compensation for the
// estimated current, so the ground track follows the path the planner costed.
// Owns: a copy of the path samples being followed and the guidance state (progress, cross-track
// error). Never: allocates, plans, or commands anything but heading, speed and depth.
#pragma once
#include <cstdint>

#include "firmware/core/capacity.hpp"
#include "firmware/core/math.hpp"
#include "firmware/plan/cost.hpp"
#include "firmware/world/current_field.hpp"
#include "hal/types.hpp"

namespace rdv::mission {

enum class GuidanceMode : std::uint8_t { Idle, Loiter, FollowPath, Hold };
const char* to_string(GuidanceMode m);

struct GuidanceConfig {
  float lookahead_m = 60.0f;  // carrot distance along the path
  float speed_mps = 2.5f;     // water speed (paper: constant thrust)
  float loiter_lookahead_rad = 0.5f;
  // The holding circle at a point. With the navigator's error (the SIL's: 3 m sigma, at most 10 m)
  // the vehicle must stay inside Mission's 30 m arrive radius in truth: 15 + 10 < 30. At 25 m a
  // long hold at the point (the receding horizon arrives early and waits) drifted 31-34 m from it
  // in truth while the firmware, by its own estimate inside 30 m, declared met (3 of 72 runs of
  // the long-mission set, docs/mission.md "Waiting"). 15 m at 2.5 m/s is a 9.5 deg/s turn, inside
  // the 15 deg/s yaw-rate limit.
  float hold_radius_m = 15.0f;
};

class Guidance {
 public:
  void configure(const GuidanceConfig& c) { config_ = c; }
  // Follows a sampled path (positions at increasing times), starting from its first sample.
  void follow(const plan::TrajectoryHistory& path);
  void loiter(const Vec3f& centre_m, float radius_m);
  void hold(const Vec3f& point_m);
  // One guidance update from the navigation estimate; `current` may be null (still water).
  hal::AutopilotSetpoint update(const hal::NavEstimate& nav, const world::CurrentField* current);

  GuidanceMode mode() const { return mode_; }
  float cross_track_m() const { return cross_track_m_; }
  // Fraction of the path's length already passed (FollowPath), 0..1.
  float progress() const { return progress_; }
  float remaining_m() const { return remaining_m_; }
  // How far along the followed path the vehicle is (its nearest point), m.
  float along_m() const { return count_ > 0 ? arc_[count_ - 1] - remaining_m_ : 0.0f; }
  const Vec3f& target_m() const { return target_m_; }
  const Vec3f& loiter_centre_m() const { return centre_m_; }  // of the circle being loitered
  float hold_radius_m() const { return config_.hold_radius_m; }
  float speed_mps() const { return config_.speed_mps; }

 private:
  // Heading that makes good the ground direction `dir` (unit, horizontal) against current c.
  float crab_heading(const Vec3f& dir, const Vec3f& c) const;

  GuidanceConfig config_{};
  GuidanceMode mode_ = GuidanceMode::Idle;
  Vec3f path_[cap::kMaxSamples];
  float arc_[cap::kMaxSamples] = {};
  std::uint16_t count_ = 0;
  std::uint16_t segment_ = 0;  // segment nearest to the vehicle (search starts here)
  Vec3f centre_m_ = Vec3f::Zero();
  float radius_m_ = 0.0f;
  Vec3f target_m_ = Vec3f::Zero();
  float cross_track_m_ = 0.0f;
  float progress_ = 0.0f;
  float remaining_m_ = 0.0f;
};

}  // namespace rdv::mission
