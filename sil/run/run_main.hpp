// sil/run/run_main.hpp — `rdv-sim run`: one mission from a scenario file; `rdv-sim check`: the
// scenario files checked (sil/run/scenario_check.hpp) and printed resolved, nothing flown.
// Exit codes: sil/common/cli.hpp (README.md, "Exit codes").
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "sil/run/fp_traps.hpp"

namespace rdv::sil::run {

struct RunCli {
  std::string scenario;
  std::string algo;  // empty: the scenario's
  std::uint64_t seed = 0;
  bool seed_given = false;  // false: the scenario's seed
  std::string out = "out/run";
  bool quiet = false;
  bool report = false;                 // also write DIR/report.html (sil/report)
  bool fp_traps = fp_traps_default();  // --fp-traps / --no-fp-traps; default on in Debug builds
  std::vector<std::string> faults;     // --fault KEY=VALUE items (issue 7)
  bool fail_on_unmet = false;          // exit 1 when the mission was not met (summary.json "success")
  std::string cpu_profile;             // the task-time model (sil/run/cpu_model.hpp); empty: off
  double cpu_scale = 1.0;
  bool cpu_scale_given = false;
  std::string vehicle;                 // --vehicle "<command>": the firmware in a vehicle program
  double vehicle_timeout_s = 10.0;     // --vehicle-timeout: per frame
};

void add_run_command(CLI::App& app, RunCli& cli, CLI::App*& cmd);
int run_command(const RunCli& cli);

struct CheckCli {
  std::vector<std::string> scenarios;
  bool quiet = false;  // the verdicts only, not the resolved scenarios
};

void add_check_command(CLI::App& app, CheckCli& cli, CLI::App*& cmd);
int check_command(const CheckCli& cli);

}  // namespace rdv::sil::run
