// sil/campaign/campaign.hpp — Monte Carlo campaigns: every (scenario, algorithm, run index) of a
// study, run in forked worker processes, each run's seed derived from (base seed, scenario, run
// index) only, so results never depend on how the work is split (--jobs, --shard, Slurm arrays).
// Owns the campaign layout on disk (manifest, per-run summaries, shard records); never writes a
// file in place: everything goes to a temporary name first and is renamed (docs/campaigns.md).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace rdv::sil::campaign {

struct ScenarioEntry {
  std::string key;              // directory name: the file's stem ("scenario4")
  std::string seed_key;         // seed identity: the scenario's "instance_key" if it has one, else `key`
  std::string file;             // the scenario file as resolved when the campaign started
  std::string name;             // the scenario's own name (summary.json "scenario")
  std::uint64_t file_hash = 0;  // FNV-1a of the file's bytes: shards must run the same file
  double request_time_s = 0.0, tr_s = 0.0, eps_s = 0.0;  // Tr and eps, for the aggregate
};

struct CampaignSpec {
  std::vector<ScenarioEntry> scenarios;
  std::vector<std::string> algos;
  std::uint32_t runs = 30;
  std::uint64_t base_seed = 1;
  std::uint64_t total() const { return static_cast<std::uint64_t>(scenarios.size()) * algos.size() * runs; }
};

struct RunId {
  std::size_t scenario = 0, algo = 0;
  std::uint32_t index = 0;  // run index, 0-based
};

// The run seed: splitmix64 of (base seed, FNV-1a of the scenario's seed key, run index). The algorithm
// is deliberately not an input: every algorithm meets the same instance for a given run index.
std::uint64_t run_seed(std::uint64_t base_seed, const std::string& scenario_key, std::uint32_t run_index);
// The key a scenario's run seeds come from (seed_key, or key when it has none).
inline const std::string& seed_identity(const ScenarioEntry& e) { return e.seed_key.empty() ? e.key : e.seed_key; }
std::uint64_t fnv1a64(const std::string& bytes);

// The global index orders runs scenario-major, then run index, then algorithm:
// g = (scenario * runs + index) * algos + algo. Shard i/N (1-based) runs every g with g % N == i-1.
std::uint64_t global_index(const CampaignSpec& spec, const RunId& id);
RunId run_at(const CampaignSpec& spec, std::uint64_t g);
// "scenario4/de/007": the run's name in messages and its directory under DIR/runs/.
std::string run_name(const CampaignSpec& spec, const RunId& id);
std::string run_dir(const std::string& out, const CampaignSpec& spec, const RunId& id);

struct Shard {
  std::uint32_t index = 1;  // 1-based
  std::uint32_t count = 1;
};
// "i/N" with 1 <= i <= N.
bool parse_shard(const std::string& text, Shard& shard, std::string& error);
// From SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_COUNT, SLURM_ARRAY_TASK_MIN (and _STEP): the task's
// 1-based position in the array, whether the array starts at 0 or 1. `getenv` is injectable for
// tests. Returns false with an empty error when the variables are not set (not an array task).
using GetEnv = const char* (*)(const char*);
bool shard_from_slurm(GetEnv getenv_fn, Shard& shard, std::string& error);

// Scenario list items: "4" -> <scenario_dir>/scenario4.json, anything else is a file path.
std::string resolve_scenario(const std::string& item, const std::string& scenario_dir);
// Directories in a --scenarios list stand for the *.json files in them, in name order.
std::vector<std::string> expand_scenario_dirs(const std::vector<std::string>& items);

// DIR/manifest.json: the campaign's definition (not the shard); merge reads it.
std::string manifest_json(const CampaignSpec& spec);
bool parse_manifest(const std::string& text, CampaignSpec& spec, std::string& error);
bool read_manifest(const std::string& path, CampaignSpec& spec, std::string& error);
// Same campaign (files may be reached by different paths): scenarios, hashes, algos, runs, seed.
bool same_campaign(const CampaignSpec& a, const CampaignSpec& b);

// Writes `content` to path.tmp.<host>.<pid> and renames it onto `path` (atomic on POSIX).
bool write_file_atomic(const std::string& path, const std::string& content, std::string& error);
bool read_text(const std::string& path, std::string& out);

struct CampaignOptions {
  std::vector<std::string> scenarios{"1", "2", "3", "4"};
  std::vector<std::string> algos{"pso", "bbo", "de", "fa"};
  std::uint32_t runs = 30;
  unsigned jobs = 0;  // 0: SLURM_CPUS_PER_TASK, else the machine's hardware threads
  std::string out;
  std::uint64_t base_seed = 1;
  std::string shard;  // "i/N"; empty: from the Slurm array variables, else 1/1
  std::string scenario_dir = "scenarios";
  bool keep_logs = false;  // every run's full logs, not only summary.json and timing.json
  bool resume = false;     // skip runs whose summary.json is already there with the right seed
  bool merge = true;       // merge at the end when not sharded
  bool progress = true;
  // Watchdog: a run still going after this many wall seconds is killed and recorded as outcome
  // "hang" (a firmware frame that never returns must not stall the campaign, and it is a result).
  double run_timeout_s = 1800.0;
  bool fail_on_unmet = false;  // exit 1 when a run of the share did not meet its mission
};

// Runs the campaign's share; returns the process exit code (sil/common/exit_codes.hpp): 0 every
// run written, whatever its outcome; 1 with fail_on_unmet, a run written but not met; 2 bad
// arguments or a scenario refused (each is checked, at every run seed of the campaign, before
// the first run starts); 3 a run that failed (crash, I/O), an I/O error, a failed merge of its
// own runs, or a stop by a signal.
int run_campaign(const CampaignOptions& options);

}  // namespace rdv::sil::campaign
