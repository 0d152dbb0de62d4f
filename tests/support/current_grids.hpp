// tests/support/current_grids.hpp — current forecasts for unit tests: a view of caller-owned grid
// arrays, and a current that is the same everywhere. Test code; CurrentField::init copies the
// grid, so the arrays may be reused once it returns.
#pragma once
#include <cstdint>

#include "firmware/core/status.hpp"
#include "firmware/world/current_field.hpp"
#include "hal/types.hpp"

namespace rdv::test {

// nx x ny x nz nodes of (u, v, w) in `u`, `v`, `w` (index (k * ny + j) * nx + i), origin (0, 0, 0)
// unless given.
inline hal::CurrentForecastView grid_view(const float* u, const float* v, const float* w, std::uint16_t nx,
                                          std::uint16_t ny, std::uint16_t nz, float spacing_xy_m, float spacing_z_m,
                                          float origin_north_m = 0.0f, float origin_east_m = 0.0f) {
  hal::CurrentForecastView f;
  f.u_mps = u;
  f.v_mps = v;
  f.w_mps = w;
  f.nx = nx;
  f.ny = ny;
  f.nz = nz;
  f.spacing_xy_m = spacing_xy_m;
  f.spacing_z_m = spacing_z_m;
  f.origin_north_m = origin_north_m;
  f.origin_east_m = origin_east_m;
  return f;
}

// A current the same everywhere: a 2 x 2 x 2 grid 50 km across, far larger than any test map.
inline Status uniform_current(world::CurrentField& field, float north_mps, float east_mps) {
  float u[8], v[8], w[8];
  for (int q = 0; q < 8; ++q) {
    u[q] = north_mps;
    v[q] = east_mps;
    w[q] = 0.0f;
  }
  return field.init(grid_view(u, v, w, 2, 2, 2, 50000.0f, 1000.0f, -20000.0f, -20000.0f));
}

}  // namespace rdv::test
