// plan/path_check.hpp — what the path being flown breaks on the stretch still ahead of the
// vehicle, besides collisions (issue 14 item 5; docs/planner.md "Online planning and
// re-planning"): a state bound of Eq. 11 (surge, sway, pitch, yaw rate), a segment the current
// makes unflyable, or an arrival after the window closes (Eq. 12). The mission re-plans on any of
// them as it does on a predicted collision (Planner::check_current owns that one: the cost's
// clearance terms already look only ahead).
// Owns: the reading of a sampled path (TrajectoryHistory, the cost's own per-segment states in
// the latest world) against the vehicle's limits. Never: evaluates the cost itself, allocates,
// or reads the clock: the caller gives the samples, where the vehicle is and the time.
#pragma once
#include <cstdint>

#include "firmware/plan/cost.hpp"

namespace rdv::plan {

// The first violation on the path ahead, in path order; Late only when nothing else is broken.
enum class PathBound : std::uint8_t {
  None,
  Surge,      // |u| > u_max (Eq. 11)
  Sway,       // |v| > v_max
  Pitch,      // |theta| > theta_max
  YawRate,    // |r| > r_max (Eq. 5)
  Unflyable,  // the current is too strong to make good the course (docs/model.md)
  Late,       // the predicted arrival is after Tr + eps (Eq. 12); early is not: the vehicle waits
};
const char* to_string(PathBound b);

struct PathAhead {
  PathBound bound = PathBound::None;
  std::uint16_t segment = 0;  // the segment that breaks it (Late: the last)
  float arrival_s = 0.0f;     // predicted mission time at the end (0 when a bound broke first)
};

// `path`: the flown path sampled in the latest world (times from its first sample). The vehicle is
// `from_arc_m` along it (Guidance::along_m) at mission time `now_s`, so it arrives at now_s plus
// the sampled time from there to the end (where it is, not where the plan's schedule puts it).
// `window_end_s`: the mission time the path must arrive by (t0 + Tr + eps of its problem).
// Segments that end before from_arc_m are flown and not looked at.
PathAhead check_path_ahead(const TrajectoryHistory& path, const VehicleLimits& limits, float from_arc_m, float now_s,
                           float window_end_s);

}  // namespace rdv::plan
