// sil/ocean/obstacles_truth.hpp — the truth of the uncertain obstacles (paper Sec. 4.2,
// Eq. 16-18; docs/model.md "Ocean"): quasi-static (fixed centre, uncertainty growing linearly with
// time), moving (random walk, Eq. 17) and dynamic (self-propelled plus current drift, Eq. 18).
// Host-only; the firmware never sees this, only sonar contacts made from it. Every draw comes
// from rdv::Pcg32 streams derived from the group's seed, so a seed gives the same obstacles.
//
// Frame: local NED, metres (x north, y east, z depth down), seconds. Each obstacle is a sphere
// of nominal radius r0 with a 1-sigma position uncertainty sigma(t); the collision boundary the
// scenario intends is r0 + 2 sigma(t) (docs/model.md, the paper's 98 % sphere).
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include "firmware/core/math.hpp"
#include "firmware/core/rng.hpp"

namespace rdv::sil {

enum class ObstacleKind : std::uint8_t { QuasiStatic, Moving, Dynamic };
const char* to_string(ObstacleKind k);

// Where the initial centres are drawn.
enum class ObstaclePlacement : std::uint8_t {
  AlongLeg,       // Eq. 16: on the start-destination segment plus a Gaussian offset (default)
  UniformVolume,  // anywhere in the volume (moving objects "in the operating environment")
};

struct ObstacleTruthParams {
  ObstacleKind kind = ObstacleKind::QuasiStatic;
  int count = 5;
  double radius_min_m = 20.0;  // nominal radius r0 ~ U(min, max)
  double radius_max_m = 60.0;

  // Placement (Eq. 16: Theta_p in [(x_s,y_s,z_s), (x_d,y_d,z_d)] - Theta_r, Theta_p ~ N(0, sigma1)
  // read as: a uniform point of the leg shortened by r0 at each end, plus N(0, sigma1) offsets).
  ObstaclePlacement placement = ObstaclePlacement::AlongLeg;
  Vec3d start_m = Vec3d(500.0, 500.0, 100.0);
  Vec3d destination_m = Vec3d(3000.0, 3000.0, 100.0);
  double lateral_sigma_m = 250.0;                  // sigma1, horizontal offset (north and east)
  double depth_sigma_m = 20.0;                     // sigma1, depth offset
  double keep_clear_m = 50.0;                      // no boundary r0 + 2 sigma0 closer than this to start or destination
  double north_min_m = 0.0, north_max_m = 3500.0;  // the operating volume; centres stay inside
  double east_min_m = 0.0, east_max_m = 3500.0;
  double depth_min_m = 0.0, depth_max_m = 1000.0;

  // Uncertainty. Eq. 16: Theta_Ur ~ U(0, sigma2) is the initial 1-sigma of each obstacle.
  double sigma0_max_m = 5.0;  // sigma2
  // Quasi-static: sigma(t) = sigma0 + sigma_rate * t (the paper's "linearly propagated").
  double sigma_rate_mps = 0.02;

  // Moving (Eq. 17): every step_period_s, each horizontal axis steps +-U(step_min, step_max)
  // (random sign). Per-axis step: mean 0, variance (a^2 + a b + b^2) / 3 with a, b = min, max.
  // Depth steps by vertical_step_scale times a horizontal-like draw (0 = stays at its depth).
  // Quasi-static obstacles redraw their apparent radius on the same period.
  double step_period_s = 4.0;
  double step_min_m = 0.5;
  double step_max_m = 2.0;
  double vertical_step_scale = 0.0;

  // Dynamic (Eq. 18): horizontal self-propulsion speed ~ U(min, max) on a uniform course, plus
  // drift_gain times the water current at the obstacle (1 = carried fully by the water), plus
  // white position noise N(0, dyn_noise_m2_per_s * h) per horizontal axis each sub-step h.
  double speed_min_mps = 0.2;
  double speed_max_mps = 0.8;
  double drift_gain = 1.0;
  double dyn_noise_m2_per_s = 0.01;
  double max_substep_s = 1.0;  // midpoint integration step limit
  // Radius update of Eq. 18 (B1-B3, docs/ocean-obstacles.md "Dynamic"): the 1-sigma grows by
  // drift_sigma_per_m times the distance the current has carried the obstacle (U_R^C = the drift
  // speed |drift_gain * c|), on top of the random-walk part; with it > 0 the apparent radius is
  // also redrawn every step_period_s as N(r0, sigma(t)) clamped to [r0 / 2, r0 + 2 sigma(t)].
  // 0 (the default) = no radius update.
  double drift_sigma_per_m = 0.0;

