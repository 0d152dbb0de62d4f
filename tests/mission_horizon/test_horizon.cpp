// The receding horizon's leg bookkeeping (mission/horizon.hpp) on hand-made routes: when it
// engages, where a leg ends (a few km along, the rendezvous point when little is left), the
// leg's window (its route time, cut by the latest time that keeps the margin before Tr + eps,
// "behind" when even the route's pace does not), the margin growing with the time left, a
// re-plan keeping the flown leg's end, when to advance, the search volume, and bad input.
#include <cmath>
#include <cstdint>

#include "firmware/mission/horizon.hpp"
#include "firmware/plan/route.hpp"

#include <CppUTest/TestHarness.h>

using namespace rdv;
using namespace rdv::mission;

namespace {

constexpr float kV = 2.5f;

// A straight route north along east = 0 from north 0 to `length_m`, a vertex every 1 km, timed at
// V in still water.
plan::Route straight(float length_m) {
  plan::Route r;
  r.error = plan::RouteError::None;
  const int n = static_cast<int>(length_m / 1000.0f);
  r.count = 0;
  for (int k = 0; k <= n; ++k) {
    const float s = static_cast<float>(k) * 1000.0f;
    r.vertex_m[r.count] = Vec3f(s, 0.0f, 30.0f);
    r.s_m[r.count] = s;
    r.t_s[r.count] = s / kV;
    ++r.count;
  }
  return r;
}

HorizonConfig config() {
  HorizonConfig c;
  c.speed_mps = kV;
  return c;
}

}  // namespace

TEST_GROUP(Horizon){};

TEST(Horizon, EngagesOnlyOnARouteLongerThanTheThreshold) {
  Horizon h;
  CHECK(h.configure(config()) == Status::Ok);
  CHECK(h.start(straight(5000.0f), Vec3f(5000.0f, 0.0f, 30.0f), 3000.0f, 300.0f) == Status::Ok);
  CHECK_FALSE(h.engaged());  // a paper-sized route: the paper's planner alone
  CHECK(h.start(straight(6000.0f), Vec3f(6000.0f, 0.0f, 30.0f), 3000.0f, 300.0f) == Status::Ok);
  CHECK_FALSE(h.engaged());  // exactly the threshold: not longer
  CHECK(h.start(straight(7000.0f), Vec3f(7000.0f, 0.0f, 30.0f), 3000.0f, 300.0f) == Status::Ok);
  CHECK_TRUE(h.engaged());
  CHECK(h.leg_from(Vec3f(0, 0, 30), 0.0f, true).ok());
  h.stop();
  CHECK_FALSE(h.engaged());
  CHECK(h.leg_from(Vec3f(0, 0, 30), 0.0f, true).status() == Status::NotReady);
}

TEST(Horizon, FirstLegEndsALegLengthAlongWithTheRestOfTheRouteBookedAfterIt) {
  Horizon h;
  CHECK(h.configure(config()) == Status::Ok);
  // 20 km at 2.5 m/s: 8000 s; Tr 30 % above it.
  CHECK(h.start(straight(20000.0f), Vec3f(20000.0f, 0.0f, 30.0f), 10400.0f, 300.0f) == Status::Ok);
  const Result<Leg> r = h.leg_from(Vec3f(0.0f, 0.0f, 30.0f), 0.0f, true);
  CHECK(r.ok());
  const Leg& leg = r.value();
  CHECK_FALSE(leg.final);
  DOUBLES_EQUAL(4000.0, leg.end_along_m, 1e-3);
  DOUBLES_EQUAL(4000.0, leg.goal_m.x(), 1e-3);
  DOUBLES_EQUAL(1600.0, leg.route_time_s, 1e-2);
  DOUBLES_EQUAL(6400.0, leg.after_s, 1e-2);
  // margin = 120 + 2 * 0.1 / 2.5 * 8000 = 760 s; latest = 10400 + 300 - 760 - 6400 = 3540 s.
  DOUBLES_EQUAL(760.0, leg.margin_s, 1e-2);
  DOUBLES_EQUAL(3540.0, leg.latest_s, 1e-2);
  // The route's pace, not the slack: Tr_leg = 1600, eps = 6 % of 1600.
  DOUBLES_EQUAL(1600.0, leg.time_to_go_s, 1e-2);
  DOUBLES_EQUAL(96.0, leg.eps_s, 1e-2);
  CHECK_FALSE(leg.behind);
}

