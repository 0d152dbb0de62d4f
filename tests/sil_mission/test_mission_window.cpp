// The rendezvous window (docs/mission.md "The rendezvous window"): a follower that reaches the
// point after Tr + eps has missed it -- failsafe and a cancel, never Arrived, Waiting or Met --
// while one at the point by Tr + eps meets the leader even if the tick that says so comes later.
// And Transit's sub-state lives in Transit: a re-plan still in flight when a transit ended is not
// taken up by the next one. A new rendezvous while Waiting is planned for; a point the route
// front-end finds unreachable by water is cancelled with that reason.
// The request rules (MissionRequests): a refused request, or one no feasible path serves, is
// answered with a cancel naming the reason; a repeat of the request being served changes nothing.
// The safety rules of the transit (MissionSafety): an obstacle the sonar tracks on the flown path
// is a predicted violation, re-planned at once; a late but collision-free candidate replaces the
// colliding path (avoidance), and with none, the vehicle holds clear (evade hold).
// The real Mission, planner and guidance in open water (no map or current, except one test's crafted
// lagoon map; obstacles only where a test feeds the tracker sonar scans); the vehicle is placed by
// the navigation estimate the test gives each tick. Each rule here is one of tests/mutations.txt
// (scripts/mutation-probe.sh).
#include <cstdint>
#include <cstring>
#include <vector>

#include "firmware/mission/guidance.hpp"
#include "firmware/mission/mission.hpp"
#include "firmware/plan/planner.hpp"
#include "firmware/world/coast_map.hpp"
#include "firmware/world/current_field.hpp"
#include "firmware/world/obstacle_tracker.hpp"
#include "tests/support/current_grids.hpp"
#include "tests/world_obstacles/obstacle_scene.hpp"

#include <CppUTest/TestHarness.h>

using namespace rdv;
using namespace rdv::mission;

namespace {

// Static storage, as on the vehicle (the coast map alone is ~0.5 MB).
plan::Planner g_planner;
Guidance g_guidance;
world::CoastMap g_coast;
world::CurrentField g_current;
world::ObstacleTracker g_tracker;

constexpr float kTr = 400.0f;   // rendezvous time
constexpr float kEps = 200.0f;  // window [200, 600] s
const Vec3f kStart(500.0f, 500.0f, 50.0f);
const Vec3f kPoint(1000.0f, 500.0f, 50.0f);  // 500 m: 200 s at 2.5 m/s, inside the window

hal::NavEstimate at(const Vec3f& p) {
  hal::NavEstimate n;
  n.north_m = p.x();
  n.east_m = p.y();
  n.depth_m = p.z();
  n.valid = true;
  return n;
}

comms::RendezvousRequest request(std::uint16_t id, const Vec3f& point, float tr_s, float eps_s = kEps) {
  comms::RendezvousRequest r;
  r.request_id = id;
  r.north_m = point.x();
  r.east_m = point.y();
  r.depth_m = point.z();
  r.rendezvous_time_s = tr_s;
  r.tolerance_s = eps_s;
  return r;
}

struct Window {
  Mission mission;

  explicit Window(std::uint16_t replan_iterations = MissionConfig{}.replan_iterations,
                  const world::CoastMap& coast = g_coast, const world::CurrentField& current = g_current)
      : mission(g_planner, g_guidance, coast, current, g_tracker) {
    g_tracker = world::ObstacleTracker{};  // no tracks, not ready: only MissionSafety feeds it
    plan::PlannerConfig pc;
    pc.optimizer.algorithm = plan::Algorithm::De;
    pc.optimizer.population = 30;
    pc.optimizer.iterations = 40;
    pc.optimizer.seed = 7;
    pc.samples = 32;
    pc.evaluations_per_slice = 400;
    pc.route = true;  // the route front-end (the default): the lagoon test needs its verdict
    CHECK(g_planner.configure(pc) == Status::Ok);
    MissionConfig mc;
    mc.volume_max_m = Vec3f(1500.0f, 1500.0f, 200.0f);
    mc.plan_iterations = 40;
    mc.replan_iterations = replan_iterations;
    CHECK(mission.configure(mc) == Status::Ok);
  }

