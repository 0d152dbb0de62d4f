// CurrentField: trilinear sampling, forecast validation and HADCP blending, checked against
// analytic fields written here (no sil/ code: this suite also runs on aarch64 under qemu).
#include <cmath>
#include <cstdint>
#include <limits>

#include "firmware/core/fmath.hpp"
#include "firmware/core/rng.hpp"
#include "firmware/world/current_field.hpp"

#include <CppUTest/TestHarness.h>

using rdv::Status;
using rdv::Vec3f;
using rdv::world::CurrentField;

namespace {

constexpr std::size_t kN = rdv::cap::kCurrentMaxNodesXY * rdv::cap::kCurrentMaxNodesXY * rdv::cap::kCurrentMaxLayers;
// Large objects are static (never on the test's stack).
CurrentField g_field;
float g_u[kN], g_v[kN], g_w[kN];

struct Grid {
  std::uint16_t nx, ny, nz;
  float dxy, dz, n0, e0, d0;
};

// Fills the arrays with f(north, east, depth) at the nodes and returns the view.
template <typename F>
rdv::hal::CurrentForecastView make(const Grid& g, F&& f) {
  for (std::size_t k = 0; k < g.nz; ++k)
    for (std::size_t j = 0; j < g.ny; ++j)
      for (std::size_t i = 0; i < g.nx; ++i) {
        const std::size_t q = (k * g.ny + j) * g.nx + i;
        const Vec3f c = f(g.n0 + g.dxy * static_cast<float>(i), g.e0 + g.dxy * static_cast<float>(j),
                          g.d0 + g.dz * static_cast<float>(k));
        g_u[q] = c.x();
        g_v[q] = c.y();
        g_w[q] = c.z();
      }
  rdv::hal::CurrentForecastView v;
  v.u_mps = g_u;
  v.v_mps = g_v;
  v.w_mps = g_w;
  v.nx = g.nx;
  v.ny = g.ny;
  v.nz = g.nz;
  v.spacing_xy_m = g.dxy;
  v.spacing_z_m = g.dz;
  v.origin_north_m = g.n0;
  v.origin_east_m = g.e0;
  v.origin_depth_m = g.d0;
  return v;
}

Vec3f linear(float n, float e, float d) {
  return Vec3f(0.1f + 1e-4f * n - 2e-4f * e + 3e-4f * d, -0.2f + 2e-4f * n + 1e-4f * e - 1e-4f * d,
               0.01f + 1e-5f * n + 1e-5f * e + 2e-5f * d);
}

const Grid kGrid{20, 24, 6, 100.0f, 50.0f, -500.0f, 200.0f, 10.0f};

float nan() { return std::numeric_limits<float>::quiet_NaN(); }
float inf() { return std::numeric_limits<float>::infinity(); }

}  // namespace

// ------------------------------------------------------------------------------------------------
TEST_GROUP(CurrentFieldSampling){void setup() override{CHECK(g_field.init(make(kGrid, linear)) == Status::Ok);
}
}
;

TEST(CurrentFieldSampling, ExactOnLinearFieldInside) {
  rdv::Pcg32 rng(11u, 3u);
  for (int t = 0; t < 2000; ++t) {
    const float n = rng.uniformf(-500.0f, -500.0f + 1900.0f), e = rng.uniformf(200.0f, 200.0f + 2300.0f),
                d = rng.uniformf(10.0f, 260.0f);
    const Vec3f s = g_field.sample(n, e, d), r = linear(n, e, d);
    DOUBLES_EQUAL(r.x(), s.x(), 2e-6);
    DOUBLES_EQUAL(r.y(), s.y(), 2e-6);
    DOUBLES_EQUAL(r.z(), s.z(), 2e-6);
  }
}

