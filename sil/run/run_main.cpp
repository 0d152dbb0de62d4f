#include "sil/run/run_main.hpp"

#include <cstdio>

#include "sil/report/report.hpp"
#include "sil/run/runner.hpp"

namespace rdv::sil::run {

void add_run_command(CLI::App& app, RunCli& cli, CLI::App*& cmd) {
  cmd = app.add_subcommand("run", "run one SIL mission from a scenario file");
  cmd->add_option("--scenario", cli.scenario, "scenario JSON file")->required();
  cmd->add_option("--algo", cli.algo, "optimizer: pso, bbo, de or fa (default: the scenario's)")
      ->check(CLI::IsMember({"pso", "bbo", "de", "fa"}));
  // Any 64-bit seed, so a campaign run (its summary.json "seed") can be re-run as it was.
  cmd->add_option_function<std::uint64_t>(
      "--seed",
      [&cli](const std::uint64_t& v) {
        cli.seed = v;
        cli.seed_given = true;
      },
      "base seed, 0..2^64-1: re-derives every component seed (default: the scenario's)");
  cmd->add_option("--out", cli.out, "output directory for logs (CSV, JSON lines, summary, SVG)");
  cmd->add_flag("--quiet", cli.quiet, "no event lines, only the summary");
  cmd->add_flag("--report", cli.report, "also write the mission report OUT/report.html");
  cmd->add_flag("--fp-traps,!--no-fp-traps", cli.fp_traps,
                std::string("trap floating-point invalid operations, division by zero and overflow in the firmware's "
                            "code (exit code 70 with the place and simulated time); default in this build: ") +
                    (fp_traps_default() ? "on (Debug)" : "off"));
  cmd->add_option("--fault", cli.faults,
                  "inject a fault, KEY=VALUE, repeatable: the fields of the scenario's \"faults\" object, e.g. "
                  "modem_loss=0.6, sonar_dropout=[600,120], forged_period_s=30 (docs/reliability.md)");
}

int run_command(const RunCli& cli) {
  LoadResult loaded = load_scenario(cli.scenario);
  if (!loaded.scenario) {
    std::fprintf(stderr, "rdv-sim: bad scenario: %s\n", loaded.error.c_str());
    return 2;
  }
  Scenario s = *loaded.scenario;
  if (cli.seed_given) reseed(s, cli.seed);
  if (!cli.algo.empty()) set_algorithm(s, cli.algo);
  if (std::string fault_error; !apply_fault_options(s, cli.faults, fault_error)) {
    std::fprintf(stderr, "rdv-sim: bad fault option: %s\n", fault_error.c_str());
    return 2;
  }
  RunOptions opt;
  opt.out_dir = cli.out;
  opt.quiet = cli.quiet;
  opt.fp_traps = cli.fp_traps;
  std::printf("rdv-sim run: scenario %s (%s), algorithm %s, seed %llu, output %s/\n", s.name.c_str(), s.file.c_str(),
              s.algorithm.c_str(), static_cast<unsigned long long>(s.seed), cli.out.c_str());
  std::string error;
  const RunSummary r = run_mission(s, opt, error);
  if (r.outcome == "init_failed") {
    std::fprintf(stderr, "rdv-sim: %s\n", error.c_str());
    return 2;
  }
  std::printf("\nsummary: %s\n", r.outcome.c_str());
  std::printf("  rendezvous: Tr %.0f s (mission time %.0f s) +- %.0f s; ", s.rendezvous.tr_s, r.tr_abs_s, r.eps_s);
  if (r.met_time_s >= 0)
    std::printf("met at %.1f s, tf %.1f s, %+.1f s from Tr\n", r.met_time_s, r.tf_s, r.arrival_error_s);
  else
    std::printf("not met%s%s\n", r.cancel_reason.empty() ? "" : ", cancelled: ", r.cancel_reason.c_str());
  std::printf("  minimum clearance (truth): coast %.1f m, obstacles %.1f m", r.min_coast_clearance_m,
              r.min_obstacle_clearance_m);
  for (std::size_t i = 0; i < r.min_clearance_per_obstacle_m.size(); ++i)
    std::printf("%s%zu:%.0f", i == 0 ? " [" : " ", i, r.min_clearance_per_obstacle_m[i]);
  std::printf("%s; collisions %d\n", r.min_clearance_per_obstacle_m.empty() ? "" : "]", r.collisions);
  std::printf("  plans accepted %u (first feasible at evaluation %u), re-plans %u\n", r.plans_accepted,
              r.first_feasible_eval, r.replans);
  std::printf("  modem: frames sent %llu, lost %llu, retries %llu, given up %llu\n",
              static_cast<unsigned long long>(r.frames_sent), static_cast<unsigned long long>(r.frames_lost),
              static_cast<unsigned long long>(r.retries), static_cast<unsigned long long>(r.given_up));
  std::printf("  link: refused %u (bad CRC %u, bad tag %u), duplicates %u, stale %u; sensor values refused %u\n",
              r.link_rejected, r.link_bad_crc, r.link_bad_tag, r.link_duplicates, r.link_stale, r.sensor_rejections);
  if (r.faults_configured) {
    const sim::FaultCounters& f = r.faults;
    std::printf(
        "  faults: corrupted %llu, forged %llu (accepted %llu), replayed %llu (accepted %llu), NaN values %llu, "
        "HADCP dropped %llu, sonar dropped %llu, leader frames suppressed %llu\n",
        static_cast<unsigned long long>(f.corrupted), static_cast<unsigned long long>(f.forged_injected),
        static_cast<unsigned long long>(f.forged_accepted), static_cast<unsigned long long>(f.replayed_injected),
        static_cast<unsigned long long>(f.replayed_accepted), static_cast<unsigned long long>(f.nan_values),
        static_cast<unsigned long long>(f.hadcp_dropped), static_cast<unsigned long long>(f.sonar_dropped),
        static_cast<unsigned long long>(f.leader_frames_suppressed));
  }
  std::printf("  scheduler: overruns %u, skips %u, frame overruns %u (lockstep: task time is simulated)\n",
              r.sched_overruns, r.sched_skips, r.frame_overruns);
  std::printf("  %.0f s simulated in %.2f s wall: %.0fx real time\n", r.sim_time_s, r.wall_s,
              r.wall_s > 0 ? r.sim_time_s / r.wall_s : 0.0);
  std::printf("  logs: %s/ (summary.json, events.jsonl, *.csv, map.svg, log.txt)\n", cli.out.c_str());
  if (cli.report) {  // the mission report (sil/report)
    std::string report_error;
    if (!report::write_report(cli.out, report_error)) {
      std::fprintf(stderr, "rdv-sim: report: %s\n", report_error.c_str());
      return 2;
    }
    std::printf("  report: %s/report.html\n", cli.out.c_str());
  }
  return 0;
}

}  // namespace rdv::sil::run
