// sil/bench/bench_plan.cpp — benchmark (not a test): one full plan (population 100 x 100
// iterations = 10,000 evaluations, S = 64) per algorithm on the 30 seeded instances: wall time,
// share of runs with a feasible plan, evaluations to the first feasible plan, final cost; then
// cold versus warm re-plans after 200 s of flight along the plan with the current field moved on
// by the same time (Eq. 22) and re-sampled. Figures in docs/performance-planner.md.
//   bench_plan [--instances 30] [--repeats 3] [--flight-s 200] [--current-dt-s 200] [--algo de]
//              [--verbose] [--no-witness]   (--no-witness: keep every connected start/goal pair)
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "firmware/plan/planner.hpp"
#include "sil/bench/instances.hpp"

using namespace rdv;
namespace bench = rdv::sil::bench;

namespace {

world::CurrentField g_current;  // 171 KB each: static
world::CurrentField g_current_later;
plan::Planner g_planner;
plan::TrajectoryHistory g_history;

// Runs the episode to its end; returns the wall time in ms, the thread CPU time in `cpu_ms`.
double run_episode(plan::Planner& pl, double* cpu_ms = nullptr) {
  const bench::Stopwatch sw;
  while (pl.planning()) pl.slice();
  if (cpu_ms != nullptr) *cpu_ms = sw.cpu_ns() * 1e-6;
  return sw.wall_ns() * 1e-6;
}

struct Stats {
  std::vector<double> ms, cpu_ms, first_feasible, final_cost, warm_first, cold_first, ratio;
  int runs = 0, feasible = 0;
  int replans = 0, warm_feasible = 0, cold_feasible = 0;
};

void print_dist(const char* what, const std::vector<double>& v, const char* fmt_unit) {
  if (v.empty()) {
    std::printf("  %-34s: (none)\n", what);
    return;
  }
  std::printf("  %-34s: median %10.4g  q25 %10.4g  q75 %10.4g  min %10.4g  max %10.4g %s (n=%zu)\n", what,
              bench::median(v), bench::quantile(v, 0.25), bench::quantile(v, 0.75), bench::quantile(v, 0.0),
              bench::quantile(v, 1.0), fmt_unit, v.size());
}

}  // namespace

