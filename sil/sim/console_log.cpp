#include "sil/sim/console_log.hpp"

#include <cinttypes>

namespace rdv::sil::sim {

const char* level_name(hal::LogLevel level) {
  switch (level) {
    case hal::LogLevel::Debug: return "debug";
    case hal::LogLevel::Info: return "info";
    case hal::LogLevel::Warn: return "warn";
    case hal::LogLevel::Error: return "error";
  }
  return "?";
}

void ConsoleLog::write(hal::LogLevel level, const char* component, const char* text) {
  char stamp[32];
  const hal::TimeUs t = clock_.now_us();
  std::snprintf(stamp, sizeof stamp, "%" PRIu64 ".%06" PRIu64, t / 1000000u, t % 1000000u);
  std::string line = std::string("[") + stamp + "] " + level_name(level) + " " + component + ": " + text;
  if (echo_ && out_ != nullptr) std::fprintf(out_, "%s\n", line.c_str());
  lines_.push_back(std::move(line));
}

}  // namespace rdv::sil::sim
