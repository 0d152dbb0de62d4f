// sil/bench/cost_reference.cpp — frozen copy of firmware/plan/cost.cpp at 50ae4b4 (see the header).
#include "sil/bench/cost_reference.hpp"

#include <cmath>

#include "firmware/core/fmath.hpp"

namespace rdv::sil::bench {
using plan::SearchBounds;
namespace {

constexpr float kGroundSpeedFloorMps = 0.05f;  // docs/model.md: time of an unflyable segment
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

Status ReferenceCost::configure(const BSplineBasis& basis, const PlanProblem& problem, const VehicleLimits& limits,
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
  const float nfree = static_cast<float>(free_points);  // the same value the int division promoted to
  for (std::uint8_t i = 0; i < free_points; ++i) {
    for (int a = 0; a < 3; ++a) {
      float lo = problem.volume_min_m[a];
      float hi = problem.volume_max_m[a];
      if (problem.bounds == SearchBounds::Corridor) {
        // Eq. 24: control point i lies between split points i and i+1 of the start-goal line.
        // A zero-width box along an axis the line does not move on would forbid any detour, so
        // each box is at least a tenth of the start-goal distance wide (documented).
        const float s0 = problem.start_m[a] + (problem.goal_m[a] - problem.start_m[a]) * static_cast<float>(i) / nfree;
        const float s1 =
            problem.start_m[a] + (problem.goal_m[a] - problem.start_m[a]) * static_cast<float>(i + 1) / nfree;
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
  speed2_ = limits.speed_mps * limits.speed_mps;
  tan_theta_max_ = fm::sinf(limits.theta_max_rad) / fm::cosf(limits.theta_max_rad);
  inv_margin2_ = 1.0f / (weights.coast_margin_m * weights.coast_margin_m);
  return Status::Ok;
}

void ReferenceCost::control_points(const float* x, Vec3f* out) const {
  const std::uint8_t n = basis_->control_points();
  out[0] = problem_.start_m;
  out[n - 1] = problem_.goal_m;
  for (std::uint8_t i = 1; i + 1 < n; ++i) {
    const std::uint16_t d = static_cast<std::uint16_t>(3 * (i - 1));
    out[i] =
        Vec3f(lo_[d] + x[d] * span_[d], lo_[d + 1] + x[d + 1] * span_[d + 1], lo_[d + 2] + x[d + 2] * span_[d + 2]);
  }
}

void ReferenceCost::normalise(const Vec3f* control_points, float* x_out) const {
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

float ReferenceCost::evaluate(const float* x, std::uint16_t dims, float& violation) {
  if (dims != dims_ || basis_ == nullptr) {
    violation = kBigCost;
    return kBigCost;
  }
  const CostBreakdown b = run<false>(x, nullptr);
  violation = b.violation;
  return b.total;
}

CostBreakdown ReferenceCost::evaluate_detailed(const float* x, TrajectoryHistory* history) {
  if (basis_ == nullptr) {
    CostBreakdown bad;
    bad.total = bad.violation = kBigCost;
    return bad;
  }
  return run<true>(x, history);
}

// Coast clearance along a segment (docs/model.md): the distance field changes no faster than the
// distance travelled, so the segment a-b is clear of the coast-plus-margin when da + db >= L
// (da, db already minus the margin). L is CoastMap::lipschitz_length_m, the horizontal
// |dn| + |de|: the bilinear lookup is 1-Lipschitz in that norm, not in the Euclidean one
// (docs/ocean-map.md). Where the test fails, bisect (bounded depth); a piece that still cannot be
// certified at the deepest level counts as a violation of (L - da - db) / 2, the largest
// possible incursion it could hide.
float ReferenceCost::coast_segment_violation(const Vec3f& a, const Vec3f& b, float da, float db, int depth) const {
  const float len = world::CoastMap::lipschitz_length_m(b.x() - a.x(), b.y() - a.y());
  if (da + db >= len) return 0.0f;
  if (da < 0.0f || db < 0.0f) return 0.0f;  // the endpoint itself is already penalised
  if (depth == 0) return 0.5f * (len - da - db);
  const Vec3f m = 0.5f * (a + b);
  const float dm = reference_coast_clearance_m(*world_.coast, m.x(), m.y()) - weights_.coast_margin_m;
  if (dm < 0.0f) return -dm;
  const float left = coast_segment_violation(a, m, da, dm, depth - 1);
  const float right = coast_segment_violation(m, b, dm, db, depth - 1);
  return left > right ? left : right;
}

CostBreakdown ReferenceCost::evaluate_controls(const Vec3f* control_m, TrajectoryHistory* history) {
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
CostBreakdown ReferenceCost::run(const float* x, TrajectoryHistory* history) {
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

// ---- run_controls, pass by pass --------------------------------------------------------------
// The passes run in this order and share one Scratch and one Sums on the caller's stack. The
// collision sum (Eq. 14, 7th term) is built in a fixed order: coast segments, then samples (coast
// and depth), then obstacles, each in path order; another order would change the result's bits.
// Every pass is forced inline: GCC 12 -O2 keeps the ones called from both run_controls
// instantiations out of line, which costs about 3 % more instructions per evaluation (callgrind).

// Per-evaluation arrays (never outlive one run_controls).
struct ReferenceCost::Scratch {
  std::uint16_t samples = 0;
  Vec3f p[cap::kMaxSamples];        // B-spline samples
  float t_at[cap::kMaxSamples];     // time since X0 at each sample
  float coast_d[cap::kMaxSamples];  // coast clearance at each sample (1e30: no coast)
  // Per segment, CoastMap::lipschitz_length_m of its horizontal extent; -1 for a segment too
  // short to fly, which the coast test skips. Written by the kinematics pass, which has d at hand.
  float coast_len[cap::kMaxSamples];
};

// Per-evaluation running sums, apart from Scratch: the samples' address is handed to the
// B-spline, so across every later call (current, coast) the compiler must assume Scratch
// changed; these stay in registers instead (the same bits either way; 3 % fewer instructions
// per evaluation than with the sums inside Scratch, callgrind on bench_cost).
struct ReferenceCost::Sums {
  float sum_surge = 0.0f, sum_sway = 0.0f, sum_pitch = 0.0f, sum_yaw = 0.0f;
  float collision = 0.0f;
  float length = 0.0f;
  float min_coast = 1e30f, min_obst = 1e30f;
  std::uint16_t unflyable = 0;
  // Heading and time of the previous segment that was flown (the yaw rate of Eq. 5).
  float prev_cos_psi = 0.0f, prev_sin_psi = 0.0f, prev_dt = 0.0f;
  bool have_prev = false;
};

// One segment's states for the history; all zero for a segment too short to fly.
struct ReferenceCost::SegmentState {
  float u = 0.0f, v = 0.0f, w = 0.0f, theta = 0.0f, psi = 0.0f, r = 0.0f, ground = 0.0f;
  Vec3f c = Vec3f::Zero();  // current at the midpoint
};

// Chunk boxes of the path and the chunks' time windows (mission time): they do not depend on the
// obstacle, so they are built once per evaluation, with the whole path's box.
struct ReferenceCost::PathChunks {
  Vec3f lo[kMaxChunks], hi[kMaxChunks];
  float ta[kMaxChunks], tb[kMaxChunks];
  Vec3f path_lo, path_hi;
  std::uint16_t count = 0;
};

// Kinematics of one segment d = p[k+1] - p[k] of squared length len2 (Eq. 3-7; docs/planner.md
// "Kinematics along the path"): the crab-angle ground speed in the current at the midpoint, the
// body-frame velocities, pitch and yaw rate, and their state-bound terms (Eq. 11, Eq. 14 2nd-5th
// terms, summed here and averaged in assemble). Returns the segment time.
[[gnu::always_inline]] inline float ReferenceCost::fly_segment(const Scratch& s, Sums& sum, std::uint16_t k,
                                                               const Vec3f& d, float len2, bool detail,
                                                               SegmentState& st) const {
  const float len = fm::sqrtf(len2);
  sum.length += len;
  const Vec3f t = d / len;
  if (world_.current != nullptr) {
    const Vec3f mid = 0.5f * (s.p[k] + s.p[k + 1]);
    st.c = reference_current_sample(*world_.current, mid.x(), mid.y(), mid.z());  // Eq. 6, current at the midpoint
  }
  const Vec3f& c = st.c;
  // Crab: choose the heading so that V h + c points along t; ground speed along t is
  // s = c.t + sqrt(V^2 - |c - (c.t) t|^2) (docs/model.md).
  const float cpar = c.dot(t);
  const float cperp2 = (c - cpar * t).squaredNorm();
  const float disc = speed2_ - cperp2;
  float ground = disc >= 0.0f ? cpar + fm::sqrtf(disc) : -1.0f;
  if (!(ground > kGroundSpeedFloorMps)) {
    ++sum.unflyable;
    ground = kGroundSpeedFloorMps;
    sum.sum_surge += 1.0f;  // the largest speed penalty: |u| twice the limit
  }
  st.ground = ground;
  const float dt = len / ground;
  const Vec3f g = ground * t;  // ground velocity
  const Vec3f water = g - c;   // velocity through the water: the heading direction
  const float wh = fm::sqrtf(water.x() * water.x() + water.y() * water.y());
  const float cos_psi = wh > 1e-6f ? water.x() / wh : (sum.have_prev ? sum.prev_cos_psi : 1.0f);
  const float sin_psi = wh > 1e-6f ? water.y() / wh : (sum.have_prev ? sum.prev_sin_psi : 0.0f);
  // Path pitch (docs/model.md, signed form of Eq. 4): theta = atan2(-dz, |d_h|), z down.
  const float horiz = fm::sqrtf(d.x() * d.x() + d.y() * d.y());
  const float cos_th = horiz / len;
  const float sin_th = -d.z() / len;
  // u, v, w of Eq. 7: body-frame components of the ground velocity (Eq. 3 axes).
  st.u = g.x() * cos_psi * cos_th + g.y() * sin_psi * cos_th - g.z() * sin_th;
  st.v = -g.x() * sin_psi + g.y() * cos_psi;
  st.w = g.x() * cos_psi * sin_th + g.y() * sin_psi * sin_th + g.z() * cos_th;
  sum.sum_surge += excess_sq(st.u, limits_.u_max_mps);
  sum.sum_sway += excess_sq(st.v, limits_.v_max_mps);
  if (std::fabs(d.z()) > tan_theta_max_ * horiz || detail) {
    st.theta = fm::atan2_fast(sin_th, cos_th);
    sum.sum_pitch += excess_sq(st.theta, limits_.theta_max_rad);
  }
  // Yaw rate (Eq. 5): heading change between consecutive segments over the time between
  // their midpoints, the angle wrapped to (-pi, pi] by atan2 of cross and dot products.
  if (sum.have_prev) {
    const float cross = sum.prev_cos_psi * sin_psi - sum.prev_sin_psi * cos_psi;
    const float dot = sum.prev_cos_psi * cos_psi + sum.prev_sin_psi * sin_psi;
    const float h = 0.5f * (sum.prev_dt + dt);
    // For dot > 0, |atan2(cross, dot)| <= |cross| / dot: a turn certainly inside r_max adds
    // exactly 0, so the atan2 is needed only near or beyond the limit (or for the history).
    const bool inside = dot > 0.0f && std::fabs(cross) < kYawSafety * limits_.r_max_radps * h * dot;
    if (!inside || detail) {
      st.r = h > 0.0f ? fm::atan2_fast(cross, dot) / h : 0.0f;
      sum.sum_yaw += excess_sq(st.r, limits_.r_max_radps);
    }
  }
  if (detail) st.psi = fm::atan2_fast(sin_psi, cos_psi);
  sum.prev_cos_psi = cos_psi;
  sum.prev_sin_psi = sin_psi;
  sum.prev_dt = dt;
  sum.have_prev = true;
  return dt;
}

// Pass 1, kinematics (Eq. 3-8): every segment's time (a segment shorter than a millimetre takes
// none), hence t_at and tf, and the state-bound sums; the per-segment states if a history is
// requested.
[[gnu::always_inline]] inline void ReferenceCost::kinematics_pass(Scratch& s, Sums& sum,
                                                                  TrajectoryHistory* history) const {
  const std::uint16_t n = s.samples;  // a local: the calls below could change s as far as the compiler knows
  s.t_at[0] = 0.0f;
  for (std::uint16_t k = 0; k + 1 < n; ++k) {
    const Vec3f d = s.p[k + 1] - s.p[k];
    const float len2 = d.squaredNorm();
    SegmentState st;
    float dt = 0.0f;
    s.coast_len[k] = -1.0f;
    if (len2 > kTinySegmentM * kTinySegmentM) {
      dt = fly_segment(s, sum, k, d, len2, history != nullptr, st);
      s.coast_len[k] = world::CoastMap::lipschitz_length_m(d.x(), d.y());
    }
    s.t_at[k + 1] = s.t_at[k] + dt;
    if (history != nullptr) {
      history->u_mps[k] = st.u;
      history->v_mps[k] = st.v;
      history->w_mps[k] = st.w;
      history->theta_rad[k] = st.theta;
      history->psi_rad[k] = st.psi;
      history->r_radps[k] = st.r;
      history->ground_speed_mps[k] = st.ground;
      history->current_mps[k] = st.c;
    }
  }
}

// Pass 2, coast and depth clearance (Eq. 14, 7th term; docs/planner.md "Clearance along whole
// segments"): the coast along every flown segment still ahead (the Lipschitz test, bisected
// where it fails), then the coast and the depth limits at every sample still ahead.
[[gnu::always_inline]] inline void ReferenceCost::coast_depth_pass(Scratch& s, Sums& sum) const {
  const std::uint16_t n = s.samples;
  const float margin = weights_.coast_margin_m;
  for (std::uint16_t k = 0; k < n; ++k)
    s.coast_d[k] = world_.coast != nullptr ? reference_coast_clearance_m(*world_.coast, s.p[k].x(), s.p[k].y()) : 1e30f;
  if (world_.coast != nullptr) {
    for (std::uint16_t k = 0; k + 1 < n; ++k) {
      if (s.coast_len[k] < 0.0f || !(s.t_at[k + 1] >= problem_.check_from_s)) continue;
      // The first test of coast_segment_violation inline: most segments pass it and add 0.
      const float da = s.coast_d[k] - margin, db = s.coast_d[k + 1] - margin;
      if (!(da + db >= s.coast_len[k])) {
        const float viol = coast_segment_violation(s.p[k], s.p[k + 1], da, db, kCoastSubdivisionDepth);
        sum.collision += viol * viol * inv_margin2_;
      }
    }
  }
  for (std::uint16_t k = 0; k < n; ++k) {
    if (s.t_at[k] < problem_.check_from_s) continue;
    if (s.coast_d[k] < sum.min_coast) sum.min_coast = s.coast_d[k];
    const float dm = s.coast_d[k] - margin;
    if (dm < 0.0f) sum.collision += dm * dm * inv_margin2_;
    const float above = s.p[k].z() - limits_.depth_min_m;
    const float below = limits_.depth_max_m - s.p[k].z();
    if (above < 0.0f) sum.collision += above * above * inv_margin2_;
    if (below < 0.0f) sum.collision += below * below * inv_margin2_;
  }
}

// The chunk boxes, their time windows and the whole path's box (obstacle culling below).
[[gnu::always_inline]] inline void ReferenceCost::build_chunks(const Scratch& s, PathChunks& ch) const {
  const float t0 = problem_.t0_s;
  ch.path_lo = s.p[0];
  ch.path_hi = s.p[0];
  ch.count = 0;
  for (std::uint16_t k0 = 0; k0 + 1 < s.samples; k0 = static_cast<std::uint16_t>(k0 + kChunk), ++ch.count) {
    const std::uint16_t k1 = static_cast<std::uint16_t>((k0 + kChunk < s.samples - 1) ? k0 + kChunk : s.samples - 1);
    Vec3f lo = s.p[k0], hi = s.p[k0];
    for (std::uint16_t k = static_cast<std::uint16_t>(k0 + 1); k <= k1; ++k) {
      lo = lo.cwiseMin(s.p[k]);
      hi = hi.cwiseMax(s.p[k]);
    }
    ch.lo[ch.count] = lo;
    ch.hi[ch.count] = hi;
    ch.ta[ch.count] = t0 + s.t_at[k0];
    ch.tb[ch.count] = t0 + s.t_at[k1];
    ch.path_lo = ch.path_lo.cwiseMin(lo);
    ch.path_hi = ch.path_hi.cwiseMax(hi);
  }
}

// Segments k0..k1-1 of one chunk against obstacle ob (docs/planner.md "Obstacles,
// spatio-temporally"): in the obstacle's frame both move linearly within a segment, so the
// closest approach is a point-to-segment distance, compared with the 2-sigma boundary at the
// segment's end time plus the margin.
template <bool kDetail>
[[gnu::always_inline]] inline void ReferenceCost::chunk_segments(const Scratch& s, Sums& sum,
                                                                 const world::ObstacleForecast& ob, std::uint16_t k0,
                                                                 std::uint16_t k1, float boundary_tb,
                                                                 bool monotone) const {
  const float t0 = problem_.t0_s;
  // A segment whose closest approach exceeds the chunk's largest boundary plus the margin
  // adds exactly 0; evaluate() skips the rest of its work (the exact minimum clearance is
  // only reported by the detailed evaluations).
  const float skip2 =
      (boundary_tb + weights_.obstacle_margin_m) * (boundary_tb + weights_.obstacle_margin_m) * kClearSkipFactor;
  Vec3f centre_a = ob.centre_at(t0 + s.t_at[k0]);
  for (std::uint16_t k = k0; k < k1; ++k) {
    const float tkb = t0 + s.t_at[k + 1];
    const Vec3f centre_b = ob.centre_at(tkb);
    const Vec3f a = s.p[k] - centre_a;
    centre_a = centre_b;
    if (s.t_at[k + 1] < problem_.check_from_s) continue;  // already flown
    const Vec3f b = s.p[k + 1] - centre_b;
    const Vec3f ab = b - a;
    const float ab2 = ab.squaredNorm();
    float f = ab2 > 0.0f ? -a.dot(ab) / ab2 : 0.0f;
    f = f < 0.0f ? 0.0f : (f > 1.0f ? 1.0f : f);
    const float dist2 = (a + f * ab).squaredNorm();
    if (!kDetail && monotone && dist2 > skip2) continue;
    const float dist = fm::sqrtf(dist2);  // == (a + f * ab).norm()
    const float clear = dist - ob.boundary_at(tkb);
    if (clear < sum.min_obst) sum.min_obst = clear;
    const float dd = clear - weights_.obstacle_margin_m;
    if (dd < 0.0f) sum.collision += dd * dd * inv_margin2_;
  }
}

// One obstacle against the whole path: culled first by the whole path's box, then chunk by
// chunk by the boxes swept over the chunks' time windows (docs/performance-planner.md, items 2
// and 3); only the chunks left are checked segment by segment.
template <bool kDetail>
[[gnu::always_inline]] inline void ReferenceCost::obstacle_terms(const Scratch& s, Sums& sum, const PathChunks& ch,
                                                                 const world::ObstacleForecast& ob) const {
  const float t0 = problem_.t0_s;
  const std::uint16_t n = s.samples;
  const float vel = ob.velocity_mps.norm();
  const bool monotone = boundary_monotone(ob);
  float boundary_end = 0.0f;  // the boundary at the end of the plan: >= every earlier one
  if (monotone) {
    // Whole-path test first: with a boundary that never shrinks, the reach over the whole
    // plan contains every chunk's reach below, so an obstacle clear of it (by kCullPadM more,
    // for rounding) would be culled by every chunk test too.
    const float ta = t0 + s.t_at[0], tb = t0 + s.t_at[n - 1];
    const Vec3f cmid = ob.centre_at(0.5f * (ta + tb));
    boundary_end = ob.boundary_at(tb);
    const float reach = 0.5f * vel * (tb - ta) + boundary_end + weights_.obstacle_margin_m + kCullPadM;
    if (box_apart(cmid, reach, ch.path_lo, ch.path_hi)) return;
  }
  std::size_t chunk = 0;  // not uint16_t: GCC then steps the chunk addresses (1.6 % fewer instructions)
  for (std::uint16_t k0 = 0; k0 + 1 < n; k0 = static_cast<std::uint16_t>(k0 + kChunk), ++chunk) {
    const std::uint16_t k1 = static_cast<std::uint16_t>((k0 + kChunk < n - 1) ? k0 + kChunk : n - 1);
    // Chunk box of the path and the obstacle's reach over the chunk's time window.
    const float ta = ch.ta[chunk], tb = ch.tb[chunk];
    const Vec3f cmid = ob.centre_at(0.5f * (ta + tb));
    const float sweep = 0.5f * vel * (tb - ta);
    // With the (larger) boundary at the end of the plan first: apart then means apart with
    // the chunk's own boundary too (the same decision), and saves its square root.
    if (monotone && box_apart(cmid, sweep + boundary_end + weights_.obstacle_margin_m, ch.lo[chunk], ch.hi[chunk]))
      continue;
    const float boundary_tb = ob.boundary_at(tb);  // >= every segment's boundary in the chunk
    const float reach = sweep + boundary_tb + weights_.obstacle_margin_m;
    if (box_apart(cmid, reach, ch.lo[chunk], ch.hi[chunk])) continue;  // far from this chunk
    chunk_segments<kDetail>(s, sum, ob, k0, k1, boundary_tb, monotone);
  }
}

// Pass 3, obstacles (Eq. 14, 7th term, spatio-temporally; docs/model.md "Cost"): every segment still
// ahead against every obstacle where it will be when the vehicle flies that segment.
template <bool kDetail>
[[gnu::always_inline]] inline void ReferenceCost::obstacle_pass(const Scratch& s, Sums& sum) const {
  if (world_.obstacle_count == 0) return;
  PathChunks ch;
  build_chunks(s, ch);
  for (std::size_t o = 0; o < world_.obstacle_count; ++o) obstacle_terms<kDetail>(s, sum, ch, world_.obstacles[o]);
}

// Pass 4, assembly of Eq. 14: the time term (Eq. 8), the mean state-bound terms, the time window
// (Eq. 12), collision and terminal terms, their weighted sum, the violation and feasibility.
[[gnu::always_inline]] inline CostBreakdown ReferenceCost::assemble(const Scratch& s, const Sums& sum) const {
  CostBreakdown out;
  const float tf = s.t_at[s.samples - 1];
  const float segments = static_cast<float>(s.samples - 1);
  const float tr = problem_.time_to_go_s;
  out.tf_s = tf;
  out.length_m = sum.length;
  out.time = sq(tf - tr) / (tr * tr);     // Eq. 8, scaled
  out.surge = sum.sum_surge / segments;   // Eq. 14, 2nd term
  out.sway = sum.sum_sway / segments;     // 3rd
  out.pitch = sum.sum_pitch / segments;   // 4th
  out.yaw_rate = sum.sum_yaw / segments;  // 5th (by r_max)
  const float late = std::fabs(tf - tr) - problem_.eps_s;
  out.time_window = late > 0.0f ? sq(late) / sq(problem_.eps_s) : 0.0f;                                 // 6th
  out.collision = sum.collision;                                                                        // 7th
  out.terminal = (s.p[s.samples - 1] - problem_.goal_m).squaredNorm() / sq(weights_.terminal_scale_m);  // 8th
  out.violation = out.surge + out.sway + out.pitch + out.yaw_rate + out.time_window + out.collision;
  // The terminal term is zero by construction (clamped spline ends on Xf); below a centimetre
  // it is rounding, not a violation.
  if (out.terminal > 1e-8f) out.violation += out.terminal;
  out.total = out.time + weights_.b_surge * out.surge + weights_.b_sway * out.sway + weights_.b_pitch * out.pitch +
              weights_.b_yaw_rate * out.yaw_rate + weights_.b_time_window * out.time_window +
              weights_.b_collision * out.collision + weights_.b_terminal * out.terminal;
  out.min_coast_clearance_m = sum.min_coast;
  out.min_obstacle_clearance_m = sum.min_obst;
  out.unflyable_segments = sum.unflyable;
  out.feasible = out.violation == 0.0f && std::fabs(tf - tr) < problem_.eps_s && sum.unflyable == 0;
  if (!std::isfinite(out.total)) {
    out.total = kBigCost;
    out.violation = kBigCost;
    out.feasible = false;
  }
  return out;
}

// The history's times and positions at every sample; the last sample repeats the last segment's
// state (the per-segment states are written by the kinematics pass).
[[gnu::always_inline]] inline void ReferenceCost::finish_history(const Scratch& s, TrajectoryHistory& history) {
  history.samples = s.samples;
  for (std::uint16_t k = 0; k < s.samples; ++k) {
    history.t_s[k] = s.t_at[k];
    history.position_m[k] = s.p[k];
  }
  if (s.samples >= 2) {
    const std::uint16_t l = static_cast<std::uint16_t>(s.samples - 1);
    history.u_mps[l] = history.u_mps[l - 1];
    history.v_mps[l] = history.v_mps[l - 1];
    history.w_mps[l] = history.w_mps[l - 1];
    history.theta_rad[l] = history.theta_rad[l - 1];
    history.psi_rad[l] = history.psi_rad[l - 1];
    history.r_radps[l] = history.r_radps[l - 1];
    history.ground_speed_mps[l] = history.ground_speed_mps[l - 1];
    history.current_mps[l] = history.current_mps[l - 1];
  }
}

template <bool kDetail>
CostBreakdown ReferenceCost::run_controls(const Vec3f* ctrl, TrajectoryHistory* history) {
  ++evaluations_;
  Scratch s;
  s.samples = basis_->samples();
  reference_bspline(*basis_, ctrl, s.p);
  Sums sum;
  kinematics_pass(s, sum, history);
  coast_depth_pass(s, sum);
  obstacle_pass<kDetail>(s, sum);
  CostBreakdown out = assemble(s, sum);
  if (history != nullptr) finish_history(s, *history);
  return out;
}

// ---- BSplineBasis::evaluate as it was (firmware/plan/bspline.cpp at 50ae4b4), through the
// basis' accessors.
void reference_bspline(const BSplineBasis& basis, const Vec3f* control, Vec3f* positions) {
  for (std::uint16_t k = 0; k < basis.samples(); ++k) {
    const int first = basis.first_nonzero(k);
    float x = 0.0f, y = 0.0f, z = 0.0f;
    for (int i = first; i <= first + basis.degree(); ++i) {
      const float b = basis.weight(k, static_cast<std::uint8_t>(i));
      x += b * control[i].x();
      y += b * control[i].y();
      z += b * control[i].z();
    }
    positions[k] = Vec3f(x, y, z);
  }
}

// ---- the world lookups as they were (firmware/world/current_field.cpp, coast_map.cpp at 50ae4b4)

namespace {

float ref_clampf(float x, float lo, float hi) { return x < lo ? lo : (x > hi ? hi : x); }

void ref_axis_weights(float x, float origin, float spacing, std::uint16_t n, std::size_t& i0, float& t) {
  if (n < 2) {
    i0 = 0;
    t = 0.0f;
    return;
  }
  const float top = static_cast<float>(n - 1);
  const float f = ref_clampf((x - origin) / spacing, 0.0f, top);
  float fl = std::floor(f);
  if (fl > top - 1.0f) fl = top - 1.0f;
  i0 = static_cast<std::size_t>(fl);
  t = f - fl;
}

float ref_bilinear(const world::CoastMap& m, float u, float v) {
  std::uint32_t c0 = static_cast<std::uint32_t>(u);
  std::uint32_t r0 = static_cast<std::uint32_t>(v);
  if (c0 > m.cols()) c0 = m.cols();
  if (r0 > m.rows()) r0 = m.rows();
  const float fu = u - static_cast<float>(c0);
  const float fv = v - static_cast<float>(r0);
  const float t0 = m.padded_node_m(r0, c0), t1 = m.padded_node_m(r0, c0 + 1);
  const float b0 = m.padded_node_m(r0 + 1, c0), b1 = m.padded_node_m(r0 + 1, c0 + 1);
  const float a = t0 + fu * (t1 - t0);
  const float b = b0 + fu * (b1 - b0);
  return a + fv * (b - a);
}

}  // namespace

Vec3f reference_current_sample(const world::CurrentField& f, float north_m, float east_m, float depth_m) {
  if (!f.ready() || !std::isfinite(north_m) || !std::isfinite(east_m) || !std::isfinite(depth_m)) return Vec3f::Zero();
  std::size_t i0, j0, k0;
  float ti, tj, tk;
  ref_axis_weights(north_m, f.origin_north_m(), f.spacing_xy_m(), f.nx(), i0, ti);
  ref_axis_weights(east_m, f.origin_east_m(), f.spacing_xy_m(), f.ny(), j0, tj);
  ref_axis_weights(depth_m, f.origin_depth_m(), f.spacing_z_m(), f.nz(), k0, tk);
  const std::size_t k1 = f.nz() > 1 ? k0 + 1 : k0;
  const float wi0 = 1.0f - ti, wj0 = 1.0f - tj, wk0 = 1.0f - tk;
  const float c000 = wi0 * wj0 * wk0, c100 = ti * wj0 * wk0, c010 = wi0 * tj * wk0, c110 = ti * tj * wk0;
  const float c001 = wi0 * wj0 * tk, c101 = ti * wj0 * tk, c011 = wi0 * tj * tk, c111 = ti * tj * tk;
  const auto at = [&](std::size_t i, std::size_t j, std::size_t k) {
    return f.node(static_cast<std::uint16_t>(i), static_cast<std::uint16_t>(j), static_cast<std::uint16_t>(k));
  };
  const Vec3f n000 = at(i0, j0, k0), n100 = at(i0 + 1, j0, k0), n010 = at(i0, j0 + 1, k0),
              n110 = at(i0 + 1, j0 + 1, k0);
  const Vec3f n001 = at(i0, j0, k1), n101 = at(i0 + 1, j0, k1), n011 = at(i0, j0 + 1, k1),
              n111 = at(i0 + 1, j0 + 1, k1);
  Vec3f out;
  for (int a = 0; a < 3; ++a)
    out[a] = c000 * n000[a] + c100 * n100[a] + c010 * n010[a] + c110 * n110[a] + c001 * n001[a] + c101 * n101[a] +
             c011 * n011[a] + c111 * n111[a];
  return out;
}

float reference_coast_clearance_m(const world::CoastMap& m, float north_m, float east_m) {
  if (!m.ready() || !(north_m == north_m) || !(east_m == east_m)) return world::CoastMap::kNoClearance_m;
  const float cell = m.cell_m();
  const float inv = 1.0f / cell;
  const float top = m.south_m() + static_cast<float>(m.rows()) * cell;
  const float u = (east_m - m.west_m()) * inv + 0.5f;
  const float v = (top - north_m) * inv + 0.5f;
  const float umax = static_cast<float>(m.cols()) + 1.0f;
  const float vmax = static_cast<float>(m.rows()) + 1.0f;
  if (u >= 0.0f && u <= umax && v >= 0.0f && v <= vmax) return ref_bilinear(m, u, v);
  const float pu = u < 0.0f ? 0.0f : (u > umax ? umax : u);
  const float pv = v < 0.0f ? 0.0f : (v > vmax ? vmax : v);
  const float ring = ref_bilinear(m, pu, pv);
  const float du = u < 0.5f ? 0.5f - u : (u > umax - 0.5f ? u - (umax - 0.5f) : 0.0f);
  const float dv = v < 0.5f ? 0.5f - v : (v > vmax - 0.5f ? v - (vmax - 0.5f) : 0.0f);
  const float out = -fm::sqrtf(du * du + dv * dv) * cell;
  const float d = ring < out ? ring : out;
  return d > world::CoastMap::kNoClearance_m ? d : world::CoastMap::kNoClearance_m;
}

}  // namespace rdv::sil::bench
