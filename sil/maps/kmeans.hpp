// sil/maps/kmeans.hpp — water/land segmentation of a colour map image by k-means (paper Eq. 15).
// Host-only. Owns: Lloyd's k-means on RGB pixels with k-means++ seeding from rdv::Pcg32, and the
// rule that names the water clusters. Never: uses <random> or an unseeded generator (a seed
// gives the same mask on every machine).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "sil/maps/png_io.hpp"

namespace rdv::sil::maps {

// Which clusters are water.
//   BlueOverRed: every cluster whose mean blue exceeds its mean red (sea is blue, land in a
//                satellite or chart image is green/brown/grey/white: blue <= red there).
//   Bluest:      only the cluster with the largest (mean blue - mean red).
enum class WaterRule { BlueOverRed, Bluest };
bool parse_water_rule(const std::string& name, WaterRule& out);
const char* to_string(WaterRule r);

struct KmeansOptions {
  int k = 3;
  std::uint64_t seed = 1;
  int max_iterations = 100;
  WaterRule rule = WaterRule::BlueOverRed;
};

struct KmeansResult {
  std::vector<std::uint8_t> label;  // per pixel, 0..k-1
  std::vector<double> centre_rgb;   // k x 3 cluster means
  std::vector<std::size_t> count;   // pixels per cluster
  std::vector<bool> cluster_is_water;
  std::vector<std::uint8_t> water;  // per pixel: 1 = water
  int iterations = 0;               // Lloyd iterations run
  bool converged = false;           // no assignment changed in the last iteration
  double objective = 0.0;           // Eq. 15 with squared norms: sum |x - mu|^2
};

// k-means over the pixels of `image` (RGB in 0..255). k in 1..32 and at most the pixel count;
// returns "" or the reason the options are rejected.
std::string kmeans_segment(const RgbImage& image, const KmeansOptions& opt, KmeansResult& out);

}  // namespace rdv::sil::maps
