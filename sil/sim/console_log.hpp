// sil/sim/console_log.hpp — a plain log sink for SIL programs without a run directory (the
// scheduler demo): every firmware log line, stamped with simulated time, to a stream (stdout or
// a log file) and kept in memory. The mission runner's sink is sil/run/run_log.hpp.
// Owns: the lines it was given and the names of the log levels. Never: reads the wall clock.
#pragma once
#include <cstdio>
#include <string>
#include <vector>

#include "hal/interfaces.hpp"

namespace rdv::sil::sim {

class ConsoleLog final : public hal::LogSink {
 public:
  explicit ConsoleLog(const hal::Clock& clock, std::FILE* out = stdout, bool echo = true)
      : clock_(clock), out_(out), echo_(echo) {}
  void write(hal::LogLevel level, const char* component, const char* text) override;
  const std::vector<std::string>& lines() const { return lines_; }

 private:
  const hal::Clock& clock_;
  std::FILE* out_;
  bool echo_;
  std::vector<std::string> lines_;
};

const char* level_name(hal::LogLevel level);

}  // namespace rdv::sil::sim
