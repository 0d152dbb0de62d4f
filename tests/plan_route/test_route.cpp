// The route front-end (plan/route.hpp) on crafted rasters: open-water times and the grid bias
// against kRouteTimeTolerance, uniform currents (following, head, cross, too strong), a wall with
// one gap (the route goes through it and clears the coast by the margin), a closed lagoon
// (not connected by water), a long detour against a deadline (unreachable in time), a narrow
// winding channel at block factors 2 and 3, tracked obstacles (static discs, swept capsules,
// shrunk at the ends), slicing invariance, bad input, and no heap.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>

#include "firmware/core/capacity.hpp"
#include "firmware/core/rng.hpp"
#include "firmware/plan/route.hpp"
#include "firmware/world/coast_map.hpp"
#include "firmware/world/current_field.hpp"
#include "tests/heap/alloc_counter.hpp"
#include "tests/support/current_grids.hpp"

#include <CppUTest/TestHarness.h>

using namespace rdv;
using namespace rdv::plan;

namespace {

// ~400 KB each: static, never on the stack.
world::CoastMap g_map;
world::CoastMap g_unready_map;
RouteSearch g_route;
RouteSearch g_route2;
Route g_path;
Route g_path2;
world::CurrentField g_current;
std::uint8_t g_raster[cap::kMapMaxCells];
std::uint16_t g_rows = 0, g_cols = 0;
float g_cell = 0.0f;

constexpr float kV = 2.5f;
constexpr float kInf = std::numeric_limits<float>::infinity();

void water_everywhere(std::uint16_t rows, std::uint16_t cols, float cell_m) {
  g_rows = rows;
  g_cols = cols;
  g_cell = cell_m;
  std::memset(g_raster, 255, static_cast<std::size_t>(rows) * cols);
}
// Land on rows [r0, r1) x cols [c0, c1).
void land(int r0, int c0, int r1, int c1) {
  for (int r = r0; r < r1; ++r)
    for (int c = c0; c < c1; ++c) g_raster[r * g_cols + c] = 0;
}
void water(int r0, int c0, int r1, int c1) {
  for (int r = r0; r < r1; ++r)
    for (int c = c0; c < c1; ++c) g_raster[r * g_cols + c] = 255;
}
void init_map() {
  hal::MapView v;
  v.water = g_raster;
  v.rows = g_rows;
  v.cols = g_cols;
  v.cell_m = g_cell;
  v.origin_north_m = static_cast<double>(g_rows) * g_cell;  // south-west corner at (0, 0)
  v.origin_east_m = 0.0;
  CHECK(g_map.init(v) == Status::Ok);
}
// Centre of cell (r, c), at a depth.
Vec3f cell(int r, int c, float depth_m = 50.0f) {
  return Vec3f((static_cast<float>(g_rows - r) - 0.5f) * g_cell, (static_cast<float>(c) + 0.5f) * g_cell, depth_m);
}

// A current that is the same everywhere (a 2 x 2 x 2 grid far larger than the maps).
void uniform_current(float north_mps, float east_mps) {
  CHECK(test::uniform_current(g_current, north_mps, east_mps) == Status::Ok);
}

void configure(RouteSearch& rs, std::uint32_t max_nodes = cap::kRouteMaxNodes, float margin_m = 30.0f) {
  RouteConfig c;
  c.speed_mps = kV;
  c.margin_m = margin_m;
  c.end_margin_m = 20.0f;
  c.max_nodes = max_nodes;
  CHECK(rs.configure(c) == Status::Ok);
}

// Runs the search to its end in slices of `slice` node operations; each slice stays in budget.
std::uint64_t run_to_end(RouteSearch& rs, std::uint32_t slice = 1000000u) {
  std::uint64_t work = 0;
  while (!rs.finished()) {
    const std::uint32_t done = rs.step(slice);
    CHECK(done <= slice);
    CHECK(done > 0);
    work += done;
  }
  return work;
}

void search(RouteSearch& rs, const Vec3f& goal, const world::CurrentField* current = nullptr) {
  CHECK(rs.begin(goal, goal.z(), g_map, current) == Status::Ok);
  run_to_end(rs);
  CHECK(rs.outcome() == RouteOutcome::Ready);
}

float dist2d(const Vec3f& a, const Vec3f& b) { return std::hypot(a.x() - b.x(), a.y() - b.y()); }

// Independent check of a traced route: dense samples (every 0.5 m) along every segment clear the
// coast by the end margin, and those of interior segments (not touching the start or the goal)
// by the route margin; the route's own segment test agrees.
void check_clears_the_coast(const Route& r, float margin_m, float end_margin_m) {
  CHECK(r.count >= 2);
  for (std::uint16_t i = 0; i + 1 < r.count; ++i) {
    const Vec3f& a = r.vertex_m[i];
    const Vec3f& b = r.vertex_m[i + 1];
    const bool interior = i > 0 && i + 2 < r.count;
    const float m = interior ? margin_m : end_margin_m;
    CHECK_TRUE(RouteSearch::segment_clear(g_map, a.x(), a.y(), b.x(), b.y(), m, 6));
    const int n = static_cast<int>(dist2d(a, b) / 0.5f) + 1;
    for (int k = 0; k <= n; ++k) {
      const float f = static_cast<float>(k) / static_cast<float>(n);
      const float d = g_map.clearance_m(a.x() + f * (b.x() - a.x()), a.y() + f * (b.y() - a.y()));
      if (d < m - 1e-3f) {
        char msg[160];
        std::snprintf(msg, sizeof msg, "segment %u at %.3f: clearance %.2f m below %.1f m", i, f, d, m);
        FAIL(msg);
      }
    }
  }
}

}  // namespace

// --- open water: exact straight line, and the grid's bias within the stated tolerance --------

TEST_GROUP(RouteOpenWater){};

TEST(RouteOpenWater, StraightLineIsDOverVAndTheGridRouteIsWithinTheTolerance) {
  water_everywhere(200, 200, 10.0f);  // 2 km: 40000 cells > the node budget, so b = 2
  init_map();
  configure(g_route);
  const Vec3f goal(1000.0f, 1000.0f, 50.0f);
  search(g_route, goal);
  LONGS_EQUAL(2, g_route.block());
  LONGS_EQUAL(100 * 100, g_route.nodes());
  float worst = 0.0f;
  for (int deg = 0; deg < 360; deg += 3) {
    const float a = static_cast<float>(deg) * 3.14159265f / 180.0f;
    const Vec3f start(1000.0f + 800.0f * std::cos(a), 1000.0f + 800.0f * std::sin(a), 50.0f);
    const float exact = dist2d(start, goal) / kV;
    const RouteArrival arr = g_route.arrival(start);
    CHECK(arr.error == RouteError::None);
    CHECK_TRUE(arr.direct);  // the straight line is clear and beats the grid
    DOUBLES_EQUAL(exact, arr.time_s, 1e-4 * exact);
    // The grid route alone: never shorter than the straight line, at most the tolerance longer.
    CHECK(arr.grid_time_s >= exact * (1.0f - 1e-5f));
    CHECK(arr.grid_time_s <= exact * (1.0f + kRouteTimeTolerance));
    worst = std::fmax(worst, arr.grid_time_s / exact - 1.0f);
  }
  CHECK(worst > 0.0f);  // the bias is real (the grid has 16 directions), and bounded above
}

TEST(RouteOpenWater, EveryNodeOfTheWaterIsLabelled) {
  water_everywhere(100, 100, 10.0f);  // 10000 cells: b = 1
  init_map();
  configure(g_route);
  search(g_route, Vec3f(500.0f, 500.0f, 10.0f));
  LONGS_EQUAL(1, g_route.block());
  // Nodes need 30 m clearance: the 3 outer rings of cells are too close to the map's edge.
  LONGS_EQUAL(94 * 94, g_route.valid_nodes());
  LONGS_EQUAL(g_route.valid_nodes(), g_route.labelled_nodes());
  LONGS_EQUAL(g_route.valid_nodes(), g_route.expansions());
}

