// The obstacle tracker against independent references: the inverse sonar geometry written out in
// the test, the closed-form covariance growth of a constant-velocity model, the truth trajectories
// the contacts were made from, and hand-counted rejections. Runs on the host and under qemu.
#include <cmath>
#include <cstdint>
#include <limits>

#include <Eigen/Eigenvalues>

#include "firmware/core/rng.hpp"
#include "firmware/world/obstacle_tracker.hpp"
#include "tests/world_obstacles/obstacle_scene.hpp"

#include <CppUTest/TestHarness.h>

using rdv::Pcg32;
using rdv::Status;
using rdv::Vec3d;
using rdv::Vec3f;
using rdv::hal::SonarScan;
using rdv::test::contact_for;
using rdv::test::nav_at;
using rdv::test::us;
using rdv::world::ObstacleForecast;
using rdv::world::ObstacleTracker;
using rdv::world::ObstacleTrackerConfig;
using rdv::world::OperatingVolume;

namespace {

ObstacleTracker g_tracker;  // ~15 KB: static, as on the vehicle

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

void init_default(ObstacleTrackerConfig cfg = {}) {
  LONGS_EQUAL(static_cast<int>(Status::Ok), static_cast<int>(g_tracker.init(cfg, OperatingVolume{})));
}

SonarScan scan_of(std::initializer_list<rdv::hal::SonarContact> cs, rdv::hal::TimeUs t_us) {
  SonarScan s;
  s.time_us = t_us;
  for (const auto& c : cs) s.contacts[s.count++] = c;
  return s;
}

void update_ok(const SonarScan& s, const rdv::hal::NavEstimate& nav) {
  LONGS_EQUAL(static_cast<int>(Status::Ok), static_cast<int>(g_tracker.update(s, nav)));
}

ObstacleForecast only_forecast() {
  ObstacleForecast f[rdv::cap::kMaxTracks];
  LONGS_EQUAL(1, g_tracker.forecasts(f, rdv::cap::kMaxTracks));
  return f[0];
}

double largest_eig(const Eigen::Matrix3d& A) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(A);
  return es.eigenvalues().maxCoeff();
}

}  // namespace

// ---------------------------------------------------------------------------------------------
TEST_GROUP(ObstacleGeometry){void setup() override{init_default();
}
}
;

TEST(ObstacleGeometry, ContactToNedMatchesHandWorkedCases) {
  // Heading east, dead ahead, 10 m: 10 m east of the vehicle.
  auto nav = nav_at(100.0, 200.0, 50.0, static_cast<float>(M_PI / 2), 0.0f, 0);
  rdv::hal::SonarContact c{10.0f, 0.0f, 0.0f, 1.0f};
  Vec3f p = ObstacleTracker::contact_to_ned(c, nav, false);
  DOUBLES_EQUAL(100.0, p.x(), 1e-4);
  DOUBLES_EQUAL(210.0, p.y(), 1e-4);
  DOUBLES_EQUAL(50.0, p.z(), 1e-4);
  // Heading north, 90 deg to starboard: east. Elevation +30 deg: up (smaller depth).
  nav = nav_at(0.0, 0.0, 50.0, 0.0f, 0.0f, 0);
  c = {20.0f, static_cast<float>(M_PI / 2), static_cast<float>(M_PI / 6), 1.0f};
  p = ObstacleTracker::contact_to_ned(c, nav, false);
  DOUBLES_EQUAL(0.0, p.x(), 1e-4);
  DOUBLES_EQUAL(20.0 * std::cos(M_PI / 6), p.y(), 1e-4);
  DOUBLES_EQUAL(50.0 - 10.0, p.z(), 1e-4);
  // Nose up 10 deg, contact on the nose axis: ahead and above.
  nav = nav_at(0.0, 0.0, 50.0, 0.0f, static_cast<float>(10.0 * M_PI / 180.0), 0);
  c = {100.0f, 0.0f, 0.0f, 1.0f};
  p = ObstacleTracker::contact_to_ned(c, nav, false);
  DOUBLES_EQUAL(100.0 * std::cos(10.0 * M_PI / 180.0), p.x(), 1e-3);
  DOUBLES_EQUAL(50.0 - 100.0 * std::sin(10.0 * M_PI / 180.0), p.z(), 1e-3);
  // Range to the near surface: the centre is one radius farther.
  p = ObstacleTracker::contact_to_ned({10.0f, 0.0f, 0.0f, 5.0f}, nav_at(0, 0, 50, 0, 0, 0), true);
  DOUBLES_EQUAL(15.0, p.x(), 1e-4);
}

TEST(ObstacleGeometry, ContactToNedInvertsTheTestSonarEverywhere) {
  Pcg32 rng(11u, 3u);
  for (int i = 0; i < 500; ++i) {
    const auto nav = nav_at(rng.uniform(0, 3500), rng.uniform(0, 3500), rng.uniform(0, 1000), rng.uniformf(-3.1f, 3.1f),
                            rng.uniformf(-0.3f, 0.3f), 0);
    const Vec3d target(nav.north_m + rng.uniform(-150, 150), nav.east_m + rng.uniform(-150, 150),
                       nav.depth_m + rng.uniform(-60, 60));
    const Vec3f p = ObstacleTracker::contact_to_ned(contact_for(target, nav, 3.0), nav, false);
    CHECK((p.cast<double>() - target).norm() < 2e-3);
  }
}

