// Obstacle truth (paper Eq. 16-18 as fixed in docs/ocean-obstacles.md): determinism per seed, the
// quasi-static centre and its growing uncertainty, the random walk's step statistics, and the
// dynamic drift against a reference integration written here.
#include <cmath>
#include <stdexcept>
#include <vector>

#include "firmware/core/fmath.hpp"
#include "sil/ocean/obstacles_truth.hpp"

#include <CppUTest/TestHarness.h>

using rdv::Vec3d;
using rdv::sil::ObstacleKind;
using rdv::sil::ObstacleTruth;
using rdv::sil::ObstacleTruthParams;

namespace {

ObstacleTruthParams params(ObstacleKind k, int count, std::uint64_t seed) {
  ObstacleTruthParams p;
  p.kind = k;
  p.count = count;
  p.seed = seed;
  return p;
}

std::vector<ObstacleTruthParams> all_kinds(std::uint64_t seed) {
  return {params(ObstacleKind::QuasiStatic, 5, seed), params(ObstacleKind::Moving, 5, seed),
          params(ObstacleKind::Dynamic, 5, seed)};
}

Vec3d swirl(double n, double e, double) {  // a smooth non-uniform test current
  return Vec3d(0.2 + 0.3 * std::sin(e / 400.0), -0.1 + 0.25 * std::cos(n / 300.0), 0.0);
}

bool identical(const ObstacleTruth& a, const ObstacleTruth& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].position_m != b[i].position_m || a[i].radius_m != b[i].radius_m || a[i].sigma_m != b[i].sigma_m)
      return false;
  return true;
}

}  // namespace

TEST_GROUP(ObstacleTruthDeterminism){};

TEST(ObstacleTruthDeterminism, SameSeedSameWorldOtherSeedDiffers) {
  ObstacleTruth a(all_kinds(7)), b(all_kinds(7)), c(all_kinds(8));
  CHECK(identical(a, b));
  CHECK(!identical(a, c));
  for (int k = 0; k < 300; ++k) {
    a.advance(1.0, swirl);
    b.advance(1.0, swirl);
    c.advance(1.0, swirl);
  }
  CHECK(identical(a, b));
  CHECK(!identical(a, c));
  // Kinds drawn from one seed use different streams.
  CHECK(a[0].nominal_radius_m != a[5].nominal_radius_m);
}

TEST(ObstacleTruthDeterminism, EventKindsDoNotDependOnHowTimeIsChunked) {
  ObstacleTruth a({params(ObstacleKind::QuasiStatic, 4, 3), params(ObstacleKind::Moving, 4, 3)});
  ObstacleTruth b({params(ObstacleKind::QuasiStatic, 4, 3), params(ObstacleKind::Moving, 4, 3)});
  a.advance(401.0);
  for (int k = 0; k < 401; ++k) b.advance(1.0);
  CHECK(identical(a, b));
  LONGS_EQUAL(100, a[0].steps);  // events at 4, 8, ..., 400 s
}

TEST(ObstacleTruthDeterminism, BadParametersThrow) {
  ObstacleTruthParams p;
  p.radius_min_m = -1.0;
  CHECK_THROWS(std::invalid_argument, ObstacleTruth{p});
  p = ObstacleTruthParams{};
  p.step_period_s = 0.0;
  CHECK_THROWS(std::invalid_argument, ObstacleTruth{p});
  p = ObstacleTruthParams{};
  p.north_max_m = -5.0;
  CHECK_THROWS(std::invalid_argument, ObstacleTruth{p});
  p = params(ObstacleKind::Dynamic, 1, 1);
  p.drift_sigma_per_m = -0.01;  // Eq. 18's radius update cannot shrink the boundary
  CHECK_THROWS(std::invalid_argument, ObstacleTruth{p});
  p.drift_sigma_per_m = std::nan("");
  CHECK_THROWS(std::invalid_argument, ObstacleTruth{p});
  p = params(ObstacleKind::Moving, 1, 1);
  p.drift_sigma_per_m = 0.01;  // the dynamic kind's only
  CHECK_THROWS(std::invalid_argument, ObstacleTruth{p});
  ObstacleTruth t(ObstacleTruthParams{});
  CHECK_THROWS(std::invalid_argument, t.advance(-1.0));
}

TEST_GROUP(ObstacleTruthQuasiStatic){};