  // Loiter (or Met) -> Planning -> Transit with a feasible first plan, one second after t0_s.
  void start_transit(const comms::RendezvousRequest& r = request(1, kPoint, kTr), float t0_s = 0.0f) {
    mission.on_request(r, t0_s);
    mission.tick(at(kStart), t0_s);
    CHECK(mission.state() == MissionState::Planning);
    while (g_planner.planning()) (void)g_planner.slice();
    mission.tick(at(kStart), t0_s + 1.0f);
    CHECK_TEXT(mission.state() == MissionState::Transit, "the first plan was not feasible");
    drain();
    LONGS_EQUAL(1, sent.size());  // the proceed
    sent.clear();
  }
  // Transit ticks away from the point, up to `t_s`.
  void fly_until(float t_s) {
    for (float t = 5.0f; t < t_s; t += 5.0f) mission.tick(at(kStart), t);
    CHECK(mission.state() == MissionState::Transit);
    drain();
  }
  std::vector<MissionEventType> drain() {
    std::vector<MissionEventType> types;
    MissionEvent e;
    while (mission.pop_event(e)) {
      types.push_back(e.type());
      visit_payload(e, [&](const auto& p) { remember(p); });
    }
    comms::Message m;
    while (mission.pop_outgoing(m)) sent.push_back(m);
    return types;
  }
  template <class P>
  void remember(const P&) {}
  void remember(const WindowTime& w) { t_minus_tr.push_back(w.t_minus_tr_s); }
  void remember(const ReplanTrigger& r) {
    replan_reasons.push_back(r.reason);
    replan_bounds.push_back(r.bound);
  }

  std::vector<comms::Message> sent;
  std::vector<float> t_minus_tr;
  std::vector<plan::ReplanReason> replan_reasons;
  std::vector<plan::PathBound> replan_bounds;
};

bool has(const std::vector<MissionEventType>& v, MissionEventType t) {
  for (MissionEventType x : v)
    if (x == t) return true;
  return false;
}

}  // namespace

TEST_GROUP(MissionWindow){};

TEST(MissionWindow, ReachingThePointAfterTrPlusEpsIsAFailsafeNotARendezvous) {
  Window w;
  w.start_transit();
  w.fly_until(kTr + kEps);
  w.mission.tick(at(kPoint), kTr + kEps + 0.2f);  // at the point, one tick after the window closed
  const std::vector<MissionEventType> ev = w.drain();
  CHECK(w.mission.state() == MissionState::Failsafe);
  CHECK_TRUE(has(ev, MissionEventType::Failsafe));
  CHECK_FALSE(has(ev, MissionEventType::Arrived));
  LONGS_EQUAL(1, w.sent.size());
  CHECK(w.sent[0].type == comms::MessageType::Cancel);
  CHECK(w.sent[0].cancel.reason == comms::CancelReason::Other);
  // And it stays given up: no later tick turns it into a rendezvous.
  w.mission.tick(at(kPoint), kTr + kEps + 0.4f);
  CHECK(w.mission.state() == MissionState::Failsafe);
  CHECK_FALSE(has(w.drain(), MissionEventType::Met));
}

TEST(MissionWindow, AtThePointByTrPlusEpsMeetsEvenWhenTheNextTickIsPastIt) {
  Window w;
  w.start_transit();
  w.fly_until(kTr + kEps);
  w.mission.tick(at(kPoint), kTr + kEps - 0.1f);  // arrives inside the window
  CHECK_TRUE(has(w.drain(), MissionEventType::Arrived));
  CHECK(w.mission.state() == MissionState::Waiting);
  w.mission.tick(at(kPoint), kTr + kEps + 0.1f);
  CHECK_TRUE(has(w.drain(), MissionEventType::Met));
  CHECK(w.mission.state() == MissionState::Met);
  LONGS_EQUAL(0, w.sent.size());  // no cancel
}

// The holding circle at the point stays inside the arrive radius in truth with the navigator's
// error (the SIL's bound, 10 m): at 25 m long holds drifted 31-34 m from the point while the
// firmware declared met (docs/mission.md "Waiting").
TEST(MissionWindow, TheHoldingCircleLeavesRoomForTheNavigatorsError) {
  constexpr float kNavBoundM = 10.0f;  // NavigationParams::position_bound_m
  CHECK(GuidanceConfig{}.hold_radius_m + kNavBoundM < MissionConfig{}.arrive_radius_m);
}

