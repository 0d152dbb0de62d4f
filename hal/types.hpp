// hal/types.hpp — the plain data that crosses the hardware abstraction layer.
// Owns: value types with units in their names, trivially copyable, fixed size. Never: pointers to
// owned memory, virtual functions, or any type from sil/ or firmware/.
#pragma once
#include <cstddef>
#include <cstdint>

#include "hal/limits.hpp"

namespace rdv::hal {

using TimeUs = std::uint64_t;  // microseconds since the vehicle computer started

// Navigation solution in the local NED frame of the map (x north, y east, z down).
struct NavEstimate {
  TimeUs time_us = 0;
  double north_m = 0.0;
  double east_m = 0.0;
  double depth_m = 0.0;
  float heading_rad = 0.0f;    // yaw, 0 = north, positive towards east
  float pitch_rad = 0.0f;      // positive nose up
  float vel_north_mps = 0.0f;  // over ground
  float vel_east_mps = 0.0f;
  float vel_down_mps = 0.0f;
  float position_sigma_m = 0.0f;  // 1-sigma horizontal uncertainty claimed by the navigator
  bool valid = false;
};

// One forward-looking sonar contact, in the vehicle's frame at the ping time.
struct SonarContact {
  float range_m = 0.0f;
  float bearing_rad = 0.0f;    // relative to the vehicle heading, positive to starboard
  float elevation_rad = 0.0f;  // positive up
  float radius_m = 0.0f;       // apparent size of the echo
};

struct SonarScan {
  TimeUs time_us = 0;
  std::uint8_t count = 0;
  SonarContact contacts[kSonarMaxContacts] = {};
};

// One HADCP cell: horizontal water velocity at a range along the beam.
struct HadcpCell {
  float range_m = 0.0f;
  float vel_north_mps = 0.0f;
  float vel_east_mps = 0.0f;
  float correlation = 0.0f;  // 0..1 signal quality reported by the instrument
};

struct HadcpProfile {
  TimeUs time_us = 0;
  float beam_heading_rad = 0.0f;  // absolute direction of the horizontal beam
  float depth_m = 0.0f;
  std::uint8_t count = 0;
  HadcpCell cells[kHadcpMaxCells] = {};
};

struct ModemFrame {
  TimeUs time_us = 0;  // reception time (rx) or requested send time (tx)
  std::uint8_t length = 0;
  std::uint8_t bytes[kModemFrameBytes] = {};
};

struct AutopilotSetpoint {
  TimeUs time_us = 0;
  float heading_rad = 0.0f;
  float speed_mps = 0.0f;  // through the water
  float depth_m = 0.0f;
};

enum class LogLevel : std::uint8_t { Debug, Info, Warn, Error };

// A land/water raster handed over at init. Row 0 is north, column 0 is west; cell (r, c) covers
// north in [origin_north_m - (r+1)*cell_m, origin_north_m - r*cell_m) and east in
// [origin_east_m + c*cell_m, origin_east_m + (c+1)*cell_m). The local frame origin (0,0) is the
// south-west corner, so origin_north_m = rows*cell_m and origin_east_m = 0 for a local map.
struct MapView {
  const std::uint8_t* water = nullptr;  // rows*cols, row-major, nonzero = water
  std::uint16_t rows = 0;
  std::uint16_t cols = 0;
  float cell_m = 0.0f;
  double origin_north_m = 0.0;  // local north of the raster's top edge
  double origin_east_m = 0.0;   // local east of the raster's left edge
  double utm_easting0_m = 0.0;  // UTM coordinates of the local frame origin (for exports)
  double utm_northing0_m = 0.0;
  std::int16_t utm_zone = 0;  // 1..60, negative for the southern hemisphere
};

// A gridded current forecast: u (north), v (east), w (down) in m/s at nodes
// (i, j, k) = origin + (i*spacing_xy_m north, j*spacing_xy_m east, k*spacing_z_m down),
// stored as index ((k*ny + j)*nx + i).
struct CurrentForecastView {
  const float* u_mps = nullptr;
  const float* v_mps = nullptr;
  const float* w_mps = nullptr;
  std::uint16_t nx = 0;
  std::uint16_t ny = 0;
  std::uint16_t nz = 0;
  float spacing_xy_m = 0.0f;
  float spacing_z_m = 0.0f;
  float origin_north_m = 0.0f;
  float origin_east_m = 0.0f;
  float origin_depth_m = 0.0f;
  TimeUs valid_at_us = 0;
};

}  // namespace rdv::hal
