#include "firmware/plan/cost.hpp"

#include <cmath>

#include "firmware/core/fmath.hpp"

namespace rdv::plan {
namespace {

constexpr float kGroundSpeedFloorMps = 0.05f;  // MODEL.md: time of an unflyable segment
constexpr float kTinySegmentM = 1e-3f;
constexpr float kBigCost = 1e30f;
constexpr int kCoastSubdivisionDepth = 4;  // 16 sub-segments at most per sample segment
constexpr std::uint16_t kChunk = 8;        // segments per culling chunk (obstacles)
constexpr std::size_t kMaxChunks = (cap::kMaxSamples + kChunk - 2) / kChunk;  // ceil((S - 1) / kChunk)
// Performance only (docs/performance-planner.md): each shortcut below skips work whose result
// is provably an exact 0 contribution, with these safety factors against float rounding.
constexpr float kYawSafety = 0.999f;         // |atan2(c, d)| <= |c| / d: a turn this far inside r_max adds 0
constexpr float kCullPadM = 1.0f;            // whole-path obstacle box test: 1 m looser than the chunk test
constexpr float kClearSkipFactor = 1.0001f;  // squared-distance test of a certainly clear segment

// Box [lo, hi] and the cube of half-side `reach` around c do not meet.
inline bool box_apart(const Vec3f& c, float reach, const Vec3f& lo, const Vec3f& hi) {
  return c.x() + reach < lo.x() || c.x() - reach > hi.x() || c.y() + reach < lo.y() || c.y() - reach > hi.y() ||
         c.z() + reach < lo.z() || c.z() - reach > hi.z();
}
// The 2-sigma boundary of the forecast never shrinks with time when every growth parameter is
// non-negative (each float operation of sigma_at is then monotone), which the culling relies on.
inline bool boundary_monotone(const world::ObstacleForecast& ob) {
  return ob.sigma0_m >= 0.0f && ob.sigma_v_mps >= 0.0f && ob.sigma_growth_m2_per_s >= 0.0f &&
         ob.accel_psd_m2_per_s3 >= 0.0f && ob.horizon_s >= 0.0f;  // the held forecast never shrinks either
}
inline bool finite3(const Vec3f& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }
inline float sq(float v) { return v * v; }
inline float excess_sq(float value, float limit) {  // max(0, |value| - limit)^2 / limit^2
  const float e = std::fabs(value) - limit;
  return e > 0.0f ? (e * e) / (limit * limit) : 0.0f;
}

}  // namespace

Status RendezvousCost::configure(const BSplineBasis& basis, const PlanProblem& problem, const VehicleLimits& limits,
                                 const CostWeights& weights, const WorldView& world) {
  if (basis.control_points() < 3 || basis.samples() < 2) return Status::NotReady;
  if (!finite3(problem.start_m) || !finite3(problem.goal_m) || !std::isfinite(problem.t0_s) ||
      !std::isfinite(problem.time_to_go_s) || !std::isfinite(problem.eps_s))
    return Status::NotFinite;
  if (problem.time_to_go_s <= 0.0f || problem.eps_s <= 0.0f) return Status::InvalidArgument;
  if (!(limits.speed_mps > 0.0f) || !(limits.u_max_mps > 0.0f) || !(limits.v_max_mps > 0.0f) ||
      !(limits.theta_max_rad > 0.0f) || !(limits.r_max_radps > 0.0f) || !(limits.depth_max_m > limits.depth_min_m))
    return Status::InvalidArgument;
  if (!(weights.coast_margin_m > 0.0f) || !(weights.terminal_scale_m > 0.0f)) return Status::InvalidArgument;
  if (world.obstacle_count > 0 && world.obstacles == nullptr) return Status::InvalidArgument;
  for (int a = 0; a < 3; ++a)
    if (!(problem.volume_max_m[a] > problem.volume_min_m[a])) return Status::InvalidArgument;

  basis_ = &basis;
  problem_ = problem;
  limits_ = limits;
  weights_ = weights;
  world_ = world;
  const std::uint8_t n = basis.control_points();
  const std::uint8_t free_points = static_cast<std::uint8_t>(n - 2);
  dims_ = static_cast<std::uint16_t>(3 * free_points);
  for (std::uint8_t i = 0; i < free_points; ++i) {
    for (int a = 0; a < 3; ++a) {
      float lo = problem.volume_min_m[a];
      float hi = problem.volume_max_m[a];
      if (problem.bounds == SearchBounds::Corridor) {
        // Eq. 24: control point i lies between split points i and i+1 of the start-goal line.
        // A zero-width box along an axis the line does not move on would forbid any detour, so
        // each box is at least a tenth of the start-goal distance wide (documented).
        const float s0 =
            problem.start_m[a] + (problem.goal_m[a] - problem.start_m[a]) * static_cast<float>(i) / free_points;
        const float s1 =
            problem.start_m[a] + (problem.goal_m[a] - problem.start_m[a]) * static_cast<float>(i + 1) / free_points;
        const float half_min = 0.05f * (problem.goal_m - problem.start_m).norm();
        const float mid = 0.5f * (s0 + s1);
        const float half = std::fmax(0.5f * std::fabs(s1 - s0), half_min);
        lo = std::fmax(mid - half, problem.volume_min_m[a]);
        hi = std::fmin(mid + half, problem.volume_max_m[a]);
        if (!(hi > lo)) hi = lo + 1.0f;
      }
      lo_[3 * i + a] = lo;
      span_[3 * i + a] = hi - lo;
    }
  }
  evaluations_ = 0;
  tan_theta_max_ = fm::sinf(limits.theta_max_rad) / fm::cosf(limits.theta_max_rad);
  inv_margin2_ = 1.0f / (weights.coast_margin_m * weights.coast_margin_m);
  return Status::Ok;
}

void RendezvousCost::control_points(const float* x, Vec3f* out) const {
  const std::uint8_t n = basis_->control_points();
  out[0] = problem_.start_m;
  out[n - 1] = problem_.goal_m;
  for (std::uint8_t i = 1; i + 1 < n; ++i) {
    const std::uint16_t d = static_cast<std::uint16_t>(3 * (i - 1));
    out[i] =
        Vec3f(lo_[d] + x[d] * span_[d], lo_[d + 1] + x[d + 1] * span_[d + 1], lo_[d + 2] + x[d + 2] * span_[d + 2]);
  }
}

void RendezvousCost::normalise(const Vec3f* control_points, float* x_out) const {
  const std::uint8_t n = basis_->control_points();
  for (std::uint8_t i = 1; i + 1 < n; ++i) {
    for (int a = 0; a < 3; ++a) {
      const std::uint16_t d = static_cast<std::uint16_t>(3 * (i - 1) + a);
      float v = (control_points[i][a] - lo_[d]) / span_[d];
      if (!(v >= 0.0f)) v = 0.0f;  // also catches NaN
      if (v > 1.0f) v = 1.0f;
      x_out[d] = v;
    }
  }
}

float RendezvousCost::evaluate(const float* x, std::uint16_t dims, float& violation) {
  if (dims != dims_ || basis_ == nullptr) {
    violation = kBigCost;
    return kBigCost;
  }
  const CostBreakdown b = run<false>(x, nullptr);
  violation = b.violation;
  return b.total;
}

CostBreakdown RendezvousCost::evaluate_detailed(const float* x, TrajectoryHistory* history) {
  if (basis_ == nullptr) {
    CostBreakdown bad;
    bad.total = bad.violation = kBigCost;
    return bad;
  }
  return run<true>(x, history);
}

// Coast clearance along a segment (MODEL.md): the distance field changes no faster than the
// distance travelled, so the segment a-b is clear of the coast-plus-margin when da + db >= L
// (da, db already minus the margin). L is CoastMap::lipschitz_length_m, the horizontal
// |dn| + |de|: the bilinear lookup is 1-Lipschitz in that norm, not in the Euclidean one
// (docs/ocean-map.md). Where the test fails, bisect (bounded depth); a piece that still cannot be
// certified at the deepest level counts as a violation of (L - da - db) / 2, the largest
// possible incursion it could hide.
float RendezvousCost::coast_segment_violation(const Vec3f& a, const Vec3f& b, float da, float db, int depth) const {
  const float len = world::CoastMap::lipschitz_length_m(b.x() - a.x(), b.y() - a.y());
  if (da + db >= len) return 0.0f;
  if (da < 0.0f || db < 0.0f) return 0.0f;  // the endpoint itself is already penalised
  if (depth == 0) return 0.5f * (len - da - db);
  const Vec3f m = 0.5f * (a + b);
  const float dm = world_.coast->clearance_m(m.x(), m.y()) - weights_.coast_margin_m;
  if (dm < 0.0f) return -dm;
  const float left = coast_segment_violation(a, m, da, dm, depth - 1);
  const float right = coast_segment_violation(m, b, dm, db, depth - 1);
  return left > right ? left : right;
}

CostBreakdown RendezvousCost::evaluate_controls(const Vec3f* control_m, TrajectoryHistory* history) {
  if (basis_ == nullptr) {
    CostBreakdown bad;
    bad.total = bad.violation = kBigCost;
    return bad;
  }
  for (std::uint8_t i = 0; i < basis_->control_points(); ++i) {
    if (!finite3(control_m[i])) {
      CostBreakdown bad;
      bad.total = bad.violation = kBigCost;
      return bad;
    }
  }
  return run_controls<true>(control_m, history);
}

template <bool kDetail>
CostBreakdown RendezvousCost::run(const float* x, TrajectoryHistory* history) {
  for (std::uint16_t d = 0; d < dims_; ++d) {
    if (!std::isfinite(x[d])) {
      CostBreakdown bad;
      bad.total = bad.violation = kBigCost;
      ++evaluations_;
      return bad;
    }
  }
  Vec3f ctrl[cap::kMaxControlPoints];
  control_points(x, ctrl);
  return run_controls<kDetail>(ctrl, history);
}

template <bool kDetail>
CostBreakdown RendezvousCost::run_controls(const Vec3f* ctrl, TrajectoryHistory* history) {
  ++evaluations_;
  CostBreakdown out;
  const std::uint16_t samples = basis_->samples();
  Vec3f p[cap::kMaxSamples];
  basis_->evaluate(ctrl, p);

  const float speed = limits_.speed_mps;
  const float v2 = speed * speed;
  const float tan_theta_max = tan_theta_max_;  // sin / cos of theta_max, once per configure
  const float margin = weights_.coast_margin_m;
  const float inv_margin2 = inv_margin2_;

  float t_at[cap::kMaxSamples];  // time since X0 at each sample
  t_at[0] = 0.0f;
  float sum_surge = 0.0f, sum_sway = 0.0f, sum_pitch = 0.0f, sum_yaw = 0.0f;
  float collision = 0.0f;
  float length = 0.0f;
  float min_coast = 1e30f;
  std::uint16_t unflyable = 0;
  float prev_cos_psi = 0.0f, prev_sin_psi = 0.0f, prev_dt = 0.0f;
  bool have_prev = false;

  // Coast clearance at every sample (Eq. 14, 7th term); penalised below, once times are known.
  float coast_d[cap::kMaxSamples];
  for (std::uint16_t k = 0; k < samples; ++k)
    coast_d[k] = world_.coast != nullptr ? world_.coast->clearance_m(p[k].x(), p[k].y()) : 1e30f;

  for (std::uint16_t k = 0; k + 1 < samples; ++k) {
    const Vec3f d = p[k + 1] - p[k];
    const float len2 = d.squaredNorm();
    float dt = 0.0f;
    float u = 0.0f, v = 0.0f, w = 0.0f, theta = 0.0f, psi = 0.0f, r = 0.0f, ground = 0.0f;
    Vec3f c = Vec3f::Zero();
    if (len2 > kTinySegmentM * kTinySegmentM) {
      const float len = fm::sqrtf(len2);
      length += len;
      const Vec3f t = d / len;
      if (world_.current != nullptr) {
        const Vec3f mid = 0.5f * (p[k] + p[k + 1]);
        c = world_.current->sample(mid.x(), mid.y(), mid.z());  // Eq. 6, current at the midpoint
      }
      // Crab: choose the heading so that V h + c points along t; ground speed along t is
      // s = c.t + sqrt(V^2 - |c - (c.t) t|^2) (MODEL.md).
      const float cpar = c.dot(t);
      const float cperp2 = (c - cpar * t).squaredNorm();
      const float disc = v2 - cperp2;
      float s = disc >= 0.0f ? cpar + fm::sqrtf(disc) : -1.0f;
      if (!(s > kGroundSpeedFloorMps)) {
        ++unflyable;
        s = kGroundSpeedFloorMps;
        sum_surge += 1.0f;  // the largest speed penalty: |u| twice the limit
      }
      ground = s;
      dt = len / s;
      const Vec3f g = s * t;      // ground velocity
      const Vec3f water = g - c;  // velocity through the water: the heading direction
      const float wh = fm::sqrtf(water.x() * water.x() + water.y() * water.y());
      float cos_psi = wh > 1e-6f ? water.x() / wh : (have_prev ? prev_cos_psi : 1.0f);
      float sin_psi = wh > 1e-6f ? water.y() / wh : (have_prev ? prev_sin_psi : 0.0f);
      // Path pitch (MODEL.md, signed form of Eq. 4): theta = atan2(-dz, |d_h|), z down.
      const float horiz = fm::sqrtf(d.x() * d.x() + d.y() * d.y());
      const float cos_th = horiz / len;
      const float sin_th = -d.z() / len;
      // u, v, w of Eq. 7: body-frame components of the ground velocity (Eq. 3 axes).
      u = g.x() * cos_psi * cos_th + g.y() * sin_psi * cos_th - g.z() * sin_th;
      v = -g.x() * sin_psi + g.y() * cos_psi;
      w = g.x() * cos_psi * sin_th + g.y() * sin_psi * sin_th + g.z() * cos_th;
      sum_surge += excess_sq(u, limits_.u_max_mps);
      sum_sway += excess_sq(v, limits_.v_max_mps);
      if (std::fabs(d.z()) > tan_theta_max * horiz || history != nullptr) {
        theta = fm::atan2_fast(sin_th, cos_th);
        sum_pitch += excess_sq(theta, limits_.theta_max_rad);
      }
      // Yaw rate (Eq. 5): heading change between consecutive segments over the time between
      // their midpoints, the angle wrapped to (-pi, pi] by atan2 of cross and dot products.
      if (have_prev) {
        const float cross = prev_cos_psi * sin_psi - prev_sin_psi * cos_psi;
        const float dot = prev_cos_psi * cos_psi + prev_sin_psi * sin_psi;
        const float h = 0.5f * (prev_dt + dt);
        // For dot > 0, |atan2(cross, dot)| <= |cross| / dot: a turn certainly inside r_max adds
        // exactly 0, so the atan2 is needed only near or beyond the limit (or for the history).
        const bool inside = dot > 0.0f && std::fabs(cross) < kYawSafety * limits_.r_max_radps * h * dot;
        if (!inside || history != nullptr) {
          r = h > 0.0f ? fm::atan2_fast(cross, dot) / h : 0.0f;
          sum_yaw += excess_sq(r, limits_.r_max_radps);
        }
      }
      if (history != nullptr) psi = fm::atan2_fast(sin_psi, cos_psi);
      prev_cos_psi = cos_psi;
      prev_sin_psi = sin_psi;
      prev_dt = dt;
      have_prev = true;
      if (world_.coast != nullptr && t_at[k] + dt >= problem_.check_from_s) {
        // The first test of coast_segment_violation inline: most segments pass it and add 0.
        const float da = coast_d[k] - margin, db = coast_d[k + 1] - margin;
        if (!(da + db >= world::CoastMap::lipschitz_length_m(d.x(), d.y()))) {
          const float viol = coast_segment_violation(p[k], p[k + 1], da, db, kCoastSubdivisionDepth);
          collision += viol * viol * inv_margin2;
        }
      }
    }
    t_at[k + 1] = t_at[k] + dt;
    if (history != nullptr) {
      history->u_mps[k] = u;
      history->v_mps[k] = v;
      history->w_mps[k] = w;
      history->theta_rad[k] = theta;
      history->psi_rad[k] = psi;
      history->r_radps[k] = r;
      history->ground_speed_mps[k] = ground;
      history->current_mps[k] = c;
    }
  }
  const float tf = t_at[samples - 1];

  // Coast and depth clearance at every sample still ahead (Eq. 14, 7th term).
  for (std::uint16_t k = 0; k < samples; ++k) {
    if (t_at[k] < problem_.check_from_s) continue;
    if (coast_d[k] < min_coast) min_coast = coast_d[k];
    const float dm = coast_d[k] - margin;
    if (dm < 0.0f) collision += dm * dm * inv_margin2;
    const float above = p[k].z() - limits_.depth_min_m;
    const float below = limits_.depth_max_m - p[k].z();
    if (above < 0.0f) collision += above * above * inv_margin2;
    if (below < 0.0f) collision += below * below * inv_margin2;
  }

  // Obstacles, spatio-temporally (MODEL.md): each segment is checked against the obstacle where
  // it will be when the vehicle flies that segment. In the obstacle's frame both move linearly
  // within the segment, so the closest approach is a point-to-segment distance. Chunks of
  // segments are culled first by boxes swept over their time window.
  float min_obst = 1e30f;
  if (world_.obstacle_count > 0) {
    const float t0 = problem_.t0_s;
    // Chunk boxes of the path (they do not depend on the obstacle) and the whole path's box.
    // Also each chunk's time window [ta, tb] (mission time).
    Vec3f box_lo[kMaxChunks], box_hi[kMaxChunks];
    float chunk_ta[kMaxChunks], chunk_tb[kMaxChunks];
    Vec3f path_lo = p[0], path_hi = p[0];
    std::uint16_t chunks = 0;
    for (std::uint16_t k0 = 0; k0 + 1 < samples; k0 = static_cast<std::uint16_t>(k0 + kChunk), ++chunks) {
      const std::uint16_t k1 = static_cast<std::uint16_t>((k0 + kChunk < samples - 1) ? k0 + kChunk : samples - 1);
      Vec3f lo = p[k0], hi = p[k0];
      for (std::uint16_t k = static_cast<std::uint16_t>(k0 + 1); k <= k1; ++k) {
        lo = lo.cwiseMin(p[k]);
        hi = hi.cwiseMax(p[k]);
      }
      box_lo[chunks] = lo;
      box_hi[chunks] = hi;
      chunk_ta[chunks] = t0 + t_at[k0];
      chunk_tb[chunks] = t0 + t_at[k1];
      path_lo = path_lo.cwiseMin(lo);
      path_hi = path_hi.cwiseMax(hi);
    }
    for (std::size_t o = 0; o < world_.obstacle_count; ++o) {
      const world::ObstacleForecast& ob = world_.obstacles[o];
      const float vel = ob.velocity_mps.norm();
      const bool monotone = boundary_monotone(ob);
      float boundary_end = 0.0f;  // the boundary at the end of the plan: >= every earlier one
      if (monotone) {
        // Whole-path test first: with a boundary that never shrinks, the reach over the whole
        // plan contains every chunk's reach below, so an obstacle clear of it (by kCullPadM more,
        // for rounding) would be culled by every chunk test too.
        const float ta = t0 + t_at[0], tb = t0 + tf;
        const Vec3f cmid = ob.centre_at(0.5f * (ta + tb));
        boundary_end = ob.boundary_at(tb);
        const float reach = 0.5f * vel * (tb - ta) + boundary_end + weights_.obstacle_margin_m + kCullPadM;
        if (box_apart(cmid, reach, path_lo, path_hi)) continue;
      }
      std::uint16_t chunk = 0;
      for (std::uint16_t k0 = 0; k0 + 1 < samples; k0 = static_cast<std::uint16_t>(k0 + kChunk), ++chunk) {
        const std::uint16_t k1 = static_cast<std::uint16_t>((k0 + kChunk < samples - 1) ? k0 + kChunk : samples - 1);
        // Chunk box of the path and the obstacle's reach over the chunk's time window.
        const float ta = chunk_ta[chunk], tb = chunk_tb[chunk];
        const Vec3f cmid = ob.centre_at(0.5f * (ta + tb));
        const float sweep = 0.5f * vel * (tb - ta);
        // With the (larger) boundary at the end of the plan first: apart then means apart with
        // the chunk's own boundary too (the same decision), and saves its square root.
        if (monotone &&
            box_apart(cmid, sweep + boundary_end + weights_.obstacle_margin_m, box_lo[chunk], box_hi[chunk]))
          continue;
        const float boundary_tb = ob.boundary_at(tb);  // >= every segment's boundary in the chunk
        const float reach = sweep + boundary_tb + weights_.obstacle_margin_m;
        if (box_apart(cmid, reach, box_lo[chunk], box_hi[chunk])) {
          // Far from this chunk; its clearance is still at least the box gap.
          continue;
        }
        // A segment whose closest approach exceeds the chunk's largest boundary plus the margin
        // adds exactly 0; evaluate() skips the rest of its work (the exact minimum clearance is
        // only reported by the detailed evaluations).
        const float skip2 =
            (boundary_tb + weights_.obstacle_margin_m) * (boundary_tb + weights_.obstacle_margin_m) * kClearSkipFactor;
        Vec3f centre_a = ob.centre_at(t0 + t_at[k0]);
        for (std::uint16_t k = k0; k < k1; ++k) {
          const float tkb = t0 + t_at[k + 1];
          const Vec3f centre_b = ob.centre_at(tkb);
          const Vec3f a = p[k] - centre_a;
          centre_a = centre_b;
          if (t_at[k + 1] < problem_.check_from_s) continue;  // already flown
          const Vec3f b = p[k + 1] - centre_b;
          const Vec3f ab = b - a;
          const float ab2 = ab.squaredNorm();
          float s = ab2 > 0.0f ? -a.dot(ab) / ab2 : 0.0f;
          s = s < 0.0f ? 0.0f : (s > 1.0f ? 1.0f : s);
          const float dist2 = (a + s * ab).squaredNorm();
          if (!kDetail && monotone && dist2 > skip2) continue;
          const float dist = fm::sqrtf(dist2);  // == (a + s * ab).norm()
          const float clear = dist - ob.boundary_at(tkb);
          if (clear < min_obst) min_obst = clear;
          const float dd = clear - weights_.obstacle_margin_m;
          if (dd < 0.0f) collision += dd * dd * inv_margin2;
        }
      }
    }
  }

  const float segments = static_cast<float>(samples - 1);
  const float tr = problem_.time_to_go_s;
  out.tf_s = tf;
  out.length_m = length;
  out.time = sq(tf - tr) / (tr * tr);  // Eq. 8, scaled
  out.surge = sum_surge / segments;    // Eq. 14, 2nd term
  out.sway = sum_sway / segments;      // 3rd
  out.pitch = sum_pitch / segments;    // 4th
  out.yaw_rate = sum_yaw / segments;   // 5th (by r_max)
  const float late = std::fabs(tf - tr) - problem_.eps_s;
  out.time_window = late > 0.0f ? sq(late) / sq(problem_.eps_s) : 0.0f;                             // 6th
  out.collision = collision;                                                                        // 7th
  out.terminal = (p[samples - 1] - problem_.goal_m).squaredNorm() / sq(weights_.terminal_scale_m);  // 8th
  out.violation = out.surge + out.sway + out.pitch + out.yaw_rate + out.time_window + out.collision;
  // The terminal term is zero by construction (clamped spline ends on Xf); below a centimetre
  // it is rounding, not a violation.
  if (out.terminal > 1e-8f) out.violation += out.terminal;
  out.total = out.time + weights_.b_surge * out.surge + weights_.b_sway * out.sway + weights_.b_pitch * out.pitch +
              weights_.b_yaw_rate * out.yaw_rate + weights_.b_time_window * out.time_window +
              weights_.b_collision * out.collision + weights_.b_terminal * out.terminal;
  out.min_coast_clearance_m = min_coast;
  out.min_obstacle_clearance_m = min_obst;
  out.unflyable_segments = unflyable;
  out.feasible = out.violation == 0.0f && std::fabs(tf - tr) < problem_.eps_s && unflyable == 0;
  if (!std::isfinite(out.total)) {
    out.total = kBigCost;
    out.violation = kBigCost;
    out.feasible = false;
  }
  if (history != nullptr) {
    history->samples = samples;
    for (std::uint16_t k = 0; k < samples; ++k) {
      history->t_s[k] = t_at[k];
      history->position_m[k] = p[k];
    }
    if (samples >= 2) {  // the last sample repeats the last segment's state
      const std::uint16_t l = static_cast<std::uint16_t>(samples - 1);
      history->u_mps[l] = history->u_mps[l - 1];
      history->v_mps[l] = history->v_mps[l - 1];
      history->w_mps[l] = history->w_mps[l - 1];
      history->theta_rad[l] = history->theta_rad[l - 1];
      history->psi_rad[l] = history->psi_rad[l - 1];
      history->r_radps[l] = history->r_radps[l - 1];
      history->ground_speed_mps[l] = history->ground_speed_mps[l - 1];
      history->current_mps[l] = history->current_mps[l - 1];
    }
  }
  return out;
}

}  // namespace rdv::plan
