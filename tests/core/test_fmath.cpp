// fmath: accuracy against the host libm (an independent implementation), IEEE special values,
// and a golden hash of 120,000 results that must be identical on every target.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>

#include "firmware/core/fmath.hpp"
#include "firmware/core/rng.hpp"

#include <CppUTest/TestHarness.h>

namespace fm = rdv::fm;

namespace {
double ulp_error(double got, double want) {
  if (got == want) return 0.0;
  const double ulp = std::nextafter(std::fabs(want), std::numeric_limits<double>::infinity()) - std::fabs(want);
  return std::fabs(got - want) / ulp;
}
}  // namespace

TEST_GROUP(FmathAccuracy){};

TEST(FmathAccuracy, SinCosWithinTwoUlpOfLibmAbsolute) {
  rdv::Pcg32 r(1u, 2u);
  for (int i = 0; i < 100000; ++i) {
    const double x = r.uniform(-200.0, 200.0);
    // Absolute error bound: near the zeros a relative bound is meaningless.
    DOUBLES_EQUAL(std::sin(x), fm::sin(x), 4.5e-16);
    DOUBLES_EQUAL(std::cos(x), fm::cos(x), 4.5e-16);
  }
}

TEST(FmathAccuracy, ExpAndLogWithinTwoUlp) {
  rdv::Pcg32 r(3u, 4u);
  double worst_exp = 0, worst_log = 0;
  for (int i = 0; i < 100000; ++i) {
    const double x = r.uniform(-700.0, 700.0);
    worst_exp = std::fmax(worst_exp, ulp_error(fm::exp(x), std::exp(x)));
    const double y = std::exp(r.uniform(-700.0, 700.0));
    worst_log = std::fmax(worst_log, ulp_error(fm::log(y), std::log(y)));
  }
  CHECK_TEXT(worst_exp <= 2.0, ("exp worst ulp " + std::to_string(worst_exp)).c_str());
  CHECK_TEXT(worst_log <= 2.0, ("log worst ulp " + std::to_string(worst_log)).c_str());
}

TEST(FmathAccuracy, Atan2WithinFourUlpOfPiEverywhere) {
  rdv::Pcg32 r(5u, 6u);
  for (int i = 0; i < 100000; ++i) {
    const double y = r.uniform(-1e3, 1e3) * (i % 3 == 0 ? 1e-6 : 1.0);
    const double x = r.uniform(-1e3, 1e3);
    DOUBLES_EQUAL(std::atan2(y, x), fm::atan2(y, x), 4.5e-16 * 4);
  }
}

TEST(FmathAccuracy, FastFloatAtan2WithinTwoFloatUlpAtPi) {
  rdv::Pcg32 r(9u, 10u);
  float worst = 0.0f;
  for (int i = 0; i < 100000; ++i) {
    const float y = r.uniformf(-1e3f, 1e3f) * (i % 5 == 0 ? 1e-4f : 1.0f);
    const float x = r.uniformf(-1e3f, 1e3f);
    const double err = std::fabs(std::atan2(static_cast<double>(y), static_cast<double>(x)) -
                                 static_cast<double>(fm::atan2_fast(y, x)));
    worst = std::fmax(worst, static_cast<float>(err));
  }
  char msg[64];
  std::snprintf(msg, sizeof msg, "atan2_fast worst error %.3g rad", static_cast<double>(worst));
  CHECK_TEXT(worst < 4e-7f, msg);  // float ulp at pi is 2.4e-7: output rounding dominates
  CHECK(fm::atan2_fast(0.0f, -1.0f) == 3.14159265359f);
  CHECK(fm::atan2_fast(-0.0f, -1.0f) == -3.14159265359f);
  CHECK(fm::atan2_fast(0.0f, 0.0f) == 0.0f);
  DOUBLES_EQUAL(1.5707963, fm::atan2_fast(5.0f, 0.0f), 1e-6);
}

