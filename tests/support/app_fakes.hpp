// tests/support/app_fakes.hpp — HAL fakes for tests that run the whole VehicleApp on one thread:
// a clock and a navigator the test sets, a sonar and a HADCP that hand out one item the test put
// there, a modem with a small receive stack, an autopilot that keeps the last setpoint, and
// mission data on a square raster with a coarse current grid and a link record store.
// Never allocate: tests/heap/test_no_heap_app runs them with the heap counter armed (no standard
// containers here, unlike tests/support/fakes.hpp).
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "hal/interfaces.hpp"
#include "tests/support/current_grids.hpp"

namespace rdv::test {

struct ManualClock final : hal::Clock {
  hal::TimeUs t = 0;
  hal::TimeUs now_us() const override { return t; }
};

// Always has an estimate: `est`, as the test set it (valid or not, finite or not).
struct HeldNavigation final : hal::Navigation {
  hal::NavEstimate est{};
  bool latest(hal::NavEstimate& out) override {
    out = est;
    return true;
  }
};

// Hands out `scan` once each time the test sets `pending`.
struct OneShotSonar final : hal::Sonar {
  hal::SonarScan scan{};
  bool pending = false;
  bool poll(hal::SonarScan& out) override {
    if (!pending) return false;
    out = scan;
    pending = false;
    return true;
  }
};

// Hands out `profile` once each time the test sets `pending`.
struct OneShotHadcp final : hal::Hadcp {
  hal::HadcpProfile profile{};
  bool pending = false;
  bool poll(hal::HadcpProfile& out) override {
    if (!pending) return false;
    out = profile;
    pending = false;
    return true;
  }
};

// Receives rx[rx_count - 1], ..., rx[0] (a stack the test fills); every transmit succeeds and is
// counted.
struct StackModem final : hal::Modem {
  hal::ModemFrame rx[4];
  int rx_count = 0;
  int transmitted = 0;
  bool receive(hal::ModemFrame& out) override {
    if (rx_count == 0) return false;
    out = rx[--rx_count];
    return true;
  }
  bool transmit(const hal::ModemFrame&) override {
    ++transmitted;
    return true;
  }
};

struct LatchAutopilot final : hal::Autopilot {
  hal::AutopilotSetpoint sp{};
  void command(const hal::AutopilotSetpoint& s) override { sp = s; }
};

// Side x Side cells of cell_m, all water until the test clears some (0 = land), the local origin
// at the raster's bottom-left corner; a forecast of Nodes x Nodes x Layers nodes (zero unless the
// test fills u, v, w); and one link record (docs/security.md; up to 4 peers need 49 bytes) kept
// across inits, as the vehicle's store keeps it across restarts.
template <std::uint16_t Side, std::uint16_t Nodes, std::uint16_t Layers>
struct GridMissionData : hal::MissionData {
  static constexpr std::size_t kNodes = std::size_t{Nodes} * Nodes * Layers;
  std::uint8_t water[std::size_t{Side} * Side];
  float u[kNodes] = {}, v[kNodes] = {}, w[kNodes] = {};
  float cell_m, spacing_xy_m, spacing_z_m;
  std::uint8_t record[64] = {};
  std::size_t record_len = 0;
  bool have_record = false;

  GridMissionData(float cell, float spacing_xy, float spacing_z)
      : cell_m(cell), spacing_xy_m(spacing_xy), spacing_z_m(spacing_z) {
    std::memset(water, 255, sizeof water);
  }
  hal::MapView map() const override {
    hal::MapView m;
    m.water = water;
    m.rows = Side;
    m.cols = Side;
    m.cell_m = cell_m;
    m.origin_north_m = Side * cell_m;
    return m;
  }
  hal::CurrentForecastView current_forecast() const override {
    return grid_view(u, v, w, Nodes, Nodes, Layers, spacing_xy_m, spacing_z_m);
  }
  std::size_t load(std::uint16_t, std::uint8_t* out, std::size_t cap) override {
    if (!have_record) return 0;
    const std::size_t n = record_len < cap ? record_len : cap;
    std::memcpy(out, record, n);
    return n;
  }
  bool store(std::uint16_t, const std::uint8_t* d, std::size_t n) override {
    if (n > sizeof record) return false;
    std::memcpy(record, d, n);
    record_len = n;
    have_record = true;
    return true;
  }
};

}  // namespace rdv::test