TEST(ObstacleGeometry, MeasurementCovarianceIsThePolarNoiseRotated) {
  // Heading north, level, dead ahead at 100 m: R = diag(sr^2, (r sb)^2, (r se)^2) + nav + floor.
  const auto& cfg = g_tracker.config();
  const auto nav = nav_at(0, 0, 100, 0.0f, 0.0f, 0, 2.0f);
  const auto R = g_tracker.measurement_cov({100.0f, 0.0f, 0.0f, 1.0f}, nav);
  const double sr = cfg.range_sigma_m, sb = 100.0 * cfg.bearing_sigma_rad, se = 100.0 * cfg.elevation_sigma_rad;
  DOUBLES_EQUAL(sr * sr + 4.0, R(0, 0), 2e-3);
  DOUBLES_EQUAL(sb * sb + 4.0, R(1, 1), 2e-3);
  DOUBLES_EQUAL(se * se, R(2, 2), 2e-3);
  DOUBLES_EQUAL(0.0, R(0, 1), 1e-4);
  // Heading east: the range axis is east now.
  const auto R2 = g_tracker.measurement_cov({100.0f, 0.0f, 0.0f, 1.0f}, nav_at(0, 0, 100, 1.5707964f, 0, 0));
  DOUBLES_EQUAL(sr * sr, R2(1, 1), 2e-3);
  DOUBLES_EQUAL(sb * sb, R2(0, 0), 2e-3);
}

// ---------------------------------------------------------------------------------------------
TEST_GROUP(ObstacleStatic){void setup() override{init_default();
}
}
;

// Clutter: three echoes of the same place confirmed phantom tracks in the navigator-widened gate
// (docs/ocean-obstacles.md "Clutter and confirmation"); the default asks for a fourth.
TEST(ObstacleStatic, AFourthEchoConfirmsATrackNotAThird) {
  const Vec3d truth(1080.0, 1000.0, 100.0);
  for (int k = 0; k < 4; ++k) {
    const auto nav = nav_at(1000.0, 1000.0, 100.0, 0.0f, 0.0f, us(0.5 * k), 3.0f);
    update_ok(scan_of({contact_for(truth, nav, 2.0)}, us(0.5 * k)), nav);
    LONGS_EQUAL(k < 3 ? 0 : 1, g_tracker.confirmed_count());
  }
}

TEST(ObstacleStatic, EstimateConvergesAndSigmaShrinks) {
  const Vec3d truth(1100.0, 1050.0, 120.0);
  // Stream 9 drew the first two contacts 6.6 m apart in depth (4.2 sigma of their difference):
  // outside the 99.9 % gate once a new track's velocity prior is 0.3 m/s, not 1 m/s, so the third
  // hit came a ping late. Stream 10 is an ordinary draw.
  Pcg32 noise(5u, 10u);
  double sigma_early = 0.0, err_early = 0.0;
  Vec3d mean_meas = Vec3d::Zero();  // textbook reference: the average of the converted contacts
  const int n = 60;
  for (int k = 0; k < n; ++k) {
    const auto nav = nav_at(1000.0, 1000.0, 100.0, 0.3f, 0.05f, us(k));
    const auto c = contact_for(truth, nav, 12.0, &noise);
    mean_meas += ObstacleTracker::contact_to_ned(c, nav, false).cast<double>() / n;
    update_ok(scan_of({c}, us(k)), nav);
    const int confirm = g_tracker.config().confirm_hits;
    LONGS_EQUAL(k + 1 < confirm ? 0 : 1, g_tracker.confirmed_count());  // confirmed on the confirm_hits-th hit
    if (k + 1 == confirm) {                                             // at confirmation
      const auto f = only_forecast();
      sigma_early = f.sigma0_m;
      err_early = (f.position_m.cast<double>() - truth).norm();
    }
  }
  const auto f = only_forecast();
  const double err = (f.position_m.cast<double>() - truth).norm();
  // 0.74 m at confirmation, 0.53 m after 60 hits: the random walk q = 0.05 m^2/s sets the floor.
  CHECK(f.sigma0_m < 0.8 * sigma_early);
  CHECK(f.sigma0_m < 1.0);
  CHECK(err < 1.0);
  CHECK(err < 3.0 * f.sigma0_m);
  CHECK(err < err_early + 0.5);
  CHECK((mean_meas - truth).norm() < 1.0);  // the reference itself is good
  CHECK(f.velocity_mps.norm() < 0.1f);
  DOUBLES_EQUAL(12.0, f.radius_m, 0.5);
  LONGS_EQUAL(1, g_tracker.stats().tracks_started);
}

// ---------------------------------------------------------------------------------------------
TEST_GROUP(ObstacleMoving){void setup() override{init_default();
}
}
;

TEST(ObstacleMoving, VelocityConvergesAndPredictionIsNearTruth) {
  const Vec3d p0(1100.0, 1000.0, 100.0), v(0.6, -0.4, 0.05);
  const Vec3d veh0(1000.0, 1000.0, 100.0), veh_v(1.0, 0.3, 0.0);
  Pcg32 noise(6u, 1u);
  const int n = 120;
  for (int k = 0; k < n; ++k) {
    const double t = k;
    const Vec3d veh = veh0 + t * veh_v;
    const auto nav = nav_at(veh.x(), veh.y(), veh.z(), 0.25f, 0.0f, us(t));
    update_ok(scan_of({contact_for(p0 + t * v, nav, 8.0, &noise)}, us(t)), nav);
  }
  const auto f = only_forecast();
  CHECK((f.velocity_mps.cast<double>() - v).norm() < 0.1);
  for (double ahead : {10.0, 30.0}) {
    const double t = (n - 1) + ahead;
    const Vec3d truth = p0 + t * v;
    const double err = (f.centre_at(static_cast<float>(t)).cast<double>() - truth).norm();
    CHECK(err < 3.0);
    CHECK(err < f.boundary_at(static_cast<float>(t)) - f.radius_m);  // inside the 2-sigma sphere
  }
}

