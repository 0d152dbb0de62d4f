// sil/run/run_main.hpp — `rdv-sim run`: one mission from a scenario file.
#pragma once
#include <cstdint>
#include <string>

#include <CLI/CLI.hpp>

namespace rdv::sil::run {

struct RunCli {
  std::string scenario;
  std::string algo;   // empty: the scenario's
  std::int64_t seed = -1;  // < 0: the scenario's
  std::string out = "out/run";
  bool quiet = false;
  bool report = false;  // also write DIR/report.html (sil/report)
};

void add_run_command(CLI::App& app, RunCli& cli, CLI::App*& cmd);
int run_command(const RunCli& cli);

}  // namespace rdv::sil::run
