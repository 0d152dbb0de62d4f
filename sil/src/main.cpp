// rdv-sim — the SIL host's command line. Exit codes (README.md, "Exit codes"; sil/common/cli.hpp):
// 0 the command completed (a run: whatever its outcome, which is in summary.json), 1 a mission
// not met under --fail-on-unmet, 2 a usage or input error (nothing ran), 3 an internal error.
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "sil/campaign/campaign_main.hpp"
#include "sil/common/cli.hpp"
#include "sil/report/report_main.hpp"
#include "sil/run/run_main.hpp"
#include "sil/src/sched_demo.hpp"

namespace {

int run_cli(int argc, char** argv) {
  CLI::App app{"rdv-sim: software-in-the-loop host for the AUV rendezvous planner"};
  app.require_subcommand(1);

  rdv::sil::SchedDemoOptions demo;
  auto* sd = app.add_subcommand("sched-demo", "run the scheduler on the SIL clock with a synthetic workload");
  sd->add_option("--seconds", demo.seconds, "simulated seconds")->check(CLI::Range(0.1, 36000.0));
  rdv::sil::cli::add_seed_option(sd, "--seed", demo.seed, "workload seed, 0..2^64-1");
  sd->add_option("--load", demo.load, "workload scale factor")->check(CLI::Range(0.01, 100.0));

  rdv::sil::run::RunCli run;
  CLI::App* run_cmd = nullptr;
  rdv::sil::run::add_run_command(app, run, run_cmd);

  rdv::sil::run::CheckCli check;  // `rdv-sim check --scenario F...` (sil/run/scenario_check.hpp)
  CLI::App* check_cmd = nullptr;
  rdv::sil::run::add_check_command(app, check, check_cmd);

  rdv::sil::campaign::CampaignCommands campaign;
  campaign.add(app);

  rdv::sil::report::ReportCli report;  // `rdv-sim report DIR` (sil/report)
  CLI::App* report_cmd = nullptr;
  rdv::sil::report::add_report_command(app, report, report_cmd);

  if (const int code = rdv::sil::cli::parse(app, argc, argv); code >= 0) return code;
  if (sd->parsed()) return rdv::sil::run_sched_demo(demo);
  if (run_cmd->parsed()) return rdv::sil::run::run_command(run);
  if (check_cmd->parsed()) return rdv::sil::run::check_command(check);
  if (report_cmd->parsed()) return rdv::sil::report::report_command(report);
  if (campaign.parsed()) return campaign.run();
  return rdv::sil::cli::kExitInput;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run_cli(argc, argv);
  } catch (const std::exception& e) {  // nothing should get here: a bug, or out of memory
    std::fprintf(stderr, "rdv-sim: internal error: %s\n", e.what());
    return rdv::sil::cli::kExitInternal;
  }
}
