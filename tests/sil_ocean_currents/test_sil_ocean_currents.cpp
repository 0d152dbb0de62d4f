// The SIL's truth current field (Lamb vortices, paper Eq. 19-22) and the forecast grid made from
// it, against analytic results and plain reference code written here. Host-only (sil/).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "firmware/core/fmath.hpp"
#include "firmware/core/rng.hpp"
#include "firmware/world/current_field.hpp"
#include "sil/ocean/currents_forecast.hpp"
#include "sil/ocean/currents_grid.hpp"
#include "sil/ocean/currents_truth.hpp"

#include <CppUTest/TestHarness.h>

using rdv::sil::CurrentVelocity;
using rdv::sil::LambVortexField;
using rdv::sil::Vortex;
using rdv::sil::VortexFieldParams;

namespace {

using rdv::fm::kPi;

// Textbook Lamb-Oseen vortex (Eq. 20 with x = north, y = east), written independently.
void reference_lamb(const Vortex& v, double x, double y, double& u, double& w) {
  const double r2 = (x - v.north_m) * (x - v.north_m) + (y - v.east_m) * (y - v.east_m);
  const double k = v.strength_m2ps / (2.0 * kPi * r2) * (1.0 - std::exp(-r2 / (v.radius_m * v.radius_m)));
  u = -k * (y - v.east_m);
  w = k * (x - v.north_m);
}

double hspeed(const CurrentVelocity& c) { return std::sqrt(c.u_mps * c.u_mps + c.v_mps * c.v_mps); }

// One vortex in a field with one layer (two identical planes).
LambVortexField single(const Vortex& v, double gamma = 0.01) {
  VortexFieldParams p;
  p.layers = 1;
  p.gamma = gamma;
  return LambVortexField(p, {{v}, {v}});
}

const VortexFieldParams kDefault{};

// The default field is costly to build (peak search): built once, before the tests run (so
// CppUTest's leak check does not see its memory).
const LambVortexField g_default(kDefault);
LambVortexField g_drifting = g_default;  // a copy, advanced in time by the HADCP test
const LambVortexField& default_field() { return g_default; }

}  // namespace

// ------------------------------------------------------------------------------------------------
TEST_GROUP(LambVortexProfile){};

TEST(LambVortexProfile, ZeroAtTheCentre) {
  const Vortex v{1000.0, 2000.0, 150.0, 900.0};
  const CurrentVelocity c = single(v).velocity(1000.0, 2000.0, 0.0);
  DOUBLES_EQUAL(0.0, c.u_mps, 0.0);
  DOUBLES_EQUAL(0.0, c.v_mps, 0.0);
  // Near the centre the speed grows linearly: solid-body rotation at G / (2 pi l^2).
  const CurrentVelocity n = single(v).velocity(1000.01, 2000.0, 0.0);
  DOUBLES_EQUAL(900.0 / (2.0 * kPi * 150.0 * 150.0) * 0.01, n.v_mps, 1e-12);
}

TEST(LambVortexProfile, PeakSpeedAtR1p1209L) {
  // Independent root of 1 + 2 s = exp(s) by bisection.
  double lo = 0.5, hi = 3.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    ((std::exp(mid) - 1.0 - 2.0 * mid) < 0.0 ? lo : hi) = mid;
  }
  const double a = std::sqrt(lo);
  DOUBLES_EQUAL(1.1209, a, 5e-5);
  DOUBLES_EQUAL(a, rdv::sil::lamb_peak_radius_factor(), 1e-12);
  DOUBLES_EQUAL((1.0 - std::exp(-a * a)) / a, rdv::sil::lamb_peak_speed_factor(), 1e-12);
  // Scan the model's speed along a ray: the maximum sits at 1.1209 l.
  const double l = 237.0;
  const Vortex v{0.0, 0.0, l, 1500.0};
  const LambVortexField f = single(v);
  double best = 0.0, best_r = 0.0;
  for (int i = 1; i <= 30000; ++i) {
    const double r = l * i * 1e-4;  // 0 .. 3 l
    const double s = hspeed(f.velocity(r * 0.6, r * 0.8, 0.0));
    if (s > best) {
      best = s;
      best_r = r;
    }
  }
  DOUBLES_EQUAL(1.1209, best_r / l, 2e-4);
  DOUBLES_EQUAL(1500.0 / (2.0 * kPi * l) * rdv::sil::lamb_peak_speed_factor(), best, 1e-9);
}

