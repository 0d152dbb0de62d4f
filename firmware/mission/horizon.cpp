#include "firmware/mission/horizon.hpp"

#include <cmath>

namespace rdv::mission {

namespace {
bool finite(float x) { return std::isfinite(x); }
float horizontal(const Vec3f& a, const Vec3f& b) {
  const float dn = a.x() - b.x(), de = a.y() - b.y();
  return std::sqrt(dn * dn + de * de);
}
}  // namespace

Status Horizon::configure(const HorizonConfig& c) {
  configured_ = false;
  engaged_ = has_leg_ = false;
  const float all[] = {c.engage_length_m, c.leg_length_m, c.advance_remaining_m, c.final_extra_m, c.box_pad_m,
                       c.time_allowance,  c.eps_fraction, c.eps_min_s,           c.margin_s,      c.current_sigma_mps,
                       c.margin_gain,     c.speed_mps,    c.keep_schedule_s};
  for (const float v : all)
    if (!finite(v)) return Status::NotFinite;
  if (!(c.leg_length_m > 0.0f) || !(c.advance_remaining_m > 0.0f) || c.advance_remaining_m >= c.leg_length_m ||
      !(c.engage_length_m >= c.leg_length_m) || c.final_extra_m < 0.0f || c.box_pad_m < 0.0f ||
      c.time_allowance < 0.0f || !(c.eps_fraction > 0.0f) || !(c.eps_min_s > 0.0f) || c.margin_s < 0.0f ||
      c.current_sigma_mps < 0.0f || c.margin_gain < 0.0f || !(c.speed_mps > 0.0f))
    return Status::InvalidArgument;
  config_ = c;
  configured_ = true;
  return Status::Ok;
}

Status Horizon::start(const plan::Route& route, const Vec3f& goal_m, float tr_s, float eps_s) {
  engaged_ = has_leg_ = false;
  if (!configured_) return Status::NotReady;
  if (route.count < 2) return Status::Empty;
  if (!finite(tr_s) || !finite(eps_s) || !finite(route.length_m()) || !finite(route.time_s())) return Status::NotFinite;
  route_ = route;
  goal_m_ = goal_m;
  tr_s_ = tr_s;
  eps_s_ = eps_s;
  engaged_ = route.length_m() > config_.engage_length_m;
  return Status::Ok;
}

float Horizon::project(const Vec3f& pos, float from_along_m) const {
  const float floor_m = from_along_m - 1000.0f;
  float best_d = 1e30f, best_s = from_along_m > 0.0f ? from_along_m : 0.0f;
  for (std::uint16_t k = 0; k + 1 < route_.count; ++k) {
    if (route_.s_m[k + 1] < floor_m) continue;
    const Vec3f& a = route_.vertex_m[k];
    const Vec3f& b = route_.vertex_m[k + 1];
    const float bn = b.x() - a.x(), be = b.y() - a.y();
    const float len2 = bn * bn + be * be;
    float f = len2 > 0.0f ? ((pos.x() - a.x()) * bn + (pos.y() - a.y()) * be) / len2 : 0.0f;
    f = f < 0.0f ? 0.0f : (f > 1.0f ? 1.0f : f);
    const float dn = a.x() + f * bn - pos.x(), de = a.y() + f * be - pos.y();
    const float d = dn * dn + de * de;
    if (d < best_d) {  // strict: the first (earliest) of equal distances
      best_d = d;
      best_s = route_.s_m[k] + f * (route_.s_m[k + 1] - route_.s_m[k]);
    }
  }
  return best_s;
}

float Horizon::time_after(float along_m) const {
  return route_.time_s() - route_.time_at_distance(along_m).value_or(route_.time_s());
}

float Horizon::margin_for(float time_left_s) const {
  const float t = time_left_s > 0.0f ? time_left_s : 0.0f;
  return config_.margin_s + config_.margin_gain * config_.current_sigma_mps / config_.speed_mps * t;
}

// The leg's bookkeeping. Its route time is the connector from the vehicle to its projection at
// V plus the route's time from there to the leg's end; the rest of the route after the leg's end
// takes after_s. The whole arrival must keep margin_for(route time left) before Tr + eps, so the
// leg may take at most latest_s. The leg's window is centred on its route time (x (1 +
// time_allowance)): a path at the route's pace, not stretched to fill the slack (the slack is
// absorbed at the point). Its eps is eps_fraction of that time, cut so the window's late end
// stays within latest_s, but never below eps_min_s (behind: the route's pace is the best there is).
// Keeping the schedule (a non-urgent re-plan of the flown leg): the late end is cut to
// keep_schedule_s after the later of the flown plan's arrival and the route's pace, and the
// window re-centred between its early end and that (Eq. 12 stays symmetric about the problem's
// Tr).
Result<Leg> Horizon::leg_from(const Vec3f& pos, float now_s, bool advance, bool keep_schedule) const {
  if (!engaged_) return Status::NotReady;
  if (!finite(pos.x()) || !finite(pos.y()) || !finite(pos.z()) || !finite(now_s)) return Status::NotFinite;
  Leg leg;
  const float from = has_leg_ ? leg_.start_along_m : 0.0f;
  leg.start_along_m = project(pos, from);
  const float length = route_.length_m();
  const bool keep = has_leg_ && !advance && leg_.end_along_m > leg.start_along_m;
  if (keep) {
    leg.end_along_m = leg_.end_along_m;
    leg.final = leg_.final;
  } else if (length - leg.start_along_m <= config_.leg_length_m + config_.final_extra_m) {
    leg.end_along_m = length;
    leg.final = true;
  } else {
    leg.end_along_m = leg.start_along_m + config_.leg_length_m;
  }
  leg.goal_m = leg.final ? goal_m_ : route_.at_distance(leg.end_along_m).value_or(goal_m_);
  const Vec3f on_route = route_.at_distance(leg.start_along_m).value_or(pos);
  const float connector_s = horizontal(pos, on_route) / config_.speed_mps;
  leg.route_time_s = connector_s + route_.time_at_distance(leg.end_along_m).value_or(0.0f) -
                     route_.time_at_distance(leg.start_along_m).value_or(0.0f);
  if (leg.route_time_s < 1.0f) leg.route_time_s = 1.0f;
  leg.after_s = time_after(leg.end_along_m);
  leg.margin_s = margin_for(leg.route_time_s + leg.after_s);
  leg.latest_s = tr_s_ + eps_s_ - leg.margin_s - now_s - leg.after_s;
  leg.time_to_go_s = leg.route_time_s * (1.0f + config_.time_allowance);
  float eps = config_.eps_fraction * leg.route_time_s;
  if (eps < config_.eps_min_s) eps = config_.eps_min_s;
  const float room = leg.latest_s - leg.time_to_go_s;
  if (eps > room) eps = room;
  leg.behind = eps < config_.eps_min_s;
  if (leg.behind) eps = config_.eps_min_s;
  leg.eps_s = eps;
  if (keep && keep_schedule && config_.keep_schedule_s >= 0.0f && leg_.committed_end_s >= 0.0f) {
    leg.committed_end_s = leg_.committed_end_s;
    const float planned = leg_.committed_end_s - now_s;
    const float pace = planned > leg.time_to_go_s ? planned : leg.time_to_go_s;
    const float late = pace + config_.keep_schedule_s;
    const float early = leg.time_to_go_s - leg.eps_s;
    if (leg.time_to_go_s + leg.eps_s > late) {  // late > early: eps > 0, keep_schedule_s >= 0
      leg.time_to_go_s = 0.5f * (early + late);
      leg.eps_s = 0.5f * (late - early);
      leg.kept_schedule = true;
    }
  }
  return leg;
}

plan::PlanProblem Horizon::problem(const Leg& leg, const Vec3f& pos, float now_s, const Vec3f& vol_min,
                                   const Vec3f& vol_max) const {
  plan::PlanProblem p;
  p.start_m = pos;
  p.goal_m = leg.goal_m;
  p.t0_s = now_s;
  p.time_to_go_s = leg.time_to_go_s;
  p.eps_s = leg.eps_s;
  // The search volume: the box of the vehicle, the leg's end and the route's vertices between,
  // padded by box_pad_m, inside the operating volume (depth: the operating volume's).
  Vec3f lo = pos, hi = pos;
  const auto grow = [&](const Vec3f& q) {
    for (int a = 0; a < 2; ++a) {
      lo[a] = q[a] < lo[a] ? q[a] : lo[a];
      hi[a] = q[a] > hi[a] ? q[a] : hi[a];
    }
  };
  grow(leg.goal_m);
  for (std::uint16_t k = 0; k < route_.count; ++k)
    if (route_.s_m[k] > leg.start_along_m && route_.s_m[k] < leg.end_along_m) grow(route_.vertex_m[k]);
  for (int a = 0; a < 2; ++a) {
    const float l = lo[a] - config_.box_pad_m, h = hi[a] + config_.box_pad_m;
    p.volume_min_m[a] = l > vol_min[a] ? l : vol_min[a];
    p.volume_max_m[a] = h < vol_max[a] ? h : vol_max[a];
  }
  p.volume_min_m.z() = vol_min.z();
  p.volume_max_m.z() = vol_max.z();
  return p;
}

bool Horizon::should_advance(const Vec3f& pos) const {
  if (!engaged_ || !has_leg_ || leg_.final) return false;
  return leg_.end_along_m - project(pos, leg_.start_along_m) < config_.advance_remaining_m;
}

}  // namespace rdv::mission
