// Zero heap allocations while the obstacle tracker runs: many pings with real, false and bad
// contacts, track births and deaths, forecasts (drifting with a current belief, Eq. 18) and
// acknowledgements, all with the counter armed.
#include <cmath>
#include <cstdint>
#include <limits>

#include "firmware/core/rng.hpp"
#include "firmware/world/obstacle_tracker.hpp"
#include "tests/heap/alloc_counter.hpp"
#include "tests/world_obstacles/obstacle_scene.hpp"

#include <CppUTest/TestHarness.h>

namespace {
rdv::world::ObstacleTracker g_tracker;
rdv::world::ObstacleForecast g_out[rdv::cap::kMaxTracks];
rdv::world::CurrentField g_field;  // the belief drifting obstacles are forecast with (Eq. 18)
float g_u[4 * 4 * 2], g_v[4 * 4 * 2], g_w[4 * 4 * 2];

void init_field() {
  for (int q = 0; q < 32; ++q) {
    g_u[q] = 0.1f * static_cast<float>(q % 4);
    g_v[q] = -0.2f + 0.05f * static_cast<float>(q / 4 % 4);
    g_w[q] = 0.0f;
  }
  rdv::hal::CurrentForecastView v;
  v.u_mps = g_u;
  v.v_mps = g_v;
  v.w_mps = g_w;
  v.nx = v.ny = 4;
  v.nz = 2;
  v.spacing_xy_m = 1000.0f;
  v.spacing_z_m = 500.0f;
  LONGS_EQUAL(0, static_cast<int>(g_field.init(v)));
}
}  // namespace

TEST_GROUP(ObstacleNoHeap){};

TEST(ObstacleNoHeap, TrackingAllocatesNothing) {
  init_field();
  rdv::world::ObstacleTrackerConfig cfg;
  cfg.drift_with_current = true;  // the drift forecast's path too
  cfg.drift_sigma_per_m = 0.01f;
  LONGS_EQUAL(0, static_cast<int>(g_tracker.init(cfg, rdv::world::OperatingVolume{})));
  g_tracker.set_current(&g_field);
  rdv::Pcg32 rng(3u, 4u);
  std::size_t written = 0;
  rdv::test::alloc_counter_arm();
  for (int k = 0; k < 400; ++k) {
    const double t = k;
    const auto nav = rdv::test::nav_at(1000.0 + t, 1000.0, 100.0, 0.2f, 0.0f, rdv::test::us(t));
    rdv::hal::SonarScan s;
    s.time_us = rdv::test::us(t);
    for (int i = 0; i < 6; ++i)
      s.contacts[s.count++] =
          rdv::test::contact_for(rdv::Vec3d(1100.0 + 20.0 * i + 0.3 * t, 1000.0 + 15.0 * i, 100.0), nav, 3.0, &rng);
    s.contacts[s.count++] = {rng.uniformf(5.0f, 190.0f), rng.uniformf(-1.0f, 1.0f), 0.0f, 2.0f};  // false
    s.contacts[s.count++] = {std::numeric_limits<float>::quiet_NaN(), 0.0f, 0.0f, 1.0f};          // bad
    (void)g_tracker.update(s, nav);
    written += g_tracker.forecasts(g_out, rdv::cap::kMaxTracks);
    if (k % 50 == 0) g_tracker.acknowledge_forecasts();
  }
  (void)g_tracker.advance_to(rdv::test::us(1000.0));  // everything goes stale
  rdv::test::alloc_counter_disarm();
  LONGS_EQUAL(0, rdv::test::alloc_count());
  CHECK(written > 1000);
  LONGS_EQUAL(0, g_tracker.track_count());
}
