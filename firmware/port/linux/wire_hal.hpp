// port/linux/wire_hal.hpp — the HAL backend of the vehicle program rdv-vehicle: every driver fed
// from the frame messages of the vehicle protocol (firmware/wire/wire.hpp, docs/vehicle.md), and
// every output collected for the frame's reply. The queues are as deep as the SIL's and drop
// their oldest item when full, and the modem refuses a transmission exactly when the SIL's
// channel would (busy at the frame's start, or already sent this frame), so the firmware sees
// the same calls answered the same way as in the in-process SIL.
// Owns: the drivers' buffers, the mission data (map, forecast) copied from the mission start,
// and a small in-memory record store. Never: allocates, blocks, or reads a file descriptor
// (vehicle_main.cpp does the transport).
#pragma once
#include <cstddef>
#include <cstdint>

#include "firmware/core/ring_buffer.hpp"
#include "firmware/wire/wire.hpp"
#include "hal/interfaces.hpp"

namespace rdv::port::linux_wire {

class WireClock final : public hal::Clock {
 public:
  hal::TimeUs now_us() const override { return now_us_; }
  void set(hal::TimeUs t) { now_us_ = t; }

 private:
  hal::TimeUs now_us_ = 0;
};

class WireNavigation final : public hal::Navigation {
 public:
  bool latest(hal::NavEstimate& out) override {
    if (!have_) return false;
    out = latest_;
    return true;
  }
  void deliver(const hal::NavEstimate& n) {
    latest_ = n;
    have_ = true;
  }

 private:
  hal::NavEstimate latest_{};
  bool have_ = false;
};

class WireSonar final : public hal::Sonar {
 public:
  bool poll(hal::SonarScan& out) override { return queue_.pop(out) == Status::Ok; }
  void deliver(const hal::SonarScan& s) { queue_.push_overwrite(s); }

 private:
  RingBuffer<hal::SonarScan, wire::kSonarQueue> queue_;
};

class WireHadcp final : public hal::Hadcp {
 public:
  bool poll(hal::HadcpProfile& out) override { return queue_.pop(out) == Status::Ok; }
  void deliver(const hal::HadcpProfile& p) { queue_.push_overwrite(p); }

 private:
  RingBuffer<hal::HadcpProfile, wire::kHadcpQueue> queue_;
};

class WireModem final : public hal::Modem {
 public:
  bool receive(hal::ModemFrame& out) override { return rx_.pop(out) == Status::Ok; }
  // As the SIL channel: refused for a bad length, when busy at the frame's start, or when a frame
  // went out already this frame (the modem is then transmitting).
  bool transmit(const hal::ModemFrame& frame) override;
  void begin_frame(const wire::FrameIn& in, wire::FrameOut& out);
  void deliver(const hal::ModemFrame& f) { rx_.push_overwrite(f); }
  std::uint32_t tx_dropped() const { return tx_dropped_; }

 private:
  RingBuffer<hal::ModemFrame, wire::kModemRxQueue> rx_;
  wire::FrameOut* out_ = nullptr;
  bool busy_ = true;
  std::uint32_t tx_dropped_ = 0;
};

class WireAutopilot final : public hal::Autopilot {
 public:
  void command(const hal::AutopilotSetpoint& setpoint) override;
  void begin_frame(wire::FrameOut& out) { out_ = &out; }

 private:
  wire::FrameOut* out_ = nullptr;
};

// Collects the lines into the current reply (or the start acknowledgement); lines beyond its
// capacity are counted as dropped.
class WireLog final : public hal::LogSink {
 public:
  void write(hal::LogLevel level, const char* component, const char* text) override;
  void collect_into(wire::LogLine* lines, std::uint16_t* count, std::uint32_t* dropped, std::size_t capacity);

 private:
  wire::LogLine* lines_ = nullptr;
  std::uint16_t* count_ = nullptr;
  std::uint32_t* dropped_ = nullptr;
  std::size_t capacity_ = 0;
};

class WireMissionData final : public hal::MissionData {
 public:
  static constexpr std::size_t kMaxRecords = 8;
  static constexpr std::size_t kMaxRecordBytes = 1024;
  // Copies the map and the forecast out of a decoded mission start (its views die with the
  // receive buffer). InvalidArgument when a view is missing its arrays.
  Status load(const wire::MissionStartView& start);
  hal::MapView map() const override { return map_; }
  hal::CurrentForecastView current_forecast() const override { return forecast_; }
  std::size_t load(std::uint16_t key, std::uint8_t* out, std::size_t capacity) override;
  bool store(std::uint16_t key, const std::uint8_t* data, std::size_t length) override;

 private:
  static constexpr std::size_t kNodes = cap::kCurrentMaxNodesXY * cap::kCurrentMaxNodesXY * cap::kCurrentMaxLayers;
  hal::MapView map_{};
  hal::CurrentForecastView forecast_{};
  std::uint8_t water_[cap::kMapMaxCells] = {};
  float u_[kNodes] = {}, v_[kNodes] = {}, w_[kNodes] = {};
  struct Record {
    bool used = false;
    std::uint16_t key = 0;
    std::uint16_t length = 0;
    std::uint8_t bytes[kMaxRecordBytes] = {};
  };
  Record records_[kMaxRecords] = {};
};

// All the drivers of one vehicle, and the step that feeds one frame's inputs to them.
struct WireHal {
  WireClock clock;
  WireNavigation navigation;
  WireSonar sonar;
  WireHadcp hadcp;
  WireModem modem;
  WireAutopilot autopilot;
  WireLog log;
  WireMissionData data;

  // Before the app's frame: the clock, the sensor data, the modem's state; outputs go to `out`.
  void begin_frame(const wire::FrameIn& in, wire::FrameOut& out);
};

}  // namespace rdv::port::linux_wire
