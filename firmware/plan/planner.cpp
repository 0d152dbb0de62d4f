#include "firmware/plan/planner.hpp"

#include <cmath>

#include "firmware/core/fmath.hpp"

namespace rdv::plan {
namespace {
// route_obstacle_pass_ values past the three hard passes (0, 1, 2).
constexpr std::uint8_t kSoftPass = 3;
constexpr std::uint8_t kCoastOnlyPass = 4;
}  // namespace

const char* to_string(PlanOutcome o) {
  switch (o) {
    case PlanOutcome::None: return "none";
    case PlanOutcome::Planning: return "planning";
    case PlanOutcome::Feasible: return "feasible";
    case PlanOutcome::NoFeasiblePath: return "no_feasible_path";
    case PlanOutcome::UnreachableInTime: return "unreachable_in_time";
    case PlanOutcome::PointUnreachable: return "point_unreachable";
  }
  return "?";
}

const char* to_string(ReplanReason r) {
  switch (r) {
    case ReplanReason::None: return "none";
    case ReplanReason::CurrentUpdate: return "current_update";
    case ReplanReason::ObstacleChange: return "obstacle_change";
    case ReplanReason::NewRendezvous: return "new_rendezvous";
    case ReplanReason::PredictedViolation: return "predicted_violation";
    case ReplanReason::CrossTrack: return "cross_track";
    case ReplanReason::LegAdvance: return "leg_advance";
    case ReplanReason::BoundViolation: return "bound_violation";
  }
  return "?";
}

Status Planner::configure(const PlannerConfig& config) {
  if (config.evaluations_per_slice == 0 || !(config.warm_fraction >= 0.0f && config.warm_fraction <= 1.0f) ||
      !(config.warm_sigma >= 0.0f))
    return Status::InvalidArgument;
  if (config.route_work_per_slice == 0 || !(config.route_fraction >= 0.0f && config.route_fraction <= 1.0f) ||
      !(config.route_sigma >= 0.0f) || !(config.route_extra_margin_m >= 0.0f) ||
      !(config.route_obstacle_extra_m >= 0.0f) || !(config.route_crossing_weight >= 0.0f) ||
      !(config.route_crossing_weight < 1e6f))
    return Status::InvalidArgument;
  const Status s = basis_.init(config.control_points, config.degree, config.samples);
  if (s != Status::Ok) return s;
  if (config.control_points < 3) return Status::InvalidArgument;
  if (config.max_control_points > cap::kMaxControlPoints || config.fit_max_points > cap::kMaxControlPoints)
    return Status::OutOfRange;
  if (config.route) {
    // The route keeps the cost's coast margin at its ends and 10 m more between them (room for
    // the B-spline, which cuts the corners of the route it is seeded from; plan/route.hpp).
    RouteConfig rc;
    rc.speed_mps = config.limits.speed_mps;
    rc.end_margin_m = config.weights.coast_margin_m;
    rc.margin_m = config.weights.coast_margin_m + config.route_extra_margin_m;
    const Status r = route_.configure(rc);
    if (r != Status::Ok) return r;
  }
  config_ = config;
  config_.optimizer.dims = static_cast<std::uint16_t>(3 * (config.control_points - 2));
  if (config_.optimizer.population > cap::kMaxPopulation || config_.optimizer.population < 4) return Status::OutOfRange;
  flown_basis_ = basis_;
  configured_ = true;
  current_ = Plan{};
  candidate_ = Plan{};
  outcome_ = PlanOutcome::None;
  phase_ = Phase::Idle;
  route_path_.count = 0;
  episode_ = 0;  // episode seeds restart: a reconfigured planner repeats itself exactly
  rejected_ = 0;
  return Status::Ok;
}

// The flown path shifted to the new start (Fig. 3: "use the solution at hand as the initial
// guess"): the part of the current path still ahead of the point nearest to `start`, resampled
// by arc length at the interior control points' fractions i/(n-1).
void Planner::shift_current_to(const Vec3f& start, Vec3f* control_out) const {
  const std::uint8_t n = basis_.control_points();
  const std::uint16_t s = basis_.samples();
  Vec3f p[cap::kMaxSamples];
  basis_.evaluate(current_.control_m, p);
  std::uint16_t nearest = 0;
  float best = 1e30f;
  for (std::uint16_t k = 0; k < s; ++k) {
    const float d = (p[k] - start).squaredNorm();
    if (d < best) {
      best = d;
      nearest = k;
    }
  }
  // Polyline start -> p[nearest+1] -> ... -> p[s-1]; cumulative arc length.
  Vec3f poly[cap::kMaxSamples + 1];
  float arc[cap::kMaxSamples + 1];
  std::uint16_t m = 0;
  poly[m] = start;
  arc[m++] = 0.0f;
  for (std::uint16_t k = static_cast<std::uint16_t>(nearest + 1); k < s; ++k) {
    poly[m] = p[k];
    arc[m] = arc[m - 1] + (poly[m] - poly[m - 1]).norm();
    ++m;
  }
  const float total = arc[m - 1];
  control_out[0] = start;
  control_out[n - 1] = p[s - 1];
  std::uint16_t seg = 0;
  for (std::uint8_t i = 1; i + 1 < n; ++i) {
    const float want = total * static_cast<float>(i) / static_cast<float>(n - 1);
    while (seg + 2 < m && arc[seg + 1] < want) ++seg;
    if (m < 2) {
      control_out[i] = start;
      continue;
    }
    const float l = arc[seg + 1] - arc[seg];
    const float f = l > 0.0f ? (want - arc[seg]) / l : 0.0f;
    control_out[i] = poly[seg] + (f < 0.0f ? 0.0f : (f > 1.0f ? 1.0f : f)) * (poly[seg + 1] - poly[seg]);
  }
}

Status Planner::begin(const PlanProblem& problem, const WorldView& world, bool warm, std::uint16_t iterations) {
  if (!configured_) return Status::NotReady;
  episode_warm_ = warm && current_.valid;
  // A warm start keeps the flown path's control points; a cold one starts from the configured
  // number (the route may raise it).
  if (episode_warm_) {
    basis_ = flown_basis_;
  } else if (basis_.control_points() != config_.control_points) {
    const Status b = basis_.init(config_.control_points, config_.degree, config_.samples);
    if (b != Status::Ok) return b;
  }
  const Status s = cost_.configure(basis_, problem, config_.limits, config_.weights, world);
  if (s != Status::Ok) return s;
  problem_ = problem;
  world_ = world;
  iterations_ = iterations;
  ++episode_;
  route_path_.count = 0;
  route_time_s_ = 0.0f;
  (void)restore_route_margin();  // an episode interrupted during its confirming search
  route_confirmed_ = route_confirming_ = false;
  route_obstacle_pass_ = 0;
  route_seeds_ = 0;
  fit_ = Fit{};
  warm_started_ = false;
  // The route phase: every cold episode, and a warm one whose rendezvous point is not the flown
  // path's (a new rendezvous: the flown path says nothing about the way there).
  const bool new_goal = episode_warm_ && current_.problem.goal_m != problem.goal_m;
  if (config_.route && world.coast != nullptr && (!episode_warm_ || new_goal)) {
    optimizer_.reset();
    phase_ = Phase::RouteBegin;
    outcome_ = PlanOutcome::Planning;
    return Status::Ok;
  }
  return start_optimizer(episode_warm_, false);
}

Status Planner::start_optimizer(bool warm, bool seed_route) {
  OptimizerSettings settings = config_.optimizer;
  settings.dims = cost_.dims();
  settings.seed = splitmix64(config_.optimizer.seed ^ splitmix64(episode_));
  if (iterations_ != 0) settings.iterations = iterations_;
  rng_ = derive_rng(config_.optimizer.seed, 0x9000u + episode_);
  std::uint16_t warm_count = 0;
  if (warm) {
    Vec3f shifted[cap::kMaxControlPoints];
    shift_current_to(problem_.start_m, shifted);
    const std::uint16_t dims = settings.dims;
    cost_.normalise(shifted, warm_);
    warm_count = static_cast<std::uint16_t>(config_.warm_fraction * static_cast<float>(settings.population));
    if (warm_count < 1) warm_count = 1;
    for (std::uint16_t j = 1; j < warm_count; ++j) {
      for (std::uint16_t d = 0; d < dims; ++d) {
        float v = warm_[d] + config_.warm_sigma * static_cast<float>(rng_.normal());
        v = v < 0.0f ? 0.0f : (v > 1.0f ? 1.0f : v);
        warm_[j * dims + d] = v;
      }
    }
    warm_started_ = true;
  } else if (seed_route) {
    warm_count = seed_from_route(settings.population);
    route_seeds_ = warm_count;
  }
  const Status s = optimizer_.start(settings, cost_, warm_count > 0 ? warm_ : nullptr, warm_count);
  if (s != Status::Ok) return s;
  phase_ = Phase::Optimize;
  outcome_ = PlanOutcome::Planning;
  return Status::Ok;
}

// Member 0 of the route's seeds: the interior control points at equal time steps along the
// traced route (the B-spline's control polygon then follows the route); with the fit
// (route_fit), then moved so that the spline fits the route in least squares.
void Planner::route_seed_controls(std::uint8_t n, Vec3f* ctrl) const {
  ctrl[0] = problem_.start_m;
  ctrl[n - 1] = problem_.goal_m;
  const float total = route_path_.time_s();
  for (std::uint8_t i = 1; i + 1 < n; ++i) {
    const Result<Vec3f> p = route_path_.at_time(total * static_cast<float>(i) / static_cast<float>(n - 1));
    ctrl[i] = p.ok() ? p.value() : problem_.start_m;
  }
  if (config_.route_fit && basis_.control_points() == n) fit_spline_to_route(ctrl);
}

// The seed's spline fitted to the route (a B-spline at equal time steps cuts the route's corners
// by more than the route's extra margin where it winds): the route sampled at the spline's own
// samples, at times proportional to the parameter (u_k T), and the interior control points moved
// by progressive iterative approximation (each by its basis-weighted mean residual, a fixed
// kFitIterations times), which converges to the least-squares fit; the ends stay X0 and Xf.
void Planner::fit_spline_to_route(Vec3f* ctrl) const {
  constexpr int kFitIterations = 24;
  const std::uint8_t n = basis_.control_points();
  const std::uint16_t s = basis_.samples();
  Vec3f target[cap::kMaxSamples];
  Vec3f at[cap::kMaxSamples];
  const float total = route_path_.time_s();
  for (std::uint16_t k = 0; k < s; ++k) {
    const Result<Vec3f> p = route_path_.at_time(total * static_cast<float>(k) / static_cast<float>(s - 1));
    if (!p.ok()) return;
    target[k] = p.value();
  }
  for (int it = 0; it < kFitIterations; ++it) {
    basis_.evaluate(ctrl, at);
    Vec3f move[cap::kMaxControlPoints];
    float weight[cap::kMaxControlPoints];
    for (std::uint8_t i = 0; i < n; ++i) {
      move[i] = Vec3f::Zero();
      weight[i] = 0.0f;
    }
    for (std::uint16_t k = 0; k < s; ++k) {
      const std::uint8_t f = basis_.first_nonzero(k);
      for (std::uint8_t i = f; i <= f + basis_.degree() && i < n; ++i) {
        const float w = basis_.weight(k, i);
        move[i] += w * (target[k] - at[k]);
        weight[i] += w;
      }
    }
    for (std::uint8_t i = 1; i + 1 < n; ++i)
      if (weight[i] > 0.0f) ctrl[i] += (1.0f / weight[i]) * move[i];
  }
}

// The route's seeds (docs/planner.md "Seeding"): member 0 is the route at equal time steps, or
// the fitted seed (its n and its bend) when the fit ran; route_fraction of the population in
// all, the others perturbed around it with a normalised std-dev rising linearly from 0 to
// route_sigma (near copies and wider variations, for the optimizer to bend the path to the time
// window). Our own stream (rng_).
std::uint16_t Planner::seed_from_route(std::uint16_t population) {
  const std::uint8_t n = basis_.control_points();
  Vec3f ctrl[cap::kMaxControlPoints];
  if (fit_.best_n == n) {
    for (std::uint8_t i = 0; i < n; ++i) ctrl[i] = fit_.base_m[i] + fit_.bend_m[i];
  } else {
    route_seed_controls(n, ctrl);
  }
  const std::uint16_t dims = cost_.dims();
  cost_.normalise(ctrl, warm_);
  for (std::uint16_t d = 0; d < dims; ++d) warm_[d] = warm_[d] < 0.0f ? 0.0f : (warm_[d] > 1.0f ? 1.0f : warm_[d]);
  std::uint16_t count = static_cast<std::uint16_t>(config_.route_fraction * static_cast<float>(population));
  if (count < 1) count = 1;
  for (std::uint16_t j = 1; j < count; ++j) {
    const float sigma = config_.route_sigma * static_cast<float>(j) / static_cast<float>(count > 1 ? count - 1 : 1);
    for (std::uint16_t d = 0; d < dims; ++d) {
      float v = warm_[d] + sigma * static_cast<float>(rng_.normal());
      v = v < 0.0f ? 0.0f : (v > 1.0f ? 1.0f : v);
      warm_[j * dims + d] = v;
    }
  }
  return count;
}

// The episode's basis and cost at n control points (a cold episode's: the accepted path keeps
// its own basis, flown_basis_).
bool Planner::rebase(std::uint8_t n) {
  if (n == basis_.control_points()) return true;
  return basis_.init(n, config_.degree, config_.samples) == Status::Ok &&
         cost_.configure(basis_, problem_, config_.limits, config_.weights, world_) == Status::Ok;
}

namespace {
// What the seed breaks besides the time window: clearance, the state bounds, unflyable segments
// (the window is the bend's concern, and the optimizer's).
float shape_violation(const CostBreakdown& b) {
  return b.collision + b.surge + b.sway + b.pitch + b.yaw_rate + (b.unflyable_segments > 0 ? 1.0f : 0.0f);
}
// A bend's score, lower is better: any shape violation ranks after every clear seed (1 + v);
// a clear one by its distance to Tr, in [0, 1).
float fit_score(const CostBreakdown& b, float tr_s) {
  const float v = shape_violation(b);
  if (!(v == 0.0f)) return 1.0f + (v < 1e30f ? v : 1e30f);
  const float e = std::fabs(b.tf_s - tr_s);
  return e / (tr_s + e);
}
}  // namespace

// Member 0 as the optimizer will see it: normalised, clamped to the bounds, evaluated (counted).
CostBreakdown Planner::fit_evaluate(const Vec3f* ctrl) {
  float x[cap::kMaxDims];
  cost_.normalise(ctrl, x);
  for (std::uint16_t d = 0; d < cost_.dims(); ++d) x[d] = x[d] < 0.0f ? 0.0f : (x[d] > 1.0f ? 1.0f : x[d]);
  ++fit_.evaluations;
  return cost_.evaluate_detailed(x, nullptr);
}

// The number of control points, one candidate n per slice (one evaluation): the smallest n whose
// member 0 breaks nothing but the window, else the least violating; then the bend.
std::uint32_t Planner::fit_slice() {
  const std::uint8_t most = config_.fit_max_points;  // at or below the first n: that n alone
  bool done = !rebase(fit_.n);
  if (!done) {
    Vec3f ctrl[cap::kMaxControlPoints];
    route_seed_controls(fit_.n, ctrl);
    const float v = shape_violation(fit_evaluate(ctrl));
    if (fit_.best_n == 0 || v < fit_.best_violation) {
      fit_.best_n = fit_.n;
      fit_.best_violation = v;
    }
    done = v == 0.0f || fit_.n >= most;
    ++fit_.n;
  }
  if (!done) return 1;
  if (fit_.best_n == 0 || !rebase(fit_.best_n)) {
    fit_.best_n = 0;  // no fit: the plain seed at the configured n
    if (!rebase(config_.control_points) || start_optimizer(false, true) != Status::Ok)
      end_impossible(PlanOutcome::NoFeasiblePath);
    return 1;
  }
  phase_ = Phase::RouteStretch;  // prepare_stretch() in the next slice: its own evaluation
  return 1;
}

// Each interior point's room to bend into: sideways from the route (its normal at the point),
// on the side with more water, as far as the coast distance field keeps the route's margin
// (sphere tracing, 0.7 of the clearance per step: the field is 1-Lipschitz in |dn| + |de|), at
// most half the distance between the point's neighbours, inside the search volume.
void Planner::prepare_stretch() {
  const std::uint8_t n = fit_.best_n;
  route_seed_controls(n, fit_.base_m);
  const float need = config_.weights.coast_margin_m + config_.route_extra_margin_m;
  for (std::uint8_t i = 0; i < n; ++i) fit_.side_m[i] = Vec3f::Zero();
  for (std::uint8_t i = 1; i + 1 < n; ++i) {
    const Vec3f t = fit_.base_m[i + 1] - fit_.base_m[i - 1];
    const float len = std::sqrt(t.x() * t.x() + t.y() * t.y());
    if (!(len > 1.0f)) continue;
    const Vec3f normal(-t.y() / len, t.x() / len, 0.0f);
    const float most = 0.5f * len;
    float best = 0.0f;
    for (int side = -1; side <= 1; side += 2) {
      float r = 0.0f;
      for (int k = 0; k < 16 && r < most; ++k) {
        const Vec3f q = fit_.base_m[i] + (static_cast<float>(side) * r) * normal;
        const float c = world_.coast->clearance_m(q.x(), q.y()) - need;
        if (!(c > 1.0f)) break;
        r += 0.7f * c;
      }
      if (r > most) r = most;
      const Vec3f q = fit_.base_m[i] + (static_cast<float>(side) * r) * normal;
      bool inside = true;
      for (int a = 0; a < 2; ++a)
        inside = inside && q[a] >= problem_.volume_min_m[a] && q[a] <= problem_.volume_max_m[a];
      if (inside && r > best) {
        best = r;
        fit_.side_m[i] = (static_cast<float>(side) * r) * normal;
      }
    }
  }
  fit_.step = 0;
  fit_.point = 0;
  fit_.tried = 0;
  for (std::uint8_t i = 0; i < n; ++i) fit_.bend_m[i] = Vec3f::Zero();
  const CostBreakdown b = fit_evaluate(fit_.base_m);
  fit_.best_score = fit_score(b, problem_.time_to_go_s);
  fit_.late = b.tf_s > problem_.time_to_go_s;
}

// The bend, one evaluation per slice: point by point, the one with the most room first, a
// share of 1, 1/2 or 1/4 of its room is tried and kept when it improves the score (clearer,
// or clear and nearer Tr). It stops after fit_stretch_steps evaluations, when every point was
// tried, once within a quarter of eps of Tr, or when the clear seed is late (bending only
// lengthens).
std::uint32_t Planner::stretch_slice() {
  if (!fit_.prepared) {
    prepare_stretch();
    fit_.prepared = true;
    return 1;
  }
  const float tr = problem_.time_to_go_s;
  const float close = 0.25f * problem_.eps_s / (tr + 0.25f * problem_.eps_s);  // fit_score at eps / 4
  const std::uint8_t n = fit_.best_n;
  if (fit_.point == 0) {  // the untried point with the most room
    float most = 0.0f;
    for (std::uint8_t i = 1; i + 1 < n; ++i) {
      const float r = fit_.side_m[i].squaredNorm();
      if ((fit_.tried & (1u << i)) == 0 && r > most) {
        most = r;
        fit_.point = i;
      }
    }
    fit_.level = 0;
  }
  const bool stop = fit_.point == 0 || fit_.step >= config_.fit_stretch_steps || fit_.best_score <= close ||
                    (fit_.best_score < 1.0f && fit_.late);
  if (stop) {
    if (start_optimizer(false, true) != Status::Ok) end_impossible(PlanOutcome::NoFeasiblePath);
    return 1;
  }
  const float share = fit_.level == 0 ? 1.0f : (fit_.level == 1 ? 0.5f : 0.25f);
  Vec3f ctrl[cap::kMaxControlPoints];
  for (std::uint8_t i = 0; i < n; ++i) ctrl[i] = fit_.base_m[i] + fit_.bend_m[i];
  ctrl[fit_.point] = fit_.base_m[fit_.point] + share * fit_.side_m[fit_.point];
  const CostBreakdown b = fit_evaluate(ctrl);
  const float score = fit_score(b, tr);
  ++fit_.step;
  const bool better = score < fit_.best_score;
  if (better) {
    fit_.best_score = score;
    fit_.late = b.tf_s > tr;
    fit_.bend_m[fit_.point] = share * fit_.side_m[fit_.point];
  }
  if (better || fit_.level >= 2) {
    fit_.tried |= 1u << fit_.point;
    fit_.point = 0;
  } else {
    ++fit_.level;
  }
  return 1;
}

std::uint32_t Planner::slice() {
  if (outcome_ != PlanOutcome::Planning) return 0;
  if (phase_ == Phase::RouteFit) return fit_slice();
  if (phase_ == Phase::RouteStretch) return stretch_slice();
  if (phase_ != Phase::Optimize) return route_slice();
  const std::uint32_t done = optimizer_.step(config_.evaluations_per_slice);
  if (optimizer_.finished()) finish();
  return done;
}

// The route phase, one step per slice: begin() (its O(nodes) reset), then the search in slices
// of route_work_per_slice node operations, then the verdict (arrival, trace, the optimizer's
// start). A goal the route cannot take (too close to the coast for its margin, a pocket, a
// current too strong) leaves the episode to the paper's planner alone.
std::uint32_t Planner::route_slice() {
  if (phase_ == Phase::RouteBegin) {
    const float depth = 0.5f * (problem_.start_m.z() + problem_.goal_m.z());
    if (route_.begin(problem_.goal_m, depth, *world_.coast, world_.current) != Status::Ok) {
      (void)restore_route_margin();
      if (start_optimizer(episode_warm_, false) != Status::Ok) end_impossible(PlanOutcome::NoFeasiblePath);
      return 1;
    }
    if (config_.route_obstacles && route_obstacle_pass_ < kCoastOnlyPass && world_.obstacle_count > 0) {
      RouteObstacles ob;
      ob.forecasts = world_.obstacles;
      ob.count = static_cast<std::uint32_t>(world_.obstacle_count);
      ob.t0_s = problem_.t0_s;
      ob.t1_s = problem_.t0_s + problem_.time_to_go_s + problem_.eps_s;
      ob.margin_m =
          config_.weights.obstacle_margin_m + (route_obstacle_pass_ == 0 ? config_.route_obstacle_extra_m : 0.0f);
      ob.start_m = problem_.start_m;
      ob.inflate_nodes = route_obstacle_pass_ < 2;
      ob.crossing_weight = route_obstacle_pass_ == kSoftPass ? config_.route_crossing_weight : 0.0f;
      ob.latest_speed_mps = config_.limits.speed_mps;  // each boundary when the vehicle can last be there
      if (route_obstacle_pass_ == kSoftPass && config_.route_timed_soft) {
        ob.timed = true;  // each obstacle when the vehicle, filling Tr, passes (give or take eps)
        ob.pace_s = problem_.time_to_go_s;
        ob.pace_slack_s = problem_.eps_s;
      }
      (void)route_.avoid(ob);  // a refusal leaves the search coast-only
    }
    phase_ = Phase::RouteStep;
    return 1;
  }
  if (phase_ == Phase::RouteStep) {
    const std::uint32_t done = route_.step(config_.route_work_per_slice);
    if (route_.finished()) phase_ = Phase::RouteVerdict;
    return done;
  }
  if (phase_ == Phase::RouteTrace) return route_trace_slice(config_.route_work_per_slice);
  return route_verdict();
}

// The verdict slice: the start's earliest arrival and, where the decision needs the route (a
// soft search, judged by its traced time) or will seed from it (a timely one), the trace's first
// route_work_per_slice - 1 operations (RouteTracer; the rest in RouteTrace slices: on the shipped
// maps it ends in this slice). Then route_decide().
std::uint32_t Planner::route_verdict() {
  const bool ready = route_.outcome() == RouteOutcome::Ready;
  route_arrival_ = ready ? route_.arrival(problem_.start_m) : RouteArrival{};
  const bool timely = !unreachable_in_time(route_arrival_.time_s, problem_.time_to_go_s + problem_.eps_s);
  if (ready && route_arrival_.error == RouteError::None && (route_.soft_obstacles() || timely)) {
    (void)tracer_.begin(route_, problem_.start_m, route_path_);  // a failure ends it at once
    phase_ = Phase::RouteTrace;
    return 1 + route_trace_slice(config_.route_work_per_slice - 1);
  }
  route_decide(false);
  return 1;
}

std::uint32_t Planner::route_trace_slice(std::uint32_t max_ops) {
  const std::uint32_t done = tracer_.step(max_ops);
  if (tracer_.finished()) route_decide(tracer_.status() == Status::Ok);
  return done;
}

// What the finished search (and its traced route, if `traced`) says of the start. Not connected,
// or too late beyond the tolerance: confirmed by a second search at the cost's own margin (a
// passage between 2 and 3 route margins wide is closed to the first search and open to the
// optimizers) before the episode ends with the verdict. Otherwise the traced route sets the
// number of control points and seeds a cold population.
void Planner::route_decide(bool traced) {
  const bool ready = route_.outcome() == RouteOutcome::Ready;
  const RouteArrival& a = route_arrival_;
  const float latest_s = problem_.time_to_go_s + problem_.eps_s;
  // The soft search's times to go include the crossing weight: its traced route's time is judged.
  const bool soft = route_.soft_obstacles();
  const float arrival_s = soft && traced ? route_path_.time_s() : a.time_s;
  // Obstacles only shape the seeds: a search they leave without a timely route is redone
  // (next_obstacle_pass()), and only a coast-only search gives a verdict.
  if (route_.obstacles_avoided() > 0 &&
      (!ready || a.error != RouteError::None || (soft && !traced) || unreachable_in_time(arrival_s, latest_s))) {
    next_obstacle_pass();
    return;
  }
  const bool not_connected = ready && a.error == RouteError::NotConnected;
  const bool late = ready && a.error == RouteError::None && unreachable_in_time(arrival_s, latest_s);
  if (not_connected || late) {
    const RouteConfig rc = route_.config();
    if (!route_confirming_ && rc.margin_m > rc.end_margin_m) {
      RouteConfig narrow = rc;
      narrow.margin_m = rc.end_margin_m;
      if (route_.configure(narrow) == Status::Ok) {
        route_confirming_ = true;
        phase_ = Phase::RouteBegin;
        return;
      }
    }
    route_time_s_ = late ? a.time_s : 0.0f;  // 0: not connected, no time
    route_confirmed_ = route_confirming_;
    (void)restore_route_margin();
    end_impossible(late ? PlanOutcome::UnreachableInTime : PlanOutcome::PointUnreachable);
    return;
  }
  bool seeded = false;
  if (ready && a.error == RouteError::None) route_time_s_ = arrival_s;
  if (ready && a.error == RouteError::None && traced) {
    if (!episode_warm_) {
      // One more control point per turn of the route, up to max_control_points.
      const std::uint32_t turns = route_path_.count > 2 ? route_path_.count - 2u : 0u;
      std::uint32_t n = config_.control_points + turns;
      const std::uint32_t most =
          config_.max_control_points > config_.control_points ? config_.max_control_points : config_.control_points;
      if (n > most) n = most;
      seeded = rebase(static_cast<std::uint8_t>(n));
      if (seeded && config_.route_fit) {
        fit_.n = static_cast<std::uint8_t>(n);
        (void)restore_route_margin();
        phase_ = Phase::RouteFit;  // the optimizer starts when the fit ends
        return;
      }
    }
  } else {
    route_path_.count = 0;
  }
  (void)restore_route_margin();
  if (start_optimizer(episode_warm_, seeded) != Status::Ok) end_impossible(PlanOutcome::NoFeasiblePath);
}

// The obstacle passes (issue 15; docs/planner.md "Obstacles in the route"): the cost's obstacle
// margin alone (the extra margin closes passages the cost leaves open: in bench_plan --no-witness
// 12 of 30 first plans were "not connected" with it), then the nodes closed within the capsules
// only (RouteObstacles::inflate_nodes), then those capsules soft (RouteObstacles::crossing_weight;
// with route_timed_soft each obstacle when the vehicle passes, RouteObstacles::timed:
// the route keeps the obstacles it can), then none (the grid is kept: a re-search is the times
// only).
void Planner::next_obstacle_pass() {
  std::uint8_t p = route_obstacle_pass_;
  if (p == 0 && config_.route_obstacle_extra_m > 0.0f)
    p = 1;
  else if (p < 2)
    p = 2;
  else if (p == 2 && config_.route_crossing_weight > 0.0f)
    p = kSoftPass;
  else
    p = kCoastOnlyPass;
  route_obstacle_pass_ = p;
  phase_ = Phase::RouteBegin;
}

// After a confirming search the route goes back to its own margin (the grid is rebuilt by the
// next search: only after an impossible verdict or a confirmation that overturned one).
bool Planner::restore_route_margin() {
  if (!route_confirming_) return true;
  RouteConfig rc = route_.config();
  rc.margin_m = config_.weights.coast_margin_m + config_.route_extra_margin_m;
  return route_.configure(rc) == Status::Ok;
}

// The episode ends without running (the rest of) the optimizer: the path being flown stays.
void Planner::end_impossible(PlanOutcome why) {
  candidate_ = Plan{};
  candidate_.problem = problem_;
  candidate_.t0_s = problem_.t0_s;
  candidate_.episode = episode_;
  candidate_.breakdown.tf_s = route_time_s_;  // the route's earliest arrival (0: none)
  ++rejected_;
  phase_ = Phase::Idle;
  outcome_ = why;
}

void Planner::finish() {
  candidate_ = Plan{};
  candidate_.control_count = basis_.control_points();
  cost_.control_points(optimizer_.best(), candidate_.control_m);
  candidate_.t0_s = problem_.t0_s;
  candidate_.problem = problem_;
  candidate_.breakdown = cost_.evaluate_detailed(optimizer_.best(), nullptr);
  candidate_.evaluations = optimizer_.evaluations() + fit_.evaluations;
  candidate_.first_feasible_evaluation = optimizer_.first_feasible_evaluation();
  candidate_.episode = episode_;
  candidate_.warm_started = warm_started_;
  candidate_.valid = candidate_.breakdown.feasible;
  // Fig. 3: follow the new path only if it satisfies the optimality conditions; otherwise keep
  // following the previous one.
  phase_ = Phase::Idle;
  if (candidate_.valid) {
    current_ = candidate_;
    flown_basis_ = basis_;
    outcome_ = PlanOutcome::Feasible;
  } else {
    ++rejected_;
    outcome_ = PlanOutcome::NoFeasiblePath;
  }
}

Status Planner::accept_candidate_for_safety() {
  if (!configured_ || planning()) return Status::NotReady;
  const CostBreakdown& b = candidate_.breakdown;
  if (candidate_.control_count == 0 || candidate_.episode != episode_) return Status::Empty;
  if (!std::isfinite(b.total) || b.collision > 0.0f || b.surge > 0.0f || b.sway > 0.0f || b.pitch > 0.0f ||
      b.yaw_rate > 0.0f || b.unflyable_segments > 0)
    return Status::Infeasible;
  current_ = candidate_;
  current_.valid = true;
  flown_basis_ = basis_;
  return Status::Ok;
}

Result<CostBreakdown> Planner::check_current(float now_s, const WorldView& world) {
  if (!configured_) return Status::NotReady;
  if (!current_.valid) return Status::Empty;
  if (planning()) return Status::NotReady;  // the cost object belongs to the running episode
  if (!std::isfinite(now_s)) return Status::NotFinite;
  PlanProblem p = current_.problem;
  p.check_from_s = now_s - current_.t0_s;
  const Status s = cost_.configure(flown_basis_, p, config_.limits, config_.weights, world);
  if (s != Status::Ok) return s;
  return cost_.evaluate_controls(current_.control_m, nullptr);
}

Result<CostBreakdown> Planner::sample_current(const WorldView& world, TrajectoryHistory& out) {
  if (!current_.valid) return Status::Empty;
  if (planning()) return Status::NotReady;  // the cost object belongs to the running episode
  const Status s = cost_.configure(flown_basis_, current_.problem, config_.limits, config_.weights, world);
  if (s != Status::Ok) return s;
  return cost_.evaluate_controls(current_.control_m, &out);
}

ReplanReason ReplanMonitor::check(const ReplanInputs& now) const {
  if (now.rendezvous_version != planned_.rendezvous_version) return ReplanReason::NewRendezvous;
  if (!now.path_feasible) return ReplanReason::PredictedViolation;
  if (!now.bounds_ok) return ReplanReason::BoundViolation;
  if (now.obstacle_version != planned_.obstacle_version) return ReplanReason::ObstacleChange;
  if (now.cross_track_m > cross_track_threshold_m_) return ReplanReason::CrossTrack;
  if (now.current_version != planned_.current_version) return ReplanReason::CurrentUpdate;
  return ReplanReason::None;
}

}  // namespace rdv::plan
