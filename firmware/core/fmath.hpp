// core/fmath.hpp — the transcendental functions of the firmware, written with IEEE-754 basic
// operations only (+ - * / and sqrt, each correctly rounded on every target), so that the same
// input gives the same bits on x86-64, aarch64 and Cortex-M7. libm's exp/sin/atan2 differ between
// glibc builds (FMA-dispatched variants on x86, other code on Arm, newlib on bare metal).
// Owns: exp, log, sin, cos, atan2, sqrt, hypot-free helpers in double, with float wrappers.
// Never: call libm transcendentals, depend on the rounding mode, or rely on FMA contraction
// (the build uses -ffp-contract=off).
//
// Accuracy (checked against libm in tests/core/test_fmath.cpp): a few ulp over the planner's
// domains; sin/cos reduce arguments with a three-part pi/2 (Cody-Waite), accurate for |x| < 1e5.
#pragma once
#include <cstdint>
#include <cstring>
#include <limits>

namespace rdv::fm {

inline constexpr double kPi = 3.14159265358979311600e+00;
inline constexpr double kTwoPi = 6.28318530717958623200e+00;
inline constexpr double kHalfPi = 1.57079632679489655800e+00;

namespace detail {
inline std::uint64_t bits(double x) {
  std::uint64_t u;
  std::memcpy(&u, &x, sizeof u);
  return u;
}
inline double from_bits(std::uint64_t u) {
  double x;
  std::memcpy(&x, &u, sizeof x);
  return x;
}
inline bool is_nan(double x) { return x != x; }
// Round to nearest integer, ties away from zero, with basic operations only.
inline double round_nearest(double x) {
  constexpr double kTwo52 = 4503599627370496.0;
  if (!(x < kTwo52 && x > -kTwo52)) return x;                           // already integral (or NaN)
  double r = x >= 0.0 ? (x + kTwo52) - kTwo52 : (x - kTwo52) + kTwo52;  // round-half-even
  return r;
}
// 2^k for k in [-1022, 1023], exactly.
inline double pow2i(int k) { return from_bits(static_cast<std::uint64_t>(k + 1023) << 52); }
}  // namespace detail

inline double sqrt(double x) { return __builtin_sqrt(x); }  // IEEE-754: correctly rounded everywhere

// exp: x = k ln2 + r, |r| <= ln2/2, Taylor series to r^13 (error < 1e-17 relative).
inline double exp(double x) {
  if (detail::is_nan(x)) return x;
  if (x > 709.782712893383973) return std::numeric_limits<double>::infinity();
  if (x < -745.133219101941108) return 0.0;
  constexpr double kInvLn2 = 1.44269504088896338700e+00;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;  // fdlibm split: k*kLn2Hi is exact
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  const double k = detail::round_nearest(x * kInvLn2);
  const double r = (x - k * kLn2Hi) - k * kLn2Lo;
  double p = 1.0 / 6227020800.0;  // 1/13!
  constexpr double kInvFact[13] = {1.0 / 479001600.0,
                                   1.0 / 39916800.0,
                                   1.0 / 3628800.0,
                                   1.0 / 362880.0,
                                   1.0 / 40320.0,
                                   1.0 / 5040.0,
                                   1.0 / 720.0,
                                   1.0 / 120.0,
                                   1.0 / 24.0,
                                   1.0 / 6.0,
                                   0.5,
                                   1.0,
                                   1.0};
  for (double c : kInvFact) p = p * r + c;
  int ki = static_cast<int>(k);
  // Scale in up to two steps so that results near the subnormal range stay exact-to-rounding.
  if (ki > 1023) {
    p *= detail::pow2i(1023);
    ki -= 1023;
  } else if (ki < -1021) {
    p *= detail::pow2i(-1000);
    ki += 1000;
  }
  return p * detail::pow2i(ki);
}

// log: x = m 2^e, m in [sqrt(1/2), sqrt(2)), log m = 2 atanh(s), s = (m-1)/(m+1), |s| < 0.1716.
inline double log(double x) {
  if (detail::is_nan(x)) return x;
  if (x < 0.0) return std::numeric_limits<double>::quiet_NaN();
  if (x == 0.0) return -std::numeric_limits<double>::infinity();
  if (x == std::numeric_limits<double>::infinity()) return x;
  int e = 0;
  if (x < 2.2250738585072014e-308) {  // subnormal: lift into the normal range first
    x *= 18014398509481984.0;         // 2^54
    e -= 54;
  }
  const std::uint64_t u = detail::bits(x);
  e += static_cast<int>((u >> 52) & 0x7ff) - 1023;
  double m = detail::from_bits((u & 0x000fffffffffffffULL) | 0x3ff0000000000000ULL);  // [1,2)
  if (m > 1.41421356237309514547) {
    m *= 0.5;
    e += 1;
  }
  const double s = (m - 1.0) / (m + 1.0);
  const double s2 = s * s;
  double p = 1.0 / 23.0;
  constexpr double kInvOdd[11] = {1.0 / 21.0, 1.0 / 19.0, 1.0 / 17.0, 1.0 / 15.0, 1.0 / 13.0, 1.0 / 11.0,
                                  1.0 / 9.0,  1.0 / 7.0,  1.0 / 5.0,  1.0 / 3.0,  1.0};
  for (double c : kInvOdd) p = p * s2 + c;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  const double de = static_cast<double>(e);
  return de * kLn2Hi + (2.0 * s * p + de * kLn2Lo);
}

namespace detail {
// Reduces x to r in [-pi/4, pi/4] and the quadrant q = k mod 4 (Cody-Waite, fdlibm constants).
inline double reduce_half_pi(double x, int& q) {
  constexpr double kTwoOverPi = 6.36619772367581382433e-01;
  constexpr double kPio2_1 = 1.57079632673412561417e+00;
  constexpr double kPio2_2 = 6.07710050630396597660e-11;
  constexpr double kPio2_3 = 2.02226624871116645580e-21;
  const double k = round_nearest(x * kTwoOverPi);
  const double r = ((x - k * kPio2_1) - k * kPio2_2) - k * kPio2_3;
  const double kmod = k - 4.0 * round_nearest((k - 1.5) * 0.25);  // k mod 4 in {0..3}
  q = static_cast<int>(kmod) & 3;
  return r;
}
inline double sin_poly(double r) {  // |r| <= pi/4, Taylor to r^19
  const double r2 = r * r;
  double p = -1.0 / 121645100408832000.0;  // -1/19!
  constexpr double kC[9] = {1.0 / 355687428096000.0,
                            -1.0 / 1307674368000.0,
                            1.0 / 6227020800.0,
                            -1.0 / 39916800.0,
                            1.0 / 362880.0,
                            -1.0 / 5040.0,
                            1.0 / 120.0,
                            -1.0 / 6.0,
                            1.0};
  for (double c : kC) p = p * r2 + c;
  return r * p;
}
inline double cos_poly(double r) {  // |r| <= pi/4, Taylor to r^20
  const double r2 = r * r;
  double p = 1.0 / 2432902008176640000.0;  // 1/20!
  constexpr double kC[10] = {-1.0 / 6402373705728000.0,
                             1.0 / 20922789888000.0,
                             -1.0 / 87178291200.0,
                             1.0 / 479001600.0,
                             -1.0 / 3628800.0,
                             1.0 / 40320.0,
                             -1.0 / 720.0,
                             1.0 / 24.0,
                             -0.5,
                             1.0};
  for (double c : kC) p = p * r2 + c;
  return p;
}
}  // namespace detail

inline double sin(double x) {
  if (detail::is_nan(x) || x == std::numeric_limits<double>::infinity() ||
      x == -std::numeric_limits<double>::infinity())
    return std::numeric_limits<double>::quiet_NaN();
  int q = 0;
  const double r = detail::reduce_half_pi(x, q);
  switch (q) {
    case 0: return detail::sin_poly(r);
    case 1: return detail::cos_poly(r);
    case 2: return -detail::sin_poly(r);
    default: return -detail::cos_poly(r);
  }
}

inline double cos(double x) {
  if (detail::is_nan(x) || x == std::numeric_limits<double>::infinity() ||
      x == -std::numeric_limits<double>::infinity())
    return std::numeric_limits<double>::quiet_NaN();
  int q = 0;
  const double r = detail::reduce_half_pi(x, q);
  switch (q) {
    case 0: return detail::cos_poly(r);
    case 1: return -detail::sin_poly(r);
    case 2: return -detail::cos_poly(r);
    default: return detail::sin_poly(r);
  }
}

namespace detail {
// atan of a / b for 0 <= a <= b, b > 0: reduce around tan(j pi/8), j = 0, 1, 2, so that the
// series argument |u| <= tan(pi/16) ~ 0.199; Taylor to u^27.
inline double atan_ratio(double a, double b) {
  constexpr double kTanPi8 = 4.14213562373095145475e-01;
  constexpr double kTanPi16 = 1.98912367379658006911e-01;
  constexpr double kTan3Pi16 = 6.68178637919298878539e-01;
  constexpr double kPi8 = 3.92699081698724139500e-01;
  double base = 0.0;
  double u;
  if (a <= kTanPi16 * b) {
    u = a / b;
  } else if (a <= kTan3Pi16 * b) {
    u = (a - kTanPi8 * b) / (b + kTanPi8 * a);
    base = kPi8;
  } else {
    u = (a - b) / (b + a);
    base = 2.0 * kPi8;
  }
  const double u2 = u * u;
  double p = -1.0 / 27.0;
  constexpr double kC[13] = {1.0 / 25.0,  -1.0 / 23.0, 1.0 / 21.0, -1.0 / 19.0, 1.0 / 17.0, -1.0 / 15.0, 1.0 / 13.0,
                             -1.0 / 11.0, 1.0 / 9.0,   -1.0 / 7.0, 1.0 / 5.0,   -1.0 / 3.0, 1.0};
  for (double c : kC) p = p * u2 + c;
  return base + u * p;
}
}  // namespace detail

// atan2 with the C99 conventions for signed zeros and infinities.
inline double atan2(double y, double x) {
  if (detail::is_nan(x) || detail::is_nan(y)) return std::numeric_limits<double>::quiet_NaN();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const bool yneg = detail::bits(y) >> 63;
  const bool xneg = detail::bits(x) >> 63;
  double ay = yneg ? -y : y;
  double ax = xneg ? -x : x;
  double a;  // angle in [0, pi/2] of (ax, ay)
  if (ay == 0.0) {
    a = 0.0;
  } else if (ax == 0.0) {
    a = kHalfPi;
  } else if (ax == kInf || ay == kInf) {
    a = (ax == kInf && ay == kInf) ? kHalfPi * 0.5 : (ax == kInf ? 0.0 : kHalfPi);
  } else if (ay <= ax) {
    a = detail::atan_ratio(ay, ax);
  } else {
    a = kHalfPi - detail::atan_ratio(ax, ay);
  }
  if (xneg) a = kPi - a;
  return yneg ? -a : a;
}

// Wraps an angle to (-pi, pi].
inline double wrap_pi(double a) {
  if (a > kPi || a <= -kPi) a -= kTwoPi * detail::round_nearest(a / kTwoPi);
  if (a <= -kPi) a += kTwoPi;
  if (a > kPi) a -= kTwoPi;
  return a;
}

// Fast float atan2 for hot loops (the cost function's yaw rates): Abramowitz & Stegun 4.4.49,
// |error| <= 2e-8 rad for the polynomial on [0, 1] (plus float rounding, ~1e-7 rad in all).
// Basic operations only, so it is as deterministic as the double version.
inline float atan2_fast(float y, float x) {
  const float ax = x < 0.0f ? -x : x;
  const float ay = y < 0.0f ? -y : y;
  const bool yneg = __builtin_signbit(y);
  if (ax == 0.0f && ay == 0.0f) {
    const float a = __builtin_signbit(x) ? 3.14159265359f : 0.0f;
    return yneg ? -a : a;
  }
  const bool swap = ay > ax;
  const float z = swap ? ax / ay : ay / ax;  // in [0, 1]
  const float z2 = z * z;
  float p = 0.0028662257f;
  p = p * z2 - 0.0161657367f;
  p = p * z2 + 0.0429096138f;
  p = p * z2 - 0.0752896400f;
  p = p * z2 + 0.1065626393f;
  p = p * z2 - 0.1420889944f;
  p = p * z2 + 0.1999355085f;
  p = p * z2 - 0.3333314528f;
  float a = z + z * z2 * p;
  if (swap) a = 1.57079632679f - a;
  if (__builtin_signbit(x)) a = 3.14159265359f - a;
  return yneg ? -a : a;
}

// Fast float exp for hot loops (the firefly attraction of Eq. 31, ~N^2 D calls per generation):
// x = k ln2 + r with |r| <= ln2/2, Taylor series to r^7 in float (truncation < 6e-9 relative),
// relative error a few float ulp in all. Basic operations only: deterministic on every target.
inline float expf_fast(float x) {
  if (x != x) return x;
  if (x > 88.3762626647949f) return __builtin_inff();
  if (x < -87.3365447505531f) return 0.0f;  // below the normal range: flush to zero (documented)
  constexpr float kInvLn2 = 1.44269504088896341f;
  constexpr float kLn2Hi = 0.693145751953125f;  // 16 significant bits: k * kLn2Hi exact
  constexpr float kLn2Lo = 1.42860682030941723e-6f;
  const float kf = static_cast<float>(detail::round_nearest(static_cast<double>(x * kInvLn2)));
  const float r = (x - kf * kLn2Hi) - kf * kLn2Lo;
  float p = 1.0f / 5040.0f;
  p = p * r + 1.0f / 720.0f;
  p = p * r + 1.0f / 120.0f;
  p = p * r + 1.0f / 24.0f;
  p = p * r + 1.0f / 6.0f;
  p = p * r + 0.5f;
  p = p * r + 1.0f;
  p = p * r + 1.0f;
  const int k = static_cast<int>(kf);
  std::uint32_t bits_out = static_cast<std::uint32_t>(k + 127) << 23;
  float scale;
  std::memcpy(&scale, &bits_out, sizeof scale);
  return p * scale;
}

// float interface: computed in double, rounded once, so float results match on every target.
inline float sqrtf(float x) { return __builtin_sqrtf(x); }
inline float expf(float x) { return static_cast<float>(exp(static_cast<double>(x))); }
inline float logf(float x) { return static_cast<float>(log(static_cast<double>(x))); }
inline float sinf(float x) { return static_cast<float>(sin(static_cast<double>(x))); }
inline float cosf(float x) { return static_cast<float>(cos(static_cast<double>(x))); }
inline float atan2f(float y, float x) {
  return static_cast<float>(atan2(static_cast<double>(y), static_cast<double>(x)));
}
inline float wrap_pif(float a) { return static_cast<float>(wrap_pi(static_cast<double>(a))); }

}  // namespace rdv::fm
