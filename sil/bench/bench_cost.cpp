// sil/bench/bench_cost.cpp — benchmark (not a test): RendezvousCost::evaluate per second and
// median ns per evaluation at S = 64 and S = 128 with 20 obstacles, currents and the coast of the
// default map, on random x in [0,1]^15 and on near-feasible x (the final population of a
// finished DE plan). Figures in docs/performance-planner.md.
//   bench_cost [--instances 10] [--random 200] [--passes 15] [--samples 64|128] [--kind random|near]
//              [--dump FILE] [--reference] [--no-reference] [--no-witness]
// --dump writes every (total, violation, feasible, tf, min clearances) of the evaluated x at
// both S to FILE, one line each; with --reference the dump comes from the frozen scalar
// reference (sil/bench/cost_reference.hpp) instead, so `cmp` of the two dumps proves that the
// fast cost gives the same bits. Every timing line also times the reference on the same x in the
// same pass and prints the ratio fast / reference (median of the per-pass ratios);
// --no-reference times the fast cost alone (for callgrind).
// Instruction count: run one configuration under callgrind with collection off at start; the
// timed loops switch it on (CALLGRIND_TOGGLE_COLLECT, a no-op outside valgrind), so Ir / the
// printed number of collected evaluations is the instruction count per evaluation:
//   valgrind --tool=callgrind --collect-atstart=no build/host/sil/bench_cost --no-reference --instances 3 --passes 1 --samples 64 --kind near
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#else
#define CALLGRIND_TOGGLE_COLLECT  // valgrind not installed: no instruction-count markers
#endif

#include "firmware/plan/planner.hpp"
#include "sil/bench/cost_reference.hpp"
#include "sil/bench/instances.hpp"

using namespace rdv;
namespace bench = rdv::sil::bench;

namespace {

world::CurrentField g_current;  // 171 KB: static (the plan that makes the near-feasible set)
plan::Planner g_planner;
plan::BSplineBasis g_basis;
plan::RendezvousCost g_cost;
bench::ReferenceCost g_ref;  // the frozen scalar cost (same-run ratios, --reference dumps)
volatile float g_sink = 0.0f;

struct XSet {
  std::vector<float> x;  // rows of 15
  std::size_t rows() const { return x.size() / 15; }
};

// Final population of a DE plan on this instance (S = 64): near-feasible candidates.
XSet finished_population(const bench::InstanceSet& set, const bench::Instance& inst) {
  plan::PlannerConfig cfg;
  cfg.optimizer.algorithm = plan::Algorithm::De;
  cfg.optimizer.seed = inst.seed;
  cfg.evaluations_per_slice = 10000;
  bench::require_ok(g_planner.configure(cfg), "planner configure");
  bench::require_ok(g_planner.begin(inst.problem, set.view(inst, &g_current), false), "planner begin");
  while (g_planner.planning()) g_planner.slice();
  XSet out;
  const plan::Optimizer& opt = g_planner.optimizer();
  for (std::uint16_t i = 0; i < opt.settings().population; ++i)
    out.x.insert(out.x.end(), opt.member(i), opt.member(i) + 15);
  return out;
}

struct BenchOptions {
  int n_inst = 10, n_random = 200, passes = 15;
  int only_samples = 0, only_kind = -1;  // 0 / -1: every S, both kinds (0 random, 1 near-feasible)
  std::string dump_path;
  bool require_witness = true;
  bool dump_reference = false;  // --reference: dump the reference cost's evaluations
  bool time_reference = true;   // --no-reference: time the fast cost alone
};

BenchOptions parse_options(int argc, char** argv) {
  BenchOptions o;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--instances") && i + 1 < argc)
      o.n_inst = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--random") && i + 1 < argc)
      o.n_random = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--passes") && i + 1 < argc)
      o.passes = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--samples") && i + 1 < argc)
      o.only_samples = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--kind") && i + 1 < argc)
      o.only_kind = std::strcmp(argv[++i], "random") ? 1 : 0;
    else if (!std::strcmp(argv[i], "--dump") && i + 1 < argc)
      o.dump_path = argv[++i];
  }
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--no-witness")) o.require_witness = false;
    if (!std::strcmp(argv[i], "--reference")) o.dump_reference = true;
    if (!std::strcmp(argv[i], "--no-reference")) o.time_reference = false;
  }
  return o;
}

// Per instance: random x, the near-feasible population and the current field it was planned in.
struct Inputs {
  std::vector<XSet> random_x, near_x;
  std::vector<std::unique_ptr<world::CurrentField>> fields;  // one per instance, kept (host heap)
};

