// CoastMap: exact EDT against brute force, bilinear lookup properties, outside behaviour,
// validation and no heap. The reference is the textbook definition computed by brute force in
// double: for each node of the raster padded with a one-cell land ring, the distance to the
// nearest node centre of the other class, minus half a cell, signed (+ water, - land).
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "firmware/core/capacity.hpp"
#include "firmware/core/rng.hpp"
#include "firmware/world/coast_map.hpp"
#include "tests/heap/alloc_counter.hpp"

#include <CppUTest/TestHarness.h>

namespace {

using rdv::Status;
using rdv::world::CoastMap;

CoastMap g_map;  // ~620 KB: static, never on the stack
std::uint8_t g_raster[rdv::cap::kMapMaxCells];

rdv::hal::MapView make_view(std::uint16_t rows, std::uint16_t cols, float cell_m, double south_m = 0.0,
                            double west_m = 0.0) {
  rdv::hal::MapView v;
  v.water = g_raster;
  v.rows = rows;
  v.cols = cols;
  v.cell_m = cell_m;
  v.origin_north_m = south_m + rows * static_cast<double>(cell_m);
  v.origin_east_m = west_m;
  return v;
}

void random_raster(std::uint16_t rows, std::uint16_t cols, double water_p, std::uint64_t seed) {
  rdv::Pcg32 rng(seed, 99u);
  for (std::uint32_t i = 0; i < static_cast<std::uint32_t>(rows) * cols; ++i)
    g_raster[i] = rng.uniform01() < water_p ? 255 : 0;
}

// Brute force over the padded grid, in double: the definition, not the algorithm.
struct Reference {
  int nr = 0, nc = 0;
  std::vector<bool> wet;
  std::vector<double> value;  // padded node values, metres
  double at(int R, int C) const { return value[static_cast<std::size_t>(R) * nc + C]; }
};
Reference brute_force(std::uint16_t rows, std::uint16_t cols, double h) {
  Reference ref;
  ref.nr = rows + 2;
  ref.nc = cols + 2;
  ref.wet.assign(static_cast<std::size_t>(ref.nr) * ref.nc, false);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      ref.wet[static_cast<std::size_t>(r + 1) * ref.nc + c + 1] = g_raster[r * cols + c] != 0;
  ref.value.assign(ref.wet.size(), 0.0);
  const double far = (ref.nr + ref.nc) * h;
  for (int R = 0; R < ref.nr; ++R) {
    for (int C = 0; C < ref.nc; ++C) {
      const bool w = ref.wet[static_cast<std::size_t>(R) * ref.nc + C];
      double best = std::numeric_limits<double>::infinity();
      for (int R2 = 0; R2 < ref.nr; ++R2)
        for (int C2 = 0; C2 < ref.nc; ++C2) {
          if (ref.wet[static_cast<std::size_t>(R2) * ref.nc + C2] == w) continue;
          const double d = std::hypot(static_cast<double>(R - R2), static_cast<double>(C - C2));
          if (d < best) best = d;
        }
      double s;
      if (std::isinf(best)) {
        s = -far;  // no water anywhere (documented)
      } else {
        s = best * h - 0.5 * h;
        if (!w) s = -s;
      }
      ref.value[static_cast<std::size_t>(R) * ref.nc + C] = s;
    }
  }
  return ref;
}

// Node (R, C) of the padded grid in the local frame.
float node_north(const CoastMap& m, int R) { return m.north_m() - (static_cast<float>(R) - 0.5f) * m.cell_m(); }
float node_east(const CoastMap& m, int C) { return m.west_m() + (static_cast<float>(C) - 0.5f) * m.cell_m(); }

void check_against_brute_force(std::uint16_t rows, std::uint16_t cols, float h) {
  CHECK(g_map.init(make_view(rows, cols, h, -123.0, 456.0)) == Status::Ok);
  const Reference ref = brute_force(rows, cols, h);
  for (int R = 0; R < ref.nr; ++R) {
    for (int C = 0; C < ref.nc; ++C) {
      const double want = ref.at(R, C);
      const double tol = 1e-5 * (std::fabs(want) + h);
      if (R >= 1 && C >= 1 && R <= rows && C <= cols) {
        const double got = g_map.cell_clearance_m(static_cast<std::uint16_t>(R - 1), static_cast<std::uint16_t>(C - 1));
        DOUBLES_EQUAL(want, got, tol);
        CHECK_EQUAL(g_raster[(R - 1) * cols + (C - 1)] != 0,
                    g_map.cell_is_water(static_cast<std::uint16_t>(R - 1), static_cast<std::uint16_t>(C - 1)));
      }
      // Every node (ring included) through the lookup: exact at node centres.
      DOUBLES_EQUAL(want, g_map.clearance_m(node_north(g_map, R), node_east(g_map, C)), tol + 1e-4);
    }
  }
}

}  // namespace

