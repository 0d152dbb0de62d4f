// The four optimizers (firmware/plan/optimizer.*) against analytic optima (sphere, Rosenbrock,
// Rastrigin, Ackley: minimum 0), against themselves sliced differently (resumability), and
// against golden hashes generated on the host (the same file runs on aarch64 under qemu: equal
// hashes there are the determinism proof).
// Tolerances: each is about 1.5-2x the worst final cost over seeds 1..30 measured with
//   build/h-opt/tests/plan_opt/measure_plan_opt 30
// (docs/planner-optimizers.md has the table and the random-search baseline they must beat).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>

#include "firmware/plan/optimizer.hpp"
#include "tests/plan_opt/test_functions.hpp"

#include <CppUTest/TestHarness.h>

using rdv::Status;
using rdv::plan::Algorithm;
using rdv::plan::IterationRecord;
using rdv::plan::Optimizer;
using rdv::plan::OptimizerSettings;
using rdv::test::Benchmark;
using rdv::test::BenchmarkCost;

namespace {

Optimizer g_a;  // ~30 KB each: static storage, never on the stack
Optimizer g_b;

constexpr Algorithm kAll[] = {Algorithm::Pso, Algorithm::Bbo, Algorithm::De, Algorithm::Fa};

std::uint32_t bits(float v) {
  std::uint32_t u;
  std::memcpy(&u, &v, sizeof u);
  return u;
}

OptimizerSettings settings(Algorithm a, std::uint16_t dims, std::uint64_t seed, std::uint16_t population = 100,
                           std::uint16_t iterations = 100) {
  OptimizerSettings s;
  s.algorithm = a;
  s.dims = dims;
  s.seed = seed;
  s.population = population;
  s.iterations = iterations;
  if (population < 100) {  // BBO's counts are for 100 habitats; keep the paper's 40 % / 40 %
    s.bbo.keep = static_cast<std::uint16_t>(population * 2 / 5);
    s.bbo.new_from_migration = static_cast<std::uint16_t>(population * 2 / 5);
  }
  return s;
}

// Paper budget (100 x 100 evaluations), every seed must reach the tolerance.
void check_reaches(Algorithm a, Benchmark f, std::uint16_t dims, int seeds, double tolerance) {
  for (int seed = 1; seed <= seeds; ++seed) {
    BenchmarkCost cost(f);
    const OptimizerSettings s = settings(a, dims, static_cast<std::uint64_t>(seed));
    CHECK(g_a.start(s, cost) == Status::Ok);
    UNSIGNED_LONGS_EQUAL(10000u, g_a.budget());
    UNSIGNED_LONGS_EQUAL(10000u, g_a.step(1000000u));
    UNSIGNED_LONGS_EQUAL(10000u, cost.calls);  // the budget is exact
    // The reported best is what the function says at the reported point.
    const double at_best = rdv::test::benchmark_value(f, g_a.best(), dims);
    DOUBLES_EQUAL(at_best, g_a.best_cost(), 1e-6 * (1.0 + at_best));
    for (std::uint16_t j = 0; j < dims; ++j) CHECK(g_a.best()[j] >= 0.0f && g_a.best()[j] <= 1.0f);
    if (!(g_a.best_cost() <= tolerance)) {
      char msg[200];
      std::snprintf(msg, sizeof msg, "%s on %s D=%d seed %d: final %.6g above tolerance %.6g", rdv::plan::to_string(a),
                    rdv::test::to_string(f), dims, seed, static_cast<double>(g_a.best_cost()), tolerance);
      FAIL(msg);
    }
  }
}

// A cost with a constraint: sphere on the cube, feasible only where x0 >= 0.9 and x1 >= 0.9
// (1 % of the cube, away from the unconstrained optimum at 0.5). The wrapper keeps its own
// record of what the optimizer should report.
class ConstrainedSphere final : public rdv::plan::CostFunction {
 public:
  float evaluate(const float* x, std::uint16_t dims, float& violation) override {
    ++calls;
    double f = 0.0;
    for (std::uint16_t j = 0; j < dims; ++j) f += (static_cast<double>(x[j]) - 0.5) * (x[j] - 0.5);
    const double v = std::fmax(0.0, 0.9 - x[0]) + std::fmax(0.0, 0.9 - x[1]);
    violation = static_cast<float>(v);
    const float c = static_cast<float>(f + 100.0 * v);
    if (violation == 0.0f && first_feasible == UINT32_MAX) first_feasible = calls;
    if (c < best_cost) {
      best_cost = c;
      best_violation = violation;
    }
    return c;
  }
  std::uint32_t calls = 0;
  std::uint32_t first_feasible = UINT32_MAX;
  float best_cost = std::numeric_limits<float>::infinity();
  float best_violation = 0.0f;
};

// Never feasible: violation 1 everywhere.
class NeverFeasible final : public rdv::plan::CostFunction {
 public:
  float evaluate(const float* x, std::uint16_t, float& violation) override {
    violation = 1.0f;
    return 10.0f + x[0];
  }
};

// Returns NaN (or a negative violation) on some calls: those must be rejected, never kept.
class SometimesBroken final : public rdv::plan::CostFunction {
 public:
  float evaluate(const float* x, std::uint16_t dims, float& violation) override {
    ++calls;
    violation = 0.0f;
    if (calls % 7 == 0) return std::numeric_limits<float>::quiet_NaN();
    if (calls % 11 == 0) {
      violation = -1.0f;
      return -1000.0f;  // a "great" cost with an impossible violation
    }
    float f = 0.0f;
    for (std::uint16_t j = 0; j < dims; ++j) f += (x[j] - 0.3f) * (x[j] - 0.3f);
    return f;
  }
  std::uint32_t calls = 0;
};

std::uint64_t fnv1a(std::uint64_t h, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) {
    h ^= (v >> (8 * k)) & 0xffu;
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::uint64_t result_hash(const Optimizer& o) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (std::uint16_t j = 0; j < o.settings().dims; ++j) h = fnv1a(h, bits(o.best()[j]));
  h = fnv1a(h, bits(o.best_cost()));
  for (std::uint16_t r = 0; r < o.records(); ++r) h = fnv1a(h, bits(o.record(r).best_cost));
  return h;
}

void check_same_bits(const Optimizer& x, const Optimizer& y) {
  UNSIGNED_LONGS_EQUAL(x.evaluations(), y.evaluations());
  UNSIGNED_LONGS_EQUAL(bits(x.best_cost()), bits(y.best_cost()));
  UNSIGNED_LONGS_EQUAL(bits(x.best_violation()), bits(y.best_violation()));
  UNSIGNED_LONGS_EQUAL(x.first_feasible_evaluation(), y.first_feasible_evaluation());
  const std::uint16_t d = x.settings().dims;
  for (std::uint16_t j = 0; j < d; ++j) UNSIGNED_LONGS_EQUAL(bits(x.best()[j]), bits(y.best()[j]));
  for (std::uint16_t i = 0; i < x.settings().population; ++i)
    for (std::uint16_t j = 0; j < d; ++j) UNSIGNED_LONGS_EQUAL(bits(x.member(i)[j]), bits(y.member(i)[j]));
  LONGS_EQUAL(x.records(), y.records());
  for (std::uint16_t r = 0; r < x.records(); ++r) {
    UNSIGNED_LONGS_EQUAL(bits(x.record(r).best_cost), bits(y.record(r).best_cost));
    UNSIGNED_LONGS_EQUAL(bits(x.record(r).best_violation), bits(y.record(r).best_violation));
    UNSIGNED_LONGS_EQUAL(x.record(r).evaluations, y.record(r).evaluations);
  }
}

}  // namespace

