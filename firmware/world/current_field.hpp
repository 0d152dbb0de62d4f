// world/current_field.hpp — the firmware's belief of the ocean current (paper Eq. 19-22 give
// the truth model, which lives in sil/; here is only what the vehicle knows).
// Owns: a gridded 3-D field (u north, v east, w down, m/s) sized by cap::kCurrentMaxNodesXY and
// cap::kCurrentMaxLayers, initialised from a forecast handed over through the HAL and corrected
// by HADCP profiles near the vehicle; a version number that moves on a significant change (a
// re-planning trigger). Never: allocates, reads files, or knows the truth model.
//
// HADCP blending (docs/ocean-currents.md, "HADCP blending"): each valid cell sits at
// nav + range * (cos beam, sin beam) at the profile depth; its innovation (measured minus
// sampled horizontal velocity, all taken against the grid before this profile) is spread to
// the nodes around it with a separable Gaussian weight w (sigma = one horizontal spacing and half
// a vertical spacing, cut at 3 sigma); node p moves by gain * sum_c(w_pc d_c) / (sum_c w_pc + R).
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "firmware/core/capacity.hpp"
#include "firmware/core/math.hpp"
#include "firmware/core/simd.hpp"
#include "firmware/core/status.hpp"
#include "hal/types.hpp"

namespace rdv::world {

// Why a cell or profile was refused; the sums are in CurrentFieldStats::cells_rejected and
// profiles_rejected, the breakdown helps a reviewer of a mission log.
struct CurrentRejects {
  std::uint32_t not_finite = 0;       // NaN/inf range, velocity or correlation
  std::uint32_t bad_range = 0;        // range <= 0 or > kHadcpMaxRangeM
  std::uint32_t too_fast = 0;         // |velocity| > kHadcpMaxSpeedMps
  std::uint32_t low_correlation = 0;  // correlation < kHadcpMinCorrelation
  std::uint32_t off_grid = 0;         // cell position outside the grid's horizontal extent
};

struct CurrentFieldStats {
  std::uint32_t profiles_used = 0;
  std::uint32_t cells_used = 0;
  std::uint32_t cells_rejected = 0;     // NaN/inf, out of range, low correlation, off-grid
  std::uint32_t profiles_rejected = 0;  // bad header: count, depth, time or heading; bad nav
  CurrentRejects cell_reasons{};
  float last_max_correction_mps = 0.0f;  // largest node change made by the last profile
};

class CurrentField {
 public:
  // Cell acceptance bounds (a profiler's blanking and range; sea currents stay below 5 m/s).
  static constexpr float kHadcpMaxRangeM = 150.0f;
  static constexpr float kHadcpMaxSpeedMps = 5.0f;
  static constexpr float kHadcpMinCorrelation = 0.5f;
  // A profile must be measured within this time of the navigation fix that places it.
  static constexpr hal::TimeUs kMaxNavSkewUs = 1000000;
  // Largest forecast value accepted at init: anything faster is a corrupt forecast.
  static constexpr float kForecastMaxSpeedMps = 20.0f;
  // Blending: fraction of the innovation applied at most per profile, and R, the weight of the
  // forecast relative to one co-located cell (larger R = trust the forecast more).
  static constexpr float kBlendGain = 0.5f;
  static constexpr float kBlendForecastWeight = 1.0f;
  // Significance threshold until set_significance_mps() says otherwise.
  static constexpr float kDefaultSignificanceMps = 0.1f;

  // Copies the forecast grid (validated: sizes within capacity, at least 2 x 2 horizontal nodes,
  // non-null arrays, finite values below kForecastMaxSpeedMps, finite positive spacing, finite
  // origin). On success the field is ready and version() increments (a new forecast is a new
  // world); on failure the field is not ready and keeps nothing of the view.
  Status init(const hal::CurrentForecastView& forecast);
  bool ready() const { return ready_; }

  // Trilinear sample at a local NED position; positions outside the grid are clamped to its
  // edge (the forecast is the best belief there is). Not ready or a non-finite position: zero.
  // Defined below, inline: the planner's cost calls it for every path segment (issue 12,
  // docs/performance-planner.md); the same bits as the out-of-line version it replaced
  // (sil/bench/cost_reference.cpp keeps that one, tests/plan_cost compares them).
  inline Vec3f sample(float north_m, float east_m, float depth_m) const;
  // sample() at four positions at once (one per lane): the same bits as four sample() calls.
  inline void sample4(simd::F4 north_m, simd::F4 east_m, simd::F4 depth_m, simd::F4& u, simd::F4& v, simd::F4& w) const;

  // Blends one HADCP profile into the grid near the vehicle (scheme above). Bad cells are
  // rejected and counted, never stored. Returns Ok if at least one cell was used, Empty if the
  // profile was sound but no cell passed, or the reason the whole profile was refused.
  Status assimilate(const hal::HadcpProfile& profile, const hal::NavEstimate& nav);