TEST(RouteOpenWater, NodesSitAtTheBlockCentresInOpenWater) {
  water_everywhere(200, 200, 10.0f);
  init_map();
  configure(g_route, 1600);  // b = 5: 40 x 40 blocks
  search(g_route, Vec3f(1000.0f, 1000.0f, 10.0f));
  LONGS_EQUAL(5, g_route.block());
  // Blocks whose every cell clears the map's edge by the margin plus a block (80 m) are open water:
  // their node is the centre cell, so the nodes form a regular lattice with exact edge directions.
  int interior = 0;
  for (int br = 2; br < 38; ++br) {
    for (int bc = 2; bc < 38; ++bc) {
      const Vec3f p = g_route.node_point(static_cast<std::uint32_t>(br * 40 + bc)).value();
      const Vec3f centre = cell(br * 5 + 2, bc * 5 + 2, 10.0f);
      CHECK(p.x() == centre.x() && p.y() == centre.y());
      ++interior;
    }
  }
  LONGS_EQUAL(36 * 36, interior);
}

// --- currents ----------------------------------------------------------------------------------

TEST_GROUP(RouteCurrent){};

TEST(RouteCurrent, UniformFollowingHeadAndCrossCurrents) {
  water_everywhere(200, 200, 10.0f);
  init_map();
  configure(g_route);
  const float c = 0.5f;
  uniform_current(c, 0.0f);  // north-going
  const Vec3f goal(1000.0f, 1000.0f, 50.0f);
  search(g_route, goal, &g_current);
  const Vec3f from_south(200.0f, 1000.0f, 50.0f), from_north(1800.0f, 1000.0f, 50.0f),
      from_west(1000.0f, 200.0f, 50.0f);
  const RouteArrival follow = g_route.arrival(from_south);
  const RouteArrival head = g_route.arrival(from_north);
  const RouteArrival cross = g_route.arrival(from_west);
  CHECK(follow.error == RouteError::None && head.error == RouteError::None && cross.error == RouteError::None);
  DOUBLES_EQUAL(800.0 / (kV + c), follow.time_s, 1e-3);
  DOUBLES_EQUAL(800.0 / (kV - c), head.time_s, 1e-3);
  DOUBLES_EQUAL(800.0 / std::sqrt(kV * kV - c * c), cross.time_s, 1e-3);
  // In a uniform current the straight line is the fastest: the grid route is within the tolerance.
  CHECK(follow.grid_time_s >= follow.time_s && follow.grid_time_s <= follow.time_s * (1.0f + kRouteTimeTolerance));
  CHECK(head.grid_time_s >= head.time_s && head.grid_time_s <= head.time_s * (1.0f + kRouteTimeTolerance));
  CHECK(cross.grid_time_s >= cross.time_s && cross.grid_time_s <= cross.time_s * (1.0f + kRouteTimeTolerance));
  // The traced route carries the same time.
  CHECK(g_route.trace(from_north, g_path) == Status::Ok);
  DOUBLES_EQUAL(800.0 / (kV - c), g_path.time_s(), 1e-3);
}

namespace {
// A north-going jet of 2.4 m/s over east 800..1100 m (nodes every 100 m, 31 x 31 x 2), still
// water elsewhere.
float g_ju[31 * 31 * 2], g_jv[31 * 31 * 2], g_jw[31 * 31 * 2];
void jet_current() {
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 31; ++j)
      for (int i = 0; i < 31; ++i) {
        const int q = (k * 31 + j) * 31 + i;
        g_ju[q] = (j >= 8 && j <= 11) ? 2.4f : 0.0f;
        g_jv[q] = 0.0f;
        g_jw[q] = 0.0f;
      }
  CHECK(g_current.init(test::grid_view(g_ju, g_jv, g_jw, 31, 31, 2, 100.0f, 1000.0f)) == Status::Ok);
}
}  // namespace

TEST(RouteCurrent, TheRouteRidesAFavourableJetAndShortcutsNeverLoseTime) {
  water_everywhere(300, 300, 10.0f);
  init_map();
  configure(g_route);
  jet_current();
  const Vec3f start(300.0f, 500.0f, 50.0f), goal(2700.0f, 500.0f, 50.0f);
  search(g_route, goal, &g_current);
  const RouteArrival arr = g_route.arrival(start);
  CHECK(arr.error == RouteError::None);
  CHECK_FALSE(arr.direct);                       // the straight line (960 s) is slower ...
  CHECK(arr.grid_time_s < 0.9f * 2400.0f / kV);  // ... than riding the jet
  CHECK(g_route.trace(start, g_path) == Status::Ok);
  CHECK(g_path.time_s() <= arr.grid_time_s * (1.0f + 1e-4f));
  float east_max = 0.0f;
  for (std::uint16_t i = 0; i < g_path.count; ++i) east_max = std::fmax(east_max, g_path.vertex_m[i].y());
  CHECK(east_max > 800.0f);  // into the jet
}

TEST(RouteCurrent, ACurrentFasterThanTheVehicleLeavesTheUpstreamSideUnflyable) {
  water_everywhere(100, 100, 10.0f);
  init_map();
  configure(g_route);
  uniform_current(3.0f, 0.0f);  // north at 3 m/s > V: nothing south-going can be flown
  const Vec3f goal(500.0f, 500.0f, 50.0f);
  search(g_route, goal, &g_current);
  const RouteArrival downstream = g_route.arrival(Vec3f(200.0f, 500.0f, 50.0f));
  CHECK(downstream.error == RouteError::None);
  DOUBLES_EQUAL(300.0 / (kV + 3.0), downstream.time_s, 1e-3);
  const RouteArrival upstream = g_route.arrival(Vec3f(800.0f, 500.0f, 50.0f));
  CHECK(upstream.error == RouteError::Unflyable);
  CHECK(to_status(upstream.error) == Status::Infeasible);
  CHECK(g_route.trace(Vec3f(800.0f, 500.0f, 50.0f), g_path) == Status::Infeasible);
  CHECK(g_path.error == RouteError::Unflyable);
}

// --- the coast -----------------------------------------------------------------------------------

TEST_GROUP(RouteCoast){};

TEST(RouteCoast, AWallWithOneGapRoutesThroughTheGapClearOfTheCoast) {
  water_everywhere(150, 150, 10.0f);
  land(0, 74, 150, 77);     // a 30 m wall from north to south ...
  water(100, 74, 110, 77);  // ... with one 100 m gap
  init_map();
  configure(g_route);
  const Vec3f start = cell(30, 30), goal = cell(30, 120);
  search(g_route, goal);
  const RouteArrival arr = g_route.arrival(start);
  CHECK(arr.error == RouteError::None);
  CHECK_FALSE(arr.direct);
  CHECK(g_route.trace(start, g_path) == Status::Ok);
  check_clears_the_coast(g_path, 30.0f, 20.0f);
  // It crosses the wall's centre line (east 755 m) once, inside the gap (north 400..500 m).
  int crossings = 0;
  for (std::uint16_t i = 0; i + 1 < g_path.count; ++i) {
    const Vec3f& a = g_path.vertex_m[i];
    const Vec3f& b = g_path.vertex_m[i + 1];
    if (!(a.y() < 755.0f && b.y() >= 755.0f)) continue;
    const float f = (755.0f - a.y()) / (b.y() - a.y());
    const float n = a.x() + f * (b.x() - a.x());
    CHECK(n > 400.0f && n < 500.0f);
    ++crossings;
  }
  LONGS_EQUAL(1, crossings);
  // Still water: time = length / V; shortcutting never makes it slower than the grid route.
  DOUBLES_EQUAL(g_path.length_m() / kV, g_path.time_s(), 1e-3 * g_path.time_s());
  CHECK(g_path.time_s() <= g_path.grid_time_s);
  CHECK(g_path.time_s() > dist2d(start, goal) / kV);
  // Ends, depth and the position at a time.
  CHECK(g_path.at_time(0.0f).value() == start);
  CHECK(g_path.at_time(g_path.time_s()).value() == goal);
  CHECK(g_path.at_time(1e9f).value() == goal);
  float prev = -1.0f;
  for (int k = 0; k <= 20; ++k) {
    const float s = g_path.length_m() * static_cast<float>(k) / 20.0f;
    const float t = g_path.time_at_distance(s).value();
    CHECK(t >= prev);
    prev = t;
    const Vec3f p = g_path.at_distance(s).value();
    CHECK(g_map.clearance_m(p.x(), p.y()) >= 20.0f - 1e-3f);
  }
}

