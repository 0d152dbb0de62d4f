// plan/planner.hpp — the online planner of the paper's Sec. 3.2 / Fig. 3: plans in bounded
// slices of cost evaluations (anytime), warm-starts re-plans from the path being flown shifted
// to the current state, and accepts a new path only if it is feasible; otherwise the previous
// path stays. Also the re-planning triggers of docs/model.md.
// With a coast map, a cold episode first searches a route (plan/route.hpp, docs/planner.md
// "Using the route"), in slices of `route_work_per_slice` node operations: it seeds part of the
// initial population (going round the coast and the tracked obstacles), chooses the number of
// control points, and gives an honest "impossible" (the point cannot be reached by water, or not
// by Tr + eps; from the coast alone) without spending the budget. A cold seeded episode then fits
// the seed (route_fit: its number of points and a bend towards Tr, one evaluation per slice).
// Owns: the B-spline bases (the episode's and the flown path's), the cost, the optimizer, the
// route search and the accepted path. Never: allocates, reads the clock or sensors, or runs more
// than `evaluations_per_slice` evaluations (or `route_work_per_slice` route operations) per slice.
#pragma once
#include <cstdint>

#include "firmware/core/capacity.hpp"
#include "firmware/core/math.hpp"
#include "firmware/core/rng.hpp"
#include "firmware/core/status.hpp"
#include "firmware/plan/bspline.hpp"
#include "firmware/plan/cost.hpp"
#include "firmware/plan/optimizer.hpp"
#include "firmware/plan/route.hpp"

namespace rdv::plan {

struct PlannerConfig {
  OptimizerSettings optimizer{};    // algorithm, population, iterations, seed, parameters
  std::uint8_t control_points = 7;  // n (paper Sec. 6)
  std::uint8_t degree = 3;
  std::uint16_t samples = 64;  // S
  VehicleLimits limits{};
  CostWeights weights{};
  std::uint32_t evaluations_per_slice = 250;  // the fixed budget of one scheduler slice
  float warm_fraction = 0.3f;                 // share of the population seeded from the flown path
  float warm_sigma = 0.03f;                   // normalised std-dev of the perturbations around it
  // The route front-end (docs/planner.md "Using the route"). Used by cold episodes when the world
  // has a coast map; false (or no map) is the paper's planner alone. A scenario turns it off with
  // "planner": {"route": false}.
  bool route = true;
  std::uint32_t route_work_per_slice = 4096;  // route node operations per slice (route phase)
  float route_fraction = 0.5f;                // share of a cold population seeded from the route
  float route_sigma = 0.02f;                  // normalised std-dev of the seeds' perturbations (largest)
  // The route keeps the cost's coast margin at its ends and this much more between them: room for
  // the B-spline, which cuts the corners of the route it is seeded from (plan/route.hpp).
  float route_extra_margin_m = 30.0f;
  // The route keeps clear of the tracked obstacles (RouteSearch::avoid): each forecast's capsule
  // over [t0, t0 + Tr + eps] with its 2-sigma boundary (at the latest time the vehicle can be near
  // it) plus the cost's obstacle margin plus this. Obstacles only shape the seeds: a search they
  // make fail or late is redone with the cost's margin alone, then with the nodes closed within
  // the capsules only, then with those capsules soft (crossing a closed node costs
  // route_crossing_weight times its time more: the route keeps every obstacle it can and crosses
  // as little as it must), then without them, and only that one can give a verdict.
  bool route_obstacles = true;
  float route_obstacle_extra_m = 30.0f;
  float route_crossing_weight = 10.0f;  // RouteObstacles::crossing_weight of the soft pass; 0: no soft pass
  // true: the soft pass takes each obstacle when the vehicle passes (RouteObstacles::timed, pace
  // Tr, slack eps) instead of over the whole window. Off: in bench_plan the same feasibility
  // without the witness filter and FA one plan more with it, but the paper campaign lost a
  // mission (docs/planner.md "Obstacles in the route").
  bool route_timed_soft = false;
  // Control points from the route: control_points plus one per turn of the traced route, at most
  // this (<= cap::kMaxControlPoints). At or below control_points (the default, 7: measured, more
  // points help DE and BBO and hurt FA; docs/planner.md "Using the route") the number stays fixed.
  std::uint8_t max_control_points = 7;
  // The seed fitted by its own evaluation (docs/planner.md "Seeding"): a cold seeded episode
  // evaluates member 0 (the route at equal time steps) at n, n + 1, ... up to fit_max_points and
  // keeps the smallest n whose seed breaks no bound and no clearance (the least violating if none
  // does: n stays 7 where the 7-point seed is clear), then bends it sideways into open water, in
  // at most fit_stretch_steps evaluations, towards Tr. At most one n or one bend per slice; the
  // evaluations count in the plan's (Plan::evaluations). false: the seed as before the fit.
  bool route_fit = true;
  std::uint8_t fit_max_points = cap::kMaxControlPoints;
  std::uint8_t fit_stretch_steps = 40;
};

enum class PlanOutcome : std::uint8_t {
  None,
  Planning,
  Feasible,
  NoFeasiblePath,     // the budget ran out without a feasible path
  UnreachableInTime,  // the route's earliest arrival is after Tr + eps (beyond kRouteTimeTolerance)
  PointUnreachable,   // the start's water does not reach the rendezvous point's
};
const char* to_string(PlanOutcome o);

// A path: its control points (metres), when it starts, and what the cost said of it.
struct Plan {
  bool valid = false;
  std::uint8_t control_count = 0;
  Vec3f control_m[cap::kMaxControlPoints];
  float t0_s = 0.0f;      // mission time at the first control point
  PlanProblem problem{};  // what it was planned for
  CostBreakdown breakdown{};
  std::uint32_t evaluations = 0;  // spent on the episode that produced it (optimizer and seed fit)
  std::uint32_t first_feasible_evaluation = 0xffffffffu;
  std::uint32_t episode = 0;
  bool warm_started = false;
};

class Planner {
 public:
  Status configure(const PlannerConfig& config);
  const PlannerConfig& config() const { return config_; }