TEST(MissionWindow, EarlyArrivalWaitsForTheWindowToOpen) {
  Window w;
  w.start_transit();
  w.mission.tick(at(kPoint), 100.0f);
  CHECK(w.mission.state() == MissionState::Waiting);
  w.mission.tick(at(kPoint), kTr - kEps - 0.2f);
  CHECK(w.mission.state() == MissionState::Waiting);
  w.mission.tick(at(kPoint), kTr - kEps);
  CHECK(w.mission.state() == MissionState::Met);
  w.drain();
  LONGS_EQUAL(2, w.t_minus_tr.size());  // arrived, rendezvous
  DOUBLES_EQUAL(100.0f - kTr, w.t_minus_tr[0], 1e-3);
  DOUBLES_EQUAL(-kEps, w.t_minus_tr[1], 1e-3);
}

TEST(MissionWindow, ANewTransitDoesNotTakeUpTheLastOnesReplan) {
  Window w;
  w.start_transit();
  // A new point during the transit: an urgent re-plan starts ...
  const Vec3f moved(1100.0f, 500.0f, 50.0f);
  w.mission.on_request(request(2, moved, kTr), 10.0f);
  w.mission.tick(at(kStart), 10.0f);
  CHECK(w.mission.transit_mode() == TransitMode::Replan);
  // ... and the vehicle is at the new point before it finishes: Waiting, then Met.
  w.mission.tick(at(moved), 100.0f);
  w.mission.tick(at(moved), 200.0f);
  CHECK(w.mission.state() == MissionState::Met);
  while (g_planner.planning()) (void)g_planner.slice();
  w.drain();
  w.sent.clear();
  // A new request after the rendezvous: planned, proceeded, flown -- and nothing else.
  w.start_transit(request(3, kPoint, 700.0f), 300.0f);
  CHECK(w.mission.transit_mode() == TransitMode::Follow);
  w.mission.tick(at(kStart), 302.0f);
  const std::vector<MissionEventType> ev = w.drain();
  CHECK_FALSE(has(ev, MissionEventType::ReplanAccepted));
  CHECK_FALSE(has(ev, MissionEventType::ReplanRejected));
  LONGS_EQUAL(0, w.sent.size());  // no second proceed
}

TEST(MissionWindow, ANewRendezvousWhileWaitingIsPlannedFor) {
  Window w;
  w.start_transit();
  w.mission.tick(at(kPoint), 100.0f);  // early at the point: waiting for the window
  CHECK(w.mission.state() == MissionState::Waiting);
  w.drain();
  // The leader moves the rendezvous: another point, later. There is no transit to re-plan: the
  // follower plans from where it holds, proceeds and flies there.
  const Vec3f moved(1000.0f, 1000.0f, 50.0f);
  w.mission.on_request(request(2, moved, 700.0f), 110.0f);
  w.mission.tick(at(kPoint), 110.0f);
  CHECK(w.mission.state() == MissionState::Planning);
  while (g_planner.planning()) (void)g_planner.slice();
  w.mission.tick(at(kPoint), 111.0f);
  CHECK(w.mission.state() == MissionState::Transit);
  const std::vector<MissionEventType> ev = w.drain();
  CHECK_TRUE(has(ev, MissionEventType::PlanAccepted));
  LONGS_EQUAL(1, w.sent.size());
  CHECK(w.sent[0].type == comms::MessageType::Proceed);
  LONGS_EQUAL(2, w.sent[0].proceed.request_id);
  // The old window opening (Tr - eps = 200 s) is no rendezvous any more.
  w.mission.tick(at(kPoint), kTr - kEps);
  CHECK(w.mission.state() == MissionState::Transit);
  // And a repeat of the new request while at its point changes nothing.
  w.mission.tick(at(moved), 300.0f);
  CHECK(w.mission.state() == MissionState::Waiting);
  w.mission.on_request(request(2, moved, 700.0f), 310.0f);
  w.mission.tick(at(moved), 310.0f);
  CHECK(w.mission.state() == MissionState::Waiting);
}

// A start in a closed lagoon (the route front-end's verdict, docs/planner.md "Using the route"):
// cancelled at once with the reason point_unreachable, back to loitering.
world::CoastMap g_lagoon;
std::uint8_t g_lagoon_raster[150 * 150];