TEST(RouteCoast, AGoalInsideAClosedLagoonCannotBeReachedByWater) {
  water_everywhere(150, 150, 10.0f);
  land(40, 40, 110, 110);
  water(45, 45, 105, 105);  // a lagoon ringed by 50 m of land
  init_map();
  configure(g_route);
  search(g_route, cell(75, 75));
  const RouteArrival outside = g_route.arrival(cell(20, 20));
  CHECK(outside.error == RouteError::NotConnected);
  CHECK(to_status(outside.error) == Status::Infeasible);
  CHECK(g_route.trace(cell(20, 20), g_path) == Status::Infeasible);
  CHECK(g_path.error == RouteError::NotConnected);
  CHECK(g_route.arrival(cell(55, 90)).error == RouteError::None);  // inside the lagoon: fine
  // The other way round: a start inside, the point outside.
  search(g_route, cell(20, 20));
  CHECK(g_route.arrival(cell(75, 75)).error == RouteError::NotConnected);
  CHECK(g_route.arrival(cell(130, 130)).error == RouteError::None);
}

TEST(RouteCoast, ALongDetourIsUnreachableInTimeButATighterWindowIsNot) {
  water_everywhere(200, 100, 10.0f);  // 2 km north-south, 1 km east-west
  land(0, 48, 190, 53);               // a wall from the north edge, open only near the south edge
  init_map();
  configure(g_route);
  const Vec3f start = cell(20, 20), goal = cell(20, 80);
  search(g_route, goal);
  const RouteArrival arr = g_route.arrival(start);
  CHECK(arr.error == RouteError::None);
  const float straight_s = dist2d(start, goal) / kV;          // 240 s
  CHECK(arr.time_s > 2.0f * (1700.0f - 20.0f * 10.0f) / kV);  // down ~1.7 km and back up
  CHECK_TRUE(unreachable_in_time(arr.time_s, 1000.0f));       // Tr + eps = 1000 s: impossible
  CHECK_FALSE(unreachable_in_time(arr.time_s, arr.time_s));   // a window that holds it
  // The tolerance: just beyond the window still counts as reachable, beyond the bias does not.
  CHECK_FALSE(unreachable_in_time(arr.time_s, arr.time_s / (1.0f + 0.5f * kRouteTimeTolerance)));
  CHECK_TRUE(unreachable_in_time(arr.time_s, arr.time_s / (1.0f + 2.0f * kRouteTimeTolerance)));
  CHECK_FALSE(unreachable_in_time(straight_s, 1000.0f));
  CHECK(g_route.trace(start, g_path) == Status::Ok);
  CHECK(g_path.time_s() <= arr.grid_time_s);
  CHECK(g_path.time_s() >= arr.time_s * (1.0f - kRouteTimeTolerance));
  check_clears_the_coast(g_path, 30.0f, 20.0f);
  // Shortcutting merges the runs of colinear grid edges: down, round the wall's end, up (the
  // end is rounded by a few vertices at the margin); 37 vertices if rounding broke the runs.
  CHECK(g_path.count <= 16);
}

TEST(RouteCoast, ANarrowWindingChannelIsFoundAtBlockFactorsTwoAndThree) {
  // 100 m cells, as on the 35 km chart: two basins joined by a Z-shaped channel 3 cells (300 m)
  // wide, whose centre line clears the coast by 150 m.
  water_everywhere(60, 60, 100.0f);
  land(0, 0, 60, 60);
  water(5, 2, 26, 16);    // west basin
  water(35, 45, 56, 58);  // east basin
  water(14, 15, 17, 31);  // channel: east ...
  water(14, 29, 47, 32);  // ... south ...
  water(44, 29, 47, 46);  // ... east
  init_map();
  DOUBLES_EQUAL(150.0, g_map.cell_clearance_m(30, 30), 1e-3);
  const Vec3f start = cell(10, 6), goal = cell(50, 52);
  const std::uint32_t budgets[] = {900, 400};  // 60 x 60 cells: b = 2, b = 3
  for (std::uint32_t k = 0; k < 2; ++k) {
    configure(g_route, budgets[k]);
    search(g_route, goal);
    LONGS_EQUAL(k + 2, g_route.block());
    const RouteArrival arr = g_route.arrival(start);
    CHECK(arr.error == RouteError::None);
    CHECK_FALSE(arr.direct);
    CHECK(g_route.trace(start, g_path) == Status::Ok);
    check_clears_the_coast(g_path, 30.0f, 20.0f);
    // Through the channel: at least east, south, east (the route's length is at least the
    // centre line's, from basin to basin).
    CHECK(g_path.length_m() > 4000.0f);
    CHECK(g_path.count >= 4);
    // Each node is its block's clearest cell: in the channel, on its centre line.
    const int b = g_route.block();
    int on_centre_line = 0;
    for (std::uint32_t i = 0; i < g_route.nodes(); ++i) {
      const Result<Vec3f> p = g_route.node_point(i);
      if (!p.ok()) continue;
      const float d = g_map.clearance_m(p.value().x(), p.value().y());
      const int r0 = static_cast<int>(i / g_route.grid_cols()) * b, c0 = static_cast<int>(i % g_route.grid_cols()) * b;
      for (int r = r0; r < r0 + b && r < 60; ++r)
        for (int c = c0; c < c0 + b && c < 60; ++c)
          CHECK(g_map.cell_clearance_m(static_cast<std::uint16_t>(r), static_cast<std::uint16_t>(c)) <= d ||
                d >= 30.0f + static_cast<float>(b) * 100.0f);  // above margin + a block all count the same
      if (std::fabs(d - 150.0f) < 1e-3f) ++on_centre_line;
    }
    CHECK(on_centre_line > 0);
  }
}

TEST(RouteCoast, APocketNarrowerThanTheRouteMarginHasNoNodeInReach) {
  water_everywhere(100, 100, 10.0f);
  land(40, 40, 60, 60);
  water(47, 47, 52, 52);  // 50 m across: the centre clears the coast by 25 m, below the 30 m margin
  init_map();
  configure(g_route);
  CHECK(g_route.begin(cell(49, 49), 50.0f, g_map, nullptr) == Status::Ok);  // 25 m >= the end margin
  run_to_end(g_route);
  CHECK(g_route.outcome() == RouteOutcome::Failed);
  CHECK(g_route.error() == RouteError::NoNodeInReach);
  CHECK(g_route.arrival(cell(10, 10)).error == RouteError::NoNodeInReach);  // the search's reason
}

// --- slicing -------------------------------------------------------------------------------------

namespace {
// Islands at random and a current that varies in space (a 6 x 6 x 2 grid over the map).
float g_cu[72], g_cv[72], g_cw[72];
void islands_and_eddies() {
  water_everywhere(120, 120, 10.0f);
  Pcg32 rng(7u, 3u);
  for (int i = 0; i < 25; ++i) {
    const int r = static_cast<int>(rng.uniformf(5.0f, 110.0f)), c = static_cast<int>(rng.uniformf(5.0f, 110.0f));
    const int h = static_cast<int>(rng.uniformf(2.0f, 12.0f)), w = static_cast<int>(rng.uniformf(2.0f, 12.0f));
    land(r, c, r + h, c + w);
  }
  water(5, 5, 12, 12);
  water(105, 105, 112, 112);
  init_map();
  for (int q = 0; q < 72; ++q) {
    g_cu[q] = rng.uniformf(-0.8f, 0.8f);
    g_cv[q] = rng.uniformf(-0.8f, 0.8f);
    g_cw[q] = 0.0f;
  }
  CHECK(g_current.init(test::grid_view(g_cu, g_cv, g_cw, 6, 6, 2, 250.0f, 500.0f)) == Status::Ok);
}
bool same_bits(const RouteSearch& a, const RouteSearch& b) {
  if (a.nodes() != b.nodes() || a.expansions() != b.expansions() || a.labelled_nodes() != b.labelled_nodes())
    return false;
  for (std::uint32_t i = 0; i < a.nodes(); ++i) {
    const float ta = a.node_time_s(i), tb = b.node_time_s(i);
    if (std::memcmp(&ta, &tb, sizeof ta) != 0) return false;
  }
  return true;
}
bool same_route(const Route& a, const Route& b) {
  if (a.count != b.count) return false;
  for (std::uint16_t i = 0; i < a.count; ++i) {
    if (std::memcmp(a.vertex_m[i].data(), b.vertex_m[i].data(), 3 * sizeof(float)) != 0) return false;
    if (std::memcmp(&a.t_s[i], &b.t_s[i], sizeof(float)) != 0) return false;
  }
  return true;
}
}  // namespace

