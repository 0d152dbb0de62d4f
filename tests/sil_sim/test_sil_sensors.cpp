// Simulated sensors: the sonar sees an obstacle in its field of view and not behind it, its
// contacts turn back into the true position through the firmware tracker's own conversion,
// missed-detection, false-contact and noise rates match the parameters statistically; HADCP
// cell ranges and positions, noise level, correlation and period; navigation drift stays within
// its bound with the stationary sigma of a Gauss-Markov process; determinism and independence
// of the streams. Statistical checks use binomial/Poisson/chi-square style bounds at ~4 sigma.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <vector>

#include <Eigen/Core>

#include "firmware/core/fmath.hpp"
#include "firmware/world/coast_map.hpp"
#include "firmware/world/obstacle_tracker.hpp"
#include "hal/types.hpp"
#include "sil/sim/sensors.hpp"
#include "sil/sim/sil_hal.hpp"

#include <CppUTest/TestHarness.h>

using namespace rdv;
using namespace rdv::sil::sim;

namespace {

using rdv::fm::kPi;
constexpr double kDeg = kPi / 180.0;

VehiclePose pose(double n, double e, double d, double heading, double pitch = 0.0) {
  VehiclePose v;
  v.position_m = Eigen::Vector3d(n, e, d);
  v.heading_rad = heading;
  v.pitch_rad = pitch;
  return v;
}

// The idealised sonar (the beam model's four effects off): the tests of the geometry, the noise
// and the clutter statistics below were written for it and hold for it draw for draw.
SonarParams ideal_sonar() {
  SonarParams p;
  p.occlusion = p.coast_returns = p.radius_from_extent = p.range_size_detection = false;
  return p;
}

SonarParams noiseless_sonar() {
  SonarParams p = ideal_sonar();
  p.p_detect = 1.0;
  p.range_sigma_m = 0.0;
  p.bearing_sigma_deg = 0.0;
  p.elevation_sigma_deg = 0.0;
  p.radius_sigma_m = 0.0;
  p.false_contacts_per_ping = 0.0;
  return p;
}

TruthObstacle obstacle(int id, double n, double e, double d, double r) {
  TruthObstacle o;
  o.id = id;
  o.position_m = Eigen::Vector3d(n, e, d);
  o.radius_m = r;
  return o;
}

struct Moments {
  double n = 0, sum = 0, sum2 = 0;
  void add(double x) {
    n += 1;
    sum += x;
    sum2 += x * x;
  }
  double mean() const { return sum / n; }
  double var() const { return (sum2 - sum * sum / n) / (n - 1); }
  double sd() const { return std::sqrt(var()); }
};

double pearson(const std::vector<double>& a, const std::vector<double>& b) {
  Moments ma, mb;
  double sab = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ma.add(a[i]);
    mb.add(b[i]);
    sab += a[i] * b[i];
  }
  const double cov = (sab - ma.sum * mb.sum / ma.n) / (ma.n - 1);
  return cov / (ma.sd() * mb.sd());
}

}  // namespace

TEST_GROUP(Sonar){};

// ---- The beam model (docs/sil.md "The beam model") -------------------------------------------

namespace {
rdv::world::CoastMap g_chart;  // large: static storage
std::uint8_t g_water[200 * 200];

// A 2 km x 2 km chart of 10 m cells, water but for a wall of land north of `wall_north_m`.
const rdv::world::CoastMap& wall_chart(double wall_north_m) {
  for (int r = 0; r < 200; ++r)
    for (int c = 0; c < 200; ++c) g_water[r * 200 + c] = (2000.0 - (r + 0.5) * 10.0) < wall_north_m ? 255 : 0;
  rdv::hal::MapView v;
  v.water = g_water;
  v.rows = v.cols = 200;
  v.cell_m = 10.0f;
  v.origin_north_m = 2000.0;
  v.origin_east_m = 0.0;
  CHECK(g_chart.init(v) == rdv::Status::Ok);
  return g_chart;
}

SonarParams beam_sonar() {  // the beam model with occlusion and the radius from the returns; noise and clutter off
  SonarParams p;
  p.occlusion = p.radius_from_extent = true;
  p.p_detect = 1.0;
  p.range_size_detection = false;
  p.range_sigma_m = p.bearing_sigma_deg = p.elevation_sigma_deg = p.radius_sigma_m = 0.0;
  p.false_contacts_per_ping = 0.0;
  p.coast_returns = false;
  return p;
}
}  // namespace

