// sil/maps/kmeans.cpp — k-means++ seeding and Lloyd iterations (paper Eq. 15).
#include "sil/maps/kmeans.hpp"

#include <algorithm>
#include <limits>

#include "firmware/core/rng.hpp"

namespace rdv::sil::maps {

bool parse_water_rule(const std::string& name, WaterRule& out) {
  if (name == "blue-over-red") {
    out = WaterRule::BlueOverRed;
    return true;
  }
  if (name == "bluest") {
    out = WaterRule::Bluest;
    return true;
  }
  return false;
}

const char* to_string(WaterRule r) { return r == WaterRule::BlueOverRed ? "blue-over-red" : "bluest"; }

namespace {
double dist2(const double* a, const double* b) {
  const double d0 = a[0] - b[0], d1 = a[1] - b[1], d2 = a[2] - b[2];
  return d0 * d0 + d1 * d1 + d2 * d2;
}
}  // namespace

std::string kmeans_segment(const RgbImage& image, const KmeansOptions& opt, KmeansResult& out) {
  const std::size_t n = static_cast<std::size_t>(image.width) * image.height;
  if (n == 0 || image.rgb.size() != 3 * n) return "empty image or pixel count mismatch";
  if (opt.k < 1 || opt.k > 32) return "k must be in 1..32";
  if (static_cast<std::size_t>(opt.k) > n) return "k exceeds the number of pixels";
  if (opt.max_iterations < 1) return "max iterations must be >= 1";
  const std::size_t k = static_cast<std::size_t>(opt.k);
  std::vector<double> x(3 * n);
  for (std::size_t i = 0; i < 3 * n; ++i) x[i] = image.rgb[i];

  // k-means++ (Arthur & Vassilvitskii 2007): first centre uniform, each next one drawn with
  // probability proportional to the squared distance to the nearest centre chosen so far.
  rdv::Pcg32 rng(opt.seed, 0x6b6d65616e73ULL);  // stream "kmeans"
  std::vector<double> mu(3 * k);
  std::vector<double> d2(n, std::numeric_limits<double>::infinity());
  std::size_t first = rng.bounded(static_cast<std::uint32_t>(n));
  for (int c = 0; c < 3; ++c) mu[c] = x[3 * first + c];
  for (std::size_t j = 1; j < k; ++j) {
    double total = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double d = dist2(&x[3 * i], &mu[3 * (j - 1)]);
      if (d < d2[i]) d2[i] = d;
      total += d2[i];
    }
    std::size_t pick = n - 1;
    if (total > 0.0) {
      double r = rng.uniform01() * total;
      for (std::size_t i = 0; i < n; ++i) {
        r -= d2[i];
        if (r < 0.0) {
          pick = i;
          break;
        }
      }
    } else {
      pick = rng.bounded(static_cast<std::uint32_t>(n));  // all pixels identical
    }
    for (int c = 0; c < 3; ++c) mu[3 * j + c] = x[3 * pick + c];
  }

  // Lloyd: assign each pixel to its nearest mean (ties to the lower index), recompute means,
  // until no assignment changes (Eq. 15 cannot decrease further) or max_iterations.
  out = KmeansResult{};
  out.label.assign(n, 0);
  std::vector<std::uint8_t> prev(n, 0xff);
  std::vector<double> sum(3 * k);
  out.count.assign(k, 0);
  for (int it = 0; it < opt.max_iterations; ++it) {
    bool changed = false;
    for (std::size_t i = 0; i < n; ++i) {
      std::size_t best = 0;
      double bd = dist2(&x[3 * i], &mu[0]);
      for (std::size_t j = 1; j < k; ++j) {
        const double d = dist2(&x[3 * i], &mu[3 * j]);
        if (d < bd) {
          bd = d;
          best = j;
        }
      }
      out.label[i] = static_cast<std::uint8_t>(best);
      if (out.label[i] != prev[i]) changed = true;
    }
    out.iterations = it + 1;
    std::fill(sum.begin(), sum.end(), 0.0);
    std::fill(out.count.begin(), out.count.end(), 0);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t j = out.label[i];
      for (int c = 0; c < 3; ++c) sum[3 * j + c] += x[3 * i + c];
      ++out.count[j];
    }
    for (std::size_t j = 0; j < k; ++j) {
      if (out.count[j] == 0) {
        // Empty cluster: restart it at the pixel farthest from its current mean.
        std::size_t far = 0;
        double fd = -1.0;
        for (std::size_t i = 0; i < n; ++i) {
          const double d = dist2(&x[3 * i], &mu[3 * out.label[i]]);
          if (d > fd) {
            fd = d;
            far = i;
          }
        }
        for (int c = 0; c < 3; ++c) mu[3 * j + c] = x[3 * far + c];
        changed = true;
        continue;
      }
      for (int c = 0; c < 3; ++c) mu[3 * j + c] = sum[3 * j + c] / static_cast<double>(out.count[j]);
    }
    if (!changed) {
      out.converged = true;
      break;
    }
    prev = out.label;
  }
  out.centre_rgb = mu;
  out.objective = 0.0;
  for (std::size_t i = 0; i < n; ++i) out.objective += dist2(&x[3 * i], &mu[3 * out.label[i]]);

  out.cluster_is_water.assign(k, false);
  if (opt.rule == WaterRule::BlueOverRed) {
    for (std::size_t j = 0; j < k; ++j) out.cluster_is_water[j] = mu[3 * j + 2] > mu[3 * j + 0];
  } else {
    std::size_t best = 0;
    for (std::size_t j = 1; j < k; ++j) {
      if (mu[3 * j + 2] - mu[3 * j] > mu[3 * best + 2] - mu[3 * best]) best = j;
    }
    out.cluster_is_water[best] = true;
  }
  out.water.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) out.water[i] = out.cluster_is_water[out.label[i]] ? 1u : 0u;
  return {};
}

}  // namespace rdv::sil::maps