TEST_GROUP(RouteSlicing){};

TEST(RouteSlicing, AnySequenceOfSliceSizesGivesTheSameBits) {
  islands_and_eddies();
  const Vec3f goal = cell(108, 108);
  configure(g_route);
  g_route.invalidate_grid();  // another test may have left this map's grid prepared
  CHECK(g_route.begin(goal, 50.0f, g_map, &g_current) == Status::Ok);
  const std::uint64_t work = run_to_end(g_route, 0xffffffffu);
  CHECK(g_route.outcome() == RouteOutcome::Ready);
  // Work: every node prepared twice (representative, edges), the goal's connectors, expansions.
  LONGS_EQUAL(2 * g_route.nodes() + 1 + g_route.expansions(), work);
  CHECK(g_route.trace(cell(8, 8), g_path) == Status::Ok);
  CHECK(g_path.count >= 3);
  // In a varying current a shortcut is taken only where it does not lose time (float rounding).
  CHECK(g_path.time_s() <= g_path.grid_time_s * (1.0f + 1e-4f));
  check_clears_the_coast(g_path, 30.0f, 20.0f);

  const std::uint32_t fixed[] = {1, 7, 64};
  for (std::uint32_t s : fixed) {
    configure(g_route2);
    g_route2.invalidate_grid();
    CHECK(g_route2.begin(goal, 50.0f, g_map, &g_current) == Status::Ok);
    run_to_end(g_route2, s);
    CHECK_TRUE(same_bits(g_route, g_route2));
    CHECK(g_route2.trace(cell(8, 8), g_path2) == Status::Ok);
    CHECK_TRUE(same_route(g_path, g_path2));
  }
  // Random slice sizes, on the already prepared grid (a re-search after a current update).
  Pcg32 rng(11u, 5u);
  CHECK(g_route2.begin(goal, 50.0f, g_map, &g_current) == Status::Ok);
  CHECK_TRUE(g_route2.grid_ready());
  while (!g_route2.finished()) {
    const std::uint32_t s = 1u + static_cast<std::uint32_t>(rng.uniformf(0.0f, 40.0f));
    CHECK(g_route2.step(s) <= s);
  }
  CHECK_TRUE(same_bits(g_route, g_route2));
  CHECK(g_route2.trace(cell(8, 8), g_path2) == Status::Ok);
  CHECK_TRUE(same_route(g_path, g_path2));
}

namespace {
void plugged_gap(RouteObstacles& o, bool moving = false);  // below, with the obstacle tests
// Traces from `from` with a RouteTracer in steps of at most `budget` operations, each step within
// it; returns the operations.
std::uint32_t trace_in_steps(const RouteSearch& rs, const Vec3f& from, Route& out, std::uint32_t budget) {
  RouteTracer t;
  CHECK_FALSE(t.finished());
  LONGS_EQUAL(0, t.step(budget));  // never begun: nothing to do
  if (t.begin(rs, from, out) != Status::Ok) {
    CHECK_TRUE(t.finished());
    return t.ops();
  }
  std::uint32_t ops = 0, steps = 0;
  while (!t.finished()) {
    const std::uint32_t done = t.step(budget);
    CHECK(done <= budget);
    CHECK(done > 0);
    ops += done;
    ++steps;
  }
  LONGS_EQUAL(ops, t.ops());
  if (budget == 1) LONGS_EQUAL(ops, steps);
  LONGS_EQUAL(0, t.step(budget));  // finished: nothing more
  return ops;
}
bool same_trace(const Route& a, const Route& b) {
  if (!same_route(a, b) || a.error != b.error) return false;
  if (std::memcmp(&a.grid_time_s, &b.grid_time_s, sizeof(float)) != 0) return false;
  for (std::uint16_t i = 0; i < a.count; ++i)
    if (std::memcmp(&a.s_m[i], &b.s_m[i], sizeof(float)) != 0) return false;
  return true;
}
}  // namespace

TEST(RouteSlicing, TheTraceInAnySlicesGivesTheBitsOfOneCallAndNoStepExceedsItsBudget) {
  islands_and_eddies();
  const Vec3f goal = cell(108, 108);
  configure(g_route);
  search(g_route, goal, &g_current);
  // Several starts: far (winding routes) and on land or outside (errors).
  const Vec3f starts[] = {cell(8, 8), cell(8, 100), cell(60, 20), cell(104, 104), Vec3f(-1.0f, 5.0f, 0.0f)};
  const std::uint32_t budgets[] = {1, 2, 7, 26, 27, 64, 0xffffffffu};
  int winding = 0;
  for (const Vec3f& from : starts) {
    const Status whole = g_route.trace(from, g_path);
    std::uint32_t ops_first = 0;
    for (std::uint32_t b : budgets) {
      g_path2.count = 7;  // stale content must not matter
      const std::uint32_t ops = trace_in_steps(g_route, from, g_path2, b);
      CHECK_TRUE(same_trace(g_path, g_path2));
      if (b == budgets[0]) ops_first = ops;
      LONGS_EQUAL(ops_first, ops);
    }
    if (whole != Status::Ok) continue;
    // Operations: the 25 connectors, the line, one per shortcut candidate (at least one per
    // interior vertex), the end.
    CHECK(g_path.count > 2);
    ++winding;
    CHECK(ops_first >= 27u + g_path.count - 2u);
  }
  CHECK(winding >= 2);
  // With obstacles (the capsule tests of the shortcuts) and soft capsules; and a straight line.
  RouteObstacles o;
  plugged_gap(o);
  o.crossing_weight = 10.0f;
  const Vec3f start = cell(30, 30);
  CHECK(g_route.begin(cell(30, 120), 50.0f, g_map, nullptr) == Status::Ok);
  CHECK(g_route.avoid(o) == Status::Ok);
  run_to_end(g_route);
  CHECK(g_route.trace(start, g_path) == Status::Ok);
  CHECK(g_path.count > 3);
  for (std::uint32_t b : budgets) {
    trace_in_steps(g_route, start, g_path2, b);
    CHECK_TRUE(same_trace(g_path, g_path2));
  }
  // Timed (the closest-approach tests of the shortcuts), one obstacle moving.
  plugged_gap(o, true);
  o.crossing_weight = 10.0f;
  o.timed = true;
  o.pace_slack_s = 60.0f;
  CHECK(g_route.begin(cell(30, 120), 50.0f, g_map, nullptr) == Status::Ok);
  CHECK(g_route.avoid(o) == Status::Ok);
  run_to_end(g_route);
  CHECK(g_route.trace(start, g_path) == Status::Ok);
  CHECK(g_path.count > 2);
  for (std::uint32_t b : budgets) {
    trace_in_steps(g_route, start, g_path2, b);
    CHECK_TRUE(same_trace(g_path, g_path2));
  }
  CHECK(g_route.begin(cell(30, 60), 50.0f, g_map, nullptr) == Status::Ok);
  run_to_end(g_route);
  CHECK(g_route.trace(start, g_path) == Status::Ok);
  LONGS_EQUAL(2, g_path.count);
  for (std::uint32_t b : budgets) {
    LONGS_EQUAL(27, trace_in_steps(g_route, start, g_path2, b));
    CHECK_TRUE(same_trace(g_path, g_path2));
  }
  // Before the search has finished: NotReady at once, as trace().
  CHECK(g_route.begin(cell(30, 120), 50.0f, g_map, nullptr) == Status::Ok);
  RouteTracer t;
  CHECK(t.begin(g_route, start, g_path2) == Status::NotReady);
  CHECK_TRUE(t.finished());
  CHECK(t.status() == Status::NotReady);
  CHECK(g_path2.error == RouteError::NotSearched);
  LONGS_EQUAL(0, g_path2.count);
}