  // Starts a planning episode for `problem` in `world`. With `warm` and a valid current path,
  // the initial population holds the current path shifted to problem.start_m plus
  // perturbations of it (Fig. 3); otherwise it is uniform in the bounds (Eq. 25), except for
  // route_fraction of it seeded from the route when the route phase ran (docs/planner.md).
  // `world`'s objects must outlive the episode (the route phase reads them in later slices).
  // `iterations` (0 = the configured number) sets this episode's budget: population x iterations.
  Status begin(const PlanProblem& problem, const WorldView& world, bool warm, std::uint16_t iterations = 0);
  // One scheduler slice: in the route phase at most route_work_per_slice node or trace
  // operations (the route search's begin() runs in its own slice; the verdict's slice starts the
  // trace, RouteTracer, with the rest of its budget, and later slices go on with it), then at most
  // evaluations_per_slice cost evaluations. At the end of the budget the best solution is
  // accepted if feasible; outcome() then says which. Returns the evaluations (or route
  // operations) done.
  std::uint32_t slice();
  bool planning() const { return outcome_ == PlanOutcome::Planning; }
  PlanOutcome outcome() const { return outcome_; }

  const Plan& current() const { return current_; }           // the accepted path (being flown)
  const Plan& last_candidate() const { return candidate_; }  // the episode's best, accepted or not
  const Optimizer& optimizer() const { return optimizer_; }
  const BSplineBasis& basis() const { return flown_basis_; }  // the accepted path's basis
  const BSplineBasis& episode_basis() const { return basis_; }
  // The route front-end: the last search, and what the last route phase found (count == 0: none).
  const RouteSearch& route_search() const { return route_; }
  const Route& route() const { return route_path_; }
  // The route search's earliest arrival (s from the episode's start; RouteSearch::arrival), the
  // time behind a verdict; 0 when the route phase did not run or found no time.
  float route_time_s() const { return route_time_s_; }
  bool route_confirmed() const { return route_confirmed_; }   // the verdict came from the 2nd search
  std::uint16_t route_seeds() const { return route_seeds_; }  // members seeded from the route
  // The seed fit's cost evaluations this episode (in Plan::evaluations; 0: no fit).
  std::uint32_t fit_evaluations() const { return fit_.evaluations; }
  RendezvousCost& cost() { return cost_; }
  std::uint32_t episodes() const { return episode_; }
  std::uint32_t rejected_plans() const { return rejected_; }

  // Re-evaluates the path being flown in the latest `world`, from mission time `now_s` on (the
  // part already flown is not checked): a predicted collision is a trigger (the state bounds and
  // the window on the path ahead are read by plan/path_check.hpp from sample_current).
  Result<CostBreakdown> check_current(float now_s, const WorldView& world);
  // Samples the accepted path (positions, times and states in `world`) for guidance and plots.
  Result<CostBreakdown> sample_current(const WorldView& world, TrajectoryHistory& out);
  // Adopts the last episode's best path although it is not feasible, when what it breaks is only
  // the time window (Eq. 12): no collision, no state bound, nothing unflyable. The mission's
  // choice when the path being flown is predicted to collide: safety before punctuality.
  // Infeasible when the candidate breaks anything else, NotReady while planning.
  Status accept_candidate_for_safety();
  // Drops the accepted path (e.g. after a cancel).
  void clear_current() { current_.valid = false; }

