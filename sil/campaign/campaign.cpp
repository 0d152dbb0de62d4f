#include "sil/campaign/campaign.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "firmware/core/rng.hpp"
#include "sil/campaign/merge.hpp"
#include "sil/common/exit_codes.hpp"
#include "sil/maps/map_loader.hpp"
#include "sil/run/runner.hpp"
#include "sil/run/scenario.hpp"
#include "sil/run/scenario_check.hpp"

namespace rdv::sil::campaign {
namespace fs = std::filesystem;

namespace {

bool parse_u32(const std::string& s, std::uint32_t& v) {
  if (s.empty() || s.size() > 9 || !std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return false;
  v = static_cast<std::uint32_t>(std::stoul(s));
  return true;
}

bool parse_i64(const char* s, long long& v) {
  if (s == nullptr || *s == '\0') return false;
  char* end = nullptr;
  errno = 0;
  v = std::strtoll(s, &end, 10);
  return errno == 0 && end != nullptr && *end == '\0';
}

std::string temp_suffix() {
  char host[128] = {0};
  if (gethostname(host, sizeof host - 1) != 0) std::snprintf(host, sizeof host, "host");
  return ".tmp." + std::string(host) + "." + std::to_string(static_cast<long>(getpid()));
}

std::string hms(double s) {
  if (!(s >= 0.0) || s > 1e7) return "?";
  const long t = static_cast<long>(s + 0.5);
  char b[32];
  if (t >= 3600)
    std::snprintf(b, sizeof b, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  else
    std::snprintf(b, sizeof b, "%ld:%02ld", t / 60, t % 60);
  return b;
}

// Progress on stderr: a redrawn bar on a terminal, else one line per 10 % (logs stay short).
class Progress {
 public:
  Progress(std::uint64_t total, bool enabled) : total_(total), enabled_(enabled), tty_(isatty(2) != 0) {}
  void update(std::uint64_t done, std::uint64_t not_met, std::uint64_t errors, bool force = false) {
    if (!enabled_ || total_ == 0) return;
    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double left = done > 0 ? elapsed / static_cast<double>(done) * static_cast<double>(total_ - done) : -1.0;
    const int pct = static_cast<int>(100 * done / total_);
    char line[256];
    if (tty_) {
      if (!force && std::chrono::duration<double>(now - last_draw_).count() < 0.2) return;
      last_draw_ = now;
      constexpr int kWidth = 30;
      const int fill = static_cast<int>(kWidth * done / total_);
      std::string bar(static_cast<std::size_t>(fill), '#');
      bar.append(static_cast<std::size_t>(kWidth - fill), '.');
      std::snprintf(line, sizeof line,
                    "\r\033[K[%s] %llu/%llu runs %3d%%  not met %llu  errors %llu  elapsed %s  left %s", bar.c_str(),
                    static_cast<unsigned long long>(done), static_cast<unsigned long long>(total_), pct,
                    static_cast<unsigned long long>(not_met), static_cast<unsigned long long>(errors),
                    hms(elapsed).c_str(), left < 0 ? "?" : hms(left).c_str());
      std::fputs(line, stderr);
      if (done == total_) std::fputc('\n', stderr);
      std::fflush(stderr);
    } else {
      const int decile = static_cast<int>(10 * done / total_);
      if (decile <= last_decile_ && !(force && done == total_ && !final_printed_)) return;
      if (done == total_) {
        if (final_printed_) return;
        final_printed_ = true;
      }
      last_decile_ = decile;
      std::snprintf(line, sizeof line,
                    "campaign: %llu/%llu runs (%d%%), not met %llu, errors %llu, elapsed %s, left %s\n",
                    static_cast<unsigned long long>(done), static_cast<unsigned long long>(total_), pct,
                    static_cast<unsigned long long>(not_met), static_cast<unsigned long long>(errors),
                    hms(elapsed).c_str(), left < 0 ? "?" : hms(left).c_str());
      std::fputs(line, stderr);
    }
  }
  // A message that must not be overwritten by the bar.
  void note(const std::string& text) {
    if (tty_ && enabled_) std::fputs("\r\033[K", stderr);
    std::fprintf(stderr, "%s\n", text.c_str());
    last_draw_ = {};
  }

 private:
  std::uint64_t total_;
  bool enabled_, tty_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_draw_{};
  int last_decile_ = 0;
  bool final_printed_ = false;
};

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_stop_signal(int) { g_stop = 1; }

struct SummaryCheck {
  bool present = false;
  std::uint64_t seed = 0;
  bool success = false;
};
SummaryCheck read_summary_check(const std::string& dir) {
  SummaryCheck c;
  std::string text;
  if (!read_text(dir + "/summary.json", text)) return c;
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    c.seed = j.at("seed").get<std::uint64_t>();
    c.success = j.at("success").get<bool>();
    c.present = true;
  } catch (const std::exception&) {}
  return c;
}

// One run, in a forked child. Exit code: 0 written, 3 the scenario could not be set up, 4 I/O.
int run_child(const run::Scenario& base, const std::string& algo, std::uint64_t seed, const std::string& dir,
              bool keep_logs) {
  run::Scenario s = base;
  run::reseed(s, seed);
  if (!run::set_algorithm(s, algo)) return 3;
  run::RunOptions opt;
  opt.quiet = true;
  opt.write_svg = keep_logs;
  const std::string tmp_dir = dir + temp_suffix();
  std::error_code ec;
  if (keep_logs) {
    fs::remove_all(tmp_dir, ec);
    opt.out_dir = tmp_dir;
  }
  std::string error;
  const run::RunSummary r = run::run_mission(s, opt, error);
  if (r.outcome == "init_failed") {
    std::fprintf(stderr, "rdv-sim campaign: %s\n", error.c_str());
    if (keep_logs) fs::remove_all(tmp_dir, ec);
    return 3;
  }
  nlohmann::json timing;
  timing["first_plan_wall_ms"] = r.first_plan_wall_ms;
  timing["wall_s"] = r.wall_s;
  timing["plans_accepted"] = r.plans_accepted;
  const std::string timing_text = timing.dump(2) + "\n";
  if (keep_logs) {  // the whole directory appears at once
    {
      std::ofstream t(tmp_dir + "/timing.json");
      t << timing_text;
      if (!t) return 4;
    }
    fs::remove_all(dir, ec);
    fs::rename(tmp_dir, dir, ec);
    if (ec) {
      std::fprintf(stderr, "rdv-sim campaign: cannot rename %s to %s: %s\n", tmp_dir.c_str(), dir.c_str(),
                   ec.message().c_str());
      return 4;
    }
    return 0;
  }
  fs::create_directories(dir, ec);
  std::string werr;
  // summary.json last: its presence means the run is complete.
  if (!write_file_atomic(dir + "/timing.json", timing_text, werr) ||
      !write_file_atomic(dir + "/summary.json", run::summary_json(r) + "\n", werr)) {
    std::fprintf(stderr, "rdv-sim campaign: %s\n", werr.c_str());
    return 4;
  }
  return 0;
}

// The summary of a run the watchdog killed: outcome "hang", nothing else known.
bool write_hang_summary(const std::string& dir, const std::string& scenario, const std::string& algo,
                        std::uint64_t seed, double timeout_s, std::string& error) {
  nlohmann::json j;
  j["scenario"] = scenario;
  j["algorithm"] = algo;
  j["seed"] = seed;
  j["outcome"] = "hang";
  j["success"] = false;
  j["tf_s"] = -1.0;
  j["arrival_error_s"] = 0.0;
  j["min_coast_clearance_m"] = 1e9;
  j["min_obstacle_clearance_m"] = 1e9;
  j["collisions"] = 0;
  j["replans"] = 0;
  j["plans_accepted"] = 0;
  j["first_feasible_eval"] = 0;
  j["cancel_reason"] = "";
  j["hang_after_wall_s"] = timeout_s;
  std::error_code ec;
  fs::remove_all(dir, ec);  // whatever the killed run left (it writes summary.json last)
  fs::create_directories(dir, ec);
  return write_file_atomic(dir + "/summary.json", j.dump(2) + "\n", error);
}

}  // namespace

std::uint64_t fnv1a64(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

std::uint64_t run_seed(std::uint64_t base_seed, const std::string& scenario_key, std::uint32_t run_index) {
  const std::uint64_t scenario_stream = splitmix64(base_seed ^ fnv1a64(scenario_key));
  return splitmix64(scenario_stream + 0x9E3779B97F4A7C15ull * (static_cast<std::uint64_t>(run_index) + 1u));
}

std::uint64_t global_index(const CampaignSpec& spec, const RunId& id) {
  return (static_cast<std::uint64_t>(id.scenario) * spec.runs + id.index) * spec.algos.size() + id.algo;
}

RunId run_at(const CampaignSpec& spec, std::uint64_t g) {
  RunId id;
  const std::uint64_t a = spec.algos.size();
  id.algo = static_cast<std::size_t>(g % a);
  id.index = static_cast<std::uint32_t>((g / a) % spec.runs);
  id.scenario = static_cast<std::size_t>(g / (a * spec.runs));
  return id;
}

std::string run_name(const CampaignSpec& spec, const RunId& id) {
  char idx[16];
  std::snprintf(idx, sizeof idx, "%03u", id.index);
  return spec.scenarios[id.scenario].key + "/" + spec.algos[id.algo] + "/" + idx;
}

std::string run_dir(const std::string& out, const CampaignSpec& spec, const RunId& id) {
  return out + "/runs/" + run_name(spec, id);
}

bool parse_shard(const std::string& text, Shard& shard, std::string& error) {
  const auto slash = text.find('/');
  std::uint32_t i = 0, n = 0;
  if (slash == std::string::npos || !parse_u32(text.substr(0, slash), i) || !parse_u32(text.substr(slash + 1), n) ||
      n == 0 || i < 1 || i > n) {
    error = "--shard: expected i/N with 1 <= i <= N (e.g. 2/8), got '" + text + "'";
    return false;
  }
  shard = {i, n};
  return true;
}

bool shard_from_slurm(GetEnv getenv_fn, Shard& shard, std::string& error) {
  error.clear();
  long long id = 0, count = 0, min = 0, step = 1;
  const char* id_s = getenv_fn("SLURM_ARRAY_TASK_ID");
  if (id_s == nullptr || *id_s == '\0') return false;
  if (!parse_i64(id_s, id) || !parse_i64(getenv_fn("SLURM_ARRAY_TASK_COUNT"), count) || count < 1) {
    error = "SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT are not integers";
    return false;
  }
  if (!parse_i64(getenv_fn("SLURM_ARRAY_TASK_MIN"), min)) min = 1;  // Slurm always sets it; 1 if absent
  if (const char* st = getenv_fn("SLURM_ARRAY_TASK_STEP");
      st != nullptr && *st != '\0' && (!parse_i64(st, step) || step < 1)) {
    error = "SLURM_ARRAY_TASK_STEP is not a positive integer";
    return false;
  }
  const long long offset = id - min;
  if (offset < 0 || offset % step != 0 || offset / step >= count) {
    error = "the Slurm array is not a contiguous range (task " + std::to_string(id) + ", min " + std::to_string(min) +
            ", step " + std::to_string(step) + ", count " + std::to_string(count) +
            "): use --array=1-N or pass --shard i/N";
    return false;
  }
  shard.index = static_cast<std::uint32_t>(offset / step + 1);
  shard.count = static_cast<std::uint32_t>(count);
  return true;
}

// A directory in the scenario list stands for its *.json files, in name order (a scenario set
// such as scenarios/long35); anything else stays as it is.
std::vector<std::string> expand_scenario_dirs(const std::vector<std::string>& items) {
  std::vector<std::string> out;
  for (const std::string& item : items) {
    std::error_code ec;
    if (item.empty() || !fs::is_directory(item, ec)) {
      out.push_back(item);
      continue;
    }
    std::vector<std::string> files;
    for (const fs::directory_entry& e : fs::directory_iterator(item, ec))
      if (e.is_regular_file() && e.path().extension() == ".json") files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    if (files.empty()) files.push_back(item);  // refused by the loader, naming the directory
    out.insert(out.end(), files.begin(), files.end());
  }
  return out;
}

std::string resolve_scenario(const std::string& item, const std::string& scenario_dir) {
  if (item.empty() || !std::all_of(item.begin(), item.end(), [](char c) { return c >= '0' && c <= '9'; })) return item;
  const fs::path p = fs::path(scenario_dir) / ("scenario" + item + ".json");
  if (fs::exists(p) || p.is_absolute()) return p.string();
  const fs::path src = fs::path(maps::default_data_dir()).parent_path().parent_path() / p;  // the source tree
  if (fs::exists(src)) return src.string();
  return p.string();
}

std::string manifest_json(const CampaignSpec& spec) {
  nlohmann::ordered_json j;
  j["format"] = "rdv-campaign-1";
  j["base_seed"] = spec.base_seed;
  j["runs"] = spec.runs;
  j["algos"] = spec.algos;
  nlohmann::ordered_json sc = nlohmann::ordered_json::array();
  for (const ScenarioEntry& e : spec.scenarios) {
    nlohmann::ordered_json x;
    x["key"] = e.key;
    x["seed_key"] = seed_identity(e);
    x["name"] = e.name;
    x["file"] = e.file;
    char h[24];
    std::snprintf(h, sizeof h, "%016llx", static_cast<unsigned long long>(e.file_hash));
    x["file_fnv1a64"] = h;
    x["request_time_s"] = e.request_time_s;
    x["tr_s"] = e.tr_s;
    x["eps_s"] = e.eps_s;
    sc.push_back(x);
  }
  j["scenarios"] = sc;
  j["total_runs"] = spec.total();
  j["global_index"] = "(scenario * runs + run_index) * algos + algo; shard i/N runs g % N == i - 1";
  j["run_seed"] = "splitmix64(splitmix64(base_seed ^ fnv1a64(seed_key)) + 0x9E3779B97F4A7C15 * (run_index + 1))";
  return j.dump(2) + "\n";
}

bool parse_manifest(const std::string& text, CampaignSpec& spec, std::string& error) {
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    if (j.at("format").get<std::string>() != "rdv-campaign-1") {
      error = "unknown manifest format";
      return false;
    }
    CampaignSpec s;
    s.base_seed = j.at("base_seed").get<std::uint64_t>();
    s.runs = j.at("runs").get<std::uint32_t>();
    s.algos = j.at("algos").get<std::vector<std::string>>();
    for (const auto& x : j.at("scenarios")) {
      ScenarioEntry e;
      e.key = x.at("key").get<std::string>();
      e.seed_key = x.value("seed_key", e.key);
      e.name = x.at("name").get<std::string>();
      e.file = x.at("file").get<std::string>();
      e.file_hash = std::stoull(x.at("file_fnv1a64").get<std::string>(), nullptr, 16);
      e.request_time_s = x.at("request_time_s").get<double>();
      e.tr_s = x.at("tr_s").get<double>();
      e.eps_s = x.at("eps_s").get<double>();
      s.scenarios.push_back(e);
    }
    if (s.runs == 0 || s.algos.empty() || s.scenarios.empty()) {
      error = "empty campaign (no runs, algorithms or scenarios)";
      return false;
    }
    spec = std::move(s);
    return true;
  } catch (const std::exception& e) {
    error = std::string("not a campaign manifest: ") + e.what();
    return false;
  }
}

bool read_manifest(const std::string& path, CampaignSpec& spec, std::string& error) {
  std::string text;
  if (!read_text(path, text)) {
    error = path + ": cannot read the manifest";
    return false;
  }
  if (!parse_manifest(text, spec, error)) {
    error = path + ": " + error;
    return false;
  }
  return true;
}

bool same_campaign(const CampaignSpec& a, const CampaignSpec& b) {
  if (a.base_seed != b.base_seed || a.runs != b.runs || a.algos != b.algos || a.scenarios.size() != b.scenarios.size())
    return false;
  for (std::size_t i = 0; i < a.scenarios.size(); ++i) {
    const ScenarioEntry &x = a.scenarios[i], &y = b.scenarios[i];
    if (x.key != y.key || seed_identity(x) != seed_identity(y) || x.file_hash != y.file_hash) return false;
  }
  return true;
}

bool write_file_atomic(const std::string& path, const std::string& content, std::string& error) {
  const std::string tmp = path + temp_suffix();
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f << content;
    f.flush();
    if (!f) {
      error = tmp + ": cannot write";
      std::error_code ec;
      fs::remove(tmp, ec);
      return false;
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    error = "cannot rename " + tmp + " to " + path + ": " + std::strerror(errno);
    std::error_code ec;
    fs::remove(tmp, ec);
    return false;
  }
  return true;
}

bool read_text(const std::string& path, std::string& out) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return false;
  std::ostringstream ss;
  ss << f.rdbuf();
  out = ss.str();
  return true;
}

namespace {

// The campaign's definition from the options: every scenario loaded and keyed, the algorithms
// checked. Returns 0, or the exit code after a message (2: bad arguments).
int define_campaign(const CampaignOptions& o, CampaignSpec& spec, std::vector<run::Scenario>& loaded) {
  if (o.out.empty()) {
    std::fprintf(stderr, "rdv-sim campaign: --out is required\n");
    return cli::kExitInput;
  }
  if (o.runs == 0 || o.scenarios.empty() || o.algos.empty()) {
    std::fprintf(stderr, "rdv-sim campaign: nothing to run (no scenarios, algorithms or runs)\n");
    return cli::kExitInput;
  }
  spec.runs = o.runs;
  spec.base_seed = o.base_seed;
  for (const std::string& item : expand_scenario_dirs(o.scenarios)) {
    const std::string file = resolve_scenario(item, o.scenario_dir);
    run::LoadResult lr = run::load_scenario(file);  // checked against its world (sil/run/scenario_check.hpp)
    for (const std::string& w : lr.warnings) std::fprintf(stderr, "rdv-sim campaign: warning: %s\n", w.c_str());
    if (!lr.scenario) {
      std::fprintf(stderr, "rdv-sim campaign: bad scenario '%s': %s\n", item.c_str(), lr.error.c_str());
      return cli::kExitInput;
    }
    ScenarioEntry e;
    e.key = fs::path(file).stem().string();
    e.seed_key = lr.scenario->instance_key.empty() ? e.key : lr.scenario->instance_key;
    e.file = file;
    e.name = lr.scenario->name;
    std::string bytes;
    read_text(file, bytes);
    e.file_hash = fnv1a64(bytes);
    e.request_time_s = lr.scenario->rendezvous.request_time_s;
    e.tr_s = lr.scenario->rendezvous.tr_s;
    e.eps_s = lr.scenario->rendezvous.eps_s;
    for (const ScenarioEntry& prev : spec.scenarios)
      if (prev.key == e.key) {
        std::fprintf(stderr, "rdv-sim campaign: scenario '%s' is listed twice\n", e.key.c_str());
        return cli::kExitInput;
      }
    // The obstacles are drawn from the run's seed: every run seed of the campaign places them
    // here, before the first run starts (not only the shard's: all shards refuse alike).
    std::vector<std::uint64_t> seeds(spec.runs);
    for (std::uint32_t i = 0; i < spec.runs; ++i) seeds[i] = run_seed(spec.base_seed, seed_identity(e), i);
    if (std::string err; !run::check_obstacle_seeds(*lr.scenario, seeds, err)) {
      std::fprintf(stderr, "rdv-sim campaign: bad scenario '%s': %s\n", item.c_str(), err.c_str());
      return cli::kExitInput;
    }
    spec.scenarios.push_back(e);
    loaded.push_back(std::move(*lr.scenario));
  }
  for (const std::string& a : o.algos) {
    run::Scenario probe = loaded.front();
    if (!run::set_algorithm(probe, a)) {
      std::fprintf(stderr, "rdv-sim campaign: unknown algorithm '%s' (pso, bbo, de, fa)\n", a.c_str());
      return cli::kExitInput;
    }
    if (std::count(o.algos.begin(), o.algos.end(), a) > 1) {
      std::fprintf(stderr, "rdv-sim campaign: algorithm '%s' is listed twice\n", a.c_str());
      return cli::kExitInput;
    }
  }
  spec.algos = o.algos;
  return 0;
}

// This process's share (--shard, else the Slurm array, else 1/1) and its worker count (--jobs,
// else SLURM_CPUS_PER_TASK, else the hardware threads). Returns 0 or the exit code.
int choose_share(const CampaignOptions& o, Shard& shard, unsigned& jobs) {
  std::string err;
  if (!o.shard.empty()) {
    if (!parse_shard(o.shard, shard, err)) {
      std::fprintf(stderr, "rdv-sim campaign: %s\n", err.c_str());
      return cli::kExitInput;
    }
  } else if (!shard_from_slurm([](const char* n) -> const char* { return std::getenv(n); }, shard, err) &&
             !err.empty()) {
    std::fprintf(stderr, "rdv-sim campaign: %s\n", err.c_str());
    return cli::kExitInput;
  }
  jobs = o.jobs;
  if (jobs == 0) {
    long long cpus = 0;
    if (parse_i64(std::getenv("SLURM_CPUS_PER_TASK"), cpus) && cpus > 0)
      jobs = static_cast<unsigned>(cpus);
    else
      jobs = std::max(1u, std::thread::hardware_concurrency());
  }
  return 0;
}

// The directory: runs/, shards/ and the manifest (written, or the same campaign's: else refused).
int prepare_directory(const CampaignOptions& o, const CampaignSpec& spec) {
  std::error_code ec;
  fs::create_directories(o.out + "/runs", ec);
  fs::create_directories(o.out + "/shards", ec);
  if (ec) {
    std::fprintf(stderr, "rdv-sim campaign: cannot create %s: %s\n", o.out.c_str(), ec.message().c_str());
    return cli::kExitInternal;
  }
  std::string err;
  const std::string manifest_path = o.out + "/manifest.json";
  if (fs::exists(manifest_path)) {
    CampaignSpec existing;
    if (!read_manifest(manifest_path, existing, err)) {
      std::fprintf(stderr, "rdv-sim campaign: %s\n", err.c_str());
      return cli::kExitInternal;
    }
    if (!same_campaign(existing, spec)) {
      std::fprintf(stderr,
                   "rdv-sim campaign: %s holds another campaign (scenarios, scenario files, algorithms, runs or base "
                   "seed differ): use a new --out\n",
                   o.out.c_str());
      return cli::kExitInput;
    }
  } else if (!write_file_atomic(manifest_path, manifest_json(spec), err)) {
    std::fprintf(stderr, "rdv-sim campaign: %s\n", err.c_str());
    return cli::kExitInternal;
  }
  return 0;
}

std::uint64_t seed_of(const CampaignSpec& spec, const RunId& id) {
  return run_seed(spec.base_seed, seed_identity(spec.scenarios[id.scenario]), id.index);
}

// This shard's global indices: to run, or already recorded (--resume: a summary with the right
// seed and the timing beside it).
void plan_runs(const CampaignOptions& o, const CampaignSpec& spec, const Shard& shard, std::vector<std::uint64_t>& todo,
               std::vector<std::uint64_t>& recorded) {
  for (std::uint64_t g = shard.index - 1; g < spec.total(); g += shard.count) {
    if (o.resume) {
      const RunId id = run_at(spec, g);
      const SummaryCheck c = read_summary_check(run_dir(o.out, spec, id));
      if (c.present && c.seed == seed_of(spec, id) && fs::exists(run_dir(o.out, spec, id) + "/timing.json")) {
        recorded.push_back(g);
        continue;
      }
    }
    todo.push_back(g);
  }
}

// The shard's forked workers: at most `jobs` runs at a time, a watchdog that kills a run past
// --run-timeout (recorded as a hang), SIGINT/SIGTERM passed on to the workers.
class WorkerPool {
 public:
  WorkerPool(const CampaignOptions& o, const CampaignSpec& spec, const std::vector<run::Scenario>& loaded,
             unsigned jobs, const std::vector<std::uint64_t>& todo, std::vector<std::uint64_t>& recorded)
      : o_(o),
        spec_(spec),
        loaded_(loaded),
        jobs_(jobs),
        todo_(todo),
        recorded_(recorded),
        progress_(todo.size(), o.progress) {}
  // Every run of `todo`, or until a signal; returns when every worker has been reaped.
  void run();
  std::uint64_t done() const { return done_; }
  std::uint64_t not_met() const { return not_met_; }
  std::uint64_t errors() const { return errors_; }
  const std::vector<std::uint64_t>& failed() const { return failed_; }