bool make_inputs(const bench::InstanceSet& set, const BenchOptions& o, Inputs& in) {
  in.random_x.resize(static_cast<std::size_t>(o.n_inst));
  in.near_x.resize(static_cast<std::size_t>(o.n_inst));
  for (int i = 0; i < o.n_inst; ++i) {
    const bench::Instance& inst = set.instances()[static_cast<std::size_t>(i)];
    Pcg32 rng = derive_rng(inst.seed, 77u);
    for (int r = 0; r < o.n_random * 15; ++r) in.random_x[static_cast<std::size_t>(i)].x.push_back(rng.uniform01f());
    if (!set.load_current(inst, 0.0, g_current)) return false;
    in.near_x[static_cast<std::size_t>(i)] = finished_population(set, inst);
    in.fields.push_back(std::make_unique<world::CurrentField>(g_current));
  }
  return true;
}

bool configure(const bench::InstanceSet& set, const Inputs& in, int i, const plan::WorldView* view = nullptr) {
  const bench::Instance& inst = set.instances()[static_cast<std::size_t>(i)];
  const plan::WorldView w = view != nullptr ? *view : set.view(inst, in.fields[static_cast<std::size_t>(i)].get());
  return g_cost.configure(g_basis, inst.problem, plan::VehicleLimits{}, plan::CostWeights{}, w) == Status::Ok &&
         g_ref.configure(g_basis, inst.problem, plan::VehicleLimits{}, plan::CostWeights{}, w) == Status::Ok;
}

// --dump: every (total, violation, breakdown) of the evaluated x at both S, one line each.
template <class Cost>
int write_dump(const bench::InstanceSet& set, const Inputs& in, const BenchOptions& o, Cost& cost) {
  FILE* f = std::fopen(o.dump_path.c_str(), "w");
  if (f == nullptr) return 1;
  for (std::uint16_t samples : {std::uint16_t{64}, std::uint16_t{128}}) {
    if (g_basis.init(7, 3, samples) != Status::Ok) return 1;
    for (int i = 0; i < o.n_inst; ++i) {
      if (!configure(set, in, i)) return 1;
      for (const XSet* xs : {&in.random_x[static_cast<std::size_t>(i)], &in.near_x[static_cast<std::size_t>(i)]}) {
        for (std::size_t r = 0; r < xs->rows(); ++r) {
          float viol = 0.0f;
          const float total = cost.evaluate(&xs->x[r * 15], 15, viol);
          const plan::CostBreakdown b = cost.evaluate_detailed(&xs->x[r * 15]);
          std::fprintf(f, "%u %d %zu %a %a | %a %a %d %a %a %a %a %a %a %a %a %u %a\n", samples, i, r, total, viol,
                       b.total, b.violation, b.feasible ? 1 : 0, b.tf_s, b.length_m, b.collision, b.surge, b.sway,
                       b.pitch, b.yaw_rate, b.min_coast_clearance_m, b.unflyable_segments, b.min_obstacle_clearance_m);
        }
      }
    }
  }
  std::fclose(f);
  std::printf("bench_cost: wrote %s (%s cost)\n", o.dump_path.c_str(), o.dump_reference ? "reference" : "fast");
  return 0;
}

// CPU and wall ns per evaluation at S = samples over every instance, per pass; prints the line.
bool time_evaluations(const bench::InstanceSet& set, const Inputs& in, const BenchOptions& o, std::uint16_t samples,
                      int kind) {
  const std::vector<XSet>& xs = kind == 0 ? in.random_x : in.near_x;
  std::vector<double> ns, cpu;     // per pass: ns per evaluation over all instances (wall, CPU)
  std::vector<double> ref, ratio;  // per pass: the reference's CPU ns/eval, fast / reference
  long calls = 0, feasible = 0;
  for (int pass = 0; pass < o.passes; ++pass) {
    double pass_ns = 0.0, pass_cpu = 0.0, pass_ref = 0.0;
    long pass_calls = 0;
    for (int i = 0; i < o.n_inst; ++i) {
      if (!configure(set, in, i)) return false;
      const XSet& x = xs[static_cast<std::size_t>(i)];
      const std::size_t rows = x.rows();
      float acc = 0.0f;
      long feas = 0;
      CALLGRIND_TOGGLE_COLLECT;
      const bench::Stopwatch sw;
      for (std::size_t r = 0; r < rows; ++r) {
        float viol = 0.0f;
        acc += g_cost.evaluate(&x.x[r * 15], 15, viol);
        feas += viol == 0.0f;
      }
      const double w = sw.wall_ns(), c = sw.cpu_ns();
      CALLGRIND_TOGGLE_COLLECT;
      if (o.time_reference) {  // the same x through the reference, right after (same load)
        const bench::Stopwatch swr;
        for (std::size_t r = 0; r < rows; ++r) {
          float viol = 0.0f;
          acc += g_ref.evaluate(&x.x[r * 15], 15, viol);
        }
        pass_ref += swr.cpu_ns();
      }
      g_sink = acc;
      pass_ns += w;
      pass_cpu += c;
      pass_calls += static_cast<long>(rows);
      if (pass == 0) feasible += feas;
    }
    ns.push_back(pass_ns / static_cast<double>(pass_calls));
    cpu.push_back(pass_cpu / static_cast<double>(pass_calls));
    if (o.time_reference) {
      ref.push_back(pass_ref / static_cast<double>(pass_calls));
      ratio.push_back(pass_cpu / pass_ref);
    }
    calls += pass_calls;
  }
  const double med = bench::median(cpu);
  std::printf(
      "S=%3u %-13s: CPU median %7.1f ns/eval (q25 %.1f, q75 %.1f, min %.1f) = %.0f evals/s; wall median %.1f "
      "(min %.1f)  [%ld evals/pass, %.0f %% zero-violation]\n",
      samples, kind == 0 ? "random x" : "near-feasible", med, bench::quantile(cpu, 0.25), bench::quantile(cpu, 0.75),
      bench::quantile(cpu, 0.0), 1e9 / med, bench::median(ns), bench::quantile(ns, 0.0), calls / o.passes,
      100.0 * static_cast<double>(feasible) / static_cast<double>(calls / o.passes));
  if (o.time_reference)
    std::printf(
        "      reference (scalar, frozen): CPU median %7.1f ns/eval; same-run ratio fast / reference: median %.3f "
        "(q25 %.3f, q75 %.3f) = %.2fx faster\n",
        bench::median(ref), bench::median(ratio), bench::quantile(ratio, 0.25), bench::quantile(ratio, 0.75),
        1.0 / bench::median(ratio));
  return true;
}

