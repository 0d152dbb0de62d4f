// The online planner (Sec. 3.2, Fig. 3): bounded slices, first feasible plan, accept only
// feasible paths, "no feasible path" at the end of the budget, warm start from the flown path,
// and the re-planning triggers.
#include <cstdint>
#include <limits>

#include "firmware/plan/planner.hpp"

#include <CppUTest/TestHarness.h>

using namespace rdv;
using namespace rdv::plan;

namespace {

Planner g_planner;  // static storage, as on the vehicle

PlannerConfig small_config(Algorithm a, std::uint64_t seed) {
  PlannerConfig c;
  c.optimizer.algorithm = a;
  c.optimizer.population = 30;
  c.optimizer.iterations = 40;
  c.optimizer.seed = seed;
  c.samples = 32;
  c.evaluations_per_slice = 50;
  return c;
}

PlanProblem open_water_problem() {
  PlanProblem p;
  p.start_m = Vec3f(500.0f, 500.0f, 50.0f);
  p.goal_m = Vec3f(2500.0f, 2800.0f, 60.0f);
  p.time_to_go_s = 1500.0f;  // straight line ~3050 m / 2.5 m/s = 1220 s: a detour is wanted
  p.eps_s = 300.0f;
  p.volume_min_m = Vec3f(0.0f, 0.0f, 0.0f);
  p.volume_max_m = Vec3f(3500.0f, 3500.0f, 200.0f);
  return p;
}

int slices_until_done(Planner& pl, std::uint32_t max_per_slice) {
  int slices = 0;
  while (pl.planning()) {
    const std::uint32_t done = pl.slice();
    CHECK(done <= max_per_slice);
    ++slices;
    if (slices > 100000) break;
  }
  return slices;
}

}  // namespace

TEST_GROUP(Planner){};

TEST(Planner, PlansAFeasiblePathInBoundedSlices) {
  const PlannerConfig cfg = small_config(Algorithm::De, 3);
  CHECK(g_planner.configure(cfg) == Status::Ok);
  CHECK(g_planner.begin(open_water_problem(), WorldView{}, false) == Status::Ok);
  const int slices = slices_until_done(g_planner, cfg.evaluations_per_slice);
  LONGS_EQUAL(30 * 40 / 50, slices);  // budget / slice, exactly
  CHECK(g_planner.outcome() == PlanOutcome::Feasible);
  CHECK_TRUE(g_planner.current().valid);
  CHECK_TRUE(g_planner.current().breakdown.feasible);
  CHECK(g_planner.current().first_feasible_evaluation <= 30u * 40u);
  DOUBLES_EQUAL(1500.0, g_planner.current().breakdown.tf_s, 300.0);
}

TEST(Planner, ImpossibleDeadlineReportsNoFeasiblePathAndKeepsTheFlownPath) {
  const PlannerConfig cfg = small_config(Algorithm::Pso, 4);
  CHECK(g_planner.configure(cfg) == Status::Ok);
  CHECK(g_planner.begin(open_water_problem(), WorldView{}, false) == Status::Ok);
  slices_until_done(g_planner, cfg.evaluations_per_slice);
  CHECK(g_planner.outcome() == PlanOutcome::Feasible);
  const Plan kept = g_planner.current();

  PlanProblem rushed = open_water_problem();
  rushed.time_to_go_s = 400.0f;  // 3 km in 400 s at 2.5 m/s: impossible even with eps
  CHECK(g_planner.begin(rushed, WorldView{}, true) == Status::Ok);
  slices_until_done(g_planner, cfg.evaluations_per_slice);
  CHECK(g_planner.outcome() == PlanOutcome::NoFeasiblePath);
  CHECK_FALSE(g_planner.last_candidate().valid);
  // Fig. 3: "otherwise follow the previous path".
  CHECK_TRUE(g_planner.current().valid);
  LONGS_EQUAL(kept.episode, g_planner.current().episode);
  LONGS_EQUAL(1, g_planner.rejected_plans());
}