TEST(Sonar, ANearerObstacleHidesTheOneBehindItAndOcclusionOffShowsBoth) {
  const std::vector<TruthObstacle> obs = {obstacle(0, 600, 500, 50, 20), obstacle(1, 560, 500, 50, 6)};
  SonarSim s(beam_sonar(), 1);
  const hal::SonarScan a = s.ping(0, pose(500, 500, 50, 0.0), {obs[0]});
  LONGS_EQUAL(1, a.count);
  SonarSim hidden(beam_sonar(), 1);
  const std::vector<TruthObstacle> behind = {obstacle(0, 600, 500, 50, 6), obstacle(1, 560, 500, 50, 20)};
  const hal::SonarScan b = hidden.ping(0, pose(500, 500, 50, 0.0), behind);
  LONGS_EQUAL(1, b.count);  // the small one 100 m ahead is behind the big one 60 m ahead
  DOUBLES_EQUAL(60.0, b.contacts[0].range_m, 1.0);
  LONGS_EQUAL(1, hidden.stats().occluded);
  SonarParams off = beam_sonar();
  off.occlusion = false;
  SonarSim both(off, 1);
  LONGS_EQUAL(2, both.ping(0, pose(500, 500, 50, 0.0), behind).count);
}

TEST(Sonar, TheCoastHidesAnObstacleBehindItAndEchoesAsClutter) {
  const rdv::world::CoastMap& chart = wall_chart(1000.0);  // land from 1000 m north on
  SonarParams p = beam_sonar();
  p.coast_returns = true;
  p.coast_p_detect = 1.0;
  SonarSim s(p, 2);
  s.set_coast(&chart);
  const hal::SonarScan scan = s.ping(0, pose(920, 500, 50, 0.0), {obstacle(0, 1040, 500, 50, 10)});
  CHECK(scan.count > 0);
  LONGS_EQUAL(1, s.stats().occluded);
  LONGS_EQUAL(scan.count, s.stats().coast_echoes);  // everything seen is the coast
  // The firmware's tracker rejects every one of them by its chart (it has the same map).
  rdv::world::ObstacleTracker tracker;
  rdv::world::OperatingVolume vol;
  vol.north_max_m = vol.east_max_m = 2000.0f;
  CHECK(tracker.init(rdv::world::ObstacleTrackerConfig{}, vol) == rdv::Status::Ok);
  tracker.set_chart(&chart);
  hal::NavEstimate nav;
  nav.north_m = 920.0f;
  nav.east_m = 500.0f;
  nav.depth_m = 50.0f;
  nav.valid = true;
  CHECK(tracker.update(scan, nav) == rdv::Status::Ok);
  LONGS_EQUAL(scan.count, tracker.stats().rejected_coast);
  LONGS_EQUAL(0, tracker.stats().tracks_started);
  // Without the chart the echoes would start tracks: the check is what keeps them out.
  rdv::world::ObstacleTracker blind;
  CHECK(blind.init(rdv::world::ObstacleTrackerConfig{}, vol) == rdv::Status::Ok);
  CHECK(blind.update(scan, nav) == rdv::Status::Ok);
  CHECK(blind.stats().tracks_started > 0);
}

TEST(Sonar, TheRadiusComesFromTheReturnsNotFromTheTruth) {
  SonarParams p = beam_sonar();
  p.range_sigma_m = 0.5;  // per-beam range noise: the fit is not exact
  SonarSim s(p, 3);
  Moments err;
  for (int i = 0; i < 200; ++i) {
    const double r = 5.0 + 0.2 * i;  // 5..45 m at 80 m
    const hal::SonarScan scan = s.ping(0, pose(500, 500, 50, 0.0), {obstacle(0, 580 + r, 500, 50, r)});
    LONGS_EQUAL(1, scan.count);
    err.add(scan.contacts[0].radius_m - r);
    DOUBLES_EQUAL(0.0, scan.contacts[0].bearing_rad, 0.03);
    DOUBLES_EQUAL(80.0 + r, scan.contacts[0].range_m, 0.1 * r + 2.0);
  }
  CHECK(std::fabs(err.mean()) < 1.5);  // unbiased to a beam's footprint
  CHECK(err.sd() > 0.01);              // and estimated: the truth would have no error at all
  CHECK(err.sd() < 3.0);
}

TEST(Sonar, DetectionFallsWithRangeAndLaterForBiggerTargets) {
  SonarParams p;
  p.range_size_detection = true;
  SonarSim s(p, 4);
  const double p_near = s.detection_probability(40.0, 5.0), p_r50 = s.detection_probability(p.r50_m, 5.0);
  CHECK(p_near > 0.85 * p.p_detect);
  DOUBLES_EQUAL(0.5 * p.p_detect, p_r50, 1e-9);
  CHECK(s.detection_probability(p.r50_m, 20.0) > 0.9 * p.p_detect);  // r50 doubles for 4x the radius
  CHECK(s.detection_probability(p.r50_m + 30.0, 5.0) < 0.1);
  p.range_size_detection = false;
  SonarSim flat(p, 4);
  DOUBLES_EQUAL(p.p_detect, flat.detection_probability(p.r50_m + 30.0, 5.0), 0.0);
}