TEST(LambVortexProfile, MatchesTheFormulaAndTurnsClockwiseForPositiveG) {
  const Vortex v{500.0, -300.0, 180.0, -700.0};
  const LambVortexField f = single(v, 0.02);
  rdv::Pcg32 rng(3u, 9u);
  for (int i = 0; i < 500; ++i) {
    const double x = rng.uniform(-500.0, 1500.0), y = rng.uniform(-1300.0, 700.0);
    double u, w;
    reference_lamb(v, x, y, u, w);
    const CurrentVelocity c = f.velocity(x, y, 0.0);
    DOUBLES_EQUAL(u, c.u_mps, 1e-12 + 1e-9 * std::fabs(u));
    DOUBLES_EQUAL(w, c.v_mps, 1e-12 + 1e-9 * std::fabs(w));
    // Eq. 21 (covariance l^2 I in the exponent, prefactor 1/(2 pi l)), scaled by gamma.
    const double r2 = (x - v.north_m) * (x - v.north_m) + (y - v.east_m) * (y - v.east_m);
    const double wz =
        0.02 * v.strength_m2ps / (2.0 * kPi * v.radius_m) * std::exp(-r2 / (2.0 * v.radius_m * v.radius_m));
    DOUBLES_EQUAL(wz, c.w_mps, 1e-15 + 1e-9 * std::fabs(wz));
  }
  // G > 0: a point north of the centre moves east, a point east of it moves south (clockwise
  // seen from above, north up).
  const LambVortexField pos = single(Vortex{0.0, 0.0, 100.0, 500.0});
  CHECK(pos.velocity(100.0, 0.0, 0.0).v_mps > 0.0);
  CHECK(pos.velocity(0.0, 100.0, 0.0).u_mps < 0.0);
  // Far away it is a point vortex: speed G / (2 pi r).
  DOUBLES_EQUAL(500.0 / (2.0 * kPi * 5000.0), hspeed(pos.velocity(3000.0, 4000.0, 0.0)), 1e-12);
}

// ------------------------------------------------------------------------------------------------
TEST_GROUP(VortexFieldPhysics){};

TEST(VortexFieldPhysics, HorizontalFlowIsDivergenceFree) {
  const LambVortexField& f = default_field();
  rdv::Pcg32 rng(5u, 1u);
  const double h = 0.05;
  double max_rel = 0.0, max_curl = 0.0;
  for (int i = 0; i < 300; ++i) {
    const double x = rng.uniform(0.0, 3500.0), y = rng.uniform(0.0, 3500.0);
    const int k = static_cast<int>(rng.bounded(11));
    const CurrentVelocity xp = f.plane_velocity(k, x + h, y), xm = f.plane_velocity(k, x - h, y);
    const CurrentVelocity yp = f.plane_velocity(k, x, y + h), ym = f.plane_velocity(k, x, y - h);
    const double dudx = (xp.u_mps - xm.u_mps) / (2 * h), dvdy = (yp.v_mps - ym.v_mps) / (2 * h);
    const double dudy = (yp.u_mps - ym.u_mps) / (2 * h), dvdx = (xp.v_mps - xm.v_mps) / (2 * h);
    const double scale = std::fabs(dudx) + std::fabs(dvdy) + std::fabs(dudy) + std::fabs(dvdx);
    max_rel = std::fmax(max_rel, std::fabs(dudx + dvdy) / scale);
    max_curl = std::fmax(max_curl, std::fabs(dvdx - dudy));
  }
  std::printf("\n  divergence / |grad|: max %.2e over 300 points\n", max_rel);
  CHECK(max_rel < 1e-6);
  CHECK(max_curl > 1e-4);  // not vacuous: the flow does rotate (vorticity, Eq. 19)
}

TEST(VortexFieldPhysics, PeakSpeedEqualsTheParameter) {
  // Independent brute force over a 10 m lattice, every plane, on a smaller field.
  VortexFieldParams p;
  p.vortex_count = 15;
  p.north_size_m = 1500.0;
  p.east_size_m = 2000.0;
  p.north_min_m = -700.0;
  p.radius_min_m = 120.0;
  p.radius_max_m = 300.0;
  p.layers = 3;
  p.depth_m = 300.0;
  p.peak_speed_mps = 0.8;
  p.seed = 77;
  const LambVortexField f(p);
  double best = 0.0;
  for (int k = 0; k < f.plane_count(); ++k)
    for (int a = 0; a <= 150; ++a)
      for (int b = 0; b <= 200; ++b) best = std::fmax(best, hspeed(f.plane_velocity(k, -700.0 + 10.0 * a, 10.0 * b)));
  std::printf("\n  peak 0.8 m/s asked; brute force on a 10 m lattice finds %.5f\n", best);
  CHECK(best <= 0.8 * (1.0 + 1e-9));
  CHECK(best >= 0.8 * 0.99);
  DOUBLES_EQUAL(0.8, f.measure_peak_speed(), 1e-9);
  // The default field on a 25 m lattice.
  const LambVortexField& d = default_field();
  double dbest = 0.0;
  for (int k = 0; k < d.plane_count(); ++k)
    for (int a = 0; a <= 140; ++a)
      for (int b = 0; b <= 140; ++b) dbest = std::fmax(dbest, hspeed(d.plane_velocity(k, 25.0 * a, 25.0 * b)));
  std::printf("  default field: 1.0 m/s asked; 25 m lattice finds %.5f\n", dbest);
  CHECK(dbest <= 1.0 + 1e-9);
  CHECK(dbest >= 0.97);
}