 private:
  void start_workers();
  void watchdog();
  void settle(pid_t pid, int status);  // a worker ended

  const CampaignOptions& o_;
  const CampaignSpec& spec_;
  const std::vector<run::Scenario>& loaded_;
  unsigned jobs_;
  const std::vector<std::uint64_t>& todo_;
  std::vector<std::uint64_t>& recorded_;
  Progress progress_;
  struct sigaction old_int_ {
  }, old_term_{};
  std::map<pid_t, std::uint64_t> running_;
  std::map<pid_t, std::chrono::steady_clock::time_point> started_;
  std::set<pid_t> hung_;  // killed by the watchdog
  std::size_t next_ = 0;
  std::uint64_t done_ = 0, not_met_ = 0, errors_ = 0;
  std::vector<std::uint64_t> failed_;
};

void WorkerPool::run() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &old_int_);
  sigaction(SIGTERM, &sa, &old_term_);
  while ((next_ < todo_.size() && g_stop == 0) || !running_.empty()) {
    if (g_stop != 0 && !running_.empty()) {
      for (const auto& [pid, g] : running_) kill(pid, SIGTERM);
    }
    start_workers();
    watchdog();
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid > 0) {
      settle(pid, status);
      continue;
    }
    if (pid < 0 && errno == ECHILD) running_.clear();
    progress_.update(done_, not_met_, errors_);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
  if (todo_.empty()) progress_.update(0, 0, 0, true);
}