TEST_GROUP(CoastMapEdt){};

TEST(CoastMapEdt, MatchesBruteForceOnRandomMaps) {
  struct Case {
    std::uint16_t rows, cols;
    double water_p;
  };
  const Case cases[] = {{1, 1, 1.0},    {1, 1, 0.0},   {1, 9, 0.5},   {9, 1, 0.5},    {13, 17, 0.05}, {13, 17, 0.5},
                        {17, 13, 0.95}, {32, 32, 0.7}, {40, 25, 0.3}, {25, 40, 0.99}, {31, 29, 0.01}};
  std::uint64_t seed = 1;
  for (const Case& c : cases) {
    random_raster(c.rows, c.cols, c.water_p, seed++);
    check_against_brute_force(c.rows, c.cols, 10.0f);
  }
}

TEST(CoastMapEdt, AllWaterAndAllLand) {
  for (std::uint32_t i = 0; i < 20u * 30u; ++i) g_raster[i] = 255;
  check_against_brute_force(20, 30, 7.5f);
  // All water: the only land is outside, so the clearance of a cell is its distance to the edge.
  DOUBLES_EQUAL(0.5 * 7.5, g_map.cell_clearance_m(0, 0), 1e-5);
  DOUBLES_EQUAL(9.5 * 7.5, g_map.cell_clearance_m(9, 15), 1e-4);
  for (std::uint32_t i = 0; i < 20u * 30u; ++i) g_raster[i] = 0;
  check_against_brute_force(20, 30, 7.5f);
  CHECK(g_map.cell_clearance_m(5, 5) < -100.0f);
  CHECK(!g_map.is_water(g_map.cell_north_m(5), g_map.cell_east_m(5)));
}

TEST(CoastMapEdt, SingleIsletAndAxisNeighbours) {
  // A one-cell islet in open water: 4-neighbours +h/2, diagonal sqrt(2) h - h/2, islet -h/2.
  for (std::uint32_t i = 0; i < 15u * 15u; ++i) g_raster[i] = 255;
  g_raster[7 * 15 + 7] = 0;
  CHECK(g_map.init(make_view(15, 15, 10.0f)) == Status::Ok);
  DOUBLES_EQUAL(-5.0, g_map.cell_clearance_m(7, 7), 1e-5);
  DOUBLES_EQUAL(5.0, g_map.cell_clearance_m(7, 8), 1e-5);
  DOUBLES_EQUAL(5.0, g_map.cell_clearance_m(6, 7), 1e-5);
  DOUBLES_EQUAL(10.0 * std::sqrt(2.0) - 5.0, g_map.cell_clearance_m(6, 6), 1e-5);
  DOUBLES_EQUAL(10.0 * std::sqrt(13.0) - 5.0, g_map.cell_clearance_m(4, 5), 1e-4);
  LONGS_EQUAL(15 * 15 - 1, g_map.water_cells());
}

