// mission/horizon.hpp — the receding horizon for long missions (issue 15, docs/planner.md
// "Receding horizon"): when the route front-end's route to the rendezvous point is longer than
// one B-spline follows well, the mission plans the next leg of it in detail (a few kilometres
// along the route, with the same cost and optimizers) and keeps the time-window bookkeeping for
// the rest of the route: a leg's window is its own route time, bounded by the latest time its end
// may be reached so that the remaining route still arrives by Tr + eps less a margin that grows
// with the time left and the current's uncertainty. A leg is flown at the route's pace, not
// stretched; the slack is absorbed at the rendezvous point (the mission's Waiting hold).
// Owns: a copy of the route (start to rendezvous point, with its times), the leg being flown and
// the leg arithmetic. Never: allocates, plans (the Planner does), reads the clock (time is an
// argument) or the world.
#pragma once
#include <cmath>
#include <cstdint>

#include "firmware/core/math.hpp"
#include "firmware/core/status.hpp"
#include "firmware/plan/cost.hpp"
#include "firmware/plan/route.hpp"

namespace rdv::mission {

struct HorizonConfig {
  // A route longer than this is flown in legs. The paper's B-spline (7 control points, 64
  // samples) follows routes of its 3.5 km scenarios (at most 5 km); 6 km keeps the horizon off
  // on every one of them (docs/planner.md "Receding horizon": the paper's scenarios unchanged).
  float engage_length_m = 6000.0f;
  float leg_length_m = 4000.0f;         // a leg's length along the route (the paper's scale)
  float advance_remaining_m = 2000.0f;  // plan the next leg when this little of the leg is left
  // The last leg goes to the rendezvous point when at most leg_length_m + this is left (no short
  // last leg).
  float final_extra_m = 2000.0f;
  float box_pad_m = 1000.0f;  // a leg's search volume: its stretch of route's box plus this
  // The leg's wanted time is its route time x (1 + this) (0: the route's pace).
  float time_allowance = 0.0f;
  // The leg's eps: this fraction of its route time, at least eps_min_s. Narrow, because any
  // feasible re-plan is accepted (Fig. 3): with 15 % the flown paths of the long-mission set were
  // up to 38 % longer than the water path and 3 of 24 missions arrived late (docs/planner.md).
  float eps_fraction = 0.06f;
  float eps_min_s = 60.0f;
  // The margin kept before Tr + eps: margin_s + margin_gain * current_sigma_mps / V * (route time
  // left). A head current error dc costs about t * dc / V over t seconds at V; 0.1 m/s is the
  // issue's measured along-track error on the 35 km chart.
  float margin_s = 120.0f;
  float current_sigma_mps = 0.1f;
  float margin_gain = 2.0f;
  float speed_mps = 2.5f;  // V (the planner's limits.speed_mps)
  // Keeping the schedule: a re-plan of the flown leg that asks for it (leg_from's keep_schedule:
  // the mission's non-urgent triggers, a current update, a cross-track deviation, an obstacle
  // change that leaves the path clear) may reach the leg's end at most this much later than the
  // flown plan does, or than the route's pace from where the vehicle is when that is later.
  // Without it the window is re-centred on the route's time from the vehicle at every re-plan
  // and any feasible re-plan is accepted (Fig. 3), so re-plan after re-plan can give away up to
  // eps of the schedule each: on the tight-window set (Tr 5 % above the route) the arrival
  // estimates of three horizon missions drifted 150-270 s late over 50 re-plans (docs/planner.md
  // "Keeping time over hours"). Negative: off.
  float keep_schedule_s = 10.0f;
};

// One leg: what the planner is asked for, and the bookkeeping behind it.
struct Leg {
  Vec3f goal_m = Vec3f::Zero();   // the leg's end: a point of the route, or the rendezvous point
  float start_along_m = 0.0f;     // route distance where the leg starts (the vehicle's projection)
  float end_along_m = 0.0f;       // route distance of its end
  float route_time_s = 0.0f;      // the route's time from the vehicle to the leg's end
  float after_s = 0.0f;           // the route's time from the leg's end to the rendezvous point
  float margin_s = 0.0f;          // the margin kept before Tr + eps
  float latest_s = 0.0f;          // the latest leg time (from now) that keeps the margin
  float time_to_go_s = 0.0f;      // the leg problem's Tr
  float eps_s = 0.0f;             // and its eps
  float committed_end_s = -1.0f;  // mission time the accepted plan reaches the leg's end (< 0: none)
  bool final = false;             // ends at the rendezvous point
  bool behind = false;            // even the route's pace does not keep the margin
  bool kept_schedule = false;     // the window's late end was cut to the flown plan's (keep_schedule_s)
};

class Horizon {
 public:
  Status configure(const HorizonConfig& config);
  const HorizonConfig& config() const { return config_; }

  // Takes the route from the start to the rendezvous point `goal_m` (Planner::route()), the
  // rendezvous time (mission time) and eps. Engaged when the route is longer than
  // engage_length_m; otherwise the mission plans as the paper's (and stays so). Errors: not
  // configured (NotReady), an empty route (Empty), non-finite times (NotFinite).
  Status start(const plan::Route& route, const Vec3f& goal_m, float tr_s, float eps_s);
  void stop() { engaged_ = has_leg_ = false; }
  bool engaged() const { return engaged_; }
  const plan::Route& route() const { return route_; }

  // Route distance of the nearest point of the route to `pos` (horizontal), searched from
  // `from_along_m` - 1 km on (the vehicle does not go back; a winding route may pass near itself).
  float project(const Vec3f& pos, float from_along_m) const;
  // The route's time from distance `along_m` to the rendezvous point.
  float time_after(float along_m) const;
  float margin_for(float time_left_s) const;

  // The leg from `pos` at mission time `now_s`: a new one (`advance`, or no leg yet) ends
  // leg_length_m further along the route (the rendezvous point when little is left); otherwise
  // the leg being flown keeps its end (a re-plan of the same leg warm-starts from its path).
  // The problem's search volume is the leg's stretch of route, padded, inside [vol_min, vol_max].
  // `keep_schedule` (a re-plan of the flown leg that is not urgent): the window's late end is at
  // most keep_schedule_s after the later of the flown plan's arrival at the leg's end and the
  // route's pace from `pos` (HorizonConfig::keep_schedule_s).
  Result<Leg> leg_from(const Vec3f& pos, float now_s, bool advance, bool keep_schedule = false) const;
  plan::PlanProblem problem(const Leg& leg, const Vec3f& pos, float now_s, const Vec3f& vol_min,
                            const Vec3f& vol_max) const;
  // The leg whose plan was accepted: the one flown from now on, reaching the leg's end at
  // mission time `arrival_s` (the plan's t0 + tf; < 0: not known).
  void commit(const Leg& leg, float arrival_s = -1.0f) {
    leg_ = leg;
    leg_.committed_end_s = std::isfinite(arrival_s) ? arrival_s : -1.0f;
    has_leg_ = true;
  }
  bool has_leg() const { return has_leg_; }
  const Leg& leg() const { return leg_; }
  // The flown leg is not the last and the vehicle (at `pos`) is within advance_remaining_m of its
  // end along the route.
  bool should_advance(const Vec3f& pos) const;

 private:
  HorizonConfig config_{};
  plan::Route route_{};
  Vec3f goal_m_ = Vec3f::Zero();
  float tr_s_ = 0.0f, eps_s_ = 0.0f;
  Leg leg_{};
  bool has_leg_ = false;
  bool engaged_ = false;
  bool configured_ = false;
};

}  // namespace rdv::mission