TEST(Horizon, MarginGrowsWithTheTimeLeft) {
  Horizon h;
  CHECK(h.configure(config()) == Status::Ok);
  DOUBLES_EQUAL(120.0, h.margin_for(0.0f), 1e-4);
  DOUBLES_EQUAL(120.0 + 2.0 * 0.1 / 2.5 * 10000.0, h.margin_for(10000.0f), 1e-2);
  CHECK(h.margin_for(20000.0f) > h.margin_for(10000.0f));
  HorizonConfig c = config();
  c.current_sigma_mps = 0.2f;  // a less certain current: a wider margin
  CHECK(h.configure(c) == Status::Ok);
  DOUBLES_EQUAL(120.0 + 2.0 * 0.2 / 2.5 * 10000.0, h.margin_for(10000.0f), 1e-2);
}

TEST(Horizon, TightScheduleCutsTheLegsWindowAndSaysBehind) {
  Horizon h;
  CHECK(h.configure(config()) == Status::Ok);
  // Tr = 8000 + 600: latest = 8600 + 300 - 760 - 6400 = 1740; room = 1740 - 1600 = 140 > 96.
  CHECK(h.start(straight(20000.0f), Vec3f(20000.0f, 0.0f, 30.0f), 8600.0f, 300.0f) == Status::Ok);
  Leg leg = h.leg_from(Vec3f(0.0f, 0.0f, 30.0f), 0.0f, true).value();
  DOUBLES_EQUAL(96.0, leg.eps_s, 1e-2);
  // Tr = 8000 + 540: latest = 1680, room 80: the window's late end is cut to the latest time.
  CHECK(h.start(straight(20000.0f), Vec3f(20000.0f, 0.0f, 30.0f), 8540.0f, 300.0f) == Status::Ok);
  leg = h.leg_from(Vec3f(0.0f, 0.0f, 30.0f), 0.0f, true).value();
  DOUBLES_EQUAL(80.0, leg.eps_s, 1e-2);
  CHECK_FALSE(leg.behind);
  // The same request 100 s later: room -20 s, below eps_min: behind, flown at the route's pace.
  leg = h.leg_from(Vec3f(0.0f, 0.0f, 30.0f), 100.0f, true).value();
  CHECK_TRUE(leg.behind);
  DOUBLES_EQUAL(60.0, leg.eps_s, 1e-4);
  DOUBLES_EQUAL(1600.0, leg.time_to_go_s, 1e-2);
}

TEST(Horizon, LastLegGoesToTheRendezvousPoint) {
  Horizon h;
  CHECK(h.configure(config()) == Status::Ok);
  const Vec3f goal(20000.0f, 0.0f, 40.0f);
  CHECK(h.start(straight(20000.0f), goal, 10400.0f, 300.0f) == Status::Ok);
  // 6 km left = leg + final_extra: the last leg, to the point itself.
  Leg leg = h.leg_from(Vec3f(14000.0f, 0.0f, 30.0f), 5000.0f, true).value();
  CHECK_TRUE(leg.final);
  DOUBLES_EQUAL(20000.0, leg.end_along_m, 1e-3);
  DOUBLES_EQUAL(40.0, leg.goal_m.z(), 1e-4);
  DOUBLES_EQUAL(0.0, leg.after_s, 1e-3);
  DOUBLES_EQUAL(2400.0, leg.route_time_s, 1e-2);
  // 6.1 km left: one more leg.
  leg = h.leg_from(Vec3f(13900.0f, 0.0f, 30.0f), 5000.0f, true).value();
  CHECK_FALSE(leg.final);
  DOUBLES_EQUAL(17900.0, leg.end_along_m, 1e-2);
}

