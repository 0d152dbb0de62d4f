#include "sil/run/run_log.hpp"

#include <cinttypes>
#include <cstdlib>
#include <sstream>

#include "sil/run/firmware_scope.hpp"
#include "sil/sim/console_log.hpp"

namespace rdv::sil::run {

nlohmann::json parse_key_values(const std::string& text) {
  nlohmann::json j = nlohmann::json::object();
  std::istringstream in(text);
  std::string tok;
  while (in >> tok) {
    const auto eq = tok.find('=');
    if (eq == std::string::npos || eq == 0) continue;
    const std::string k = tok.substr(0, eq), v = tok.substr(eq + 1);
    char* end = nullptr;
    const double d = std::strtod(v.c_str(), &end);
    if (!v.empty() && end != nullptr && *end == '\0')
      j[k] = d;
    else
      j[k] = v;
  }
  return j;
}

RunLog::RunLog(const hal::Clock& clock, const std::string& dir, bool quiet) : clock_(clock), quiet_(quiet) {
  if (!dir.empty()) {
    text_.open(dir + "/log.txt");
    jsonl_.open(dir + "/events.jsonl");
  }
}

void RunLog::write(hal::LogLevel level, const char* component, const char* text) {
  const SilWorkInsideFirmwareFrame sil_side;  // the sink's own allocations are not the firmware's
  const hal::TimeUs t = clock_.now_us();
  char stamp[40];
  std::snprintf(stamp, sizeof stamp, "%" PRIu64 ".%03" PRIu64, t / 1000000u, (t / 1000u) % 1000u);
  if (text_) text_ << stamp << ' ' << sim::level_name(level) << ' ' << component << ": " << text << '\n';
  if (std::string(component) == "event") {
    nlohmann::json j = parse_key_values(text);
    j["source"] = "follower";
    j["time_s"] = static_cast<double>(t) * 1e-6;
    if (jsonl_) jsonl_ << j.dump() << '\n';
    if (!quiet_) std::printf("[%9s] follower %s\n", stamp, text);
    events_.push_back(std::move(j));
  }
}

void RunLog::event(const std::string& source, nlohmann::json fields) {
  const hal::TimeUs t = clock_.now_us();
  fields["source"] = source;
  fields["time_s"] = static_cast<double>(t) * 1e-6;
  if (jsonl_) jsonl_ << fields.dump() << '\n';
  if (text_) text_ << static_cast<double>(t) * 1e-6 << " info " << source << ": " << fields.dump() << '\n';
  if (!quiet_) {
    std::string line;
    for (auto it = fields.begin(); it != fields.end(); ++it) {
      if (it.key() == "source" || it.key() == "time_s") continue;
      line += " " + it.key() + "=" + (it->is_string() ? it->get<std::string>() : it->dump());
    }
    char stamp[40];
    std::snprintf(stamp, sizeof stamp, "%" PRIu64 ".%03" PRIu64, t / 1000000u, (t / 1000u) % 1000u);
    std::printf("[%9s] %s%s\n", stamp, source.c_str(), line.c_str());
  }
  events_.push_back(std::move(fields));
}

void RunLog::flush() {
  if (text_) text_.flush();
  if (jsonl_) jsonl_.flush();
  std::fflush(stdout);
}

}  // namespace rdv::sil::run
