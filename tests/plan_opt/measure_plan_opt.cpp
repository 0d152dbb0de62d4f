// Measures the final error of the four optimizers on the benchmark functions over many seeds,
// the figures behind the tolerances of test_plan_opt.cpp and docs/planner-optimizers.md.
// Usage: measure_plan_opt [seeds=30] [population=100] [iterations=100] [dims=10,24]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "firmware/plan/optimizer.hpp"
#include "tests/plan_opt/test_functions.hpp"

using namespace rdv;

static plan::Optimizer g_opt;

int main(int argc, char** argv) {
  const int seeds = argc > 1 ? std::atoi(argv[1]) : 30;
  const int population = argc > 2 ? std::atoi(argv[2]) : 100;
  const int iterations = argc > 3 ? std::atoi(argv[3]) : 100;
  std::vector<int> dims_list = {10, 24};
  if (argc > 4) dims_list = {std::atoi(argv[4])};
  const plan::Algorithm algs[] = {plan::Algorithm::Pso, plan::Algorithm::Bbo, plan::Algorithm::De, plan::Algorithm::Fa};
  const test::Benchmark fns[] = {test::Benchmark::Sphere, test::Benchmark::Rosenbrock, test::Benchmark::Rastrigin,
                                 test::Benchmark::Ackley};
  std::printf("# P=%d iterations=%d seeds=1..%d: final best cost, median [min, max]\n", population, iterations, seeds);
  for (int d : dims_list) {
    for (auto f : fns) {
      {  // baseline: the best of population x iterations uniform random points
        std::vector<double> v;
        for (int s = 1; s <= seeds; ++s) {
          Pcg32 rng(static_cast<std::uint64_t>(s), 99u);
          double best = 1e300;
          float x[64];
          for (int k = 0; k < population * iterations; ++k) {
            for (int j = 0; j < d; ++j) x[j] = rng.uniform01f();
            best = std::min(best, test::benchmark_value(f, x, d));
          }
          v.push_back(best);
        }
        std::sort(v.begin(), v.end());
        std::printf("D=%2d %-10s %-3s median %10.4g  min %10.4g  max %10.4g\n", d, test::to_string(f), "rnd",
                    v[v.size() / 2], v.front(), v.back());
      }
      for (auto a : algs) {
        std::vector<double> v;
        const auto t0 = std::chrono::steady_clock::now();
        for (int s = 1; s <= seeds; ++s) {
          test::BenchmarkCost cost(f);
          plan::OptimizerSettings st;
          st.algorithm = a;
          st.population = static_cast<std::uint16_t>(population);
          st.iterations = static_cast<std::uint16_t>(iterations);
          st.dims = static_cast<std::uint16_t>(d);
          st.seed = static_cast<std::uint64_t>(s);
          if (st.algorithm == plan::Algorithm::Bbo && population < 100) {
            st.bbo.keep = static_cast<std::uint16_t>(population * 2 / 5);
            st.bbo.new_from_migration = static_cast<std::uint16_t>(population * 2 / 5);
          }
          if (g_opt.start(st, cost) != Status::Ok) return 1;
          g_opt.step(g_opt.budget());
          v.push_back(g_opt.best_cost());
        }
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / seeds;
        std::sort(v.begin(), v.end());
        std::printf("D=%2d %-10s %-3s median %10.4g  min %10.4g  max %10.4g  (%.2f ms/run)\n", d, test::to_string(f),
                    plan::to_string(a), v[v.size() / 2], v.front(), v.back(), ms);
      }
    }
  }
  return 0;
}