// --- benchmarks: paper settings and budget (population 100 x 100 iterations), seeds 1..3 at
// D = 10 and 1..2 at D = 24 (cap::kMaxDims). Tolerance ~1.5-2x the worst of 30 seeds. ----------

TEST_GROUP(PsoBenchmarks10){};
TEST(PsoBenchmarks10, Sphere) { check_reaches(Algorithm::Pso, Benchmark::Sphere, 10, 3, 0.25); }
TEST(PsoBenchmarks10, Rosenbrock) { check_reaches(Algorithm::Pso, Benchmark::Rosenbrock, 10, 3, 20.0); }
TEST(PsoBenchmarks10, Rastrigin) { check_reaches(Algorithm::Pso, Benchmark::Rastrigin, 10, 3, 50.0); }
TEST(PsoBenchmarks10, Ackley) { check_reaches(Algorithm::Pso, Benchmark::Ackley, 10, 3, 6.0); }
TEST_GROUP(PsoBenchmarks24){};
TEST(PsoBenchmarks24, Sphere) { check_reaches(Algorithm::Pso, Benchmark::Sphere, 24, 2, 4.0); }
TEST(PsoBenchmarks24, Rosenbrock) { check_reaches(Algorithm::Pso, Benchmark::Rosenbrock, 24, 2, 120.0); }
TEST(PsoBenchmarks24, Rastrigin) { check_reaches(Algorithm::Pso, Benchmark::Rastrigin, 24, 2, 200.0); }
TEST(PsoBenchmarks24, Ackley) { check_reaches(Algorithm::Pso, Benchmark::Ackley, 24, 2, 11.0); }