TEST(CurrentFieldSampling, NodesAreReproducedAndTrilinearCrossTermIsExact) {
  // f = n*e*d (trilinear) is reproduced exactly by trilinear interpolation, unlike a quadratic.
  auto tri = [](float n, float e, float d) { return Vec3f(1e-7f * n * e * d, 0.0f, 0.0f); };
  const Grid g{5, 5, 3, 10.0f, 10.0f, 0.0f, 0.0f, 0.0f};
  CHECK(g_field.init(make(g, tri)) == Status::Ok);
  DOUBLES_EQUAL(1e-7 * 10 * 20 * 10, g_field.sample(10.0f, 20.0f, 10.0f).x(), 1e-9);
  DOUBLES_EQUAL(1e-7 * 15 * 25 * 5, g_field.sample(15.0f, 25.0f, 5.0f).x(), 1e-9);
  DOUBLES_EQUAL(1e-7 * 37 * 3 * 17, g_field.sample(37.0f, 3.0f, 17.0f).x(), 1e-9);
}

TEST(CurrentFieldSampling, ClampsOutsideTheGrid) {
  const float n1 = -500.0f + 1900.0f, e1 = 200.0f + 2300.0f, d1 = 260.0f;
  const Vec3f edge = g_field.sample(n1, e1, d1), corner0 = g_field.sample(-500.0f, 200.0f, 10.0f);
  const Vec3f far = g_field.sample(1e6f, 1e6f, 1e6f), near0 = g_field.sample(-1e6f, -1e6f, -1e6f);
  DOUBLES_EQUAL(edge.x(), far.x(), 0.0);
  DOUBLES_EQUAL(edge.y(), far.y(), 0.0);
  DOUBLES_EQUAL(corner0.x(), near0.x(), 0.0);
  DOUBLES_EQUAL(corner0.z(), near0.z(), 0.0);
  // Outside along one axis only: the value at the edge of that axis, linear along the others.
  const Vec3f side = g_field.sample(-900.0f, 1000.0f, 100.0f), ref = linear(-500.0f, 1000.0f, 100.0f);
  DOUBLES_EQUAL(ref.x(), side.x(), 2e-6);
  DOUBLES_EQUAL(ref.y(), side.y(), 2e-6);
}

TEST(CurrentFieldSampling, NonFinitePositionGivesZero) {
  CHECK(g_field.sample(nan(), 0.0f, 0.0f).isZero());
  CHECK(g_field.sample(0.0f, inf(), 0.0f).isZero());
}

TEST(CurrentFieldSampling, SingleLayerGridIsTwoDimensional) {
  const Grid g{4, 4, 1, 10.0f, 0.0f, 0.0f, 0.0f, 0.0f};
  CHECK(g_field.init(make(g, linear)) == Status::Ok);
  const Vec3f a = g_field.sample(12.0f, 17.0f, 0.0f), b = g_field.sample(12.0f, 17.0f, 500.0f);
  DOUBLES_EQUAL(linear(12.0f, 17.0f, 0.0f).x(), a.x(), 2e-6);
  DOUBLES_EQUAL(a.x(), b.x(), 0.0);
}

// ------------------------------------------------------------------------------------------------
TEST_GROUP(CurrentFieldValidation) {
  rdv::hal::CurrentForecastView good;
  void setup() override { good = make(kGrid, linear); }
  void check_rejected(const rdv::hal::CurrentForecastView& v, Status expected, bool reinit_good = true) {
    if (reinit_good) CHECK(g_field.init(good) == Status::Ok);
    const std::uint32_t version = g_field.version();
    const Status s = g_field.init(v);
    STRCMP_EQUAL(rdv::to_string(expected), rdv::to_string(s));
    CHECK_FALSE(g_field.ready());
    CHECK(g_field.sample(0.0f, 500.0f, 50.0f).isZero());
    UNSIGNED_LONGS_EQUAL(version, g_field.version());
  }
};

TEST(CurrentFieldValidation, AcceptsGoodForecastAndBumpsVersion) {
  const std::uint32_t before = g_field.version();
  CHECK(g_field.init(good) == Status::Ok);
  CHECK(g_field.ready());
  UNSIGNED_LONGS_EQUAL(before + 1, g_field.version());
}

TEST(CurrentFieldValidation, RejectsNullArrays) {
  rdv::hal::CurrentForecastView v = good;
  v.v_mps = nullptr;
  check_rejected(v, Status::InvalidArgument);
}

