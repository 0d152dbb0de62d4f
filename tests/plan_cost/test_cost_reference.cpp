// The fast cost (firmware/plan/cost.cpp, issue 12: four-segment lanes, inline world lookups)
// against the frozen scalar reference (sil/bench/cost_reference.cpp): every evaluation bit for
// bit, on seeded worlds with islands, a varying current (strong enough in places that segments
// cannot be flown), 20 obstacles of every forecast kind, and x inside and outside [0,1]; at
// S = 17, 64 and 128, with and without each part of the world, a check_from_s, a slow vehicle and
// corridor bounds. The world lookups themselves (scalar and four-lane current samples, coast
// clearance inside and outside the raster) are compared the same way. The aarch64 preset runs
// this suite under qemu, so it holds there too.
#include <cmath>
#include <cstdint>
#include <cstring>

#include "firmware/core/rng.hpp"
#include "firmware/plan/bspline.hpp"
#include "firmware/plan/cost.hpp"
#include "firmware/world/coast_map.hpp"
#include "firmware/world/current_field.hpp"
#include "sil/bench/cost_reference.hpp"

#include <CppUTest/TestHarness.h>

using namespace rdv;
using namespace rdv::plan;

namespace {

constexpr int kSide = 350;         // 3.5 km at 10 m
constexpr int kNx = 36, kNz = 11;  // current grid: 100 m horizontally, 20 m vertically
constexpr int kObstacles = 20;

std::uint8_t g_water[kSide * kSide];
float g_u[kNx * kNx * kNz], g_v[kNx * kNx * kNz], g_w[kNx * kNx * kNz];
world::CoastMap g_coast;
world::CurrentField g_current;
world::ObstacleForecast g_obstacles[kObstacles];
BSplineBasis g_basis;
RendezvousCost g_fast;
sil::bench::ReferenceCost g_ref;
TrajectoryHistory g_hist_fast, g_hist_ref;

std::uint32_t bits(float v) {
  std::uint32_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

// Islands: discs of random radius; the rest is water.
void make_coast(Pcg32& rng) {
  for (auto& c : g_water) c = 255;
  for (int i = 0; i < 40; ++i) {
    const float cr = rng.uniform01f() * kSide, cc = rng.uniform01f() * kSide, rad = 2.0f + 10.0f * rng.uniform01f();
    for (int r = 0; r < kSide; ++r)
      for (int c = 0; c < kSide; ++c)
        if ((r - cr) * (r - cr) + (c - cc) * (c - cc) < rad * rad) g_water[r * kSide + c] = 0;
  }
  hal::MapView view;
  view.water = g_water;
  view.rows = kSide;
  view.cols = kSide;
  view.cell_m = 10.0f;
  view.origin_north_m = 3500.0;
  view.origin_east_m = 0.0;
  CHECK(g_coast.init(view) == Status::Ok);
}

// A smooth field of a few random waves, with a band of 3 m/s (faster than the vehicle).
void make_current(Pcg32& rng) {
  const float a = rng.uniform01f() * 6.0f, b = rng.uniform01f() * 6.0f, c = rng.uniform01f() * 6.0f;
  for (int k = 0; k < kNz; ++k)
    for (int j = 0; j < kNx; ++j)
      for (int i = 0; i < kNx; ++i) {
        const int q = (k * kNx + j) * kNx + i;
        const float fi = static_cast<float>(i) * 0.21f, fj = static_cast<float>(j) * 0.17f;
        g_u[q] = 0.9f * fm::sinf(fi + a) * fm::cosf(fj + b) + (j > 20 && j < 24 ? 3.0f : 0.0f);
        g_v[q] = 0.7f * fm::cosf(fi - c) + 0.2f * static_cast<float>(k) / kNz;
        g_w[q] = 0.01f * fm::sinf(fj + c);
      }
  hal::CurrentForecastView view;
  view.u_mps = g_u;
  view.v_mps = g_v;
  view.w_mps = g_w;
  view.nx = kNx;
  view.ny = kNx;
  view.nz = kNz;
  view.spacing_xy_m = 100.0f;
  view.spacing_z_m = 20.0f;
  view.origin_depth_m = 0.0f;
  CHECK(g_current.init(view) == Status::Ok);
}

// Obstacles along the leg: quasi-static, moving, with velocity and acceleration uncertainty, a
// short horizon, and one whose boundary shrinks (which turns the culling's shortcut off).
void make_obstacles(Pcg32& rng, const Vec3f& a, const Vec3f& b) {
  for (int o = 0; o < kObstacles; ++o) {
    world::ObstacleForecast& ob = g_obstacles[o];
    ob = world::ObstacleForecast{};
    const float f = rng.uniform01f();
    ob.position_m =
        a + (b - a) * f + Vec3f(rng.normalf(0.0f, 150.0f), rng.normalf(0.0f, 150.0f), rng.normalf(0.0f, 20.0f));
    ob.radius_m = 5.0f + 20.0f * rng.uniform01f();
    ob.sigma0_m = 2.0f + 5.0f * rng.uniform01f();
    ob.t0_s = rng.uniform01f() * 50.0f;
    if (o % 2 == 1) ob.velocity_mps = Vec3f(rng.normalf(0.0f, 0.3f), rng.normalf(0.0f, 0.3f), 0.0f);
    if (o % 3 == 0) ob.sigma_growth_m2_per_s = 0.44f;
    if (o % 4 == 1) ob.sigma_v_mps = 0.02f;
    if (o % 5 == 2) ob.accel_psd_m2_per_s3 = 1e-5f;
    if (o % 7 == 3) ob.horizon_s = 300.0f;
    if (o == 11) ob.sigma_growth_m2_per_s = -0.01f;
  }
}

void expect_same(const CostBreakdown& f, const CostBreakdown& r) {
  const float ff[] = {f.total,
                      f.time,
                      f.surge,
                      f.sway,
                      f.pitch,
                      f.yaw_rate,
                      f.time_window,
                      f.collision,
                      f.terminal,
                      f.violation,
                      f.tf_s,
                      f.length_m,
                      f.min_coast_clearance_m,
                      f.min_obstacle_clearance_m};
  const float rr[] = {r.total,
                      r.time,
                      r.surge,
                      r.sway,
                      r.pitch,
                      r.yaw_rate,
                      r.time_window,
                      r.collision,
                      r.terminal,
                      r.violation,
                      r.tf_s,
                      r.length_m,
                      r.min_coast_clearance_m,
                      r.min_obstacle_clearance_m};
  for (std::size_t i = 0; i < sizeof ff / sizeof ff[0]; ++i) UNSIGNED_LONGS_EQUAL(bits(rr[i]), bits(ff[i]));
  UNSIGNED_LONGS_EQUAL(r.unflyable_segments, f.unflyable_segments);
  CHECK_EQUAL(r.feasible, f.feasible);
}

void expect_same(const TrajectoryHistory& f, const TrajectoryHistory& r) {
  UNSIGNED_LONGS_EQUAL(r.samples, f.samples);
  for (std::uint16_t k = 0; k < r.samples; ++k) {
    const float ff[] = {f.t_s[k],       f.u_mps[k],   f.v_mps[k],   f.w_mps[k],
                        f.theta_rad[k], f.psi_rad[k], f.r_radps[k], f.ground_speed_mps[k]};
    const float rr[] = {r.t_s[k],       r.u_mps[k],   r.v_mps[k],   r.w_mps[k],
                        r.theta_rad[k], r.psi_rad[k], r.r_radps[k], r.ground_speed_mps[k]};
    for (std::size_t i = 0; i < sizeof ff / sizeof ff[0]; ++i) UNSIGNED_LONGS_EQUAL(bits(rr[i]), bits(ff[i]));
    for (int a = 0; a < 3; ++a) {
      UNSIGNED_LONGS_EQUAL(bits(r.position_m[k][a]), bits(f.position_m[k][a]));
      UNSIGNED_LONGS_EQUAL(bits(r.current_mps[k][a]), bits(f.current_mps[k][a]));
    }
  }
}

// One world variant: configure both costs the same way and compare n_x evaluations of each kind.
// Returns how many of the x were feasible (so a caller can see the set is not all-infeasible).
int compare_variant(Pcg32& rng, const PlanProblem& problem, const VehicleLimits& limits, const WorldView& world,
                    int n_x) {
  CHECK(g_fast.configure(g_basis, problem, limits, CostWeights{}, world) == Status::Ok);
  CHECK(g_ref.configure(g_basis, problem, limits, CostWeights{}, world) == Status::Ok);
  // The straight start-goal line as x: near-feasible candidates are small perturbations of it.
  Vec3f line[7];
  for (int i = 0; i < 7; ++i)
    line[i] = problem.start_m + (problem.goal_m - problem.start_m) * (static_cast<float>(i) / 6.0f);
  float x_line[15];
  g_fast.normalise(line, x_line);
  int feasible = 0;
  for (int r = 0; r < n_x; ++r) {
    float x[15];
    const int kind = r % 3;  // random in [0,1], near the line, partly outside [0,1]
    for (int d = 0; d < 15; ++d) {
      const float u = rng.uniform01f();
      x[d] = kind == 0 ? u : (kind == 1 ? x_line[d] + 0.02f * (u - 0.5f) : 1.6f * u - 0.3f);
    }
    float vf = 0.0f, vr = 0.0f;
    const float jf = g_fast.evaluate(x, 15, vf), jr = g_ref.evaluate(x, 15, vr);
    UNSIGNED_LONGS_EQUAL(bits(jr), bits(jf));
    UNSIGNED_LONGS_EQUAL(bits(vr), bits(vf));
    const CostBreakdown bf = g_fast.evaluate_detailed(x), br = g_ref.evaluate_detailed(x);
    expect_same(bf, br);
    feasible += br.feasible ? 1 : 0;
    if (r % 8 == 0) {
      expect_same(g_fast.evaluate_detailed(x, &g_hist_fast), g_ref.evaluate_detailed(x, &g_hist_ref));
      expect_same(g_hist_fast, g_hist_ref);
      Vec3f ctrl[7];
      g_fast.control_points(x, ctrl);
      expect_same(g_fast.evaluate_controls(ctrl), g_ref.evaluate_controls(ctrl));
    }
  }
  return feasible;
}

}  // namespace

TEST_GROUP(CostReference){};

TEST(CostReference, WorldLookupsGiveTheReferenceBits) {
  Pcg32 rng = derive_rng(1207u, 1u);
  make_coast(rng);
  make_current(rng);
  for (int q = 0; q < 4000; ++q) {
    // Inside, just outside and far outside the raster and the current grid.
    const float n = 5000.0f * rng.uniform01f() - 750.0f, e = 5000.0f * rng.uniform01f() - 750.0f;
    const float d = 300.0f * rng.uniform01f() - 50.0f;
    UNSIGNED_LONGS_EQUAL(bits(sil::bench::reference_coast_clearance_m(g_coast, n, e)), bits(g_coast.clearance_m(n, e)));
    const Vec3f r = sil::bench::reference_current_sample(g_current, n, e, d), f = g_current.sample(n, e, d);
    for (int a = 0; a < 3; ++a) UNSIGNED_LONGS_EQUAL(bits(r[a]), bits(f[a]));
  }
  for (int q = 0; q < 1000; ++q) {
    float n[4], e[4], d[4];
    for (int l = 0; l < 4; ++l) {
      n[l] = 5000.0f * rng.uniform01f() - 750.0f;
      e[l] = 5000.0f * rng.uniform01f() - 750.0f;
      d[l] = 300.0f * rng.uniform01f() - 50.0f;
    }
    if (q == 7) n[2] = NAN;  // a non-finite lane takes the scalar path (zero current, no clearance)
    if (q == 8) e[0] = -0.0f, n[0] = 0.0f;
    simd::F4 u, v, w;
    g_current.sample4(simd::load(n), simd::load(e), simd::load(d), u, v, w);
    const simd::F4 clear = g_coast.clearance4(simd::load(n), simd::load(e));
    for (int l = 0; l < 4; ++l) {
      UNSIGNED_LONGS_EQUAL(bits(sil::bench::reference_coast_clearance_m(g_coast, n[l], e[l])), bits(clear[l]));
      const Vec3f r = sil::bench::reference_current_sample(g_current, n[l], e[l], d[l]);
      UNSIGNED_LONGS_EQUAL(bits(r.x()), bits(u[l]));
      UNSIGNED_LONGS_EQUAL(bits(r.y()), bits(v[l]));
      UNSIGNED_LONGS_EQUAL(bits(r.z()), bits(w[l]));
    }
  }
}

TEST(CostReference, EveryEvaluationGivesTheReferenceBits) {
  Pcg32 rng = derive_rng(1207u, 2u);
  make_coast(rng);
  make_current(rng);
  int feasible = 0, evaluated = 0;
  for (std::uint16_t samples : {std::uint16_t{17}, std::uint16_t{64}, std::uint16_t{128}}) {
    CHECK(g_basis.init(7, 3, samples) == Status::Ok);
    for (int inst = 0; inst < 3; ++inst) {
      PlanProblem p;
      p.start_m = Vec3f(300.0f + 600.0f * rng.uniform01f(), 300.0f + 2900.0f * rng.uniform01f(), 50.0f);
      p.goal_m = Vec3f(2600.0f + 600.0f * rng.uniform01f(), 300.0f + 2900.0f * rng.uniform01f(), 120.0f);
      p.volume_max_m = Vec3f(3500.0f, 3500.0f, 200.0f);
      p.time_to_go_s = (p.goal_m - p.start_m).norm() / 2.5f * 1.15f;
      p.t0_s = 20.0f;
      make_obstacles(rng, p.start_m, p.goal_m);
      WorldView full;
      full.coast = &g_coast;
      full.current = &g_current;
      full.obstacles = g_obstacles;
      full.obstacle_count = kObstacles;
      for (int variant = 0; variant < 6; ++variant) {
        PlanProblem pv = p;
        VehicleLimits lv;
        WorldView wv = full;
        if (variant == 1) wv.current = nullptr;
        if (variant == 2) wv.coast = nullptr, wv.obstacle_count = 0;
        if (variant == 3) pv.check_from_s = p.time_to_go_s / 3.0f;
        if (variant == 4) lv.speed_mps = 0.6f;  // slower than the current: unflyable segments
        if (variant == 5) pv.bounds = SearchBounds::Corridor;
        feasible += compare_variant(rng, pv, lv, wv, 48);
        evaluated += 48;
      }
    }
  }
  CHECK(feasible > 0);  // the set reaches the feasible side too
  CHECK(feasible < evaluated);
}