TEST(RouteSlicing, ACurrentUpdateRedoesOnlyTheTimes) {
  islands_and_eddies();
  configure(g_route);
  const Vec3f goal = cell(108, 108);
  CHECK(g_route.begin(goal, 50.0f, g_map, &g_current) == Status::Ok);
  const std::uint64_t first = run_to_end(g_route);
  g_cu[10] += 0.5f;  // a new estimate
  CHECK(g_current.init(test::grid_view(g_cu, g_cv, g_cw, 6, 6, 2, 250.0f, 500.0f)) == Status::Ok);
  CHECK(g_route.begin(goal, 50.0f, g_map, &g_current) == Status::Ok);
  const std::uint64_t again = run_to_end(g_route);
  LONGS_EQUAL(first - 2 * g_route.nodes(), again);  // no preparation the second time
  // A configuration change with another margin drops the grid.
  configure(g_route, cap::kRouteMaxNodes, 40.0f);
  CHECK(g_route.begin(goal, 50.0f, g_map, &g_current) == Status::Ok);
  CHECK_FALSE(g_route.grid_ready());
}

// --- obstacles: static discs and swept capsules ---------------------------------------------

namespace {
world::ObstacleForecast g_obs[4];

world::ObstacleForecast disc(float n, float e, float radius_m, float vn = 0.0f, float ve = 0.0f) {
  world::ObstacleForecast f;
  f.position_m = Vec3f(n, e, 50.0f);
  f.velocity_mps = Vec3f(vn, ve, 0.0f);
  f.radius_m = radius_m;
  f.horizon_s = 120.0f;
  return f;
}

RouteObstacles obstacles(std::uint32_t count, const Vec3f& start, float margin_m = 10.0f) {
  RouteObstacles o;
  o.forecasts = g_obs;
  o.count = count;
  o.t0_s = 0.0f;
  o.t1_s = 2000.0f;
  o.margin_m = margin_m;
  o.start_m = start;
  return o;
}

// Every segment of the route stays at least `clear_m` from the segment a-b (sampled every 0.5 m).
void check_clears_capsule(const Route& r, const Vec3f& a, const Vec3f& b, float clear_m) {
  for (std::uint16_t i = 0; i + 1 < r.count; ++i) {
    const Vec3f& p = r.vertex_m[i];
    const Vec3f& q = r.vertex_m[i + 1];
    const int n = static_cast<int>(dist2d(p, q) / 0.5f) + 1;
    for (int k = 0; k <= n; ++k) {
      const float f = static_cast<float>(k) / static_cast<float>(n);
      const Vec3f x = p + f * (q - p);
      float best = 1e30f;
      for (int m = 0; m <= 200; ++m) {
        const Vec3f y = a + (static_cast<float>(m) / 200.0f) * (b - a);
        best = std::fmin(best, dist2d(x, y));
      }
      if (best < clear_m) {
        char msg[160];
        std::snprintf(msg, sizeof msg, "segment %u at %.3f: %.2f m from the obstacle, below %.1f m", i, f, best,
                      clear_m);
        FAIL(msg);
      }
    }
  }
}
}  // namespace

TEST_GROUP(RouteObstacles){};

TEST(RouteObstacles, AStaticDiscOnTheStraightLineIsGoneAroundAndOnlyShapesTheRoute) {
  water_everywhere(200, 200, 10.0f);
  init_map();
  configure(g_route);
  const Vec3f goal(1000.0f, 1700.0f, 50.0f), start(1000.0f, 300.0f, 50.0f);
  search(g_route, goal);
  CHECK(g_route.trace(start, g_path) == Status::Ok);
  LONGS_EQUAL(2, g_path.count);  // without the obstacle: the straight line
  const float straight = g_path.time_s();

  g_obs[0] = disc(1010.0f, 1000.0f, 80.0f);
  CHECK(g_route.begin(goal, 50.0f, g_map, nullptr) == Status::Ok);
  CHECK(g_route.avoid(obstacles(1, start)) == Status::Ok);
  LONGS_EQUAL(1, g_route.obstacles_avoided());
  run_to_end(g_route, 5);
  CHECK(g_route.outcome() == RouteOutcome::Ready);
  CHECK(g_route.blocked_nodes() > 0);
  CHECK(g_route.trace(start, g_path) == Status::Ok);
  CHECK(g_path.count >= 3);
  CHECK(g_path.time_s() > straight);
  check_clears_capsule(g_path, g_obs[0].position_m, g_obs[0].position_m, 80.0f + 10.0f - 1e-3f);
  check_clears_the_coast(g_path, 30.0f, 20.0f);
  // Not a wall: the detour costs little.
  CHECK(g_path.time_s() < straight * 1.1f);

  // Nodes closed within the radius only (the planner's last obstacle pass): fewer, and the route's
  // shortcuts still keep the radius.
  const std::uint32_t inflated = g_route.blocked_nodes();
  RouteObstacles o = obstacles(1, start);
  o.inflate_nodes = false;
  CHECK(g_route.begin(goal, 50.0f, g_map, nullptr) == Status::Ok);
  CHECK(g_route.avoid(o) == Status::Ok);
  run_to_end(g_route, 5);
  CHECK(g_route.blocked_nodes() > 0);
  CHECK(g_route.blocked_nodes() < inflated);
  CHECK(g_route.trace(start, g_path) == Status::Ok);
  check_clears_capsule(g_path, g_obs[0].position_m, g_obs[0].position_m, 80.0f + 10.0f - 1e-3f);
}

TEST(RouteObstacles, AMovingTrackIsSweptOverItsForecastAndTheBoundaryGrows) {
  water_everywhere(200, 200, 10.0f);
  init_map();
  configure(g_route);
  const Vec3f goal(1000.0f, 1700.0f, 50.0f), start(1000.0f, 300.0f, 50.0f);
  // 1 m/s north for the 120 s horizon: the centre sweeps (900, 1000) -> (1020, 1000) across the
  // straight line (north 1000); sigma grows.
  g_obs[0] = disc(900.0f, 1000.0f, 30.0f, 1.0f, 0.0f);
  g_obs[0].sigma0_m = 5.0f;
  g_obs[0].sigma_growth_m2_per_s = 1.0f;
  const float r = g_obs[0].boundary_at(2000.0f) + 10.0f;
  CHECK(r > 30.0f + 2.0f * 5.0f + 10.0f);
  CHECK(g_route.begin(goal, 50.0f, g_map, nullptr) == Status::Ok);
  CHECK(g_route.avoid(obstacles(1, start)) == Status::Ok);
  run_to_end(g_route, 3);
  CHECK(g_route.outcome() == RouteOutcome::Ready);
  CHECK(g_route.trace(start, g_path) == Status::Ok);
  CHECK(g_path.count >= 3);
  check_clears_capsule(g_path, Vec3f(900.0f, 1000.0f, 50.0f), Vec3f(1020.0f, 1000.0f, 50.0f), r - 1e-3f);
  // The disc alone at its first position would be passed on the north side at ~1000 m: the sweep
  // pushes the route further.
}

