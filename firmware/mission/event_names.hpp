// mission/event_names.hpp — the names a mission event carries in the vehicle's log, declared once:
// the kinds (the `type` value) and, per payload, each field's key and decimals. The app's log
// writer (app::VehicleApp::log_event) writes with them; the SIL, which reads events.jsonl back,
// uses the same constants, so writer and readers cannot disagree. Header only, with no firmware
// dependency, so that host tools that link no firmware can use it.
// Owns: names and decimals. Never: values, formatting, or anything that allocates.
#pragma once
#include <cstdint>

namespace rdv::mission {

enum class MissionEventType : std::uint8_t {
  RequestReceived,
  RequestRejected,  // validated and refused: cancel with reason
  PlanAccepted,     // the first plan for a request
  PlanFailed,       // no feasible path within the budget
  ProceedSent,
  CancelSent,
  ReplanStarted,
  ReplanAccepted,
  ReplanRejected,  // kept the path being flown
  Arrived,
  Met,
  ModemSilence,
  Failsafe,
  AvoidanceAccepted,  // no feasible re-plan, but a collision-free late one replaced a colliding path
  LoiterMoved,        // the loiter circle moved clear of a tracked obstacle
  LoiterHold,         // no clear circle (coast): holding position instead
  EvadeHold,          // transit: the flown path enters an obstacle's boundary within evade_distance_m
                      // and no path avoids it: holding clear (re-planning goes on)
  EvadeEnd,           // the way ahead is clear again: following the path on
};

// The kind's name: the log line's `type` value.
constexpr const char* to_string(MissionEventType t) {
  switch (t) {
    case MissionEventType::RequestReceived: return "request_received";
    case MissionEventType::RequestRejected: return "request_rejected";
    case MissionEventType::PlanAccepted: return "plan_accepted";
    case MissionEventType::PlanFailed: return "plan_failed";
    case MissionEventType::ProceedSent: return "proceed_sent";
    case MissionEventType::CancelSent: return "cancel_sent";
    case MissionEventType::ReplanStarted: return "replan_started";
    case MissionEventType::ReplanAccepted: return "replan_accepted";
    case MissionEventType::ReplanRejected: return "replan_rejected";
    case MissionEventType::Arrived: return "arrived";
    case MissionEventType::Met: return "rendezvous";
    case MissionEventType::ModemSilence: return "modem_silence";
    case MissionEventType::Failsafe: return "failsafe";
    case MissionEventType::AvoidanceAccepted: return "avoidance_accepted";
    case MissionEventType::LoiterMoved: return "loiter_moved";
    case MissionEventType::LoiterHold: return "loiter_hold";
    case MissionEventType::EvadeHold: return "evade_hold";
    case MissionEventType::EvadeEnd: return "evade_end";
  }
  return "?";
}

// A field's name in the log line, and for a number the fixed-point decimals it is written with
// (0 for integers and names).
struct LogKey {
  const char* name;
  int decimals;
};

// The fields every event carries, in this order, before its payload's.
namespace event_key {
inline constexpr LogKey kType{"type", 0};
inline constexpr LogKey kTime{"t", 3};  // mission time of the tick that emitted it, s
inline constexpr LogKey kRequest{"request", 0};
}  // namespace event_key

// --- each payload's keys (payloads: mission_event.hpp), in log order -------------------------

// AcceptedPath: plan_accepted, replan_accepted, avoidance_accepted
struct AcceptedPathKeys {
  static constexpr LogKey kTf{"tf", 1};
  static constexpr LogKey kCost{"cost", 6};
  static constexpr LogKey kFirstFeasibleEval{"first_feasible_eval", 0};
  static constexpr LogKey kReason{"reason", 0};  // re-plans only
};
// RefusedCandidate: plan_failed, replan_rejected
struct RefusedCandidateKeys {
  static constexpr LogKey kBestTf{"best_tf", 1};
  static constexpr LogKey kBestCost{"best_cost", 6};
};
// ReplanTrigger: replan_started
struct ReplanTriggerKeys {
  static constexpr LogKey kReason{"reason", 0};
  static constexpr LogKey kPathCollision{"path_collision", 4};
  static constexpr LogKey kPathObstacleClearance{"path_obstacle_clearance_m", 1};
  static constexpr LogKey kBound{"bound", 0};                         // bound_violation only
  static constexpr LogKey kPredictedArrival{"predicted_arrival", 1};  // bound_violation late only
};
// CancelCause: cancel_sent, request_rejected
struct CancelCauseKeys {
  static constexpr LogKey kReason{"reason", 0};
};
// ProceedEta: proceed_sent
struct ProceedEtaKeys {
  static constexpr LogKey kEta{"eta", 1};
};
// RequestTime: request_received
struct RequestTimeKeys {
  static constexpr LogKey kTr{"tr", 1};
};
// WindowTime: arrived, rendezvous, failsafe
struct WindowTimeKeys {
  static constexpr LogKey kTMinusTr{"t_minus_tr", 1};
};
// SilenceLength: modem_silence
struct SilenceLengthKeys {
  static constexpr LogKey kSilent{"silent_s", 1};
};
// HoldPlace: loiter_moved, loiter_hold, evade_hold, evade_end
struct HoldPlaceKeys {
  static constexpr LogKey kNorth{"north", 1};
  static constexpr LogKey kEast{"east", 1};
};

}  // namespace rdv::mission
