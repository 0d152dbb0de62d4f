// sil/bench/bench_pagmo.cpp — benchmark (not a test): our four optimizers against pagmo2's de,
// sade, pso and cmaes on the identical cost (RendezvousCost::evaluate wrapped as a
// pagmo::problem, bounds [0,1]^15, fitness = J) and the identical budget of 10,000 evaluations,
// one run per instance (seed = the instance's) on the 30 instances. Prints the wall-time ratio
// ours/pagmo measured in the same run, the distribution of final costs and the feasibility.
// pagmo is a benchmark-only dependency: never linked into firmware/.
// Figures in docs/performance-planner.md.
//   bench_pagmo [--instances 30] [--repeats 3] [--no-witness]
//
// Equal budgets: pagmo::population{prob, 100, seed} evaluates its 100 members when it is built,
// and de/sade/pso/cmaes(gen) then evaluate 100 new points per generation, so gen = 99 gives
// 100 + 99 x 100 = 10,000 evaluations: the same as ours (population 100 x 100 iterations, the
// initial population included). The count is checked against problem::get_fevals() of every run.
// de and sade (and cmaes) stop early on ftol/xtol (1e-6 by default): both are set to 0 so that
// every run spends the whole budget. cmaes runs with force_bounds = true (the cost is defined on
// [0,1]^15 only).
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/de.hpp>
#include <pagmo/algorithms/pso.hpp>
#include <pagmo/algorithms/sade.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/types.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "firmware/plan/optimizer.hpp"
#include "firmware/plan/planner.hpp"
#include "sil/bench/instances.hpp"

using namespace rdv;
namespace bench = rdv::sil::bench;

namespace {

world::CurrentField g_current;
plan::BSplineBasis g_basis;
plan::RendezvousCost g_cost;
plan::Optimizer g_opt;

// A cheap stand-in for the optimizer-overhead comparison: a shifted sphere in [0,1]^15 with a
// flat floor (each term at least 1e-6), so that converging populations stay ~1e-3 apart instead
// of collapsing into subnormal differences, whose slow float arithmetic would time the CPU's
// subnormal handling rather than the optimizer.
struct SphereCost final : plan::CostFunction {
  float evaluate(const float* x, std::uint16_t dims, float& violation) override {
    float s = 0.0f;
    for (std::uint16_t i = 0; i < dims; ++i) s += std::fmax((x[i] - 0.3f) * (x[i] - 0.3f), 1e-6f);
    violation = 0.0f;
    return s;
  }
};
SphereCost g_sphere;

// The user-defined problem: the very cost object ours uses, through a pointer (pagmo copies its
// UDP; every copy evaluates the same RendezvousCost).
struct PagmoProblem {
  plan::CostFunction* cost = nullptr;
  std::uint16_t dims = 15;
  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    float xf[cap::kMaxDims];
    for (std::uint16_t i = 0; i < dims; ++i) xf[i] = static_cast<float>(x[i]);
    float violation = 0.0f;
    return {static_cast<double>(cost->evaluate(xf, dims, violation))};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(dims, 0.0), pagmo::vector_double(dims, 1.0)};
  }
};

struct RunResult {
  double ms = 0.0;  // thread CPU time (the steadier figure on the shared host)
  double wall_ms = 0.0;
  std::vector<float> best;  // 15 values in [0,1]
  unsigned long long evaluations = 0;
};

RunResult run_ours(plan::Algorithm a, plan::CostFunction& cost, std::uint64_t seed) {
  plan::OptimizerSettings s;
  s.algorithm = a;
  s.population = 100;
  s.iterations = 100;
  s.dims = 15;
  s.seed = seed;
  const bench::Stopwatch sw;
  bench::require_ok(g_opt.start(s, cost), "optimizer start");
  while (!g_opt.finished()) g_opt.step(10000);
  RunResult r;
  r.ms = sw.cpu_ns() * 1e-6;
  r.wall_ms = sw.wall_ns() * 1e-6;
  r.best.assign(g_opt.best(), g_opt.best() + 15);
  r.evaluations = g_opt.evaluations();
  return r;
}