TEST(VortexFieldPhysics, StrengthScalesLinearlyWithPeak) {
  VortexFieldParams p;
  p.vortex_count = 10;
  p.layers = 2;
  p.seed = 5;
  VortexFieldParams q = p;
  q.peak_speed_mps = 2.5;
  const LambVortexField a(p), b(q);
  DOUBLES_EQUAL(2.5 * a.strength_scale(), b.strength_scale(), 1e-9 * b.strength_scale());
  const CurrentVelocity ca = a.velocity(1234.0, 2345.0, 321.0), cb = b.velocity(1234.0, 2345.0, 321.0);
  DOUBLES_EQUAL(2.5 * ca.u_mps, cb.u_mps, 1e-9);
  DOUBLES_EQUAL(2.5 * ca.v_mps, cb.v_mps, 1e-9);
  DOUBLES_EQUAL(2.5 * ca.w_mps, cb.w_mps, 1e-12);
}

TEST(VortexFieldPhysics, VerticalComponentIsGammaScaledAndSmall) {
  VortexFieldParams p;
  p.vortex_count = 10;
  p.layers = 2;
  p.seed = 5;
  VortexFieldParams q = p;
  q.gamma = 0.0;
  const LambVortexField a(p), b(q);
  DOUBLES_EQUAL(0.0, b.velocity(1000.0, 1000.0, 100.0).w_mps, 0.0);
  double wmax = 0.0;
  for (int i = 0; i <= 70; ++i)
    for (int j = 0; j <= 70; ++j) wmax = std::fmax(wmax, std::fabs(a.velocity(50.0 * i, 50.0 * j, 0.0).w_mps));
  // |w| <= gamma * sum |G| / (2 pi l) with peak 1 m/s: a few centimetres per second.
  CHECK(wmax > 1e-4);
  CHECK(wmax < 0.05);
}

TEST(VortexFieldPhysics, DepthPlanesAreRecursiveNoiseAndInterpolateLinearly) {
  const LambVortexField& f = default_field();
  UNSIGNED_LONGS_EQUAL(11, f.plane_count());
  DOUBLES_EQUAL(600.0, f.plane_depth_m(6), 1e-12);
  // Neighbouring planes are alike, far planes less so: the relative RMS difference grows with
  // plane distance (a random walk in the vortex parameters).
  auto rel_diff = [&](int k0, int k1) {
    double num = 0.0, den = 0.0;
    for (int i = 0; i < 30; ++i)
      for (int j = 0; j < 30; ++j) {
        const CurrentVelocity a = f.plane_velocity(k0, 60.0 + 115.0 * i, 60.0 + 115.0 * j);
        const CurrentVelocity b = f.plane_velocity(k1, 60.0 + 115.0 * i, 60.0 + 115.0 * j);
        num += (a.u_mps - b.u_mps) * (a.u_mps - b.u_mps) + (a.v_mps - b.v_mps) * (a.v_mps - b.v_mps);
        den += a.u_mps * a.u_mps + a.v_mps * a.v_mps;
      }
    return std::sqrt(num / den);
  };
  const double d1 = rel_diff(0, 1), d10 = rel_diff(0, 10);
  std::printf("\n  relative RMS difference: plane 0 vs 1 %.3f, plane 0 vs 10 %.3f\n", d1, d10);
  CHECK(d1 > 0.01 && d1 < 0.5);
  CHECK(d10 > d1);
  // Plane k is plane k-1 plus noise: vortex by vortex.
  for (std::size_t i = 0; i < f.plane(0).size(); ++i) CHECK(f.plane(1)[i].north_m != f.plane(0)[i].north_m);
  // Linear in depth between planes, clamped outside [0, depth].
  const CurrentVelocity a = f.velocity(1700.0, 900.0, 300.0), b = f.velocity(1700.0, 900.0, 400.0);
  const CurrentVelocity m = f.velocity(1700.0, 900.0, 330.0);
  DOUBLES_EQUAL(0.7 * a.u_mps + 0.3 * b.u_mps, m.u_mps, 1e-12);
  DOUBLES_EQUAL(0.7 * a.v_mps + 0.3 * b.v_mps, m.v_mps, 1e-12);
  DOUBLES_EQUAL(f.velocity(1700.0, 900.0, 1000.0).u_mps, f.velocity(1700.0, 900.0, 5000.0).u_mps, 0.0);
  DOUBLES_EQUAL(f.velocity(1700.0, 900.0, 0.0).v_mps, f.velocity(1700.0, 900.0, -10.0).v_mps, 0.0);
}

// ------------------------------------------------------------------------------------------------
TEST_GROUP(VortexFieldDeterminism){};