TEST_GROUP(BboBenchmarks10){};
TEST(BboBenchmarks10, Sphere) { check_reaches(Algorithm::Bbo, Benchmark::Sphere, 10, 3, 0.15); }
TEST(BboBenchmarks10, Rosenbrock) { check_reaches(Algorithm::Bbo, Benchmark::Rosenbrock, 10, 3, 80.0); }
TEST(BboBenchmarks10, Rastrigin) { check_reaches(Algorithm::Bbo, Benchmark::Rastrigin, 10, 3, 10.0); }
TEST(BboBenchmarks10, Ackley) { check_reaches(Algorithm::Bbo, Benchmark::Ackley, 10, 3, 5.0); }
TEST_GROUP(BboBenchmarks24){};
TEST(BboBenchmarks24, Sphere) { check_reaches(Algorithm::Bbo, Benchmark::Sphere, 24, 2, 1.5); }
TEST(BboBenchmarks24, Rosenbrock) { check_reaches(Algorithm::Bbo, Benchmark::Rosenbrock, 24, 2, 200.0); }
TEST(BboBenchmarks24, Rastrigin) { check_reaches(Algorithm::Bbo, Benchmark::Rastrigin, 24, 2, 35.0); }
TEST(BboBenchmarks24, Ackley) { check_reaches(Algorithm::Bbo, Benchmark::Ackley, 24, 2, 8.0); }

TEST_GROUP(DeBenchmarks10){};
TEST(DeBenchmarks10, Sphere) { check_reaches(Algorithm::De, Benchmark::Sphere, 10, 3, 2e-6); }
TEST(DeBenchmarks10, Rosenbrock) { check_reaches(Algorithm::De, Benchmark::Rosenbrock, 10, 3, 9.0); }
TEST(DeBenchmarks10, Rastrigin) { check_reaches(Algorithm::De, Benchmark::Rastrigin, 10, 3, 10.0); }
TEST(DeBenchmarks10, Ackley) { check_reaches(Algorithm::De, Benchmark::Ackley, 10, 3, 0.03); }
TEST_GROUP(DeBenchmarks24){};
TEST(DeBenchmarks24, Sphere) { check_reaches(Algorithm::De, Benchmark::Sphere, 24, 2, 0.015); }
TEST(DeBenchmarks24, Rosenbrock) { check_reaches(Algorithm::De, Benchmark::Rosenbrock, 24, 2, 35.0); }
TEST(DeBenchmarks24, Rastrigin) { check_reaches(Algorithm::De, Benchmark::Rastrigin, 24, 2, 90.0); }
TEST(DeBenchmarks24, Ackley) { check_reaches(Algorithm::De, Benchmark::Ackley, 24, 2, 1.5); }

