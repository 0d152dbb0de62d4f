// plan/bspline.cpp — basis of the clamped B-spline, computed once in double and stored in float.
#include "firmware/plan/bspline.hpp"

#include "firmware/core/simd.hpp"

namespace rdv::plan {

Status BSplineBasis::init(std::uint8_t control_points, std::uint8_t degree, std::uint16_t samples) {
  n_ = 0;
  p_ = 0;
  s_ = 0;
  if (control_points < 2 || control_points > cap::kMaxControlPoints) return Status::OutOfRange;
  if (degree < 1 || degree >= control_points) return Status::InvalidArgument;
  if (samples < 2 || samples > cap::kMaxSamples) return Status::OutOfRange;

  const int n = control_points;
  const int p = degree;
  const int m = n + p + 1;  // number of knots
  double t[kMaxKnots] = {};
  const int interior_spans = n - p;
  for (int j = 0; j < m; ++j) {
    if (j <= p) {
      t[j] = 0.0;
    } else if (j >= n) {
      t[j] = 1.0;
    } else {
      t[j] = static_cast<double>(j - p) / static_cast<double>(interior_spans);
    }
    knots_[j] = static_cast<float>(t[j]);
  }

  for (int k = 0; k < samples; ++k) {
    for (int i = 0; i < n; ++i) w_[k][i] = 0.0f;
    const double u = static_cast<double>(k) / static_cast<double>(samples - 1);
    // Span s with t[s] <= u < t[s+1], s in [p, n-1]; u = 1 belongs to the last span so that the
    // curve ends exactly at the last control point.
    int s = n - 1;
    if (k < samples - 1) {
      s = p;
      while (s < n - 1 && u >= t[s + 1]) ++s;
    }
    // The triangular scheme of Piegl & Tiller, "The NURBS Book", A2.2: the p+1 nonzero basis
    // functions N_{s-p..s, p}(u), free of the 0/0 cases of the plain Cox-de Boor recursion.
    double left[cap::kMaxControlPoints + 1] = {};
    double right[cap::kMaxControlPoints + 1] = {};
    double nb[cap::kMaxControlPoints + 1] = {};
    nb[0] = 1.0;
    for (int j = 1; j <= p; ++j) {
      left[j] = u - t[s + 1 - j];
      right[j] = t[s + j] - u;
      double saved = 0.0;
      for (int r = 0; r < j; ++r) {
        const double temp = nb[r] / (right[r + 1] + left[j - r]);
        nb[r] = saved + right[r + 1] * temp;
        saved = left[j - r] * temp;
      }
      nb[j] = saved;
    }
    first_[k] = static_cast<std::uint8_t>(s - p);
    for (int j = 0; j <= p; ++j) w_[k][s - p + j] = static_cast<float>(nb[j]);
  }
  for (int g = 0; g * 4 < samples; ++g) {
    same_first_[g] = true;
    const int k0 = g * 4;
    for (int l = 0; l < 4; ++l) {
      const int k = k0 + l < samples ? k0 + l : samples - 1;
      if (first_[k] != first_[k0]) same_first_[g] = false;
      for (int j = 0; j <= p && j <= kLaneDegree; ++j) wl_[g][j][l] = k0 + l < samples ? w_[k][first_[k] + j] : 0.0f;
    }
  }
  n_ = control_points;
  p_ = degree;
  s_ = samples;
  return Status::Ok;
}

void BSplineBasis::evaluate(const Vec3f* control, Vec3f* positions) const {
  // x, y and z side by side in three lanes (core/simd.hpp; the fourth is 0): each lane is the
  // scalar sum 0 + b_first c_first + ... in increasing i, the same bits (issue 12).
  simd::F4 c[cap::kMaxControlPoints];
  for (std::uint8_t i = 0; i < n_; ++i) c[i] = simd::F4{control[i].x(), control[i].y(), control[i].z(), 0.0f};
  for (std::uint16_t k = 0; k < s_; ++k) {
    const int first = first_[k];
    simd::F4 acc = simd::splat(0.0f);
    for (int i = first; i <= first + p_; ++i) acc += w_[k][i] * c[i];
    positions[k] = Vec3f(acc[0], acc[1], acc[2]);
  }
}

void BSplineBasis::evaluate_axes(const Vec3f* control, float* px, float* py, float* pz) const {
  if (p_ > kLaneDegree) {  // not the planner's cubic: through evaluate(), the same bits
    Vec3f pos[cap::kMaxSamples];
    evaluate(control, pos);
    for (std::uint16_t k = 0; k < s_; ++k) {
      px[k] = pos[k].x();
      py[k] = pos[k].y();
      pz[k] = pos[k].z();
    }
    return;
  }
  // Four samples per lane group, one array per axis: lane l of each sum is evaluate()'s sum for
  // sample 4g + l, 0 + b_first c_first + ... in increasing i (the same bits).
  for (std::uint16_t g = 0; g * 4 < s_; ++g) {
    const std::uint16_t k0 = static_cast<std::uint16_t>(4 * g);
    simd::F4 ax = simd::splat(0.0f), ay = ax, az = ax;
    if (same_first_[g]) {
      const Vec3f* c = control + first_[k0];
      for (int j = 0; j <= p_; ++j) {
        const simd::F4 w = simd::load(wl_[g][j]);
        ax += w * c[j].x();
        ay += w * c[j].y();
        az += w * c[j].z();
      }
    } else {
      for (int j = 0; j <= p_; ++j) {
        simd::F4 cx, cy, cz;
        for (int l = 0; l < 4; ++l) {
          const int k = k0 + l < s_ ? k0 + l : s_ - 1;
          const Vec3f& c = control[first_[k] + j];
          cx[l] = c.x();
          cy[l] = c.y();
          cz[l] = c.z();
        }
        const simd::F4 w = simd::load(wl_[g][j]);
        ax += w * cx;
        ay += w * cy;
        az += w * cz;
      }
    }
    simd::store(px + k0, ax);
    simd::store(py + k0, ay);
    simd::store(pz + k0, az);
  }
}

float BSplineBasis::weight(std::uint16_t sample, std::uint8_t control) const {
  if (sample >= s_ || control >= n_) return 0.0f;
  return w_[sample][control];
}

std::uint8_t BSplineBasis::first_nonzero(std::uint16_t sample) const { return sample < s_ ? first_[sample] : 0; }

float BSplineBasis::knot(std::uint8_t j) const { return (s_ != 0 && j <= n_ + p_) ? knots_[j] : 0.0f; }

}  // namespace rdv::plan