TEST(ObstacleTruthQuasiStatic, PlacedAlongTheLegClearOfStartAndDestination) {
  ObstacleTruthParams p = params(ObstacleKind::QuasiStatic, 300, 11);
  p.depth_sigma_m = 0.0;
  ObstacleTruth t(p);
  const Vec3d leg = (p.destination_m - p.start_m).normalized();
  const Vec3d across = Vec3d(-leg.y(), leg.x(), 0.0).normalized();
  double sum2 = 0.0;
  for (const auto& o : t.obstacles()) {
    const double clear = o.nominal_radius_m + 2.0 * o.sigma0_m + p.keep_clear_m;
    CHECK((o.position_m - p.start_m).norm() >= clear);
    CHECK((o.position_m - p.destination_m).norm() >= clear);
    CHECK(o.nominal_radius_m >= p.radius_min_m && o.nominal_radius_m <= p.radius_max_m);
    CHECK(o.sigma0_m >= 0.0 && o.sigma0_m <= p.sigma0_max_m);  // Eq. 16: U(0, sigma2)
    const double off = (o.position_m - p.start_m).dot(across);
    sum2 += off * off;
    DOUBLES_EQUAL(p.start_m.z(), o.position_m.z(), 1e-9);
  }
  const double sd = std::sqrt(sum2 / 300.0);  // the N(0, sigma1) offset across the leg
  DOUBLES_EQUAL(p.lateral_sigma_m, sd, 0.12 * p.lateral_sigma_m);
}

TEST(ObstacleTruthQuasiStatic, CentreFixedWhileUncertaintyGrowsLinearly) {
  ObstacleTruthParams p = params(ObstacleKind::QuasiStatic, 50, 5);
  p.radius_min_m = 40.0;
  p.radius_max_m = 60.0;
  p.sigma_rate_mps = 0.005;
  ObstacleTruth t(p);
  const auto c0 = t.positions();
  std::vector<double> s0;
  for (const auto& o : t.obstacles()) s0.push_back(o.sigma0_m);
  double zsum = 0.0, z2sum = 0.0;
  long n = 0;
  for (int k = 1; k <= 250; ++k) {
    t.advance(4.0);
    const double time = 4.0 * k;
    for (std::size_t i = 0; i < t.size(); ++i) {
      const auto& o = t[i];
      CHECK(o.position_m == c0[i]);
      DOUBLES_EQUAL(s0[i] + p.sigma_rate_mps * time, o.sigma_m, 1e-9);
      DOUBLES_EQUAL(o.nominal_radius_m + 2.0 * o.sigma_m, o.boundary_m(), 1e-12);
      CHECK(o.radius_m <= o.boundary_m() + 1e-9);
      CHECK(o.radius_m >= 0.5 * o.nominal_radius_m);
      const double z = (o.radius_m - o.nominal_radius_m) / o.sigma_m;
      zsum += z;
      z2sum += z * z;
      ++n;
    }
  }
  // Eq. 16's Theta_r ~ N(r0, Theta_Ur(t)) clamped above at the 2-sigma boundary (the lower clamp,
  // half of r0, lies at z <= -2 here): E z = 2 tail - phi(2), E z^2 = 1 - 2 phi(2) + 3 tail.
  const double phi2 = std::exp(-2.0) / std::sqrt(2.0 * rdv::fm::kPi), tail = 0.5 * std::erfc(2.0 / std::sqrt(2.0));
  DOUBLES_EQUAL(2.0 * tail - phi2, zsum / n, 0.02);
  DOUBLES_EQUAL(1.0 - 2.0 * phi2 + 3.0 * tail, z2sum / n, 0.025);
}

TEST_GROUP(ObstacleTruthMoving){};

TEST(ObstacleTruthMoving, RandomWalkHasTheDocumentedStepStatistics) {
  ObstacleTruthParams p = params(ObstacleKind::Moving, 40, 9);
  p.placement = rdv::sil::ObstaclePlacement::UniformVolume;
  p.north_min_m = p.east_min_m = -1e6;  // far walls: no reflections in this test
  p.north_max_m = p.east_max_m = 1e6;
  p.start_m = Vec3d(-9e5, -9e5, 100);
  p.destination_m = Vec3d(9e5, 9e5, 100);
  p.step_min_m = 0.5;
  p.step_max_m = 2.0;
  ObstacleTruth t(p);
  const auto start = t.positions();
  double sum = 0.0, sum2 = 0.0, positive = 0.0;
  long n = 0;
  const int steps = 200;
  for (int k = 0; k < steps; ++k) {
    const auto before = t.positions();
    t.advance(p.step_period_s);
    for (std::size_t i = 0; i < t.size(); ++i) {
      const Vec3d d = t[i].position_m - before[i];
      DOUBLES_EQUAL(0.0, d.z(), 0.0);  // vertical_step_scale = 0
      for (int a = 0; a < 2; ++a) {
        CHECK(std::fabs(d[a]) >= p.step_min_m - 1e-9 && std::fabs(d[a]) <= p.step_max_m + 1e-9);
        sum += d[a];
        sum2 += d[a] * d[a];
        positive += d[a] > 0.0 ? 1.0 : 0.0;
        ++n;
      }
    }
  }
  const double var = ObstacleTruth::step_variance(p.step_min_m, p.step_max_m);
  DOUBLES_EQUAL((0.25 + 1.0 + 4.0) / 3.0, var, 1e-12);
  DOUBLES_EQUAL(0.0, sum / n, 0.03);
  DOUBLES_EQUAL(var, sum2 / n, 0.04 * var);
  DOUBLES_EQUAL(0.5, positive / n, 0.02);
  // Displacement after N steps: variance N var per axis, matching sigma_at's growth.
  double disp2 = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) disp2 += (t[i].position_m - start[i]).head<2>().squaredNorm() / 2.0;
  DOUBLES_EQUAL(steps * var, disp2 / t.size(), 0.3 * steps * var);
  const double s = t[0].sigma0_m;
  DOUBLES_EQUAL(std::sqrt(s * s + steps * var), t.sigma_at(0, steps * p.step_period_s), 1e-9);
  DOUBLES_EQUAL(t.sigma_at(0, t.time_s()), t[0].sigma_m, 1e-12);
}

