// mission/mission_event.hpp — what the mission reports: one event kind per thing that happened,
// each with typed fields (a payload per group of kinds with the same fields), in a tagged union
// that stays trivially copyable (events travel through a ring buffer by value). Their names in
// the log (kinds, keys, decimals) are declared in mission/event_names.hpp.
// Owns: the payloads and the kind -> payload table (PayloadOf). Never: allocates, formats text,
// or reads a payload other than the one its kind names (visit_payload is the only reader).
#pragma once
#include <cstdint>
#include <type_traits>

#include "firmware/comms/messages.hpp"
#include "firmware/mission/event_names.hpp"
#include "firmware/plan/path_check.hpp"
#include "firmware/plan/planner.hpp"

namespace rdv::mission {

// plan_accepted, replan_accepted, avoidance_accepted: the path now flown.
struct AcceptedPath {
  float tf_s;
  float cost;
  std::uint32_t first_feasible_eval;  // planner evaluation at which the episode first was feasible
  plan::ReplanReason reason;          // why the re-plan was made; None for the first plan (not logged)
  using Keys = AcceptedPathKeys;
};

// plan_failed, replan_rejected: the episode's best candidate, which was not feasible.
struct RefusedCandidate {
  float best_tf_s;
  float best_cost;
  using Keys = RefusedCandidateKeys;
};

// replan_started: the trigger and what the last check of the flown path said.
struct ReplanTrigger {
  plan::ReplanReason reason;
  float path_collision;             // collision term at the last check; -1: flagged by the look-ahead
  float path_obstacle_clearance_m;  // its minimum clearance to an obstacle boundary
  plan::PathBound bound;            // bound_violation: what the path ahead breaks
  float predicted_arrival_s;        // bound_violation late: when the path ahead arrives
  using Keys = ReplanTriggerKeys;
};

// cancel_sent, request_rejected.
struct CancelCause {
  comms::CancelReason reason;
  using Keys = CancelCauseKeys;
};

// proceed_sent: the ETA sent to the leader (plan start + tf), mission time.
struct ProceedEta {
  float eta_s;
  using Keys = ProceedEtaKeys;
};

// request_received: the requested rendezvous time Tr.
struct RequestTime {
  float tr_s;
  using Keys = RequestTimeKeys;
};

// arrived, rendezvous, failsafe: when, relative to Tr.
struct WindowTime {
  float t_minus_tr_s;
  using Keys = WindowTimeKeys;
};

// modem_silence: how long nothing valid was heard from the leader.
struct SilenceLength {
  float silent_s;
  using Keys = SilenceLengthKeys;
};

// loiter_moved, loiter_hold, evade_hold, evade_end: the new circle centre or hold point (or
// where the path is taken up again).
struct HoldPlace {
  float north_m;
  float east_m;
  using Keys = HoldPlaceKeys;
};

// The kind -> payload table (the only one).
template <MissionEventType K>
struct PayloadOf;
#define RDV_EVENT_PAYLOAD(kind, payload)     \
  template <>                                \
  struct PayloadOf<MissionEventType::kind> { \
    using Type = payload;                    \
  }
RDV_EVENT_PAYLOAD(RequestReceived, RequestTime);
RDV_EVENT_PAYLOAD(RequestRejected, CancelCause);
RDV_EVENT_PAYLOAD(PlanAccepted, AcceptedPath);
RDV_EVENT_PAYLOAD(PlanFailed, RefusedCandidate);
RDV_EVENT_PAYLOAD(ProceedSent, ProceedEta);
RDV_EVENT_PAYLOAD(CancelSent, CancelCause);
RDV_EVENT_PAYLOAD(ReplanStarted, ReplanTrigger);
RDV_EVENT_PAYLOAD(ReplanAccepted, AcceptedPath);
RDV_EVENT_PAYLOAD(ReplanRejected, RefusedCandidate);
RDV_EVENT_PAYLOAD(Arrived, WindowTime);
RDV_EVENT_PAYLOAD(Met, WindowTime);
RDV_EVENT_PAYLOAD(ModemSilence, SilenceLength);
RDV_EVENT_PAYLOAD(Failsafe, WindowTime);
RDV_EVENT_PAYLOAD(AvoidanceAccepted, AcceptedPath);
RDV_EVENT_PAYLOAD(LoiterMoved, HoldPlace);
RDV_EVENT_PAYLOAD(LoiterHold, HoldPlace);
RDV_EVENT_PAYLOAD(EvadeHold, HoldPlace);
RDV_EVENT_PAYLOAD(EvadeEnd, HoldPlace);
#undef RDV_EVENT_PAYLOAD

// An event: the kind (the union's tag), when, for which request, and the kind's payload. Built
// only by make<K>(), so the payload is always the one PayloadOf<K> names; read only through
// visit_payload, which hands over that same payload.
class MissionEvent {
 public:
  MissionEvent() = default;