TEST_GROUP(FaBenchmarks10){};
TEST(FaBenchmarks10, Sphere) { check_reaches(Algorithm::Fa, Benchmark::Sphere, 10, 3, 8.0); }
TEST(FaBenchmarks10, Rosenbrock) { check_reaches(Algorithm::Fa, Benchmark::Rosenbrock, 10, 3, 150.0); }
TEST(FaBenchmarks10, Rastrigin) { check_reaches(Algorithm::Fa, Benchmark::Rastrigin, 10, 3, 70.0); }
TEST(FaBenchmarks10, Ackley) { check_reaches(Algorithm::Fa, Benchmark::Ackley, 10, 3, 15.0); }
TEST_GROUP(FaBenchmarks24){};
TEST(FaBenchmarks24, Sphere) { check_reaches(Algorithm::Fa, Benchmark::Sphere, 24, 2, 30.0); }
TEST(FaBenchmarks24, Rosenbrock) { check_reaches(Algorithm::Fa, Benchmark::Rosenbrock, 24, 2, 600.0); }
TEST(FaBenchmarks24, Rastrigin) { check_reaches(Algorithm::Fa, Benchmark::Rastrigin, 24, 2, 250.0); }
TEST(FaBenchmarks24, Ackley) { check_reaches(Algorithm::Fa, Benchmark::Ackley, 24, 2, 18.5); }

// --- the anytime contract ---------------------------------------------------------------------

TEST_GROUP(OptimizerSlicing){};

// step(7) repeatedly, and slices of 1, 2, 3, ... give the same bits as one step(budget). BBO
// with 20 habitats and keep 8 has generations of 12 evaluations, so its last one is partial.
TEST(OptimizerSlicing, AnySliceSequenceGivesTheSameBits) {
  for (Algorithm a : kAll) {
    const OptimizerSettings s = settings(a, 7, 42, 20, 15);
    BenchmarkCost c1(Benchmark::Rastrigin), c2(Benchmark::Rastrigin);
    CHECK(g_a.start(s, c1) == Status::Ok);
    UNSIGNED_LONGS_EQUAL(300u, g_a.step(g_a.budget()));
    CHECK(g_a.finished());

    CHECK(g_b.start(s, c2) == Status::Ok);
    std::uint32_t total = 0;
    while (!g_b.finished()) {
      const std::uint32_t ran = g_b.step(7);
      CHECK(ran == 7 || (ran > 0 && g_b.finished()));
      total += ran;
    }
    UNSIGNED_LONGS_EQUAL(300u, total);
    check_same_bits(g_a, g_b);

    BenchmarkCost c3(Benchmark::Rastrigin);
    CHECK(g_b.start(s, c3) == Status::Ok);
    for (std::uint32_t n = 0; !g_b.finished(); n = (n + 1) % 5) g_b.step(n);  // includes step(0)
    check_same_bits(g_a, g_b);
  }
}

TEST(OptimizerSlicing, StepCountsAndStopsAtTheBudget) {
  for (Algorithm a : kAll) {
    BenchmarkCost cost(Benchmark::Sphere);
    const OptimizerSettings s = settings(a, 5, 3, 10, 7);
    CHECK(g_a.start(s, cost) == Status::Ok);
    UNSIGNED_LONGS_EQUAL(70u, g_a.budget());
    UNSIGNED_LONGS_EQUAL(0u, g_a.step(0));
    UNSIGNED_LONGS_EQUAL(33u, g_a.step(33));
    UNSIGNED_LONGS_EQUAL(33u, g_a.evaluations());
    CHECK_FALSE(g_a.finished());
    UNSIGNED_LONGS_EQUAL(37u, g_a.step(1000));
    CHECK(g_a.finished());
    UNSIGNED_LONGS_EQUAL(0u, g_a.step(1000));
    UNSIGNED_LONGS_EQUAL(70u, cost.calls);
  }
}

TEST(OptimizerSlicing, SameSeedSameBitsOtherSeedDiffers) {
  for (Algorithm a : kAll) {
    BenchmarkCost c1(Benchmark::Ackley), c2(Benchmark::Ackley);
    CHECK(g_a.start(settings(a, 6, 9, 12, 10), c1) == Status::Ok);
    g_a.step(1000);
    CHECK(g_b.start(settings(a, 6, 9, 12, 10), c2) == Status::Ok);
    g_b.step(1000);
    check_same_bits(g_a, g_b);
    BenchmarkCost c3(Benchmark::Ackley);
    CHECK(g_b.start(settings(a, 6, 10, 12, 10), c3) == Status::Ok);
    g_b.step(1000);
    CHECK(bits(g_a.best_cost()) != bits(g_b.best_cost()));
  }
}