TEST(VortexFieldDeterminism, SameSeedSameFieldDifferentSeedDiffers) {
  VortexFieldParams p;
  p.seed = 42;
  p.layers = 3;
  VortexFieldParams q = p;
  q.seed = 43;
  LambVortexField a(p), b(p), c(q);
  a.advance_to(100.0);
  b.advance_to(100.0);
  c.advance_to(100.0);
  rdv::Pcg32 rng(1u, 1u);
  int differ = 0;
  for (int i = 0; i < 100; ++i) {
    const double x = rng.uniform(0.0, 3500.0), y = rng.uniform(0.0, 3500.0), z = rng.uniform(0.0, 1000.0);
    const CurrentVelocity va = a.velocity(x, y, z), vb = b.velocity(x, y, z), vc = c.velocity(x, y, z);
    DOUBLES_EQUAL(va.u_mps, vb.u_mps, 0.0);
    DOUBLES_EQUAL(va.v_mps, vb.v_mps, 0.0);
    DOUBLES_EQUAL(va.w_mps, vb.w_mps, 0.0);
    if (std::fabs(va.u_mps - vc.u_mps) > 1e-3) ++differ;
  }
  CHECK(differ > 90);
}

TEST(VortexFieldDeterminism, GoingBackInTimeReplays) {
  VortexFieldParams p;
  p.layers = 2;
  LambVortexField a(p), b(p);
  a.advance_to(40.0);
  a.advance_to(8.0);
  LONGS_EQUAL(2, a.steps_applied());
  a.advance_to(40.0);
  b.advance_to(40.0);
  LONGS_EQUAL(10, b.steps_applied());
  for (std::size_t i = 0; i < a.plane(2).size(); ++i) {
    DOUBLES_EQUAL(b.plane(2)[i].north_m, a.plane(2)[i].north_m, 0.0);
    DOUBLES_EQUAL(b.plane(2)[i].strength_m2ps, a.plane(2)[i].strength_m2ps, 0.0);
  }
}

// ------------------------------------------------------------------------------------------------
TEST_GROUP(VortexFieldEvolution){};

TEST(VortexFieldEvolution, ChangesEveryUpdatePeriodAndNotBetween) {
  VortexFieldParams p;
  p.layers = 2;
  LambVortexField f(p);
  auto snap = [&]() {
    std::vector<double> s;
    for (int i = 0; i < 12; ++i)
      for (int j = 0; j < 12; ++j) {
        const CurrentVelocity c = f.velocity(150.0 + 290.0 * i, 150.0 + 290.0 * j, 50.0);
        s.push_back(c.u_mps);
        s.push_back(c.v_mps);
      }
    return s;
  };
  auto diff = [](const std::vector<double>& a, const std::vector<double>& b) {
    double m = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) m = std::fmax(m, std::fabs(a[i] - b[i]));
    return m;
  };
  const auto t0 = snap();
  f.advance_to(3.99);
  LONGS_EQUAL(0, f.steps_applied());
  DOUBLES_EQUAL(0.0, diff(t0, snap()), 0.0);
  f.advance_to(4.0);
  LONGS_EQUAL(1, f.steps_applied());
  const auto t4 = snap();
  const double d4 = diff(t0, t4);
  CHECK(d4 > 1e-4);
  f.advance_to(7.9);
  DOUBLES_EQUAL(0.0, diff(t4, snap()), 0.0);
  f.advance_to(8.0);
  CHECK(diff(t4, snap()) > 1e-4);
  // Eq. 22 is a random walk: over a mission (1800 s, 450 steps) the field changes much more
  // than in one step, roughly as sqrt(steps).
  f.advance_to(1800.0);
  LONGS_EQUAL(450, f.steps_applied());
  const double d1800 = diff(t0, snap());
  std::printf("\n  max change of the sampled field: one step %.4f m/s, 450 steps %.4f m/s\n", d4, d1800);
  CHECK(d1800 > 5.0 * d4);
}

TEST(VortexFieldEvolution, RejectsBadParameters) {
  VortexFieldParams p;
  p.peak_speed_mps = -1.0;
  bool thrown = false;
  try {
    LambVortexField f(p);
  } catch (const std::invalid_argument&) {
    thrown = true;
  }
  CHECK(thrown);
  thrown = false;
  VortexFieldParams q;
  q.layers = 1;
  q.vortex_count = 3;
  LambVortexField g(q);
  try {
    g.advance_to(std::nan(""));
  } catch (const std::invalid_argument&) {
    thrown = true;
  }
  CHECK(thrown);
}