  std::uint64_t seed = 1;
};

struct TruthObstacle {
  int id = 0;
  ObstacleKind kind = ObstacleKind::QuasiStatic;
  Vec3d position_m = Vec3d::Zero();          // centre now
  Vec3d initial_position_m = Vec3d::Zero();  // centre at t = 0
  Vec3d self_velocity_mps = Vec3d::Zero();   // dynamic: propulsion (water-relative)
  Vec3d velocity_mps = Vec3d::Zero();        // dynamic: ground velocity at the last sub-step
  double nominal_radius_m = 0.0;             // r0
  double radius_m = 0.0;                     // apparent radius now (quasi-static: uncertain)
  double sigma0_m = 0.0;                     // 1-sigma at t = 0
  double sigma_m = 0.0;                      // 1-sigma now
  double drift_m = 0.0;                      // dynamic: distance the current has carried it, int |gain c| dt
  long steps = 0;                            // random-walk / radius draws applied
  // The collision boundary the scenario intends: r0 + 2 sigma(t).
  double boundary_m() const { return nominal_radius_m + 2.0 * sigma_m; }
};

// Water current at a local NED position: (north, east, down) in m/s.
using CurrentFn = std::function<Vec3d(double north_m, double east_m, double depth_m)>;

class ObstacleTruth {
 public:
  ObstacleTruth() = default;
  // Draws the obstacles of one group (see add). Throws std::invalid_argument on bad parameters.
  explicit ObstacleTruth(const ObstacleTruthParams& params);
  explicit ObstacleTruth(const std::vector<ObstacleTruthParams>& groups);

  // Adds a group drawn from params.seed (streams per kind and index, so groups of different
  // kinds with one seed differ). Only at t = 0. Throws std::invalid_argument.
  void add(const ObstacleTruthParams& params);

  // Advances time by dt_s >= 0: quasi-static radius draws and moving random-walk steps happen at
  // multiples of their step_period_s; dynamic obstacles integrate self-propulsion plus
  // drift_gain * current(position) (zero current when current is empty). Centres stay in the
  // volume (reflected at its walls).
  void advance(double dt_s, const CurrentFn& current = {});

  double time_s() const { return time_s_; }
  std::size_t size() const { return obstacles_.size(); }
  const std::vector<TruthObstacle>& obstacles() const { return obstacles_; }
  const TruthObstacle& operator[](std::size_t i) const { return obstacles_[i]; }

  std::vector<Vec3d> positions() const;
  std::vector<double> radii() const;       // apparent radius now
  std::vector<double> sigmas() const;      // 1-sigma now
  std::vector<double> boundaries() const;  // r0 + 2 sigma now

  // The intended 1-sigma of obstacle i at time t_s >= 0 (closed form, for tests and plots):
  //   quasi-static sigma0 + rate t; moving sqrt(sigma0^2 + var_step t / T);
  //   dynamic sqrt(sigma0^2 + q t) + drift_sigma_per_m * D, D = drift_m so far (the current along
  //   the way has no closed form, so this is exact at t = time_s() only).
  double sigma_at(std::size_t i, double t_s) const;
  // Per-axis variance of one moving step: (a^2 + a b + b^2) / 3.
  static double step_variance(double step_min_m, double step_max_m);

 private:
  struct Entry {
    ObstacleTruthParams params;
    Pcg32 motion;
  };
  void step_event(TruthObstacle& o, Entry& e);
  template <typename Drift>
  void advance_dynamic(TruthObstacle& o, Entry& e, double dt_s, const Drift& drift) const;
  void radius_events(std::size_t i, double t1);
  void keep_inside(TruthObstacle& o, const ObstacleTruthParams& p) const;

  std::vector<TruthObstacle> obstacles_;
  std::vector<Entry> entries_;  // one per obstacle
  std::vector<int> group_of_;
  int groups_ = 0;
  double time_s_ = 0.0;
};

}  // namespace rdv::sil