TEST(Sonar, DetectsInFieldOfViewNotBehindNorOutside) {
  SonarSim s(noiseless_sonar(), 1);
  const VehiclePose v = pose(1000, 1000, 50, 0.0);
  // Ahead at 60 m.
  hal::SonarScan scan = s.ping(0, v, {obstacle(1, 1060, 1000, 50, 5)});
  LONGS_EQUAL(1, scan.count);
  DOUBLES_EQUAL(60.0, scan.contacts[0].range_m, 1e-4);
  DOUBLES_EQUAL(0.0, scan.contacts[0].bearing_rad, 1e-6);
  DOUBLES_EQUAL(0.0, scan.contacts[0].elevation_rad, 1e-6);
  DOUBLES_EQUAL(5.0, scan.contacts[0].radius_m, 1e-6);
  // 45 deg to starboard (east of a north-going vehicle): positive bearing.
  scan = s.ping(0, v, {obstacle(2, 1000 + 50 * std::cos(45 * kDeg), 1000 + 50 * std::sin(45 * kDeg), 50, 2)});
  LONGS_EQUAL(1, scan.count);
  DOUBLES_EQUAL(45.0 * kDeg, scan.contacts[0].bearing_rad, 1e-6);
  // Behind, beyond the side of the FOV (75 deg, small), beyond range, too high: nothing.
  scan = s.ping(0, v,
                {obstacle(3, 940, 1000, 50, 5),
                 obstacle(4, 1000 + 80 * std::cos(75 * kDeg), 1000 + 80 * std::sin(75 * kDeg), 50, 1),
                 obstacle(5, 1200, 1000, 50, 5), obstacle(6, 1060, 1000, 10, 3)});
  LONGS_EQUAL(0, scan.count);
  // A big sphere whose centre is outside the FOV but whose edge overlaps it is seen.
  scan = s.ping(0, v, {obstacle(7, 1000 + 80 * std::cos(75 * kDeg), 1000 + 80 * std::sin(75 * kDeg), 50, 30)});
  LONGS_EQUAL(1, scan.count);
  // Range is to the near surface for the range gate: centre 150 m, radius 40 -> surface 110 m.
  scan = s.ping(0, v, {obstacle(8, 1150, 1000, 50, 40)});
  LONGS_EQUAL(1, scan.count);
  DOUBLES_EQUAL(150.0, scan.contacts[0].range_m, 1e-4);  // reported to the centre by default
  // Heading east: an obstacle to the east is dead ahead; one above is at positive elevation.
  scan = s.ping(0, pose(1000, 1000, 50, kPi / 2), {obstacle(9, 1000, 1050, 45, 1)});
  LONGS_EQUAL(1, scan.count);
  DOUBLES_EQUAL(0.0, scan.contacts[0].bearing_rad, 1e-6);
  DOUBLES_EQUAL(std::atan2(5.0, 50.0), scan.contacts[0].elevation_rad, 1e-6);
  // Nose up 5 deg: a level obstacle ahead appears 5 deg below the body x axis.
  scan = s.ping(0, pose(1000, 1000, 50, 0.0, 5 * kDeg), {obstacle(10, 1080, 1000, 50, 1)});
  LONGS_EQUAL(1, scan.count);
  DOUBLES_EQUAL(-5.0 * kDeg, scan.contacts[0].elevation_rad, 1e-6);
  DOUBLES_EQUAL(80.0, scan.contacts[0].range_m, 1e-4);
}

TEST(Sonar, ContactsMapBackToTruthThroughTheTrackerConversion) {
  // world::ObstacleTracker::contact_to_ned is the firmware's independent inverse of the sonar
  // geometry: noiseless contacts must land on the true centres for any heading and pitch.
  SonarSim s(noiseless_sonar(), 3);
  Pcg32 g(99, 1);
  for (int k = 0; k < 200; ++k) {
    const double heading = g.uniform(-kPi, kPi), pitch = g.uniform(-15 * kDeg, 15 * kDeg);
    const VehiclePose v = pose(1500, 1500, 100, heading, pitch);
    // A point 30-100 m away, inside the FOV (bearing +-50, elevation +-7 relative to the body).
    const double r = g.uniform(30, 100), b = g.uniform(-50 * kDeg, 50 * kDeg), el = g.uniform(-7 * kDeg, 7 * kDeg);
    hal::SonarContact c;
    c.range_m = static_cast<float>(r);
    c.bearing_rad = static_cast<float>(b);
    c.elevation_rad = static_cast<float>(el);
    hal::NavEstimate nav;
    nav.north_m = v.position_m.x();
    nav.east_m = v.position_m.y();
    nav.depth_m = v.position_m.z();
    nav.heading_rad = static_cast<float>(heading);
    nav.pitch_rad = static_cast<float>(pitch);
    const Vec3f p = world::ObstacleTracker::contact_to_ned(c, nav, false);
    const hal::SonarScan scan = s.ping(0, v, {obstacle(1, p.x(), p.y(), p.z(), 2.0)});
    LONGS_EQUAL(1, scan.count);
    const Vec3f back = world::ObstacleTracker::contact_to_ned(scan.contacts[0], nav, false);
    CHECK((back - p).norm() < 0.02f);
  }
}

