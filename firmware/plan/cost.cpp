#include "firmware/plan/cost.hpp"

#include <cmath>

#include "firmware/core/fmath.hpp"
#include "firmware/core/simd.hpp"

namespace rdv::plan {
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
// excess_sq from e = |value| - limit (computed in a lane).
inline float excess_sq_of(float e, float limit) { return e > 0.0f ? (e * e) / (limit * limit) : 0.0f; }
// Bits 0..lanes-1 set (lanes of a group that lie on the path; at most simd::kLanes).
inline unsigned live_lanes(int lanes) { return lanes >= simd::kLanes ? (1u << simd::kLanes) - 1u : (1u << lanes) - 1u; }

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

// Coast clearance along a segment (docs/model.md): the distance field changes no faster than the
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

// ---- run_controls, pass by pass --------------------------------------------------------------
// The passes run in this order and share one Scratch and one Sums on the caller's stack. The
// collision sum (Eq. 14, 7th term) is built in a fixed order: coast segments, then samples (coast
// and depth), then obstacles, each in path order; another order would change the result's bits.
// Every pass is forced inline: GCC 12 -O2 keeps the ones called from both run_controls
// instantiations out of line, which costs about 3 % more instructions per evaluation (callgrind).

// Per-evaluation arrays (never outlive one run_controls).
struct RendezvousCost::Scratch {
  std::uint16_t samples = 0;
  Vec3f p[cap::kMaxSamples];                       // B-spline samples
  float t_at[cap::kMaxSamples + simd::kLanes];     // time since X0 at each sample (padded, as px)
  float coast_d[cap::kMaxSamples + simd::kLanes];  // coast clearance at each sample (1e30: no coast; padded)
  // Per segment, CoastMap::lipschitz_length_m of its horizontal extent; -1 for a segment too
  // short to fly, which the coast test skips. Written by the kinematics pass, which has d at hand.
  float coast_len[cap::kMaxSamples + simd::kLanes];
  // The samples again, one array per axis and padded with the last sample to whole lane groups:
  // the kinematics pass loads four consecutive segments' ends from them.
  float px[cap::kMaxSamples + simd::kLanes], py[cap::kMaxSamples + simd::kLanes], pz[cap::kMaxSamples + simd::kLanes];
};

// Per-evaluation running sums, apart from Scratch: the samples' address is handed to the
// B-spline, so across every later call (current, coast) the compiler must assume Scratch
// changed; these stay in registers instead (the same bits either way; 3 % fewer instructions
// per evaluation than with the sums inside Scratch, callgrind on bench_cost).
struct RendezvousCost::Sums {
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
struct RendezvousCost::SegmentState {
  float u = 0.0f, v = 0.0f, w = 0.0f, theta = 0.0f, psi = 0.0f, r = 0.0f, ground = 0.0f;
  Vec3f c = Vec3f::Zero();  // current at the midpoint
};

// Four segments' kinematics, one per lane (kinematics_lanes).
struct RendezvousCost::SegmentLanes {
  simd::F4 dx, dy, dz, len2, len, cx, cy, cz, dt, cos_psi, sin_psi, cos_th, sin_th, over_u, over_v;
  simd::I4 flown, unflyable, heading, steep;
};

// Chunk boxes of the path and the chunks' time windows (mission time): they do not depend on the
// obstacle, so they are built once per evaluation, with the whole path's box.
struct RendezvousCost::PathChunks {
  Vec3f lo[kMaxChunks], hi[kMaxChunks];
  float ta[kMaxChunks], tb[kMaxChunks];
  Vec3f path_lo, path_hi;
  std::uint16_t count = 0;
  // The same boxes and windows one array per quantity, padded with the last chunk to whole lane
  // groups: the first culling test runs on four chunks at a time.
  static constexpr std::size_t kPadded = (kMaxChunks + simd::kLanes - 1) / simd::kLanes * simd::kLanes;
  float lo4[3][kPadded], hi4[3][kPadded], ta4[kPadded], tb4[kPadded];
};

// Kinematics of one segment d = p[k+1] - p[k] of squared length len2 (Eq. 3-7; docs/planner.md
// "Kinematics along the path"): the crab-angle ground speed in the current at the midpoint, the
// body-frame velocities, pitch and yaw rate, and their state-bound terms (Eq. 11, Eq. 14 2nd-5th
// terms, summed here and averaged in assemble). Returns the segment time.
[[gnu::always_inline]] inline float RendezvousCost::fly_segment(Sums& sum, const Vec3f& d, float len2, bool detail,
                                                                SegmentState& st) const {
  const float len = fm::sqrtf(len2);
  sum.length += len;
  const Vec3f t = d / len;
  const Vec3f& c = st.c;  // Eq. 6, the current at the midpoint (sampled by the caller)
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
  yaw_rate(sum, cos_psi, sin_psi, dt, detail, st);
  if (detail) st.psi = fm::atan2_fast(sin_psi, cos_psi);
  return dt;
}

// Yaw rate (Eq. 5): heading change between consecutive segments over the time between their
// midpoints, the angle wrapped to (-pi, pi] by atan2 of cross and dot products; then this
// segment becomes the previous one.
[[gnu::always_inline]] inline void RendezvousCost::yaw_rate(Sums& sum, float cos_psi, float sin_psi, float dt,
                                                            bool detail, SegmentState& st) const {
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
  sum.prev_cos_psi = cos_psi;
  sum.prev_sin_psi = sin_psi;
  sum.prev_dt = dt;
  sum.have_prev = true;
}

// Pass 1, kinematics (Eq. 3-8): every segment's time (a segment shorter than a millimetre takes
// none), hence t_at and tf, and the state-bound sums; the per-segment states if a history is
// requested.
[[gnu::always_inline]] inline void RendezvousCost::kinematics_pass(Scratch& s, Sums& sum,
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
      if (world_.current != nullptr) {
        const Vec3f mid = 0.5f * (s.p[k] + s.p[k + 1]);
        st.c = world_.current->sample(mid.x(), mid.y(), mid.z());
      }
      dt = fly_segment(sum, d, len2, history != nullptr, st);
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

// The samples (written one array per axis by BSplineBasis::evaluate_axes) as points too, and the
// axis arrays padded with the last sample to whole lane groups.
[[gnu::always_inline]] inline void RendezvousCost::pad_samples(Scratch& s) {
  const std::uint16_t n = s.samples;
  for (std::uint16_t k = 0; k < n; ++k) s.p[k] = Vec3f(s.px[k], s.py[k], s.pz[k]);
  for (std::uint16_t k = n; k < n + simd::kLanes; ++k) {
    s.px[k] = s.px[n - 1];
    s.py[k] = s.py[n - 1];
    s.pz[k] = s.pz[n - 1];
  }
}

// The sums of a group of four segments that are all flown and have their own heading (the usual
// case): the yaw-rate test of yaw_rate() and the excess terms in lanes (the previous heading of
// lane l is lane l - 1's), then added one segment at a time in path order, as before. A division
// that excess_sq_of would skip gets a finite operand and its lane is not used.
[[gnu::always_inline]] inline void RendezvousCost::group_sums(Scratch& s, Sums& sum, std::uint16_t k0, int lanes,
                                                              const SegmentLanes& g) const {
  using simd::F4;
  const F4 zero = simd::splat(0.0f);
  const F4 prev_c{sum.prev_cos_psi, g.cos_psi[0], g.cos_psi[1], g.cos_psi[2]};
  const F4 prev_s{sum.prev_sin_psi, g.sin_psi[0], g.sin_psi[1], g.sin_psi[2]};
  const F4 prev_dt{sum.prev_dt, g.dt[0], g.dt[1], g.dt[2]};
  const F4 cross = prev_c * g.sin_psi - prev_s * g.cos_psi;
  const F4 dot = prev_c * g.cos_psi + prev_s * g.sin_psi;
  const F4 h = 0.5f * (prev_dt + g.dt);
  const simd::I4 inside = (dot > 0.0f) & (simd::abs(cross) < kYawSafety * limits_.r_max_radps * h * dot);
  const F4 ex_u = simd::select(g.over_u > 0.0f, (g.over_u * g.over_u) / (limits_.u_max_mps * limits_.u_max_mps), zero);
  const F4 ex_v = simd::select(g.over_v > 0.0f, (g.over_v * g.over_v) / (limits_.v_max_mps * limits_.v_max_mps), zero);
  const F4 an = g.dx < 0.0f ? -g.dx : g.dx, ae = g.dy < 0.0f ? -g.dy : g.dy;  // CoastMap::lipschitz_length_m
  simd::store(s.coast_len + k0, an + ae);  // Scratch::coast_len is padded to whole lane groups
  for (int l = 0; l < lanes; ++l) {
    const std::uint16_t k = static_cast<std::uint16_t>(k0 + l);
    sum.length += g.len[l];
    if (g.unflyable[l]) {
      ++sum.unflyable;
      sum.sum_surge += 1.0f;
    }
    sum.sum_surge += ex_u[l];
    sum.sum_sway += ex_v[l];
    if (g.steep[l]) sum.sum_pitch += excess_sq(fm::atan2_fast(g.sin_th[l], g.cos_th[l]), limits_.theta_max_rad);
    if ((l > 0 || sum.have_prev) && !inside[l]) {
      const float r = h[l] > 0.0f ? fm::atan2_fast(cross[l], dot[l]) / h[l] : 0.0f;
      sum.sum_yaw += excess_sq(r, limits_.r_max_radps);
    }
    s.t_at[k + 1] = s.t_at[k] + g.dt[l];
  }
  sum.prev_cos_psi = g.cos_psi[lanes - 1];
  sum.prev_sin_psi = g.sin_psi[lanes - 1];
  sum.prev_dt = g.dt[lanes - 1];
  sum.have_prev = true;
}

// Pass 1 without a history (evaluate() and evaluate_detailed without one): the same sums, four
// segments per step (docs/performance-planner.md, "Lanes"). Every per-segment quantity of
// fly_segment is computed in one lane each with the same operations in the same order (sqrt and
// / are exact per lane); lanes of segments too short to fly, and divisions and square roots the
// scalar code skips, get harmless operands (1, 0) so that no lane traps, and their results are
// never used. The sums are then added segment by segment in path order, exactly as before. A
// segment whose heading falls back on the previous one (|water velocity| <= 1e-6) goes through
// fly_segment itself.
[[gnu::always_inline]] inline void RendezvousCost::kinematics_lanes(Scratch& s, Sums& sum) const {
  const std::uint16_t n = s.samples;
  s.t_at[0] = 0.0f;
  // Four lane groups (16 segments) at a time: their lane arithmetic first, with no branch in
  // between, so that the divisions and square roots of different groups overlap; then the
  // groups' sums in path order.
  constexpr std::uint16_t kBlock = 4 * simd::kLanes;
  for (std::uint16_t b0 = 0; b0 + 1 < n; b0 = static_cast<std::uint16_t>(b0 + kBlock)) {
    SegmentLanes g[kBlock / simd::kLanes];
    int groups = 0;
    for (std::uint16_t k0 = b0; k0 + 1 < n && k0 < b0 + kBlock; k0 = static_cast<std::uint16_t>(k0 + simd::kLanes))
      segment_lanes(s, k0, g[groups++]);
    for (int q = 0; q < groups; ++q) group_in_order(s, sum, static_cast<std::uint16_t>(b0 + q * simd::kLanes), g[q]);
  }
}

// The sums of one lane group in path order: group_sums for the usual group, else segment by
// segment (a segment too short to fly, or one whose heading falls back on the previous one).
[[gnu::always_inline]] inline void RendezvousCost::group_in_order(Scratch& s, Sums& sum, std::uint16_t k0,
                                                                  const SegmentLanes& g) const {
  const std::uint16_t n = s.samples;
  const int lanes = n - 1 - k0 < simd::kLanes ? n - 1 - k0 : simd::kLanes;
  const simd::I4 live = simd::I4{0, 1, 2, 3} < lanes;
  if (!simd::any(live & ~(g.flown & g.heading))) {  // the usual group: every segment flown, with its heading
    group_sums(s, sum, k0, lanes, g);
    return;
  }
  for (int l = 0; l < lanes; ++l) {
    const std::uint16_t k = static_cast<std::uint16_t>(k0 + l);
    if (!g.flown[l]) {
      s.coast_len[k] = -1.0f;
      s.t_at[k + 1] = s.t_at[k] + 0.0f;
      continue;
    }
    s.coast_len[k] = world::CoastMap::lipschitz_length_m(g.dx[l], g.dy[l]);
    SegmentState st;
    if (!g.heading[l]) {
      st.c = Vec3f(g.cx[l], g.cy[l], g.cz[l]);
      s.t_at[k + 1] = s.t_at[k] + fly_segment(sum, Vec3f(g.dx[l], g.dy[l], g.dz[l]), g.len2[l], false, st);
      continue;
    }
    sum.length += g.len[l];
    if (g.unflyable[l]) {
      ++sum.unflyable;
      sum.sum_surge += 1.0f;
    }
    sum.sum_surge += excess_sq_of(g.over_u[l], limits_.u_max_mps);
    sum.sum_sway += excess_sq_of(g.over_v[l], limits_.v_max_mps);
    if (g.steep[l]) sum.sum_pitch += excess_sq(fm::atan2_fast(g.sin_th[l], g.cos_th[l]), limits_.theta_max_rad);
    yaw_rate(sum, g.cos_psi[l], g.sin_psi[l], g.dt[l], false, st);
    s.t_at[k + 1] = s.t_at[k] + g.dt[l];
  }
}

// fly_segment's per-segment quantities for segments k0..k0+3, one per lane (padded samples).
[[gnu::always_inline]] inline void RendezvousCost::segment_lanes(const Scratch& s, std::uint16_t k0,
                                                                 SegmentLanes& g) const {
  using simd::F4;
  const F4 zero = simd::splat(0.0f), one = simd::splat(1.0f);
  const F4 ax = simd::load(s.px + k0), ay = simd::load(s.py + k0), az = simd::load(s.pz + k0);
  const F4 bx = simd::load(s.px + k0 + 1), by = simd::load(s.py + k0 + 1), bz = simd::load(s.pz + k0 + 1);
  g.dx = bx - ax;
  g.dy = by - ay;
  g.dz = bz - az;
  g.len2 = g.dx * g.dx + (g.dy * g.dy + g.dz * g.dz);  // Vec3f::squaredNorm: x + (y + z)
  g.flown = g.len2 > kTinySegmentM * kTinySegmentM;
  g.len = simd::select(g.flown, simd::sqrt(g.len2), one);
  const F4 tx = g.dx / g.len, ty = g.dy / g.len, tz = g.dz / g.len;
  g.cx = g.cy = g.cz = zero;
  if (world_.current != nullptr)
    world_.current->sample4(0.5f * (ax + bx), 0.5f * (ay + by), 0.5f * (az + bz), g.cx, g.cy, g.cz);
  const F4 cpar = g.cx * tx + (g.cy * ty + g.cz * tz);  // Vec3f::dot: x + (y + z)
  const F4 rx = g.cx - cpar * tx, ry = g.cy - cpar * ty, rz = g.cz - cpar * tz;
  const F4 disc = speed2_ - (rx * rx + (ry * ry + rz * rz));
  const simd::I4 real = disc >= 0.0f;
  F4 ground = simd::select(real, cpar + simd::sqrt(simd::select(real, disc, zero)), simd::splat(-1.0f));
  g.unflyable = !(ground > kGroundSpeedFloorMps);
  ground = simd::select(g.unflyable, simd::splat(kGroundSpeedFloorMps), ground);
  g.dt = g.len / ground;
  const F4 gx = ground * tx, gy = ground * ty, gz = ground * tz;
  const F4 wx = gx - g.cx, wy = gy - g.cy;
  const F4 wh = simd::sqrt(wx * wx + wy * wy);
  g.heading = wh > 1e-6f;
  const F4 whs = simd::select(g.heading, wh, one);
  g.cos_psi = wx / whs;
  g.sin_psi = wy / whs;
  const F4 horiz = simd::sqrt(g.dx * g.dx + g.dy * g.dy);
  g.cos_th = horiz / g.len;
  g.sin_th = -g.dz / g.len;
  const F4 u = gx * g.cos_psi * g.cos_th + gy * g.sin_psi * g.cos_th - gz * g.sin_th;
  const F4 v = -gx * g.sin_psi + gy * g.cos_psi;
  // |u| - u_max and |v| - v_max; excess_sq's square and division only where positive (above).
  g.over_u = simd::abs(u) - limits_.u_max_mps;
  g.over_v = simd::abs(v) - limits_.v_max_mps;
  g.steep = simd::abs(g.dz) > tan_theta_max_ * horiz;
}

// Pass 2, coast and depth clearance (Eq. 14, 7th term; docs/planner.md "Clearance along whole
// segments"): the coast along every flown segment still ahead (the Lipschitz test, bisected
// where it fails), then the coast and the depth limits at every sample still ahead.
// The segment and sample tests run four at a time and only the lanes that fail them (usually
// none) are handled one by one, lowest first, so the collision sum gets the same additions in
// the same order. evaluate() does not report the minimum coast clearance, so without kDetail the
// sample loop skips it.
template <bool kDetail>
[[gnu::always_inline]] inline void RendezvousCost::coast_depth_pass(Scratch& s, Sums& sum) const {
  using simd::F4;
  const std::uint16_t n = s.samples;
  const float margin = weights_.coast_margin_m;
  const float from = problem_.check_from_s;
  for (std::uint16_t k = 0; k < n; k = static_cast<std::uint16_t>(k + simd::kLanes)) {  // padded samples
    const F4 d = world_.coast != nullptr ? world_.coast->clearance4(simd::load(s.px + k), simd::load(s.py + k))
                                         : simd::splat(1e30f);
    simd::store(s.coast_d + k, d);
  }
  for (std::uint16_t k = n; k < n + simd::kLanes; ++k) s.coast_d[k] = s.coast_d[n - 1];  // finite padding
  if (world_.coast != nullptr) {
    for (std::uint16_t k0 = 0; k0 + 1 < n; k0 = static_cast<std::uint16_t>(k0 + simd::kLanes)) {
      // Per segment: flown, still ahead, and the first test of coast_segment_violation fails.
      const F4 len = simd::load(s.coast_len + k0);
      const F4 da = simd::load(s.coast_d + k0) - margin, db = simd::load(s.coast_d + k0 + 1) - margin;
      const simd::I4 test = ~(len < 0.0f) & (simd::load(s.t_at + k0 + 1) >= from) & ~(da + db >= len);
      for (unsigned left = simd::bits(test) & live_lanes(n - 1 - k0); left != 0; left &= left - 1u) {
        const int l = __builtin_ctz(left);
        const std::uint16_t k = static_cast<std::uint16_t>(k0 + l);
        const float viol = coast_segment_violation(s.p[k], s.p[k + 1], da[l], db[l], kCoastSubdivisionDepth);
        sum.collision += viol * viol * inv_margin2_;
      }
    }
  }
  if (!kDetail) {
    for (std::uint16_t k0 = 0; k0 < n; k0 = static_cast<std::uint16_t>(k0 + simd::kLanes)) {
      const F4 dm = simd::load(s.coast_d + k0) - margin, z = simd::load(s.pz + k0);
      const F4 above = z - limits_.depth_min_m, below = limits_.depth_max_m - z;
      const simd::I4 test = ~(simd::load(s.t_at + k0) < from) & ((dm < 0.0f) | (above < 0.0f) | (below < 0.0f));
      for (unsigned left = simd::bits(test) & live_lanes(n - k0); left != 0; left &= left - 1u) {
        const int l = __builtin_ctz(left);
        if (dm[l] < 0.0f) sum.collision += dm[l] * dm[l] * inv_margin2_;
        if (above[l] < 0.0f) sum.collision += above[l] * above[l] * inv_margin2_;
        if (below[l] < 0.0f) sum.collision += below[l] * below[l] * inv_margin2_;
      }
    }
    return;
  }
  for (std::uint16_t k = 0; k < n; ++k) {
    if (s.t_at[k] < from) continue;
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
[[gnu::always_inline]] inline void RendezvousCost::build_chunks(Scratch& s, PathChunks& ch) const {
  for (std::uint16_t k = s.samples; k < s.samples + simd::kLanes; ++k) s.t_at[k] = s.t_at[s.samples - 1];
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
  for (std::size_t c = 0; c < PathChunks::kPadded; ++c) {
    const std::size_t from = c < ch.count ? c : ch.count - 1u;
    for (int a = 0; a < 3; ++a) {
      ch.lo4[a][c] = ch.lo[from][a];
      ch.hi4[a][c] = ch.hi[from][a];
    }
    ch.ta4[c] = ch.ta[from];
    ch.tb4[c] = ch.tb[from];
  }
}

// The parameters of ObstacleForecast::centre_at, broadcast once per obstacle (not per call).
struct RendezvousCost::ObstacleLanes {
  simd::F4 t0, horizon, pos[3], vel[3];
  explicit ObstacleLanes(const world::ObstacleForecast& ob)
      : t0(simd::splat(ob.t0_s)),
        horizon(simd::splat(ob.horizon_s)),
        pos{simd::splat(ob.position_m.x()), simd::splat(ob.position_m.y()), simd::splat(ob.position_m.z())},
        vel{simd::splat(ob.velocity_mps.x()), simd::splat(ob.velocity_mps.y()), simd::splat(ob.velocity_mps.z())} {}
};

// Segments k0..k1-1 of one chunk against obstacle ob (docs/planner.md "Obstacles,
// spatio-temporally"): in the obstacle's frame both move linearly within a segment, so the
// closest approach is a point-to-segment distance, compared with the 2-sigma boundary at the
// segment's end time plus the margin.
template <bool kDetail>
[[gnu::always_inline]] inline void RendezvousCost::chunk_segments(const Scratch& s, Sums& sum,
                                                                  const world::ObstacleForecast& ob,
                                                                  const ObstacleLanes& ol, std::uint16_t k0,
                                                                  std::uint16_t k1, float boundary_tb,
                                                                  bool monotone) const {
  using simd::F4;
  using simd::I4;
  const float t0 = problem_.t0_s;
  // A segment whose closest approach exceeds the chunk's largest boundary plus the margin
  // adds exactly 0; evaluate() skips the rest of its work (the exact minimum clearance is
  // only reported by the detailed evaluations).
  const float skip2 =
      (boundary_tb + weights_.obstacle_margin_m) * (boundary_tb + weights_.obstacle_margin_m) * kClearSkipFactor;
  const F4 zero = simd::splat(0.0f), one = simd::splat(1.0f);
  // Four segments per step: the obstacle's centre at both ends of each (centre_at, the same
  // operations per lane), the closest approach in the obstacle's frame and its square. Lanes past
  // k1 read the padded samples and times and are not used.
  for (std::uint16_t g = k0; g < k1; g = static_cast<std::uint16_t>(g + simd::kLanes)) {
    const F4 ta = t0 + simd::load(s.t_at + g), tb = t0 + simd::load(s.t_at + g + 1);
    F4 ca[3], cb[3];
    centre4(ol, ta, ca);
    centre4(ol, tb, cb);
    const F4 ax = simd::load(s.px + g) - ca[0], ay = simd::load(s.py + g) - ca[1], az = simd::load(s.pz + g) - ca[2];
    const F4 bx = simd::load(s.px + g + 1) - cb[0], by = simd::load(s.py + g + 1) - cb[1];
    const F4 bz = simd::load(s.pz + g + 1) - cb[2];
    const F4 abx = bx - ax, aby = by - ay, abz = bz - az;
    const F4 ab2 = abx * abx + (aby * aby + abz * abz);
    const I4 moves = ab2 > 0.0f;
    F4 f = simd::select(moves, -(ax * abx + (ay * aby + az * abz)) / simd::select(moves, ab2, one), zero);
    f = simd::select(f < 0.0f, zero, simd::select(f > 1.0f, one, f));
    const F4 ex = ax + f * abx, ey = ay + f * aby, ez = az + f * abz;
    const F4 dist2 = ex * ex + (ey * ey + ez * ez);
    const int lanes = k1 - g < simd::kLanes ? k1 - g : simd::kLanes;
    for (int l = 0; l < lanes; ++l) {
      const std::uint16_t k = static_cast<std::uint16_t>(g + l);
      if (s.t_at[k + 1] < problem_.check_from_s) continue;  // already flown
      if (!kDetail && monotone && dist2[l] > skip2) continue;
      const float dist = fm::sqrtf(dist2[l]);  // == (a + f * ab).norm()
      const float clear = dist - ob.boundary_at(tb[l]);
      if (clear < sum.min_obst) sum.min_obst = clear;
      const float dd = clear - weights_.obstacle_margin_m;
      if (dd < 0.0f) sum.collision += dd * dd * inv_margin2_;
    }
  }
}

// ObstacleForecast::centre_at at four times (the same operations per lane).
[[gnu::always_inline]] inline void RendezvousCost::centre4(const ObstacleLanes& ob, simd::F4 t, simd::F4* c) {
  const simd::F4 d = t - ob.t0;
  simd::F4 el = simd::select(t > ob.t0, d, simd::splat(0.0f));  // elapsed()
  el = simd::select(el < ob.horizon, el, ob.horizon);
  const simd::F4 dt = simd::select(t < ob.t0, d, el);  // before t0: plain extrapolation
  for (int a = 0; a < 3; ++a) c[a] = ob.pos[a] + ob.vel[a] * dt;
}

// One obstacle against the whole path: culled first by the whole path's box, then chunk by
// chunk by the boxes swept over the chunks' time windows (docs/performance-planner.md, items 2
// and 3); only the chunks left are checked segment by segment.
template <bool kDetail>
[[gnu::always_inline]] inline void RendezvousCost::obstacle_terms(const Scratch& s, Sums& sum, const PathChunks& ch,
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
  // Chunk box of the path and the obstacle's reach over the chunk's time window, four chunks at a
  // time (the same operations per lane as the scalar test; a box test is a decision, and equal
  // operands give the equal decision). With the (larger) boundary at the end of the plan first:
  // apart then means apart with the chunk's own boundary too (the same decision), and saves its
  // square root.
  const float margin = weights_.obstacle_margin_m;
  const ObstacleLanes ol(ob);
  for (std::size_t c0 = 0; c0 < ch.count; c0 += simd::kLanes) {
    const simd::F4 ta = simd::load(ch.ta4 + c0), tb = simd::load(ch.tb4 + c0);
    simd::F4 cmid[3];
    centre4(ol, 0.5f * (ta + tb), cmid);
    const simd::F4 sweep = 0.5f * vel * (tb - ta);
    simd::I4 apart = simd::splat_i(0);
    if (monotone) {
      const simd::F4 reach = sweep + boundary_end + margin;
      for (int a = 0; a < 3; ++a)
        apart |= (cmid[a] + reach < simd::load(ch.lo4[a] + c0)) | (cmid[a] - reach > simd::load(ch.hi4[a] + c0));
    }
    const std::size_t lanes = ch.count - c0 < simd::kLanes ? ch.count - c0 : simd::kLanes;
    // Only the chunks left (usually none): their lanes' bits, lowest first (path order).
    for (unsigned left = simd::bits(~apart) & ((1u << lanes) - 1u); left != 0; left &= left - 1u) {
      const int l = __builtin_ctz(left);
      const std::size_t chunk = c0 + static_cast<std::size_t>(l);
      const std::uint16_t k0 = static_cast<std::uint16_t>(chunk * kChunk);
      const std::uint16_t k1 = static_cast<std::uint16_t>((k0 + kChunk < n - 1) ? k0 + kChunk : n - 1);
      const float boundary_tb = ob.boundary_at(tb[l]);  // >= every segment's boundary in the chunk
      const float reach = sweep[l] + boundary_tb + margin;
      const Vec3f c(cmid[0][l], cmid[1][l], cmid[2][l]);
      if (box_apart(c, reach, ch.lo[chunk], ch.hi[chunk])) continue;  // far from this chunk
      chunk_segments<kDetail>(s, sum, ob, ol, k0, k1, boundary_tb, monotone);
    }
  }
}

// Pass 3, obstacles (Eq. 14, 7th term, spatio-temporally; docs/model.md "Cost"): every segment still
// ahead against every obstacle where it will be when the vehicle flies that segment.
template <bool kDetail>
[[gnu::always_inline]] inline void RendezvousCost::obstacle_pass(Scratch& s, Sums& sum) const {
  if (world_.obstacle_count == 0) return;
  PathChunks ch;
  build_chunks(s, ch);
  for (std::size_t o = 0; o < world_.obstacle_count; ++o) obstacle_terms<kDetail>(s, sum, ch, world_.obstacles[o]);
}

// Pass 4, assembly of Eq. 14: the time term (Eq. 8), the mean state-bound terms, the time window
// (Eq. 12), collision and terminal terms, their weighted sum, the violation and feasibility.
[[gnu::always_inline]] inline CostBreakdown RendezvousCost::assemble(const Scratch& s, const Sums& sum) const {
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
[[gnu::always_inline]] inline void RendezvousCost::finish_history(const Scratch& s, TrajectoryHistory& history) {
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
CostBreakdown RendezvousCost::run_controls(const Vec3f* ctrl, TrajectoryHistory* history) {
  ++evaluations_;
  Scratch s;
  s.samples = basis_->samples();
  basis_->evaluate_axes(ctrl, s.px, s.py, s.pz);
  pad_samples(s);
  Sums sum;
  if (history != nullptr)
    kinematics_pass(s, sum, history);
  else
    kinematics_lanes(s, sum);
  // Finite padding for the lane tests of the later passes (their lanes past the path are unused).
  for (std::uint16_t k = s.samples; k < s.samples + simd::kLanes; ++k) s.t_at[k] = s.t_at[s.samples - 1];
  for (std::uint16_t k = static_cast<std::uint16_t>(s.samples - 1); k < s.samples + simd::kLanes; ++k)
    s.coast_len[k] = -1.0f;
  coast_depth_pass<kDetail>(s, sum);
  obstacle_pass<kDetail>(s, sum);
  CostBreakdown out = assemble(s, sum);
  if (history != nullptr) finish_history(s, *history);
  return out;
}

}  // namespace rdv::plan