TEST(RouteObstacles, WithALatestSpeedAGrowingBoundaryIsTakenWhenTheVehicleCanLastBeNearIt) {
  water_everywhere(200, 200, 10.0f);
  init_map();
  configure(g_route);
  const Vec3f goal(1000.0f, 1700.0f, 50.0f), start(1000.0f, 300.0f, 50.0f);
  // Quasi-static, 300 m from the start and 1100 m from the goal, its sigma growing 0.05 m/s:
  // 20 + 2 x 0.05 x 2000 = 220 m at t1 = 2000 s, but the vehicle must leave its capsule's edge by
  // t1 - (1100 - 230) / 2.5 = 1652 s to reach the goal at 2.5 m/s: 20 + 2 x 0.05 x 1652 = 185 m.
  g_obs[0] = disc(1010.0f, 600.0f, 20.0f);
  g_obs[0].horizon_s = 1e9f;
  g_obs[0].sigma_v_mps = 0.05f;
  const float at_t1 = g_obs[0].boundary_at(2000.0f) + 10.0f;
  const float late = g_obs[0].boundary_at(2000.0f - (1100.0f - at_t1) / 2.5f) + 10.0f;
  CHECK(late < at_t1 - 30.0f);
  CHECK(g_route.begin(goal, 50.0f, g_map, nullptr) == Status::Ok);
  CHECK(g_route.avoid(obstacles(1, start)) == Status::Ok);
  run_to_end(g_route);
  const std::uint32_t blocked_at_t1 = g_route.blocked_nodes();
  CHECK(g_route.trace(start, g_path) == Status::Ok);
  check_clears_capsule(g_path, g_obs[0].position_m, g_obs[0].position_m, at_t1 - 1e-3f);

  RouteObstacles o = obstacles(1, start);
  o.latest_speed_mps = 2.5f;
  CHECK(g_route.begin(goal, 50.0f, g_map, nullptr) == Status::Ok);
  CHECK(g_route.avoid(o) == Status::Ok);
  run_to_end(g_route);
  CHECK(g_route.blocked_nodes() < blocked_at_t1);
  CHECK(g_route.trace(start, g_path) == Status::Ok);
  check_clears_capsule(g_path, g_obs[0].position_m, g_obs[0].position_m, late - 1e-3f);
  // ... and no longer keeps the boundary at t1: the detour hugs the smaller capsule.
  float nearest = 1e30f;
  for (std::uint16_t i = 0; i + 1 < g_path.count; ++i)
    for (int k = 0; k <= 200; ++k) {
      const Vec3f x =
          g_path.vertex_m[i] + (static_cast<float>(k) / 200.0f) * (g_path.vertex_m[i + 1] - g_path.vertex_m[i]);
      nearest = std::fmin(nearest, dist2d(x, g_obs[0].position_m));
    }
  CHECK(nearest < at_t1 - 10.0f);
  RouteObstacles nan = o;
  nan.latest_speed_mps = std::numeric_limits<float>::quiet_NaN();
  CHECK(g_route.begin(goal, 50.0f, g_map, nullptr) == Status::Ok);
  CHECK(g_route.avoid(nan) == Status::NotFinite);
}

TEST(RouteObstacles, ACapsuleIsShrunkToLeaveTheStartAndTheGoalOutAndDroppedWhenTheyAreInside) {
  water_everywhere(200, 200, 10.0f);
  init_map();
  configure(g_route);
  const Vec3f goal(1000.0f, 1700.0f, 50.0f), start(1000.0f, 300.0f, 50.0f);
  g_obs[0] = disc(1000.0f, 340.0f, 60.0f);   // holds the start
  g_obs[1] = disc(1000.0f, 1000.0f, 60.0f);  // on the way
  g_obs[2] = disc(1000.0f, 1600.0f, 60.0f);  // 100 m from the goal: shrunk
  CHECK(g_route.begin(goal, 50.0f, g_map, nullptr) == Status::Ok);
  CHECK(g_route.avoid(obstacles(3, start)) == Status::Ok);
  LONGS_EQUAL(2, g_route.obstacles_avoided());
  run_to_end(g_route);
  CHECK(g_route.outcome() == RouteOutcome::Ready);
  const RouteArrival a = g_route.arrival(start);
  CHECK(a.error == RouteError::None);
  CHECK(g_route.trace(start, g_path) == Status::Ok);
  check_clears_capsule(g_path, g_obs[1].position_m, g_obs[1].position_m, 70.0f - 1e-3f);
}

TEST(RouteObstacles, AWallOfObstaclesDisconnectsAndTheSlicingDoesNotMatter) {
  water_everywhere(200, 200, 10.0f);
  init_map();
  configure(g_route);
  const Vec3f goal(1000.0f, 1700.0f, 50.0f), start(1000.0f, 300.0f, 50.0f);
  // A moving track that sweeps the whole width of the map's water.
  g_obs[0] = disc(-100.0f, 1000.0f, 60.0f, 20.0f, 0.0f);
  CHECK(g_route.begin(goal, 50.0f, g_map, nullptr) == Status::Ok);
  CHECK(g_route.avoid(obstacles(1, start)) == Status::Ok);
  const std::uint64_t work = run_to_end(g_route, 1);
  CHECK(g_route.outcome() == RouteOutcome::Ready);
  CHECK(g_route.arrival(start).error == RouteError::NotConnected);
  // Closing the nodes is one grid row of the capsule's box per node operation.
  const std::uint64_t rows_of_box = g_route.grid_rows();
  CHECK(work >= 1 + g_route.expansions() + rows_of_box);
  // The same search in one call gives the same times.
  configure(g_route2);
  CHECK(g_route2.begin(goal, 50.0f, g_map, nullptr) == Status::Ok);
  CHECK(g_route2.avoid(obstacles(1, start)) == Status::Ok);
  run_to_end(g_route2);
  CHECK_TRUE(same_bits(g_route, g_route2));
  LONGS_EQUAL(g_route.blocked_nodes(), g_route2.blocked_nodes());
}

namespace {
// The length of the route within `radius_m` of the point c (sampled every 0.5 m).
float length_inside(const Route& r, const Vec3f& c, float radius_m) {
  float inside = 0.0f;
  for (std::uint16_t i = 0; i + 1 < r.count; ++i) {
    const Vec3f& p = r.vertex_m[i];
    const Vec3f& q = r.vertex_m[i + 1];
    const int n = static_cast<int>(dist2d(p, q) / 0.5f) + 1;
    for (int k = 0; k < n; ++k) {
      const Vec3f x = p + ((static_cast<float>(k) + 0.5f) / static_cast<float>(n)) * (q - p);
      if (dist2d(x, c) < radius_m) inside += dist2d(p, q) / static_cast<float>(n);
    }
  }
  return inside;
}
// North where the route crosses the meridian east_m (the first time), or NaN.
float crossing_north(const Route& r, float east_m) {
  for (std::uint16_t i = 0; i + 1 < r.count; ++i) {
    const Vec3f& a = r.vertex_m[i];
    const Vec3f& b = r.vertex_m[i + 1];
    if (!(a.y() < east_m && b.y() >= east_m)) continue;
    return a.x() + (east_m - a.y()) / (b.y() - a.y()) * (b.x() - a.x());
  }
  return std::numeric_limits<float>::quiet_NaN();
}
// A wall (east 740-770) with one gap (north 400-500: nodes 30 m from the coast at 430-470), an
// obstacle in the gap that closes it (r 40 + 10 m, centre north 470: every node of the gap is
// within 50 m of it), and one on the way there that can be gone round.
void plugged_gap(RouteObstacles& o, bool moving) {
  water_everywhere(150, 150, 10.0f);
  land(0, 74, 150, 77);
  water(100, 74, 110, 77);
  init_map();
  g_obs[0] = disc(470.0f, 755.0f, 40.0f);
  g_obs[1] = disc(822.0f, 522.0f, 40.0f);
  if (moving) g_obs[1].velocity_mps = Vec3f(-0.3f, 0.2f, 0.0f);  // and held after its 120 s horizon
  o = obstacles(2, cell(30, 30));
}
}  // namespace

TEST(RouteObstacles, SoftCapsulesConnectCrossingAsLittleAsTheyMustAndKeepTheOthers) {
  RouteObstacles o;
  plugged_gap(o);
  const Vec3f start = cell(30, 30), goal = cell(30, 120);
  configure(g_route);
  // Hard: the plug disconnects the start.
  CHECK(g_route.begin(goal, 50.0f, g_map, nullptr) == Status::Ok);
  CHECK(g_route.avoid(o) == Status::Ok);
  run_to_end(g_route);
  CHECK_FALSE(g_route.soft_obstacles());
  CHECK(g_route.arrival(start).error == RouteError::NotConnected);
  // Soft: connected, through the plug where it is thinnest (the gap's southern side: a chord of
  // 2 sqrt(50^2 - 35^2) = 71 m at the southern nodes, 99 m at the northern ones), and round the
  // other obstacle, which it did not need to cross.
  o.crossing_weight = 10.0f;
  CHECK(g_route.begin(goal, 50.0f, g_map, nullptr) == Status::Ok);
  CHECK(g_route.avoid(o) == Status::Ok);
  run_to_end(g_route);
  CHECK_TRUE(g_route.soft_obstacles());
  const RouteArrival a = g_route.arrival(start);
  CHECK(a.error == RouteError::None);
  CHECK(g_route.trace(start, g_path) == Status::Ok);
  check_clears_the_coast(g_path, 30.0f, 20.0f);
  check_clears_capsule(g_path, g_obs[1].position_m, g_obs[1].position_m, 50.0f - 1e-3f);
  const float inside = length_inside(g_path, g_obs[0].position_m, 50.0f);
  CHECK(inside > 0.0f);
  CHECK(inside < 80.0f);
  CHECK(crossing_north(g_path, 755.0f) < 445.0f);
  // The traced route's times are the real ones (still water: length / V); the search's times to
  // go carry the weight of the crossing.
  DOUBLES_EQUAL(g_path.length_m() / kV, g_path.time_s(), 1e-3 * g_path.time_s());
  CHECK(a.time_s > g_path.time_s() + 10.0f * inside / kV * 0.5f);
  // A crossing costs weight x its time: a tiny weight crosses the other obstacle too (straighter).
  o.crossing_weight = 1e-3f;
  CHECK(g_route.begin(goal, 50.0f, g_map, nullptr) == Status::Ok);
  CHECK(g_route.avoid(o) == Status::Ok);
  run_to_end(g_route);
  CHECK(g_route.trace(start, g_path2) == Status::Ok);
  CHECK(length_inside(g_path2, g_obs[1].position_m, 50.0f) > 0.0f);
  CHECK(g_path2.time_s() < g_path.time_s());
}