// ---------------------------------------------------------------------------------------------
TEST_GROUP(ObstacleUncertainty){void setup() override{init_default();
}
}
;

TEST(ObstacleUncertainty, UnseenCovarianceFollowsTheClosedForm) {
  // One contact: P = [R 0; 0 sv^2 I]. Unseen for dt, the constant-velocity model with position
  // random walk q and white acceleration a gives P_pos(dt) = R + (sv^2 dt^2 + q dt + a dt^3/3) I.
  const auto nav = nav_at(1000, 1000, 100, 0.0f, 0.0f, 0);
  update_ok(scan_of({contact_for(Vec3d(1080, 1000, 100), nav, 5.0)}, 0), nav);
  const Eigen::Matrix3d R = g_tracker.track(0).P.topLeftCorner<3, 3>().cast<double>();
  const auto& cfg = g_tracker.config();
  const double sv2 = static_cast<double>(cfg.initial_velocity_sigma_mps) * cfg.initial_velocity_sigma_mps;
  const double q = cfg.pos_random_walk_m2_per_s, a = cfg.accel_psd_m2_per_s3;
  double t = 0.0;
  for (int step = 0; step < 8; ++step) {  // 8 predictions of 0.5 s, then one of 6 s (semigroup)
    t += step < 8 ? 0.5 : 0.0;
    LONGS_EQUAL(static_cast<int>(Status::Ok), static_cast<int>(g_tracker.advance_to(us(t))));
  }
  t = 4.0;
  auto check_at = [&](double dt) {
    const Eigen::Matrix3d expect = R + (sv2 * dt * dt + q * dt + a * dt * dt * dt / 3.0) * Eigen::Matrix3d::Identity();
    const Eigen::Matrix3d got = g_tracker.track(0).P.topLeftCorner<3, 3>().cast<double>();
    CHECK((got - expect).cwiseAbs().maxCoeff() < 1e-4 * (1.0 + expect.cwiseAbs().maxCoeff()));
    // Velocity block: sv^2 + a dt; cross block: sv^2 dt + a dt^2 / 2.
    DOUBLES_EQUAL(sv2 + a * dt, g_tracker.track(0).P(3, 3), 1e-5);
    DOUBLES_EQUAL(sv2 * dt + a * dt * dt / 2.0, g_tracker.track(0).P(0, 3), 1e-4);
  };
  check_at(4.0);
  LONGS_EQUAL(static_cast<int>(Status::Ok), static_cast<int>(g_tracker.advance_to(us(4.9))));  // tentative life 5 s
  check_at(4.9);
}

// A sonar that sizes a body from the beams it fills (docs/sil.md "The beam model") sees its
// centre move as more of it comes into view: here a 20 m body that does not move, whose apparent
// centre slides 1.5 m per ping for six pings. Unseen for a minute, the track must not have carried
// it away: 44 m with the 0.3 m/s velocity prior, 142 m with the 1 m/s prior of the tracker before
// (docs/ocean-obstacles.md "Velocity prior"). Neither boundary covers the body then: the slide is a
// bias, not noise (a known limit, written there).
TEST(ObstacleUncertainty, ABodySeenInPartsIsNotCarriedAway) {
  const Vec3d truth(1100.0, 1000.0, 100.0);
  const double radius = 20.0;
  double t = 0.0;
  for (int k = 0; k < 6; ++k, t += 0.5) {
    const auto nav = nav_at(1000, 1000, 100, 0.0f, 0.0f, us(t));
    const Vec3d seen = truth + Vec3d(-9.0 + 1.5 * k, 0.0, 0.0);  // the near side first, then more
    update_ok(scan_of({contact_for(seen, nav, radius - 6.0 + k)}, us(t)), nav);
  }
  const ObstacleForecast f = only_forecast();
  const float later = f.t0_s + 60.0f;
  const double off = (f.centre_at(later).cast<double>() - truth).norm();
  CHECK(off < 50.0);
  CHECK(f.boundary_at(later) < 60.0f);  // 49 m; 72 m with the 1 m/s prior
}