TEST(CoastMapEdt, LargeMapMatchesBruteForceAtSampledCells) {
  // Full capacity, 350 x 350 at 10 m: brute force at 60 random cells (the whole grid would take
  // minutes); the EDT must be exact there too (no precision loss at large distances).
  random_raster(350, 350, 0.995, 77);
  CHECK(g_map.init(make_view(350, 350, 10.0f)) == Status::Ok);
  rdv::Pcg32 rng(5u, 6u);
  for (int k = 0; k < 60; ++k) {
    const int r = static_cast<int>(rng.bounded(350)), c = static_cast<int>(rng.bounded(350));
    const bool w = g_raster[r * 350 + c] != 0;
    double best = std::numeric_limits<double>::infinity();
    for (int R2 = -1; R2 <= 350; ++R2)
      for (int C2 = -1; C2 <= 350; ++C2) {
        const bool ring = R2 < 0 || C2 < 0 || R2 >= 350 || C2 >= 350;
        const bool w2 = !ring && g_raster[R2 * 350 + C2] != 0;
        if (w2 == w) continue;
        best = std::fmin(best, std::hypot(static_cast<double>(r - R2), static_cast<double>(c - C2)));
      }
    const double want = (w ? 1.0 : -1.0) * (best * 10.0 - 5.0);
    DOUBLES_EQUAL(want, g_map.cell_clearance_m(static_cast<std::uint16_t>(r), static_cast<std::uint16_t>(c)),
                  1e-4 * (1.0 + std::fabs(want)));
  }
}

TEST(CoastMapEdt, LongThinMapAtMaximumSide) {
  // 1024 x 119 (<= kMapMaxCells): a corridor. Water everywhere: clearance = distance to the edge.
  static_assert(1024u * 119u <= rdv::cap::kMapMaxCells);
  for (std::uint32_t i = 0; i < 1024u * 119u; ++i) g_raster[i] = 255;
  CHECK(g_map.init(make_view(1024, 119, 2.0f)) == Status::Ok);
  DOUBLES_EQUAL(59.5 * 2.0 - 0.0, g_map.cell_clearance_m(500, 59) + 0.0, 1e-3);
  DOUBLES_EQUAL(1.0, g_map.cell_clearance_m(1023, 30), 1e-5);
}

TEST_GROUP(CoastMapLookup){};

TEST(CoastMapLookup, LipschitzInL1AndSqrt2EuclideanAlongRandomSegments) {
  // On random maps, for random points and segments (short and long, inside and across the
  // edge of the raster): |d(a) - d(b)| <= |dn| + |de| (the documented contract) and hence
  // <= sqrt(2) |a - b|. Also checks the bound is tight somewhere (the test can see a slope).
  const double densities[] = {0.5, 0.9, 0.97};
  std::uint64_t seed = 11;
  for (double p : densities) {
    random_raster(40, 50, p, seed++);
    CHECK(g_map.init(make_view(40, 50, 10.0f, 1000.0, -2000.0)) == Status::Ok);
    rdv::Pcg32 rng(seed, 3u);
    double max_ratio = 0.0;
    for (int i = 0; i < 20000; ++i) {
      const float n = g_map.south_m() + rng.uniformf(-0.2f, 1.2f) * 400.0f;
      const float e = g_map.west_m() + rng.uniformf(-0.2f, 1.2f) * 500.0f;
      const float len = (i % 2 == 0) ? rng.uniformf(0.01f, 3.0f) : rng.uniformf(3.0f, 200.0f);
      const float ang = rng.uniformf(0.0f, 6.2831853f);
      const float n2 = n + len * std::cos(ang), e2 = e + len * std::sin(ang);
      const double dd = std::fabs(static_cast<double>(g_map.clearance_m(n, e)) - g_map.clearance_m(n2, e2));
      const double l1 = CoastMap::lipschitz_length_m(n2 - n, e2 - e);
      const double tol = 2e-4 + 1e-6 * (std::fabs(g_map.clearance_m(n, e)) + 1.0);
      if (dd > l1 + tol) {
        FAIL("L1 Lipschitz bound violated");
      }
      CHECK(dd <= std::sqrt(2.0) * std::hypot(n2 - n, e2 - e) + tol);
      if (l1 > 1.0) max_ratio = std::fmax(max_ratio, dd / l1);
    }
    CHECK(max_ratio > 0.9);
  }
}