  // Increments whenever the accumulated correction since the last increment exceeds the
  // significance threshold; the re-planner compares it with the version it planned on.
  std::uint32_t version() const { return version_; }
  // Threshold in m/s; non-finite or non-positive values are ignored (the old one stays).
  void set_significance_mps(float threshold);
  float significance_mps() const { return significance_mps_ > 0.0f ? significance_mps_ : kDefaultSignificanceMps; }
  // Counters run for the life of the object (across re-inits), like the scheduler's.
  const CurrentFieldStats& stats() const { return stats_; }
  void reset_stats() { stats_ = CurrentFieldStats{}; }

  std::uint16_t nx() const { return nx_; }
  std::uint16_t ny() const { return ny_; }
  std::uint16_t nz() const { return nz_; }
  // Node value (u, v, w) at grid index (i north, j east, k down); indices are clamped.
  Vec3f node(std::uint16_t i, std::uint16_t j, std::uint16_t k) const;
  // The grid's geometry as init stored it (spacing_z_m is 1 for a single layer).
  float origin_north_m() const { return origin_north_m_; }
  float origin_east_m() const { return origin_east_m_; }
  float origin_depth_m() const { return origin_depth_m_; }
  float spacing_xy_m() const { return spacing_xy_m_; }
  float spacing_z_m() const { return spacing_z_m_; }

 private:
  static constexpr std::size_t kMaxNodes = cap::kCurrentMaxNodesXY * cap::kCurrentMaxNodesXY * cap::kCurrentMaxLayers;
  std::size_t index(std::size_t i, std::size_t j, std::size_t k) const { return (k * ny_ + j) * nx_ + i; }
  static inline void axis_weights(float x, float origin, float spacing, std::uint16_t n, std::size_t& i0, float& t);
  static inline void axis_weights4(simd::F4 x, float origin, float spacing, std::uint16_t n, simd::I4& i0, simd::F4& t);
  // The steps of assimilate(), in order (docs/ocean-currents.md "HADCP blending").
  struct CellInnovation;
  Status check_profile(const hal::HadcpProfile& p, const hal::NavEstimate& nav) const;
  std::size_t innovations(const hal::HadcpProfile& p, const hal::NavEstimate& nav, float fk, CellInnovation* cells);
  float spread(const CellInnovation* cells, std::size_t used, float fk);

