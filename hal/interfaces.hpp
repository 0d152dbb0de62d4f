// hal/interfaces.hpp — the abstract drivers the firmware talks to; a backend (the SIL, or a
// vehicle board support package) implements them and is chosen at link time.
// Owns: the calling contract of each driver. Never: allocate, block, or expose backend types.
// Destructors are protected and non-virtual: the firmware never deletes a driver, and a virtual
// destructor would make every backend link `operator delete` on bare metal.
#pragma once
#include <cstddef>
#include <cstdint>

#include "hal/types.hpp"

namespace rdv::hal {

// The only source of time in the firmware. Monotonic, microseconds.
class Clock {
 public:
  virtual TimeUs now_us() const = 0;

 protected:
  ~Clock() = default;
};

class Navigation {
 public:
  // Latest estimate; returns false when none is available yet.
  virtual bool latest(NavEstimate& out) = 0;

 protected:
  ~Navigation() = default;
};

class Sonar {
 public:
  // Pops the next complete scan since the last call; false when there is none.
  virtual bool poll(SonarScan& out) = 0;

 protected:
  ~Sonar() = default;
};

class Hadcp {
 public:
  // Pops the next profile since the last call; false when there is none.
  virtual bool poll(HadcpProfile& out) = 0;

 protected:
  ~Hadcp() = default;
};

class Modem {
 public:
  // Pops one received frame; false when the receive queue is empty.
  virtual bool receive(ModemFrame& out) = 0;
  // Queues one frame for transmission; false when the modem cannot take it now (busy, half
  // duplex). The caller keeps the frame and retries.
  virtual bool transmit(const ModemFrame& frame) = 0;

 protected:
  ~Modem() = default;
};

class Autopilot {
 public:
  virtual void command(const AutopilotSetpoint& setpoint) = 0;

 protected:
  ~Autopilot() = default;
};

class LogSink {
 public:
  // `text` is NUL-terminated and at most kLogLineBytes long; the sink copies it.
  virtual void write(LogLevel level, const char* component, const char* text) = 0;

 protected:
  ~LogSink() = default;
};

// What the vehicle is given at init, plus a small non-volatile record store.
class MissionData {
 public:
  virtual MapView map() const = 0;
  virtual CurrentForecastView current_forecast() const = 0;
  // Non-volatile records (e.g. message counters that must survive a restart).
  // load returns the number of bytes copied, 0 when the record does not exist.
  virtual std::size_t load(std::uint16_t key, std::uint8_t* out, std::size_t capacity) = 0;
  virtual bool store(std::uint16_t key, const std::uint8_t* data, std::size_t length) = 0;

 protected:
  ~MissionData() = default;
};

}  // namespace rdv::hal
