#include "firmware/mission/mission.hpp"

#include <cmath>

namespace rdv::mission {

const char* to_string(MissionState s) {
  switch (s) {
    case MissionState::Loiter: return "loiter";
    case MissionState::Planning: return "planning";
    case MissionState::Transit: return "transit";
    case MissionState::Waiting: return "waiting";
    case MissionState::Met: return "met";
    case MissionState::Failsafe: return "failsafe";
  }
  return "?";
}

namespace {
bool same_rendezvous(const comms::RendezvousRequest& a, const comms::RendezvousRequest& b) {
  return a.request_id == b.request_id && a.north_m == b.north_m && a.east_m == b.east_m && a.depth_m == b.depth_m &&
         a.rendezvous_time_s == b.rendezvous_time_s && a.tolerance_s == b.tolerance_s;
}
Vec3f point_of(const comms::RendezvousRequest& r) {
  return Vec3f(static_cast<float>(r.north_m), static_cast<float>(r.east_m), static_cast<float>(r.depth_m));
}
// The cancel reason for an episode that ended without a feasible path: the route front-end's
// verdicts (docs/planner.md "Using the route") are said as such, anything else is "no feasible
// path within the budget".
comms::CancelReason cancel_reason_of(plan::PlanOutcome o) {
  switch (o) {
    case plan::PlanOutcome::UnreachableInTime: return comms::CancelReason::UnreachableInTime;
    case plan::PlanOutcome::PointUnreachable: return comms::CancelReason::PointUnreachable;
    default: return comms::CancelReason::NoFeasiblePath;
  }
}
}  // namespace

Status Mission::configure(const MissionConfig& config) {
  for (int a = 0; a < 3; ++a)
    if (!(config.volume_max_m[a] > config.volume_min_m[a])) return Status::InvalidArgument;
  if (!(config.arrive_radius_m > 0.0f) || !(config.loiter_radius_m > 0.0f) || !(config.modem_silence_s > 0.0f) ||
      !std::isfinite(config.evade_distance_m) || config.plan_iterations == 0 || config.replan_iterations == 0)
    return Status::InvalidArgument;
  if (config.horizon && horizon_.configure(config.horizon_config) != Status::Ok) return Status::InvalidArgument;
  config_ = config;
  // A (re)configured mission starts from scratch: the same inputs give the same mission.
  state_ = MissionState::Loiter;
  request_ = comms::RendezvousRequest{};
  pending_ = comms::RendezvousRequest{};
  has_request_ = has_pending_ = false;
  refused_request_id_ = 0xffffu;
  rendezvous_version_ = 0;
  transit_ = TransitMode::Follow;
  last_replan_s_ = last_check_s_ = -1e9f;
  last_heard_s_ = 0.0f;
  path_feasible_ = true;
  path_bound_ = plan::PathAhead{};
  last_check_collision_ = last_check_obstacle_m_ = 0.0f;
  replans_ = 0;
  last_reason_ = plan::ReplanReason::None;
  horizon_.stop();
  pending_is_leg_ = horizon_checked_ = false;
  obstacle_count_ = 0;
  outbox_.clear();
  events_.clear();
  monitor_.planned_with(plan::ReplanInputs{});
  loiter_centre_ = config.loiter_centre_m;
  loiter_holding_ = false;
  last_loiter_check_s_ = -1e9f;
  last_evade_check_s_ = -1e9f;
  guidance_.loiter(config.loiter_centre_m, config.loiter_radius_m);
  // The first circle keeps the coast as every later one (go_loiter): a follower started 45 m off
  // a skerry ran aground on it at t = 20 s, before any request (tight-window set, oygarden_maze).
  // Only the coast: a start near the volume's edge keeps its circle as before.
  const Vec3f& c = config.loiter_centre_m;
  if (coast_.ready() && !(coast_.clearance_m(c.x(), c.y()) >= config.loiter_radius_m + config.point_clearance_m))
    go_loiter(c);
  configured_ = true;
  return Status::Ok;
}

template <MissionEventType K>
void Mission::emit(float now_s, const typename PayloadOf<K>::Type& payload) {
  // Keeps the newest; drops are counted (events_dropped).
  events_.push_overwrite(MissionEvent::make<K>(now_s, request_.request_id, payload));
}

void Mission::send_cancel(comms::CancelReason reason, const Vec3f& pos, float now_s) {
  comms::Cancel c;
  c.request_id = request_.request_id;
  c.reason = reason;
  c.follower_north_m = static_cast<double>(pos.x());
  c.follower_east_m = static_cast<double>(pos.y());
  c.follower_depth_m = static_cast<double>(pos.z());
  outbox_.push_overwrite(comms::Message::of(c));
  emit<MissionEventType::CancelSent>(now_s, {reason});
}

void Mission::send_proceed(const Vec3f& pos, float now_s) {
  const plan::Plan& p = planner_.current();
  comms::Proceed m;
  m.request_id = request_.request_id;
  // On a leg of the horizon, the arrival is the leg's end plus the route's time after it.
  const float after_s = horizon_.engaged() && horizon_.has_leg() ? horizon_.leg().after_s : 0.0f;
  m.planned_tf_s = static_cast<double>(p.breakdown.tf_s + after_s);  // the sum in float, as before
  m.eta_s = static_cast<double>(p.t0_s) + m.planned_tf_s;
  m.follower_north_m = static_cast<double>(pos.x());
  m.follower_east_m = static_cast<double>(pos.y());
  m.follower_depth_m = static_cast<double>(pos.z());
  outbox_.push_overwrite(comms::Message::of(m));
  emit<MissionEventType::ProceedSent>(now_s, {static_cast<float>(m.eta_s)});
}

bool Mission::validate(const comms::RendezvousRequest& r, float now_s, comms::CancelReason& why) const {
  const Vec3f xf = point_of(r);
  if (!std::isfinite(xf.x()) || !std::isfinite(xf.y()) || !std::isfinite(xf.z()) ||
      !std::isfinite(r.rendezvous_time_s) || !std::isfinite(r.tolerance_s)) {
    why = comms::CancelReason::Other;
    return false;
  }
  for (int a = 0; a < 3; ++a) {
    if (xf[a] < config_.volume_min_m[a] || xf[a] > config_.volume_max_m[a]) {
      why = comms::CancelReason::PointOutsideVolume;
      return false;
    }
  }
  if (coast_.ready() && coast_.clearance_m(xf.x(), xf.y()) < config_.point_clearance_m) {
    why = comms::CancelReason::PointOnLand;
    return false;
  }
  if (r.rendezvous_time_s <= static_cast<double>(now_s) || r.tolerance_s <= 0.0) {
    why = comms::CancelReason::RendezvousTimePast;
    return false;
  }
  return true;
}

void Mission::on_request(const comms::RendezvousRequest& request, float now_s) {
  last_heard_s_ = now_s;
  pending_ = request;
  has_pending_ = true;
}

plan::PlanProblem Mission::problem_from(const Vec3f& pos, float now_s) const {
  plan::PlanProblem p;
  p.start_m = pos;
  p.goal_m = point_of(request_);
  p.t0_s = now_s;
  p.time_to_go_s = static_cast<float>(request_.rendezvous_time_s - static_cast<double>(now_s));
  if (p.time_to_go_s < 1.0f) p.time_to_go_s = 1.0f;
  p.eps_s = static_cast<float>(request_.tolerance_s);
  p.volume_min_m = config_.volume_min_m;
  p.volume_max_m = config_.volume_max_m;
  return p;
}

plan::WorldView Mission::world_view() {
  obstacle_count_ = tracker_.ready() ? tracker_.forecasts(obstacles_, cap::kMaxTracks) : 0;
  plan::WorldView w;
  w.coast = coast_.ready() ? &coast_ : nullptr;
  w.current = current_.ready() ? &current_ : nullptr;
  w.obstacles = obstacles_;
  w.obstacle_count = obstacle_count_;
  return w;
}

plan::ReplanInputs Mission::inputs(float cross_track_m, bool feasible) const {
  plan::ReplanInputs in;
  in.current_version = current_.version();
  in.obstacle_version = tracker_.version();
  in.rendezvous_version = rendezvous_version_;
  in.cross_track_m = cross_track_m;
  in.path_feasible = feasible;
  in.bounds_ok = path_bound_.bound == plan::PathBound::None;
  return in;
}

// With the horizon engaged the episode plans a leg (mission/horizon.hpp): a new one when
// `advance` (or none is flown yet), else the flown leg from where the vehicle is now.
void Mission::start_plan(const Vec3f& pos, float now_s, bool warm, std::uint16_t iterations, bool advance,
                         bool keep_schedule) {
  const plan::WorldView w = world_view();  // the obstacle snapshot stays fixed for the episode
  pending_is_leg_ = false;
  plan::PlanProblem problem = problem_from(pos, now_s);
  if (horizon_.engaged()) {
    const Result<Leg> leg = horizon_.leg_from(pos, now_s, advance, keep_schedule);
    if (leg.ok()) {
      pending_leg_ = leg.value();
      pending_is_leg_ = true;
      problem = horizon_.problem(pending_leg_, pos, now_s, config_.volume_min_m, config_.volume_max_m);
    }
  }
  (void)planner_.begin(problem, w, warm, iterations);
  monitor_.planned_with(inputs(0.0f, true));
}

// The first plan's route phase has traced the route to the rendezvous point (Planner::route(),
// reset by every begin()): a route longer than the horizon's threshold is flown in legs, so the
// episode for the whole route is dropped and the first leg planned instead, with the first
// plan's budget. True when the horizon engaged.
bool Mission::engage_horizon(const Vec3f& pos, float now_s) {
  if (!config_.horizon || horizon_checked_ || planner_.route().count < 2) return false;
  horizon_checked_ = true;
  HorizonConfig hc = config_.horizon_config;
  hc.speed_mps = planner_.config().limits.speed_mps;
  if (horizon_.configure(hc) != Status::Ok) return false;
  const float tr = static_cast<float>(request_.rendezvous_time_s);
  const float eps = static_cast<float>(request_.tolerance_s);
  if (horizon_.start(planner_.route(), point_of(request_), tr, eps) != Status::Ok || !horizon_.engaged()) return false;
  start_plan(pos, now_s, false, config_.plan_iterations, true);
  return true;
}

void Mission::follow_current_path() {
  if (planner_.sample_current(world_view(), path_samples_).ok()) guidance_.follow(path_samples_);
}

// The planner's current path is the one flown from now on: the first plan (PlanAccepted), a
// feasible re-plan (ReplanAccepted) or a late but collision-free one (AvoidanceAccepted). A new
// path has not been checked yet and the transit starts over: no hold, the next re-plan warm.
template <MissionEventType K>
void Mission::fly_accepted_path(float now_s) {
  const plan::Plan& p = planner_.current();
  const plan::ReplanReason reason = K == MissionEventType::PlanAccepted ? plan::ReplanReason::None : last_reason_;
  emit<K>(now_s, {p.breakdown.tf_s, p.breakdown.total, p.first_feasible_evaluation, reason});
  if (pending_is_leg_) horizon_.commit(pending_leg_, p.t0_s + p.breakdown.tf_s);
  follow_current_path();
  path_feasible_ = true;
  path_bound_ = plan::PathAhead{};
  transit_ = TransitMode::Follow;
}

// The loiter circle is centred on the vehicle, unless that circle would cross the coast or leave
// the volume (a cancelled follower 20 m off a skerry ran aground on its circle: tight-window set,
// docs/planner.md): then the centre moves up the coast's distance field until the circle keeps
// point_clearance_m (move_off_coast), and when no such centre is found the vehicle holds where it
// is, which the path it flew kept clear.
void Mission::go_loiter(const Vec3f& pos) {
  state_ = MissionState::Loiter;
  planner_.clear_current();
  horizon_.stop();
  loiter_centre_ = Vec3f(pos.x(), pos.y(), config_.loiter_centre_m.z());
  loiter_holding_ = false;
  last_loiter_check_s_ = -1e9f;
  const float radius = config_.loiter_radius_m;
  if (!placeable(loiter_centre_, radius) && !move_off_coast(loiter_centre_, radius)) {
    // No room for the loiter circle: the hold circle, itself moved off the coast when it would
    // cross it (a follower cancelled 20 m off a skerry ran aground on its 25 m hold circle).
    const Vec3f here(pos.x(), pos.y(), config_.loiter_centre_m.z());
    loiter_centre_ = here;
    const float hold_r = guidance_.hold_radius_m();
    if (!placeable(loiter_centre_, hold_r) && !move_off_coast(loiter_centre_, hold_r)) loiter_centre_ = here;
    loiter_holding_ = true;
    guidance_.hold(loiter_centre_);
    return;
  }
  guidance_.loiter(loiter_centre_, radius);
}

// Steps `centre` along the coast distance field's gradient (central differences, 5 m) by what the
// circle lacks, at most kMaxSteps times; true once the circle is placeable.
bool Mission::move_off_coast(Vec3f& centre, float radius) const {
  constexpr int kMaxSteps = 8;
  constexpr float kH = 5.0f;
  if (!coast_.ready()) return false;
  for (int i = 0; i < kMaxSteps; ++i) {
    const float gn = coast_.clearance_m(centre.x() + kH, centre.y()) - coast_.clearance_m(centre.x() - kH, centre.y());
    const float ge = coast_.clearance_m(centre.x(), centre.y() + kH) - coast_.clearance_m(centre.x(), centre.y() - kH);
    const float g = std::sqrt(gn * gn + ge * ge);
    if (!(g > 1e-3f)) return false;  // flat (or unanswerable): no way up
    const float lack = radius + config_.point_clearance_m - coast_.clearance_m(centre.x(), centre.y()) + 1.0f;
    centre.x() += gn / g * std::max(lack, 1.0f);
    centre.y() += ge / g * std::max(lack, 1.0f);
    if (placeable(centre, radius)) return true;
  }
  return false;
}

// Moves `centre` straight away from each tracked obstacle whose forecast over the next
// kClearLookS (every kClearStepS) comes within its 2-sigma boundary + point_clearance_m of the
// circle of `radius` around it: of the ring only (`disc` false: an obstacle inside a loiter circle
// that does not reach the ring is no conflict) or of the whole disc. At most kMaxMoves moves;
// true when the centre moved.
bool Mission::move_clear(Vec3f& centre, float radius, float now_s, bool disc) const {
  constexpr float kClearLookS = 60.0f;
  constexpr float kClearStepS = 10.0f;
  constexpr int kMaxMoves = 4;
  bool moved = false;
  for (int move = 0; move < kMaxMoves; ++move) {
    bool conflict = false;
    for (std::size_t i = 0; i < obstacle_count_ && !conflict; ++i) {
      const world::ObstacleForecast& o = obstacles_[i];
      for (float dt = 0.0f; dt <= kClearLookS && !conflict; dt += kClearStepS) {
        const Vec3f c = o.centre_at(now_s + dt);
        const float keep = o.boundary_at(now_s + dt) + config_.point_clearance_m;
        const float dn = centre.x() - c.x(), de = centre.y() - c.y();
        const float d = std::sqrt(dn * dn + de * de);
        if (disc ? d >= radius + keep : std::fabs(d - radius) >= keep) continue;
        // Move the centre away from the obstacle so the circle clears it by `keep` (+1 m).
        const float un = d > 1e-3f ? dn / d : 1.0f, ue = d > 1e-3f ? de / d : 0.0f;
        centre.x() = c.x() + un * (radius + keep + 1.0f);
        centre.y() = c.y() + ue * (radius + keep + 1.0f);
        conflict = true;
      }
    }
    if (!conflict) break;
    moved = true;
  }
  return moved;
}

// A circle of `radius` around `centre` lies in the operating volume and clear of the coast.
bool Mission::placeable(const Vec3f& centre, float radius) const {
  const bool inside =
      centre.x() - radius >= config_.volume_min_m.x() && centre.x() + radius <= config_.volume_max_m.x() &&
      centre.y() - radius >= config_.volume_min_m.y() && centre.y() + radius <= config_.volume_max_m.y();
  return inside &&
         (!coast_.ready() || coast_.clearance_m(centre.x(), centre.y()) >= radius + config_.point_clearance_m);
}

// The loiter circle is flown without a plan, so nothing else keeps it clear of obstacles (a
// campaign run collided with a drifting obstacle on its circle before the first request): every
// check interval, each tracked obstacle's forecast is compared with the circle (move_clear), and
// a circle that passes within the obstacle's boundary + point_clearance_m is moved directly away
// from it until the whole circle is clear; if the moved circle would not be clear of the coast or
// leaves the volume, the vehicle holds where it is instead.
void Mission::keep_loiter_clear(const Vec3f& pos, float now_s) {
  if (now_s - last_loiter_check_s_ < config_.check_interval_s || !tracker_.ready()) return;
  last_loiter_check_s_ = now_s;
  obstacle_count_ = tracker_.forecasts(obstacles_, cap::kMaxTracks);
  const float radius = config_.loiter_radius_m;
  // Holding (a circle of the loiter radius around the vehicle): any obstacle inside is a conflict.
  Vec3f centre = loiter_holding_ ? Vec3f(pos.x(), pos.y(), loiter_centre_.z()) : loiter_centre_;
  if (!move_clear(centre, radius, now_s, loiter_holding_)) return;
  if (placeable(centre, radius)) {
    loiter_centre_ = centre;
    loiter_holding_ = false;
    guidance_.loiter(loiter_centre_, radius);
    emit<MissionEventType::LoiterMoved>(now_s, {centre.x(), centre.y()});
  } else if (!loiter_holding_) {
    loiter_holding_ = true;
    guidance_.hold(Vec3f(pos.x(), pos.y(), loiter_centre_.z()));
    emit<MissionEventType::LoiterHold>(now_s, {pos.x(), pos.y()});
  }
}

// True when the path being flown, from the vehicle's place on it (`from_arc_m` along it) over
// the next `ahead_m`, enters a tracked obstacle's 2-sigma boundary at the time the vehicle gets
// there (guidance speed), checked every kStepM along the path.
bool Mission::path_enters_zone(float from_arc_m, float ahead_m, float now_s) const {
  constexpr float kStepM = 5.0f;
  const std::uint16_t n = path_samples_.samples;
  const float speed = guidance_.speed_mps() > 0.1f ? guidance_.speed_mps() : 0.1f;
  float arc = 0.0f;
  for (std::uint16_t k = 0; k + 1 < n && arc <= from_arc_m + ahead_m; ++k) {
    const Vec3f a = path_samples_.position_m[k];
    const Vec3f ab = path_samples_.position_m[k + 1] - a;
    const float len = ab.norm();
    for (float x = 0.0f; x < len; x += kStepM) {
      const float s = arc + x;
      if (s < from_arc_m) continue;
      if (s > from_arc_m + ahead_m) break;
      const Vec3f p = a + ab * (x / len);
      const float t = now_s + (s - from_arc_m) / speed;
      for (std::size_t i = 0; i < obstacle_count_; ++i)
        if ((p - obstacles_[i].centre_at(t)).norm() < obstacles_[i].boundary_at(t)) return true;
    }
    arc += len;
  }
  return false;
}

// The evade hold. The path being flown is predicted to collide, the re-plan was refused and its
// best path was not collision-free either (no avoidance path): flying on is flying into the
// obstacle (the paper campaign's four remaining contacts, all FA, late in the transit, kept such a
// path for up to 350 s). When the path enters a tracked obstacle's 2-sigma boundary within the
// next evade_distance_m, the vehicle stops following it and holds on a circle clear of every
// tracked obstacle over the next minute (move_clear, the whole disc). Re-planning goes on from
// there, cold and with the full budget; the first accepted re-plan (or avoidance path) resumes
// the transit, and so does the path itself when a check finds it clear again (the obstacle moved
// on, or a track was dropped). Past Tr + eps the usual failsafe applies.
void Mission::evade(const Vec3f& pos, float now_s) {
  if (!tracker_.ready() || config_.evade_distance_m < 0.0f) return;
  obstacle_count_ = tracker_.forecasts(obstacles_, cap::kMaxTracks);
  last_evade_check_s_ = now_s;
  const bool holding = evading();
  const float from = holding ? evade_arc_m_ : guidance_.along_m();
  // Where the vehicle is on the path, not where the plan's timing puts it: a vehicle held back is
  // behind its schedule, and the time-based check (Planner::check_current) would look past the
  // obstacle it is still in front of.
  if (!path_enters_zone(from, config_.evade_distance_m, now_s)) {
    if (holding) {  // the way ahead is clear again: fly the path on (the next re-plan stays cold)
      transit_ = TransitMode::Retry;
      follow_current_path();
      emit<MissionEventType::EvadeEnd>(now_s, {pos.x(), pos.y()});
    }
    return;
  }
  const float radius = guidance_.hold_radius_m();
  Vec3f centre = holding ? evade_centre_ : Vec3f(pos.x(), pos.y(), pos.z());
  const bool moved = move_clear(centre, radius, now_s, true);
  // A point that cannot be placed (coast, volume): stop where the vehicle is, which at least
  // does not fly on into the obstacle.
  if (moved && !placeable(centre, radius)) centre = Vec3f(pos.x(), pos.y(), pos.z());
  if (!holding || moved) {
    // Logged when the hold begins and when it has moved 10 m since (a growing boundary moves
    // it a little at every check).
    if (!holding || (centre - evade_logged_m_).norm() >= 10.0f) {
      evade_logged_m_ = centre;
      emit<MissionEventType::EvadeHold>(now_s, {centre.x(), centre.y()});
    }
    if (!holding) evade_arc_m_ = from;
    transit_ = TransitMode::Evade;
    evade_centre_ = centre;
    guidance_.hold(evade_centre_);
  }
}

// A request that arrived since the last tick. A repeat of the request being served changes
// nothing, nor does, when idle, a repeat of the one last refused; anything else is validated and
// either refused (cancel with the reason), planned for (idle, or waiting at the old point: there
// is no transit to re-plan, so it is a first plan from where the vehicle holds), or, while
// planning or in transit, a new rendezvous that the transit re-plans towards (Fig. 3: X_f <- X_nf).
void Mission::take_request(const Vec3f& pos, float now_s) {
  has_pending_ = false;
  const comms::RendezvousRequest r = pending_;
  const bool idle = state_ == MissionState::Loiter || state_ == MissionState::Failsafe || state_ == MissionState::Met;
  const bool repeat = has_request_ && same_rendezvous(r, request_);
  if (repeat && (!idle || r.request_id == refused_request_id_)) return;
  comms::CancelReason why = comms::CancelReason::Other;
  request_ = r;
  emit<MissionEventType::RequestReceived>(now_s, {static_cast<float>(r.rendezvous_time_s)});
  if (!validate(r, now_s, why)) {
    emit<MissionEventType::RequestRejected>(now_s, {why});
    send_cancel(why, pos, now_s);
    refused_request_id_ = r.request_id;
    has_request_ = true;
    if (!idle) go_loiter(pos);
  } else if (idle || state_ == MissionState::Waiting) {
    has_request_ = true;
    state_ = MissionState::Planning;
    horizon_.stop();
    horizon_checked_ = false;
    start_plan(pos, now_s, false, config_.plan_iterations);
  } else {
    ++rendezvous_version_;
  }
}

// Modem silence: keep going to the point already known (its place and time do not need the
// link), but say so; if the silence outlasts the rendezvous window, the window decides.
void Mission::watch_link(float now_s) {
  const bool engaged =
      state_ == MissionState::Planning || state_ == MissionState::Transit || state_ == MissionState::Waiting;
  if (engaged && now_s - last_heard_s_ > config_.modem_silence_s) {
    emit<MissionEventType::ModemSilence>(now_s, {now_s - last_heard_s_});
    last_heard_s_ = now_s;  // one event per silence period
  }
}

void Mission::tick_planning(const Vec3f& pos, float now_s) {
  if (engage_horizon(pos, now_s)) return;
  if (planner_.planning()) return;
  if (planner_.outcome() == plan::PlanOutcome::Feasible) {
    fly_accepted_path<MissionEventType::PlanAccepted>(now_s);
    send_proceed(pos, now_s);
    state_ = MissionState::Transit;
    last_replan_s_ = now_s;
  } else {
    const plan::CostBreakdown& best = planner_.last_candidate().breakdown;
    emit<MissionEventType::PlanFailed>(now_s, {best.tf_s, best.total});
    send_cancel(cancel_reason_of(planner_.outcome()), pos, now_s);
    refused_request_id_ = request_.request_id;
    go_loiter(pos);
  }
}

// The re-plan in flight has finished. Feasible: it is flown. Refused: the path being flown stays
// (Fig. 3) and the next re-plan is escalated -- except that a path predicted to collide is
// replaced by a late but collision-free candidate if there is one, or else left for an evade
// hold; and a refused new rendezvous is cancelled. False when this tick's transit step ends here.
bool Mission::finish_replan(const Vec3f& pos, float now_s) {
  if (planner_.outcome() == plan::PlanOutcome::Feasible) {
    fly_accepted_path<MissionEventType::ReplanAccepted>(now_s);
    if (last_reason_ == plan::ReplanReason::NewRendezvous) send_proceed(pos, now_s);
    return true;
  }
  const plan::CostBreakdown& best = planner_.last_candidate().breakdown;
  emit<MissionEventType::ReplanRejected>(now_s, {best.tf_s, best.total});
  const bool collides = last_reason_ == plan::ReplanReason::PredictedViolation && !path_feasible_;
  if (collides && planner_.accept_candidate_for_safety() == Status::Ok) {
    fly_accepted_path<MissionEventType::AvoidanceAccepted>(now_s);
    return false;
  }
  // The warm start stayed near the path being flown and found nothing feasible: the next attempt
  // starts cold with the first plan's budget (a wider search), not the same again.
  transit_ = transit_ == TransitMode::EvadeReplan ? TransitMode::Evade : TransitMode::Retry;
  // Not even a collision-free late path: near the obstacle, stop and hold clear of it.
  if (collides) evade(pos, now_s);
  if (last_reason_ == plan::ReplanReason::NewRendezvous) {
    // The path being flown leads to the old point: it no longer serves the request.
    send_cancel(cancel_reason_of(planner_.outcome()), pos, now_s);
    refused_request_id_ = request_.request_id;
    go_loiter(pos);
    return false;
  }
  return true;
}

// Past Tr + eps the window has closed: a vehicle not yet at the point, or only reaching it now
// (a late arrival), gives the rendezvous up. Tested before arrival, so a late arrival is never
// Waiting (docs/mission.md "The rendezvous window").
bool Mission::window_closed(const Vec3f& pos, float now_s) {
  const float tr = static_cast<float>(request_.rendezvous_time_s);
  const float eps = static_cast<float>(request_.tolerance_s);
  if (!(now_s > tr + eps)) return false;
  emit<MissionEventType::Failsafe>(now_s, {now_s - tr});
  send_cancel(comms::CancelReason::Other, pos, now_s);
  state_ = MissionState::Failsafe;
  guidance_.hold(pos);
  return true;
}

bool Mission::arrived(const Vec3f& pos, float now_s) {
  if (!((pos - point_of(request_)).norm() < config_.arrive_radius_m)) return false;
  const float tr = static_cast<float>(request_.rendezvous_time_s);
  emit<MissionEventType::Arrived>(now_s, {now_s - tr});
  state_ = MissionState::Waiting;
  guidance_.hold(point_of(request_));
  return true;
}

// Re-checks the flown path in the latest world (every check interval).
void Mission::check_path(float now_s) {
  last_check_s_ = now_s;
  const Result<plan::CostBreakdown> r = planner_.check_current(now_s, world_view());
  path_feasible_ = !r.ok() || r.value().collision <= 0.0f;
  last_check_collision_ = r.ok() ? r.value().collision : 0.0f;
  last_check_obstacle_m_ = r.ok() ? r.value().min_obstacle_clearance_m : 0.0f;
  // The time-based check follows the plan's schedule; the vehicle may be behind it (held back by
  // an evade hold, or by the current). The stretch right ahead of where it is entering a boundary
  // is a predicted violation too; while holding clear the path stays refused (re-planning goes
  // on) until evade() finds the way ahead clear.
  if (path_feasible_ && config_.evade_distance_m >= 0.0f &&
      (transit_ == TransitMode::Evade || (guidance_.mode() == GuidanceMode::FollowPath &&
                                          path_enters_zone(guidance_.along_m(), config_.evade_distance_m, now_s)))) {
    path_feasible_ = false;
    last_check_collision_ = -1.0f;  // logged: flagged by the look-ahead, not by the cost
  }
  check_bounds(now_s);
}

// The rest of a predicted violation (issue 14 item 5): a state bound broken, a segment the current
// makes unflyable, or an arrival after Tr + eps, on the path ahead in the latest world. The path
// is re-sampled (positions do not depend on the world, so guidance is unchanged) and read from
// where the vehicle is on it. A re-plan for these is not urgent (at most every
// replan_min_interval_s): the path is still safe to fly while a better one is sought.
void Mission::check_bounds(float now_s) {
  path_bound_ = plan::PathAhead{};
  if (!planner_.current().valid || !planner_.sample_current(world_view(), path_samples_).ok()) return;
  const plan::PlanProblem& p = planner_.current().problem;
  const float window_end = p.t0_s + p.time_to_go_s + p.eps_s;
  path_bound_ = plan::check_path_ahead(path_samples_, planner_.config().limits, guidance_.along_m(), now_s, window_end);
}

// Starts a re-plan when a trigger fires: urgent ones at once, the others at most every
// replan_min_interval_s. Warm from the flown path, or cold with the full budget when escalated.
// On the horizon, a vehicle near the end of its leg plans the next one (LegAdvance: cold, the first
// plan's budget, a new leg end), before the non-urgent triggers; a new rendezvous leaves the
// horizon (the new point is planned for as the paper's).
void Mission::replan_on_trigger(const Vec3f& pos, float now_s) {
  plan::ReplanReason reason = monitor_.check(inputs(guidance_.cross_track_m(), path_feasible_));
  const bool urgent = reason == plan::ReplanReason::NewRendezvous || reason == plan::ReplanReason::PredictedViolation;
  const bool advance = !urgent && horizon_.should_advance(pos);
  if (advance) reason = plan::ReplanReason::LegAdvance;
  if (reason == plan::ReplanReason::None || !(urgent || now_s - last_replan_s_ >= config_.replan_min_interval_s))
    return;
  if (reason == plan::ReplanReason::NewRendezvous) horizon_.stop();
  last_reason_ = reason;
  last_replan_s_ = now_s;
  ++replans_;
  emit<MissionEventType::ReplanStarted>(
      now_s, {reason, last_check_collision_, last_check_obstacle_m_, path_bound_.bound, path_bound_.arrival_s});
  const bool cold = advance || transit_ == TransitMode::Retry || transit_ == TransitMode::Evade;
  // On a horizon leg the triggers that leave the path safe to fly keep its schedule (the
  // re-plan may not give the arrival away: HorizonConfig::keep_schedule_s); a predicted
  // collision or a broken bound may need a slower path.
  const bool keep = reason == plan::ReplanReason::CurrentUpdate || reason == plan::ReplanReason::CrossTrack ||
                    reason == plan::ReplanReason::ObstacleChange;
  start_plan(pos, now_s, !cold, cold ? config_.plan_iterations : config_.replan_iterations, advance, keep);
  transit_ = transit_ == TransitMode::Evade ? TransitMode::EvadeReplan : TransitMode::Replan;
}

void Mission::tick_transit(const Vec3f& pos, float now_s) {
  if (replanning() && !planner_.planning() && !finish_replan(pos, now_s)) return;
  // Holding clear: follow a moving obstacle's forecast (the hold point moves away from it).
  if (transit_ == TransitMode::Evade && now_s - last_evade_check_s_ >= config_.check_interval_s) evade(pos, now_s);
  if (window_closed(pos, now_s) || arrived(pos, now_s)) return;
  if (replanning() || planner_.planning()) return;
  if (now_s - last_check_s_ >= config_.check_interval_s) check_path(now_s);
  replan_on_trigger(pos, now_s);
}

// At the point by Tr + eps (Transit fails safe past it): the rendezvous is met once the window
// has opened.
void Mission::tick_waiting(float now_s) {
  const float tr = static_cast<float>(request_.rendezvous_time_s);
  const float eps = static_cast<float>(request_.tolerance_s);
  if (now_s >= tr - eps) {
    emit<MissionEventType::Met>(now_s, {now_s - tr});
    state_ = MissionState::Met;
  }
}

void Mission::tick(const hal::NavEstimate& nav, float now_s) {
  if (!configured_ || !nav.valid) return;
  const Vec3f pos(static_cast<float>(nav.north_m), static_cast<float>(nav.east_m), static_cast<float>(nav.depth_m));
  if (has_pending_) take_request(pos, now_s);
  watch_link(now_s);
  switch (state_) {
    case MissionState::Loiter: keep_loiter_clear(pos, now_s); break;
    case MissionState::Planning: tick_planning(pos, now_s); break;
    case MissionState::Transit: tick_transit(pos, now_s); break;
    case MissionState::Waiting: tick_waiting(now_s); break;
    case MissionState::Met:
    case MissionState::Failsafe: break;  // holding; only a new request moves on
  }
}

}  // namespace rdv::mission
