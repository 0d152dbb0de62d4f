// port/cortex_m7/board_hal.hpp — the smallest HAL backend for the link-check image: a clock
// from the DWT cycle counter, a log kept in a RAM ring, and the record store (firmware/store) in
// the linker script's STORE region. A vehicle port replaces this with its real drivers. Never:
// allocates or blocks.
#pragma once
#include <cstdint>

#include "firmware/store/record_store.hpp"
#include "hal/interfaces.hpp"

// The STORE region of the linker script (cortex_m7_sections.ld): two slots, never zeroed at start.
extern "C" std::uint8_t _sstore[];

namespace rdv::port {

class DwtClock final : public hal::Clock {
 public:
  explicit DwtClock(std::uint32_t cpu_hz) : cycles_per_us_(cpu_hz / 1000000u) {}
  void start() {
    *reinterpret_cast<volatile std::uint32_t*>(0xE000EDFCu) |= (1u << 24);  // DEMCR.TRCENA
    *reinterpret_cast<volatile std::uint32_t*>(0xE0001000u) |= 1u;          // DWT_CTRL.CYCCNTENA
  }
  hal::TimeUs now_us() const override {
    // Extends the 32-bit counter; valid when called at least once per wrap (~9 s at 480 MHz).
    const std::uint32_t c = *reinterpret_cast<volatile std::uint32_t*>(0xE0001004u);
    if (c < last_) high_ += 1ull << 32;
    last_ = c;
    return (high_ | c) / cycles_per_us_;
  }

 private:
  std::uint32_t cycles_per_us_;
  mutable std::uint32_t last_ = 0;
  mutable std::uint64_t high_ = 0;
};

class RamLog final : public hal::LogSink {
 public:
  void write(hal::LogLevel, const char*, const char* text) override {
    for (const char* p = text; *p != '\0'; ++p) ring_[head_++ % sizeof ring_] = *p;
    ring_[head_++ % sizeof ring_] = '\n';
  }

 private:
  char ring_[4096] = {};
  std::uint32_t head_ = 0;
};

// Driver stand-ins for the link check: a real port reads its navigator, sonar, HADCP and modem
// here. They keep the image honest (every HAL call is linked) without a board.
class BoardNavigation final : public hal::Navigation {
 public:
  bool latest(hal::NavEstimate& out) override {
    out = estimate_;
    return estimate_.valid;
  }

 private:
  hal::NavEstimate estimate_{};
};
class BoardSonar final : public hal::Sonar {
 public:
  bool poll(hal::SonarScan&) override { return false; }
};
class BoardHadcp final : public hal::Hadcp {
 public:
  bool poll(hal::HadcpProfile&) override { return false; }
};
class BoardModem final : public hal::Modem {
 public:
  bool receive(hal::ModemFrame&) override { return false; }
  bool transmit(const hal::ModemFrame&) override { return true; }
};
class BoardAutopilot final : public hal::Autopilot {
 public:
  void command(const hal::AutopilotSetpoint& s) override { last_ = s; }

 private:
  hal::AutopilotSetpoint last_{};
};

// Mission data from flash: a vehicle port links its map and forecast as const arrays (or reads
// them from its file system at init); here a small open-water raster and a still-water grid.
// The records (the link's counter reservation and replay windows) live in the two-slot store:
// a reset or a power cut in the middle of a write keeps the last committed reservation
// (docs/vehicle.md "The persistent store"). Here the STORE region is written like RAM
// (store::MappedMedium); a vehicle port whose STORE is in flash gives the store a medium that
// drives its flash controller (erase a sector, program bytes) instead.
class FlashMissionData final : public hal::MissionData {
 public:
  static constexpr std::size_t kSlotBytes = 4096;  // one flash sector per slot (STORE is 8 KiB)
  FlashMissionData() : medium_(_sstore, kSlotBytes), records_(medium_) {}
  // Reads the store; call once at start, before the app's init (which loads the link's record).
  store::RecordStore::MountResult mount() { return records_.mount(); }
  hal::MapView map() const override {
    hal::MapView m;
    m.water = kWater;
    m.rows = kSide;
    m.cols = kSide;
    m.cell_m = 100.0f;
    m.origin_north_m = kSide * 100.0;
    return m;
  }
  hal::CurrentForecastView current_forecast() const override {
    hal::CurrentForecastView f;
    f.u_mps = kZero;
    f.v_mps = kZero;
    f.w_mps = kZero;
    f.nx = 2;
    f.ny = 2;
    f.nz = 2;
    f.spacing_xy_m = 3500.0f;
    f.spacing_z_m = 1000.0f;
    return f;
  }
  std::size_t load(std::uint16_t key, std::uint8_t* out, std::size_t capacity) override {
    return records_.load(key, out, capacity);
  }
  bool store(std::uint16_t key, const std::uint8_t* data, std::size_t length) override {
    return records_.store(key, data, length);
  }

 private:
  store::MappedMedium medium_;
  store::RecordStore records_;
  static constexpr std::uint16_t kSide = 36;
  static constexpr std::uint8_t kWater[kSide * kSide] = {255};
  static constexpr float kZero[8] = {};
};

}  // namespace rdv::port
