#include "sil/run/scenario_check.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include <Eigen/Core>

#include "firmware/core/fmath.hpp"
#include "sil/common/format.hpp"
#include "sil/run/json_fields.hpp"
#include "sil/run/world.hpp"

namespace rdv::sil::run {
namespace {

std::string num(double v) { return general(v, 7); }
std::string at(double north_m, double east_m) { return "(" + num(north_m) + ", " + num(east_m) + ")"; }

// The map the scenario names and its truth coast field (as the run builds them), and the
// operating volume: the map's extent, depth 0 .. depth_max_m (firmware_config in world.cpp).
struct CheckedWorld {
  maps::LoadedMap map;
  std::unique_ptr<world::CoastMap> coast = std::make_unique<world::CoastMap>();  // ~1 MB: never on the stack
  double extent_n = 0.0, extent_e = 0.0;
  // In open water the map's edge is the only coast.
  std::string coast_name() const {
    return map.pgm_path.empty() ? "the edge of the open-water map" : "the coast of " + map.pgm_path;
  }
};

void load(const Scenario& s, CheckedWorld& w) {
  std::string field, reason;
  if (!load_world_map(s, w.map, *w.coast, field, reason)) throw ScenarioError(field, reason);
  w.extent_n = w.map.rows * w.map.meta.cell_m;
  w.extent_e = w.map.cols * w.map.meta.cell_m;
}

// Tr after its request, and a run long enough for the last arrival window (Eq. 12: tf in
// Tr +- eps). eps itself is the reader's range (rendezvous.eps_s >= 1 s).
void check_times(const Scenario& s) {
  const RendezvousSpec& r = s.rendezvous;
  if (!(r.tr_s > 0.0))
    throw ScenarioError("rendezvous.tr_s", "must be > 0 s: Tr counts from the leader's request (request_time_s " +
                                               num(r.request_time_s) + " s), so Tr = " + num(r.tr_s) +
                                               " s is at or before the request");
  double end_s = r.request_time_s + r.tr_s + r.eps_s;
  const char* which = "request_time_s + tr_s + eps_s";
  if (r.new_request_time_s >= 0.0) {
    if (!(r.new_tr_s > 0.0))
      throw ScenarioError("rendezvous.new_tr_s", "must be > 0 s: the moved Tr counts from new_request_time_s (" +
                                                     num(r.new_request_time_s) + " s), so " + num(r.new_tr_s) +
                                                     " s is at or before the request");
    const double moved_end_s = r.new_request_time_s + r.new_tr_s + r.eps_s;
    if (moved_end_s > end_s) {
      end_s = moved_end_s;
      which = "new_request_time_s + new_tr_s + eps_s";
    }
  }
  if (s.duration_s < end_s)
    throw ScenarioError("duration_s", num(s.duration_s) + " s ends before the arrival window closes at Tr + eps = " +
                                          num(end_s) + " s of mission time (" + which + ")");
}

// The follower's start: in the map and the volume, in water, outside the planner's coast margin
// (every path starts there, so a start inside the margin makes every plan infeasible).
void check_start(const Scenario& s, const CheckedWorld& w) {
  const std::array<double, 3>& p = s.follower.start;
  const world::CoastMap& c = *w.coast;
  if (!(p[0] >= 0.0 && p[0] <= w.extent_n && p[1] >= 0.0 && p[1] <= w.extent_e))
    throw ScenarioError("follower.start", at(p[0], p[1]) + " is outside the map (north 0 .. " + num(w.extent_n) +
                                              " m, east 0 .. " + num(w.extent_e) + " m)");
  if (!(p[2] >= 0.0 && p[2] <= s.depth_max_m))
    throw ScenarioError("follower.start", "depth " + num(p[2]) + " m is outside the volume (0 .. depth_max_m " +
                                              num(s.depth_max_m) + " m)");
  const double clear = c.clearance_m(static_cast<float>(p[0]), static_cast<float>(p[1]));
  if (clear <= 0.0)
    throw ScenarioError("follower.start",
                        at(p[0], p[1]) + " is on land (" + fixed(-clear, 1) + " m inside " + w.coast_name() + ")");
  const double margin = s.firmware.planner.weights.coast_margin_m;
  if (clear < margin)
    throw ScenarioError("follower.start", at(p[0], p[1]) + " is " + fixed(clear, 1) +
                                              " m from the coast or the map's edge, inside the planner's coast "
                                              "margin (planner.weights.coast_margin_m " +
                                              num(margin) + " m): no path from it can be feasible");
}

// Whether the segment a-b touches land, by CoastMap's Lipschitz contract: the clearance along
// a-b stays >= (c(a) + c(b) - |b - a|_1) / 2, so a segment with c(a) + c(b) >= |b - a|_1 is in
// water; otherwise it is halved, at most kLandDepth times (to 1 mm on a kilometre leg; at most
// 2^kLandDepth lookups, for a leg that runs along the coast at almost no clearance). A piece
// still not certified then counts as touching land. `where`: a point on land.
constexpr int kLandDepth = 20;
bool touches_land(const world::CoastMap& m, const Eigen::Vector2d& a, const Eigen::Vector2d& b, double ca, double cb,
                  int depth, Eigen::Vector2d& where) {
  if (ca <= 0.0 || cb <= 0.0) {
    where = ca <= 0.0 ? a : b;
    return true;
  }
  const Eigen::Vector2d d = b - a;
  if (ca + cb >= world::CoastMap::lipschitz_length_m(static_cast<float>(d.x()), static_cast<float>(d.y())))
    return false;
  const Eigen::Vector2d mid = 0.5 * (a + b);
  const double cm = m.clearance_m(static_cast<float>(mid.x()), static_cast<float>(mid.y()));
  if (depth == 0 || cm <= 0.0) {
    where = mid;
    return true;
  }
  return touches_land(m, a, mid, ca, cm, depth - 1, where) || touches_land(m, mid, b, cm, cb, depth - 1, where);
}

// The leader's rectangle (the truth it flies, sim::LeaderParams::rectangle_corners): inside the
// map and in water on every leg.
void check_leader(const Scenario& s, const CheckedWorld& w) {
  const LeaderSpec& l = s.leader;
  const std::vector<Eigen::Vector2d> corners = sim::LeaderParams::rectangle_corners(
      Eigen::Vector2d(l.centre_north_m, l.centre_east_m), l.length_m, l.width_m, l.course_deg * fm::kPi / 180.0);
  const std::string pattern = "the pattern (centre " + at(l.centre_north_m, l.centre_east_m) + ", " + num(l.length_m) +
                              " x " + num(l.width_m) + " m, course " + num(l.course_deg) + " deg)";
  for (const Eigen::Vector2d& c : corners)
    if (!(c.x() > 0.0 && c.x() < w.extent_n && c.y() > 0.0 && c.y() < w.extent_e))  // the edge is out
      throw ScenarioError("leader", pattern + " leaves the map at its corner " + at(c.x(), c.y()) + " (north 0 .. " +
                                        num(w.extent_n) + " m, east 0 .. " + num(w.extent_e) + " m)");
  const world::CoastMap& m = *w.coast;
  const auto clearance = [&m](const Eigen::Vector2d& p) {
    return static_cast<double>(m.clearance_m(static_cast<float>(p.x()), static_cast<float>(p.y())));
  };
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const Eigen::Vector2d& a = corners[i];
    const Eigen::Vector2d& b = corners[(i + 1) % corners.size()];
    Eigen::Vector2d where;
    if (touches_land(m, a, b, clearance(a), clearance(b), kLandDepth, where))
      throw ScenarioError("leader",
                          pattern + " crosses land near " + at(where.x(), where.y()) + " (" + w.coast_name() + ")");
  }
}

// What the firmware would refuse a rendezvous point for (Mission::validate): outside the volume,
// or closer to land than its point_clearance_m. Empty: a point it accepts.
std::string point_problem(const Scenario& s, const CheckedWorld& w, const std::array<double, 3>& p,
                          std::string& cancel_reason) {
  if (!(p[0] >= 0.0 && p[0] <= w.extent_n && p[1] >= 0.0 && p[1] <= w.extent_e && p[2] >= 0.0 &&
        p[2] <= s.depth_max_m)) {
    cancel_reason = "point_outside_volume";
    return "(" + num(p[0]) + ", " + num(p[1]) + ", " + num(p[2]) + ") is outside the volume (north 0 .. " +
           num(w.extent_n) + " m, east 0 .. " + num(w.extent_e) + " m, depth 0 .. " + num(s.depth_max_m) + " m)";
  }
  const double clear = w.coast->clearance_m(static_cast<float>(p[0]), static_cast<float>(p[1]));
  const double need = s.firmware.mission.point_clearance_m;
  if (clear >= need) return "";
  cancel_reason = "point_on_land";
  const std::string where = clear <= 0.0 ? " is on land (" + fixed(-clear, 1) + " m inside " + w.coast_name() + ")"
                                         : " is " + fixed(clear, 1) + " m from " + w.coast_name();
  return at(p[0], p[1]) + where + ", closer than the firmware's point clearance of " + num(need) + " m";
}

void check_points(const Scenario& s, const CheckedWorld& w, const std::array<double, 3>& first,
                  std::vector<std::string>& warnings) {
  std::string reason;
  if (const std::string why = point_problem(s, w, first, reason); !why.empty())
    warnings.push_back(s.file + ": " +
                       (s.rendezvous.point ? "rendezvous.point" : "rendezvous.point (default: the leader's corner)") +
                       ": " + why + "; the scenario runs and the follower must cancel with " + reason);
  if (s.rendezvous.new_request_time_s < 0.0) return;
  if (const std::string why = point_problem(s, w, s.rendezvous.new_point, reason); !why.empty())
    throw ScenarioError("rendezvous.new_point",
                        why + ": the follower would cancel the moved rendezvous with " + reason);
}

std::array<double, 3> first_point(const Scenario& s) {
  const double tr_abs_s = s.rendezvous.request_time_s + s.rendezvous.tr_s;
  const sim::Leader leader(phased_leader(s, tr_abs_s));
  return first_rendezvous_point(s, leader, tr_abs_s);
}

}  // namespace

std::array<double, 3> check_world(const Scenario& s, std::vector<std::string>& warnings) {
  check_times(s);
  CheckedWorld w;
  load(s, w);
  check_start(s, w);
  check_leader(s, w);
  const std::array<double, 3> point = first_point(s);
  check_points(s, w, point, warnings);
  (void)place_obstacles(obstacle_groups(s, point, w.extent_n, w.extent_e));
  return point;
}

bool check_obstacle_seeds(const Scenario& s, const std::vector<std::uint64_t>& seeds, std::string& error) {
  if (s.obstacles.empty()) return true;
  std::uint64_t seed = s.seed;
  try {
    CheckedWorld w;
    load(s, w);
    const std::array<double, 3> point = first_point(s);
    for (const std::uint64_t k : seeds) {
      seed = k;
      Scenario r = s;
      reseed(r, k);
      (void)place_obstacles(obstacle_groups(r, point, w.extent_n, w.extent_e));
    }
  } catch (const ScenarioError& e) {
    error = s.file + ": " + e.field_path + ": " + e.why + " (run seed " + std::to_string(seed) + ")";
    return false;
  }
  return true;
}

}  // namespace rdv::sil::run