TEST(FmathAccuracy, FastFloatExpWithinFourFloatUlp) {
  rdv::Pcg32 r(11u, 12u);
  double worst = 0.0;
  for (int i = 0; i < 100000; ++i) {
    const float x = r.uniformf(-87.0f, 88.0f);
    const double want = std::exp(static_cast<double>(x));
    const double got = static_cast<double>(fm::expf_fast(x));
    worst = std::fmax(worst, std::fabs(got - want) / want);
  }
  char msg[64];
  std::snprintf(msg, sizeof msg, "expf_fast worst relative error %.3g", worst);
  CHECK_TEXT(worst < 4.0 * 5.97e-8, msg);  // 4 float ulp (2^-24 relative each)
  CHECK(fm::expf_fast(0.0f) == 1.0f);
  CHECK(fm::expf_fast(-100.0f) == 0.0f);
  CHECK(std::isinf(fm::expf_fast(100.0f)));
}

TEST(FmathAccuracy, SqrtIsCorrectlyRounded) {
  rdv::Pcg32 r(7u, 8u);
  for (int i = 0; i < 10000; ++i) {
    const double x = r.uniform(0.0, 1e6);
    CHECK(fm::sqrt(x) == std::sqrt(x));
  }
}

TEST_GROUP(FmathSpecialValues){};

TEST(FmathSpecialValues, C99Conventions) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK(std::isnan(fm::exp(nan)));
  CHECK(fm::exp(-inf) == 0.0);
  CHECK(fm::exp(inf) == inf);
  CHECK(fm::exp(0.0) == 1.0);
  CHECK(fm::log(1.0) == 0.0);
  CHECK(fm::log(0.0) == -inf);
  CHECK(std::isnan(fm::log(-1.0)));
  CHECK(std::isnan(fm::sin(inf)));
  CHECK(std::isnan(fm::cos(nan)));
  CHECK(fm::atan2(0.0, 1.0) == 0.0);
  DOUBLES_EQUAL(fm::kPi, fm::atan2(0.0, -1.0), 0.0);
  DOUBLES_EQUAL(-fm::kPi, fm::atan2(-0.0, -1.0), 0.0);
  DOUBLES_EQUAL(fm::kHalfPi, fm::atan2(1.0, 0.0), 0.0);
  DOUBLES_EQUAL(-fm::kHalfPi, fm::atan2(-1.0, 0.0), 0.0);
  DOUBLES_EQUAL(fm::kPi / 4, fm::atan2(inf, inf), 0.0);
  CHECK(std::isnan(fm::atan2(nan, 1.0)));
  DOUBLES_EQUAL(std::exp(-745.0), fm::exp(-745.0), 0.0);  // deep subnormal
  DOUBLES_EQUAL(std::log(4.9e-324), fm::log(4.9e-324), 1e-12);
}

TEST(FmathSpecialValues, WrapPiStaysInHalfOpenInterval) {
  for (double a = -50.0; a < 50.0; a += 0.0137) {
    const double w = fm::wrap_pi(a);
    CHECK(w > -fm::kPi && w <= fm::kPi);
    DOUBLES_EQUAL(std::sin(a), std::sin(w), 1e-12);
    DOUBLES_EQUAL(std::cos(a), std::cos(w), 1e-12);
  }
  DOUBLES_EQUAL(fm::kPi, fm::wrap_pi(-fm::kPi), 0.0);
}

TEST_GROUP(FmathDeterminism){};

// FNV-1a over the bit patterns of 120,000 results. Generated on x86-64; the aarch64 run of this
// same test under qemu is the proof that the planner's transcendentals agree bit for bit.
TEST(FmathDeterminism, GoldenHashOfResultsIsTargetIndependent) {
  std::uint64_t h = 1469598103934665603ULL;
  auto mix = [&](double v) {
    std::uint64_t u;
    std::memcpy(&u, &v, sizeof u);
    for (int k = 0; k < 8; ++k) {
      h ^= (u >> (8 * k)) & 0xffu;
      h *= 1099511628211ULL;
    }
  };
  rdv::Pcg32 q(1u, 1u);
  for (int i = 0; i < 20000; ++i) {
    const double x = q.uniform(-50.0, 50.0);
    const double y = q.uniform(-50.0, 50.0);
    mix(fm::sin(x));
    mix(fm::cos(x));
    mix(fm::exp(x * 0.2));
    mix(fm::atan2(y, x));
    mix(fm::sqrt(std::fabs(x)));
    mix(fm::log(std::fabs(y) + 1e-3));
  }
  UNSIGNED_LONGLONGS_EQUAL(0x2050b33176b41861ULL, h);
}