TEST(CurrentFieldValidation, RejectsSizesBeyondCapacityOrDegenerate) {
  rdv::hal::CurrentForecastView v = good;
  v.nx = static_cast<std::uint16_t>(rdv::cap::kCurrentMaxNodesXY + 1);
  check_rejected(v, Status::Full);
  v = good;
  v.nz = static_cast<std::uint16_t>(rdv::cap::kCurrentMaxLayers + 1);
  check_rejected(v, Status::Full);
  v = good;
  v.ny = 1;
  check_rejected(v, Status::InvalidArgument);
  v = good;
  v.nz = 0;
  check_rejected(v, Status::InvalidArgument);
}

TEST(CurrentFieldValidation, RejectsBadSpacingAndOrigin) {
  rdv::hal::CurrentForecastView v = good;
  v.spacing_xy_m = 0.0f;
  check_rejected(v, Status::InvalidArgument);
  v = good;
  v.spacing_z_m = -5.0f;
  check_rejected(v, Status::InvalidArgument);
  v = good;
  v.spacing_xy_m = nan();
  check_rejected(v, Status::NotFinite);
  v = good;
  v.origin_east_m = inf();
  check_rejected(v, Status::NotFinite);
}

TEST(CurrentFieldValidation, RejectsNonFiniteOrAbsurdValues) {
  const std::size_t q = (3 * kGrid.ny + 7) * kGrid.nx + 11;
  const float keep_w = g_w[q], keep_u = g_u[q];
  CHECK(g_field.init(good) == Status::Ok);
  g_w[q] = nan();
  check_rejected(good, Status::NotFinite, false);
  g_w[q] = keep_w;
  CHECK(g_field.init(good) == Status::Ok);
  g_u[q] = -25.0f;  // beyond kForecastMaxSpeedMps
  check_rejected(good, Status::OutOfRange, false);
  g_u[q] = keep_u;
}

// ------------------------------------------------------------------------------------------------
namespace {

// The "truth" the HADCP sees in these tests: a smooth analytic eddy unlike the forecast.
Vec3f eddy(float n, float e, float) {
  const float dn = (n - 1500.0f) / 600.0f, de = (e - 1500.0f) / 600.0f;
  const float g = rdv::fm::expf(-(dn * dn + de * de));
  return Vec3f(-0.6f * de * g + 0.2f, 0.6f * dn * g - 0.1f, 0.0f);
}
Vec3f zero_field(float, float, float) { return Vec3f::Zero(); }

const Grid kOcean{36, 36, 11, 100.0f, 100.0f, 0.0f, 0.0f, 0.0f};

rdv::hal::NavEstimate nav_at(double n, double e, rdv::hal::TimeUs t) {
  rdv::hal::NavEstimate nav;
  nav.time_us = t;
  nav.north_m = n;
  nav.east_m = e;
  nav.depth_m = 150.0;
  nav.valid = true;
  return nav;
}

// 23 cells every 4 m from 8 m, measuring the eddy (no noise).
rdv::hal::HadcpProfile profile_of_truth(const rdv::hal::NavEstimate& nav, float heading, float depth) {
  rdv::hal::HadcpProfile p;
  p.time_us = nav.time_us;
  p.beam_heading_rad = heading;
  p.depth_m = depth;
  p.count = 23;
  for (std::uint8_t c = 0; c < p.count; ++c) {
    const float r = 8.0f + 4.0f * c;
    const float n = static_cast<float>(nav.north_m) + r * std::cos(heading);
    const float e = static_cast<float>(nav.east_m) + r * std::sin(heading);
    const Vec3f t = eddy(n, e, depth);
    p.cells[c] = rdv::hal::HadcpCell{r, t.x(), t.y(), 0.9f};
  }
  return p;
}

float horiz_err(float n, float e, float d) {
  const Vec3f s = g_field.sample(n, e, d), t = eddy(n, e, d);
  return std::hypot(s.x() - t.x(), s.y() - t.y());
}

}  // namespace

TEST_GROUP(CurrentFieldHadcp){void setup() override{CHECK(g_field.init(make(kOcean, zero_field)) == Status::Ok);
g_field.reset_stats();
g_field.set_significance_mps(1e6f);  // tests that care set their own
}
}
;