// 1.5 km of 10 m cells; a ring of land (150 m thick) around a 400 m square lagoon, north and
// east 550..950 m.
void init_lagoon() {
  std::memset(g_lagoon_raster, 255, sizeof g_lagoon_raster);
  for (int r = 40; r < 110; ++r)
    for (int c = 40; c < 110; ++c)
      if (r < 55 || r >= 95 || c < 55 || c >= 95) g_lagoon_raster[r * 150 + c] = 0;
  hal::MapView v;
  v.water = g_lagoon_raster;
  v.rows = v.cols = 150;
  v.cell_m = 10.0f;
  v.origin_north_m = 1500.0;
  CHECK(g_lagoon.init(v) == Status::Ok);
}

TEST(MissionWindow, APointThatCannotBeReachedByWaterIsCancelledWithThatReason) {
  init_lagoon();
  Window w(MissionConfig{}.replan_iterations, g_lagoon);
  const Vec3f in_lagoon(745.0f, 755.0f, 50.0f);
  w.mission.on_request(request(1, Vec3f(1300.0f, 750.0f, 50.0f), 1000.0f), 0.0f);
  w.mission.tick(at(in_lagoon), 0.0f);
  CHECK(w.mission.state() == MissionState::Planning);
  while (g_planner.planning()) (void)g_planner.slice();
  w.mission.tick(at(in_lagoon), 1.0f);
  CHECK(w.mission.state() == MissionState::Loiter);
  const std::vector<MissionEventType> ev = w.drain();
  CHECK_TRUE(has(ev, MissionEventType::PlanFailed));
  LONGS_EQUAL(1, w.sent.size());
  CHECK(w.sent[0].type == comms::MessageType::Cancel);
  CHECK(w.sent[0].cancel.reason == comms::CancelReason::PointUnreachable);
  LONGS_EQUAL(0, g_planner.optimizer().evaluations());
}

// The same lagoon, the follower 50 m off its south shore: cancelled, it loiters on a circle moved
// clear of the coast (the whole circle keeps point_clearance_m), not on one centred on itself,
// which would cross the shore. In a lagoon too small for any circle, it holds where it is.
TEST(MissionWindow, ACancelledFollowerNearTheCoastLoitersClearOfIt) {
  init_lagoon();
  Window w(MissionConfig{}.replan_iterations, g_lagoon);
  const Vec3f near_shore(600.0f, 755.0f, 50.0f);  // the shore is at north 550 m
  w.mission.on_request(request(1, Vec3f(1300.0f, 750.0f, 50.0f), 1000.0f), 0.0f);
  w.mission.tick(at(near_shore), 0.0f);
  while (g_planner.planning()) (void)g_planner.slice();
  w.mission.tick(at(near_shore), 1.0f);
  CHECK(w.mission.state() == MissionState::Loiter);
  CHECK(g_guidance.mode() == GuidanceMode::Loiter);
  const Vec3f c = g_guidance.loiter_centre_m();
  const MissionConfig mc;
  CHECK(g_lagoon.clearance_m(c.x(), c.y()) >= mc.loiter_radius_m + mc.point_clearance_m);
  CHECK(c.x() > near_shore.x());  // moved away from the shore
}

// The same shore, the follower started 50 m off it: its very first circle (before any request)
// is moved clear of the coast too, not centred on the start.
TEST(MissionWindow, AFollowerStartedNearTheCoastLoitersClearOfIt) {
  init_lagoon();
  Window w(MissionConfig{}.replan_iterations, g_lagoon);
  const Vec3f near_shore(600.0f, 755.0f, 50.0f);
  MissionConfig mc;
  mc.volume_max_m = Vec3f(1500.0f, 1500.0f, 200.0f);
  mc.loiter_centre_m = near_shore;
  CHECK(w.mission.configure(mc) == Status::Ok);
  CHECK(w.mission.state() == MissionState::Loiter);
  CHECK(g_guidance.mode() == GuidanceMode::Loiter);
  const Vec3f c = g_guidance.loiter_centre_m();
  CHECK(g_lagoon.clearance_m(c.x(), c.y()) >= mc.loiter_radius_m + mc.point_clearance_m);
  CHECK(c.x() > near_shore.x());
  mc.loiter_centre_m = Vec3f(200.0f, 750.0f, 50.0f);  // open water 200 m south of the ring: stays put
  CHECK(w.mission.configure(mc) == Status::Ok);
  CHECK(g_guidance.loiter_centre_m() == mc.loiter_centre_m);
}

