// core/rng.hpp — the project's only random number generator and distributions.
// Owns: PCG32 (O'Neill 2014, XSH-RR 64/32, the reference pcg32_random_r) and uniform, bounded
// integer and normal distributions built on it with fmath, so a seed gives the same stream on
// every target and compiler. Never: std::rand, <random> engines or distributions (their outputs
// are implementation-defined), global state, or reading a clock for entropy.
#pragma once
#include <cstdint>

#include "firmware/core/fmath.hpp"

namespace rdv {

class Pcg32 {
 public:
  // Same seeding as pcg32_srandom_r(rng, initstate, initseq).
  constexpr Pcg32(std::uint64_t seed = 0x853c49e6748fea9bULL, std::uint64_t stream = 0xda3e39cb94b95bdbULL) {
    reseed(seed, stream);
  }
  constexpr void reseed(std::uint64_t seed, std::uint64_t stream) {
    state_ = 0u;
    inc_ = (stream << 1u) | 1u;
    next_u32();
    state_ += seed;
    next_u32();
  }
  constexpr std::uint32_t next_u32() {
    const std::uint64_t old = state_;
    state_ = old * 6364136223846793005ULL + inc_;
    const auto xorshifted = static_cast<std::uint32_t>(((old >> 18u) ^ old) >> 27u);
    const auto rot = static_cast<std::uint32_t>(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
  }
  // Uniform in [0, bound) without modulo bias (the reference pcg32_boundedrand_r).
  constexpr std::uint32_t bounded(std::uint32_t bound) {
    if (bound == 0) return 0;
    const std::uint32_t threshold = (0u - bound) % bound;
    for (;;) {  // expected iterations < 2; terminates with probability 1
      const std::uint32_t r = next_u32();
      if (r >= threshold) return r % bound;
    }
  }
  // Uniform double in [0, 1) with 53 random bits.
  constexpr double uniform01() {
    const std::uint64_t hi = next_u32() >> 5;  // 27 bits
    const std::uint64_t lo = next_u32() >> 6;  // 26 bits
    return static_cast<double>((hi << 26) | lo) * (1.0 / 9007199254740992.0);
  }
  // Uniform float in [0, 1) with 24 random bits.
  constexpr float uniform01f() { return static_cast<float>(next_u32() >> 8) * (1.0f / 16777216.0f); }
  constexpr double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }
  constexpr float uniformf(float lo, float hi) { return lo + (hi - lo) * uniform01f(); }

  // Standard normal by Marsaglia's polar method; the spare deviate is kept for the next call.
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u, v, s;
    do {
      u = 2.0 * uniform01() - 1.0;
      v = 2.0 * uniform01() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double f = fm::sqrt(-2.0 * fm::log(s) / s);
    spare_ = v * f;
    has_spare_ = true;
    return u * f;
  }
  double normal(double mean, double sigma) { return mean + sigma * normal(); }
  float normalf(float mean, float sigma) {
    return static_cast<float>(normal(static_cast<double>(mean), static_cast<double>(sigma)));  // exact promotion
  }

  std::uint64_t state() const { return state_; }

 private:
  std::uint64_t state_ = 0;
  std::uint64_t inc_ = 0;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

// Independent, reproducible streams: one per consumer, derived from a base seed and a stream id
// (e.g. campaign base seed x run index, or scenario seed x sensor id) with SplitMix64.
constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}
constexpr Pcg32 derive_rng(std::uint64_t base_seed, std::uint64_t stream_id) {
  return Pcg32(splitmix64(base_seed ^ splitmix64(stream_id)), stream_id);
}

}  // namespace rdv
