// sil/sim/sil_hal.hpp — the SIL backends of the hal/ drivers: navigation, sonar, HADCP, modem,
// autopilot and mission data, fed from the simulated sensors and channel. The SIL loop calls
// each backend's update() once per frame with the truth; the firmware sees only hal/ calls,
// with the queue semantics hal/interfaces.hpp documents (poll/receive pop one item).
// The calls the firmware makes (latest, poll, receive, transmit, command, map, load, store) never
// allocate: queues are fixed rings (a full queue drops its oldest item and counts it, as a
// driver buffer would) and the record store is sized at construction.
// Host-only. Never: read a wall clock (time comes from the lockstep clock or update()).
#pragma once
#include <cstddef>
#include <cstdint>
#include <array>
#include <string>
#include <vector>

#include "firmware/core/ring_buffer.hpp"
#include "hal/interfaces.hpp"
#include "sil/sim/modem_channel.hpp"
#include "sil/sim/sensors.hpp"
#include "sil/sim/truth.hpp"

namespace rdv::sil::sim {

// Periodic trigger on the lockstep clock: due at start_us, start_us + period, ... A call that
// comes late fires once and skips the missed instants (a sensor does not ping twice at once).
class PeriodicTrigger {
 public:
  explicit PeriodicTrigger(double period_s, hal::TimeUs start_us = 0);
  bool due(hal::TimeUs now_us) const { return now_us >= next_us_; }
  // True (and re-armed) when due.
  bool fire(hal::TimeUs now_us);
  hal::TimeUs next_us() const { return next_us_; }

 private:
  hal::TimeUs period_us_;
  hal::TimeUs next_us_;
};

class SilNavigation final : public hal::Navigation {
 public:
  SilNavigation(const NavigationParams& params, std::uint64_t seed);
  // Samples the navigator at its rate (NavigationParams::rate_hz) from the true pose.
  void update(hal::TimeUs now_us, const VehiclePose& truth);
  bool latest(hal::NavEstimate& out) override;
  const NavigationSim& sim() const { return sim_; }

 private:
  NavigationSim sim_;
  PeriodicTrigger trigger_;
  hal::NavEstimate latest_{};
  bool have_ = false;
};

class SilSonar final : public hal::Sonar {
 public:
  static constexpr std::size_t kQueueCapacity = 8;
  SilSonar(const SonarParams& params, std::uint64_t seed);
  // True when a ping is due at now_us (the SIL may skip building the obstacle list otherwise).
  bool due(hal::TimeUs now_us) const { return trigger_.due(now_us); }
  // Pings (and queues the scan) when due; returns whether it pinged.
  bool update(hal::TimeUs now_us, const VehiclePose& truth, const std::vector<TruthObstacle>& obstacles);
  bool poll(hal::SonarScan& out) override { return queue_.pop(out) == Status::Ok; }
  const SonarSim& sim() const { return sim_; }
  void set_coast(const world::CoastMap* coast) { sim_.set_coast(coast); }  // the truth coast the beams hit
  std::uint64_t dropped_scans() const { return queue_.dropped(); }

 private:
  SonarSim sim_;
  PeriodicTrigger trigger_;
  RingBuffer<hal::SonarScan, kQueueCapacity> queue_;
};

class SilHadcp final : public hal::Hadcp {
 public:
  static constexpr std::size_t kQueueCapacity = 4;
  SilHadcp(const HadcpParams& params, std::uint64_t seed);
  bool due(hal::TimeUs now_us) const { return trigger_.due(now_us); }
  bool update(hal::TimeUs now_us, const VehiclePose& truth, const CurrentFn& current);
  bool poll(hal::HadcpProfile& out) override { return queue_.pop(out) == Status::Ok; }
  const HadcpSim& sim() const { return sim_; }
  std::uint64_t dropped_profiles() const { return queue_.dropped(); }

 private:
  HadcpSim sim_;
  PeriodicTrigger trigger_;
  RingBuffer<hal::HadcpProfile, kQueueCapacity> queue_;
};

// One endpoint of the channel (the follower's, or the leader's for a leader model that speaks
// hal::Modem). Time is the lockstep clock's.
class SilModem final : public hal::Modem {
 public:
  SilModem(ModemChannel& channel, Endpoint endpoint, const hal::Clock& clock)
      : channel_(channel), endpoint_(endpoint), clock_(clock) {}
  bool receive(hal::ModemFrame& out) override { return channel_.receive(endpoint_, clock_.now_us(), out); }
  bool transmit(const hal::ModemFrame& frame) override { return channel_.transmit(endpoint_, frame, clock_.now_us()); }
  Endpoint endpoint() const { return endpoint_; }

 private:
  ModemChannel& channel_;
  Endpoint endpoint_;
  const hal::Clock& clock_;
};

// Stores the latest setpoint for the follower dynamics; the SIL passes setpoint() to
// Follower::step every frame (the follower validates and clamps it).
class SilAutopilot final : public hal::Autopilot {
 public:
  void command(const hal::AutopilotSetpoint& setpoint) override {
    latest_ = setpoint;
    have_ = true;
    ++commands_;
  }
  bool has_setpoint() const { return have_; }
  const hal::AutopilotSetpoint& setpoint() const { return latest_; }
  std::uint64_t commands() const { return commands_; }

 private:
  hal::AutopilotSetpoint latest_{};
  bool have_ = false;
  std::uint64_t commands_ = 0;
};

// The map and forecast handed over at init (copied in, so the views stay valid for the
// backend's life) and a non-volatile record store that survives a simulated restart through
// save()/load() of a small binary file.
class SilMissionData final : public hal::MissionData {
 public:
  static constexpr std::size_t kMaxRecordBytes = 1024;
  static constexpr std::size_t kMaxRecords = 64;

  SilMissionData();
  // Copies rows*cols water cells; the view's pointer may die after the call.
  void set_map(const hal::MapView& map);
  // Copies nx*ny*nz values of each component.
  void set_forecast(const hal::CurrentForecastView& forecast);

  hal::MapView map() const override;
  hal::CurrentForecastView current_forecast() const override;
  // Copies min(record length, capacity) bytes and returns that count; 0 when absent.
  std::size_t load(std::uint16_t key, std::uint8_t* out, std::size_t capacity) override;
  // False for a null pointer with length > 0, length > kMaxRecordBytes, or a new key beyond
  // kMaxRecords. A store with an existing key replaces the record.
  bool store(std::uint16_t key, const std::uint8_t* data, std::size_t length) override;

  // Non-volatile file: "RDVNV1\n", record count (u32 LE), then per record key (u16 LE),
  // length (u16 LE) and bytes, then a 32-bit FNV-1a of everything before it. load_file
  // replaces the records; false (records unchanged) on a missing, short or corrupt file.
  bool save_file(const std::string& path) const;
  bool load_file(const std::string& path);
  std::size_t record_count() const;
  void clear_records();

 private:
  hal::MapView map_{};
  std::vector<std::uint8_t> water_;
  hal::CurrentForecastView forecast_{};
  std::vector<float> u_, v_, w_;
  struct Slot {
    bool used = false;
    std::uint16_t key = 0;
    std::uint16_t length = 0;
    std::array<std::uint8_t, kMaxRecordBytes> bytes{};
  };
  Slot* find(std::uint16_t key);
  std::vector<Slot> slots_;  // kMaxRecords, allocated once; the file lists keys in order
};

}  // namespace rdv::sil::sim