TEST(Sonar, MissedDetectionRateMatchesPDetect) {
  SonarParams p = noiseless_sonar();
  p.p_detect = 0.7;
  SonarSim s(p, 11);
  const int n = 20000;
  int hits = 0;
  for (int i = 0; i < n; ++i) hits += s.ping(0, pose(0, 0, 50, 0), {obstacle(1, 50, 0, 50, 3)}).count;
  const double sigma = std::sqrt(0.7 * 0.3 / n);
  DOUBLES_EQUAL(0.7, static_cast<double>(hits) / n, 4.0 * sigma);
  LONGS_EQUAL(n, s.stats().in_view);
  LONGS_EQUAL(n - hits, s.stats().missed);
}

TEST(Sonar, FalseContactsArePoissonAndUniformOverTheSector) {
  SonarParams p = noiseless_sonar();
  p.false_contacts_per_ping = 1.5;
  SonarSim s(p, 12);
  const int n = 20000;
  Moments count;
  int inner = 0, total = 0;
  const double r_mid = 60.0;
  for (int i = 0; i < n; ++i) {
    const hal::SonarScan scan = s.ping(0, pose(0, 0, 50, 0.3), {});
    count.add(scan.count);
    for (int k = 0; k < scan.count; ++k) {
      const hal::SonarContact& c = scan.contacts[k];
      CHECK(c.range_m >= p.min_range_m && c.range_m <= p.max_range_m);
      CHECK(std::fabs(c.bearing_rad) <= 60.0 * kDeg + 1e-6);
      CHECK(std::fabs(c.elevation_rad) <= 10.0 * kDeg + 1e-6);
      inner += c.range_m < r_mid;
      ++total;
    }
  }
  DOUBLES_EQUAL(1.5, count.mean(), 4.0 * std::sqrt(1.5 / n));
  DOUBLES_EQUAL(1.5, count.var(), 0.1);  // Poisson: variance = mean
  // Uniform over the area: P(r < r_mid) = (r_mid^2 - r0^2) / (r1^2 - r0^2).
  const double q = (r_mid * r_mid - 1.0) / (120.0 * 120.0 - 1.0);
  DOUBLES_EQUAL(q, static_cast<double>(inner) / total, 4.0 * std::sqrt(q * (1 - q) / total));
}

TEST(Sonar, PoissonDrawMatchesThePmf) {
  Pcg32 g = derive_rng(5, 77);
  const int n = 50000;
  int zeros = 0, twos = 0;
  for (int i = 0; i < n; ++i) {
    const int k = poisson(g, 0.8);
    zeros += k == 0;
    twos += k == 2;
  }
  const double p0 = std::exp(-0.8), p2 = std::exp(-0.8) * 0.32;
  DOUBLES_EQUAL(p0, static_cast<double>(zeros) / n, 4.0 * std::sqrt(p0 * (1 - p0) / n));
  DOUBLES_EQUAL(p2, static_cast<double>(twos) / n, 4.0 * std::sqrt(p2 * (1 - p2) / n));
}

TEST(Sonar, NoiseMatchesSigmas) {
  SonarParams p = noiseless_sonar();
  p.range_sigma_m = 0.8;
  p.bearing_sigma_deg = 1.0;
  p.radius_sigma_m = 0.5;
  SonarSim s(p, 13);
  Moments range, bearing, radius;
  for (int i = 0; i < 20000; ++i) {
    const hal::SonarScan scan = s.ping(0, pose(0, 0, 50, 0), {obstacle(1, 70, 0, 50, 6)});
    range.add(scan.contacts[0].range_m - 70.0);
    bearing.add(scan.contacts[0].bearing_rad);
    radius.add(scan.contacts[0].radius_m - 6.0);
  }
  // sd of a sample sd is sigma / sqrt(2 n): 0.5 % here; allow 3 %.
  DOUBLES_EQUAL(0.8, range.sd(), 0.03 * 0.8);
  DOUBLES_EQUAL(1.0 * kDeg, bearing.sd(), 0.03 * kDeg);
  DOUBLES_EQUAL(0.5, radius.sd(), 0.03 * 0.5);
  DOUBLES_EQUAL(0.0, range.mean(), 4.0 * 0.8 / std::sqrt(20000.0));
}