TEST(ObstacleUncertainty, BoundaryGrowsWhileUnseenAndBoundsTheFilter) {
  Pcg32 noise(8u, 2u);
  const Vec3d truth(1150.0, 980.0, 110.0);
  for (int k = 0; k < 20; ++k) {
    const auto nav = nav_at(1000, 1000, 100, 0.1f, 0.0f, us(k));
    update_ok(scan_of({contact_for(truth, nav, 6.0, &noise)}, us(k)), nav);
  }
  const ObstacleForecast f0 = only_forecast();
  float prev_boundary = f0.boundary_at(f0.t0_s);
  float prev_sigma = f0.sigma0_m;
  for (int k = 1; k <= 10; ++k) {
    const double t = 19.0 + 8.0 * k;  // unseen: empty pings every 8 s, up to 80 s later
    const auto nav = nav_at(1000, 1000, 100, 0.1f, 0.0f, us(t));
    update_ok(scan_of({}, us(t)), nav);
    const ObstacleForecast f = only_forecast();
    CHECK(f.sigma0_m > prev_sigma);
    CHECK(f0.boundary_at(static_cast<float>(t)) > prev_boundary);
    prev_sigma = f.sigma0_m;
    prev_boundary = f0.boundary_at(static_cast<float>(t));
    // The earlier forecast's sigma(t) bounds the filter's true worst-direction sigma at t, and
    // is not wildly conservative.
    const double true_sigma = std::sqrt(largest_eig(g_tracker.track(0).P.topLeftCorner<3, 3>().cast<double>()));
    CHECK(f0.sigma_at(static_cast<float>(t)) >= true_sigma * 0.999);
    CHECK(f0.sigma_at(static_cast<float>(t)) < 2.5 * true_sigma);
  }
}

TEST(ObstacleUncertainty, ForecastFormulaReducesToTheRandomWalk) {
  ObstacleForecast f;
  f.radius_m = 10.0f;
  f.sigma0_m = 3.0f;
  f.sigma_growth_m2_per_s = 0.5f;
  f.t0_s = 100.0f;
  DOUBLES_EQUAL(10.0 + 2.0 * std::sqrt(9.0 + 0.5 * 32.0), f.boundary_at(132.0f), 1e-4);
  DOUBLES_EQUAL(16.0, f.boundary_at(50.0f), 1e-5);  // the past is clamped to t0
}

TEST(ObstacleUncertainty, ForecastIsHeldBeyondItsHorizon) {
  ObstacleForecast f;
  f.position_m = Vec3f(100.0f, 200.0f, 30.0f);
  f.velocity_mps = Vec3f(1.0f, -0.5f, 0.0f);
  f.radius_m = 10.0f;
  f.sigma0_m = 3.0f;
  f.sigma_v_mps = 0.8f;
  f.sigma_growth_m2_per_s = 0.05f;
  f.accel_psd_m2_per_s3 = 1e-4f;
  f.t0_s = 100.0f;
  f.horizon_s = 120.0f;
  auto sigma = [](double dt) {  // the closed form, written out
    const double s = 3.0 + 0.8 * dt;
    return std::sqrt(s * s + 0.05 * dt + 1e-4 * dt * dt * dt / 3.0);
  };
  DOUBLES_EQUAL(sigma(60.0), f.sigma_at(160.0f), 1e-3);  // inside the horizon: unchanged
  DOUBLES_EQUAL(160.0, f.centre_at(160.0f).x(), 1e-3);
  for (float t : {220.0f, 500.0f, 1900.0f}) {  // beyond: held at t0 + 120 s
    DOUBLES_EQUAL(sigma(120.0), f.sigma_at(t), 1e-3);
    DOUBLES_EQUAL(220.0, f.centre_at(t).x(), 1e-3);
    DOUBLES_EQUAL(140.0, f.centre_at(t).y(), 1e-3);
  }
  // Without the horizon the same track 1800 s out would be about 3 km across.
  f.horizon_s = 1e9f;
  CHECK(f.boundary_at(1900.0f) > 2900.0f);
  // The tracker hands its configured horizon to every forecast.
  ObstacleTrackerConfig cfg;
  cfg.forecast_horizon_s = 77.0f;
  init_default(cfg);
  const Vec3d truth(1150.0, 980.0, 110.0);
  for (int k = 0; k < 5; ++k) {
    const auto nav = nav_at(1000, 1000, 100, 0.1f, 0.0f, us(k));
    update_ok(scan_of({contact_for(truth, nav, 6.0, nullptr)}, us(k)), nav);
  }
  DOUBLES_EQUAL(77.0, only_forecast().horizon_s, 0.0);
  cfg.forecast_horizon_s = 0.0f;
  CHECK(g_tracker.init(cfg, OperatingVolume{}) == Status::InvalidArgument);
  cfg.forecast_horizon_s = kNaN;
  CHECK(g_tracker.init(cfg, OperatingVolume{}) == Status::NotFinite);
}

// ---------------------------------------------------------------------------------------------
TEST_GROUP(ObstacleLifecycle){void setup() override{init_default();
}
}
;

TEST(ObstacleLifecycle, FalseSingleContactsNeverConfirm) {
  Pcg32 rng(21u, 4u);
  for (int k = 0; k < 300; ++k) {
    const auto nav = nav_at(1500, 1500, 200, 0.7f, 0.0f, us(k));
    rdv::hal::SonarContact c{rng.uniformf(5.0f, 190.0f), rng.uniformf(-1.0f, 1.0f), rng.uniformf(-0.3f, 0.3f),
                             rng.uniformf(0.5f, 5.0f)};
    update_ok(scan_of({c}, us(k)), nav);
    LONGS_EQUAL(0, g_tracker.confirmed_count());
    CHECK(g_tracker.track_count() <= 7);  // tentatives live tentative_stale_s = 5 s
  }
  ObstacleForecast f[4];
  LONGS_EQUAL(0, g_tracker.forecasts(f, 4));
  const auto& st = g_tracker.stats();
  // Every tentative either died or is still waiting; none was promoted.
  LONGS_EQUAL(st.tracks_started, st.tentative_dropped + g_tracker.track_count());
  CHECK(st.tracks_started > 250);
  LONGS_EQUAL(0, g_tracker.version());
}

