// tests/world_obstacles/obstacle_scene.hpp — test-side sonar: turns a true NED obstacle centre into
// the contact a forward-looking sonar would report, by the inverse geometry written out
// independently of the tracker (NED -> yaw^T -> pitch^T -> range/bearing/elevation).
#pragma once
#include <cmath>
#include <cstdint>

#include "firmware/core/math.hpp"
#include "firmware/core/rng.hpp"
#include "hal/types.hpp"

namespace rdv::test {

struct SonarNoise {
  double range_sigma_m = 1.0;
  double bearing_sigma_rad = 0.01;
  double elevation_sigma_rad = 0.01;
  double radius_sigma_m = 0.5;
};

inline hal::NavEstimate nav_at(double n, double e, double d, float heading, float pitch, hal::TimeUs t_us,
                               float sigma_m = 0.0f) {
  hal::NavEstimate nav;
  nav.time_us = t_us;
  nav.north_m = n;
  nav.east_m = e;
  nav.depth_m = d;
  nav.heading_rad = heading;
  nav.pitch_rad = pitch;
  nav.position_sigma_m = sigma_m;
  nav.valid = true;
  return nav;
}

// Exact (noise-free when rng == nullptr) contact of a target centre seen from nav.
inline hal::SonarContact contact_for(const Vec3d& target, const hal::NavEstimate& nav, double radius_m,
                                     Pcg32* rng = nullptr, const SonarNoise& noise = {}) {
  const double rn = target.x() - nav.north_m, re = target.y() - nav.east_m, rd = target.z() - nav.depth_m;
  const double cy = std::cos(static_cast<double>(nav.heading_rad)), sy = std::sin(static_cast<double>(nav.heading_rad));
  const double cp = std::cos(static_cast<double>(nav.pitch_rad)), sp = std::sin(static_cast<double>(nav.pitch_rad));
  const double x1 = cy * rn + sy * re, y1 = -sy * rn + cy * re, z1 = rd;  // undo yaw
  const double xb = cp * x1 - sp * z1, yb = y1, zb = sp * x1 + cp * z1;   // undo pitch (nose up +)
  double range = std::sqrt(xb * xb + yb * yb + zb * zb);
  double bearing = std::atan2(yb, xb);
  double elevation = std::atan2(-zb, std::hypot(xb, yb));
  double radius = radius_m;
  if (rng != nullptr) {
    range += rng->normal(0.0, noise.range_sigma_m);
    bearing += rng->normal(0.0, noise.bearing_sigma_rad);
    elevation += rng->normal(0.0, noise.elevation_sigma_rad);
    radius += rng->normal(0.0, noise.radius_sigma_m);
  }
  hal::SonarContact c;
  c.range_m = static_cast<float>(range);
  c.bearing_rad = static_cast<float>(bearing);
  c.elevation_rad = static_cast<float>(elevation);
  c.radius_m = static_cast<float>(radius < 0.0 ? 0.0 : radius);
  return c;
}

inline hal::TimeUs us(double t_s) { return static_cast<hal::TimeUs>(std::llround(t_s * 1e6)); }

}  // namespace rdv::test