TEST(CurrentFieldHadcp, PullsEstimateTowardTruthNearVehicleOnly) {
  const float depth = 150.0f;
  const float e_near0 = horiz_err(1230.0f, 1240.0f, depth);
  const Vec3f far_before = g_field.node(5, 30, 1);
  float err = e_near0;
  for (int step = 0; step < 8; ++step) {
    const auto nav = nav_at(1200.0, 1200.0, 1000000u * (step + 1));
    CHECK(g_field.assimilate(profile_of_truth(nav, 0.785f, depth), nav) == Status::Ok);
    const float e_now = horiz_err(1230.0f, 1240.0f, depth);
    CHECK(e_now < err);  // every profile helps
    err = e_now;
  }
  CHECK(err < 0.25f * e_near0);
  // Far away (2.5 km off, other depth): bit-identical.
  const Vec3f far_after = g_field.node(5, 30, 1);
  DOUBLES_EQUAL(far_before.x(), far_after.x(), 0.0);
  DOUBLES_EQUAL(far_before.y(), far_after.y(), 0.0);
  // Beyond 3 sigma horizontally (> 3 nodes from every cell): unchanged; more than 1.5 vertical
  // spacings from the profile depth (plane 4 is 250 m below 150 m): unchanged.
  CHECK(g_field.node(18, 18, 1).isZero());
  CHECK(g_field.node(12, 12, 4).isZero());
  CHECK_FALSE(g_field.node(12, 12, 3).isZero());  // 1.5 spacings: inside the cut
  // w is never touched by a horizontal profiler.
  DOUBLES_EQUAL(0.0, g_field.node(12, 12, 1).z(), 0.0);
  UNSIGNED_LONGS_EQUAL(8, g_field.stats().profiles_used);
  UNSIGNED_LONGS_EQUAL(8 * 23, g_field.stats().cells_used);
  UNSIGNED_LONGS_EQUAL(0, g_field.stats().cells_rejected);
}

TEST(CurrentFieldHadcp, ACellNudgesOnlyTheNodesWithinThreeSigma) {
  // One cell exactly on node (10, 10) (1000 m, 1000 m): the 3-sigma cut is a circle of 3 nodes,
  // so (12, 12) (distance^2 8) and (13, 10) (9) move, while (13, 11) (10) and (12, 13) (13),
  // inside the square the spreading visits, do not.
  const auto nav = nav_at(992.0, 1000.0, 1000000u);
  rdv::hal::HadcpProfile p;
  p.time_us = nav.time_us;
  p.beam_heading_rad = 0.0f;  // north
  p.depth_m = 100.0f;         // on layer 1
  p.count = 1;
  p.cells[0] = rdv::hal::HadcpCell{8.0f, 1.0f, 0.0f, 0.9f};
  CHECK(g_field.assimilate(p, nav) == Status::Ok);
  CHECK(g_field.node(10, 10, 1).x() > 0.0f);
  CHECK(g_field.node(12, 12, 1).x() > 0.0f);
  CHECK(g_field.node(13, 10, 1).x() > 0.0f);
  CHECK(g_field.node(13, 11, 1).isZero());
  CHECK(g_field.node(12, 13, 1).isZero());
  CHECK(g_field.node(7, 9, 1).isZero());
}

TEST(CurrentFieldHadcp, CorrectionNeverExceedsGainTimesInnovation) {
  // Constant innovation d everywhere: every node moves by at most gain * d, in d's direction.
  const auto nav = nav_at(1500.0, 1500.0, 1000000u);
  rdv::hal::HadcpProfile p = profile_of_truth(nav, 0.0f, 100.0f);
  for (std::uint8_t c = 0; c < p.count; ++c) {
    p.cells[c].vel_north_mps = 1.0f;
    p.cells[c].vel_east_mps = 0.0f;
  }
  CHECK(g_field.assimilate(p, nav) == Status::Ok);
  float max_u = 0.0f;
  for (std::uint16_t j = 0; j < 36; ++j)
    for (std::uint16_t i = 0; i < 36; ++i) {
      const Vec3f v = g_field.node(i, j, 1);
      CHECK(v.x() >= 0.0f);
      DOUBLES_EQUAL(0.0, v.y(), 1e-7);
      max_u = v.x() > max_u ? v.x() : max_u;
    }
  CHECK(max_u <= CurrentField::kBlendGain + 1e-6f);
  CHECK(max_u > 0.5f * CurrentField::kBlendGain);
  DOUBLES_EQUAL(max_u, g_field.stats().last_max_correction_mps, 1e-6);
}