// Where the time goes (S = 64): the same x with parts of the world removed, interleaved in every
// pass so that the machine's load hits all variants alike.
bool time_breakdown(const bench::InstanceSet& set, const Inputs& in, const BenchOptions& o, int kind) {
  const char* names[] = {"full world", "no current", "no obstacles", "no coast", "nothing (still open water)"};
  const std::vector<XSet>& xs = kind == 0 ? in.random_x : in.near_x;
  std::vector<double> ns[5];
  for (int pass = 0; pass < o.passes; ++pass) {
    for (int v = 0; v < 5; ++v) {
      double pass_ns = 0.0;
      long pass_calls = 0;
      for (int i = 0; i < o.n_inst; ++i) {
        plan::WorldView w =
            set.view(set.instances()[static_cast<std::size_t>(i)], in.fields[static_cast<std::size_t>(i)].get());
        if (v == 1 || v == 4) w.current = nullptr;
        if (v == 2 || v == 4) w.obstacles = nullptr, w.obstacle_count = 0;
        if (v == 3 || v == 4) w.coast = nullptr;
        if (!configure(set, in, i, &w)) return false;
        const XSet& x = xs[static_cast<std::size_t>(i)];
        float acc = 0.0f;
        const bench::Stopwatch sw;
        for (std::size_t r = 0; r < x.rows(); ++r) {
          float viol = 0.0f;
          acc += g_cost.evaluate(&x.x[r * 15], 15, viol);
        }
        pass_ns += sw.cpu_ns();
        pass_calls += static_cast<long>(x.rows());
        g_sink = acc;
      }
      ns[v].push_back(pass_ns / static_cast<double>(pass_calls));
    }
  }
  std::printf("breakdown S=64 %s (CPU median ns/eval over %d passes):\n", kind == 0 ? "random x" : "near-feasible",
              o.passes);
  for (int v = 0; v < 5; ++v) std::printf("  %-28s %8.1f\n", names[v], bench::median(ns[v]));
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  const BenchOptions o = parse_options(argc, argv);
  bench::InstanceSpec spec;
  spec.count = o.n_inst;
  spec.require_witness = o.require_witness;
  bench::InstanceSet set;
  std::string err;
  if (!set.init(spec, err)) {
    std::fprintf(stderr, "bench_cost: %s\n", err.c_str());
    return 1;
  }
  Inputs in;
  if (!make_inputs(set, o, in)) return 1;
  if (!o.dump_path.empty()) return o.dump_reference ? write_dump(set, in, o, g_ref) : write_dump(set, in, o, g_cost);

  std::printf("bench_cost: %d instances (20 obstacles each, currents, default map), %d passes\n", o.n_inst, o.passes);
  for (std::uint16_t samples : {std::uint16_t{64}, std::uint16_t{128}}) {
    if (o.only_samples != 0 && o.only_samples != samples) continue;
    if (g_basis.init(7, 3, samples) != Status::Ok) return 1;
    for (int kind = 0; kind < 2; ++kind)
      if ((o.only_kind < 0 || o.only_kind == kind) && !time_evaluations(set, in, o, samples, kind)) return 1;
  }
  if (o.only_samples == 0 || o.only_samples == 64) {
    if (g_basis.init(7, 3, 64) != Status::Ok) return 1;
    for (int kind = 0; kind < 2; ++kind)
      if ((o.only_kind < 0 || o.only_kind == kind) && !time_breakdown(set, in, o, kind)) return 1;
  }
  return 0;
}