namespace {
void soft_search_in_slices(const RouteObstacles& o, const Vec3f& start, const Vec3f& goal);  // below
}  // namespace

TEST(RouteSlicing, ASoftSearchGivesTheSameBitsInAnySlices) {
  RouteObstacles o;
  plugged_gap(o);
  const Vec3f start = cell(30, 30), goal = cell(30, 120);
  o.crossing_weight = 10.0f;
  soft_search_in_slices(o, start, goal);
}

TEST(RouteSlicing, ATimedSoftSearchGivesTheSameBitsInAnySlices) {
  RouteObstacles o;
  plugged_gap(o);
  const Vec3f start = cell(30, 30), goal = cell(30, 120);
  g_obs[1].velocity_mps = Vec3f(-0.3f, 0.2f, 0.0f);  // moving, and held after its 120 s horizon
  g_obs[1].sigma_v_mps = 0.02f;
  o.crossing_weight = 10.0f;
  o.timed = true;
  soft_search_in_slices(o, start, goal);
}

namespace {
void soft_search_in_slices(const RouteObstacles& o, const Vec3f& start, const Vec3f& goal) {
  configure(g_route);
  g_route.invalidate_grid();
  CHECK(g_route.begin(goal, 50.0f, g_map, nullptr) == Status::Ok);
  CHECK(g_route.avoid(o) == Status::Ok);
  run_to_end(g_route, 0xffffffffu);
  CHECK(g_route.trace(start, g_path) == Status::Ok);
  const std::uint32_t fixed[] = {1, 7, 64};
  for (std::uint32_t s : fixed) {
    configure(g_route2);
    g_route2.invalidate_grid();
    CHECK(g_route2.begin(goal, 50.0f, g_map, nullptr) == Status::Ok);
    CHECK(g_route2.avoid(o) == Status::Ok);
    run_to_end(g_route2, s);
    CHECK_TRUE(same_bits(g_route, g_route2));
    LONGS_EQUAL(g_route.blocked_nodes(), g_route2.blocked_nodes());
    CHECK(g_route2.trace(start, g_path2) == Status::Ok);
    CHECK_TRUE(same_route(g_path, g_path2));
  }
}
}  // namespace

namespace {
// The time the timed search gives the point x (RouteObstacles::timed): its share of the
// straight-line distances from the start and to the goal, over [t0, t1].
float share_time(const RouteObstacles& o, const Vec3f& x, const Vec3f& goal) {
  const float ds = dist2d(x, o.start_m), dg = dist2d(x, goal);
  return o.t0_s + (o.t1_s - o.t0_s) * ds / (ds + dg);
}
// Every point of the route, flown at a constant pace between its vertices' share times, stays at
// least `clear_m` from the forecast's centre at that time (sampled every 0.5 m).
void check_clears_when_passing(const Route& r, const RouteObstacles& o, const Vec3f& goal,
                               const world::ObstacleForecast& f, float clear_m) {
  for (std::uint16_t i = 0; i + 1 < r.count; ++i) {
    const Vec3f& p = r.vertex_m[i];
    const Vec3f& q = r.vertex_m[i + 1];
    const float tp = share_time(o, p, goal), tq = share_time(o, q, goal);
    const int n = static_cast<int>(dist2d(p, q) / 0.5f) + 1;
    for (int k = 0; k <= n; ++k) {
      const float u = static_cast<float>(k) / static_cast<float>(n);
      const float d = dist2d(p + u * (q - p), f.centre_at(tp + u * (tq - tp)));
      if (d < clear_m) {
        char msg[160];
        std::snprintf(msg, sizeof msg, "segment %u at %.3f: %.2f m from the obstacle, below %.1f m", i, u, d, clear_m);
        FAIL(msg);
      }
    }
  }
}
}  // namespace

TEST(RouteObstacles, ATimedSearchTakesEachObstacleWhenTheVehiclePasses) {
  water_everywhere(200, 200, 10.0f);
  init_map();
  configure(g_route);
  const Vec3f goal(1000.0f, 1700.0f, 50.0f), start(1000.0f, 300.0f, 50.0f);
  // A track moving north at 1.25 m/s along east 1000 (no horizon): over the window [0, 2000 s]
  // its centre sweeps north -500 -> 2000, a wall across the map. The vehicle, filling the window,
  // passes east 1000 at about t = 1000 s, when the track is at north 750, 250 m south of the
  // straight line (closest approach 122 m at t = 1152 s; boundary 40 + margin 10 m).
  g_obs[0] = disc(-500.0f, 1000.0f, 40.0f, 1.25f, 0.0f);
  g_obs[0].horizon_s = 1e9f;
  RouteObstacles o = obstacles(1, start);
  CHECK(g_route.begin(goal, 50.0f, g_map, nullptr) == Status::Ok);
  CHECK(g_route.avoid(o) == Status::Ok);
  run_to_end(g_route);
  CHECK(g_route.arrival(start).error == RouteError::NotConnected);  // the sweep
  o.timed = true;
  CHECK(g_route.begin(goal, 50.0f, g_map, nullptr) == Status::Ok);
  CHECK(g_route.avoid(o) == Status::Ok);
  run_to_end(g_route);
  CHECK(g_route.blocked_nodes() > 0);  // where the track is when the vehicle would be there
  CHECK(g_route.arrival(start).error == RouteError::None);
  CHECK(g_route.trace(start, g_path) == Status::Ok);
  LONGS_EQUAL(2, g_path.count);  // the straight line
  // Passing up to 1000 s earlier or later, the track may be 1250 m from where it is at t(p): the
  // straight line is no longer clear.
  o.pace_slack_s = 1000.0f;
  CHECK(g_route.begin(goal, 50.0f, g_map, nullptr) == Status::Ok);
  CHECK(g_route.avoid(o) == Status::Ok);
  run_to_end(g_route);
  const bool straight = g_route.arrival(start).error == RouteError::None &&
                        g_route.trace(start, g_path) == Status::Ok && g_path.count == 2;
  CHECK_FALSE(straight);
  o.pace_slack_s = 0.0f;
  // Starting at north 0 at 1 m/s, the track is on the straight line when the vehicle passes:
  // the timed route goes round it there (and then), and still connects where the sweep walls off.
  g_obs[0] = disc(0.0f, 1000.0f, 40.0f, 1.0f, 0.0f);
  g_obs[0].horizon_s = 1e9f;
  CHECK(g_route.begin(goal, 50.0f, g_map, nullptr) == Status::Ok);
  CHECK(g_route.avoid(o) == Status::Ok);
  run_to_end(g_route);
  CHECK(g_route.arrival(start).error == RouteError::None);
  CHECK(g_route.trace(start, g_path) == Status::Ok);
  CHECK(g_path.count >= 3);
  check_clears_when_passing(g_path, o, goal, g_obs[0], 40.0f + 10.0f - 0.5f);
  check_clears_the_coast(g_path, 30.0f, 20.0f);
}

