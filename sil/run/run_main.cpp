#include "sil/run/run_main.hpp"

#include <cstdio>

#include "sil/common/cli.hpp"
#include "sil/report/report.hpp"
#include "sil/run/runner.hpp"
#include "sil/run/scenario_check.hpp"

namespace rdv::sil::run {

void add_run_command(CLI::App& app, RunCli& cli, CLI::App*& cmd) {
  cmd = app.add_subcommand("run", "run one SIL mission from a scenario file");
  cmd->add_option("--scenario", cli.scenario, "scenario JSON file")->required();
  cmd->add_option("--algo", cli.algo, "optimizer: pso, bbo, de or fa (default: the scenario's)")
      ->check(CLI::IsMember({"pso", "bbo", "de", "fa"}));
  // Any 64-bit seed, so a campaign run (its summary.json "seed") can be re-run as it was; a
  // negative or non-numeric one is refused (exit 2), never wrapped.
  cli::add_seed_option(cmd, "--seed", cli.seed,
                       "base seed, 0..2^64-1: re-derives every component seed (default: the scenario's)",
                       &cli.seed_given);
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
  cmd->add_option("--cpu-profile", cli.cpu_profile,
                  "charge each task modelled time for its work on this computer: host, a53 or m7 (docs/vehicle.md); "
                  "default: tasks take no time");
  cmd->add_option_function<double>(
      "--cpu-scale",
      [&cli](double k) {
        cli.cpu_scale = k;
        cli.cpu_scale_given = true;
      },
      "the task-time model at K (> 0) times the profile's costs (alone: the host's)");
  cmd->add_flag("--fail-on-unmet", cli.fail_on_unmet,
                "exit 1 when the mission was not met (summary.json \"success\" false); default: 0 for any outcome");
  cmd->add_option("--vehicle", cli.vehicle,
                  "fly the mission through a vehicle program speaking the vehicle protocol on its stdin/stdout, "
                  "started with /bin/sh -c, e.g. \"build/host/firmware/port/linux/rdv-vehicle\" (docs/vehicle.md); "
                  "the output is byte-identical to the in-process run's");
  cmd->add_option("--vehicle-timeout", cli.vehicle_timeout_s,
                  "seconds the vehicle program may take to answer one frame before the run ends with "
                  "outcome vehicle_fault (default 10)")
      ->check(CLI::Range(0.01, 3600.0));
}

void add_check_command(CLI::App& app, CheckCli& cli, CLI::App*& cmd) {
  cmd = app.add_subcommand("check",
                           "check scenario files against their world without running them; print each resolved "
                           "(base chain merged, every default written out) as JSON");
  cmd->add_option("--scenario", cli.scenarios, "scenario JSON file(s)")->required();
  cmd->add_flag("--quiet", cli.quiet, "print only the verdicts (stderr), not the resolved scenarios");
}

int check_command(const CheckCli& cli) {
  int code = cli::kExitOk;
  for (const std::string& file : cli.scenarios) {
    const LoadResult r = load_scenario(file);
    for (const std::string& w : r.warnings) std::fprintf(stderr, "rdv-sim check: warning: %s\n", w.c_str());
    if (!r.scenario) {
      std::fprintf(stderr, "rdv-sim check: refused: %s\n", r.error.c_str());
      code = cli::kExitInput;
      continue;
    }
    if (!cli.quiet) std::fputs(r.resolved_json.c_str(), stdout);
    std::fprintf(stderr, "rdv-sim check: %s: ok (%s)\n", file.c_str(), r.scenario->name.c_str());
  }
  return code;
}

int run_command(const RunCli& cli) {
  LoadResult loaded = load_scenario(cli.scenario);
  for (const std::string& w : loaded.warnings) std::fprintf(stderr, "rdv-sim: warning: %s\n", w.c_str());
  if (!loaded.scenario) {
    std::fprintf(stderr, "rdv-sim: bad scenario: %s\n", loaded.error.c_str());
    return cli::kExitInput;
  }
  Scenario s = *loaded.scenario;
  if (cli.seed_given) {
    reseed(s, cli.seed);
    // The obstacles are drawn from the seed: placed again at this one before anything runs.
    if (std::string seed_error; !check_obstacle_seeds(s, {cli.seed}, seed_error)) {
      std::fprintf(stderr, "rdv-sim: bad scenario: %s\n", seed_error.c_str());
      return cli::kExitInput;
    }
  }
  if (!cli.algo.empty()) set_algorithm(s, cli.algo);
  if (std::string fault_error; !apply_fault_options(s, cli.faults, fault_error)) {
    std::fprintf(stderr, "rdv-sim: bad fault option: %s\n", fault_error.c_str());
    return cli::kExitInput;
  }
  RunOptions opt;
  opt.out_dir = cli.out;
  opt.quiet = cli.quiet;
  opt.fp_traps = cli.fp_traps;
  opt.vehicle.command = cli.vehicle;
  opt.vehicle.frame_timeout_s = cli.vehicle_timeout_s;
  if (!cli.cpu_profile.empty() || cli.cpu_scale_given) {
    opt.cpu_profile = cli.cpu_profile.empty() ? "host" : cli.cpu_profile;
    opt.cpu_scale = cli.cpu_scale;
  }
  std::printf("rdv-sim run: scenario %s (%s), algorithm %s, seed %llu, output %s/\n", s.name.c_str(), s.file.c_str(),
              s.algorithm.c_str(), static_cast<unsigned long long>(s.seed), cli.out.c_str());
  std::string error;
  const RunSummary r = run_mission(s, opt, error);
  if (r.outcome == "init_failed") {  // the world refused the scenario (map, parameters, firmware init)
    std::fprintf(stderr, "rdv-sim: %s\n", error.c_str());
    return cli::kExitInput;
  }
  if (r.outcome == "vehicle_fault") {  // the vehicle program died, hung, or broke the protocol
    std::fprintf(stderr, "rdv-sim: %s\n", error.c_str());
    return cli::kExitInternal;
  }
  std::printf("\nsummary: %s (truth)%s\n", r.outcome.c_str(),
              r.verdict_disagrees ? "; the firmware's claim DISAGREES" : "");
  std::printf("  rendezvous: Tr %.0f s (mission time %.0f s) +- %.0f s; ", s.rendezvous.tr_s, r.tr_abs_s, r.eps_s);
  if (r.truth.arrival_time_s >= 0)
    std::printf("arrived at %.1f s (truth), tf %.1f s, %+.1f s from Tr", r.truth.arrival_time_s, r.tf_s,
                r.arrival_error_s);
  else
    std::printf("never arrived (truth: %.1f m from the point at the end)", r.truth.final_distance_m);
  if (r.met_time_s >= 0) std::printf("; met at %.1f s", r.met_time_s);
  std::printf("%s%s\n", r.cancel_reason.empty() ? "" : "; cancelled: ", r.cancel_reason.c_str());
  std::printf("  firmware's claim: %s (state %s", r.firmware.outcome.c_str(), r.firmware.final_state.c_str());
  if (r.firmware.met_time_s >= 0) std::printf(", declared met at %.1f s", r.firmware.met_time_s);
  std::printf(")\n");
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
  if (!r.cpu_profile.empty())
    std::printf("  task-time model: %s x %g, firmware frames missed %llu, first plan %.2f s after the request\n",
                r.cpu_profile.c_str(), r.cpu_scale, static_cast<unsigned long long>(r.firmware_frames_missed),
                r.first_plan_latency_s);
  std::printf("  %.0f s simulated in %.2f s wall: %.0fx real time\n", r.sim_time_s, r.wall_s,
              r.wall_s > 0 ? r.sim_time_s / r.wall_s : 0.0);
  std::printf("  logs: %s/ (summary.json, events.jsonl, *.csv, map.svg, log.txt)\n", cli.out.c_str());
  if (cli.report) {  // the mission report (sil/report)
    std::string report_error;
    if (!report::write_report(cli.out, report_error)) {  // of the files this run has just written
      std::fprintf(stderr, "rdv-sim: report: %s\n", report_error.c_str());
      return cli::kExitInternal;
    }
    std::printf("  report: %s/report.html\n", cli.out.c_str());
  }
  if (cli.fail_on_unmet && !r.success) {
    std::fprintf(stderr, "rdv-sim: the mission was not met (outcome %s): exit %d (--fail-on-unmet)\n",
                 r.outcome.c_str(), cli::kExitUnmet);
    return cli::kExitUnmet;
  }
  return cli::kExitOk;
}

}  // namespace rdv::sil::run
