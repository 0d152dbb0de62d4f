// sil/bench/bench_plan.cpp — benchmark (not a test): one full plan (population 100 x 100
// iterations = 10,000 evaluations, S = 64) per algorithm on the 30 seeded instances: wall time,
// share of runs with a feasible plan, evaluations to the first feasible plan, final cost; then
// cold versus warm re-plans after 200 s of flight along the plan with the current field moved on
// by the same time (Eq. 22) and re-sampled. Figures in docs/performance-planner.md.
//   bench_plan [--instances 30] [--repeats 3] [--flight-s 200] [--current-dt-s 200] [--algo de]
//              [--max-points 9] [--route-fraction 0.5] [--route-sigma 0.02] [--route-margin 30]
//              [--crossing-weight 10]
//              [--verbose] [--no-witness] [--no-fit] [--timed-soft] [--no-route | --ablation]   (options with a value first)
//   --no-witness: keep every connected start/goal pair; --no-route: the paper's planner alone
//   (PlannerConfig::route = false); --no-fit: the route's seed without the fit (route_fit = false);
//   --crossing-weight: PlannerConfig::route_crossing_weight (0: no soft obstacle pass);
//   --timed-soft: PlannerConfig::route_timed_soft (the soft pass takes each obstacle when the
//   vehicle passes);
//   --ablation: each algorithm without, then with, the route
//   front-end in the same run, and a table of both (docs/planner.md "Using the route").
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
  std::vector<double> ms, cpu_ms, first_feasible, final_cost, warm_first, cold_first, ratio, control_points;
  int runs = 0, feasible = 0, impossible = 0;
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

struct Options {
  int n_inst = 30, repeats = 3;
  double flight_s = 200.0, current_dt_s = 200.0;
  std::string only;
  bool verbose = false;
  bool fit = true;          // PlannerConfig::route_fit
  bool timed_soft = false;  // PlannerConfig::route_timed_soft
  // The route front-end's settings (PlannerConfig; negative / 0: the firmware default).
  int max_points = 0;
  double route_fraction = -1.0, route_sigma = -1.0, route_margin_m = -1.0, crossing_weight = -1.0;
};