int main(int argc, char** argv) {
  int n_inst = 30, repeats = 3;
  double flight_s = 200.0, current_dt_s = 200.0;
  std::string only;
  bool verbose = false;
  for (int i = 1; i < argc; ++i)
    if (!std::strcmp(argv[i], "--verbose")) verbose = true;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--instances"))
      n_inst = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--repeats"))
      repeats = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--flight-s"))
      flight_s = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--current-dt-s"))
      current_dt_s = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--algo"))
      only = argv[i + 1];
  }
  bench::InstanceSpec spec;
  spec.count = n_inst;
  for (int i = 1; i < argc; ++i)
    if (!std::strcmp(argv[i], "--no-witness")) spec.require_witness = false;
  bench::InstanceSet set;
  std::string err;
  if (!set.init(spec, err)) {
    std::fprintf(stderr, "bench_plan: %s\n", err.c_str());
    return 1;
  }
  std::printf(
      "bench_plan: %d instances, population 100 x 100 iterations, S = 64, %d timing repeats; "
      "re-plan after %.0f s of flight, current field %.0f s later\n",
      n_inst, repeats, flight_s, current_dt_s);
  {
    std::vector<double> straight, water, tr;
    for (const auto& in : set.instances()) {
      straight.push_back(in.straight_m);
      water.push_back(in.water_path_m / in.straight_m);
      tr.push_back(in.problem.time_to_go_s);
    }
    std::printf("instances:\n");
    print_dist("start-rendezvous distance", straight, "m");
    print_dist("grid water path / straight", water, "");
    print_dist("Tr", tr, "s");
  }

  const plan::Algorithm algos[] = {plan::Algorithm::Pso, plan::Algorithm::Bbo, plan::Algorithm::De,
                                   plan::Algorithm::Fa};
  std::vector<double> rms_change;
  for (const plan::Algorithm algo : algos) {
    if (!only.empty() && only != plan::to_string(algo)) continue;
    Stats st;
    for (int i = 0; i < n_inst; ++i) {
      const bench::Instance& inst = set.instances()[static_cast<std::size_t>(i)];
      if (!set.load_current(inst, 0.0, g_current)) return 1;
      const plan::WorldView world = set.view(inst, &g_current);
      plan::PlannerConfig cfg;
      cfg.optimizer.algorithm = algo;
      cfg.optimizer.seed = inst.seed;
      cfg.evaluations_per_slice = 250;  // the scheduler slice; the episode runs slice after slice
      std::vector<double> ms, cpu;
      for (int r = 0; r < repeats; ++r) {
        if (g_planner.configure(cfg) != Status::Ok) return 1;
        if (g_planner.begin(inst.problem, world, false) != Status::Ok) return 1;
        double c = 0.0;
        ms.push_back(run_episode(g_planner, &c));
        cpu.push_back(c);
      }
      st.ms.push_back(bench::median(ms));
      st.cpu_ms.push_back(bench::median(cpu));
      ++st.runs;
      const plan::Plan& cand = g_planner.last_candidate();
      st.final_cost.push_back(cand.breakdown.total);
      if (verbose) {
        const plan::CostBreakdown& b = cand.breakdown;
        std::printf(
            "  [%s #%d] %s cost %.4g viol %.3g: coll %.3g surge %.3g sway %.3g pitch %.3g yaw %.3g window %.3g "
            "tf %.0f Tr %.0f, min coast %.1f obst %.1f, first feasible %u\n",
            plan::to_string(algo), i, b.feasible ? "FEAS" : "infs", b.total, b.violation, b.collision, b.surge, b.sway,
            b.pitch, b.yaw_rate, b.time_window, b.tf_s, inst.problem.time_to_go_s, b.min_coast_clearance_m,
            b.min_obstacle_clearance_m, cand.first_feasible_evaluation);
      }
      if (g_planner.outcome() != plan::PlanOutcome::Feasible) continue;
      ++st.feasible;
      st.first_feasible.push_back(cand.first_feasible_evaluation);

      // Re-plan: move along the plan by flight_s, move the current on by current_dt_s.
      if (!g_planner.sample_current(world, g_history).ok()) continue;
      std::uint16_t k = 0;
      while (k + 1 < g_history.samples && g_history.t_s[k] < static_cast<float>(flight_s)) ++k;
      plan::PlanProblem next = inst.problem;
      next.start_m = g_history.position_m[k];
      next.t0_s = inst.problem.t0_s + g_history.t_s[k];
      next.time_to_go_s = inst.problem.time_to_go_s - g_history.t_s[k];
      if (!set.load_current(inst, current_dt_s, g_current_later)) return 1;
      if (algo == plan::Algorithm::Pso) {  // size of the perturbation, once per instance
        double s2 = 0.0;
        int n = 0;
        for (std::uint16_t a = 0; a < g_current.nx(); ++a)
          for (std::uint16_t b = 0; b < g_current.ny(); ++b)
            for (std::uint16_t c = 0; c < 3; ++c) {
              s2 += static_cast<double>((g_current.node(a, b, c) - g_current_later.node(a, b, c)).squaredNorm());
              ++n;
            }
        rms_change.push_back(std::sqrt(s2 / n));
      }
      const plan::WorldView later = set.view(inst, &g_current_later);
      ++st.replans;
      if (g_planner.begin(next, later, true) != Status::Ok) return 1;
      run_episode(g_planner);
      const std::uint32_t warm = g_planner.last_candidate().first_feasible_evaluation;
      if (g_planner.configure(cfg) != Status::Ok) return 1;  // forgets the path: a cold start
      if (g_planner.begin(next, later, false) != Status::Ok) return 1;
      run_episode(g_planner);
      const std::uint32_t cold = g_planner.last_candidate().first_feasible_evaluation;
      if (warm != UINT32_MAX) {
        ++st.warm_feasible;
        st.warm_first.push_back(warm);
      }
      if (cold != UINT32_MAX) {
        ++st.cold_feasible;
        st.cold_first.push_back(cold);
        // A warm start that never became feasible counts as the whole budget.
        st.ratio.push_back((warm != UINT32_MAX ? warm : 10000.0) / static_cast<double>(cold));
      }
    }
    std::printf("%s:\n", plan::to_string(algo));
    print_dist("CPU time of one full plan", st.cpu_ms, "ms");
    print_dist("wall time of one full plan", st.ms, "ms");
    std::printf("  %-34s: %d / %d = %.1f %%\n", "feasible plan", st.feasible, st.runs, 100.0 * st.feasible / st.runs);
    print_dist("evaluations to first feasible", st.first_feasible, "");
    print_dist("final cost", st.final_cost, "");
    std::printf("  %-34s: %d re-plans, warm feasible %d, cold feasible %d\n", "re-plans", st.replans, st.warm_feasible,
                st.cold_feasible);
    print_dist("warm: evaluations to first feasible", st.warm_first, "");
    print_dist("cold: evaluations to first feasible", st.cold_first, "");
    print_dist("warm / cold (per instance)", st.ratio, "");
    std::fflush(stdout);
  }
  if (!rms_change.empty()) print_dist("current change, RMS over grid (0-200 m)", rms_change, "m/s");
  return 0;
}