void WorkerPool::start_workers() {
  while (g_stop == 0 && running_.size() < jobs_ && next_ < todo_.size()) {
    const std::uint64_t g = todo_[next_++];
    const RunId id = run_at(spec_, g);
    const std::uint64_t seed = seed_of(spec_, id);
    const std::string dir = run_dir(o_.out, spec_, id);
    std::fflush(nullptr);
    const pid_t pid = fork();
    if (pid < 0) {
      progress_.note("rdv-sim campaign: fork failed: " + std::string(std::strerror(errno)));
      --next_;
      break;
    }
    if (pid == 0) {
      sigaction(SIGINT, &old_int_, nullptr);
      sigaction(SIGTERM, &old_term_, nullptr);
      if (std::freopen("/dev/null", "w", stdout) == nullptr) _exit(4);
      const int code = run_child(loaded_[id.scenario], spec_.algos[id.algo], seed, dir, o_.keep_logs);
      std::fflush(nullptr);
      _exit(code);
    }
    running_[pid] = g;
    started_[pid] = std::chrono::steady_clock::now();
  }
}

void WorkerPool::watchdog() {
  for (const auto& [rp, t0] : started_) {
    if (!hung_.count(rp) &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > o_.run_timeout_s) {
      kill(rp, SIGKILL);
      hung_.insert(rp);
    }
  }
}