// ------------------------------------------------------------------------------------------------
namespace {

// Plain trilinear interpolation in double on the ForecastGrid arrays (independent of firmware).
void reference_trilinear(const rdv::sil::ForecastGrid& g, double n, double e, double d, double& u, double& v) {
  const auto& s = g.spec;
  auto axis = [](double x, double o, double h, int cnt, int& i0, double& t) {
    double f = (x - o) / h;
    f = std::fmin(std::fmax(f, 0.0), cnt - 1.0);
    i0 = std::min(static_cast<int>(std::floor(f)), cnt - 2);
    t = f - i0;
  };
  int i, j, k;
  double ti, tj, tk;
  axis(n, s.origin_north_m, s.spacing_xy_m, s.nx, i, ti);
  axis(e, s.origin_east_m, s.spacing_xy_m, s.ny, j, tj);
  axis(d, s.origin_depth_m, s.spacing_z_m, s.nz, k, tk);
  u = v = 0.0;
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      for (int c = 0; c < 2; ++c) {
        const double wgt = (a ? ti : 1 - ti) * (b ? tj : 1 - tj) * (c ? tk : 1 - tk);
        const std::size_t q = g.index(i + a, j + b, k + c);
        u += wgt * g.u_mps[q];
        v += wgt * g.v_mps[q];
      }
}

rdv::world::CurrentField g_field;  // 665 KB: static

}  // namespace

TEST_GROUP(ForecastGrid){};

TEST(ForecastGrid, DefaultGridFitsTheCapacities) {
  const rdv::sil::ForecastGridSpec s = rdv::sil::default_forecast_grid(kDefault);
  LONGS_EQUAL(36, s.nx);
  LONGS_EQUAL(36, s.ny);
  LONGS_EQUAL(11, s.nz);
  DOUBLES_EQUAL(100.0, s.spacing_xy_m, 1e-12);
  DOUBLES_EQUAL(100.0, s.spacing_z_m, 1e-12);
  VortexFieldParams wide = kDefault;
  wide.north_size_m = 7000.0;
  wide.east_size_m = 3500.0;
  // Beyond 100 m at 36 nodes: the finest the capacity allows, not below 100 m.
  const rdv::sil::ForecastGridSpec w = rdv::sil::default_forecast_grid(wide);
  LONGS_EQUAL(71, w.nx);
  LONGS_EQUAL(36, w.ny);
  DOUBLES_EQUAL(100.0, w.spacing_xy_m, 1e-12);
  VortexFieldParams chart = kDefault;  // a 35 km chart: 500 m (1 km before the capacity was raised)
  chart.north_size_m = chart.east_size_m = 35000.0;
  const rdv::sil::ForecastGridSpec c = rdv::sil::default_forecast_grid(chart);
  LONGS_EQUAL(71, c.nx);
  LONGS_EQUAL(71, c.ny);
  DOUBLES_EQUAL(500.0, c.spacing_xy_m, 1e-12);
  const rdv::sil::ForecastGridSpec coarse = rdv::sil::default_forecast_grid(chart, 1000.0);
  LONGS_EQUAL(36, coarse.nx);
  DOUBLES_EQUAL(1000.0, coarse.spacing_xy_m, 1e-12);
  bool too_fine = false;
  try {
    (void)rdv::sil::default_forecast_grid(chart, 400.0);
  } catch (const std::invalid_argument&) {
    too_fine = true;
  }
  CHECK(too_fine);
  rdv::sil::ForecastGridSpec big = s;
  big.nx = static_cast<int>(rdv::cap::kCurrentMaxNodesXY) + 1;
  bool thrown = false;
  try {
    (void)rdv::sil::sample_forecast(default_field(), big);
  } catch (const std::invalid_argument&) {
    thrown = true;
  }
  CHECK(thrown);
}

// The documented bound (docs/ocean-currents.md): with the default field and the default
// 100 m x 100 m x 100 m grid, trilinear interpolation of the node values is within 0.02 m/s RMS
// (2 % of the peak speed; measured 0.010) and 0.5 m/s at worst (measured 0.34, next to a vortex
// core) of direct summation over the 50 vortices.
TEST(ForecastGrid, InterpolationErrorAgainstDirectSummation) {
  const LambVortexField& f = default_field();
  const rdv::sil::ForecastGrid g = rdv::sil::sample_forecast(f, rdv::sil::default_forecast_grid(kDefault));
  rdv::Pcg32 rng(2024u, 7u);
  double se = 0.0, ss = 0.0, emax = 0.0;
  constexpr int kPoints = 4000;
  for (int p = 0; p < kPoints; ++p) {
    const double n = rng.uniform(0.0, 3500.0), e = rng.uniform(0.0, 3500.0), d = rng.uniform(0.0, 1000.0);
    double u, v;
    reference_trilinear(g, n, e, d, u, v);
    const CurrentVelocity t = f.velocity(n, e, d);
    const double err2 = (u - t.u_mps) * (u - t.u_mps) + (v - t.v_mps) * (v - t.v_mps);
    se += err2;
    ss += t.u_mps * t.u_mps + t.v_mps * t.v_mps;
    emax = std::fmax(emax, std::sqrt(err2));
  }
  const double rms = std::sqrt(se / kPoints), rms_speed = std::sqrt(ss / kPoints);
  std::printf("\n  grid 36x36x11 @100 m: RMS error %.4f m/s (RMS speed %.3f m/s, %.1f %%), max %.4f m/s\n", rms,
              rms_speed, 100.0 * rms / rms_speed, emax);
  CHECK(rms < 0.02);
  CHECK(emax < 0.5);
  // At the nodes the grid holds the truth (to float rounding).
  double u, v;
  reference_trilinear(g, 1200.0, 800.0, 300.0, u, v);
  DOUBLES_EQUAL(f.velocity(1200.0, 800.0, 300.0).u_mps, u, 1e-6);
}