TEST(Sonar, CapsAtHalLimitKeepingTheNearest) {
  SonarSim s(noiseless_sonar(), 14);
  std::vector<TruthObstacle> many;
  for (int i = 0; i < 40; ++i) many.push_back(obstacle(i, 110 - 2.0 * i, (i % 5) - 2.0, 50, 0.5));
  const hal::SonarScan scan = s.ping(5, pose(0, 0, 50, 0), many);
  LONGS_EQUAL(hal::kSonarMaxContacts, scan.count);
  LONGS_EQUAL(8, s.stats().dropped_cap);
  for (int k = 1; k < scan.count; ++k) CHECK(scan.contacts[k - 1].range_m <= scan.contacts[k].range_m);
  // Obstacle i is at ~110 - 2 i m: the 32 nearest are i = 39..8, so the farthest kept is ~94 m.
  DOUBLES_EQUAL(32.0, scan.contacts[0].range_m, 0.1);
  DOUBLES_EQUAL(94.0, scan.contacts[scan.count - 1].range_m, 0.1);
  UNSIGNED_LONGS_EQUAL(5, scan.time_us);
}

TEST_GROUP(Hadcp){};

TEST(Hadcp, CellRangesAndPositionsAlongTheBeam) {
  HadcpParams p;
  p.heading_sigma_deg = 0.0;  // the geometry with the true heading
  p.noise_fraction = 0.0;
  p.noise_floor_mps = 0.0;
  p.mount_angle_deg = 90.0;  // starboard-looking
  HadcpSim h(p, 1);
  // A field whose velocity encodes the sampling position: (n, e) / 1000.
  std::vector<Eigen::Vector3d> where;
  const CurrentFn field = [&](double n, double e, double d, double t) {
    where.push_back(Eigen::Vector3d(n, e, d));
    (void)t;
    return Eigen::Vector3d(n / 1000.0, e / 1000.0, 0.0);
  };
  const double heading = 30.0 * kDeg;
  const hal::HadcpProfile prof = h.ping(8000000, pose(500, 700, 40, heading), field);
  LONGS_EQUAL(22, prof.count);
  UNSIGNED_LONGS_EQUAL(8000000, prof.time_us);
  DOUBLES_EQUAL(40.0, prof.depth_m, 1e-6);
  DOUBLES_EQUAL(120.0 * kDeg, prof.beam_heading_rad, 1e-6);
  for (int i = 0; i < prof.count; ++i) {
    const double r = 2.0 + 4.0 * (i + 0.5);  // blank + centre of cell i
    DOUBLES_EQUAL(r, prof.cells[i].range_m, 1e-5);
    const double n = 500 + r * std::cos(120 * kDeg), e = 700 + r * std::sin(120 * kDeg);
    DOUBLES_EQUAL(n, where[i].x(), 1e-9);
    DOUBLES_EQUAL(e, where[i].y(), 1e-9);
    DOUBLES_EQUAL(40.0, where[i].z(), 0.0);
    DOUBLES_EQUAL(n / 1000.0, prof.cells[i].vel_north_mps, 1e-6);
    DOUBLES_EQUAL(e / 1000.0, prof.cells[i].vel_east_mps, 1e-6);
  }
  DOUBLES_EQUAL(88.0, prof.cells[21].range_m, 1e-5);  // last cell centre ~90 m
}

// The compass error turns the whole profile: each cell's velocity is the true current rotated by
// the ping's heading error, whose spread is heading_sigma_deg; the reported beam heading carries it.
TEST(Hadcp, TheHeadingErrorTurnsTheProfile) {
  HadcpParams p;
  p.heading_sigma_deg = 1.0;
  p.noise_fraction = p.noise_floor_mps = 0.0;
  p.bad_cell_probability = 0.0;
  HadcpSim h(p, 9);
  const Eigen::Vector3d c(0.5, 0.0, 0.0);
  const CurrentFn uniform = [&](double, double, double, double) { return c; };
  Moments turn;
  for (int i = 0; i < 2000; ++i) {
    const hal::HadcpProfile prof = h.ping(static_cast<hal::TimeUs>(i) * 4000000u, pose(0, 0, 50, 0.0), uniform);
    const double a0 = std::atan2(prof.cells[0].vel_east_mps, prof.cells[0].vel_north_mps);
    const double a1 = std::atan2(prof.cells[p.cell_count - 1].vel_east_mps, prof.cells[p.cell_count - 1].vel_north_mps);
    DOUBLES_EQUAL(a0, a1, 1e-6);                     // one error per ping, the whole profile
    DOUBLES_EQUAL(a0, prof.beam_heading_rad, 1e-5);  // beam ahead: the same error on the heading
    turn.add(a0);
  }
  DOUBLES_EQUAL(0.0, turn.mean(), 4.0 * p.heading_sigma_deg * kDeg / std::sqrt(2000.0));
  DOUBLES_EQUAL(p.heading_sigma_deg * kDeg, turn.sd(), 0.1 * p.heading_sigma_deg * kDeg);
}

