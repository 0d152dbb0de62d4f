// mission/mission.hpp — the follower's rendezvous state machine (paper Sec. 2, docs/model.md
// "Rendezvous"): loiter until a request; validate it; plan; proceed and fly, or cancel and keep
// loitering; re-plan on the triggers during transit; arrive, wait, meet — with failsafes for
// modem silence and for requests that cannot be met.
// Owns: the mission state, the request being served, what to send, and the mission events.
// Never: allocates, reads the clock (time is an argument), talks to the modem directly (the app
// moves messages between the mission and comms::Link), or flies without an accepted path.
#pragma once
#include <cstdint>

#include "firmware/comms/messages.hpp"
#include "firmware/core/capacity.hpp"
#include "firmware/core/math.hpp"
#include "firmware/core/ring_buffer.hpp"
#include "firmware/core/status.hpp"
#include "firmware/mission/guidance.hpp"
#include "firmware/mission/horizon.hpp"
#include "firmware/mission/mission_event.hpp"
#include "firmware/plan/path_check.hpp"
#include "firmware/plan/planner.hpp"
#include "firmware/world/coast_map.hpp"
#include "firmware/world/current_field.hpp"
#include "firmware/world/obstacle_tracker.hpp"

namespace rdv::mission {

enum class MissionState : std::uint8_t {
  Loiter,    // circling, waiting for a request
  Planning,  // first plan for a request
  Transit,   // flying the accepted path (re-planning on triggers)
  Waiting,   // at the rendezvous point, early: holding
  Met,       // rendezvous achieved (at the point within Tr +- eps)
  Failsafe,  // gave the rendezvous up (modem silence, missed time): holding at a safe point
};
const char* to_string(MissionState s);

// Transit's sub-state: whether a re-plan is in flight, whether the vehicle holds clear of an
// obstacle (the evade hold), and whether the next re-plan is escalated (cold, with the first
// plan's budget) because the last one was rejected. Only the five combinations that occur are
// states. Entering Transit sets Follow. The evade hold's extra state (its hold point, where on the
// path it began, the point last logged, its last check) is in Mission's evade_* members.
enum class TransitMode : std::uint8_t {
  Follow,       // flying the accepted path; the next re-plan is a warm start
  Replan,       // flying it while a re-plan is in flight
  Retry,        // flying it after a rejected re-plan: the next re-plan is cold, with the full budget
  Evade,        // holding clear of an obstacle after a rejected re-plan; the next re-plan is cold
  EvadeReplan,  // holding clear while a re-plan is in flight
};

struct MissionConfig {
  Vec3f loiter_centre_m = Vec3f(500.0f, 500.0f, 30.0f);
  float loiter_radius_m = 150.0f;
  Vec3f volume_min_m = Vec3f(0.0f, 0.0f, 0.0f);
  Vec3f volume_max_m = Vec3f(3500.0f, 3500.0f, 1000.0f);
  float point_clearance_m = 20.0f;       // a rendezvous point closer than this to land is refused
  float arrive_radius_m = 30.0f;         // at the point
  float modem_silence_s = 900.0f;        // no valid frame from the leader for this long: failsafe
  float replan_min_interval_s = 20.0f;   // between non-urgent re-plans
  float check_interval_s = 5.0f;         // how often the flown path is re-checked in the latest world
  std::uint16_t plan_iterations = 100;   // first plan: population x this evaluations
  std::uint16_t replan_iterations = 30;  // warm re-plans: population x this evaluations
  float evade_distance_m = 60.0f;        // evade hold when the flown path enters a boundary this far ahead; < 0: never
  // The receding horizon for long routes (mission/horizon.hpp; needs the planner's route
  // front-end). Its speed is the planner's limits.speed_mps, taken when a plan starts.
  bool horizon = true;
  HorizonConfig horizon_config{};
};

class Mission {
 public:
  Mission(plan::Planner& planner, Guidance& guidance, const world::CoastMap& coast, const world::CurrentField& current,
          const world::ObstacleTracker& tracker)
      : planner_(planner), guidance_(guidance), coast_(coast), current_(current), tracker_(tracker) {}
  Mission(const Mission&) = delete;
  Mission& operator=(const Mission&) = delete;

  Status configure(const MissionConfig& config);

  // A rendezvous request from the leader (already authenticated and de-duplicated by the link).
  void on_request(const comms::RendezvousRequest& request, float now_s);
  // Any valid frame from the leader: the link is alive.
  void on_leader_heard(float now_s) { last_heard_s_ = now_s; }

  // One mission step. `nav` must be a valid estimate; an invalid one keeps the current mode.
  void tick(const hal::NavEstimate& nav, float now_s);

  bool pop_outgoing(comms::Message& out) { return outbox_.pop(out) == Status::Ok; }
  bool pop_event(MissionEvent& out) { return events_.pop(out) == Status::Ok; }

