#include "sil/campaign/campaign_main.hpp"

#include <sstream>

#include "sil/common/cli.hpp"

namespace rdv::sil::campaign {
namespace {
std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto b = item.find_first_not_of(" \t");
    const auto e = item.find_last_not_of(" \t");
    if (b != std::string::npos) out.push_back(item.substr(b, e - b + 1));
  }
  return out;
}
}  // namespace

void CampaignCommands::add(CLI::App& app) {
  CLI::App* c = app.add_subcommand("campaign",
                                   "Monte Carlo campaign: every scenario x algorithm x run, in parallel, "
                                   "then the aggregate (docs/campaigns.md)");
  campaign_cmd_ = c;
  c->add_option("--scenarios", scenarios_,
                "comma list: k = <scenario-dir>/scenario<k>.json, scenario file paths, or directories of them")
      ->capture_default_str();
  c->add_option("--algos", algos_, "comma list of optimizers (pso, bbo, de, fa)")->capture_default_str();
  c->add_option("--runs", campaign_.runs, "runs per scenario and algorithm")
      ->check(CLI::Range(1u, 100000u))
      ->capture_default_str();
  c->add_option("--jobs,-j", campaign_.jobs, "worker processes (default: SLURM_CPUS_PER_TASK, else the CPU count)");
  c->add_option("--out", campaign_.out, "campaign directory (manifest.json, runs/, shards/, aggregate.*)")->required();
  cli::add_seed_option(c, "--base-seed", campaign_.base_seed,
                       "base seed, 0..2^64-1 (default 1); run seeds derive from (base seed, scenario, run index)");
  c->add_option("--shard", campaign_.shard,
                "run only share i of N (1-based): global indices g with g % N == i-1 (default: from "
                "SLURM_ARRAY_TASK_ID/COUNT/MIN when set, else 1/1)");
  c->add_option("--scenario-dir", campaign_.scenario_dir, "where numbered scenarios are found")->capture_default_str();
  c->add_flag("--keep-logs", campaign_.keep_logs,
              "keep every run's full logs (CSV, JSON lines, SVG), not only summary.json");
  c->add_flag("--resume", campaign_.resume,
              "skip runs already written with the right seed (a requeued or interrupted shard)");
  c->add_option("--run-timeout", campaign_.run_timeout_s,
                "wall seconds after which a run is killed and recorded as outcome \"hang\"")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  c->add_flag("--no-merge", no_merge_, "do not merge at the end (unsharded campaigns merge by default)");
  c->add_flag("--no-progress", no_progress_, "no progress output on stderr");
  c->add_flag("--fail-on-unmet", campaign_.fail_on_unmet,
              "exit 1 when a run was written but did not meet its mission (default: 0 for any outcomes)");

  CLI::App* m =
      app.add_subcommand("merge", "check a campaign directory (every run exactly once) and write its aggregate");
  merge_cmd_ = m;
  m->add_option("dir", merge_.dir, "campaign directory")->required();
  m->add_option("--manifest", merge_.manifest, "the campaign's manifest (default: DIR/manifest.json)");
  m->add_flag("--quiet", merge_.quiet, "do not print the table");
}

bool CampaignCommands::parsed() const {
  return (campaign_cmd_ != nullptr && campaign_cmd_->parsed()) || (merge_cmd_ != nullptr && merge_cmd_->parsed());
}

int CampaignCommands::run() {
  if (merge_cmd_->parsed()) return run_merge(merge_);
  campaign_.scenarios = split_list(scenarios_);
  campaign_.algos = split_list(algos_);
  campaign_.progress = !no_progress_;
  campaign_.merge = !no_merge_;
  return run_campaign(campaign_);
}

}  // namespace rdv::sil::campaign