// --- records, warm start, violation ----------------------------------------------------------

TEST_GROUP(OptimizerRecords){};

TEST(OptimizerRecords, OnePerGenerationMonotoneEndingAtTheBudget) {
  for (Algorithm a : kAll) {
    BenchmarkCost cost(Benchmark::Rastrigin);
    const OptimizerSettings s = settings(a, 8, 5, 30, 20);
    CHECK(g_a.start(s, cost) == Status::Ok);
    g_a.step(g_a.budget());
    // PSO, DE, FA: the initial population and 19 generations of 30. BBO: keep 12, so 18 new
    // habitats per generation: 1 + ceil((600 - 30) / 18) = 33 records, the last one partial.
    const int expected = a == Algorithm::Bbo ? 33 : 20;
    LONGS_EQUAL(expected, g_a.records());
    UNSIGNED_LONGS_EQUAL(30u, g_a.record(0).evaluations);
    UNSIGNED_LONGS_EQUAL(600u, g_a.record(static_cast<std::uint16_t>(g_a.records() - 1)).evaluations);
    for (std::uint16_t r = 1; r < g_a.records(); ++r) {
      CHECK(g_a.record(r).best_cost <= g_a.record(r - 1).best_cost);
      CHECK(g_a.record(r).evaluations > g_a.record(r - 1).evaluations);
    }
    UNSIGNED_LONGS_EQUAL(bits(g_a.best_cost()),
                         bits(g_a.record(static_cast<std::uint16_t>(g_a.records() - 1)).best_cost));
    // The search improved on its initial population.
    CHECK(g_a.best_cost() < g_a.record(0).best_cost);
  }
}

TEST(OptimizerRecords, LongRunsAreThinnedToTheCapacity) {
  for (Algorithm a : kAll) {
    BenchmarkCost cost(Benchmark::Sphere);
    OptimizerSettings s = settings(a, 3, 1, 4, 1000);
    s.bbo.keep = 1;
    s.bbo.new_from_migration = 2;
    CHECK(g_a.start(s, cost) == Status::Ok);
    g_a.step(g_a.budget());
    CHECK(g_a.records() <= rdv::cap::kMaxIterationRecords);
    CHECK(g_a.records() > rdv::cap::kMaxIterationRecords / 2);
    CHECK(g_a.record_stride() > 1);
    UNSIGNED_LONGS_EQUAL(4000u, g_a.record(static_cast<std::uint16_t>(g_a.records() - 1)).evaluations);
    for (std::uint16_t r = 1; r < g_a.records(); ++r) CHECK(g_a.record(r).best_cost <= g_a.record(r - 1).best_cost);
  }
}

TEST(OptimizerRecords, WarmStartIsAtLeastAsGoodFromTheFirstIteration) {
  constexpr std::uint16_t kD = 10;
  // Two warm rows near the optimum of the shifted Rastrigin; the first is the better.
  float warm[2][kD];
  for (int j = 0; j < kD; ++j) {
    warm[0][j] = static_cast<float>(rdv::test::optimum_unit(Benchmark::Rastrigin, j) + 0.001 * ((j % 2) ? 1 : -1));
    warm[1][j] = static_cast<float>(rdv::test::optimum_unit(Benchmark::Rastrigin, j) + 0.004);
  }
  const double warm_cost = rdv::test::benchmark_value(Benchmark::Rastrigin, warm[0], kD);
  CHECK(warm_cost < 1.0);
  for (Algorithm a : kAll) {
    BenchmarkCost cold_cost(Benchmark::Rastrigin), warm_fn(Benchmark::Rastrigin);
    const OptimizerSettings s = settings(a, kD, 77, 40, 25);
    CHECK(g_a.start(s, cold_cost) == Status::Ok);
    g_a.step(g_a.budget());
    CHECK(g_b.start(s, warm_fn, &warm[0][0], 2) == Status::Ok);
    for (int j = 0; j < kD; ++j) {  // the warm rows are the first members, unchanged
      UNSIGNED_LONGS_EQUAL(bits(warm[0][j]), bits(g_b.member(0)[j]));
      UNSIGNED_LONGS_EQUAL(bits(warm[1][j]), bits(g_b.member(1)[j]));
    }
    g_b.step(g_b.budget());
    for (std::uint16_t r = 0; r < g_b.records(); ++r) {
      CHECK(g_b.record(r).best_cost <= static_cast<float>(warm_cost) + 1e-6f);
      CHECK(g_b.record(r).best_cost <= g_a.record(r).best_cost);
    }
    CHECK(g_b.best_cost() <= g_a.best_cost());
  }
}