  // Node q's (u, v, w) at uvw_[3q], uvw_[3q + 1], uvw_[3q + 2]: one four-float load reads a node's
  // three components (sample4), the one float more keeps the last node's load inside the array.
  float uvw_[3 * kMaxNodes + 1] = {};
  std::uint16_t nx_ = 0, ny_ = 0, nz_ = 0;
  float spacing_xy_m_ = 0.0f, spacing_z_m_ = 0.0f;
  float origin_north_m_ = 0.0f, origin_east_m_ = 0.0f, origin_depth_m_ = 0.0f;
  // 0 means kDefaultSignificanceMps: every member starts at zero, so a static CurrentField
  // lands in .bss (665 KB of RAM at 71 x 71 x 11 nodes) instead of .data (which would cost as much flash).
  float significance_mps_ = 0.0f;
  float pending_change_mps_ = 0.0f;
  hal::TimeUs last_profile_us_ = 0;
  bool have_profile_ = false;
  std::uint32_t version_ = 0;
  CurrentFieldStats stats_{};
  bool ready_ = false;
};

// Fractional node coordinate along one axis, clamped to [0, n-1]; i0 is the lower node of the
// interpolation interval (at most n-2, so i0+1 is always a node) and t the weight of i0+1.
// floor(f) of the clamped f >= 0 is its integer truncation (a conversion instead of a libm call
// on targets without a rounding instruction); -0 is clamped to +0 so that t = f - floor(f) keeps
// its +0 (the bits of the version with std::floor).
inline void CurrentField::axis_weights(float x, float origin, float spacing, std::uint16_t n, std::size_t& i0,
                                       float& t) {
  if (n < 2) {
    i0 = 0;
    t = 0.0f;
    return;
  }
  const float top = static_cast<float>(n - 1);
  const float q = (x - origin) / spacing;
  const float f = q > 0.0f ? (q > top ? top : q) : 0.0f;
  float fl = static_cast<float>(static_cast<std::int32_t>(f));
  if (fl > top - 1.0f) fl = top - 1.0f;
  i0 = static_cast<std::size_t>(fl);
  t = f - fl;
}

inline Vec3f CurrentField::sample(float north_m, float east_m, float depth_m) const {
  if (!ready_ || !std::isfinite(north_m) || !std::isfinite(east_m) || !std::isfinite(depth_m)) return Vec3f::Zero();
  std::size_t i0, j0, k0;
  float ti, tj, tk;
  axis_weights(north_m, origin_north_m_, spacing_xy_m_, nx_, i0, ti);
  axis_weights(east_m, origin_east_m_, spacing_xy_m_, ny_, j0, tj);
  axis_weights(depth_m, origin_depth_m_, spacing_z_m_, nz_, k0, tk);
  const std::size_t k1 = nz_ > 1 ? k0 + 1 : k0;
  const std::size_t q00 = index(i0, j0, k0), q10 = index(i0, j0 + 1, k0);  // q<j><k>
  const std::size_t q01 = index(i0, j0, k1), q11 = index(i0, j0 + 1, k1);
  const float wi0 = 1.0f - ti, wj0 = 1.0f - tj, wk0 = 1.0f - tk;
  // Corner weights (i, j, k) in the same order as the eight reads below.
  const float c000 = wi0 * wj0 * wk0, c100 = ti * wj0 * wk0, c010 = wi0 * tj * wk0, c110 = ti * tj * wk0;
  const float c001 = wi0 * wj0 * tk, c101 = ti * wj0 * tk, c011 = wi0 * tj * tk, c111 = ti * tj * tk;
  const auto blend = [&](std::size_t a) {  // component a of the eight corners, in this order
    const float* g = uvw_ + a;
    return c000 * g[3 * q00] + c100 * g[3 * (q00 + 1)] + c010 * g[3 * q10] + c110 * g[3 * (q10 + 1)] +
           c001 * g[3 * q01] + c101 * g[3 * (q01 + 1)] + c011 * g[3 * q11] + c111 * g[3 * (q11 + 1)];
  };
  return Vec3f(blend(0), blend(1), blend(2));
}

// axis_weights in four lanes: the same operations in the same order.
inline void CurrentField::axis_weights4(simd::F4 x, float origin, float spacing, std::uint16_t n, simd::I4& i0,
                                        simd::F4& t) {
  if (n < 2) {
    i0 = simd::splat_i(0);
    t = simd::splat(0.0f);
    return;
  }
  const simd::F4 top = simd::splat(static_cast<float>(n - 1));
  const simd::F4 zero = simd::splat(0.0f);
  const simd::F4 q = (x - origin) / spacing;
  const simd::F4 f = simd::select(q > zero, simd::select(q > top, top, q), zero);
  simd::F4 fl = simd::to_f(simd::trunc_i(f));
  const simd::F4 top1 = top - 1.0f;
  fl = simd::select(fl > top1, top1, fl);
  i0 = simd::trunc_i(fl);
  t = f - fl;
}

inline void CurrentField::sample4(simd::F4 north_m, simd::F4 east_m, simd::F4 depth_m, simd::F4& u, simd::F4& v,
                                  simd::F4& w) const {
  // Finite: |x| <= FLT_MAX (false for NaN). A lane that is not (never on a planner path) takes
  // the scalar path, which returns zero for it.
  const simd::F4 big = simd::splat(3.40282347e38f);
  if (!ready_ || simd::any(!((simd::abs(north_m) <= big) & (simd::abs(east_m) <= big) & (simd::abs(depth_m) <= big)))) {
    for (int l = 0; l < simd::kLanes; ++l) {
      const Vec3f c = sample(north_m[l], east_m[l], depth_m[l]);
      u[l] = c.x();
      v[l] = c.y();
      w[l] = c.z();
    }
    return;
  }
  simd::I4 i0, j0, k0;
  simd::F4 ti, tj, tk;
  axis_weights4(north_m, origin_north_m_, spacing_xy_m_, nx_, i0, ti);
  axis_weights4(east_m, origin_east_m_, spacing_xy_m_, ny_, j0, tj);
  axis_weights4(depth_m, origin_depth_m_, spacing_z_m_, nz_, k0, tk);
  const simd::F4 one = simd::splat(1.0f);
  const simd::F4 wi0 = one - ti, wj0 = one - tj, wk0 = one - tk;
  const simd::F4 c000 = wi0 * wj0 * wk0, c100 = ti * wj0 * wk0, c010 = wi0 * tj * wk0, c110 = ti * tj * wk0;
  const simd::F4 c001 = wi0 * wj0 * tk, c101 = ti * wj0 * tk, c011 = wi0 * tj * tk, c111 = ti * tj * tk;
  // Per lane, the eight corners' (u, v, w, next) as four-float loads, blended in sample()'s
  // order: each of the first three lanes of the sum is that component's blend (the fourth is
  // unused and finite). The node index in scalar integers (SSE2 has no 32-bit vector multiply).
  const std::size_t row = std::size_t{3} * nx_;
  const std::size_t layer = nz_ > 1 ? std::size_t{3} * nx_ * ny_ : 0u;  // k1 = k0 + 1, or k0
  for (int l = 0; l < simd::kLanes; ++l) {
    const float* n00 = uvw_ + 3u * index(static_cast<std::size_t>(i0[l]), static_cast<std::size_t>(j0[l]),
                                         static_cast<std::size_t>(k0[l]));
    const float* n10 = n00 + row;
    const float* n01 = n00 + layer;
    const float* n11 = n01 + row;
    const simd::F4 acc = c000[l] * simd::load(n00) + c100[l] * simd::load(n00 + 3) + c010[l] * simd::load(n10) +
                         c110[l] * simd::load(n10 + 3) + c001[l] * simd::load(n01) + c101[l] * simd::load(n01 + 3) +
                         c011[l] * simd::load(n11) + c111[l] * simd::load(n11 + 3);
    u[l] = acc[0];
    v[l] = acc[1];
    w[l] = acc[2];
  }
}

}  // namespace rdv::world