void WorkerPool::settle(pid_t pid, int status) {
  const auto it = running_.find(pid);
  if (it == running_.end()) return;
  const std::uint64_t g = it->second;
  running_.erase(it);
  started_.erase(pid);
  const RunId id = run_at(spec_, g);
  ++done_;
  if (hung_.erase(pid) > 0) {  // recorded as a result: the run did not finish in time
    char timeout_text[32];
    std::snprintf(timeout_text, sizeof timeout_text, "%g", o_.run_timeout_s);
    const std::uint64_t seed = seed_of(spec_, id);
    std::string err;
    if (write_hang_summary(run_dir(o_.out, spec_, id), spec_.scenarios[id.scenario].name, spec_.algos[id.algo], seed,
                           o_.run_timeout_s, err)) {
      recorded_.push_back(g);
      ++not_met_;
      progress_.note("rdv-sim campaign: run " + run_name(spec_, id) + " (seed " + std::to_string(seed) +
                     ") still running after " + timeout_text + " s: killed, recorded as a hang");
    } else {
      ++errors_;
      failed_.push_back(g);
      progress_.note("rdv-sim campaign: " + err);
    }
  } else if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
    recorded_.push_back(g);
    if (!read_summary_check(run_dir(o_.out, spec_, id)).success) ++not_met_;
  } else {
    ++errors_;
    failed_.push_back(g);
    const std::string why = WIFEXITED(status) ? "exit code " + std::to_string(WEXITSTATUS(status))
                                              : "killed by signal " + std::to_string(WTERMSIG(status));
    progress_.note("rdv-sim campaign: run " + run_name(spec_, id) + " (global index " + std::to_string(g) + ", seed " +
                   std::to_string(seed_of(spec_, id)) + ") failed: " + why);
  }
  progress_.update(done_, not_met_, errors_, done_ == todo_.size());
}