TEST(Planner, WarmStartReachesFeasibilityNoLaterThanColdStart) {
  // Plan, move the start a little along the path, re-plan warm and cold with the same seed.
  int warm_better_or_equal = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    PlannerConfig cfg = small_config(Algorithm::De, seed);
    CHECK(g_planner.configure(cfg) == Status::Ok);
    CHECK(g_planner.begin(open_water_problem(), WorldView{}, false) == Status::Ok);
    slices_until_done(g_planner, cfg.evaluations_per_slice);
    CHECK_TRUE(g_planner.current().valid);
    TrajectoryHistory h;
    CHECK_TRUE(g_planner.sample_current(WorldView{}, h).ok());
    PlanProblem next = open_water_problem();
    next.start_m = h.position_m[4];
    next.time_to_go_s = open_water_problem().time_to_go_s - h.t_s[4];
    next.t0_s = h.t_s[4];
    const Plan before = g_planner.current();

    CHECK(g_planner.begin(next, WorldView{}, true) == Status::Ok);
    slices_until_done(g_planner, cfg.evaluations_per_slice);
    const std::uint32_t warm = g_planner.last_candidate().first_feasible_evaluation;
    CHECK_TRUE(g_planner.last_candidate().warm_started);

    CHECK(g_planner.configure(cfg) == Status::Ok);  // forget the path: a cold start
    CHECK(g_planner.begin(next, WorldView{}, true) == Status::Ok);
    slices_until_done(g_planner, cfg.evaluations_per_slice);
    const std::uint32_t cold = g_planner.last_candidate().first_feasible_evaluation;
    CHECK_FALSE(g_planner.last_candidate().warm_started);
    if (warm <= cold) ++warm_better_or_equal;
    (void)before;
  }
  CHECK(warm_better_or_equal >= 4);
}

TEST(Planner, CheckCurrentSeesAnObstacleThatMovedOntoThePath) {
  const PlannerConfig cfg = small_config(Algorithm::De, 9);
  CHECK(g_planner.configure(cfg) == Status::Ok);
  CHECK(g_planner.begin(open_water_problem(), WorldView{}, false) == Status::Ok);
  slices_until_done(g_planner, cfg.evaluations_per_slice);
  TrajectoryHistory h;
  CHECK_TRUE(g_planner.sample_current(WorldView{}, h).ok());
  Result<CostBreakdown> clear = g_planner.check_current(0.0f, WorldView{});
  CHECK_TRUE(clear.ok());
  CHECK_TRUE(clear.value().feasible);
  // A static obstacle parked on the path, where the vehicle will be at h.t_s[16].
  world::ObstacleForecast ob;
  ob.position_m = h.position_m[16];
  ob.radius_m = 20.0f;
  WorldView w;
  w.obstacles = &ob;
  w.obstacle_count = 1;
  Result<CostBreakdown> blocked = g_planner.check_current(0.0f, w);
  CHECK_TRUE(blocked.ok());
  CHECK_FALSE(blocked.value().feasible);
  CHECK(blocked.value().collision > 0.0f);
  // Once the vehicle is past that point, the same obstacle is behind it: no longer a trigger.
  Result<CostBreakdown> behind = g_planner.check_current(h.t_s[20], w);
  CHECK_TRUE(behind.ok());
  DOUBLES_EQUAL(0.0, behind.value().collision, 0.0);
}

TEST(Planner, RejectsBadConfigurationAndUseBeforeConfigure) {
  static Planner fresh;
  CHECK(fresh.begin(open_water_problem(), WorldView{}, false) == Status::NotReady);
  PlannerConfig cfg = small_config(Algorithm::Fa, 1);
  cfg.evaluations_per_slice = 0;
  CHECK(fresh.configure(cfg) == Status::InvalidArgument);
  cfg = small_config(Algorithm::Fa, 1);
  cfg.control_points = 2;
  CHECK(fresh.configure(cfg) != Status::Ok);
  cfg = small_config(Algorithm::Fa, 1);
  CHECK(fresh.configure(cfg) == Status::Ok);
  PlanProblem bad = open_water_problem();
  bad.goal_m.x() = std::numeric_limits<float>::quiet_NaN();
  CHECK(fresh.begin(bad, WorldView{}, false) == Status::NotFinite);
  CHECK_FALSE(fresh.planning());
}

TEST_GROUP(ReplanMonitor){};

TEST(ReplanMonitor, ReportsTheMostUrgentReason) {
  ReplanMonitor m(40.0f);
  ReplanInputs base;
  m.planned_with(base);
  CHECK(m.check(base) == ReplanReason::None);
  ReplanInputs in = base;
  in.current_version = 1;
  CHECK(m.check(in) == ReplanReason::CurrentUpdate);
  in.cross_track_m = 41.0f;
  CHECK(m.check(in) == ReplanReason::CrossTrack);
  in.obstacle_version = 3;
  CHECK(m.check(in) == ReplanReason::ObstacleChange);
  in.bounds_ok = false;  // a bound broken ahead outranks the changes, a collision outranks it
  CHECK(m.check(in) == ReplanReason::BoundViolation);
  in.path_feasible = false;
  CHECK(m.check(in) == ReplanReason::PredictedViolation);
  in.rendezvous_version = 2;
  CHECK(m.check(in) == ReplanReason::NewRendezvous);
  m.planned_with(in);
  in.path_feasible = true;
  in.bounds_ok = true;
  in.cross_track_m = 0.0f;
  CHECK(m.check(in) == ReplanReason::None);
  STRCMP_EQUAL("obstacle_change", to_string(ReplanReason::ObstacleChange));  // one token: logs are key=value
}