TEST(ObstacleLifecycle, StaleConfirmedTrackIsDropped) {
  const auto& cfg = g_tracker.config();
  const Vec3d truth(1100, 1000, 100);
  for (int k = 0; k < 5; ++k) {
    const auto nav = nav_at(1000, 1000, 100, 0.0f, 0.0f, us(k));
    update_ok(scan_of({contact_for(truth, nav, 4.0)}, us(k)), nav);
  }
  LONGS_EQUAL(1, g_tracker.confirmed_count());
  const double last_hit = 4.0;
  update_ok(scan_of({}, us(last_hit + cfg.stale_s - 1.0)), nav_at(1000, 1000, 100, 0, 0, 0));
  LONGS_EQUAL(1, g_tracker.track_count());
  LONGS_EQUAL(static_cast<int>(Status::Ok), static_cast<int>(g_tracker.advance_to(us(last_hit + cfg.stale_s + 1.0))));
  LONGS_EQUAL(0, g_tracker.track_count());
  LONGS_EQUAL(1, g_tracker.stats().stale_dropped);
}

TEST(ObstacleLifecycle, TwoEchoesOfOneObjectInOnePingMakeOneTrack) {
  const auto nav = nav_at(1000, 1000, 100, 0.0f, 0.0f, 0);
  const auto c = contact_for(Vec3d(1100, 1000, 100), nav, 4.0);
  update_ok(scan_of({c, c}, 0), nav);
  LONGS_EQUAL(1, g_tracker.track_count());
  LONGS_EQUAL(2, g_tracker.stats().contacts_used);
}

// ---------------------------------------------------------------------------------------------
TEST_GROUP(ObstacleCapacity){void setup() override{init_default();
}
}
;

TEST(ObstacleCapacity, FullTrackerRejectsWithACounter) {
  const auto nav = nav_at(1000, 1000, 100, 0.0f, 0.0f, 0);
  auto target = [](int i) { return Vec3d(1030.0 + 15.0 * (i % 8), 940.0 + 30.0 * (i / 8), 100.0); };
  SonarScan s;
  s.time_us = 0;
  for (int i = 0; i < 32; ++i) s.contacts[s.count++] = contact_for(target(i), nav, 2.0);
  update_ok(s, nav);
  LONGS_EQUAL(rdv::cap::kMaxTracks, g_tracker.track_count());
  LONGS_EQUAL(0, g_tracker.stats().rejected_full);
  // Next ping: 31 known objects and one new one far away: no slot, counted, nothing breaks.
  const auto nav1 = nav_at(1000, 1000, 100, 0.0f, 0.0f, us(1));
  SonarScan s1;
  s1.time_us = us(1);
  for (int i = 0; i < 31; ++i) s1.contacts[s1.count++] = contact_for(target(i), nav1, 2.0);
  s1.contacts[s1.count++] = contact_for(Vec3d(1100, 1150, 100), nav1, 2.0);
  update_ok(s1, nav1);
  LONGS_EQUAL(rdv::cap::kMaxTracks, g_tracker.track_count());
  LONGS_EQUAL(1, g_tracker.stats().rejected_full);
  LONGS_EQUAL(32 + 31, g_tracker.stats().contacts_used);
  // More pings confirm the 31 objects at confirm_hits hits; forecasts fit the array.
  for (int p = 2; p < g_tracker.config().confirm_hits; ++p) {
    const auto nav2 = nav_at(1000, 1000, 100, 0.0f, 0.0f, us(p));
    SonarScan s2;
    s2.time_us = us(p);
    for (int i = 0; i < 31; ++i) s2.contacts[s2.count++] = contact_for(target(i), nav2, 2.0);
    update_ok(s2, nav2);
  }
  LONGS_EQUAL(31, g_tracker.confirmed_count());
  ObstacleForecast f[8];
  LONGS_EQUAL(8, g_tracker.forecasts(f, 8));  // capacity of the caller's array is respected
  LONGS_EQUAL(0, g_tracker.forecasts(nullptr, 8));
}

// ---------------------------------------------------------------------------------------------
TEST_GROUP(ObstacleBadInput){void setup() override{init_default();
}
}
;

TEST(ObstacleBadInput, BadContactsAreRejectedCountedAndNeverStored) {
  for (int k = 0; k < 10; ++k) {
    const auto nav = nav_at(1000, 60, 20, 0.0f, 0.0f, us(k));
    const auto good = contact_for(Vec3d(1100, 60, 20), nav, 3.0);
    SonarScan s = scan_of({good,
                           {kNaN, 0.1f, 0.0f, 1.0f},
                           {50.0f, kInf, 0.0f, 1.0f},
                           {50.0f, 0.0f, -kInf, 1.0f},
                           {50.0f, 0.0f, 0.0f, kNaN},
                           {50.0f, 0.0f, 0.0f, kInf},
                           {-5.0f, 0.0f, 0.0f, 1.0f},
                           {0.0f, 0.0f, 0.0f, 1.0f},
                           {500.0f, 0.0f, 0.0f, 1.0f},
                           {50.0f, 0.0f, 0.0f, -2.0f},
                           {50.0f, 0.0f, 0.0f, 1000.0f},
                           {100.0f, 0.0f, 0.5f, 1.0f},  // 48 m up from 20 m depth: above the sea
                           {}},
                          us(k));
    s.contacts[12] = contact_for(Vec3d(1000, -50, 20), nav, 1.0);  // 110 m away, west of the volume
    update_ok(s, nav);
    const auto& st = g_tracker.stats();
    LONGS_EQUAL(5 * (k + 1), st.rejected_not_finite);
    LONGS_EQUAL(3 * (k + 1), st.rejected_range);
    LONGS_EQUAL(2 * (k + 1), st.rejected_radius);
    LONGS_EQUAL(2 * (k + 1), st.rejected_volume);
    LONGS_EQUAL(k + 1, st.contacts_used);
    LONGS_EQUAL(1, g_tracker.track_count());  // only the good contact was ever stored
  }
  const auto f = only_forecast();
  CHECK(f.position_m.allFinite() && f.velocity_mps.allFinite());
  CHECK(std::isfinite(f.sigma0_m) && std::isfinite(f.radius_m));
  DOUBLES_EQUAL(1100.0, f.position_m.x(), 0.01);
}

