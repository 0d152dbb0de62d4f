// plan/bspline.hpp — the clamped uniform B-spline basis of the path (paper Eq. 23).
// Owns: the knot vector and the S x n basis matrix, computed once by init() and then only read.
// Never: allocate, recompute the basis per path evaluation, or sample outside u in [0, 1].
#pragma once
#include <cstdint>

#include "firmware/core/capacity.hpp"
#include "firmware/core/math.hpp"
#include "firmware/core/status.hpp"

namespace rdv::plan {

// Clamped (open uniform) knot vector of n control points and degree p: p+1 zeros, the interior
// knots j/(n-p) for j = 1..n-p-1, p+1 ones, so the curve starts at the first control point and
// ends at the last. Samples are at u_k = k/(S-1), k = 0..S-1. The paper's "smoothness factor K"
// of Eq. 23 is the order, K = p + 1.
class BSplineBasis {
 public:
  // n in [2, cap::kMaxControlPoints], degree in [1, n-1], samples in [2, cap::kMaxSamples].
  // On failure the object is left not ready (samples() == 0) and evaluate() writes nothing.
  Status init(std::uint8_t control_points, std::uint8_t degree = 3, std::uint16_t samples = 64);

  // positions[k] = sum_i B_i(u_k) control[i] (Eq. 23), k = 0..samples()-1; control has
  // control_points() entries. Sums only the degree+1 basis functions that are nonzero at u_k
  // (the others are exactly zero), in increasing i.
  void evaluate(const Vec3f* control, Vec3f* positions) const;
  // The same sums one array per axis, four samples per lane group (issue 12): px[k], py[k], pz[k]
  // get the bits of evaluate()'s positions[k]. Each array needs room for samples() rounded up to
  // a multiple of four; the entries past samples() - 1 are unspecified.
  void evaluate_axes(const Vec3f* control, float* px, float* py, float* pz) const;

  // B_control(u_sample); 0 for indices out of range.
  float weight(std::uint16_t sample, std::uint8_t control) const;
  // First control point whose basis function can be nonzero at this sample; the window is
  // [first_nonzero, first_nonzero + degree].
  std::uint8_t first_nonzero(std::uint16_t sample) const;
  // Knot j of the clamped vector, j in [0, n + degree]; 0 out of range.
  float knot(std::uint8_t j) const;

  std::uint8_t control_points() const { return n_; }
  std::uint8_t degree() const { return p_; }
  std::uint16_t samples() const { return s_; }
  bool ready() const { return s_ != 0; }

 private:
  static constexpr std::size_t kMaxKnots = cap::kMaxControlPoints + cap::kMaxControlPoints;
  float w_[cap::kMaxSamples][cap::kMaxControlPoints] = {};
  std::uint8_t first_[cap::kMaxSamples] = {};
  float knots_[kMaxKnots] = {};
  // evaluate_axes for degree <= kLaneDegree: per group of four samples, the weight of window
  // entry j in each lane (w_[k][first_[k] + j]; 0 past the last sample) and whether the four
  // samples share one window (then each control point is one broadcast).
  static constexpr int kLaneDegree = 3;
  static constexpr std::size_t kGroups = (cap::kMaxSamples + 3) / 4;
  float wl_[kGroups][kLaneDegree + 1][4] = {};
  bool same_first_[kGroups] = {};
  std::uint8_t n_ = 0;
  std::uint8_t p_ = 0;
  std::uint16_t s_ = 0;
};

}  // namespace rdv::plan