TEST(CoastMapLookup, BilinearBetweenCentresAndContinuous) {
  random_raster(20, 20, 0.6, 21);
  CHECK(g_map.init(make_view(20, 20, 5.0f)) == Status::Ok);
  rdv::Pcg32 rng(8u, 1u);
  for (int i = 0; i < 2000; ++i) {
    // A point inside the block of cells (r, c)..(r+1, c+1): the textbook bilinear formula.
    const std::uint16_t r = static_cast<std::uint16_t>(rng.bounded(19)),
                        c = static_cast<std::uint16_t>(rng.bounded(19));
    const double s = rng.uniform01(), t = rng.uniform01();  // s east, t south
    const double f00 = g_map.cell_clearance_m(r, c), f01 = g_map.cell_clearance_m(r, static_cast<std::uint16_t>(c + 1));
    const double f10 = g_map.cell_clearance_m(static_cast<std::uint16_t>(r + 1), c);
    const double f11 = g_map.cell_clearance_m(static_cast<std::uint16_t>(r + 1), static_cast<std::uint16_t>(c + 1));
    const double want = (1 - t) * ((1 - s) * f00 + s * f01) + t * ((1 - s) * f10 + s * f11);
    const float north = static_cast<float>(g_map.cell_north_m(r) - t * 5.0);
    const float east = static_cast<float>(g_map.cell_east_m(c) + s * 5.0);
    DOUBLES_EQUAL(want, g_map.clearance_m(north, east), 2e-4);
  }
  // Continuity across many random points: a 1 mm step changes the value by <= ~2 mm.
  for (int i = 0; i < 5000; ++i) {
    const float n = rng.uniformf(-30.0f, 130.0f), e = rng.uniformf(-30.0f, 130.0f);
    const float a = g_map.clearance_m(n, e), b = g_map.clearance_m(n + 0.001f, e + 0.001f);
    CHECK(std::fabs(a - b) < 0.003f);
  }
}

TEST(CoastMapLookup, ZeroLevelOnPixelEdgesAndSignAtCentres) {
  // Left half land, right half water: the coast is the vertical pixel edge at east = 50 m.
  for (int r = 0; r < 10; ++r)
    for (int c = 0; c < 10; ++c) g_raster[r * 10 + c] = c >= 5 ? 255 : 0;
  CHECK(g_map.init(make_view(10, 10, 10.0f)) == Status::Ok);
  DOUBLES_EQUAL(0.0, g_map.clearance_m(50.0f, 50.0f), 1e-5);
  DOUBLES_EQUAL(3.0, g_map.clearance_m(50.0f, 53.0f), 1e-5);
  DOUBLES_EQUAL(-3.0, g_map.clearance_m(50.0f, 47.0f), 1e-5);
  for (std::uint16_t r = 0; r < 10; ++r)
    for (std::uint16_t c = 0; c < 10; ++c)
      CHECK_EQUAL(g_map.cell_is_water(r, c), g_map.is_water(g_map.cell_north_m(r), g_map.cell_east_m(c)));
}

TEST_GROUP(CoastMapOutside){};

TEST(CoastMapOutside, LandOutsideDecreasingAndContinuousAtTheEdge) {
  for (std::uint32_t i = 0; i < 30u * 30u; ++i) g_raster[i] = 255;  // all water inside
  CHECK(g_map.init(make_view(30, 30, 10.0f, 100.0, 200.0)) == Status::Ok);
  // The raster edge itself is the coast (outside counts as land).
  DOUBLES_EQUAL(0.0, g_map.clearance_m(250.0f, 200.0f), 1e-4);  // west edge, mid-height
  DOUBLES_EQUAL(0.0, g_map.clearance_m(400.0f, 350.0f), 1e-4);  // north edge
  // Leaving the area: negative, decreasing with the distance outside (here exactly -distance).
  float prev = g_map.clearance_m(250.0f, 200.0f);
  for (float out = 0.5f; out < 5000.0f; out *= 1.7f) {
    const float d = g_map.clearance_m(250.0f, 200.0f - out);
    CHECK(d < prev);
    DOUBLES_EQUAL(-out, d, 1e-3 * (1.0 + out));
    prev = d;
  }
  // Diagonally off a corner: -(Euclidean distance to the corner).
  DOUBLES_EQUAL(-500.0, g_map.clearance_m(100.0f - 300.0f, 200.0f - 400.0f), 0.01);
  CHECK(!g_map.is_water(100.0f - 1.0f, 300.0f));
  CHECK(!g_map.is_water(1e30f, -1e30f));
  DOUBLES_EQUAL(CoastMap::kNoClearance_m, g_map.clearance_m(1e30f, 0.0f), 0.0);  // finite floor
}

