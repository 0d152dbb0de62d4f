// comms/messages.hpp — the mission messages between leader and follower (paper Sec. 2, with the
// imperfect link of docs/model.md "Rendezvous"), as plain structs with units in their names, and the
// quantisation of every field on the wire. Owns: the catalogue and the ranges/resolutions.
// Never: allocates, reads a clock, or knows about frames, CRCs or retries (frame_codec, link).
#pragma once
#include <cstdint>

namespace rdv::comms {

// 4 bits on the wire; 0 and 6..15 are not assigned (a decoder rejects them).
enum class MessageType : std::uint8_t {
  RendezvousRequest = 1,  // leader -> follower: meet me here, then
  Proceed = 2,            // follower -> leader: a feasible plan exists, I am coming
  Cancel = 3,             // follower -> leader: I cannot meet this request, and why
  Ack = 4,                // either way: I have the frame with this counter (stop resending)
  LeaderStatus = 5,       // leader heartbeat: where it is now (proves the link is alive)
};
inline constexpr std::uint8_t kMaxMessageType = 5;

// 4 bits on the wire; 0 ("unset") and 9..15 are rejected, so a zeroed payload never decodes as
// a meaningful cancel.
enum class CancelReason : std::uint8_t {
  NoFeasiblePath = 1,      // the planner found no path meeting Eq. 12 within its budget
  PointOnLand = 2,         // the rendezvous point is inside the coast no-go zone
  PointOutsideVolume = 3,  // the point is outside the operating volume or the map
  RendezvousTimePast = 4,  // Tr is already behind the mission clock (Tr + eps < now)
  ModemTimeout = 5,        // the leader went silent; the follower gives the rendezvous up
  Other = 6,
  UnreachableInTime = 7,  // the route front-end's earliest arrival is after Tr + eps (beyond its
                          // 3 % tolerance, confirmed at the cost's margin): no path can be in time
  PointUnreachable = 8,   // the rendezvous point's water is not connected to the follower's
};
inline constexpr std::uint8_t kMaxCancelReason = 8;

// Positions are in the local NED frame of the map (metres); times are mission time in seconds
// (the shared mission clock both vehicles were synchronised to before the dive).
struct RendezvousRequest {
  std::uint16_t request_id = 0;  // 0..4095; the leader changes it when the rendezvous changes
  double north_m = 0.0;          // rendezvous point Xf
  double east_m = 0.0;
  double depth_m = 0.0;
  float leader_course_rad = 0.0f;  // course over ground, 0 = north, towards east positive
  float leader_speed_mps = 0.0f;
  double rendezvous_time_s = 0.0;  // Tr (Eq. 8), mission time
  double tolerance_s = 0.0;        // eps (Eq. 12)
};

struct Proceed {
  std::uint16_t request_id = 0;   // the request this answers
  double eta_s = 0.0;             // predicted arrival, mission time (plan start + tf)
  double planned_tf_s = 0.0;      // the plan's travel time tf (Eq. 8)
  double follower_north_m = 0.0;  // where the follower was when it planned
  double follower_east_m = 0.0;
  double follower_depth_m = 0.0;
};

struct Cancel {
  std::uint16_t request_id = 0;
  CancelReason reason = CancelReason::Other;
  double follower_north_m = 0.0;
  double follower_east_m = 0.0;
  double follower_depth_m = 0.0;
};

struct Ack {
  std::uint32_t acked_counter = 0;  // the frame counter being acknowledged
};

struct LeaderStatus {
  double north_m = 0.0;
  double east_m = 0.0;
  double depth_m = 0.0;
  float course_rad = 0.0f;
  float speed_mps = 0.0f;
  double fix_time_s = 0.0;  // mission time of this position
};

// One message of any type. A plain struct rather than a union or std::variant: trivially
// copyable, no inactive-member reads, no exception paths; only the member named by `type` counts.
struct Message {
  MessageType type = MessageType::Ack;
  RendezvousRequest request{};
  Proceed proceed{};
  Cancel cancel{};
  Ack ack{};
  LeaderStatus leader_status{};