TEST(ObstacleBadInput, BadScansAndNavigationAreRefused) {
  const auto nav = nav_at(1000, 1000, 100, 0.0f, 0.0f, us(10));
  const auto c = contact_for(Vec3d(1100, 1000, 100), nav, 3.0);
  auto bad_nav = nav;
  bad_nav.valid = false;
  LONGS_EQUAL(static_cast<int>(Status::InvalidArgument),
              static_cast<int>(g_tracker.update(scan_of({c}, us(10)), bad_nav)));
  bad_nav = nav;
  bad_nav.heading_rad = kNaN;
  LONGS_EQUAL(static_cast<int>(Status::NotFinite), static_cast<int>(g_tracker.update(scan_of({c}, us(10)), bad_nav)));
  bad_nav = nav;
  bad_nav.north_m = std::numeric_limits<double>::infinity();
  LONGS_EQUAL(static_cast<int>(Status::NotFinite), static_cast<int>(g_tracker.update(scan_of({c}, us(10)), bad_nav)));
  SonarScan too_many = scan_of({c}, us(10));
  too_many.count = 200;
  LONGS_EQUAL(static_cast<int>(Status::InvalidArgument), static_cast<int>(g_tracker.update(too_many, nav)));
  LONGS_EQUAL(0, g_tracker.track_count());
  LONGS_EQUAL(4, g_tracker.stats().scans_rejected);
  update_ok(scan_of({c}, us(10)), nav);
  LONGS_EQUAL(static_cast<int>(Status::Stale), static_cast<int>(g_tracker.update(scan_of({c}, us(9)), nav)));
  LONGS_EQUAL(static_cast<int>(Status::Stale), static_cast<int>(g_tracker.advance_to(us(9))));
  LONGS_EQUAL(1, g_tracker.track_count());
  LONGS_EQUAL(1, g_tracker.stats().contacts_used);
}

TEST(ObstacleBadInput, AScanPlacedByALostNavigatorIsRefused) {
  // Every contact is placed from the vehicle's pose: a navigator that claims more than
  // kMaxNavSigmaM of position sigma (lost), or a heading or pitch of more than two turns, places
  // nothing.
  auto nav = nav_at(1000, 1000, 100, 0.0f, 0.0f, us(10), ObstacleTracker::kMaxNavSigmaM * 1.01f);
  const auto c = contact_for(Vec3d(1100, 1000, 100), nav, 3.0);
  LONGS_EQUAL(static_cast<int>(Status::InvalidArgument), static_cast<int>(g_tracker.update(scan_of({c}, us(10)), nav)));
  nav.position_sigma_m = 0.0f;
  nav.heading_rad = ObstacleTracker::kMaxAngleRad * 1.01f;
  LONGS_EQUAL(static_cast<int>(Status::InvalidArgument), static_cast<int>(g_tracker.update(scan_of({c}, us(10)), nav)));
  nav.heading_rad = 0.0f;
  nav.pitch_rad = -ObstacleTracker::kMaxAngleRad * 1.01f;
  LONGS_EQUAL(static_cast<int>(Status::InvalidArgument), static_cast<int>(g_tracker.update(scan_of({c}, us(10)), nav)));
  LONGS_EQUAL(3, g_tracker.stats().scans_rejected);
  LONGS_EQUAL(0, g_tracker.track_count());
  // At the limit the navigator is trusted (its sigma widens the contact instead).
  nav.pitch_rad = 0.0f;
  nav.position_sigma_m = ObstacleTracker::kMaxNavSigmaM;
  update_ok(scan_of({c}, us(10)), nav);
  LONGS_EQUAL(1, g_tracker.track_count());
}

TEST(ObstacleBadInput, InitRefusesBadConfiguration) {
  static ObstacleTracker t;
  LONGS_EQUAL(static_cast<int>(Status::NotReady), static_cast<int>(t.update(SonarScan{}, nav_at(0, 0, 0, 0, 0, 0))));
  ObstacleTrackerConfig cfg;
  cfg.gate_chi2 = kNaN;
  LONGS_EQUAL(static_cast<int>(Status::NotFinite), static_cast<int>(t.init(cfg, OperatingVolume{})));
  cfg = {};
  cfg.range_sigma_m = 0.0f;
  LONGS_EQUAL(static_cast<int>(Status::InvalidArgument), static_cast<int>(t.init(cfg, OperatingVolume{})));
  cfg = {};
  cfg.confirm_hits = 0;
  LONGS_EQUAL(static_cast<int>(Status::InvalidArgument), static_cast<int>(t.init(cfg, OperatingVolume{})));
  OperatingVolume v;
  v.depth_max_m = -1.0f;
  LONGS_EQUAL(static_cast<int>(Status::InvalidArgument), static_cast<int>(t.init(ObstacleTrackerConfig{}, v)));
  CHECK(!t.ready());
  LONGS_EQUAL(static_cast<int>(Status::Ok), static_cast<int>(t.init(ObstacleTrackerConfig{}, OperatingVolume{})));
}