TEST(CurrentFieldHadcp, BadCellsAreRejectedCountedAndNotStored) {
  const auto nav = nav_at(1200.0, 1200.0, 1000000u);
  rdv::hal::HadcpProfile p = profile_of_truth(nav, 0.3f, 150.0f);
  p.count = 8;
  p.cells[0].vel_north_mps = nan();
  p.cells[1].range_m = inf();
  p.cells[2].range_m = 0.0f;
  p.cells[3].range_m = 151.0f;
  p.cells[4].vel_east_mps = 5.5f;
  p.cells[5].correlation = 0.2f;
  p.cells[6].correlation = nan();
  p.cells[7].vel_north_mps = -inf();
  CHECK(g_field.assimilate(p, nav) == Status::Empty);
  for (std::uint16_t j = 0; j < 36; ++j)
    for (std::uint16_t i = 0; i < 36; ++i)
      for (std::uint16_t k = 0; k < 11; ++k) CHECK(g_field.node(i, j, k).isZero());
  const auto& st = g_field.stats();
  UNSIGNED_LONGS_EQUAL(8, st.cells_rejected);
  UNSIGNED_LONGS_EQUAL(4, st.cell_reasons.not_finite);
  UNSIGNED_LONGS_EQUAL(2, st.cell_reasons.bad_range);
  UNSIGNED_LONGS_EQUAL(1, st.cell_reasons.too_fast);
  UNSIGNED_LONGS_EQUAL(1, st.cell_reasons.low_correlation);
  UNSIGNED_LONGS_EQUAL(0, st.cells_used);
  UNSIGNED_LONGS_EQUAL(0, st.profiles_used);
}

TEST(CurrentFieldHadcp, OffGridCellsAreRejectedGoodOnesKept) {
  // Vehicle 20 m inside the north edge, beam pointing north: cells beyond 20 m are off the grid.
  const auto nav = nav_at(3480.0, 1000.0, 1000000u);
  const rdv::hal::HadcpProfile p = profile_of_truth(nav, 0.0f, 150.0f);
  CHECK(g_field.assimilate(p, nav) == Status::Ok);
  // Ranges 8, 12, 16, 20 m are on the grid (20 m lands exactly on the edge).
  UNSIGNED_LONGS_EQUAL(4, g_field.stats().cells_used);
  UNSIGNED_LONGS_EQUAL(19, g_field.stats().cell_reasons.off_grid);
  UNSIGNED_LONGS_EQUAL(19, g_field.stats().cells_rejected);
}

