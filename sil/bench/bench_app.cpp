// sil/bench/bench_app.cpp — benchmark (not a test): flies a scenario (default scenario 4, the
// default mission) through the whole SIL with the clock in its CPU-timed mode
// (sil/sim/sim_clock.hpp), so that the scheduler's own per-task counters measure the thread CPU
// time of every task run, and prints each task's runs, maximum and mean CPU time per run against
// its budget in VehicleApp::kTaskTable. The budgets are set from these figures (docs/app.md).
//   bench_app [--scenario scenarios/scenario4.json] [--runs 3] [--algo de]
// A run in this mode is a measurement, not a lockstep run: its mission may differ from the
// golden one by the microseconds the clock moved within frames.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "sil/run/runner.hpp"
#include "sil/run/scenario.hpp"

using namespace rdv::sil::run;

int main(int argc, char** argv) {
  std::string path = "scenarios/scenario4.json", algo;
  int runs = 3;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--scenario"))
      path = argv[i + 1];
    else if (!std::strcmp(argv[i], "--runs"))
      runs = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--algo"))
      algo = argv[i + 1];
  }
  LoadResult loaded = load_scenario(path);
  if (!loaded.scenario) {
    std::fprintf(stderr, "bench_app: %s\n", loaded.error.c_str());
    return 1;
  }
  Scenario s = *loaded.scenario;
  if (!algo.empty() && !set_algorithm(s, algo)) {
    std::fprintf(stderr, "bench_app: unknown algorithm %s\n", algo.c_str());
    return 1;
  }
  RunOptions opt;
  opt.quiet = true;
  opt.write_svg = false;
  opt.cpu_timed_clock = true;
  std::vector<RunSummary::TaskTiming> worst;  // per task: max over runs of max, of mean
  std::printf("bench_app: %s (%s), %d runs, CPU-timed clock\n", path.c_str(), s.algorithm.c_str(), runs);
  for (int r = 0; r < runs; ++r) {
    std::string error;
    const RunSummary sum = run_mission(s, opt, error);
    if (sum.outcome == "init_failed") {
      std::fprintf(stderr, "bench_app: %s\n", error.c_str());
      return 1;
    }
    std::printf("run %d: outcome %s, %.0f s simulated, %.2f s wall\n", r + 1, sum.outcome.c_str(), sum.sim_time_s,
                sum.wall_s);
    std::printf("  %-11s %9s %8s %10s %10s %9s %6s\n", "task", "budget_us", "runs", "max_us", "mean_us", "overruns",
                "skips");
    for (std::size_t i = 0; i < sum.tasks.size(); ++i) {
      const RunSummary::TaskTiming& t = sum.tasks[i];
      std::printf("  %-11s %9u %8u %10u %10u %9u %6u\n", t.name.c_str(), t.budget_us, t.runs, t.max_us, t.mean_us,
                  t.overruns, t.skips);
      if (worst.size() <= i) worst.push_back(t);
      worst[i].max_us = std::max(worst[i].max_us, t.max_us);
      worst[i].mean_us = std::max(worst[i].mean_us, t.mean_us);
    }
  }
  std::printf("over %d runs (largest max and largest mean per task, us of thread CPU):\n", runs);
  for (const RunSummary::TaskTiming& t : worst)
    std::printf("  %-11s max %8u  mean %8u  budget %8u  (max / budget %.3f)\n", t.name.c_str(), t.max_us, t.mean_us,
                t.budget_us, static_cast<double>(t.max_us) / t.budget_us);
  return 0;
}