TEST(Hadcp, NoiseIsHalfAPercentOfSpeedPlusFloor) {
  HadcpParams p;
  p.heading_sigma_deg = 0.0;  // the velocity noise alone
  HadcpSim h(p, 2);
  const Eigen::Vector3d c(0.3, 0.4, 0.0);  // 0.5 m/s
  const CurrentFn uniform = [&](double, double, double, double) { return c; };
  VehiclePose v = pose(0, 0, 50, 0);
  v.ground_velocity_mps = Eigen::Vector3d(2.5, 0.0, 0.0);
  Moments du, dv, corr_near, corr_far;
  for (int k = 0; k < 2000; ++k) {
    const hal::HadcpProfile prof = h.ping(static_cast<hal::TimeUs>(k) * 4000000u, v, uniform);
    for (int i = 0; i < prof.count; ++i) {
      du.add(prof.cells[i].vel_north_mps - c.x());
      dv.add(prof.cells[i].vel_east_mps - c.y());
    }
    corr_near.add(prof.cells[0].correlation);
    corr_far.add(prof.cells[prof.count - 1].correlation);
  }
  // Relative to the instrument: |c - v| = |(-2.2, 0.4)|.
  const double sigma = 0.005 * std::hypot(-2.2, 0.4) + 0.002;
  DOUBLES_EQUAL(sigma, h.noise_sigma_mps(c.head<2>(), v.ground_velocity_mps.head<2>()), 1e-12);
  DOUBLES_EQUAL(sigma, du.sd(), 0.02 * sigma);
  DOUBLES_EQUAL(sigma, dv.sd(), 0.02 * sigma);
  DOUBLES_EQUAL(0.0, du.mean(), 4.0 * sigma / std::sqrt(du.n));
  DOUBLES_EQUAL(0.95, corr_near.mean(), 0.005);
  DOUBLES_EQUAL(0.75, corr_far.mean(), 0.005);
  DOUBLES_EQUAL(0.02, corr_near.sd(), 0.003);
  // Over ground instead: 0.5 % of 0.5 m/s + 2 mm/s.
  p.noise_relative_to_instrument = false;
  const HadcpSim g(p, 2);
  DOUBLES_EQUAL(0.0045, g.noise_sigma_mps(c.head<2>(), v.ground_velocity_mps.head<2>()), 1e-12);
}

TEST(Hadcp, BadCellsHaveLowCorrelation) {
  HadcpParams p;
  p.bad_cell_probability = 0.1;
  HadcpSim h(p, 3);
  int bad = 0, cells = 0;
  for (int k = 0; k < 1000; ++k) {
    const hal::HadcpProfile prof = h.ping(0, pose(0, 0, 50, 0), {});
    for (int i = 0; i < prof.count; ++i) {
      ++cells;
      if (prof.cells[i].correlation < 0.5f) ++bad;
    }
  }
  DOUBLES_EQUAL(0.1, static_cast<double>(bad) / cells, 4.0 * std::sqrt(0.09 / cells));
  LONGS_EQUAL(bad, h.stats().bad_cells);
}

TEST(Hadcp, BackendPingsEveryFourSeconds) {
  SilHadcp h(HadcpParams{}, 4);
  std::vector<hal::TimeUs> times;
  for (hal::TimeUs t = 0; t <= 100000000u; t += 20000u) {  // 100 s at 50 Hz frames
    h.update(t, pose(0, 0, 50, 0), {});
    hal::HadcpProfile prof;
    while (h.poll(prof)) times.push_back(prof.time_us);
  }
  LONGS_EQUAL(26, times.size());  // 0, 4, ..., 100 s
  for (std::size_t i = 0; i < times.size(); ++i) UNSIGNED_LONGS_EQUAL(i * 4000000u, times[i]);
}

TEST_GROUP(Navigation){};

TEST(Navigation, DriftStaysWithinBound) {
  NavigationParams p;  // sigma 3 m, tau 300 s, bound 10 m
  NavigationSim nav(p, 21);
  const VehiclePose v = pose(1000, 2000, 50, 0.5);
  Moments heading;
  double max_norm = 0.0;
  for (int k = 0; k <= 200000; ++k) {  // 20000 s at 10 Hz
    const hal::NavEstimate e = nav.sample(static_cast<hal::TimeUs>(k) * 100000u, v);
    const double dn = e.north_m - 1000.0, de = e.east_m - 2000.0;
    if (k == 0) {
      DOUBLES_EQUAL(0.0, dn, 0.0);  // starts at a fresh fix
      DOUBLES_EQUAL(0.0, de, 0.0);
    }
    max_norm = std::max(max_norm, std::hypot(dn, de));
    heading.add(std::remainder(static_cast<double>(e.heading_rad) - 0.5, 2 * kPi));
    CHECK(e.valid);
    DOUBLES_EQUAL(3.0, e.position_sigma_m, 1e-6);
    DOUBLES_EQUAL(50.0, e.depth_m, 0.6);  // 0.1 m white depth noise
  }
  CHECK(max_norm <= 10.0 + 1e-9);
  CHECK(max_norm > 5.0);  // it does drift
  DOUBLES_EQUAL(0.5 * kDeg, heading.sd(), 0.02 * 0.5 * kDeg);
}

