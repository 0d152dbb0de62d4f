// PCG32 against the reference implementation's published output, and golden values of our
// distributions. The same file runs on the host and under qemu-aarch64: identical bits there
// are the determinism guarantee.
#include <cmath>
#include <cstdint>
#include <cstring>

#include "firmware/core/rng.hpp"

#include <CppUTest/TestHarness.h>

using rdv::Pcg32;

namespace {
std::uint64_t bits(double x) {
  std::uint64_t u;
  std::memcpy(&u, &x, sizeof u);
  return u;
}
void check_bits(double expected, double actual) {
  if (bits(expected) != bits(actual)) {
    FAIL(("bit mismatch: expected " + std::to_string(expected) + " got " + std::to_string(actual)).c_str());
  }
}
}  // namespace

TEST_GROUP(Pcg32){};

// pcg32-demo from pcg-c-basic (pcg32_srandom_r(&rng, 42u, 54u)), "Round 1" line.
TEST(Pcg32, MatchesPublishedReferenceStream) {
  Pcg32 r(42u, 54u);
  const std::uint32_t expected[6] = {0xa15c02b7u, 0x7b47f409u, 0xba1d3330u, 0x83d2f293u, 0xbfa4784bu, 0xcbed606eu};
  for (std::uint32_t e : expected) UNSIGNED_LONGS_EQUAL(e, r.next_u32());
}

TEST(Pcg32, SameSeedSameStreamDifferentStreamDiffers) {
  Pcg32 a(7u, 1u), b(7u, 1u), c(7u, 2u);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const std::uint32_t x = a.next_u32();
    UNSIGNED_LONGS_EQUAL(x, b.next_u32());
    differs |= (x != c.next_u32());
  }
  CHECK_TRUE(differs);
}

TEST(Pcg32, BoundedStaysInRangeAndCoversIt) {
  Pcg32 r(3u, 3u);
  int hits[7] = {};
  for (int i = 0; i < 7000; ++i) {
    const std::uint32_t v = r.bounded(7);
    CHECK(v < 7);
    ++hits[v];
  }
  for (int h : hits) CHECK(h > 850 && h < 1150);  // 1000 expected, > 5 sigma margin
  UNSIGNED_LONGS_EQUAL(0, r.bounded(0));
}

TEST_GROUP(Distributions){};

// Golden values produced by this implementation on x86-64; they must match bit for bit on
// every target.
TEST(Distributions, UniformNormalBoundedGoldenBits) {
  Pcg32 g(2026u, 7u);
  check_bits(0x1.f58ed1e29bd48p-1, g.uniform01());
  check_bits(0x1.8941d5382898cp-3, g.uniform01());
  check_bits(0x1.7082833a12c6bp-1, g.uniform01());
  check_bits(0x1.40ed5bdae7856p-2, g.uniform01());
  check_bits(0x1.c4829cp-2, static_cast<double>(g.uniform01f()));
  check_bits(0x1.4321dp-1, static_cast<double>(g.uniform01f()));
  check_bits(0x1.a0ec7cp-1, static_cast<double>(g.uniform01f()));
  check_bits(0x1.cd242cp-1, static_cast<double>(g.uniform01f()));
  check_bits(0x1.118ed97fdac5cp-1, g.normal());
  check_bits(-0x1.2dde44969515fp+0, g.normal());
  check_bits(0x1.796d9e03d1fa4p+0, g.normal());
  check_bits(-0x1.dc18b938baa36p-1, g.normal());
  check_bits(-0x1.58dcc3956e985p-1, g.normal());
  check_bits(0x1.136477aac7fc8p+0, g.normal());
  UNSIGNED_LONGS_EQUAL(988, g.bounded(1000));
  UNSIGNED_LONGS_EQUAL(975, g.bounded(1000));
  UNSIGNED_LONGS_EQUAL(74, g.bounded(1000));
  UNSIGNED_LONGS_EQUAL(75, g.bounded(1000));
}

// Independent check of the uniform mapping: it is the documented function of the raw stream.
TEST(Distributions, UniformIsTheDocumentedFunctionOfTheRawStream) {
  Pcg32 a(11u, 5u), raw(11u, 5u);
  for (int i = 0; i < 1000; ++i) {
    const double u = a.uniform01();
    const std::uint64_t hi = raw.next_u32() >> 5, lo = raw.next_u32() >> 6;
    check_bits(std::ldexp(static_cast<double>((hi << 26) | lo), -53), u);
    CHECK(u >= 0.0 && u < 1.0);
  }
}

TEST(Distributions, NormalMomentsMatchStandardNormal) {
  Pcg32 g(99u, 1u);
  const int n = 200000;
  double sum = 0, sum2 = 0, sum4 = 0;
  int beyond2 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = g.normal();
    sum += x;
    sum2 += x * x;
    sum4 += x * x * x * x;
    beyond2 += std::fabs(x) > 2.0;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean, kurt = sum4 / n;
  DOUBLES_EQUAL(0.0, mean, 0.01);  // sigma of the mean: 0.0022
  DOUBLES_EQUAL(1.0, var, 0.015);  // sigma of the variance: 0.0032
  DOUBLES_EQUAL(3.0, kurt, 0.06);  // fourth moment of N(0,1)
  DOUBLES_EQUAL(0.0455, static_cast<double>(beyond2) / n, 0.003);
}

TEST(Distributions, DerivedStreamsAreReproducibleAndIndependent) {
  Pcg32 a = rdv::derive_rng(1234u, 0u), b = rdv::derive_rng(1234u, 0u), c = rdv::derive_rng(1234u, 1u);
  int same = 0;
  for (int i = 0; i < 64; ++i) {
    const std::uint32_t x = a.next_u32();
    UNSIGNED_LONGS_EQUAL(x, b.next_u32());
    same += (x == c.next_u32());
  }
  CHECK(same < 2);
}
