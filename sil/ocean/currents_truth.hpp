// sil/ocean/currents_truth.hpp — the truth of the ocean current (paper Eq. 19-22, docs/model.md
// "Ocean"): a sum of Lamb-Oseen vortices per depth plane, planes linked by recursive Gaussian
// noise, a vertical component from Eq. 21 and a Gaussian random walk of the vortex parameters
// every update period (Eq. 22). Host-only; the firmware never sees this, only a gridded forecast
// made from it (currents_grid.hpp) and HADCP cells measured in it.
//
// Frame: local NED, metres; x = north, y = east, z = depth (down). The area is
// [north_min_m, north_min_m + north_size_m] x [east_min_m, east_min_m + east_size_m].
// Velocity: u north, v east, w down, m/s. With x north and y east, Eq. 20 reads
//   u = -G (y - y0) / (2 pi r^2) (1 - exp(-r^2 / l^2)),  v = G (x - x0) / (2 pi r^2) (1 - exp(-r^2 / l^2)),
// so G > 0 turns from north towards east: clockwise seen from above (positive about the down
// axis of NED).
#pragma once
#include <cstdint>
#include <vector>

#include "firmware/core/rng.hpp"

namespace rdv::sil {

struct VortexFieldParams {
  int vortex_count = 50;        // paper Sec. 6: 50 Lamb vortices
  double peak_speed_mps = 1.0;  // the field's largest horizontal speed at t = 0 (docs/model.md)
  double radius_min_m = 200.0;  // vortex radius l, drawn uniformly in [min, max]
  double radius_max_m = 500.0;
  double layer_noise = 0.1;      // relative sigma of the plane-to-plane step (recursive noise)
  int layers = 10;               // depth layers; there are layers + 1 node planes
  double depth_m = 1000.0;       // planes at k * depth_m / layers, k = 0..layers
  double gamma = 0.01;           // Eq. 21 scale of the vertical component
  double update_period_s = 4.0;  // Eq. 22 step every 4 s (paper Sec. 4.3)
  double time_noise = 0.3;       // relative sigma of the Eq. 22 noise (paper range 0.1-0.8)
  double update_rate = 0.05;     // U_R^C of Eq. 22: the fraction of that noise applied per step
  std::uint64_t seed = 1;
  double north_min_m = 0.0;  // the operating area (vortex centres are drawn inside it,
  double east_min_m = 0.0;   // and the peak speed is measured over it)
  double north_size_m = 3500.0;
  double east_size_m = 3500.0;
};

// One Lamb-Oseen vortex: centre S0 = (north, east), radius l, strength (circulation) G.
struct Vortex {
  double north_m = 0.0;
  double east_m = 0.0;
  double radius_m = 1.0;
  double strength_m2ps = 0.0;
};

struct CurrentVelocity {
  double u_mps = 0.0;  // north
  double v_mps = 0.0;  // east
  double w_mps = 0.0;  // down
};

// One vortex's contribution at (north, east): Eq. 20 for (u, v), Eq. 21 (times gamma) for w.
CurrentVelocity lamb_vortex_velocity(const Vortex& vx, double north_m, double east_m, double gamma);

// The radius at which a Lamb-Oseen vortex is fastest, in units of l: the root of
// 1 + 2 s = exp(s), s = (r/l)^2, i.e. r = 1.1209 l; and the speed there in units of G / (2 pi l).
double lamb_peak_radius_factor();
double lamb_peak_speed_factor();

class LambVortexField {
 public:
  // Draws the vortices from params.seed, builds the depth planes and scales every strength so
  // that the horizontal peak speed over the area and all planes at t = 0 equals
  // params.peak_speed_mps. Throws std::invalid_argument on unusable parameters.
  explicit LambVortexField(const VortexFieldParams& params);
  // Explicit planes (planes.size() == params.layers + 1, each with the same number of
  // vortices), used as given: no random draw, no scaling. Eq. 22 steps still use params.seed
  // and move the surface plane, deeper planes keep their offsets from it.
  LambVortexField(const VortexFieldParams& params, const std::vector<std::vector<Vortex>>& planes);

  // Truth velocity; depth is clamped to [0, depth_m] and interpolated linearly between planes.
  CurrentVelocity velocity(double north_m, double east_m, double depth_m) const;
  // The same at one plane (no depth interpolation).
  CurrentVelocity plane_velocity(int plane, double north_m, double east_m) const;

  // Applies the Eq. 22 steps due at t = update_period_s, 2 update_period_s, ... up to t_s; the
  // field is constant between steps. Going back in time replays from t = 0 (deterministic).
  void advance_to(double t_s);
  double time_s() const { return time_s_; }
  long steps_applied() const { return steps_; }

  int plane_count() const { return static_cast<int>(planes_.size()); }
  double plane_depth_m(int plane) const;
  const std::vector<Vortex>& plane(int k) const { return planes_[static_cast<std::size_t>(k)]; }
  const VortexFieldParams& params() const { return params_; }
  // Factor applied to the drawn strengths to meet peak_speed_mps (1 for explicit planes).
  double strength_scale() const { return strength_scale_; }

  // Largest horizontal speed over the area on every plane at the current time: a grid search
  // at l_min / 3 followed by three local refinements around the 6 best nodes.
  double measure_peak_speed() const;

 private:
  void rebuild_planes();
  void step_once();

  VortexFieldParams params_;
  std::vector<Vortex> surface0_;                                       // surface plane at t = 0
  std::vector<Vortex> surface_;                                        // surface plane now
  std::vector<std::vector<Vortex>> offsets_;                           // plane k = plane k-1 + offsets_[k] (k >= 1)
  std::vector<std::vector<Vortex>> planes_;                            // the planes now
  std::vector<double> sigma_pos_m_, sigma_radius_m_, sigma_strength_;  // Eq. 22 sigmas per vortex
  Pcg32 time_rng0_, time_rng_;
  double strength_scale_ = 1.0;
  double radius_floor_m_ = 1.0;
  double time_s_ = 0.0;
  long steps_ = 0;
};

}  // namespace rdv::sil
