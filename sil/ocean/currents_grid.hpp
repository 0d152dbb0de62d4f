// sil/ocean/currents_grid.hpp — the gridded current forecast the SIL hands to the firmware
// through hal::CurrentForecastView: the truth sampled at the grid nodes, or a real gridded field
// read from a file. Host-only; owns the float arrays the view points into.
//
// File format (CSV, text, '#' starts a comment line; docs/ocean-currents.md "Forecast files"):
//   rdv-current-forecast,1
//   nx,ny,nz,spacing_xy_m,spacing_z_m,origin_north_m,origin_east_m,origin_depth_m,valid_at_s
//   <nine numbers>
//   i,j,k,u_mps,v_mps,w_mps
//   <one line per node, any order, every node exactly once>
// Node (i, j, k) is at (origin_north + i*spacing_xy, origin_east + j*spacing_xy,
// origin_depth + k*spacing_z); u north, v east, w down (m/s).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "hal/types.hpp"
#include "sil/ocean/currents_truth.hpp"

namespace rdv::sil {

struct ForecastGridSpec {
  int nx = 36;  // nodes along north (i)
  int ny = 36;  // nodes along east (j)
  int nz = 11;  // node planes along depth (k)
  double spacing_xy_m = 100.0;
  double spacing_z_m = 100.0;
  double origin_north_m = 0.0;
  double origin_east_m = 0.0;
  double origin_depth_m = 0.0;
};

// The grid that covers the field's area and depth within the firmware capacities
// (cap::kCurrentMaxNodesXY, cap::kCurrentMaxLayers): one spacing for both horizontal axes and
// one node plane per truth plane when they fit. The spacing is the largest area side over 35
// (36 nodes, the grid before issue 15) when that is at most 100 m, so the paper's 3.5 km areas
// keep 36 x 36 x 11 nodes at 100 m bit for bit; a larger area gets the finest spacing the
// capacity allows, but not below 100 m (a 35 km chart: 71 x 71 at 500 m). `spacing_m` > 0 asks
// for a coarser one (scenario field currents.forecast_spacing_m, to measure the effect); one
// finer than the capacity allows for the area throws std::invalid_argument.
ForecastGridSpec default_forecast_grid(const VortexFieldParams& params, double spacing_m = 0.0);

struct ForecastGrid {
  ForecastGridSpec spec;
  std::vector<float> u_mps, v_mps, w_mps;  // index ((k*ny + j)*nx + i)
  hal::TimeUs valid_at_us = 0;
  std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * spec.ny + static_cast<std::size_t>(j)) * spec.nx +
           static_cast<std::size_t>(i);
  }
  // A view into this grid's arrays (valid while the grid lives and is not resized).
  hal::CurrentForecastView view() const;
};

// The truth at the grid nodes at the field's current time (point values, no averaging).
// Throws std::invalid_argument when the spec exceeds the firmware capacities or is degenerate.
ForecastGrid sample_forecast(const LambVortexField& field, const ForecastGridSpec& spec);

// Reads a forecast file (format above). On failure returns false and sets `error` to a message
// naming the file, the line and what is wrong; `out` is then unspecified.
bool load_forecast_csv(const std::string& path, ForecastGrid& out, std::string& error);
// Writes the grid in the same format; false and `error` on an I/O failure.
bool write_forecast_csv(const std::string& path, const ForecastGrid& grid, std::string& error);

}  // namespace rdv::sil