TEST(ObstacleTruthMoving, StaysInsideTheVolume) {
  ObstacleTruthParams p = params(ObstacleKind::Moving, 20, 4);
  p.step_min_m = 20.0;
  p.step_max_m = 60.0;
  p.vertical_step_scale = 0.5;
  ObstacleTruth t(p);
  for (int k = 0; k < 500; ++k) {
    t.advance(4.0);
    for (const auto& o : t.obstacles()) {
      CHECK(o.position_m.x() >= p.north_min_m && o.position_m.x() <= p.north_max_m);
      CHECK(o.position_m.y() >= p.east_min_m && o.position_m.y() <= p.east_max_m);
      CHECK(o.position_m.z() >= p.depth_min_m && o.position_m.z() <= p.depth_max_m);
    }
  }
}

TEST_GROUP(ObstacleTruthDynamic){};

TEST(ObstacleTruthDynamic, UniformCurrentDriftIsExact) {
  ObstacleTruthParams p = params(ObstacleKind::Dynamic, 6, 2);
  p.dyn_noise_m2_per_s = 0.0;
  p.drift_gain = 0.8;
  ObstacleTruth t(p);
  const Vec3d c(0.3, -0.2, 0.01);
  const auto p0 = t.positions();
  for (int k = 0; k < 100; ++k) t.advance(2.5, [&](double, double, double) { return c; });
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double speed = t[i].self_velocity_mps.head<2>().norm();
    CHECK(speed >= p.speed_min_mps - 1e-12 && speed <= p.speed_max_mps + 1e-12);
    const Vec3d expect = p0[i] + 250.0 * (t[i].self_velocity_mps + p.drift_gain * c);
    CHECK((t[i].position_m - expect).norm() < 1e-6);
  }
}

TEST(ObstacleTruthDynamic, FollowsANonUniformCurrentLikeAReferenceIntegration) {
  ObstacleTruthParams p = params(ObstacleKind::Dynamic, 6, 12);
  p.dyn_noise_m2_per_s = 0.0;
  ObstacleTruth t(p);
  std::vector<Vec3d> ref = t.positions();
  for (int k = 0; k < 60; ++k) t.advance(10.0, swirl);  // 600 s in 1 s midpoint sub-steps
  for (std::size_t i = 0; i < t.size(); ++i) {
    // Reference: classical RK4 at 0.1 s.
    Vec3d x = ref[i];
    const Vec3d vs = t[i].self_velocity_mps;
    auto f = [&](const Vec3d& y) { return Vec3d(vs + swirl(y.x(), y.y(), y.z())); };
    for (int s = 0; s < 6000; ++s) {
      const double h = 0.1;
      const Vec3d k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2), k4 = f(x + h * k3);
      x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    CHECK((t[i].position_m - x).norm() < 0.05);  // 600 s of drift, a few hundred metres
    CHECK((t[i].position_m - ref[i]).norm() > 50.0);
  }
}

TEST(ObstacleTruthDynamic, PositionNoiseGrowsLikeItsSigma) {
  ObstacleTruthParams p = params(ObstacleKind::Dynamic, 200, 13);
  p.speed_min_mps = p.speed_max_mps = 0.0;
  p.dyn_noise_m2_per_s = 0.05;
  p.placement = rdv::sil::ObstaclePlacement::UniformVolume;
  p.north_min_m = p.east_min_m = -1e6;
  p.north_max_m = p.east_max_m = 1e6;
  p.start_m = Vec3d(-9e5, -9e5, 100);
  p.destination_m = Vec3d(9e5, 9e5, 100);
  ObstacleTruth t(p);
  const auto p0 = t.positions();
  t.advance(400.0);
  double d2 = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) d2 += (t[i].position_m - p0[i]).head<2>().squaredNorm() / 2.0;
  DOUBLES_EQUAL(p.dyn_noise_m2_per_s * 400.0, d2 / t.size(), 0.2 * p.dyn_noise_m2_per_s * 400.0);
  const double s = t[0].sigma0_m;
  DOUBLES_EQUAL(std::sqrt(s * s + 0.05 * 400.0), t[0].sigma_m, 1e-9);
}