TEST(Navigation, ErrorIsFirstOrderGaussMarkov) {
  // Sampled at 1 Hz for 1000 correlation times (the discrete step is exact for any dt):
  // stationary sd 3 m (the 10 m clamp at 3.3 sigma trims < 1 %), lag-tau autocorrelation
  // exp(-1). Bartlett: sd of the lag-tau estimate ~ 0.024 here; of the sd ~ 0.07 m.
  NavigationSim nav(NavigationParams{}, 23);
  std::vector<double> series;
  Moments en;
  for (int k = 0; k < 300000; ++k) {
    const hal::NavEstimate e = nav.sample(static_cast<hal::TimeUs>(k) * 1000000u, pose(0, 0, 50, 0));
    series.push_back(e.north_m);
    en.add(e.north_m);
  }
  DOUBLES_EQUAL(3.0, en.sd(), 0.3);
  DOUBLES_EQUAL(0.0, en.mean(), 0.6);
  std::vector<double> a(series.begin(), series.end() - 300), b(series.begin() + 300, series.end());
  DOUBLES_EQUAL(std::exp(-1.0), pearson(a, b), 0.1);
  std::vector<double> c(series.begin(), series.end() - 30), d(series.begin() + 30, series.end());
  DOUBLES_EQUAL(std::exp(-0.1), pearson(c, d), 0.05);
}

TEST(Navigation, TightBoundIsNeverExceeded) {
  NavigationParams p;
  p.position_sigma_m = 5.0;
  p.correlation_time_s = 50.0;
  p.position_bound_m = 2.0;
  NavigationSim nav(p, 22);
  for (int k = 0; k < 50000; ++k) {
    const hal::NavEstimate e = nav.sample(static_cast<hal::TimeUs>(k) * 100000u, pose(0, 0, 10, 0));
    CHECK(std::hypot(e.north_m, e.east_m) <= 2.0 + 1e-9);
  }
}

TEST_GROUP(Determinism){};

TEST(Determinism, SameSeedsSameOutputs) {
  SonarParams sp;
  sp.false_contacts_per_ping = 2.0;
  SonarSim s1(sp, 42), s2(sp, 42);
  HadcpSim h1(HadcpParams{}, 42), h2(HadcpParams{}, 42);
  NavigationSim n1(NavigationParams{}, 42), n2(NavigationParams{}, 42);
  const CurrentFn field = [](double n, double e, double, double t) {
    return Eigen::Vector3d(0.3 * std::sin(n / 300.0 + t / 100.0), 0.2 * std::cos(e / 200.0), 0.0);
  };
  const std::vector<TruthObstacle> obs = {obstacle(1, 60, 10, 50, 5), obstacle(2, 90, -30, 55, 8)};
  for (int k = 0; k < 500; ++k) {
    const hal::TimeUs t = static_cast<hal::TimeUs>(k) * 500000u;
    const VehiclePose v = pose(0, 0, 50, 0.01 * k);
    const hal::SonarScan a = s1.ping(t, v, obs), b = s2.ping(t, v, obs);
    LONGS_EQUAL(a.count, b.count);
    for (int i = 0; i < a.count; ++i) {
      CHECK(a.contacts[i].range_m == b.contacts[i].range_m);
      CHECK(a.contacts[i].bearing_rad == b.contacts[i].bearing_rad);
      CHECK(a.contacts[i].elevation_rad == b.contacts[i].elevation_rad);
      CHECK(a.contacts[i].radius_m == b.contacts[i].radius_m);
    }
    const hal::HadcpProfile ha = h1.ping(t, v, field), hb = h2.ping(t, v, field);
    for (int i = 0; i < ha.count; ++i) {
      CHECK(ha.cells[i].vel_north_mps == hb.cells[i].vel_north_mps);
      CHECK(ha.cells[i].correlation == hb.cells[i].correlation);
    }
    const hal::NavEstimate na = n1.sample(t, v), nb = n2.sample(t, v);
    CHECK(na.north_m == nb.north_m && na.east_m == nb.east_m && na.heading_rad == nb.heading_rad);
  }
}

