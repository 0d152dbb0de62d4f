// sil/campaign/merge.hpp — `rdv-sim merge`: checks that a campaign directory holds every run of
// its manifest exactly once, then aggregates per scenario x algorithm into aggregate.csv, .md and
// a self-contained .html (inline SVG: the paper's Fig. 16 per scenario, success rates). Never
// trusts a half-written run (those carry temporary names) and never writes in place.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "sil/campaign/campaign.hpp"

namespace rdv::sil::campaign {

// The reproducible fields of one run's summary.json the aggregate uses, plus its timing.json.
struct RunRecord {
  RunId id;
  std::uint64_t seed = 0;
  std::string outcome;
  bool success = false;
  double tf_s = -1.0;  // < 0: never met
  double arrival_error_s = 0.0;
  double min_coast_clearance_m = 1e9;     // >= kNoClearance: nothing to clear (no coast)
  double min_obstacle_clearance_m = 1e9;  // >= kNoClearance: no obstacle
  int collisions = 0;
  std::uint32_t replans = 0, plans_accepted = 0, first_feasible_eval = 0;
  std::string cancel_reason;
  double transit_s = -1.0, water_distance_m = 0.0, ground_distance_m = 0.0,
         along_track_current_mps = 0.0;  // < 0: absent
  // Link refusals and injected faults (summary.json "link" / "faults"; absent in old summaries).
  std::uint64_t link_bad_crc = 0, link_bad_tag = 0, link_replays = 0;  // replays: duplicates + stale
  bool faults = false;
  std::uint64_t forged_injected = 0, forged_accepted = 0, replayed_injected = 0, replayed_accepted = 0;
  std::uint64_t corrupted = 0, nan_values = 0;
  // The firmware's own claim beside truth's verdict (summary.json "firmware"; absent in old ones).
  bool has_firmware_claim = false;
  std::string firmware_outcome;
  bool verdict_disagrees = false;
  bool timed = false;  // timing.json present
  double first_plan_wall_ms = 0.0, wall_s = 0.0;
};
constexpr double kNoClearance = 1e8;

struct Cell {  // one scenario x algorithm
  std::size_t scenario = 0, algo = 0;
  std::uint32_t runs = 0, success = 0;
  std::uint32_t met = 0, met_late = 0, cancelled = 0, failsafe = 0, timeout = 0, collision_runs = 0, other = 0;
  std::uint32_t hang = 0;    // killed by the campaign's watchdog (--run-timeout)
  std::uint32_t missed = 0;  // the firmware declared met, truth was never within the radius in the window
  // The firmware's claims (runs whose summary has one): how many it called met, how many disagree with truth.
  std::uint32_t claim_n = 0, firmware_met = 0, disagreements = 0;
  // Safety under faults (issue 7): sums over the cell's runs.
  std::uint32_t fault_runs = 0;  // runs with a fault configured
  std::uint64_t forged_injected = 0, forged_accepted = 0, replayed_injected = 0, replayed_accepted = 0;
  std::uint64_t corrupted = 0, nan_values = 0, link_bad_crc = 0, link_bad_tag = 0, link_replays = 0;
  std::uint32_t tf_n = 0;  // runs that met (in or out of the window)
  double tf_mean_s = 0, tf_std_s = 0, tf_min_s = 0, tf_max_s = 0, arrival_error_mean_s = 0;
  bool has_coast = false, has_obstacles = false;
  double coast_min_m = 0, coast_median_m = 0, obstacle_min_m = 0, obstacle_median_m = 0;
  std::uint32_t planned_n = 0;  // runs with at least one plan
  double first_feasible_eval_median = 0;
  double replans_mean = 0;
  // Current use over the transit (runs with a transit): medians over runs.
  std::uint32_t transit_n = 0;
  double along_current_median_mps = 0, water_distance_median_m = 0, ground_over_water_median = 0;
  long collisions = 0;
  std::uint32_t cancels = 0;      // runs in which the follower sent a cancel
  std::vector<double> tf_values;  // per met run, in run order (Fig. 16)
  // Wall time (not reproducible: aggregated apart, in timing.csv and the timing sections).
  std::uint32_t timed_n = 0;
  std::uint32_t first_plan_timed_n = 0;  // runs with a plan and a measured first_plan_wall_ms (> 0)
  double first_plan_wall_ms_median = 0, first_plan_wall_ms_max = 0, run_wall_s_mean = 0;
};

double median(std::vector<double> v);  // of the values; 0 for none
// Sample standard deviation (n - 1); 0 for fewer than two values.
double sample_std(const std::vector<double>& v);

// Aggregates records (any order) into one cell per scenario x algorithm, scenario-major.
std::vector<Cell> aggregate(const CampaignSpec& spec, const std::vector<RunRecord>& records);

std::string aggregate_csv(const CampaignSpec& spec, const std::vector<Cell>& cells);
std::string timing_csv(const CampaignSpec& spec, const std::vector<Cell>& cells);
// The safety table (issue 7): outcome classes and what the link accepted of injected frames.
std::string safety_csv(const CampaignSpec& spec, const std::vector<Cell>& cells);
// Markdown: the reproducible table, then the wall-time table between the markers below.
std::string aggregate_md(const CampaignSpec& spec, const std::vector<Cell>& cells);
std::string aggregate_html(const CampaignSpec& spec, const std::vector<Cell>& cells);
inline constexpr const char* kTimingBegin = "<!-- timing: wall-clock figures, not reproducible -->";
inline constexpr const char* kTimingEnd = "<!-- /timing -->";

// Reads and checks every run of `spec` under `dir` (shard records, summaries, timing files).
// Errors name the run ("scenario4/de/007 (global index 31): missing summary.json").
bool collect_runs(const std::string& dir, const CampaignSpec& spec, std::vector<RunRecord>& records,
                  std::vector<std::string>& errors);

struct MergeOptions {
  std::string dir;
  std::string manifest;  // empty: DIR/manifest.json
  bool quiet = false;    // no table on stdout
};
int run_merge(const MergeOptions& options);

}  // namespace rdv::sil::campaign