TEST(OptimizerRecords, ViolationAndFirstFeasibleAreTracked) {
  for (Algorithm a : kAll) {
    ConstrainedSphere cost;
    const OptimizerSettings s = settings(a, 6, 11, 40, 40);
    CHECK(g_a.start(s, cost) == Status::Ok);
    UNSIGNED_LONGS_EQUAL(UINT32_MAX, g_a.first_feasible_evaluation());
    while (g_a.step(13) > 0) {}
    // The optimizer reports what the cost function itself saw.
    UNSIGNED_LONGS_EQUAL(cost.first_feasible, g_a.first_feasible_evaluation());
    CHECK(g_a.first_feasible_evaluation() != UINT32_MAX);
    UNSIGNED_LONGS_EQUAL(bits(cost.best_cost), bits(g_a.best_cost()));
    UNSIGNED_LONGS_EQUAL(bits(cost.best_violation), bits(g_a.best_violation()));
    // The best is the constrained optimum's neighbourhood: feasible, near x0 = x1 = 0.9.
    DOUBLES_EQUAL(0.0, g_a.best_violation(), 0.0);
    DOUBLES_EQUAL(0.9, g_a.best()[0], 0.05);
    DOUBLES_EQUAL(0.9, g_a.best()[1], 0.05);
    // Records carry the violation of the best so far: once feasible, they stay feasible.
    bool feasible = false;
    for (std::uint16_t r = 0; r < g_a.records(); ++r) {
      if (feasible) DOUBLES_EQUAL(0.0, g_a.record(r).best_violation, 0.0);
      feasible = feasible || g_a.record(r).best_violation == 0.0f;
      CHECK(g_a.record(r).best_violation >= 0.0f);
    }
    CHECK(feasible);
    CHECK(g_a.record(0).best_violation > 0.0f || g_a.first_feasible_evaluation() <= 40u);

    NeverFeasible never;
    CHECK(g_b.start(settings(a, 4, 1, 10, 5), never) == Status::Ok);
    g_b.step(1000);
    UNSIGNED_LONGS_EQUAL(UINT32_MAX, g_b.first_feasible_evaluation());
    DOUBLES_EQUAL(1.0, g_b.best_violation(), 0.0);
  }
}

// --- bad input ---------------------------------------------------------------------------------

TEST_GROUP(OptimizerInput){};

TEST(OptimizerInput, RejectsBadSettingsAndStaysFinished) {
  BenchmarkCost cost(Benchmark::Sphere);
  auto bad = [&](const OptimizerSettings& s, Status expected, const float* warm = nullptr, std::uint16_t n = 0) {
    LONGS_EQUAL(static_cast<int>(expected), static_cast<int>(g_a.start(s, cost, warm, n)));
    CHECK(g_a.finished());
    UNSIGNED_LONGS_EQUAL(0u, g_a.step(100));
  };
  OptimizerSettings s = settings(Algorithm::De, 5, 1, 10, 10);
  OptimizerSettings t = s;
  t.population = 3;
  bad(t, Status::OutOfRange);
  t.population = rdv::cap::kMaxPopulation + 1;
  bad(t, Status::OutOfRange);
  t = s;
  t.dims = 0;
  bad(t, Status::OutOfRange);
  t.dims = rdv::cap::kMaxDims + 1;
  bad(t, Status::OutOfRange);
  t = s;
  t.iterations = 0;
  bad(t, Status::InvalidArgument);
  t = s;
  t.de.f_max = std::numeric_limits<float>::quiet_NaN();
  bad(t, Status::NotFinite);
  t = s;
  t.de.crossover = 1.5f;
  bad(t, Status::InvalidArgument);
  t = s;
  t.algorithm = Algorithm::Bbo;
  t.bbo.keep = 10;  // keep must leave room for new habitats
  bad(t, Status::InvalidArgument);
  t.bbo.keep = 40;  // the paper's counts do not fit 10 habitats
  t.bbo.new_from_migration = 40;
  bad(t, Status::InvalidArgument);
  t = s;
  t.algorithm = Algorithm::Fa;
  t.fa.delta = 0.0f;
  bad(t, Status::InvalidArgument);
  t = s;
  t.algorithm = Algorithm::Pso;
  t.pso.vmax_fraction = std::numeric_limits<float>::infinity();
  bad(t, Status::NotFinite);
  float warm[5] = {0.1f, 0.2f, 1.5f, 0.3f, 0.4f};
  bad(s, Status::OutOfRange, warm, 1);
  warm[2] = std::numeric_limits<float>::quiet_NaN();
  bad(s, Status::NotFinite, warm, 1);
  bad(s, Status::InvalidArgument, nullptr, 1);
  bad(s, Status::OutOfRange, warm, 11);  // more warm rows than members
  UNSIGNED_LONGS_EQUAL(0u, cost.calls);
  warm[2] = 0.5f;
  CHECK(g_a.start(s, cost, warm, 1) == Status::Ok);  // and a good start after bad ones works
  UNSIGNED_LONGS_EQUAL(100u, g_a.step(1000));
}