TEST(ForecastGrid, EndToEndTruthToFirmwareSample) {
  const LambVortexField& f = default_field();
  const rdv::sil::ForecastGrid g = rdv::sil::sample_forecast(f, rdv::sil::default_forecast_grid(kDefault));
  CHECK(g_field.init(g.view()) == rdv::Status::Ok);
  rdv::Pcg32 rng(99u, 1u);
  double se = 0.0;
  constexpr int kPoints = 2000;
  for (int p = 0; p < kPoints; ++p) {
    const double n = rng.uniform(0.0, 3500.0), e = rng.uniform(0.0, 3500.0), d = rng.uniform(0.0, 1000.0);
    const rdv::Vec3f s = g_field.sample(static_cast<float>(n), static_cast<float>(e), static_cast<float>(d));
    double u, v;
    reference_trilinear(g, n, e, d, u, v);
    DOUBLES_EQUAL(u, s.x(), 2e-5);  // the firmware's float trilinear equals the reference
    DOUBLES_EQUAL(v, s.y(), 2e-5);
    const CurrentVelocity t = f.velocity(n, e, d);
    se += (s.x() - t.u_mps) * (s.x() - t.u_mps) + (s.y() - t.v_mps) * (s.y() - t.v_mps);
  }
  CHECK(std::sqrt(se / kPoints) < 0.02);
  // Node values reach the firmware unchanged.
  const rdv::Vec3f node = g_field.node(7, 20, 4);
  const CurrentVelocity t = f.velocity(700.0, 2000.0, 400.0);
  DOUBLES_EQUAL(t.u_mps, node.x(), 1e-6);
  DOUBLES_EQUAL(t.v_mps, node.y(), 1e-6);
  DOUBLES_EQUAL(t.w_mps, node.z(), 1e-7);
}

TEST(ForecastGrid, HadcpPullsTheStaleForecastTowardTheDriftedTruth) {
  // Forecast made at t = 0, truth drifted for 1800 s (Eq. 22); the vehicle measures the truth.
  LambVortexField& truth = g_drifting;
  truth.advance_to(0.0);
  const rdv::sil::ForecastGrid g = rdv::sil::sample_forecast(truth, rdv::sil::default_forecast_grid(kDefault));
  truth.advance_to(1800.0);
  CHECK(g_field.init(g.view()) == rdv::Status::Ok);
  const double vn = 1500.0, ve = 1900.0, depth = 200.0;
  auto err_near = [&]() {
    double s = 0.0;
    for (int c = 0; c < 20; ++c) {
      const double r = 10.0 + 5.0 * c, n = vn + r * std::cos(1.0), e = ve + r * std::sin(1.0);
      const rdv::Vec3f est = g_field.sample(static_cast<float>(n), static_cast<float>(e), static_cast<float>(depth));
      const CurrentVelocity t = truth.velocity(n, e, depth);
      s += (est.x() - t.u_mps) * (est.x() - t.u_mps) + (est.y() - t.v_mps) * (est.y() - t.v_mps);
    }
    return std::sqrt(s / 20.0);
  };
  const double before = err_near();
  const rdv::Vec3f far_before = g_field.node(30, 3, 2);
  for (int k = 0; k < 5; ++k) {
    rdv::hal::NavEstimate nav;
    nav.valid = true;
    nav.time_us = 1000000u * (k + 1);
    nav.north_m = vn;
    nav.east_m = ve;
    nav.depth_m = depth;
    rdv::hal::HadcpProfile p;
    p.time_us = nav.time_us;
    p.beam_heading_rad = 1.0f;
    p.depth_m = static_cast<float>(depth);
    p.count = 23;
    for (int c = 0; c < 23; ++c) {
      const double r = 8.0 + 4.0 * c;
      const CurrentVelocity t = truth.velocity(vn + r * std::cos(1.0), ve + r * std::sin(1.0), depth);
      p.cells[c] =
          rdv::hal::HadcpCell{static_cast<float>(r), static_cast<float>(t.u_mps), static_cast<float>(t.v_mps), 0.95f};
    }
    CHECK(g_field.assimilate(p, nav) == rdv::Status::Ok);
  }
  const double after = err_near();
  std::printf("\n  HADCP: RMS error along the beam %.4f -> %.4f m/s after 5 profiles\n", before, after);
  CHECK(before > 0.02);
  CHECK(after < 0.3 * before);
  const rdv::Vec3f far_after = g_field.node(30, 3, 2);
  DOUBLES_EQUAL(far_before.x(), far_after.x(), 0.0);
  DOUBLES_EQUAL(far_before.y(), far_after.y(), 0.0);
}

