// world/coast_map.hpp — the static no-go zone: the land/water raster and its signed distance
// field (paper Sec. 4.1; MODEL.md "Ocean").
// Owns: a copy of the occupancy raster and the exact Euclidean signed distance field, computed
// once at init into member storage sized by cap::kMapMaxCells. Never: allocates, reads files
// (the raster arrives through hal::MissionData), or changes after init.
//
// Frame: local NED, metres. The raster's south-west corner is the local origin unless the
// MapView says otherwise; north = x, east = y.
#pragma once
#include <cstdint>

#include "firmware/core/capacity.hpp"
#include "firmware/core/status.hpp"
#include "hal/types.hpp"

namespace rdv::world {

class CoastMap {
 public:
  // Validates the view (sizes within capacity, finite positive cell size, non-null data) and
  // builds the distance field. On failure the map stays not-ready and the status says why.
  Status init(const hal::MapView& view);
  bool ready() const { return ready_; }

  // Signed clearance to the coast in metres at a local position: positive in water, negative
  // on land, bilinear between cell centres. Outside the raster the map counts as land
  // (leaving the operating area is a violation), with the clearance decreasing away from it.
  // The field is 1-Lipschitz, which the planner relies on for segment checks (MODEL.md).
  float clearance_m(float north_m, float east_m) const;
  bool is_water(float north_m, float east_m) const;

  std::uint16_t rows() const { return rows_; }
  std::uint16_t cols() const { return cols_; }
  float cell_m() const { return cell_m_; }
  // Local extent: north in [south_m(), north_m()), east in [west_m(), east_m()).
  float south_m() const { return south_m_; }
  float north_m() const { return south_m_ + static_cast<float>(rows_) * cell_m_; }
  float west_m() const { return west_m_; }
  float east_m() const { return west_m_ + static_cast<float>(cols_) * cell_m_; }
  // Raw field at cell centre (row r from the north, column c from the west), for tests/plots.
  float cell_clearance_m(std::uint16_t r, std::uint16_t c) const;
  bool cell_is_water(std::uint16_t r, std::uint16_t c) const;

 private:
  float sdf_m_[cap::kMapMaxCells] = {};
  std::uint8_t water_[cap::kMapMaxCells] = {};
  std::uint16_t rows_ = 0;
  std::uint16_t cols_ = 0;
  float cell_m_ = 0.0f;
  float south_m_ = 0.0f;
  float west_m_ = 0.0f;
  bool ready_ = false;
};

}  // namespace rdv::world