// ---------------------------------------------------------------------------------------------
TEST_GROUP(ObstacleChange){void setup() override{init_default();
}
}
;

namespace {
// Tracks a static object for `scans` pings from t = 0; returns the next ping time.
int track_static(const Vec3d& truth, int scans, Pcg32& noise) {
  for (int k = 0; k < scans; ++k) {
    const auto nav = nav_at(1000, 1000, 100, 0.0f, 0.0f, us(k));
    update_ok(scan_of({contact_for(truth, nav, 5.0, &noise)}, us(k)), nav);
  }
  return scans;
}
}  // namespace

TEST(ObstacleChange, SteadyObstacleDoesNotFireAndAJumpDoes) {
  Pcg32 noise(31u, 7u);
  const Vec3d truth(1120, 1010, 100);
  int t = track_static(truth, 20, noise);
  LONGS_EQUAL(1, g_tracker.version());  // the confirmation announced it
  g_tracker.acknowledge_forecasts();
  for (int k = 0; k < 100; ++k, ++t) {
    const auto nav = nav_at(1000, 1000, 100, 0.0f, 0.0f, us(t));
    update_ok(scan_of({contact_for(truth, nav, 5.0, &noise)}, us(t)), nav);
  }
  LONGS_EQUAL(1, g_tracker.version());  // 100 pings within the boundary: no false trigger
  const Vec3d jumped = truth + Vec3d(0.0, 25.0, 0.0);
  const double boundary_now = only_forecast().boundary_at(static_cast<float>(t));
  CHECK(25.0 > boundary_now);  // the jump is beyond the predicted 2-sigma boundary
  for (int k = 0; k < 4; ++k, ++t) {
    const auto nav = nav_at(1000, 1000, 100, 0.0f, 0.0f, us(t));
    update_ok(scan_of({contact_for(jumped, nav, 5.0, &noise)}, us(t)), nav);
  }
  CHECK(g_tracker.version() > 1);
}

TEST(ObstacleChange, ObstacleThatStartsMovingBreachesItsBoundary) {
  Pcg32 noise(32u, 7u);
  const Vec3d p0(1120, 1010, 100);
  int t = track_static(p0, 30, noise);
  g_tracker.acknowledge_forecasts();
  const std::uint32_t v0 = g_tracker.version();
  const int t_start = t;
  for (int k = 0; k < 60 && g_tracker.version() == v0; ++k, ++t) {
    const Vec3d truth = p0 + (t - t_start) * Vec3d(0.0, 0.4, 0.0);
    const auto nav = nav_at(1000, 1000, 100, 0.0f, 0.0f, us(t));
    update_ok(scan_of({contact_for(truth, nav, 5.0, &noise)}, us(t)), nav);
  }
  CHECK(g_tracker.version() > v0);
  CHECK(g_tracker.stats().boundary_breaches >= 1);  // via the boundary test, not a new track
  LONGS_EQUAL(1, g_tracker.stats().tracks_started);
  CHECK(t - t_start < 40);
}

// ---------------------------------------------------------------------------------------------
// Eq. 18 with the current belief (docs/ocean-obstacles.md "Forecast with the current"): an
// obstacle with its own propulsion, carried by a sheared current, forecast to the horizon.
namespace {

// The belief: c = (0, b + a n, 0), exact under trilinear sampling (linear in north).
constexpr float kShearA = 1.0e-3f, kShearB = -1.2f;  // 0.3 m/s at 1500 m north, 0.1 m/s more per 100 m
constexpr std::size_t kDriftNodes = 36 * 36 * 2;
float g_du[kDriftNodes], g_dv[kDriftNodes], g_dw[kDriftNodes];
rdv::world::CurrentField g_drift_field;

void init_shear_field() {
  rdv::hal::CurrentForecastView v;
  v.nx = v.ny = 36;
  v.nz = 2;
  v.spacing_xy_m = 100.0f;
  v.spacing_z_m = 500.0f;
  for (std::size_t k = 0; k < 2; ++k)
    for (std::size_t j = 0; j < 36; ++j)
      for (std::size_t i = 0; i < 36; ++i) {
        const std::size_t q = (k * 36 + j) * 36 + i;
        g_du[q] = 0.0f;
        g_dv[q] = kShearB + kShearA * 100.0f * static_cast<float>(i);
        g_dw[q] = 0.0f;
      }
  v.u_mps = g_du;
  v.v_mps = g_dv;
  v.w_mps = g_dw;
  LONGS_EQUAL(static_cast<int>(Status::Ok), static_cast<int>(g_drift_field.init(v)));
}

// Truth by hand: north n0 + vn t; east e0 + ve t + int (b + a n) = e0 + (ve + b + a n0) t + a vn t^2 / 2.
Vec3d shear_truth(const Vec3d& p0, double vn, double ve, double t) {
  const double a = kShearA, b = kShearB;
  return Vec3d(p0.x() + vn * t, p0.y() + (ve + b + a * p0.x()) * t + 0.5 * a * vn * t * t, p0.z());
}

// Feeds 40 s of noise-free contacts of the drifting obstacle (track confirmed, velocity settled).
void track_drifting(const Vec3d& p0, double vn, double ve) {
  for (int k = 0; k <= 40; ++k) {
    const double t = k;
    const auto nav = nav_at(p0.x() - 120.0, p0.y() + (ve + kShearB + kShearA * p0.x()) * t, p0.z(), 0.0f, 0.0f, us(t));
    update_ok(scan_of({contact_for(shear_truth(p0, vn, ve, t), nav, 12.0)}, us(t)), nav);
  }
}

}  // namespace