// Cancelled 20 m off the lagoon's shore with a loiter circle too large for the lagoon: the vehicle
// holds, on the small hold circle, and that one is moved off the shore too (the maze's FA run 2 ran
// aground on a 25 m hold circle centred 20 m from a skerry).
TEST(MissionWindow, AFollowerWithNoRoomToLoiterHoldsClearOfTheCoast) {
  init_lagoon();
  Window w(MissionConfig{}.replan_iterations, g_lagoon);
  MissionConfig mc;
  mc.volume_max_m = Vec3f(1500.0f, 1500.0f, 200.0f);
  mc.loiter_centre_m = Vec3f(200.0f, 750.0f, 50.0f);
  mc.loiter_radius_m = 300.0f;  // no 300 m circle fits in the 400 m lagoon
  CHECK(w.mission.configure(mc) == Status::Ok);
  const Vec3f near_shore(570.0f, 750.0f, 50.0f);  // the lagoon's south shore is at north 550 m
  w.mission.on_request(request(1, Vec3f(1300.0f, 750.0f, 50.0f), 1000.0f), 0.0f);
  w.mission.tick(at(near_shore), 0.0f);
  while (g_planner.planning()) (void)g_planner.slice();
  w.mission.tick(at(near_shore), 1.0f);
  CHECK(w.mission.state() == MissionState::Loiter);
  CHECK(g_guidance.mode() == GuidanceMode::Hold);
  const Vec3f c = g_guidance.loiter_centre_m();
  CHECK(g_lagoon.clearance_m(c.x(), c.y()) >= g_guidance.hold_radius_m() + mc.point_clearance_m);
  CHECK(c.x() > near_shore.x());
}

// ---------------------------------------------------------------------------------------------
TEST_GROUP(MissionRequests){};

TEST(MissionRequests, ARefusedRequestIsAnsweredWithACancelNamingTheReason) {
  Window w;
  // A point outside the operating volume (north 1500 m at most).
  w.mission.on_request(request(1, Vec3f(2000.0f, 500.0f, 50.0f), kTr), 0.0f);
  w.mission.tick(at(kStart), 0.0f);
  CHECK(w.mission.state() == MissionState::Loiter);
  CHECK_TRUE(has(w.drain(), MissionEventType::RequestRejected));
  LONGS_EQUAL(1, w.sent.size());
  CHECK(w.sent[0].type == comms::MessageType::Cancel);
  CHECK(w.sent[0].cancel.reason == comms::CancelReason::PointOutsideVolume);
  LONGS_EQUAL(1, w.sent[0].cancel.request_id);
  // A rendezvous time already past.
  w.sent.clear();
  w.mission.on_request(request(2, kPoint, 50.0f), 100.0f);
  w.mission.tick(at(kStart), 100.0f);
  CHECK(w.mission.state() == MissionState::Loiter);
  w.drain();
  LONGS_EQUAL(1, w.sent.size());
  CHECK(w.sent[0].cancel.reason == comms::CancelReason::RendezvousTimePast);
  LONGS_EQUAL(2, w.sent[0].cancel.request_id);
}

TEST(MissionRequests, ARequestNoFeasiblePathServesIsCancelledNotFlownLate) {
  Window w;
  // 900 m at 2.5 m/s is 360 s; the window closes at 120 s.
  w.mission.on_request(request(1, Vec3f(1400.0f, 500.0f, 50.0f), 100.0f, 20.0f), 0.0f);
  w.mission.tick(at(kStart), 0.0f);
  CHECK(w.mission.state() == MissionState::Planning);
  while (g_planner.planning()) (void)g_planner.slice();
  w.mission.tick(at(kStart), 1.0f);
  const std::vector<MissionEventType> ev = w.drain();
  CHECK_TRUE(has(ev, MissionEventType::PlanFailed));
  CHECK_FALSE(has(ev, MissionEventType::PlanAccepted));
  CHECK(w.mission.state() == MissionState::Loiter);
  LONGS_EQUAL(1, w.sent.size());  // no proceed: only the cancel
  CHECK(w.sent[0].type == comms::MessageType::Cancel);
  CHECK(w.sent[0].cancel.reason == comms::CancelReason::NoFeasiblePath);
}

