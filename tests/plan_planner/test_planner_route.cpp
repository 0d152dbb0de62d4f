// The planner with its route front-end (docs/planner.md "Using the route") on crafted rasters:
// the route phase runs in bounded slices before the optimizer; a start in a closed lagoon ends
// the episode as point_unreachable and a deadline shorter than the only detour as
// unreachable_in_time, both confirmed by the second search at the cost's margin and without a
// single cost evaluation; an earliest arrival within the 3 % tolerance of Tr + eps is not
// cancelled; a passage open only at the cost's margin is not called closed; a reachable point
// gets a route, one control point more per turn, and seeded members in the initial population;
// tracked obstacles shape the route but never give a verdict, and where no hard obstacle search
// connects the start the soft one keeps every obstacle it can; route = false is the paper's planner
// alone; the seed fit keeps n = 7 where the 7-point seed is clear, raises n where the route winds
// until the seed is, bends an early seed towards Tr, and counts its evaluations in the plan's.
#include <cmath>
#include <cstdint>
#include <cstring>

#include "firmware/plan/planner.hpp"
#include "firmware/world/coast_map.hpp"

#include <CppUTest/TestHarness.h>

using namespace rdv;
using namespace rdv::plan;

namespace {

// Static storage, as on the vehicle (the map and the route search are ~0.4 MB each).
Planner g_planner;
world::CoastMap g_map;
std::uint8_t g_raster[350 * 350];
constexpr int kRows = 350, kCols = 350;
constexpr float kCell = 10.0f;

void water_everywhere() { std::memset(g_raster, 255, sizeof g_raster); }
void land(int r0, int c0, int r1, int c1) {
  for (int r = r0; r < r1; ++r)
    for (int c = c0; c < c1; ++c) g_raster[r * kCols + c] = 0;
}
void water(int r0, int c0, int r1, int c1) {
  for (int r = r0; r < r1; ++r)
    for (int c = c0; c < c1; ++c) g_raster[r * kCols + c] = 255;
}
void init_map() {
  hal::MapView v;
  v.water = g_raster;
  v.rows = kRows;
  v.cols = kCols;
  v.cell_m = kCell;
  v.origin_north_m = kRows * kCell;  // south-west corner at (0, 0)
  v.origin_east_m = 0.0;
  CHECK(g_map.init(v) == Status::Ok);
}
// North of the centre of row r (row 0 is the northern edge).
float north_of_row(float r) { return (static_cast<float>(kRows) - r - 0.5f) * kCell; }
float east_of_col(float c) { return (c + 0.5f) * kCell; }

PlannerConfig config(Algorithm a = Algorithm::De, std::uint64_t seed = 5) {
  PlannerConfig c;
  c.route = true;  // the front-end under test (the default)
  c.optimizer.algorithm = a;
  c.optimizer.population = 30;
  c.optimizer.iterations = 40;
  c.optimizer.seed = seed;
  c.samples = 32;
  c.evaluations_per_slice = 50;
  c.route_work_per_slice = 2000;
  return c;
}

PlanProblem problem(const Vec3f& start, const Vec3f& goal, float tr_s, float eps_s = 300.0f) {
  PlanProblem p;
  p.start_m = start;
  p.goal_m = goal;
  p.time_to_go_s = tr_s;
  p.eps_s = eps_s;
  p.volume_min_m = Vec3f(0.0f, 0.0f, 0.0f);
  p.volume_max_m = Vec3f(kRows * kCell, kCols * kCell, 200.0f);
  return p;
}

WorldView map_view() {
  WorldView w;
  w.coast = &g_map;
  return w;
}

// Runs the episode to its end; every slice within its budget. Returns the cost evaluations.
std::uint32_t run_episode(Planner& pl, const PlannerConfig& c) {
  const std::uint32_t most =
      c.route_work_per_slice > c.evaluations_per_slice ? c.route_work_per_slice : c.evaluations_per_slice;
  int slices = 0;
  while (pl.planning() && slices < 100000) {
    CHECK(pl.slice() <= most);
    ++slices;
  }
  CHECK_FALSE(pl.planning());
  return pl.optimizer().evaluations();
}

// A wall across the map (rows 170-180) with one gap at its eastern end (cols 330-350).
void wall_with_far_gap() {
  water_everywhere();
  land(170, 0, 180, 330);
  init_map();
}
const Vec3f kSouth(north_of_row(250), east_of_col(50), 50.0f);  // 1.0 km north, 0.5 km east
const Vec3f kNorth(north_of_row(100), east_of_col(50), 50.0f);  // 2.5 km north: 1.5 km across the wall

}  // namespace