// DIR/shards/shard-i-of-N.json: which runs this shard wrote (merge checks "exactly once").
bool write_shard_record(const CampaignOptions& o, const Shard& shard, std::vector<std::uint64_t> recorded,
                        const WorkerPool& pool, std::string& err) {
  std::sort(recorded.begin(), recorded.end());
  nlohmann::ordered_json rec;
  rec["shard"] = shard.index;
  rec["count"] = shard.count;
  rec["runs"] = recorded;
  rec["failed"] = pool.failed();
  rec["complete"] = g_stop == 0 && pool.errors() == 0;
  const std::string rec_path =
      o.out + "/shards/shard-" + std::to_string(shard.index) + "-of-" + std::to_string(shard.count) + ".json";
  return write_file_atomic(rec_path, rec.dump(1) + "\n", err);
}

}  // namespace

int run_campaign(const CampaignOptions& o) {
  CampaignSpec spec;
  std::vector<run::Scenario> loaded;
  Shard shard;
  unsigned jobs = 0;
  if (const int code = define_campaign(o, spec, loaded); code != 0) return code;
  if (const int code = choose_share(o, shard, jobs); code != 0) return code;
  if (const int code = prepare_directory(o, spec); code != 0) return code;

  std::vector<std::uint64_t> todo, recorded;
  plan_runs(o, spec, shard, todo, recorded);
  std::printf(
      "rdv-sim campaign: %zu scenario(s) x %zu algorithm(s) x %u runs = %llu runs, base seed %llu; shard %u/%u: %zu "
      "to run%s, %u job(s); output %s/\n",
      spec.scenarios.size(), spec.algos.size(), spec.runs, static_cast<unsigned long long>(spec.total()),
      static_cast<unsigned long long>(spec.base_seed), shard.index, shard.count, todo.size(),
      recorded.empty() ? "" : (" (" + std::to_string(recorded.size()) + " already done)").c_str(), jobs, o.out.c_str());
  std::fflush(stdout);

  WorkerPool pool(o, spec, loaded, jobs, todo, recorded);
  pool.run();
  std::string err;
  if (!write_shard_record(o, shard, recorded, pool, err)) {
    std::fprintf(stderr, "rdv-sim campaign: %s\n", err.c_str());
    return cli::kExitInternal;
  }
  if (g_stop != 0) {
    std::fprintf(stderr, "rdv-sim campaign: stopped by a signal after %llu of %zu runs\n",
                 static_cast<unsigned long long>(pool.done()), todo.size());
    return cli::kExitInternal;
  }
  std::printf("rdv-sim campaign: shard %u/%u: %zu runs written, %llu not met, %llu errors\n", shard.index, shard.count,
              recorded.size(), static_cast<unsigned long long>(pool.not_met()),
              static_cast<unsigned long long>(pool.errors()));
  if (pool.errors() > 0) return cli::kExitInternal;
  if (shard.count == 1 && o.merge) {
    MergeOptions m;
    m.dir = o.out;
    if (run_merge(m) != cli::kExitOk) return cli::kExitInternal;  // its own runs: not an input error
  }
  if (o.fail_on_unmet && pool.not_met() > 0) {
    std::fprintf(stderr, "rdv-sim campaign: %llu run(s) not met: exit %d (--fail-on-unmet)\n",
                 static_cast<unsigned long long>(pool.not_met()), cli::kExitUnmet);
    return cli::kExitUnmet;
  }
  return cli::kExitOk;
}

}  // namespace rdv::sil::campaign