 private:
  enum class Phase : std::uint8_t {
    Idle,
    RouteBegin,
    RouteStep,
    RouteVerdict,
    RouteTrace,
    RouteFit,
    RouteStretch,
    Optimize
  };
  // The seed fit's running state (one episode).
  struct Fit {
    std::uint8_t n = 0;       // the candidate n being evaluated
    std::uint8_t best_n = 0;  // the least violating so far
    float best_violation = 0.0f;
    std::uint8_t step = 0;    // bend evaluations so far
    std::uint8_t point = 0;   // the point being bent (0: pick the next)
    std::uint8_t level = 0;   // its share being tried: 1, 1/2, 1/4 of its room
    std::uint32_t tried = 0;  // points done (bit i)
    float best_score = 0.0f;  // of the seed so far (fit_score)
    bool late = false;        // the seed so far arrives after Tr
    bool prepared = false;    // prepare_stretch() has run
    std::uint32_t evaluations = 0;
    Vec3f base_m[cap::kMaxControlPoints];  // member 0 unbent (n = best_n)
    Vec3f side_m[cap::kMaxControlPoints];  // each interior point's room: offset at a full bend
    Vec3f bend_m[cap::kMaxControlPoints];  // the offsets kept
  };
  void route_seed_controls(std::uint8_t n, Vec3f* ctrl) const;
  void fit_spline_to_route(Vec3f* ctrl) const;
  std::uint32_t fit_slice();
  std::uint32_t stretch_slice();
  void prepare_stretch();
  CostBreakdown fit_evaluate(const Vec3f* ctrl);
  bool rebase(std::uint8_t n);
  void shift_current_to(const Vec3f& start, Vec3f* control_out) const;
  std::uint16_t seed_from_route(std::uint16_t population);
  std::uint32_t route_slice();
  std::uint32_t route_verdict();
  std::uint32_t route_trace_slice(std::uint32_t max_ops);
  void route_decide(bool traced);
  void next_obstacle_pass();
  bool restore_route_margin();
  void end_impossible(PlanOutcome why);
  Status start_optimizer(bool warm, bool seed_route);
  void finish();

  PlannerConfig config_{};
  BSplineBasis basis_{};        // this episode's
  BSplineBasis flown_basis_{};  // the accepted path's (current_.control_count points)
  RendezvousCost cost_{};
  Optimizer optimizer_{};
  Plan current_{};
  Plan candidate_{};
  PlanProblem problem_{};
  WorldView world_{};
  std::uint16_t iterations_ = 0;
  Phase phase_ = Phase::Idle;
  RouteSearch route_{};
  Route route_path_{};
  RouteTracer tracer_{};          // the trace of route_path_ (RouteTrace phase)
  RouteArrival route_arrival_{};  // the start's arrival in the search being decided
  float route_time_s_ = 0.0f;
  bool route_confirmed_ = false;
  std::uint16_t route_seeds_ = 0;
  bool route_confirming_ = false;  // the second search, at the end margin, is running
  // The obstacles in this episode's search (route_slice): 0 with route_obstacle_extra_m, 1 with the
  // cost's obstacle margin alone (the first left no timely route), 2 the same with the nodes closed
  // within the capsules' radii only (nor did the second), 3 the same capsules soft (nor did the
  // third), 4 none (nor did the soft one).
  std::uint8_t route_obstacle_pass_ = 0;
  Fit fit_{};
  bool episode_warm_ = false;  // this episode starts from the flown path
  Pcg32 rng_{};
  float warm_[cap::kMaxPopulation * cap::kMaxDims] = {};
  PlanOutcome outcome_ = PlanOutcome::None;
  std::uint32_t episode_ = 0;
  std::uint32_t rejected_ = 0;
  bool warm_started_ = false;
  bool configured_ = false;
};

// Re-planning triggers (docs/model.md "Online replanning").
enum class ReplanReason : std::uint8_t {
  None,
  CurrentUpdate,       // the current estimate moved significantly
  ObstacleChange,      // a track left its predicted 2-sigma boundary, or a new one appeared
  NewRendezvous,       // the leader sent a new rendezvous point or time
  PredictedViolation,  // the path being flown is predicted to collide (urgent)
  CrossTrack,          // the vehicle is too far from the path
  LegAdvance,          // the mission's receding horizon: the next leg (mission/horizon.hpp)
  BoundViolation,      // the path ahead breaks a state bound or arrives late (plan/path_check.hpp)
};
const char* to_string(ReplanReason r);

struct ReplanInputs {
  std::uint32_t current_version = 0;
  std::uint32_t obstacle_version = 0;
  std::uint32_t rendezvous_version = 0;
  float cross_track_m = 0.0f;
  bool path_feasible = true;  // no predicted collision (Planner::check_current)
  bool bounds_ok = true;      // no state bound broken and not late on the path ahead (check_path_ahead)
};

class ReplanMonitor {
 public:
  explicit ReplanMonitor(float cross_track_threshold_m = 40.0f) : cross_track_threshold_m_(cross_track_threshold_m) {}
  // The most urgent reason to re-plan now, given what the last plan was made with.
  ReplanReason check(const ReplanInputs& now) const;
  // Records the inputs a plan was started with.
  void planned_with(const ReplanInputs& inputs) { planned_ = inputs; }
  float cross_track_threshold_m() const { return cross_track_threshold_m_; }

 private:
  float cross_track_threshold_m_;
  ReplanInputs planned_{};
};

}  // namespace rdv::plan