TEST(MissionRequests, TheLeadersRepeatOfTheRequestBeingServedChangesNothing) {
  Window w;
  w.start_transit();
  w.mission.on_request(request(1, kPoint, kTr), 10.0f);  // the same request, sent again
  w.mission.tick(at(kStart), 10.0f);
  const std::vector<MissionEventType> ev = w.drain();
  CHECK_FALSE(has(ev, MissionEventType::ReplanStarted));
  CHECK_FALSE(has(ev, MissionEventType::RequestReceived));
  CHECK(w.mission.state() == MissionState::Transit);
  CHECK(w.mission.transit_mode() == TransitMode::Follow);
  LONGS_EQUAL(0, w.sent.size());
}

// ---------------------------------------------------------------------------------------------
namespace {

// The sonar sees a static obstacle of radius `radius_m` at `o` from 100 m south of it, in
// `scans` pings one second apart ending at `t_end_s`: a confirmed track (confirm_hits = 4).
void track_obstacle(const Vec3f& o, float radius_m, float t_end_s, int scans = 4) {
  world::OperatingVolume v;
  v.north_max_m = v.east_max_m = 1500.0f;
  v.depth_max_m = 200.0f;
  CHECK(g_tracker.init(world::ObstacleTrackerConfig{}, v) == Status::Ok);
  const Vec3d target(o.x(), o.y(), o.z());
  for (int k = 0; k < scans; ++k) {
    const double t = static_cast<double>(t_end_s) - (scans - 1 - k);
    const hal::NavEstimate nav = test::nav_at(o.x() - 100.0, o.y(), o.z(), 0.0f, 0.0f, test::us(t));
    hal::SonarScan scan;
    scan.time_us = nav.time_us;
    scan.contacts[scan.count++] = test::contact_for(target, nav, radius_m);
    CHECK(g_tracker.update(scan, nav) == Status::Ok);
  }
  LONGS_EQUAL(1, g_tracker.confirmed_count());
}

}  // namespace

TEST_GROUP(MissionSafety){};

// A late but collision-free path beats a punctual collision (Planner::accept_candidate_for_safety):
// an obstacle appears on the middle of the flown path when every path is already late (the vehicle
// is still at the start, 500 m = 200 s away, 160 s before Tr with eps 30 s).
TEST(MissionSafety, AnObstacleOnTheFlownPathIsAvoidedByALateCollisionFreePath) {
  Window w(200);  // a wider warm search than the default 30 iterations finds the clear path
  w.start_transit(request(1, kPoint, 210.0f, 30.0f));
  plan::TrajectoryHistory h;
  CHECK_TRUE(g_planner.sample_current(plan::WorldView{}, h).ok());
  track_obstacle(h.position_m[h.samples / 2], 10.0f, 49.0f);
  w.mission.tick(at(kStart), 50.0f);
  CHECK_TRUE(has(w.drain(), MissionEventType::ReplanStarted));
  LONGS_EQUAL(1, w.replan_reasons.size());
  CHECK_TEXT(w.replan_reasons[0] == plan::ReplanReason::PredictedViolation, plan::to_string(w.replan_reasons[0]));
  CHECK(w.mission.transit_mode() == TransitMode::Replan);
  while (g_planner.planning()) (void)g_planner.slice();
  w.mission.tick(at(kStart), 51.0f);
  const std::vector<MissionEventType> ev = w.drain();
  CHECK_TRUE(has(ev, MissionEventType::ReplanRejected));     // late: not feasible ...
  CHECK_TRUE(has(ev, MissionEventType::AvoidanceAccepted));  // ... but flown, as it is clear
  CHECK_FALSE(has(ev, MissionEventType::EvadeHold));
  CHECK(w.mission.transit_mode() == TransitMode::Follow);
  DOUBLES_EQUAL(0.0, g_planner.current().breakdown.collision, 0.0);
  CHECK(g_planner.current().breakdown.time_window > 0.0f);
}