TEST_GROUP(ObstacleDrift){void setup() override{init_shear_field();
}
void teardown() override { g_tracker.set_current(nullptr); }
}
;

TEST(ObstacleDrift, ForecastFollowsTheCurrentBeliefToTheHorizon) {
  ObstacleTrackerConfig cfg;
  cfg.drift_with_current = true;
  cfg.drift_sigma_per_m = 0.01f;
  init_default(cfg);
  g_tracker.set_current(&g_drift_field);
  const Vec3d p0(1500.0, 1500.0, 100.0);
  const double vn = 1.0, ve = 0.0;  // own propulsion north, across the shear
  track_drifting(p0, vn, ve);
  const ObstacleForecast f = only_forecast();
  const float t_end = f.t0_s + f.horizon_s;
  const Vec3d truth = shear_truth(p0, vn, ve, static_cast<double>(t_end));
  const double err_drift = (f.centre_at(t_end).cast<double>() - truth).norm();
  // The same track forecast at constant velocity (drift off): the shear's curvature is missed.
  g_tracker.set_current(nullptr);
  const ObstacleForecast plain = only_forecast();
  const double err_plain = (plain.centre_at(t_end).cast<double>() - truth).norm();
  // Measured 2.4 m against 9.6 m: what is left is the constant-velocity filter's lag behind
  // the accelerating track (its own velocity is estimated, not known).
  CHECK(err_drift < 3.0);
  CHECK(err_plain > 3.0 * err_drift);
  // B1-B3 by hand: the 1-sigma rate gains kappa * D / H, D = int |c| over the forecast path,
  // |c| = b + a n(s) (positive along it): D = (b + a n_t0) H + a vn H^2 / 2.
  const double h = f.horizon_s, n_t0 = f.position_m.x();
  const double drifted = (kShearB + kShearA * n_t0) * h + 0.5 * kShearA * vn * h * h;
  DOUBLES_EQUAL(0.01 * drifted / h, f.sigma_v_mps - plain.sigma_v_mps, 1e-4);  // ~0.004 m/s
  CHECK(f.boundary_at(t_end) > plain.boundary_at(t_end));
}

TEST(ObstacleDrift, ANewTrackStartsWithTheWatersVelocity) {
  // Obstacles that drift with the water (Eq. 18): before any second view, the best guess of a new
  // track's velocity is the believed current where it was seen; without drift, none.
  ObstacleTrackerConfig cfg;
  cfg.drift_with_current = true;
  init_default(cfg);
  g_tracker.set_current(&g_drift_field);
  const auto nav = nav_at(1380.0, 1500.0, 100.0, 0.0f, 0.0f, 0);
  update_ok(scan_of({contact_for(Vec3d(1500.0, 1500.0, 100.0), nav, 12.0)}, 0), nav);
  const Vec3f at = g_tracker.track(0).x.head<3>();
  const Vec3f water = g_drift_field.sample(at.x(), at.y(), at.z());
  CHECK(water.norm() > 0.1f);
  CHECK((g_tracker.track(0).x.tail<3>() - water).norm() < 1e-6f);
  init_default();  // drift off: the current belief is not the obstacle's
  g_tracker.set_current(&g_drift_field);
  update_ok(scan_of({contact_for(Vec3d(1500.0, 1500.0, 100.0), nav, 12.0)}, 0), nav);
  CHECK(g_tracker.track(0).x.tail<3>().norm() == 0.0f);
}

TEST(ObstacleDrift, OffByDefaultAndRefusedOutOfRange) {
  init_default();  // drift_with_current false: the current belief is not used
  g_tracker.set_current(&g_drift_field);
  const Vec3d p0(1500.0, 1500.0, 100.0);
  track_drifting(p0, 1.0, 0.0);
  const ObstacleForecast f = only_forecast();
  g_tracker.set_current(nullptr);
  const ObstacleForecast plain = only_forecast();
  CHECK(f.velocity_mps == plain.velocity_mps);
  CHECK(f.sigma_v_mps == plain.sigma_v_mps);
  static ObstacleTracker t;
  ObstacleTrackerConfig cfg;
  cfg.drift_sigma_per_m = -0.1f;
  LONGS_EQUAL(static_cast<int>(Status::InvalidArgument), static_cast<int>(t.init(cfg, OperatingVolume{})));
  cfg.drift_sigma_per_m = 1.5f;
  LONGS_EQUAL(static_cast<int>(Status::InvalidArgument), static_cast<int>(t.init(cfg, OperatingVolume{})));
  cfg.drift_sigma_per_m = kNaN;
  LONGS_EQUAL(static_cast<int>(Status::NotFinite), static_cast<int>(t.init(cfg, OperatingVolume{})));
}