TEST(Determinism, DifferentSeedsAndStreamsAreIndependent) {
  SonarParams sp = noiseless_sonar();
  sp.range_sigma_m = 1.0;
  SonarSim a(sp, 1), b(sp, 2), c(sp, 1, stream::kSonar + 1);  // other seed; second sonar instance
  HadcpParams hp;
  hp.noise_relative_to_instrument = false;
  HadcpSim h(hp, 1);  // same base seed, HADCP stream
  std::vector<double> ra, rb, rc, rh;
  const CurrentFn still = [](double, double, double, double) { return Eigen::Vector3d::Zero(); };
  for (int k = 0; k < 5000; ++k) {
    const std::vector<TruthObstacle> o = {obstacle(1, 50, 0, 50, 2)};
    ra.push_back(a.ping(0, pose(0, 0, 50, 0), o).contacts[0].range_m - 50.0);
    rb.push_back(b.ping(0, pose(0, 0, 50, 0), o).contacts[0].range_m - 50.0);
    rc.push_back(c.ping(0, pose(0, 0, 50, 0), o).contacts[0].range_m - 50.0);
    rh.push_back(h.ping(0, pose(0, 0, 50, 0), still).cells[0].vel_north_mps);
  }
  const double bound = 4.0 / std::sqrt(5000.0);  // |r| of independent samples ~ N(0, 1/n)
  CHECK(std::fabs(pearson(ra, rb)) < bound);
  CHECK(std::fabs(pearson(ra, rc)) < bound);
  CHECK(std::fabs(pearson(ra, rh)) < bound);
  CHECK(ra != rb);
}

namespace {
// FNV-1a over the bytes of each value (floats/doubles as their IEEE bits).
struct Fnv {
  std::uint64_t h = 1469598103934665603ull;
  template <typename T>
  void add(T v) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    for (unsigned char c : b) {
      h ^= c;
      h *= 1099511628211ull;
    }
  }
};
}  // namespace

namespace {
// FNV-1a of 200 pings of sonar, HADCP and navigation from seed 42.
std::uint64_t sensor_hash(SonarParams sp, HadcpParams hp) {
  sp.false_contacts_per_ping = 1.0;
  SonarSim s(sp, 42);
  hp.bad_cell_probability = 0.05;
  HadcpSim h(hp, 42);
  NavigationSim n(NavigationParams{}, 42);
  const CurrentFn field = [](double nn, double e, double, double t) {
    return Eigen::Vector3d(0.3 * rdv::fm::sin(nn / 300.0 + t / 100.0), 0.2 * rdv::fm::cos(e / 200.0), 0.0);
  };
  const std::vector<TruthObstacle> obs = {obstacle(1, 60, 10, 50, 5), obstacle(2, 90, -30, 55, 8)};
  Fnv f;
  for (int k = 0; k < 200; ++k) {
    const hal::TimeUs t = static_cast<hal::TimeUs>(k) * 500000u;
    VehiclePose v = pose(0.5 * k, 0.1 * k, 50, 0.01 * k, 0.001 * k);
    v.ground_velocity_mps = Eigen::Vector3d(2.0, 0.3, 0.0);
    const hal::SonarScan a = s.ping(t, v, obs);
    f.add(a.count);
    for (int i = 0; i < a.count; ++i) {
      f.add(a.contacts[i].range_m);
      f.add(a.contacts[i].bearing_rad);
      f.add(a.contacts[i].elevation_rad);
      f.add(a.contacts[i].radius_m);
    }
    const hal::HadcpProfile p = h.ping(t, v, field);
    f.add(p.beam_heading_rad);
    for (int i = 0; i < p.count; ++i) {
      f.add(p.cells[i].vel_north_mps);
      f.add(p.cells[i].vel_east_mps);
      f.add(p.cells[i].correlation);
    }
    const hal::NavEstimate e = n.sample(t, v);
    f.add(e.north_m);
    f.add(e.east_m);
    f.add(e.depth_m);
    f.add(e.heading_rad);
    f.add(e.vel_north_mps);
  }
  return f.h;
}
}  // namespace

// The same seed gives bit-identical outputs on every target (rdv::fm math, no FMA contraction,
// Eigen unvectorised): these hashes are the same on x86-64 and on aarch64 under qemu.
TEST(Determinism, GoldenHashOfSensorOutputs) {
  // The idealised sonar and a compass-true HADCP: the hash of issue 5, unchanged by the beam model.
  HadcpParams hp;
  hp.heading_sigma_deg = 0.0;
  const std::uint64_t ideal = sensor_hash(SonarParams::idealised(), hp);
  std::printf("sensor golden hash (idealised) %016llx\n", static_cast<unsigned long long>(ideal));
  UNSIGNED_LONGS_EQUAL(0x1d4a7bdc59fb4b83ull, ideal);
}

TEST(Determinism, GoldenHashOfTheRealSensors) {
  // The defaults: the beam model (occlusion, coast echoes, the radius from the returns, detection by
  // range and size) and a 1-degree compass error on the HADCP. Recorded on x86-64 (the sil tests
  // are not in the aarch64 preset).
  const std::uint64_t real = sensor_hash(SonarParams{}, HadcpParams{});
  std::printf("sensor golden hash (defaults) %016llx\n", static_cast<unsigned long long>(real));
  UNSIGNED_LONGS_EQUAL(0xcf16ffb18f96c3cdull, real);
}