  MissionState state() const { return state_; }
  TransitMode transit_mode() const { return transit_; }  // meaningful in Transit
  bool has_request() const { return has_request_; }
  const comms::RendezvousRequest& request() const { return request_; }
  // The receding horizon: engaged on a route longer than horizon_config.engage_length_m.
  const Horizon& horizon() const { return horizon_; }
  std::uint32_t replans() const { return replans_; }
  std::uint32_t events_dropped() const { return events_.dropped(); }
  plan::ReplanReason last_replan_reason() const { return last_reason_; }

 private:
  template <MissionEventType K>
  void emit(float now_s, const typename PayloadOf<K>::Type& payload);
  void send_cancel(comms::CancelReason reason, const Vec3f& pos, float now_s);
  void send_proceed(const Vec3f& pos, float now_s);
  bool validate(const comms::RendezvousRequest& r, float now_s, comms::CancelReason& why) const;
  plan::PlanProblem problem_from(const Vec3f& pos, float now_s) const;
  plan::WorldView world_view();
  void start_plan(const Vec3f& pos, float now_s, bool warm, std::uint16_t iterations, bool advance = false,
                  bool keep_schedule = false);
  bool engage_horizon(const Vec3f& pos, float now_s);
  void follow_current_path();
  template <MissionEventType K>
  void fly_accepted_path(float now_s);
  void go_loiter(const Vec3f& pos);
  bool move_clear(Vec3f& centre, float radius, float now_s, bool disc) const;
  bool placeable(const Vec3f& centre, float radius) const;
  void keep_loiter_clear(const Vec3f& pos, float now_s);
  bool path_enters_zone(float from_arc_m, float ahead_m, float now_s) const;
  void evade(const Vec3f& pos, float now_s);
  plan::ReplanInputs inputs(float cross_track_m, bool feasible) const;
  // The steps of tick(): the request intake, the link watch, then one handler per state.
  void take_request(const Vec3f& pos, float now_s);
  void watch_link(float now_s);
  void tick_planning(const Vec3f& pos, float now_s);
  void tick_transit(const Vec3f& pos, float now_s);
  void tick_waiting(float now_s);
  // Transit's steps.
  bool finish_replan(const Vec3f& pos, float now_s);
  bool window_closed(const Vec3f& pos, float now_s);
  bool move_off_coast(Vec3f& centre, float radius) const;
  bool arrived(const Vec3f& pos, float now_s);
  void check_path(float now_s);
  void check_bounds(float now_s);
  void replan_on_trigger(const Vec3f& pos, float now_s);
  bool replanning() const { return transit_ == TransitMode::Replan || transit_ == TransitMode::EvadeReplan; }
  bool evading() const { return transit_ == TransitMode::Evade || transit_ == TransitMode::EvadeReplan; }

  plan::Planner& planner_;
  Guidance& guidance_;
  const world::CoastMap& coast_;
  const world::CurrentField& current_;
  const world::ObstacleTracker& tracker_;
  MissionConfig config_{};
  plan::ReplanMonitor monitor_{};
  MissionState state_ = MissionState::Loiter;
  comms::RendezvousRequest request_{};
  comms::RendezvousRequest pending_{};
  bool has_request_ = false;
  bool has_pending_ = false;
  std::uint16_t refused_request_id_ = 0xffffu;  // do not re-plan a request already refused
  std::uint32_t rendezvous_version_ = 0;
  TransitMode transit_ = TransitMode::Follow;
  Vec3f loiter_centre_ = Vec3f::Zero();  // the circle guidance flies while loitering
  bool loiter_holding_ = false;
  float last_loiter_check_s_ = -1e9f;
  Vec3f evade_centre_ = Vec3f::Zero();
  float evade_arc_m_ = 0.0f;              // where on the flown path the hold began
  Vec3f evade_logged_m_ = Vec3f::Zero();  // the hold point last logged
  float last_evade_check_s_ = -1e9f;
  float last_replan_s_ = -1e9f;
  float last_check_s_ = -1e9f;
  float last_heard_s_ = 0.0f;
  bool path_feasible_ = true;
  plan::PathAhead path_bound_{};        // what the last check found broken ahead besides collisions
  float last_check_collision_ = 0.0f;   // collision term of the flown path at the last check
  float last_check_obstacle_m_ = 0.0f;  // its minimum clearance to an obstacle boundary
  std::uint32_t replans_ = 0;
  plan::ReplanReason last_reason_ = plan::ReplanReason::None;
  Horizon horizon_{};
  Leg pending_leg_{};             // the leg the episode in flight plans (flown once accepted)
  bool pending_is_leg_ = false;   // that episode plans a leg
  bool horizon_checked_ = false;  // the first plan's route was looked at (engaged or not)
  world::ObstacleForecast obstacles_[cap::kMaxTracks];
  std::size_t obstacle_count_ = 0;
  plan::TrajectoryHistory path_samples_{};
  RingBuffer<comms::Message, cap::kMissionOutbox> outbox_{};
  RingBuffer<MissionEvent, cap::kMissionEvents> events_{};
  bool configured_ = false;
};

}  // namespace rdv::mission
