// core/simd.hpp — four float lanes for the planner's hot loops (issue 12,
// docs/performance-planner.md): GCC vector extensions, which become SSE2 on x86-64, NEON on
// aarch64 and plain scalar code on the Cortex-M7 (no vector unit; GCC lowers them lane by lane).
// Owns: the lane types and the few operations the cost needs that are not C++ operators.
// Never: anything but IEEE-exact per-lane operations. +, -, *, / and sqrt are correctly rounded in
// every lane, so a lane gives the bits of the scalar expression written in the same order
// (-ffp-contract=off keeps a * b + c from becoming an FMA here too); no reciprocal or rsqrt
// estimates, no horizontal sums (a sum over lanes would change the order of a sequential sum).
#pragma once
#include <cstdint>

#if defined(__aarch64__)
#include <arm_neon.h>
#endif

namespace rdv::simd {

constexpr int kLanes = 4;
typedef float F4 __attribute__((vector_size(16)));         // NOLINT(modernize-use-using): GCC attribute
typedef std::int32_t I4 __attribute__((vector_size(16)));  // NOLINT(modernize-use-using): lane masks, indices

inline F4 splat(float v) { return F4{v, v, v, v}; }
inline I4 splat_i(std::int32_t v) { return I4{v, v, v, v}; }
inline F4 load(const float* p) {  // four consecutive floats, any alignment
  F4 v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
inline void store(float* p, F4 v) {
  for (int l = 0; l < kLanes; ++l) p[l] = v[l];
}

// Correctly rounded square root of every lane (sqrtps, fsqrt.4s, or the scalar sqrtf).
inline F4 sqrt(F4 v) {
#if defined(__SSE2__)
  return __builtin_ia32_sqrtps(v);
#elif defined(__aarch64__)
  return vsqrtq_f32(v);
#else
  return F4{__builtin_sqrtf(v[0]), __builtin_sqrtf(v[1]), __builtin_sqrtf(v[2]), __builtin_sqrtf(v[3])};
#endif
}

// |v| by clearing the sign bit: the bits of std::fabs.
inline F4 abs(F4 v) {
  const I4 bits = reinterpret_cast<I4>(v) & splat_i(0x7fffffff);  // a vector cast reinterprets the bits
  return reinterpret_cast<F4>(bits);
}

// Lane masks (all ones = true) and the lane-wise choice m ? a : b.
inline F4 select(I4 m, F4 a, F4 b) { return m ? a : b; }
inline bool any(I4 m) { return (m[0] | m[1] | m[2] | m[3]) != 0; }
// Bit l set where lane l of the mask is true (movmskps on SSE2): loops over the few true lanes.
inline unsigned bits(I4 m) {
#if defined(__SSE2__)
  return static_cast<unsigned>(__builtin_ia32_movmskps(reinterpret_cast<F4>(m)));
#else
  return (m[0] != 0 ? 1u : 0u) | (m[1] != 0 ? 2u : 0u) | (m[2] != 0 ? 4u : 0u) | (m[3] != 0 ? 8u : 0u);
#endif
}

// Integer truncation of each lane (cvttps2dq, fcvtzs); the caller keeps lanes within int32.
inline I4 trunc_i(F4 v) { return __builtin_convertvector(v, I4); }
inline F4 to_f(I4 v) { return __builtin_convertvector(v, F4); }

}  // namespace rdv::simd
