// sil/run/run_log.hpp — the SIL's log sink for a mission run: every firmware log line, stamped
// with simulated time, into log.txt; mission and link events ("event" lines, key=value pairs)
// also as JSON lines and, unless quiet, as one line each on stdout.
#pragma once
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hal/interfaces.hpp"

namespace rdv::sil::run {

class RunLog final : public hal::LogSink {
 public:
  RunLog(const hal::Clock& clock, const std::string& dir, bool quiet);
  void write(hal::LogLevel level, const char* component, const char* text) override;
  // A SIL-side event (leader, channel, truth), same format as the firmware's.
  void event(const std::string& source, nlohmann::json fields);
  const std::vector<nlohmann::json>& events() const { return events_; }
  void flush();

 private:
  const hal::Clock& clock_;
  bool quiet_;
  std::ofstream text_;
  std::ofstream jsonl_;
  std::vector<nlohmann::json> events_;
};

// "type=plan_accepted t=1.000 tf=1712.3" -> {"type": "plan_accepted", "t": 1.0, "tf": 1712.3}
nlohmann::json parse_key_values(const std::string& text);

}  // namespace rdv::sil::run