  template <MissionEventType K>
  static MissionEvent make(float time_s, std::uint16_t request_id, const typename PayloadOf<K>::Type& payload) {
    MissionEvent e;
    e.type_ = K;
    e.time_s_ = time_s;
    e.request_id_ = request_id;
    slot<typename PayloadOf<K>::Type>(e.data_) = payload;
    return e;
  }

  MissionEventType type() const { return type_; }
  float time_s() const { return time_s_; }
  std::uint16_t request_id() const { return request_id_; }

  template <class F>
  friend void visit_payload(const MissionEvent& e, F&& f);

 private:
  union Payload {
    RequestTime request;  // first member: a default event holds a zero RequestTime
    AcceptedPath accepted;
    RefusedCandidate refused;
    ReplanTrigger trigger;
    CancelCause cancel;
    ProceedEta proceed;
    WindowTime window;
    SilenceLength silence;
    HoldPlace place;
  };

  // The union member that holds a payload of type P, const if `d` is (a wrong pairing does not
  // compile: the member must be a P).
  template <class P, class U>
  static std::conditional_t<std::is_const_v<U>, const P&, P&> slot(U& d) {
    if constexpr (std::is_same_v<P, RequestTime>)
      return d.request;
    else if constexpr (std::is_same_v<P, AcceptedPath>)
      return d.accepted;
    else if constexpr (std::is_same_v<P, RefusedCandidate>)
      return d.refused;
    else if constexpr (std::is_same_v<P, ReplanTrigger>)
      return d.trigger;
    else if constexpr (std::is_same_v<P, CancelCause>)
      return d.cancel;
    else if constexpr (std::is_same_v<P, ProceedEta>)
      return d.proceed;
    else if constexpr (std::is_same_v<P, WindowTime>)
      return d.window;
    else if constexpr (std::is_same_v<P, SilenceLength>)
      return d.silence;
    else
      return d.place;
  }

  MissionEventType type_ = MissionEventType::RequestReceived;
  float time_s_ = 0.0f;
  std::uint16_t request_id_ = 0;
  Payload data_{};
};
static_assert(std::is_trivially_copyable_v<MissionEvent>, "events are copied through a ring buffer by value");

// Calls f(payload) with the payload of e's kind (PayloadOf<kind>::Type). Every kind is listed, so
// a kind added without a case is a -Wswitch warning.
template <class F>
void visit_payload(const MissionEvent& e, F&& f) {
#define RDV_VISIT(kind) \
  case MissionEventType::kind: f(MissionEvent::slot<PayloadOf<MissionEventType::kind>::Type>(e.data_)); return
  switch (e.type_) {
    RDV_VISIT(RequestReceived);
    RDV_VISIT(RequestRejected);
    RDV_VISIT(PlanAccepted);
    RDV_VISIT(PlanFailed);
    RDV_VISIT(ProceedSent);
    RDV_VISIT(CancelSent);
    RDV_VISIT(ReplanStarted);
    RDV_VISIT(ReplanAccepted);
    RDV_VISIT(ReplanRejected);
    RDV_VISIT(Arrived);
    RDV_VISIT(Met);
    RDV_VISIT(ModemSilence);
    RDV_VISIT(Failsafe);
    RDV_VISIT(AvoidanceAccepted);
    RDV_VISIT(LoiterMoved);
    RDV_VISIT(LoiterHold);
    RDV_VISIT(EvadeHold);
    RDV_VISIT(EvadeEnd);
  }
#undef RDV_VISIT
}

}  // namespace rdv::mission