TEST_GROUP(PlannerRoute){};

TEST(PlannerRoute, AStartInAClosedLagoonIsPointUnreachableWithoutSpendingTheBudget) {
  water_everywhere();
  land(100, 100, 250, 250);
  water(120, 120, 230, 230);  // a lagoon ringed by 200 m of land
  init_map();
  const PlannerConfig c = config();
  CHECK(g_planner.configure(c) == Status::Ok);
  const Vec3f in_lagoon(north_of_row(175), east_of_col(175), 50.0f);
  const Vec3f outside(north_of_row(50), east_of_col(300), 50.0f);
  CHECK(g_planner.begin(problem(in_lagoon, outside, 20000.0f), map_view(), false) == Status::Ok);
  CHECK_TRUE(g_planner.planning());
  run_episode(g_planner, c);
  CHECK(g_planner.outcome() == PlanOutcome::PointUnreachable);
  CHECK_TRUE(g_planner.route_confirmed());  // the second search, at the cost's 20 m, agreed
  LONGS_EQUAL(0, g_planner.optimizer().evaluations());
  CHECK_FALSE(g_planner.last_candidate().valid);
  CHECK_FALSE(g_planner.current().valid);
  // The route is back at its own margin for the next search.
  DOUBLES_EQUAL(c.weights.coast_margin_m + c.route_extra_margin_m, g_planner.route_search().config().margin_m, 0.0);
  STRCMP_EQUAL("point_unreachable", to_string(PlanOutcome::PointUnreachable));
}

TEST(PlannerRoute, ADeadlineShorterThanTheOnlyDetourIsUnreachableInTime) {
  wall_with_far_gap();
  const PlannerConfig c = config();
  CHECK(g_planner.configure(c) == Status::Ok);
  // 1.5 km straight (600 s) but ~6 km round the wall's end (~2400 s); Tr + eps = 1200 s.
  CHECK(g_planner.begin(problem(kSouth, kNorth, 900.0f), map_view(), false) == Status::Ok);
  run_episode(g_planner, c);
  CHECK(g_planner.outcome() == PlanOutcome::UnreachableInTime);
  CHECK_TRUE(g_planner.route_confirmed());
  LONGS_EQUAL(0, g_planner.optimizer().evaluations());
  CHECK(g_planner.route_time_s() > 2000.0f);
  DOUBLES_EQUAL(g_planner.route_time_s(), g_planner.last_candidate().breakdown.tf_s, 0.0);
  // Without the front-end the same request spends the whole budget and finds nothing.
  PlannerConfig paper = c;
  paper.route = false;
  CHECK(g_planner.configure(paper) == Status::Ok);
  CHECK(g_planner.begin(problem(kSouth, kNorth, 900.0f), map_view(), false) == Status::Ok);
  LONGS_EQUAL(30 * 40, run_episode(g_planner, paper));
  CHECK(g_planner.outcome() == PlanOutcome::NoFeasiblePath);
}

TEST(PlannerRoute, AnEarliestArrivalWithinTheToleranceIsNotCancelled) {
  wall_with_far_gap();
  PlannerConfig c = config();
  c.route_extra_margin_m = 0.0f;  // one margin: no confirming search, the tolerance alone decides
  CHECK(g_planner.configure(c) == Status::Ok);
  CHECK(g_planner.begin(problem(kSouth, kNorth, 5000.0f), map_view(), false) == Status::Ok);
  run_episode(g_planner, c);
  const float earliest = g_planner.route_time_s();
  CHECK(earliest > 2000.0f);
  // Tr + eps 2 % below the route's time: within kRouteTimeTolerance (3 %), the optimizers decide.
  const float eps = 100.0f;
  CHECK(g_planner.begin(problem(kSouth, kNorth, earliest / 1.02f - eps, eps), map_view(), false) == Status::Ok);
  run_episode(g_planner, c);
  CHECK(g_planner.outcome() != PlanOutcome::UnreachableInTime);
  LONGS_EQUAL(30 * 40, g_planner.optimizer().evaluations());
  // 4 % below: beyond it, cancelled.
  CHECK(g_planner.begin(problem(kSouth, kNorth, earliest / 1.04f - eps, eps), map_view(), false) == Status::Ok);
  run_episode(g_planner, c);
  CHECK(g_planner.outcome() == PlanOutcome::UnreachableInTime);
}

