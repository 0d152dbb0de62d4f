// The planner's safety adoption (Planner::accept_candidate_for_safety, the mission's choice when
// the flown path is predicted to collide): the episode's best path is adopted although it is
// late, but never when it collides or breaks a state bound, never while the episode runs, and
// never when there is no finished episode. Each rule here is one of tests/mutations.txt
// (scripts/mutation-probe.sh); before these, only the slow whole-mission tests noticed a planner
// that adopted colliding paths.
#include <cstdint>

#include "firmware/plan/planner.hpp"
#include "firmware/world/obstacle_forecast.hpp"

#include <CppUTest/TestHarness.h>

using namespace rdv;
using namespace rdv::plan;

namespace {

Planner g_planner;  // static storage, as on the vehicle

PlannerConfig small_config(std::uint64_t seed) {
  PlannerConfig c;
  c.optimizer.algorithm = Algorithm::De;
  c.optimizer.population = 30;
  c.optimizer.iterations = 40;
  c.optimizer.seed = seed;
  c.samples = 32;
  c.evaluations_per_slice = 400;
  return c;
}

// 1000 m due north in open water: 400 s at 2.5 m/s, inside [350, 550] s.
PlanProblem open_water() {
  PlanProblem p;
  p.start_m = Vec3f(500.0f, 500.0f, 50.0f);
  p.goal_m = Vec3f(1500.0f, 500.0f, 50.0f);
  p.time_to_go_s = 450.0f;
  p.eps_s = 100.0f;
  p.volume_min_m = Vec3f(0.0f, 0.0f, 0.0f);
  p.volume_max_m = Vec3f(2000.0f, 2000.0f, 200.0f);
  return p;
}

void run_episode(const PlanProblem& p, const WorldView& w, bool warm) {
  CHECK(g_planner.begin(p, w, warm) == Status::Ok);
  for (int i = 0; i < 1000 && g_planner.planning(); ++i) (void)g_planner.slice();
  CHECK_FALSE(g_planner.planning());
}

// A first plan in open water: the path being flown.
void fly_first_plan() {
  CHECK(g_planner.configure(small_config(1)) == Status::Ok);
  run_episode(open_water(), WorldView{}, false);
  CHECK(g_planner.outcome() == PlanOutcome::Feasible);
}

}  // namespace

TEST_GROUP(PlannerSafetyAdoption){};

TEST(PlannerSafetyAdoption, ALateButCleanCandidateIsAdopted) {
  fly_first_plan();
  PlanProblem rushed = open_water();
  rushed.time_to_go_s = 250.0f;  // 1000 m in at most 300 s at 2.5 m/s: every path is late
  rushed.eps_s = 50.0f;
  run_episode(rushed, WorldView{}, true);
  CHECK(g_planner.outcome() == PlanOutcome::NoFeasiblePath);
  const CostBreakdown& b = g_planner.last_candidate().breakdown;
  CHECK(b.time_window > 0.0f);
  DOUBLES_EQUAL(0.0, b.collision, 0.0);
  CHECK(g_planner.accept_candidate_for_safety() == Status::Ok);
  CHECK_TRUE(g_planner.current().valid);
  LONGS_EQUAL(g_planner.episodes(), g_planner.current().episode);
}

TEST(PlannerSafetyAdoption, ACollidingCandidateIsRefusedAndTheFlownPathStays) {
  fly_first_plan();
  const std::uint32_t flown = g_planner.current().episode;
  // An obstacle parked on the rendezvous point: every path ends inside it.
  world::ObstacleForecast ob;
  ob.position_m = open_water().goal_m;
  ob.radius_m = 20.0f;
  WorldView w;
  w.obstacles = &ob;
  w.obstacle_count = 1;
  run_episode(open_water(), w, true);
  CHECK(g_planner.outcome() == PlanOutcome::NoFeasiblePath);
  const CostBreakdown& b = g_planner.last_candidate().breakdown;
  CHECK(b.collision > 0.0f);
  // What the candidate breaks is the collision alone: the refusal below is for it.
  DOUBLES_EQUAL(0.0, b.surge + b.sway + b.pitch + b.yaw_rate, 0.0);
  CHECK(g_planner.accept_candidate_for_safety() == Status::Infeasible);
  LONGS_EQUAL(flown, g_planner.current().episode);
  CHECK_TRUE(g_planner.current().valid);
}

TEST(PlannerSafetyAdoption, ACandidateBeyondTheVehiclesPitchIsRefused) {
  fly_first_plan();
  const std::uint32_t flown = g_planner.current().episode;
  // 195 m down over 500 m is 21.3 deg of pitch (the limit is 20), and the time leaves no room
  // for the longer track a shallower descent needs.
  PlanProblem dive = open_water();
  dive.start_m = Vec3f(500.0f, 500.0f, 5.0f);
  dive.goal_m = Vec3f(1000.0f, 500.0f, 200.0f);
  dive.time_to_go_s = 214.7f;  // the straight line, 536.7 m at 2.5 m/s
  dive.eps_s = 10.0f;
  run_episode(dive, WorldView{}, false);
  CHECK(g_planner.outcome() == PlanOutcome::NoFeasiblePath);
  const CostBreakdown& b = g_planner.last_candidate().breakdown;
  CHECK(b.pitch > 0.0f);
  DOUBLES_EQUAL(0.0, b.collision + b.yaw_rate, 0.0);
  CHECK(g_planner.accept_candidate_for_safety() == Status::Infeasible);
  LONGS_EQUAL(flown, g_planner.current().episode);
}

TEST(PlannerSafetyAdoption, NothingIsAdoptedWhileTheEpisodeRuns) {
  fly_first_plan();
  const std::uint32_t flown = g_planner.current().episode;
  PlanProblem rushed = open_water();
  rushed.time_to_go_s = 250.0f;
  rushed.eps_s = 50.0f;
  CHECK(g_planner.begin(rushed, WorldView{}, true) == Status::Ok);
  (void)g_planner.slice();  // part of the budget: the candidate is the last episode's
  CHECK_TRUE(g_planner.planning());
  CHECK(g_planner.accept_candidate_for_safety() == Status::NotReady);
  LONGS_EQUAL(flown, g_planner.current().episode);
}

TEST(PlannerSafetyAdoption, WithoutAFinishedEpisodeThereIsNothingToAdopt) {
  CHECK(g_planner.configure(small_config(1)) == Status::Ok);
  CHECK(g_planner.accept_candidate_for_safety() == Status::Empty);
  CHECK_FALSE(g_planner.current().valid);
}