pagmo::algorithm make_pagmo(int which, unsigned seed) {
  switch (which) {
    case 0: return pagmo::algorithm{pagmo::de(99u, 0.8, 0.9, 2u, 0.0, 0.0, seed)};
    case 1: return pagmo::algorithm{pagmo::sade(99u, 2u, 1u, 0.0, 0.0, false, seed)};
    case 2: return pagmo::algorithm{pagmo::pso(99u, 0.7298, 2.05, 2.05, 0.5, 5u, 2u, 4u, false, seed)};
    default: return pagmo::algorithm{pagmo::cmaes(99u, -1, -1, -1, -1, 0.5, 0.0, 0.0, false, true, seed)};
  }
}
const char* pagmo_name(int which) {
  static const char* names[] = {"pagmo de", "pagmo sade", "pagmo pso", "pagmo cmaes"};
  return names[which];
}

RunResult run_pagmo(int which, plan::CostFunction& cost, std::uint64_t seed) {
  const unsigned s = static_cast<unsigned>(seed & 0xffffffffu);
  const bench::Stopwatch sw;
  pagmo::problem prob{PagmoProblem{&cost, 15}};
  pagmo::population pop{prob, 100u, s};
  pagmo::algorithm algo = make_pagmo(which, s ^ 0x5bd1e995u);
  pop = algo.evolve(pop);
  RunResult r;
  r.ms = sw.cpu_ns() * 1e-6;
  r.wall_ms = sw.wall_ns() * 1e-6;
  const pagmo::vector_double x = pop.champion_x();
  for (double v : x) r.best.push_back(static_cast<float>(v));
  r.evaluations = pop.get_problem().get_fevals();
  return r;
}

struct Column {
  std::string name;
  std::vector<double> ms, wall_ms, cost;
  int feasible = 0, runs = 0;
  unsigned long long min_evals = ~0ull, max_evals = 0;
};

void print_dist(const char* what, const std::vector<double>& v) {
  std::printf("%-28s median %10.4g  q25 %10.4g  q75 %10.4g  min %10.4g  max %10.4g\n", what, bench::median(v),
              bench::quantile(v, 0.25), bench::quantile(v, 0.75), bench::quantile(v, 0.0), bench::quantile(v, 1.0));
}

}  // namespace

