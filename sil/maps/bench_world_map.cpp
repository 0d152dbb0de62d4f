// sil/maps/bench_world_map.cpp — benchmark (not a test): CoastMap init time on the default map
// and the cost of one clearance_m sample. Figures recorded in docs/performance-map.md.
//   bench_world_map [--map path.pgm] [--runs 11] [--samples 1000000]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "firmware/core/rng.hpp"
#include "firmware/world/coast_map.hpp"
#include "sil/maps/map_loader.hpp"

namespace {
rdv::world::CoastMap g_map;
volatile float g_sink = 0.0f;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
}  // namespace

int main(int argc, char** argv) {
  std::string path = rdv::sil::maps::default_map_path();
  int runs = 11;
  long samples = 1000000;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--map"))
      path = argv[i + 1];
    else if (!std::strcmp(argv[i], "--runs"))
      runs = std::max(1, std::atoi(argv[i + 1]));
    else if (!std::strcmp(argv[i], "--samples"))
      samples = std::max(1L, std::atol(argv[i + 1]));
  }
  auto m = rdv::sil::maps::load_map(path);
  if (!m.ok()) {
    std::fprintf(stderr, "bench_world_map: %s\n", m.error().c_str());
    return 1;
  }
  const rdv::hal::MapView view = m.value().view();
  using Clock = std::chrono::steady_clock;
  std::vector<double> init_ms;
  for (int r = 0; r < runs; ++r) {
    const auto t0 = Clock::now();
    const rdv::Status st = g_map.init(view);
    const auto t1 = Clock::now();
    if (st != rdv::Status::Ok) {
      std::fprintf(stderr, "bench_world_map: init failed: %s\n", rdv::to_string(st));
      return 1;
    }
    init_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  // Random query points over the raster plus a 5 % border (some outside), drawn up front so
  // only clearance_m is timed; 11 timed passes, median per-sample cost.
  rdv::Pcg32 rng(42u, 7u);
  std::vector<float> pn(static_cast<std::size_t>(samples)), pe(static_cast<std::size_t>(samples));
  const float span_n = g_map.north_m() - g_map.south_m(), span_e = g_map.east_m() - g_map.west_m();
  for (long i = 0; i < samples; ++i) {
    pn[i] = g_map.south_m() + rng.uniformf(-0.05f, 1.05f) * span_n;
    pe[i] = g_map.west_m() + rng.uniformf(-0.05f, 1.05f) * span_e;
  }
  std::vector<double> ns;
  for (int r = 0; r < 11; ++r) {
    float acc = 0.0f;
    const auto t0 = Clock::now();
    for (long i = 0; i < samples; ++i) acc += g_map.clearance_m(pn[i], pe[i]);
    const auto t1 = Clock::now();
    g_sink = acc;
    ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / static_cast<double>(samples));
  }
  std::printf("map %s: %u x %u cells of %g m\n", path.c_str(), g_map.rows(), g_map.cols(), g_map.cell_m());
  std::printf("distance-field init: median %.3f ms over %d runs (min %.3f, max %.3f)\n", median(init_ms), runs,
              *std::min_element(init_ms.begin(), init_ms.end()), *std::max_element(init_ms.begin(), init_ms.end()));
  std::printf("clearance_m sample: median %.2f ns over 11 passes of %ld random points (min %.2f, max %.2f)\n",
              median(ns), samples, *std::min_element(ns.begin(), ns.end()), *std::max_element(ns.begin(), ns.end()));
  return 0;
}