TEST(Horizon, AReplanKeepsTheFlownLegsEndAndAdvancesNearIt) {
  Horizon h;
  CHECK(h.configure(config()) == Status::Ok);
  CHECK(h.start(straight(20000.0f), Vec3f(20000.0f, 0.0f, 30.0f), 10400.0f, 300.0f) == Status::Ok);
  CHECK_FALSE(h.should_advance(Vec3f(3000.0f, 0.0f, 30.0f)));  // no leg flown yet
  h.commit(h.leg_from(Vec3f(0.0f, 0.0f, 30.0f), 0.0f, true).value());
  CHECK_FALSE(h.should_advance(Vec3f(1900.0f, 0.0f, 30.0f)));  // 2.1 km of the leg left
  CHECK_TRUE(h.should_advance(Vec3f(2100.0f, 0.0f, 30.0f)));   // 1.9 km left
  // A re-plan of the same leg (current update, cross-track) keeps its end; the window is the
  // route's time from the vehicle's place: 2100 m along, 40 m off the route.
  Leg same = h.leg_from(Vec3f(2100.0f, 40.0f, 30.0f), 900.0f, false).value();
  DOUBLES_EQUAL(4000.0, same.end_along_m, 1e-3);
  DOUBLES_EQUAL(2100.0, same.start_along_m, 1e-2);
  DOUBLES_EQUAL((1900.0 + 40.0) / 2.5, same.route_time_s, 1e-2);
  Leg next = h.leg_from(Vec3f(2100.0f, 0.0f, 30.0f), 900.0f, true).value();
  DOUBLES_EQUAL(6100.0, next.end_along_m, 1e-2);
  h.commit(next);
  CHECK_FALSE(h.should_advance(Vec3f(4000.0f, 0.0f, 30.0f)));
  h.commit(h.leg_from(Vec3f(15000.0f, 0.0f, 30.0f), 6000.0f, true).value());
  CHECK_TRUE(h.leg().final);
  CHECK_FALSE(h.should_advance(Vec3f(19900.0f, 0.0f, 30.0f)));  // the last leg never advances
}

// A non-urgent re-plan of the flown leg may not give its schedule away (keep_schedule_s): its
// window's late end is the flown plan's arrival at the leg's end plus 10 s, or the route's pace
// from the vehicle plus 10 s when the vehicle has fallen behind its plan; without keep_schedule
// (a predicted collision, a broken bound) the window is the route's time +- eps as before.
TEST(Horizon, AReplanThatKeepsTheScheduleMayNotArriveLaterThanTheFlownPlan) {
  Horizon h;
  CHECK(h.configure(config()) == Status::Ok);
  CHECK(h.start(straight(20000.0f), Vec3f(20000.0f, 0.0f, 30.0f), 10400.0f, 300.0f) == Status::Ok);
  const Leg first = h.leg_from(Vec3f(0.0f, 0.0f, 30.0f), 0.0f, true).value();
  h.commit(first, 1630.0f);  // the accepted plan reaches the leg's end (4 km) at t = 1630 s
  DOUBLES_EQUAL(1630.0, h.leg().committed_end_s, 1e-3);
  // 900 s later, 2100 m along: the route's pace is 1900 / 2.5 = 760 s, the plan's 730 s.
  const Vec3f pos(2100.0f, 0.0f, 30.0f);
  const Leg free = h.leg_from(pos, 900.0f, false, false).value();
  DOUBLES_EQUAL(760.0, free.time_to_go_s, 1e-2);
  DOUBLES_EQUAL(60.0, free.eps_s, 1e-2);  // 6 % of 760 s is below eps_min_s
  CHECK_FALSE(free.kept_schedule);
  const Leg kept = h.leg_from(pos, 900.0f, false, true).value();
  CHECK_TRUE(kept.kept_schedule);
  // Late end: max(730, 760) + 10 = 770 s; early end 760 - 60 = 700 s.
  DOUBLES_EQUAL(770.0, kept.time_to_go_s + kept.eps_s, 1e-2);
  DOUBLES_EQUAL(700.0, kept.time_to_go_s - kept.eps_s, 1e-2);
  // On schedule (the plan's arrival later than the route's pace): the plan's arrival + 10 s.
  h.commit(first, 1700.0f);
  const Leg on = h.leg_from(pos, 900.0f, false, true).value();
  DOUBLES_EQUAL(810.0, on.time_to_go_s + on.eps_s, 1e-2);  // 800 + 10, below 760 + 60
  // A new leg (advance) has no flown plan to keep: the route's window.
  const Leg next = h.leg_from(pos, 900.0f, true, true).value();
  CHECK_FALSE(next.kept_schedule);
  // Off (keep_schedule_s < 0): as without keep_schedule.
  HorizonConfig off = config();
  off.keep_schedule_s = -1.0f;
  CHECK(h.configure(off) == Status::Ok);
  CHECK(h.start(straight(20000.0f), Vec3f(20000.0f, 0.0f, 30.0f), 10400.0f, 300.0f) == Status::Ok);
  h.commit(h.leg_from(Vec3f(0.0f, 0.0f, 30.0f), 0.0f, true).value(), 1630.0f);
  CHECK_FALSE(h.leg_from(pos, 900.0f, false, true).value().kept_schedule);
}