  static Message of(const RendezvousRequest& m) {
    Message x;
    x.type = MessageType::RendezvousRequest;
    x.request = m;
    return x;
  }
  static Message of(const Proceed& m) {
    Message x;
    x.type = MessageType::Proceed;
    x.proceed = m;
    return x;
  }
  static Message of(const Cancel& m) {
    Message x;
    x.type = MessageType::Cancel;
    x.cancel = m;
    return x;
  }
  static Message of(const Ack& m) {
    Message x;
    x.type = MessageType::Ack;
    x.ack = m;
    return x;
  }
  static Message of(const LeaderStatus& m) {
    Message x;
    x.type = MessageType::LeaderStatus;
    x.leader_status = m;
    return x;
  }
};

// Frames of these types are acknowledged and resent until acknowledged (when unicast).
constexpr bool needs_ack(MessageType t) {
  return t == MessageType::RendezvousRequest || t == MessageType::Proceed || t == MessageType::Cancel;
}

constexpr const char* to_string(MessageType t) {
  switch (t) {
    case MessageType::RendezvousRequest: return "rendezvous_request";
    case MessageType::Proceed: return "proceed";
    case MessageType::Cancel: return "cancel";
    case MessageType::Ack: return "ack";
    case MessageType::LeaderStatus: return "leader_status";
  }
  return "unknown";
}

constexpr const char* to_string(CancelReason r) {
  switch (r) {
    case CancelReason::NoFeasiblePath: return "no_feasible_path";
    case CancelReason::PointOnLand: return "point_on_land";
    case CancelReason::PointOutsideVolume: return "point_outside_volume";
    case CancelReason::RendezvousTimePast: return "rendezvous_time_past";
    case CancelReason::ModemTimeout: return "modem_timeout";
    case CancelReason::Other: return "other";
    case CancelReason::UnreachableInTime: return "unreachable_in_time";
    case CancelReason::PointUnreachable: return "point_unreachable";
  }
  return "unknown";
}

// --- wire quantisation -------------------------------------------------------------------------
// A linear quantity: code = round(value * scale), value = code / scale, code in [min, max] and
// stored in `bits` bits (two's complement when signed). Scales are integers so encoding is one
// exact-rounded IEEE multiply and decoding one division: bit-identical on every target.
struct Quantity {
  std::uint8_t bits;
  bool is_signed;
  double scale;  // codes per unit; resolution = 1 / scale
  std::int64_t min_code;
  std::int64_t max_code;
  constexpr double resolution() const { return 1.0 / scale; }
  constexpr double min_value() const { return static_cast<double>(min_code) / scale; }
  constexpr double max_value() const { return static_cast<double>(max_code) / scale; }
};

// North/east: 0.125 m over [-65536, +65535.875] m (a 35 km map fits with room either side).
inline constexpr Quantity kPositionQ{20, true, 8.0, -524288, 524287};
// Depth: 0.125 m over [0, 1000] m (the operating volume's depth); codes 8001..8191 invalid.
inline constexpr Quantity kDepthQ{13, false, 8.0, 0, 8000};
// Speed: 0.01 m/s over [0, 10] m/s; codes 1001..1023 invalid.
inline constexpr Quantity kSpeedQ{10, false, 100.0, 0, 1000};
// Mission time: 0.5 s over [0, 2097151.5] s (24 days); eps is minutes, 0.5 s is noise.
inline constexpr Quantity kMissionTimeQ{22, false, 2.0, 0, (std::int64_t{1} << 22) - 1};
// Rendezvous tolerance eps: 1 s over [0, 2047] s (scenario 4 uses 300 s).
inline constexpr Quantity kToleranceQ{11, false, 1.0, 0, (std::int64_t{1} << 11) - 1};
// A duration (planned tf): 0.5 s over [0, 524287.5] s.
inline constexpr Quantity kDurationQ{20, false, 2.0, 0, (std::int64_t{1} << 20) - 1};

// Angles: 12 bits per turn (2 pi / 4096 = 0.0879 deg). Any finite angle in [-2 pi, 2 pi] (the
// bound rounded to float) is accepted: a direction, so reducing it modulo one turn loses
// nothing. Decoded into (-pi, pi].
inline constexpr std::uint8_t kAngleBits = 12;
inline constexpr std::uint8_t kRequestIdBits = 12;
inline constexpr std::uint16_t kMaxRequestId = (1u << kRequestIdBits) - 1;
inline constexpr std::uint8_t kCancelReasonBits = 4;
inline constexpr std::uint8_t kAckCounterBits = 32;

}  // namespace rdv::comms