// ------------------------------------------------------------------------------------------------
namespace {
std::string tmp_path(const char* name) { return std::string(RDV_TEST_TMP_DIR) + "/" + name; }
void write_text(const std::string& path, const std::string& text) { std::ofstream(path) << text; }
bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }
}  // namespace

TEST_GROUP(ForecastFile){};

TEST(ForecastFile, RoundTripIsExact) {
  VortexFieldParams p;
  p.vortex_count = 8;
  p.layers = 2;
  const LambVortexField f(p);
  rdv::sil::ForecastGridSpec s = rdv::sil::default_forecast_grid(p);
  s.nx = 12;
  s.ny = 9;
  const rdv::sil::ForecastGrid g = rdv::sil::sample_forecast(f, s);
  std::string err;
  const std::string path = tmp_path("forecast_roundtrip.csv");
  CHECK(rdv::sil::write_forecast_csv(path, g, err));
  rdv::sil::ForecastGrid r;
  CHECK_TEXT(rdv::sil::load_forecast_csv(path, r, err), err.c_str());
  LONGS_EQUAL(12, r.spec.nx);
  LONGS_EQUAL(9, r.spec.ny);
  LONGS_EQUAL(3, r.spec.nz);
  DOUBLES_EQUAL(s.spacing_xy_m, r.spec.spacing_xy_m, 1e-9);
  for (std::size_t q = 0; q < g.u_mps.size(); ++q) {
    DOUBLES_EQUAL(g.u_mps[q], r.u_mps[q], 0.0);
    DOUBLES_EQUAL(g.v_mps[q], r.v_mps[q], 0.0);
    DOUBLES_EQUAL(g.w_mps[q], r.w_mps[q], 0.0);
  }
  CHECK(g_field.init(r.view()) == rdv::Status::Ok);
}

TEST(ForecastFile, MalformedFilesAreRefusedWithFileLineAndReason) {
  const std::string head =
      "rdv-current-forecast,1\nnx,ny,nz,spacing_xy_m,spacing_z_m,origin_north_m,origin_east_m,"
      "origin_depth_m,valid_at_s\n";
  const std::string nodes = "i,j,k,u_mps,v_mps,w_mps\n0,0,0,0.1,0.2,0\n1,0,0,0.1,0.2,0\n0,1,0,0.1,0.2,0\n";
  struct Case {
    const char* name;
    std::string text;
    const char* reason;
  };
  const Case cases[] = {
      {"bad_magic.csv", "hello,1\n", "expected 'rdv-current-forecast,1'"},
      {"bad_version.csv", "rdv-current-forecast,2\n", "unsupported format version"},
      {"missing_node.csv", head + "2,2,1,100,100,0,0,0,0\n" + nodes, "1 of 4 nodes missing"},
      {"duplicate.csv", head + "2,2,1,100,100,0,0,0,0\n" + nodes + "0,0,0,1,1,1\n", "given twice"},
      {"nan.csv", head + "2,2,1,100,100,0,0,0,0\n" + nodes + "1,1,0,nan,0,0\n", "velocity not finite"},
      {"too_big.csv", head + "72,2,1,100,100,0,0,0,0\n", "kCurrentMaxNodesXY"},
      {"spacing.csv", head + "2,2,1,0,100,0,0,0,0\n", "spacing_xy_m"},
      {"index.csv", head + "2,2,1,100,100,0,0,0,0\n" + nodes + "2,0,0,0,0,0\n", "node index outside the grid"},
      {"short.csv", head, "file ends before the node table"},
  };
  for (const Case& c : cases) {
    const std::string path = tmp_path(c.name);
    write_text(path, c.text);
    rdv::sil::ForecastGrid g;
    std::string err;
    CHECK_FALSE_TEXT(rdv::sil::load_forecast_csv(path, g, err), c.name);
    CHECK_TEXT(contains(err, path + ":"), err.c_str());
    CHECK_TEXT(contains(err, c.reason), err.c_str());
  }
  // The line number points at the offending line (line 8: the NaN node).
  rdv::sil::ForecastGrid g;
  std::string err;
  CHECK_FALSE(rdv::sil::load_forecast_csv(tmp_path("nan.csv"), g, err));
  CHECK_TEXT(contains(err, "nan.csv:8:"), err.c_str());
  CHECK_FALSE(rdv::sil::load_forecast_csv(tmp_path("does_not_exist.csv"), g, err));
  CHECK_TEXT(contains(err, "cannot open"), err.c_str());
}

