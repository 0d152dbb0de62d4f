// tests/support/fakes.hpp — HAL fakes for unit tests: a clock the test moves, a log that keeps
// lines. Host-only test code (may use the standard library).
#pragma once
#include <cstdint>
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

}  // namespace rdv::test