int main(int argc, char** argv) {
  int n_inst = 30, repeats = 3;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--instances"))
      n_inst = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--repeats"))
      repeats = std::atoi(argv[i + 1]);
  }
  bench::InstanceSpec spec;
  spec.count = n_inst;
  for (int i = 1; i < argc; ++i)
    if (!std::strcmp(argv[i], "--no-witness")) spec.require_witness = false;
  bench::InstanceSet set;
  std::string err;
  if (!set.init(spec, err)) {
    std::fprintf(stderr, "bench_pagmo: %s\n", err.c_str());
    return 1;
  }
  if (g_basis.init(7, 3, 64) != Status::Ok) return 1;
  const plan::Algorithm ours[] = {plan::Algorithm::Pso, plan::Algorithm::Bbo, plan::Algorithm::De, plan::Algorithm::Fa};
  // Columns 0-3 ours, 4-7 pagmo.
  std::vector<Column> col(8);
  for (int a = 0; a < 4; ++a) col[static_cast<std::size_t>(a)].name = std::string("ours ") + plan::to_string(ours[a]);
  for (int p = 0; p < 4; ++p) col[static_cast<std::size_t>(4 + p)].name = pagmo_name(p);
  std::vector<double> ratio_de, ratio_pso, wall_ratio_de, wall_ratio_pso, sphere_ratio_de, sphere_ratio_pso;

  std::printf("bench_pagmo: %d instances, 10,000 evaluations per run, S = 64, %d timing repeats (median)\n", n_inst,
              repeats);
  for (int i = 0; i < n_inst; ++i) {
    const bench::Instance& inst = set.instances()[static_cast<std::size_t>(i)];
    if (!set.load_current(inst, 0.0, g_current)) return 1;
    if (g_cost.configure(g_basis, inst.problem, plan::VehicleLimits{}, plan::CostWeights{},
                         set.view(inst, &g_current)) != Status::Ok)
      return 1;
    double med_ms[8] = {}, med_wall[8] = {};
    for (int c = 0; c < 8; ++c) {
      std::vector<double> ms, wall;
      RunResult r;
      for (int rep = 0; rep < repeats; ++rep) {
        r = c < 4 ? run_ours(ours[c], g_cost, inst.seed) : run_pagmo(c - 4, g_cost, inst.seed);
        ms.push_back(r.ms);
        wall.push_back(r.wall_ms);
      }
      Column& k = col[static_cast<std::size_t>(c)];
      med_ms[c] = bench::median(ms);
      k.ms.push_back(med_ms[c]);
      med_wall[c] = bench::median(wall);
      k.wall_ms.push_back(med_wall[c]);
      const plan::CostBreakdown b = g_cost.evaluate_detailed(r.best.data());
      k.cost.push_back(b.total);
      k.feasible += b.feasible ? 1 : 0;
      ++k.runs;
      k.min_evals = std::min(k.min_evals, r.evaluations);
      k.max_evals = std::max(k.max_evals, r.evaluations);
    }
    ratio_de.push_back(med_ms[2] / med_ms[4]);
    ratio_pso.push_back(med_ms[0] / med_ms[6]);
    wall_ratio_de.push_back(med_wall[2] / med_wall[4]);
    wall_ratio_pso.push_back(med_wall[0] / med_wall[6]);
    std::fprintf(stderr, "instance %d done\n", i);
  }
  // Optimizer overhead alone: the same runs on the floored 15-D sphere (a ~10 ns cost).
  std::vector<double> sph_ours_de, sph_pagmo_de, sph_ours_pso, sph_pagmo_pso;
  for (int i = 0; i < n_inst; ++i) {
    const std::uint64_t seed = set.instances()[static_cast<std::size_t>(i)].seed;
    double m[4];
    const std::function<RunResult()> runs[4] = {
        [&] { return run_ours(plan::Algorithm::De, g_sphere, seed); }, [&] { return run_pagmo(0, g_sphere, seed); },
        [&] { return run_ours(plan::Algorithm::Pso, g_sphere, seed); }, [&] { return run_pagmo(2, g_sphere, seed); }};
    for (int c = 0; c < 4; ++c) {
      std::vector<double> ms;
      for (int rep = 0; rep < repeats; ++rep) ms.push_back(runs[c]().ms);
      m[c] = bench::median(ms);
    }
    sph_ours_de.push_back(m[0]);
    sph_pagmo_de.push_back(m[1]);
    sph_ours_pso.push_back(m[2]);
    sph_pagmo_pso.push_back(m[3]);
    sphere_ratio_de.push_back(m[0] / m[1]);
    sphere_ratio_pso.push_back(m[2] / m[3]);
  }

  std::printf("\n%-12s %9s %9s %9s | %10s %10s %10s | %9s | %s\n", "algorithm", "cpu ms", "cpu q75", "wall ms",
              "cost q25", "cost med", "cost q75", "feasible", "evaluations/run");
  for (const Column& k : col) {
    std::printf("%-12s %9.2f %9.2f %9.2f | %10.4g %10.4g %10.4g | %3d/%-3d %3.0f%% | %llu..%llu\n", k.name.c_str(),
                bench::median(k.ms), bench::quantile(k.ms, 0.75), bench::median(k.wall_ms),
                bench::quantile(k.cost, 0.25), bench::median(k.cost), bench::quantile(k.cost, 0.75), k.feasible, k.runs,
                100.0 * k.feasible / k.runs, k.min_evals, k.max_evals);
  }
  std::printf("\ntime ratio ours/pagmo (thread CPU time), same run, per instance (median of %d repeats each):\n",
              repeats);
  print_dist("  DE  (ours de / pagmo de)", ratio_de);
  print_dist("  PSO (ours pso / pagmo pso)", ratio_pso);
  std::printf("the same ratios in wall time:\n");
  print_dist("  DE  (ours de / pagmo de)", wall_ratio_de);
  print_dist("  PSO (ours pso / pagmo pso)", wall_ratio_pso);
  std::printf("optimizer overhead alone (floored 15-D sphere, 10,000 evaluations): CPU ms per run and ratio\n");
  print_dist("  ours de ms", sph_ours_de);
  print_dist("  pagmo de ms", sph_pagmo_de);
  print_dist("  ours pso ms", sph_ours_pso);
  print_dist("  pagmo pso ms", sph_pagmo_pso);
  print_dist("  DE  ratio ours/pagmo", sphere_ratio_de);
  print_dist("  PSO ratio ours/pagmo", sphere_ratio_pso);
  return 0;
}