TEST(PlannerRoute, APassageOpenOnlyAtTheCostsMarginIsNotCalledClosed) {
  // The wall's only gap is 50 m wide: its centre clears the coast by ~25 m, under the route's
  // 30 m and over the cost's 20 m. The first search finds no way; the confirming one does.
  water_everywhere();
  land(170, 0, 180, kCols);
  water(170, 200, 180, 205);
  init_map();
  const PlannerConfig c = config();
  CHECK(g_planner.configure(c) == Status::Ok);
  CHECK(g_planner.begin(problem(kSouth, kNorth, 5000.0f), map_view(), false) == Status::Ok);
  run_episode(g_planner, c);
  CHECK(g_planner.outcome() != PlanOutcome::PointUnreachable);
  CHECK(g_planner.route().count >= 2);  // traced at the end margin
  LONGS_EQUAL(30 * 40, g_planner.optimizer().evaluations());
  DOUBLES_EQUAL(c.weights.coast_margin_m + c.route_extra_margin_m, g_planner.route_search().config().margin_m, 0.0);
}

TEST(PlannerRoute, AReachablePointIsSeededFromTheRouteWithAPointPerTurn) {
  wall_with_far_gap();
  PlannerConfig c = config();
  c.max_control_points = 12;  // the route's turns choose the number (the default keeps 7)
  c.route_fit = false;        // the turns rule alone (the seed fit is tested below)
  CHECK(g_planner.configure(c) == Status::Ok);
  CHECK(g_planner.begin(problem(kSouth, kNorth, 2700.0f), map_view(), false) == Status::Ok);
  run_episode(g_planner, c);
  const Route& r = g_planner.route();
  CHECK(r.count >= 3);  // round the wall's end: at least one turn
  const std::uint32_t n = c.control_points + (r.count - 2u) < c.max_control_points ? c.control_points + (r.count - 2u)
                                                                                   : c.max_control_points;
  LONGS_EQUAL(n, g_planner.episode_basis().control_points());
  LONGS_EQUAL(n, g_planner.last_candidate().control_count);
  // route_fraction of the 30 members came from the route.
  LONGS_EQUAL(static_cast<int>(c.route_fraction * 30.0f), g_planner.route_seeds());
  // The flown path's basis follows the accepted path's number of points.
  if (g_planner.current().valid) LONGS_EQUAL(n, g_planner.basis().control_points());
  // A later cold episode on open water starts again from the configured number.
  CHECK(g_planner.begin(problem(kSouth, Vec3f(kSouth.x() + 100.0f, kSouth.y() + 1000.0f, 50.0f), 600.0f), map_view(),
                        false) == Status::Ok);
  run_episode(g_planner, c);
  CHECK(g_planner.route().count == 2);
  LONGS_EQUAL(c.control_points, g_planner.episode_basis().control_points());
}

TEST(PlannerRoute, WithoutTheFrontEndTheEpisodeIsThePapersAlone) {
  wall_with_far_gap();
  PlannerConfig c = config();
  c.route = false;
  CHECK(g_planner.configure(c) == Status::Ok);
  CHECK(g_planner.begin(problem(kSouth, kNorth, 2700.0f), map_view(), false) == Status::Ok);
  LONGS_EQUAL(30 * 40 / 50, [&] {
    int slices = 0;
    while (g_planner.planning()) {
      CHECK(g_planner.slice() <= c.evaluations_per_slice);
      ++slices;
    }
    return slices;
  }());
  LONGS_EQUAL(0, g_planner.route().count);
  LONGS_EQUAL(0, g_planner.route_seeds());
  LONGS_EQUAL(c.control_points, g_planner.episode_basis().control_points());
}

namespace {
world::ObstacleForecast g_obstacles[2];
}  // namespace

