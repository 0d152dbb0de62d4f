// Classic optimisation benchmarks for the optimizer tests and the measurement tool, mapped from
// the optimizers' unit cube [0,1]^D to each function's usual domain. The optimum is shifted off
// the centre of the cube (sphere, Rastrigin, Ackley) so that centre-seeking moves get no free
// help; Rosenbrock's optimum (1, ..., 1) is already off-centre. Every function has minimum 0.
// Computed in double with rdv::fm (bit-identical on every target), returned as float.
#pragma once
#include <cstdint>

#include "firmware/core/fmath.hpp"
#include "firmware/plan/optimizer.hpp"

namespace rdv::test {

enum class Benchmark : std::uint8_t { Sphere, Rosenbrock, Rastrigin, Ackley };

inline const char* to_string(Benchmark b) {
  switch (b) {
    case Benchmark::Sphere: return "sphere";
    case Benchmark::Rosenbrock: return "rosenbrock";
    case Benchmark::Rastrigin: return "rastrigin";
    case Benchmark::Ackley: return "ackley";
  }
  return "?";
}

// Domain half-width and optimum shift of coordinate j.
inline double half_width(Benchmark b) {
  switch (b) {
    case Benchmark::Sphere: return 5.12;
    case Benchmark::Rosenbrock: return 2.048;
    case Benchmark::Rastrigin: return 5.12;
    case Benchmark::Ackley: return 32.768;
  }
  return 1.0;
}
inline double shift(Benchmark b, int j) {
  const double s = 0.5 * static_cast<double>(1 + j % 3);  // 0.5, 1.0, 1.5, ...
  switch (b) {
    case Benchmark::Sphere: return s;
    case Benchmark::Rosenbrock: return 0.0;
    case Benchmark::Rastrigin: return s;
    case Benchmark::Ackley: return 4.0 * s;
  }
  return 0.0;
}

// The unit-cube point of the optimum, coordinate j.
inline double optimum_unit(Benchmark b, int j) {
  const double w = half_width(b);
  const double y = b == Benchmark::Rosenbrock ? 1.0 : shift(b, j);
  return (y + w) / (2.0 * w);
}

inline double benchmark_value(Benchmark b, const float* x, int d) {
  const double w = half_width(b);
  double z[64];
  for (int j = 0; j < d; ++j) z[j] = (-w + 2.0 * w * static_cast<double>(x[j])) - shift(b, j);
  double f = 0.0;
  switch (b) {
    case Benchmark::Sphere:
      for (int j = 0; j < d; ++j) f += z[j] * z[j];
      break;
    case Benchmark::Rosenbrock:
      for (int j = 0; j + 1 < d; ++j) {
        const double a = z[j + 1] - z[j] * z[j];
        const double c = 1.0 - z[j];
        f += 100.0 * a * a + c * c;
      }
      break;
    case Benchmark::Rastrigin:
      f = 10.0 * d;
      for (int j = 0; j < d; ++j) f += z[j] * z[j] - 10.0 * fm::cos(fm::kTwoPi * z[j]);
      break;
    case Benchmark::Ackley: {
      double s2 = 0.0, sc = 0.0;
      for (int j = 0; j < d; ++j) {
        s2 += z[j] * z[j];
        sc += fm::cos(fm::kTwoPi * z[j]);
      }
      f = -20.0 * fm::exp(-0.2 * fm::sqrt(s2 / d)) - fm::exp(sc / d) + 20.0 + fm::exp(1.0);
      if (f < 0.0) f = 0.0;  // rounding at the optimum
      break;
    }
  }
  return f;
}

// Unconstrained: violation is always 0.
class BenchmarkCost final : public plan::CostFunction {
 public:
  explicit BenchmarkCost(Benchmark b) : b_(b) {}
  float evaluate(const float* x, std::uint16_t dims, float& violation) override {
    ++calls;
    violation = 0.0f;
    return static_cast<float>(benchmark_value(b_, x, dims));
  }
  std::uint32_t calls = 0;

 private:
  Benchmark b_;
};

}  // namespace rdv::test