TEST(CurrentFieldHadcp, BadProfilesAreRejectedWhole) {
  auto nav = nav_at(1200.0, 1200.0, 1000000u);
  rdv::hal::HadcpProfile p = profile_of_truth(nav, 0.3f, 150.0f);
  rdv::hal::HadcpProfile bad = p;
  bad.count = static_cast<std::uint8_t>(rdv::hal::kHadcpMaxCells + 1);
  CHECK(g_field.assimilate(bad, nav) == Status::OutOfRange);
  bad = p;
  bad.beam_heading_rad = nan();
  CHECK(g_field.assimilate(bad, nav) == Status::NotFinite);
  bad = p;
  bad.depth_m = 1200.0f;  // below the grid's 1000 m
  CHECK(g_field.assimilate(bad, nav) == Status::OutOfRange);
  bad = p;
  bad.depth_m = -1.0f;
  CHECK(g_field.assimilate(bad, nav) == Status::OutOfRange);
  rdv::hal::NavEstimate nav_bad = nav;
  nav_bad.valid = false;
  CHECK(g_field.assimilate(p, nav_bad) == Status::InvalidArgument);
  nav_bad = nav;
  nav_bad.north_m = std::numeric_limits<double>::quiet_NaN();
  CHECK(g_field.assimilate(p, nav_bad) == Status::NotFinite);
  nav_bad = nav;
  nav_bad.time_us = nav.time_us + 2000000u;  // fix 2 s away from the profile
  CHECK(g_field.assimilate(p, nav_bad) == Status::Stale);
  UNSIGNED_LONGS_EQUAL(7, g_field.stats().profiles_rejected);
  UNSIGNED_LONGS_EQUAL(0, g_field.stats().cells_rejected);
  CHECK(g_field.node(12, 12, 1).isZero());
  // A good one passes; replaying it (same time) is stale.
  CHECK(g_field.assimilate(p, nav) == Status::Ok);
  CHECK(g_field.assimilate(p, nav) == Status::Stale);
  UNSIGNED_LONGS_EQUAL(8, g_field.stats().profiles_rejected);
  UNSIGNED_LONGS_EQUAL(1, g_field.stats().profiles_used);
}

TEST(CurrentFieldHadcp, NotReadyRefuses) {
  static CurrentField fresh;
  const auto nav = nav_at(1200.0, 1200.0, 1000000u);
  CHECK(fresh.assimilate(profile_of_truth(nav, 0.3f, 150.0f), nav) == Status::NotReady);
  UNSIGNED_LONGS_EQUAL(1, fresh.stats().profiles_rejected);
  CHECK(fresh.sample(1.0f, 2.0f, 3.0f).isZero());
}

TEST(CurrentFieldHadcp, VersionBumpsOnSignificantChangeOnly) {
  g_field.set_significance_mps(0.3f);
  g_field.set_significance_mps(nan());  // ignored
  g_field.set_significance_mps(-1.0f);  // ignored
  DOUBLES_EQUAL(0.3, g_field.significance_mps(), 1e-7);
  const std::uint32_t v0 = g_field.version();
  auto nav = nav_at(1500.0, 1500.0, 1000000u);
  // Truth equals the forecast: innovations are zero, nothing changes, no bump however often.
  rdv::hal::HadcpProfile same = profile_of_truth(nav, 0.0f, 100.0f);
  for (std::uint8_t c = 0; c < same.count; ++c) same.cells[c].vel_north_mps = same.cells[c].vel_east_mps = 0.0f;
  for (int s = 0; s < 20; ++s) {
    nav.time_us += 1000000u;
    same.time_us = nav.time_us;
    CHECK(g_field.assimilate(same, nav) == Status::Ok);
  }
  UNSIGNED_LONGS_EQUAL(v0, g_field.version());
  // A 0.5 m/s innovation: the first profile moves nodes by < 0.25 m/s (gain 0.5 times
  // W/(W+R) < 1), below the 0.3 threshold; the second takes the sum past it. Later corrections
  // shrink geometrically (the estimate converges), so their sum stays below the threshold.
  rdv::hal::HadcpProfile off = same;
  for (std::uint8_t c = 0; c < off.count; ++c) off.cells[c].vel_north_mps = 0.5f;
  nav.time_us += 1000000u;
  off.time_us = nav.time_us;
  CHECK(g_field.assimilate(off, nav) == Status::Ok);
  const float first = g_field.stats().last_max_correction_mps;
  CHECK(first > 0.2f && first <= 0.25f);
  UNSIGNED_LONGS_EQUAL(v0, g_field.version());
  nav.time_us += 1000000u;
  off.time_us = nav.time_us;
  CHECK(g_field.assimilate(off, nav) == Status::Ok);
  UNSIGNED_LONGS_EQUAL(v0 + 1, g_field.version());
  const std::uint32_t v1 = g_field.version();
  for (int s = 0; s < 10; ++s) {
    nav.time_us += 1000000u;
    off.time_us = nav.time_us;
    CHECK(g_field.assimilate(off, nav) == Status::Ok);
  }
  UNSIGNED_LONGS_EQUAL(v1, g_field.version());
}
