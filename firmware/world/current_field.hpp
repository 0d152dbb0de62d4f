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
#include <cstdint>

#include "firmware/core/capacity.hpp"
#include "firmware/core/math.hpp"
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
  Vec3f sample(float north_m, float east_m, float depth_m) const;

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

 private:
  static constexpr std::size_t kMaxNodes = cap::kCurrentMaxNodesXY * cap::kCurrentMaxNodesXY * cap::kCurrentMaxLayers;
  std::size_t index(std::size_t i, std::size_t j, std::size_t k) const { return (k * ny_ + j) * nx_ + i; }
  // The steps of assimilate(), in order (docs/ocean-currents.md "HADCP blending").
  struct CellInnovation;
  Status check_profile(const hal::HadcpProfile& p, const hal::NavEstimate& nav) const;
  std::size_t innovations(const hal::HadcpProfile& p, const hal::NavEstimate& nav, float fk, CellInnovation* cells);
  float spread(const CellInnovation* cells, std::size_t used, float fk);

  float u_[kMaxNodes] = {};
  float v_[kMaxNodes] = {};
  float w_[kMaxNodes] = {};
  std::uint16_t nx_ = 0, ny_ = 0, nz_ = 0;
  float spacing_xy_m_ = 0.0f, spacing_z_m_ = 0.0f;
  float origin_north_m_ = 0.0f, origin_east_m_ = 0.0f, origin_depth_m_ = 0.0f;
  // 0 means kDefaultSignificanceMps: every member starts at zero, so a static CurrentField
  // lands in .bss (171 KB of RAM) instead of .data (which would also cost 171 KB of flash).
  float significance_mps_ = 0.0f;
  float pending_change_mps_ = 0.0f;
  hal::TimeUs last_profile_us_ = 0;
  bool have_profile_ = false;
  std::uint32_t version_ = 0;
  CurrentFieldStats stats_{};
  bool ready_ = false;
};

}  // namespace rdv::world
