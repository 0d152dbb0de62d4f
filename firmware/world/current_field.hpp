// world/current_field.hpp — the firmware's belief of the ocean current (paper Eq. 19-22 give
// the truth model, which lives in sil/; here is only what the vehicle knows).
// Owns: a gridded 3-D field (u north, v east, w down, m/s) sized by cap::kCurrentMaxNodesXY and
// cap::kCurrentMaxLayers, initialised from a forecast handed over through the HAL and corrected
// by HADCP profiles near the vehicle; a version number that moves on a significant change (a
// re-planning trigger). Never: allocates, reads files, or knows the truth model.
#pragma once
#include <cstdint>

#include "firmware/core/capacity.hpp"
#include "firmware/core/math.hpp"
#include "firmware/core/status.hpp"
#include "hal/types.hpp"

namespace rdv::world {

struct CurrentFieldStats {
  std::uint32_t profiles_used = 0;
  std::uint32_t cells_used = 0;
  std::uint32_t cells_rejected = 0;     // NaN/inf, out of range, low correlation, off-grid
  std::uint32_t profiles_rejected = 0;  // bad header: count, depth, time or heading
};

class CurrentField {
 public:
  // Copies the forecast grid (validated: sizes within capacity, finite values, positive spacing).
  Status init(const hal::CurrentForecastView& forecast);
  bool ready() const { return ready_; }

  // Trilinear sample at a local NED position; positions outside the grid are clamped to its
  // edge (the forecast is the best belief there is).
  Vec3f sample(float north_m, float east_m, float depth_m) const;

  // Blends one HADCP profile into the grid near the vehicle (scheme documented in
  // docs/ocean.md). Bad cells are rejected and counted, never stored.
  Status assimilate(const hal::HadcpProfile& profile, const hal::NavEstimate& nav);

  // Increments whenever the accumulated correction since the last increment exceeds the
  // significance threshold; the re-planner compares it with the version it planned on.
  std::uint32_t version() const { return version_; }
  void set_significance_mps(float threshold) { significance_mps_ = threshold; }
  const CurrentFieldStats& stats() const { return stats_; }

 private:
  float u_[cap::kCurrentMaxNodesXY * cap::kCurrentMaxNodesXY * cap::kCurrentMaxLayers] = {};
  float v_[cap::kCurrentMaxNodesXY * cap::kCurrentMaxNodesXY * cap::kCurrentMaxLayers] = {};
  float w_[cap::kCurrentMaxNodesXY * cap::kCurrentMaxNodesXY * cap::kCurrentMaxLayers] = {};
  std::uint16_t nx_ = 0, ny_ = 0, nz_ = 0;
  float spacing_xy_m_ = 0.0f, spacing_z_m_ = 0.0f;
  float origin_north_m_ = 0.0f, origin_east_m_ = 0.0f, origin_depth_m_ = 0.0f;
  float significance_mps_ = 0.1f;
  float pending_change_mps_ = 0.0f;
  std::uint32_t version_ = 0;
  CurrentFieldStats stats_{};
  bool ready_ = false;
};

}  // namespace rdv::world