TEST(Horizon, ProjectionDoesNotJumpBackOnARouteThatPassesNearItself) {
  // A hairpin: north 0 -> 4000 at east 0, then east 200, then back south to 0 at east 200.
  plan::Route r;
  r.error = plan::RouteError::None;
  const Vec3f v[] = {Vec3f(0, 0, 30), Vec3f(4000, 0, 30), Vec3f(4000, 200, 30), Vec3f(0, 200, 30)};
  float s = 0.0f;
  for (int k = 0; k < 4; ++k) {
    if (k > 0) s += (v[k] - v[k - 1]).norm();
    r.vertex_m[k] = v[k];
    r.s_m[k] = s;
    r.t_s[k] = s / kV;
  }
  r.count = 4;
  Horizon h;
  CHECK(h.configure(config()) == Status::Ok);
  CHECK(h.start(r, v[3], 10000.0f, 300.0f) == Status::Ok);
  // At (1000, 120): nearer the way back (80 m) than the way out (120 m).
  DOUBLES_EQUAL(4200.0 + 3000.0, h.project(Vec3f(1000, 120, 30), 0.0f), 1e-2);
  DOUBLES_EQUAL(1000.0, h.project(Vec3f(1000, 90, 30), 0.0f), 1e-2);
  // From 6 km on, the way out (before 5 km) is not searched.
  DOUBLES_EQUAL(4200.0 + 3000.0, h.project(Vec3f(1000, 90, 30), 6000.0f), 1e-2);
}

TEST(Horizon, LegProblemSearchesTheLegsStretchOfRoute) {
  Horizon h;
  CHECK(h.configure(config()) == Status::Ok);
  CHECK(h.start(straight(20000.0f), Vec3f(20000.0f, 0.0f, 30.0f), 10400.0f, 300.0f) == Status::Ok);
  const Vec3f pos(2000.0f, 50.0f, 30.0f);
  const Leg leg = h.leg_from(pos, 800.0f, true).value();
  const plan::PlanProblem p =
      h.problem(leg, pos, 800.0f, Vec3f(0.0f, -500.0f, 0.0f), Vec3f(35000.0f, 35000.0f, 200.0f));
  DOUBLES_EQUAL(800.0, p.t0_s, 1e-4);
  DOUBLES_EQUAL(leg.time_to_go_s, p.time_to_go_s, 1e-4);
  DOUBLES_EQUAL(leg.eps_s, p.eps_s, 1e-4);
  DOUBLES_EQUAL(6000.0, p.goal_m.x(), 1e-2);
  DOUBLES_EQUAL(1000.0, p.volume_min_m.x(), 1e-2);  // 2000 - 1000 pad
  DOUBLES_EQUAL(-500.0, p.volume_min_m.y(), 1e-2);  // clipped to the operating volume
  DOUBLES_EQUAL(7000.0, p.volume_max_m.x(), 1e-2);  // 6000 + 1000
  DOUBLES_EQUAL(1050.0, p.volume_max_m.y(), 1e-2);  // 50 + 1000
  DOUBLES_EQUAL(200.0, p.volume_max_m.z(), 1e-4);   // depth: the operating volume's
}

TEST(Horizon, BadInputIsRefused) {
  Horizon h;
  CHECK(h.start(straight(20000.0f), Vec3f(20000.0f, 0.0f, 30.0f), 10400.0f, 300.0f) == Status::NotReady);
  HorizonConfig c = config();
  c.leg_length_m = NAN;
  CHECK(h.configure(c) == Status::NotFinite);
  c = config();
  c.advance_remaining_m = c.leg_length_m;  // would advance at once, forever
  CHECK(h.configure(c) == Status::InvalidArgument);
  c = config();
  c.engage_length_m = 1000.0f;  // below a leg
  CHECK(h.configure(c) == Status::InvalidArgument);
  c = config();
  c.speed_mps = 0.0f;
  CHECK(h.configure(c) == Status::InvalidArgument);
  CHECK(h.configure(config()) == Status::Ok);
  CHECK(h.start(plan::Route{}, Vec3f(0, 0, 30), 100.0f, 10.0f) == Status::Empty);
  CHECK(h.start(straight(20000.0f), Vec3f(0, 0, 30), NAN, 10.0f) == Status::NotFinite);
  CHECK(h.start(straight(20000.0f), Vec3f(20000.0f, 0.0f, 30.0f), 10400.0f, 300.0f) == Status::Ok);
  CHECK(h.leg_from(Vec3f(NAN, 0, 30), 0.0f, true).status() == Status::NotFinite);
}