// ------------------------------------------------------------------------------------------------
// A forecast with error (sil/ocean/currents_forecast.hpp; docs/ocean-currents.md "A forecast with
// error"): the truth's vortices perturbed, sampled on the grid, calibrated to the asked-for RMS.
TEST_GROUP(ForecastError){};

namespace {
bool same_grid(const rdv::sil::ForecastGrid& a, const rdv::sil::ForecastGrid& b) {
  return a.u_mps == b.u_mps && a.v_mps == b.v_mps && a.w_mps == b.w_mps && a.valid_at_us == b.valid_at_us;
}

// Horizontal RMS of grid - truth at random points of the mission's volume (a different sampling
// from the calibration's lattice), the grid read by this file's own trilinear.
double independent_rms(const rdv::sil::ForecastGrid& g, const LambVortexField& f, double depth_m) {
  rdv::Pcg32 rng(77u, 3u);
  double se = 0.0;
  constexpr int kPoints = 6000;
  for (int p = 0; p < kPoints; ++p) {
    const double n = rng.uniform(0.0, 3500.0), e = rng.uniform(0.0, 3500.0), d = rng.uniform(0.0, depth_m);
    double u, v;
    reference_trilinear(g, n, e, d, u, v);
    const CurrentVelocity t = f.velocity(n, e, d);
    se += (u - t.u_mps) * (u - t.u_mps) + (v - t.v_mps) * (v - t.v_mps);
  }
  return std::sqrt(se / kPoints);
}
}  // namespace

TEST(ForecastError, ZeroIsTheTruthSampledBitForBit) {
  const auto spec = rdv::sil::default_forecast_grid(kDefault);
  const rdv::sil::ErrorForecast f = rdv::sil::make_error_forecast(default_field(), spec, 0.0, {});
  CHECK(same_grid(rdv::sil::sample_forecast(default_field(), spec), f.grid));
  DOUBLES_EQUAL(0.0, f.amplitude, 0.0);
  CHECK(f.measured_rms_mps > 0.0 && f.measured_rms_mps < 0.02);  // the grid's interpolation error alone
}

TEST(ForecastError, MeasuredRmsMatchesTheAskedForError) {
  const auto spec = rdv::sil::default_forecast_grid(kDefault);
  for (const double target : {0.05, 0.15, 0.3}) {
    for (const double depth : {200.0, 1000.0}) {
      rdv::sil::ForecastErrorVolume vol;
      vol.depth_max_m = depth;
      const rdv::sil::ErrorForecast f = rdv::sil::make_error_forecast(default_field(), spec, target, vol);
      const double indep = independent_rms(f.grid, default_field(), depth);
      std::printf(
          "\n  forecast error %.2f m/s over 0-%.0f m: calibrated %.4f (amplitude %.3f), independent %.4f m/s "
          "(truth RMS speed %.3f m/s)",
          target, depth, f.measured_rms_mps, f.amplitude, indep, f.truth_rms_speed_mps);
      DOUBLES_EQUAL(target, f.measured_rms_mps, std::fmax(0.01 * target, 0.001));
      DOUBLES_EQUAL(target, indep, 0.1 * target);  // another sampling of the same volume agrees
      DOUBLES_EQUAL(f.measured_rms_mps, rdv::sil::forecast_rms_error(f.grid, default_field(), vol), 0.0);
    }
  }
}

TEST(ForecastError, DeterministicAndTheTruthUntouched) {
  const auto spec = rdv::sil::default_forecast_grid(kDefault);
  const rdv::sil::ErrorForecast a = rdv::sil::make_error_forecast(default_field(), spec, 0.15, {});
  const rdv::sil::ErrorForecast b = rdv::sil::make_error_forecast(default_field(), spec, 0.15, {});
  CHECK(same_grid(a.grid, b.grid));
  CHECK_FALSE(same_grid(a.grid, rdv::sil::sample_forecast(default_field(), spec)));
  // A new truth from the same seed is the one the forecast was made from: its draws are its own.
  const LambVortexField again(kDefault);
  CHECK(same_grid(rdv::sil::sample_forecast(again, spec), rdv::sil::sample_forecast(default_field(), spec)));
  VortexFieldParams other = kDefault;
  other.seed = 2;
  const LambVortexField f2(other);
  const rdv::sil::ErrorForecast c = rdv::sil::make_error_forecast(f2, spec, 0.15, {});
  CHECK(c.amplitude != a.amplitude);
}

TEST(ForecastError, AnErrorBelowTheGridsOwnIsRefusedNamingTheField) {
  const auto spec = rdv::sil::default_forecast_grid(kDefault);
  for (const double bad : {0.001, -0.1, std::nan("")}) {
    try {
      (void)rdv::sil::make_error_forecast(default_field(), spec, bad, {});
      FAIL("accepted");
    } catch (const std::invalid_argument& e) {
      CHECK_TEXT(contains(e.what(), "currents.forecast_error_rms_mps"), e.what());
    }
  }
}