TEST(CoastMapOutside, NanAndNotReadyAnswerDeepLandAndCount) {
  CoastMap* fresh = new CoastMap();  // heap only in the test, to get a never-initialised map
  CHECK(!fresh->ready());
  DOUBLES_EQUAL(CoastMap::kNoClearance_m, fresh->clearance_m(0.0f, 0.0f), 0.0);
  LONGS_EQUAL(1, fresh->rejected_queries());
  delete fresh;
  for (std::uint32_t i = 0; i < 100; ++i) g_raster[i] = 255;
  CHECK(g_map.init(make_view(10, 10, 10.0f)) == Status::Ok);
  const std::uint32_t before = g_map.rejected_queries();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  DOUBLES_EQUAL(CoastMap::kNoClearance_m, g_map.clearance_m(nan, 5.0f), 0.0);
  DOUBLES_EQUAL(CoastMap::kNoClearance_m, g_map.clearance_m(5.0f, nan), 0.0);
  CHECK(!g_map.is_water(nan, nan));
  LONGS_EQUAL(before + 3, g_map.rejected_queries());
  DOUBLES_EQUAL(CoastMap::kNoClearance_m, g_map.cell_clearance_m(10, 0), 0.0);
  CHECK(!g_map.cell_is_water(0, 10));
}

TEST_GROUP(CoastMapValidation){};

TEST(CoastMapValidation, RejectsBadViewsAndStaysNotReady) {
  for (std::uint32_t i = 0; i < 100; ++i) g_raster[i] = 255;
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  struct Bad {
    rdv::hal::MapView view;
    Status want;
  };
  rdv::hal::MapView null_data = make_view(10, 10, 10.0f);
  null_data.water = nullptr;
  rdv::hal::MapView nan_origin = make_view(10, 10, 10.0f);
  nan_origin.origin_east_m = std::numeric_limits<double>::quiet_NaN();
  rdv::hal::MapView far_origin = make_view(10, 10, 10.0f);
  far_origin.origin_north_m = 2.0e7;
  const Bad bad[] = {
      {null_data, Status::InvalidArgument},
      {make_view(0, 10, 10.0f), Status::InvalidArgument},
      {make_view(10, 0, 10.0f), Status::InvalidArgument},
      {make_view(1025, 10, 10.0f), Status::OutOfRange},
      {make_view(10, 1025, 10.0f), Status::OutOfRange},
      {make_view(351, 350, 10.0f), Status::OutOfRange},  // cells > kMapMaxCells, sides fine
      {make_view(10, 10, 0.0f), Status::InvalidArgument},
      {make_view(10, 10, -1.0f), Status::InvalidArgument},
      {make_view(10, 10, nan), Status::NotFinite},
      {make_view(10, 10, inf), Status::NotFinite},
      {make_view(10, 10, 2.0e5f), Status::OutOfRange},
      {nan_origin, Status::NotFinite},
      {far_origin, Status::OutOfRange},
  };
  for (const Bad& b : bad) {
    CHECK(g_map.init(make_view(10, 10, 10.0f)) == Status::Ok);  // a good map first...
    CHECK(g_map.ready());
    CHECK(g_map.init(b.view) == b.want);  // ...then a bad one replaces it
    CHECK(!g_map.ready());
    DOUBLES_EQUAL(CoastMap::kNoClearance_m, g_map.clearance_m(50.0f, 50.0f), 0.0);
  }
}

TEST(CoastMapValidation, InitAndLookupsDoNotAllocate) {
  random_raster(350, 350, 0.7, 3);
  rdv::test::alloc_counter_arm();
  const Status st = g_map.init(make_view(350, 350, 10.0f));
  float acc = 0.0f;
  for (int i = 0; i < 10000; ++i)
    acc += g_map.clearance_m(static_cast<float>(i % 3600), static_cast<float>((i * 7) % 3600));
  rdv::test::alloc_counter_disarm();
  CHECK(st == Status::Ok);
  CHECK(acc == acc);
  LONGS_EQUAL(0, rdv::test::alloc_count());
}
