// world/obstacle_forecast.hpp — what the planner needs of one tracked obstacle: a sphere moving
// with constant velocity whose position uncertainty grows while it is unobserved
// (paper Eq. 16-18; docs/model.md: collision boundary = radius + 2 sigma).
// Owns: the prediction formula, shared by the tracker (producer) and the cost (consumer).
// Never: allocates or reads the clock (time is an argument).
#pragma once
#include <cstdint>

#include "firmware/core/fmath.hpp"
#include "firmware/core/math.hpp"

namespace rdv::world {

struct ObstacleForecast {
  std::uint16_t track_id = 0;
  Vec3f position_m = Vec3f::Zero();    // NED at t0_s
  Vec3f velocity_mps = Vec3f::Zero();  // NED, estimated
  float t0_s = 0.0f;                   // mission time of the estimate
  float radius_m = 0.0f;               // physical radius estimate
  float sigma0_m = 0.0f;               // 1-sigma position uncertainty at t0_s
  float sigma_growth_m2_per_s = 0.0f;  // variance growth while unobserved (random walk)
  // Refinements from the tracker's constant-velocity filter (both zero = the plain random walk
  // above): 1-sigma velocity uncertainty at t0_s, and white-acceleration spectral density.
  // sigma_v_mps is the linear growth rate of the 1-sigma: for an obstacle drifting with the water
  // the tracker adds Eq. 18's radius update to it (B1-B3: drift_sigma_per_m times the believed
  // drift speed, ObstacleTracker::drift_forecast); the velocity is then the chord of the
  // current-driven path over the horizon.
  float sigma_v_mps = 0.0f;
  float accel_psd_m2_per_s3 = 0.0f;
  // Receding forecast horizon: beyond t0 + horizon_s the centre and the uncertainty are held at
  // their values there. A constant-velocity forecast of a freshly confirmed track (velocity
  // sigma ~1 m/s) is a sphere kilometres wide 20 minutes out, which would make every path
  // "collide" with it; the near future, where collisions happen, is unchanged, and the forecast
  // slides forward with every sonar update and path check (docs/ocean-obstacles.md).
  float horizon_s = 1.0e9f;

  float elapsed(float t_s) const {
    const float dt = t_s > t0_s ? t_s - t0_s : 0.0f;
    return dt < horizon_s ? dt : horizon_s;
  }

  // Predicted centre at mission time t_s (constant-velocity model).
  Vec3f centre_at(float t_s) const {
    const float dt = t_s < t0_s ? t_s - t0_s : elapsed(t_s);  // before t0: plain extrapolation
    return position_m + velocity_mps * dt;
  }
  // 1-sigma position uncertainty at t_s, dt = t - t0 (clamped at 0):
  //   sigma(dt)^2 = (sigma0 + sigma_v dt)^2 + q dt + a dt^3 / 3.
  // For a constant-velocity Kalman filter whose position and velocity covariances have largest
  // eigenvalues <= sigma0^2 and sigma_v^2, this bounds the predicted variance in every
  // direction (Cauchy-Schwarz on the cross term), so the boundary is conservative.
  float sigma_at(float t_s) const {
    const float dt = elapsed(t_s);
    const float s = sigma0_m + sigma_v_mps * dt;
    return fm::sqrtf(s * s + sigma_growth_m2_per_s * dt + accel_psd_m2_per_s3 * dt * dt * dt / 3.0f);
  }
  // 2-sigma collision boundary at t_s (docs/model.md): radius + 2 sigma(t); with sigma_v and the
  // acceleration term zero this is radius + 2 sqrt(sigma0^2 + q (t - t0)).
  float boundary_at(float t_s) const { return radius_m + 2.0f * sigma_at(t_s); }
};

}  // namespace rdv::world