TEST(PlannerRoute, TheRouteGoesRoundATrackedObstacleAndObstaclesNeverGiveAVerdict) {
  water_everywhere();
  init_map();
  PlannerConfig c = config();
  CHECK(g_planner.configure(c) == Status::Ok);
  const Vec3f start(north_of_row(175), east_of_col(50), 50.0f), goal(north_of_row(175), east_of_col(300), 50.0f);
  // A static obstacle on the straight line, half-way.
  g_obstacles[0].position_m = Vec3f(start.x() + 10.0f, 0.5f * (start.y() + goal.y()), 50.0f);
  g_obstacles[0].radius_m = 60.0f;
  WorldView w = map_view();
  w.obstacles = g_obstacles;
  w.obstacle_count = 1;
  CHECK(g_planner.begin(problem(start, goal, 1200.0f), w, false) == Status::Ok);
  run_episode(g_planner, c);
  CHECK(g_planner.route_search().obstacles_avoided() == 1);
  CHECK(g_planner.route().count >= 3);  // round it, not the straight line
  CHECK(g_planner.route_seeds() > 0);
  // With route_obstacles off, the same request's route is the straight line.
  c.route_obstacles = false;
  CHECK(g_planner.configure(c) == Status::Ok);
  CHECK(g_planner.begin(problem(start, goal, 1200.0f), w, false) == Status::Ok);
  run_episode(g_planner, c);
  LONGS_EQUAL(0, g_planner.route_search().obstacles_avoided());
  LONGS_EQUAL(2, g_planner.route().count);

  // A moving track that sweeps across the whole map (east 1750 m), and the static obstacle moved
  // to a quarter of the way: no hard obstacle search connects the start, so the soft one keeps
  // the static obstacle (the route goes round it) and crosses the sweep; the episode is seeded,
  // not cancelled.
  c.route_obstacles = true;
  CHECK(g_planner.configure(c) == Status::Ok);
  g_obstacles[0].position_m.y() = 0.75f * start.y() + 0.25f * goal.y();
  g_obstacles[1].position_m = Vec3f(-200.0f, 0.5f * (start.y() + goal.y()), 50.0f);
  g_obstacles[1].velocity_mps = Vec3f(40.0f, 0.0f, 0.0f);
  g_obstacles[1].radius_m = 40.0f;
  g_obstacles[1].horizon_s = 120.0f;
  w.obstacle_count = 2;
  CHECK(g_planner.begin(problem(start, goal, 1200.0f), w, false) == Status::Ok);
  run_episode(g_planner, c);
  CHECK(g_planner.outcome() != PlanOutcome::PointUnreachable);
  LONGS_EQUAL(2, g_planner.route_search().obstacles_avoided());  // the search that was kept
  CHECK_TRUE(g_planner.route_search().soft_obstacles());
  const Route& r = g_planner.route();
  CHECK(r.count >= 3);
  for (std::uint16_t k = 0; k + 1 < r.count; ++k)
    for (int q = 0; q <= 100; ++q) {
      const Vec3f x = r.vertex_m[k] + (static_cast<float>(q) / 100.0f) * (r.vertex_m[k + 1] - r.vertex_m[k]);
      const float dn = x.x() - g_obstacles[0].position_m.x(), de = x.y() - g_obstacles[0].position_m.y();
      CHECK(std::sqrt(dn * dn + de * de) >= 60.0f + c.weights.obstacle_margin_m - 1e-2f);
    }
  // Its time is the traced route's (the search's times to go carry the crossing's weight).
  DOUBLES_EQUAL(r.time_s(), g_planner.route_time_s(), 1e-3);
  CHECK(g_planner.route_seeds() > 0);
  LONGS_EQUAL(30 * 40, g_planner.optimizer().evaluations());
  // Without the soft pass (route_crossing_weight 0) the route drops every obstacle: the straight
  // line, through both.
  c.route_crossing_weight = 0.0f;
  CHECK(g_planner.configure(c) == Status::Ok);
  CHECK(g_planner.begin(problem(start, goal, 1200.0f), w, false) == Status::Ok);
  run_episode(g_planner, c);
  LONGS_EQUAL(0, g_planner.route_search().obstacles_avoided());
  LONGS_EQUAL(2, g_planner.route().count);
  CHECK(g_planner.route_seeds() > 0);
  c.route_crossing_weight = -1.0f;
  CHECK(g_planner.configure(c) == Status::InvalidArgument);
}

