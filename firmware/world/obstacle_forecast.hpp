// world/obstacle_forecast.hpp — what the planner needs of one tracked obstacle: a sphere moving
// with constant velocity whose position uncertainty grows while it is unobserved
// (paper Eq. 16-18; MODEL.md: collision boundary = radius + 2 sigma).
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

  // Predicted centre at mission time t_s (constant-velocity model).
  Vec3f centre_at(float t_s) const { return position_m + velocity_mps * (t_s - t0_s); }
  // 2-sigma collision boundary at t_s: radius + 2 sqrt(sigma0^2 + q (t - t0)).
  float boundary_at(float t_s) const {
    const float dt = t_s > t0_s ? t_s - t0_s : 0.0f;
    return radius_m + 2.0f * fm::sqrtf(sigma0_m * sigma0_m + sigma_growth_m2_per_s * dt);
  }
};

}  // namespace rdv::world