// One algorithm with the route front-end on or off: every instance's full plan (timed), then
// the warm and cold re-plans after flight_s of flight.
Stats run_algorithm(const bench::InstanceSet& set, const Options& o, plan::Algorithm algo, bool route,
                    std::vector<double>& rms_change) {
  Stats st;
  for (int i = 0; i < o.n_inst; ++i) {
    const bench::Instance& inst = set.instances()[static_cast<std::size_t>(i)];
    if (!set.load_current(inst, 0.0, g_current)) std::exit(1);
    const plan::WorldView world = set.view(inst, &g_current);
    plan::PlannerConfig cfg;
    cfg.optimizer.algorithm = algo;
    cfg.optimizer.seed = inst.seed;
    cfg.evaluations_per_slice = 250;  // the scheduler slice; the episode runs slice after slice
    cfg.route = route;
    cfg.route_fit = o.fit;
    if (o.max_points > 0) cfg.max_control_points = static_cast<std::uint8_t>(o.max_points);
    if (o.route_sigma >= 0.0) cfg.route_sigma = static_cast<float>(o.route_sigma);
    if (o.route_margin_m >= 0.0) cfg.route_extra_margin_m = static_cast<float>(o.route_margin_m);
    if (o.route_fraction >= 0.0) cfg.route_fraction = static_cast<float>(o.route_fraction);
    if (o.crossing_weight >= 0.0) cfg.route_crossing_weight = static_cast<float>(o.crossing_weight);
    if (o.timed_soft) cfg.route_timed_soft = true;
    std::vector<double> ms, cpu;
    for (int r = 0; r < o.repeats; ++r) {
      bench::require_ok(g_planner.configure(cfg), "Planner::configure");
      bench::require_ok(g_planner.begin(inst.problem, world, false), "Planner::begin");
      double c = 0.0;
      ms.push_back(run_episode(g_planner, &c));
      cpu.push_back(c);
    }
    st.ms.push_back(bench::median(ms));
    st.cpu_ms.push_back(bench::median(cpu));
    ++st.runs;
    const plan::Plan& cand = g_planner.last_candidate();
    st.final_cost.push_back(cand.breakdown.total);
    st.control_points.push_back(g_planner.episode_basis().control_points());
    if (g_planner.outcome() == plan::PlanOutcome::UnreachableInTime ||
        g_planner.outcome() == plan::PlanOutcome::PointUnreachable)
      ++st.impossible;
    if (o.verbose) {
      const plan::CostBreakdown& b = cand.breakdown;
      std::printf(
          "  [%s%s #%d] %s cost %.4g viol %.3g: coll %.3g surge %.3g sway %.3g pitch %.3g yaw %.3g window %.3g "
          "tf %.0f Tr %.0f, min coast %.1f obst %.1f, first feasible %u, n %u, fit %u, route %.0f s, gen0 %.3g/%.3g\n",
          plan::to_string(algo), route ? "" : " no-route", i, b.feasible ? "FEAS" : "infs", b.total, b.violation,
          b.collision, b.surge, b.sway, b.pitch, b.yaw_rate, b.time_window, b.tf_s, inst.problem.time_to_go_s,
          b.min_coast_clearance_m, b.min_obstacle_clearance_m, cand.first_feasible_evaluation,
          g_planner.episode_basis().control_points(), g_planner.fit_evaluations(), g_planner.route_time_s(),
          g_planner.optimizer().records() > 0 ? g_planner.optimizer().record(0).best_cost : -1.0f,
          g_planner.optimizer().records() > 0 ? g_planner.optimizer().record(0).best_violation : -1.0f);
    }
    if (g_planner.outcome() != plan::PlanOutcome::Feasible) continue;
    ++st.feasible;
    st.first_feasible.push_back(cand.first_feasible_evaluation);

    // Re-plan: move along the plan by flight_s, move the current on by current_dt_s.
    if (!g_planner.sample_current(world, g_history).ok()) continue;
    std::uint16_t k = 0;
    while (k + 1 < g_history.samples && g_history.t_s[k] < static_cast<float>(o.flight_s)) ++k;
    plan::PlanProblem next = inst.problem;
    next.start_m = g_history.position_m[k];
    next.t0_s = inst.problem.t0_s + g_history.t_s[k];
    next.time_to_go_s = inst.problem.time_to_go_s - g_history.t_s[k];
    if (!set.load_current(inst, o.current_dt_s, g_current_later)) std::exit(1);
    if (algo == plan::Algorithm::Pso && route) {  // size of the perturbation, once per instance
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
    bench::require_ok(g_planner.begin(next, later, true), "Planner::begin (warm)");
    run_episode(g_planner);
    const std::uint32_t warm = g_planner.last_candidate().first_feasible_evaluation;
    bench::require_ok(g_planner.configure(cfg), "Planner::configure");  // forgets the path: a cold start
    bench::require_ok(g_planner.begin(next, later, false), "Planner::begin (cold)");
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
  return st;
}

void print_stats(const char* name, const Stats& st) {
  std::printf("%s:\n", name);
  print_dist("CPU time of one full plan", st.cpu_ms, "ms");
  print_dist("wall time of one full plan", st.ms, "ms");
  std::printf("  %-34s: %d / %d = %.1f %%\n", "feasible plan", st.feasible, st.runs, 100.0 * st.feasible / st.runs);
  std::printf("  %-34s: %d\n", "route verdict (no plan run)", st.impossible);
  print_dist("control points", st.control_points, "");
  print_dist("evaluations to first feasible", st.first_feasible, "");
  print_dist("final cost", st.final_cost, "");
  std::printf("  %-34s: %d re-plans, warm feasible %d, cold feasible %d\n", "re-plans", st.replans, st.warm_feasible,
              st.cold_feasible);
  print_dist("warm: evaluations to first feasible", st.warm_first, "");
  print_dist("cold: evaluations to first feasible", st.cold_first, "");
  print_dist("warm / cold (per instance)", st.ratio, "");
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  bool with_route = true, without_route = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--verbose")) o.verbose = true;
    if (!std::strcmp(argv[i], "--no-fit")) o.fit = false;
    if (!std::strcmp(argv[i], "--timed-soft")) o.timed_soft = true;
    if (!std::strcmp(argv[i], "--no-route")) with_route = false, without_route = true;
    if (!std::strcmp(argv[i], "--ablation")) with_route = without_route = true;
  }
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--instances"))
      o.n_inst = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--repeats"))
      o.repeats = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--flight-s"))
      o.flight_s = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--current-dt-s"))
      o.current_dt_s = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--algo"))
      o.only = argv[i + 1];
    else if (!std::strcmp(argv[i], "--max-points"))
      o.max_points = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--route-fraction"))
      o.route_fraction = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--route-sigma"))
      o.route_sigma = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--route-margin"))
      o.route_margin_m = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--crossing-weight"))
      o.crossing_weight = std::atof(argv[i + 1]);
  }
  bench::InstanceSpec spec;
  spec.count = o.n_inst;
  for (int i = 1; i < argc; ++i)
    if (!std::strcmp(argv[i], "--no-witness")) spec.require_witness = false;
  bench::InstanceSet set;
  std::string err;
  if (!set.init(spec, err)) {
    std::fprintf(stderr, "bench_plan: %s\n", err.c_str());
    return 1;
  }
  std::printf(
      "bench_plan: %d instances%s, population 100 x 100 iterations, S = 64, %d timing repeats; "
      "re-plan after %.0f s of flight, current field %.0f s later; route front-end %s\n",
      o.n_inst, spec.require_witness ? "" : " (no witness filter)", o.repeats, o.flight_s, o.current_dt_s,
      with_route && without_route ? "off and on (ablation)" : (with_route ? "on" : "off"));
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
  std::string table;
  for (const plan::Algorithm algo : algos) {
    if (!o.only.empty() && o.only != plan::to_string(algo)) continue;
    char row[160];
    std::snprintf(row, sizeof row, "| %s |", plan::to_string(algo));
    table += row;
    for (int pass = 0; pass < 2; ++pass) {
      const bool route = pass == 1;
      if ((route && !with_route) || (!route && !without_route)) continue;
      const Stats st = run_algorithm(set, o, algo, route, rms_change);
      const std::string name = std::string(plan::to_string(algo)) + (route ? " (route front-end)" : " (no route)");
      print_stats(name.c_str(), st);
      std::snprintf(row, sizeof row, " %s %d / %d = %.1f %%, CPU median %.1f ms |", route ? "with" : "without",
                    st.feasible, st.runs, 100.0 * st.feasible / st.runs, bench::median(st.cpu_ms));
      table += row;
    }
    table += "\n";
  }
  std::printf("feasible plans (algorithm | front-end off and/or on):\n%s", table.c_str());
  if (!rms_change.empty()) print_dist("current change, RMS over grid (0-200 m)", rms_change, "m/s");
  return 0;
}