TEST(PlannerRoute, ObstaclesThatCloseTheOnlyPassageWithTheExtraMarginAreKeptWithTheCostsMarginAlone) {
  // A wall across the map with one gap 400 m wide (east 1500-1900), and a static obstacle on each
  // side of the gap (radius 180 m, 200 m from the gap's centre line): with the route's extra 30 m
  // their capsules meet across the gap, with the cost's 5 m alone the straight line through it
  // is clear.
  water_everywhere();
  land(170, 0, 180, 150);
  land(170, 190, 180, 350);
  init_map();
  PlannerConfig c = config();
  CHECK(g_planner.configure(c) == Status::Ok);
  const Vec3f start(north_of_row(260), 1700.0f, 50.0f), goal(north_of_row(90), 1700.0f, 50.0f);
  for (int i = 0; i < 2; ++i) {
    g_obstacles[i] = world::ObstacleForecast{};
    g_obstacles[i].position_m = Vec3f(north_of_row(175), i == 0 ? 1500.0f : 1900.0f, 50.0f);
    g_obstacles[i].radius_m = 180.0f;
  }
  WorldView w = map_view();
  w.obstacles = g_obstacles;
  w.obstacle_count = 2;
  CHECK(g_planner.begin(problem(start, goal, 1000.0f), w, false) == Status::Ok);
  run_episode(g_planner, c);
  LONGS_EQUAL(2, g_planner.route_search().obstacles_avoided());  // the search that was kept
  const Route& r = g_planner.route();
  CHECK(r.count >= 2);
  for (std::uint16_t k = 0; k + 1 < r.count; ++k)
    for (int q = 0; q <= 100; ++q) {
      const Vec3f x = r.vertex_m[k] + (static_cast<float>(q) / 100.0f) * (r.vertex_m[k + 1] - r.vertex_m[k]);
      for (int i = 0; i < 2; ++i) {
        const float dn = x.x() - g_obstacles[i].position_m.x(), de = x.y() - g_obstacles[i].position_m.y();
        CHECK(std::sqrt(dn * dn + de * de) >= 180.0f + c.weights.obstacle_margin_m - 1e-2f);
      }
    }
}

// A serpentine: two walls across the map, open at alternate ends, between the start (south)
// and the point (north). The route winds round both walls' ends.
void serpentine() {
  water_everywhere();
  land(120, 60, 130, 350);
  land(220, 0, 230, 290);
  init_map();
}

TEST(PlannerRoute, TheSeedFitKeepsSevenPointsWhereTheSevenPointSeedIsClear) {
  water_everywhere();
  init_map();
  PlannerConfig c = config();
  CHECK(g_planner.configure(c) == Status::Ok);
  const Vec3f start(north_of_row(175), east_of_col(50), 50.0f), goal(north_of_row(175), east_of_col(250), 50.0f);
  // 2 km of open water, 800 s at 2.5 m/s; Tr 860 s: the unbent seed is within eps / 4 of Tr.
  CHECK(g_planner.begin(problem(start, goal, 860.0f, 300.0f), map_view(), false) == Status::Ok);
  run_episode(g_planner, c);
  LONGS_EQUAL(c.control_points, g_planner.episode_basis().control_points());
  LONGS_EQUAL(2, g_planner.fit_evaluations());  // n = 7, then the unbent seed's score: no bend
  LONGS_EQUAL(g_planner.optimizer().evaluations() + g_planner.fit_evaluations(),
              g_planner.last_candidate().evaluations);
  LONGS_EQUAL(1, g_planner.last_candidate().first_feasible_evaluation);  // member 0 is feasible
}

TEST(PlannerRoute, AWindingRouteRaisesThePointsUntilTheSeedIsClearAndTheSeedIsFeasible) {
  serpentine();
  PlannerConfig c = config();
  CHECK(g_planner.configure(c) == Status::Ok);
  const Vec3f start(north_of_row(320), east_of_col(30), 50.0f), goal(north_of_row(30), east_of_col(30), 50.0f);
  CHECK(g_planner.begin(problem(start, goal, 2800.0f, 300.0f), map_view(), false) == Status::Ok);
  run_episode(g_planner, c);
  CHECK(g_planner.route().count >= 5);
  const std::uint8_t n = g_planner.episode_basis().control_points();
  CHECK(n > c.control_points);
  CHECK(n <= c.fit_max_points);
  CHECK(g_planner.outcome() == PlanOutcome::Feasible);
  LONGS_EQUAL(1, g_planner.last_candidate().first_feasible_evaluation);
  // Without the fit the same request's seed is the route at 7 equal time steps: not feasible.
  c.route_fit = false;
  CHECK(g_planner.configure(c) == Status::Ok);
  CHECK(g_planner.begin(problem(start, goal, 2800.0f, 300.0f), map_view(), false) == Status::Ok);
  run_episode(g_planner, c);
  LONGS_EQUAL(c.control_points, g_planner.episode_basis().control_points());
  LONGS_EQUAL(0, g_planner.fit_evaluations());
  CHECK(g_planner.last_candidate().first_feasible_evaluation != 1);
}

