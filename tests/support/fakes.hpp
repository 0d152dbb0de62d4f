// tests/support/fakes.hpp — HAL fakes for unit tests: a clock the test moves, a log that keeps
// lines, a modem the test drives. Host-only test code (may use the standard library).
#pragma once
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "hal/interfaces.hpp"

namespace rdv::test {

class FakeClock final : public hal::Clock {
 public:
  hal::TimeUs now_us() const override { return now_; }
  void advance(hal::TimeUs us) { now_ += us; }
  void set(hal::TimeUs us) { now_ = us; }

 private:
  hal::TimeUs now_ = 0;
};

class RecordingLog final : public hal::LogSink {
 public:
  struct Line {
    hal::LogLevel level;
    std::string component;
    std::string text;
  };
  void write(hal::LogLevel level, const char* component, const char* text) override {
    lines.push_back({level, component, text});
  }
  std::vector<Line> lines;
};

// A modem the test drives: inbox frames are "received", transmitted frames are recorded,
// `busy` makes transmit() refuse (half duplex, or a frame on the air).
class FakeModem final : public hal::Modem {
 public:
  bool receive(hal::ModemFrame& out) override {
    if (inbox.empty()) return false;
    out = inbox.front();
    inbox.pop_front();
    return true;
  }
  bool transmit(const hal::ModemFrame& frame) override {
    ++transmit_calls;
    if (busy) return false;
    sent.push_back(frame);
    return true;
  }
  std::deque<hal::ModemFrame> inbox;
  std::vector<hal::ModemFrame> sent;
  bool busy = false;
  int transmit_calls = 0;
};

}  // namespace rdv::test