TEST(RouteObstacles, AvoidIsRefusedOutsideAFreshSearchAndForBadInput) {
  water_everywhere(100, 100, 10.0f);
  init_map();
  configure(g_route);
  const Vec3f goal(500.0f, 800.0f, 50.0f), start(500.0f, 200.0f, 50.0f);
  g_obs[0] = disc(500.0f, 500.0f, 40.0f);
  RouteObstacles bad = obstacles(1, start);
  bad.forecasts = nullptr;
  CHECK(g_route.begin(goal, 50.0f, g_map, nullptr) == Status::Ok);
  CHECK(g_route.avoid(bad) == Status::InvalidArgument);
  RouteObstacles nan = obstacles(1, start);
  nan.t1_s = std::numeric_limits<float>::quiet_NaN();
  CHECK(g_route.avoid(nan) == Status::NotFinite);
  RouteObstacles weight = obstacles(1, start);
  weight.crossing_weight = std::numeric_limits<float>::quiet_NaN();
  CHECK(g_route.avoid(weight) == Status::NotFinite);
  weight.crossing_weight = -1.0f;
  CHECK(g_route.avoid(weight) == Status::InvalidArgument);
  RouteObstacles pace = obstacles(1, start);
  pace.pace_s = std::numeric_limits<float>::quiet_NaN();
  CHECK(g_route.avoid(pace) == Status::NotFinite);
  pace = obstacles(1, start);
  pace.pace_slack_s = std::numeric_limits<float>::infinity();
  CHECK(g_route.avoid(pace) == Status::NotFinite);
  g_route.step(1);
  CHECK(g_route.avoid(obstacles(1, start)) == Status::NotReady);  // the search has started
  run_to_end(g_route);
  CHECK(g_route.avoid(obstacles(1, start)) == Status::NotReady);
  LONGS_EQUAL(0, g_route.obstacles_avoided());
  // A non-finite forecast is skipped.
  g_obs[0].position_m.x() = std::numeric_limits<float>::quiet_NaN();
  CHECK(g_route.begin(goal, 50.0f, g_map, nullptr) == Status::Ok);
  CHECK(g_route.avoid(obstacles(1, start)) == Status::Ok);
  LONGS_EQUAL(0, g_route.obstacles_avoided());
}

// --- bad input -------------------------------------------------------------------------------------

TEST_GROUP(RouteBadInput){};

TEST(RouteBadInput, ConfigurationIsChecked) {
  RouteConfig c;
  c.speed_mps = 0.0f;
  CHECK(g_route.configure(c) == Status::InvalidArgument);
  CHECK(g_route.error() == RouteError::NotConfigured);
  c = RouteConfig{};
  c.margin_m = std::nanf("");
  CHECK(g_route.configure(c) == Status::NotFinite);
  c = RouteConfig{};
  c.end_margin_m = 40.0f;  // above the route margin
  CHECK(g_route.configure(c) == Status::InvalidArgument);
  c = RouteConfig{};
  c.max_nodes = 0;
  CHECK(g_route.configure(c) == Status::OutOfRange);
  c.max_nodes = cap::kRouteMaxNodes + 1;
  CHECK(g_route.configure(c) == Status::OutOfRange);
  // Not configured: begin refuses, queries say so.
  water_everywhere(50, 50, 10.0f);
  init_map();
  CHECK(g_route.begin(cell(25, 25), 10.0f, g_map, nullptr) == Status::NotReady);
  CHECK(g_route.error() == RouteError::NotConfigured);
  CHECK(g_route.step(100) == 0);
  CHECK(g_route.arrival(cell(10, 10)).error == RouteError::NotConfigured);
}

TEST(RouteBadInput, BadGoalsAndMapsGiveAStatusNeverACrash) {
  water_everywhere(100, 100, 10.0f);
  land(0, 0, 100, 30);  // land on the west
  init_map();
  configure(g_route);
  const float nan = std::nanf("");
  CHECK(g_route.begin(cell(50, 60), 10.0f, g_unready_map, nullptr) == Status::NotReady);
  CHECK(g_route.error() == RouteError::MapNotReady);
  CHECK(g_route.begin(Vec3f(nan, 500.0f, 10.0f), 10.0f, g_map, nullptr) == Status::NotFinite);
  CHECK(g_route.error() == RouteError::NotFinite);
  CHECK(g_route.begin(cell(50, 60), nan, g_map, nullptr) == Status::NotFinite);
  CHECK(g_route.begin(cell(50, 10), 10.0f, g_map, nullptr) == Status::InvalidArgument);
  CHECK(g_route.error() == RouteError::OnLand);
  CHECK(g_route.begin(cell(50, 31), 10.0f, g_map, nullptr) == Status::InvalidArgument);  // 15 m off the coast
  CHECK(g_route.error() == RouteError::TooCloseToCoast);
  CHECK(g_route.begin(Vec3f(-5.0f, 500.0f, 10.0f), 10.0f, g_map, nullptr) == Status::OutOfRange);
  CHECK(g_route.error() == RouteError::OutsideMap);
  CHECK(g_route.begin(Vec3f(500.0f, 1000.0f, 10.0f), 10.0f, g_map, nullptr) == Status::OutOfRange);
  CHECK_TRUE(g_route.finished());
  CHECK(g_route.step(10) == 0);
  CHECK(g_route.arrival(cell(50, 60)).error == RouteError::OutsideMap);  // the failed search's reason
  // A node budget too small for the map: blocks above the largest.
  configure(g_route, kRouteMinNodes);
  CHECK(g_route.begin(cell(50, 60), 10.0f, g_map, nullptr) == Status::OutOfRange);
  CHECK(g_route.error() == RouteError::MapTooLarge);
}

TEST(RouteBadInput, QueriesBeforeTheSearchAndFromBadPoints) {
  water_everywhere(100, 100, 10.0f);
  land(0, 0, 100, 30);
  init_map();
  configure(g_route);
  CHECK(g_route.begin(cell(50, 60), 10.0f, g_map, nullptr) == Status::Ok);
  g_route.step(5);
  CHECK(g_route.arrival(cell(50, 80)).error == RouteError::NotSearched);
  CHECK(g_route.trace(cell(50, 80), g_path) == Status::NotReady);
  CHECK(g_path.count == 0);
  run_to_end(g_route);
  CHECK(g_route.arrival(Vec3f(std::nanf(""), 500.0f, 10.0f)).error == RouteError::NotFinite);
  CHECK(g_route.arrival(cell(50, 10)).error == RouteError::OnLand);
  CHECK(g_route.arrival(Vec3f(500.0f, -1.0f, 10.0f)).error == RouteError::OutsideMap);
  CHECK(g_route.trace(cell(50, 10), g_path) == Status::InvalidArgument);
  CHECK(g_path.error == RouteError::OnLand);
  CHECK(g_route.node_point(g_route.nodes()).status() == Status::OutOfRange);
  CHECK(g_route.node_point(0).status() == Status::Empty);  // the north-west block is land
  CHECK(std::isinf(g_route.node_time_s(g_route.nodes())));
  // An empty route and NaN arguments.
  Route& empty = g_path2;
  empty.count = 0;
  CHECK(empty.at_time(1.0f).status() == Status::Empty);
  CHECK(g_route.trace(cell(50, 80), g_path) == Status::Ok);
  CHECK(g_path.at_time(std::nanf("")).status() == Status::NotFinite);
  CHECK(g_path.at_distance(std::nanf("")).status() == Status::NotFinite);
  CHECK(g_path.time_at_distance(std::nanf("")).status() == Status::NotFinite);
}

// --- memory ---------------------------------------------------------------------------------------

TEST_GROUP(RouteNoHeap){};

TEST(RouteNoHeap, SearchAndQueriesNeverAllocate) {
  water_everywhere(150, 150, 10.0f);
  land(0, 74, 150, 77);
  water(100, 74, 110, 77);
  init_map();
  uniform_current(0.3f, -0.2f);
  test::alloc_counter_arm();
  configure(g_route);
  const Status st = g_route.begin(cell(30, 120), 50.0f, g_map, &g_current);
  while (!g_route.finished()) g_route.step(97);
  const RouteArrival arr = g_route.arrival(cell(30, 30));
  const Status tr = g_route.trace(cell(30, 30), g_path);
  const Result<Vec3f> mid = g_path.at_time(0.5f * g_path.time_s());
  test::alloc_counter_disarm();
  LONGS_EQUAL(0, test::alloc_count());
  CHECK(st == Status::Ok && arr.error == RouteError::None && tr == Status::Ok && mid.ok());
  CHECK(sizeof(RouteSearch) < 400u * 1024u);  // 12 bytes per node plus a few hundred (docs/planner.md)
}