namespace {
Route g_route_ref;  // 5 KB: static
}  // namespace

TEST(PlannerRoute, TheTraceRunsInSlicesOfTheRouteBudgetAndGivesTheSameRouteAndPlan) {
  serpentine();
  PlannerConfig c = config();
  CHECK(g_planner.configure(c) == Status::Ok);
  const Vec3f start(north_of_row(320), east_of_col(30), 50.0f), goal(north_of_row(30), east_of_col(30), 50.0f);
  CHECK(g_planner.begin(problem(start, goal, 2800.0f, 300.0f), map_view(), false) == Status::Ok);
  run_episode(g_planner, c);
  g_route_ref = g_planner.route();
  const Plan ref = g_planner.last_candidate();
  CHECK(g_route_ref.count >= 5);
  // Three route operations (and evaluations) per slice: the trace (27 operations and more) spans
  // slices of its own, each within the budget (run_episode checks every slice).
  c.route_work_per_slice = 3;
  c.evaluations_per_slice = 3;
  CHECK(g_planner.configure(c) == Status::Ok);
  CHECK(g_planner.begin(problem(start, goal, 2800.0f, 300.0f), map_view(), false) == Status::Ok);
  run_episode(g_planner, c);
  const Route& r = g_planner.route();
  LONGS_EQUAL(g_route_ref.count, r.count);
  CHECK(std::memcmp(g_route_ref.vertex_m, r.vertex_m, sizeof(Vec3f) * r.count) == 0);
  CHECK(std::memcmp(g_route_ref.t_s, r.t_s, sizeof(float) * r.count) == 0);
  const Plan& p = g_planner.last_candidate();
  CHECK(g_planner.outcome() == PlanOutcome::Feasible);
  CHECK(p.breakdown.feasible == ref.breakdown.feasible);
  CHECK(std::memcmp(&p.breakdown.total, &ref.breakdown.total, sizeof(float)) == 0);
  LONGS_EQUAL(ref.control_count, p.control_count);
  CHECK(std::memcmp(p.control_m, ref.control_m, sizeof(Vec3f) * p.control_count) == 0);
}

TEST(PlannerRoute, AnEarlySeedIsBentTowardsTrInBoundedSlices) {
  water_everywhere();
  init_map();
  PlannerConfig c = config();
  CHECK(g_planner.configure(c) == Status::Ok);
  const Vec3f start(north_of_row(175), east_of_col(50), 50.0f), goal(north_of_row(175), east_of_col(250), 50.0f);
  // 800 s straight; Tr 1000 s, eps 60 s: the unbent seed is 200 s early, out of the window.
  CHECK(g_planner.begin(problem(start, goal, 1000.0f, 60.0f), map_view(), false) == Status::Ok);
  std::uint32_t fitted = 0;  // at most one of the fit's evaluations per slice
  while (g_planner.planning()) {
    g_planner.slice();
    CHECK(g_planner.fit_evaluations() <= fitted + 1u);
    fitted = g_planner.fit_evaluations();
  }
  LONGS_EQUAL(c.control_points, g_planner.episode_basis().control_points());
  CHECK(g_planner.fit_evaluations() > 2);
  CHECK(g_planner.fit_evaluations() <= 2u + c.fit_stretch_steps);
  // A feasible path in the initial population (30 members): the bent seed or a near copy.
  CHECK(g_planner.last_candidate().first_feasible_evaluation <= 30u);
  // Without the fit no member of the initial population is in the window.
  c.route_fit = false;
  CHECK(g_planner.configure(c) == Status::Ok);
  CHECK(g_planner.begin(problem(start, goal, 1000.0f, 60.0f), map_view(), false) == Status::Ok);
  run_episode(g_planner, c);
  CHECK(g_planner.last_candidate().first_feasible_evaluation > 30u);
}