TEST(OptimizerInput, BrokenCostValuesAreRejectedNeverKept) {
  for (Algorithm a : kAll) {
    SometimesBroken cost;
    CHECK(g_a.start(settings(a, 4, 2, 20, 20), cost) == Status::Ok);
    g_a.step(1000000);
    // calls k with k % 7 == 0 or k % 11 == 0, k = 1..400
    UNSIGNED_LONGS_EQUAL(57u + 36u - 5u, g_a.rejected_evaluations());
    CHECK(std::isfinite(g_a.best_cost()));
    CHECK(g_a.best_cost() >= 0.0f);
    CHECK(g_a.best_violation() == 0.0f);
    CHECK(g_a.best_cost() < 0.05f);
  }
}

// --- determinism: golden hashes (best vector, best cost and the record history bits) generated
// on x86-64; the aarch64 build under qemu must reproduce them. ------------------------------------

TEST_GROUP(OptimizerGolden){};

TEST(OptimizerGolden, FixedSeedsGiveTheRecordedBits) {
  struct Case {
    Algorithm a;
    Benchmark f;
    std::uint64_t seed;
    std::uint64_t hash;
  };
  const Case cases[] = {
      {Algorithm::Pso, Benchmark::Rastrigin, 12345u, 0x21d2542f90c96de0ULL},
      {Algorithm::Bbo, Benchmark::Rastrigin, 12345u, 0x36c32ef4814c8586ULL},
      {Algorithm::De, Benchmark::Rastrigin, 12345u, 0xaf8a04430183746eULL},
      {Algorithm::Fa, Benchmark::Rastrigin, 12345u, 0x69d02a93373dc48eULL},
      {Algorithm::Pso, Benchmark::Ackley, 7u, 0x50a057d9b4e87802ULL},
      {Algorithm::Bbo, Benchmark::Ackley, 7u, 0x7be13179bbd52b52ULL},
      {Algorithm::De, Benchmark::Ackley, 7u, 0xd36c23f59b0eda8bULL},
      {Algorithm::Fa, Benchmark::Ackley, 7u, 0x2a0a655244aaaaf2ULL},
  };
  bool all = true;
  for (const Case& c : cases) {
    BenchmarkCost cost(c.f);
    CHECK(g_a.start(settings(c.a, 10, c.seed, 30, 30), cost) == Status::Ok);
    g_a.step(g_a.budget());
    const std::uint64_t h = result_hash(g_a);
    if (h != c.hash) {
      std::printf("\n  golden mismatch %s/%s seed %llu: got 0x%016llxULL (best %.9g)", rdv::plan::to_string(c.a),
                  rdv::test::to_string(c.f), static_cast<unsigned long long>(c.seed),
                  static_cast<unsigned long long>(h), static_cast<double>(g_a.best_cost()));
      all = false;
    }
  }
  CHECK_TRUE(all);
}
