// rdv-sim — the SIL host's command line.
#include <CLI/CLI.hpp>

#include "sil/campaign/campaign_main.hpp"
#include "sil/report/report_main.hpp"
#include "sil/run/run_main.hpp"
#include "sil/src/sched_demo.hpp"

int main(int argc, char** argv) {
  CLI::App app{"rdv-sim: software-in-the-loop host for the AUV rendezvous planner"};
  app.require_subcommand(1);

  rdv::sil::SchedDemoOptions demo;
  auto* sd = app.add_subcommand("sched-demo", "run the scheduler on the SIL clock with a synthetic workload");
  sd->add_option("--seconds", demo.seconds, "simulated seconds")->check(CLI::Range(0.1, 36000.0));
  sd->add_option("--seed", demo.seed, "workload seed");
  sd->add_option("--load", demo.load, "workload scale factor")->check(CLI::Range(0.01, 100.0));

  rdv::sil::run::RunCli run;
  CLI::App* run_cmd = nullptr;
  rdv::sil::run::add_run_command(app, run, run_cmd);

  rdv::sil::campaign::CampaignCommands campaign;
  campaign.add(app);

  rdv::sil::report::ReportCli report;  // `rdv-sim report DIR` (sil/report)
  CLI::App* report_cmd = nullptr;
  rdv::sil::report::add_report_command(app, report, report_cmd);

  CLI11_PARSE(app, argc, argv);
  if (sd->parsed()) return rdv::sil::run_sched_demo(demo);
  if (run_cmd->parsed()) return rdv::sil::run::run_command(run);
  if (report_cmd->parsed()) return rdv::sil::report::report_command(report);
  if (campaign.parsed()) return campaign.run();
  return 2;
}
