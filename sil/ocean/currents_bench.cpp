// bench_world_current — what a current look-up costs (a benchmark, not a test).
// Prints the median over repeated batches of: one CurrentField::sample (the planner's inner
// loop), one HADCP profile assimilation (23 cells), and one truth evaluation with 50 vortices
// (the SIL's per-sensor cost). Figures go to docs/performance-currents.md with this command.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "firmware/core/rng.hpp"
#include "firmware/world/current_field.hpp"
#include "sil/ocean/currents_grid.hpp"
#include "sil/ocean/currents_truth.hpp"

namespace {

using Clock = std::chrono::steady_clock;

template <typename F>
double median_ns_per_call(int batches, int calls, F&& f) {
  std::vector<double> per;
  for (int b = 0; b < batches; ++b) {
    const auto t0 = Clock::now();
    for (int i = 0; i < calls; ++i) f(i);
    const auto t1 = Clock::now();
    per.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / calls);
  }
  std::sort(per.begin(), per.end());
  return per[per.size() / 2];
}

rdv::world::CurrentField g_field;  // 171 KB: static, as on the vehicle
volatile float g_sink_f = 0.0f;
volatile double g_sink_d = 0.0;

}  // namespace

int main() {
  rdv::sil::VortexFieldParams params;  // defaults: 50 vortices, 3.5 km, 11 planes
  const rdv::sil::LambVortexField truth(params);
  const rdv::sil::ForecastGrid grid = rdv::sil::sample_forecast(truth, rdv::sil::default_forecast_grid(params));
  if (g_field.init(grid.view()) != rdv::Status::Ok) {
    std::fprintf(stderr, "bench_world_current: init failed\n");
    return 1;
  }
  // Random query points fixed up front, so the loop measures the look-up only.
  constexpr int kPoints = 4096;
  std::vector<float> pn(kPoints), pe(kPoints), pd(kPoints);
  rdv::Pcg32 rng = rdv::derive_rng(7, 1);
  for (int i = 0; i < kPoints; ++i) {
    pn[i] = rng.uniformf(0.0f, 3500.0f);
    pe[i] = rng.uniformf(0.0f, 3500.0f);
    pd[i] = rng.uniformf(0.0f, 1000.0f);
  }
  const double sample_ns = median_ns_per_call(31, 100000, [&](int i) {
    const int q = i & (kPoints - 1);
    g_sink_f = g_sink_f + g_field.sample(pn[q], pe[q], pd[q]).x();
  });
  const double truth_ns = median_ns_per_call(31, 2000, [&](int i) {
    const int q = i & (kPoints - 1);
    g_sink_d = g_sink_d + truth.velocity(pn[q], pe[q], pd[q]).u_mps;
  });
  const double truth_plane_ns = median_ns_per_call(31, 2000, [&](int i) {
    const int q = i & (kPoints - 1);
    g_sink_d = g_sink_d + truth.plane_velocity(0, pn[q], pe[q]).u_mps;
  });

  // One HADCP profile: 23 cells at 4 m from a vehicle mid-area at 50 m depth.
  rdv::hal::HadcpProfile prof;
  prof.beam_heading_rad = 0.7f;
  prof.depth_m = 50.0f;
  prof.count = 23;
  for (int c = 0; c < 23; ++c) {
    prof.cells[c].range_m = 4.0f * static_cast<float>(c + 2);
    prof.cells[c].vel_north_mps = 0.3f;
    prof.cells[c].vel_east_mps = -0.2f;
    prof.cells[c].correlation = 0.9f;
  }
  rdv::hal::NavEstimate nav;
  nav.valid = true;
  nav.north_m = 1700.0;
  nav.east_m = 1800.0;
  nav.depth_m = 50.0;
  rdv::hal::TimeUs t = 0;
  const double hadcp_ns = median_ns_per_call(31, 200, [&](int) {
    t += 1000000;
    prof.time_us = t;
    nav.time_us = t;
    (void)g_field.assimilate(prof, nav);
  });

  std::printf("bench_world_current (median of 31 batches; grid %d x %d x %d at %.1f m; %d vortices, %d planes)\n",
              grid.spec.nx, grid.spec.ny, grid.spec.nz, grid.spec.spacing_xy_m, params.vortex_count,
              truth.plane_count());
  std::printf("  CurrentField::sample                 %8.1f ns\n", sample_ns);
  std::printf("  CurrentField::assimilate (23 cells)  %8.1f ns\n", hadcp_ns);
  std::printf("  truth velocity (2 planes, 50 vortices) %6.1f ns\n", truth_ns);
  std::printf("  truth plane_velocity (50 vortices)   %8.1f ns\n", truth_plane_ns);
  return 0;
}