// No path avoids an obstacle sitting on the rendezvous point: the re-plan is refused, its best
// candidate collides too, and the vehicle, 45 m short of the point, stops following the path
// and holds clear of the obstacle instead of flying into it.
TEST(MissionSafety, WhenNoPathAvoidsTheObstacleAheadTheVehicleHoldsClearOfIt) {
  Window w;
  w.start_transit(request(1, kPoint, 205.0f, 20.0f));  // 500 m in 185..225 s: nearly straight
  track_obstacle(kPoint, 15.0f, 9.0f);
  const Vec3f near(kPoint.x() - 45.0f, kPoint.y(), kPoint.z());
  (void)g_guidance.update(at(near), nullptr);  // guidance's place on the path (along_m)
  w.mission.tick(at(near), 10.0f);
  CHECK_TRUE(has(w.drain(), MissionEventType::ReplanStarted));
  CHECK(w.mission.state() == MissionState::Transit);
  while (g_planner.planning()) (void)g_planner.slice();
  w.mission.tick(at(near), 11.0f);
  const std::vector<MissionEventType> ev = w.drain();
  CHECK_TRUE(has(ev, MissionEventType::ReplanRejected));
  CHECK_FALSE(has(ev, MissionEventType::AvoidanceAccepted));
  CHECK_TRUE(has(ev, MissionEventType::EvadeHold));
  // Holding clear; re-planning goes on from the hold (EvadeReplan: a cold re-plan has started).
  CHECK(w.mission.transit_mode() == TransitMode::Evade || w.mission.transit_mode() == TransitMode::EvadeReplan);
  CHECK(g_guidance.mode() == GuidanceMode::Hold);
}

namespace {

world::CurrentField g_new_current[3];  // one per case: a field once ready stays ready

}  // namespace

// Re-planning on any predicted violation (issue 14 item 5; plan/path_check.hpp): a path ahead
// that breaks a state bound, crosses water it cannot make good, or arrives after Tr + eps is
// re-planned like a predicted collision, though at most every replan_min_interval_s (it is still
// safe to fly). tests/plan_planner/test_path_check.cpp has one test per kind on hand-made paths;
// these are the mission's side, the kinds a change of the world can cause.
TEST_GROUP(MissionBounds){};

// The vehicle has not moved since the plan: once now + tf passes Tr + eps, the path is late.
TEST(MissionBounds, APathPredictedToArriveLateIsReplanned) {
  Window w;
  w.start_transit();
  const float late_from = kTr + kEps - g_planner.current().breakdown.tf_s;  // planned at t = 0
  CHECK(late_from > 30.0f);
  float t = 5.0f;
  for (; t < late_from - 5.0f; t += 5.0f) w.mission.tick(at(kStart), t);
  w.drain();
  CHECK_TRUE(w.replan_reasons.empty());  // in time until then
  for (; t < late_from + 25.0f && w.replan_reasons.empty(); t += 5.0f) {
    w.mission.tick(at(kStart), t);
    w.drain();
  }
  LONGS_EQUAL(1, w.replan_reasons.size());
  CHECK_TEXT(w.replan_reasons[0] == plan::ReplanReason::BoundViolation, plan::to_string(w.replan_reasons[0]));
  CHECK_TEXT(w.replan_bounds[0] == plan::PathBound::Late, plan::to_string(w.replan_bounds[0]));
}

// A current appears after the plan (still water then). Against the path at 1 m/s it makes the path
// late (1.5 m/s over ground: ~340 s for a window that closes at 225 s); across it at V / sqrt(2)
// the crab angle drives sway over its limit (v = V / 2 = 1.25 m/s where the path runs north);
// across at more than V the path cannot be made good. (A following current breaks surge only
// where the path is straight and sway first where this planner's path bends: surge is
// test_path_check's.)
TEST(MissionBounds, ACurrentThatMakesThePathAheadLateOrBreakASpeedBoundIsReplanned) {
  struct Case {
    float north_mps, east_mps;
    plan::PathBound want;
  };
  const Case cases[] = {{-1.0f, 0.0f, plan::PathBound::Late},
                        {0.0f, 1.77f, plan::PathBound::Sway},
                        {0.0f, 3.0f, plan::PathBound::Unflyable}};
  for (int c = 0; c < 3; ++c) {
    Window w(MissionConfig{}.replan_iterations, g_coast, g_new_current[c]);
    w.start_transit(request(1, kPoint, 205.0f, 20.0f));  // 500 m in 185..225 s: nearly straight
    CHECK(test::uniform_current(g_new_current[c], cases[c].north_mps, cases[c].east_mps) == Status::Ok);
    for (float t = 5.0f; t <= 30.0f && w.replan_reasons.empty(); t += 5.0f) {
      w.mission.tick(at(kStart), t);
      w.drain();
    }
    LONGS_EQUAL(1, w.replan_reasons.size());
    CHECK_TEXT(w.replan_reasons[0] == plan::ReplanReason::BoundViolation, plan::to_string(w.replan_reasons[0]));
    CHECK_TEXT(w.replan_bounds[0] == cases[c].want, plan::to_string(w.replan_bounds[0]));
  }
}
