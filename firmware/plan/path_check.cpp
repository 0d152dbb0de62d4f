// plan/path_check.cpp — see path_check.hpp.
#include "firmware/plan/path_check.hpp"

#include <cmath>

namespace rdv::plan {
namespace {

constexpr float kGroundSpeedFloorMps = 0.05f;  // the cost's (cost.cpp): a segment this slow is unflyable

// The cost's test of a bound (cost.cpp excess_sq > 0): max(0, |value| - limit)^2 / limit^2 > 0.
bool breaks(float value, float limit) {
  const float e = std::fabs(value) - limit;
  return e > 0.0f && (e * e) / (limit * limit) > 0.0f;
}

PathBound segment_bound(const TrajectoryHistory& h, const VehicleLimits& lim, std::uint16_t k) {
  if (!(h.ground_speed_mps[k] > kGroundSpeedFloorMps)) return PathBound::Unflyable;
  if (breaks(h.u_mps[k], lim.u_max_mps)) return PathBound::Surge;
  if (breaks(h.v_mps[k], lim.v_max_mps)) return PathBound::Sway;
  if (breaks(h.theta_rad[k], lim.theta_max_rad)) return PathBound::Pitch;
  // r[k] is the turn from segment k - 1 into segment k (Eq. 5); the first segment has none.
  if (k > 0 && breaks(h.r_radps[k], lim.r_max_radps)) return PathBound::YawRate;
  return PathBound::None;
}

}  // namespace

const char* to_string(PathBound b) {
  switch (b) {
    case PathBound::None: return "none";
    case PathBound::Surge: return "surge";
    case PathBound::Sway: return "sway";
    case PathBound::Pitch: return "pitch";
    case PathBound::YawRate: return "yaw_rate";
    case PathBound::Unflyable: return "unflyable";
    case PathBound::Late: return "late";
  }
  return "unknown";
}

PathAhead check_path_ahead(const TrajectoryHistory& path, const VehicleLimits& limits, float from_arc_m, float now_s,
                           float window_end_s) {
  PathAhead out;
  const std::uint16_t n = path.samples;
  if (n < 2) return out;
  float arc = 0.0f;
  float t_here = path.t_s[0];  // the sampled time where the vehicle is
  for (std::uint16_t k = 0; k + 1 < n; ++k) {
    const float len = (path.position_m[k + 1] - path.position_m[k]).norm();
    const float arc_end = arc + len;
    if (arc_end > from_arc_m) {
      if (arc <= from_arc_m) {  // the vehicle is on this segment: time by the fraction flown
        const float f = len > 0.0f ? (from_arc_m - arc) / len : 0.0f;
        t_here = path.t_s[k] + f * (path.t_s[k + 1] - path.t_s[k]);
      }
      const PathBound b = segment_bound(path, limits, k);
      if (b != PathBound::None) {
        out.bound = b;
        out.segment = k;
        return out;
      }
    }
    arc = arc_end;
  }
  if (from_arc_m >= arc) t_here = path.t_s[n - 1];  // at (or past) the end
  out.arrival_s = now_s + (path.t_s[n - 1] - t_here);
  out.segment = static_cast<std::uint16_t>(n - 2);
  if (out.arrival_s > window_end_s) out.bound = PathBound::Late;
  return out;
}

}  // namespace rdv::plan
