#include "firmware/mission/guidance.hpp"

#include <cmath>

#include "firmware/core/fmath.hpp"

namespace rdv::mission {

const char* to_string(GuidanceMode m) {
  switch (m) {
    case GuidanceMode::Idle: return "idle";
    case GuidanceMode::Loiter: return "loiter";
    case GuidanceMode::FollowPath: return "follow";
    case GuidanceMode::Hold: return "hold";
  }
  return "?";
}

void Guidance::follow(const plan::TrajectoryHistory& path) {
  count_ = path.samples > cap::kMaxSamples ? static_cast<std::uint16_t>(cap::kMaxSamples) : path.samples;
  if (count_ < 2) {
    mode_ = GuidanceMode::Idle;
    return;
  }
  arc_[0] = 0.0f;
  path_[0] = path.position_m[0];
  for (std::uint16_t k = 1; k < count_; ++k) {
    path_[k] = path.position_m[k];
    arc_[k] = arc_[k - 1] + (path_[k] - path_[k - 1]).norm();
  }
  segment_ = 0;
  progress_ = 0.0f;
  remaining_m_ = arc_[count_ - 1];
  mode_ = GuidanceMode::FollowPath;
}

void Guidance::loiter(const Vec3f& centre_m, float radius_m) {
  centre_m_ = centre_m;
  radius_m_ = radius_m > 1.0f ? radius_m : 1.0f;
  mode_ = GuidanceMode::Loiter;
}

void Guidance::hold(const Vec3f& point_m) {
  centre_m_ = point_m;
  radius_m_ = config_.hold_radius_m;
  mode_ = GuidanceMode::Hold;
}

float Guidance::crab_heading(const Vec3f& dir, const Vec3f& c) const {
  // The same crab triangle as the cost (docs/model.md): ground speed s along dir solves
  // |s dir - c| = V; the heading is the direction of the water velocity s dir - c.
  const float v = config_.speed_mps;
  const float cpar = c.x() * dir.x() + c.y() * dir.y();
  const float cx = c.x() - cpar * dir.x(), cy = c.y() - cpar * dir.y();
  const float disc = v * v - (cx * cx + cy * cy);
  if (disc <= 0.0f) {
    // Too strong to make good the course: head straight into the cross component, the best
    // one can do, and let the re-planner find another way.
    return fm::atan2_fast(-cy, -cx);
  }
  const float s = cpar + fm::sqrtf(disc);
  return fm::atan2_fast(s * dir.y() - c.y(), s * dir.x() - c.x());
}

hal::AutopilotSetpoint Guidance::update(const hal::NavEstimate& nav, const world::CurrentField* current) {
  hal::AutopilotSetpoint sp;
  sp.time_us = nav.time_us;
  sp.speed_mps = config_.speed_mps;
  const Vec3f pos(static_cast<float>(nav.north_m), static_cast<float>(nav.east_m), static_cast<float>(nav.depth_m));
  const Vec3f c = (current != nullptr && current->ready()) ? current->sample(pos.x(), pos.y(), pos.z()) : Vec3f::Zero();
  sp.heading_rad = nav.heading_rad;
  sp.depth_m = pos.z();

  if (mode_ == GuidanceMode::FollowPath) {
    // Nearest segment, searched forward from the last one (the path is flown in order).
    float best = 1e30f;
    std::uint16_t best_k = segment_;
    float best_along = 0.0f;
    const std::uint16_t last = static_cast<std::uint16_t>(count_ - 1);
    for (std::uint16_t k = segment_; k < last; ++k) {
      const Vec3f ab = path_[k + 1] - path_[k];
      const float l2 = ab.squaredNorm();
      float f = l2 > 0.0f ? (pos - path_[k]).dot(ab) / l2 : 0.0f;
      f = f < 0.0f ? 0.0f : (f > 1.0f ? 1.0f : f);
      const float d = (path_[k] + f * ab - pos).squaredNorm();
      if (d < best) {
        best = d;
        best_k = k;
        best_along = arc_[k] + f * fm::sqrtf(l2);
      }
      if (k > segment_ + 16 && d > 4.0f * best) break;  // well past the nearest point
    }
    segment_ = best_k;
    cross_track_m_ = fm::sqrtf(best);
    const float total = arc_[last];
    progress_ = total > 0.0f ? best_along / total : 1.0f;
    remaining_m_ = total - best_along;
    // Carrot: the point `lookahead` further along the path (the end when past it).
    const float want = best_along + config_.lookahead_m;
    std::uint16_t k = best_k;
    while (k < last - 1 && arc_[k + 1] < want) ++k;
    const float seg = arc_[k + 1] - arc_[k];
    float f = seg > 0.0f ? (want - arc_[k]) / seg : 1.0f;
    f = f < 0.0f ? 0.0f : (f > 1.0f ? 1.0f : f);
    target_m_ = path_[k] + f * (path_[k + 1] - path_[k]);
    sp.depth_m = target_m_.z();
  } else if (mode_ == GuidanceMode::Loiter || mode_ == GuidanceMode::Hold) {
    // Circle: aim at the point a fixed angle ahead on the circle (clockwise seen from above).
    const float dn = pos.x() - centre_m_.x(), de = pos.y() - centre_m_.y();
    const float ang = fm::atan2_fast(de, dn);
    const float ahead = ang + config_.loiter_lookahead_rad;
    target_m_ =
        Vec3f(centre_m_.x() + radius_m_ * fm::cosf(ahead), centre_m_.y() + radius_m_ * fm::sinf(ahead), centre_m_.z());
    cross_track_m_ = std::fabs(fm::sqrtf(dn * dn + de * de) - radius_m_);
    sp.depth_m = centre_m_.z();
  } else {
    return sp;  // Idle: keep heading and depth
  }
  const float dn = target_m_.x() - pos.x(), de = target_m_.y() - pos.y();
  const float dist = fm::sqrtf(dn * dn + de * de);
  if (dist > 1e-3f) {
    const Vec3f dir(dn / dist, de / dist, 0.0f);
    sp.heading_rad = fm::wrap_pif(crab_heading(dir, c));
  }
  return sp;
}

}  // namespace rdv::mission