namespace {
// A sheared current c = (0, a n, 0): Eq. 18 then has a closed form (below), and the midpoint rule
// is exact for it (the velocity is linear in time along the path).
constexpr double kShear = 2.0e-4;  // 1/s: 0.2 m/s per km of north
Vec3d shear(double n, double, double) { return Vec3d(0.0, kShear * n, 0.0); }

ObstacleTruthParams shear_params(double kappa) {
  ObstacleTruthParams p = params(ObstacleKind::Dynamic, 6, 21);
  p.dyn_noise_m2_per_s = 0.0;
  p.drift_gain = 0.8;
  p.drift_sigma_per_m = kappa;
  p.north_min_m = p.east_min_m = -1e6;  // no wall within reach: no reflection
  p.north_max_m = p.east_max_m = 1e6;
  return p;
}
}  // namespace

TEST(ObstacleTruthDynamic, Eq18MotionAndRadiusUpdateMatchAHandComputation) {
  // By hand, with own velocity (vn, ve), gain g, start (n0, e0) and n > 0 along the way:
  //   n(t) = n0 + vn t,   e(t) = e0 + ve t + g a (n0 t + vn t^2 / 2),
  //   drift D(t) = int |g c| = g a (n0 t + vn t^2 / 2),   sigma(t) = sigma0 + kappa D(t).
  const ObstacleTruthParams p = shear_params(0.01);
  ObstacleTruth t(p);
  const auto p0 = t.positions();
  for (int k = 0; k < 60; ++k) t.advance(10.0, shear);  // 600 s in 1 s midpoint sub-steps
  const double T = 600.0, g = p.drift_gain;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double vn = t[i].self_velocity_mps.x(), ve = t[i].self_velocity_mps.y();
    const double n0 = p0[i].x(), e0 = p0[i].y();
    CHECK(n0 > 0.0 && n0 + vn * T > 0.0);
    const double drift = g * kShear * (n0 * T + 0.5 * vn * T * T);
    DOUBLES_EQUAL(n0 + vn * T, t[i].position_m.x(), 1e-6);
    DOUBLES_EQUAL(e0 + ve * T + drift, t[i].position_m.y(), 1e-6);
    DOUBLES_EQUAL(drift, t[i].drift_m, 1e-6);
    DOUBLES_EQUAL(t[i].sigma0_m + 0.01 * drift, t[i].sigma_m, 1e-6);
    DOUBLES_EQUAL(t[i].nominal_radius_m + 2.0 * t[i].sigma_m, t[i].boundary_m(), 1e-9);
  }
}

TEST(ObstacleTruthDynamic, RadiusIsRedrawnInsideTheGrowingBoundaryOnlyWithTheUpdate) {
  ObstacleTruth with(shear_params(0.02)), without(shear_params(0.0));
  std::vector<double> last_sigma(with.size(), 0.0);
  bool radius_changed = false;
  for (int k = 0; k < 150; ++k) {  // 600 s: a radius draw every 4 s
    with.advance(4.0, shear);
    without.advance(4.0, shear);
    for (std::size_t i = 0; i < with.size(); ++i) {
      const auto& o = with[i];
      CHECK(o.sigma_m >= last_sigma[i]);  // the boundary never shrinks
      last_sigma[i] = o.sigma_m;
      CHECK(o.radius_m >= 0.5 * o.nominal_radius_m - 1e-12 && o.radius_m <= o.boundary_m() + 1e-12);
      radius_changed = radius_changed || o.radius_m != o.nominal_radius_m;
      // Without the update: the radius stays r0, sigma the random-walk part only, and the motion
      // is the same (no position noise here, so the radius draws cannot shift it).
      DOUBLES_EQUAL(without[i].nominal_radius_m, without[i].radius_m, 0.0);
      DOUBLES_EQUAL(without[i].sigma0_m, without[i].sigma_m, 1e-12);
      CHECK((o.position_m - without[i].position_m).norm() < 1e-9);
    }
  }
  CHECK(radius_changed);
  LONGS_EQUAL(150, with[0].steps);
  LONGS_EQUAL(0, without[0].steps);
}
