// sil/sim/faults.hpp — fault injection for the SIL (issue 7, part 3): what can go wrong between
// the world and the firmware, as decorators of the hal/ backends the firmware already reads, so
// the firmware runs unchanged and cannot tell an injected fault from a real one: frames corrupted,
// forged or replayed on the follower's modem; HADCP and sonar dropouts; NaN in sensor values; a
// jump of the navigation estimate. (Channel loss and a halved planner budget are applied to the
// channel and the firmware's configuration by sil/run/world.cpp, a silent leader by the leader's
// script, sil/run/leader_script.hpp.)
// Owns: the fault parameters, the attacker's frames and the count of what the firmware accepted.
// Never: reads the firmware's internals beyond the link counters it is given, draws from any
// random stream but its own (stream::kFaults), or injects anything when no fault is configured.
#pragma once
#include <array>
#include <cstdint>

#include "firmware/comms/link.hpp"
#include "firmware/core/rng.hpp"
#include "hal/interfaces.hpp"

namespace rdv::sil::sim {

namespace stream {
inline constexpr std::uint64_t kFaults = 0x4641554C54530000ULL;  // "FAULTS"
}

// A window of simulated time [start_s, start_s + duration_s); duration < 0: forever.
struct FaultWindow {
  double start_s = -1.0;  // < 0: never
  double duration_s = 0.0;
  bool active(double t_s) const {
    return start_s >= 0.0 && t_s >= start_s && (duration_s < 0.0 || t_s < start_s + duration_s);
  }
  bool configured() const { return start_s >= 0.0 && duration_s != 0.0; }
};

struct FaultParams {
  // --- modem (the runner applies these three to ModemChannelParams) -------------------------
  double modem_loss = 0.0;         // extra independent loss, both directions, 0..0.95
  double burst_rate = 0.0;         // Gilbert-Elliott good -> bad per frame (0: keep the scenario's)
  double burst_mean_frames = 5.0;  // mean burst length (bad -> good = 1 / this); lost in bad: all
  // --- the follower's receiver (FaultyModem) -------------------------------------------------
  double corrupt_probability = 0.0;  // a received frame gets 1..4 random bytes overwritten
  double forged_period_s = 0.0;      // > 0: a forged request every period (wrong key, or no tag)
  double replay_period_s = 0.0;      // > 0: an earlier leader frame, verbatim, every period
  double attack_start_s = 60.0;      // forgeries and replays start then
  // --- the leader ------------------------------------------------------------------------------
  double leader_silent_s = -1.0;  // >= 0: the leader transmits nothing (and hears nothing) from then
  // --- sensors -------------------------------------------------------------------------------
  FaultWindow hadcp_dropout;                   // no HADCP profile reaches the firmware
  FaultWindow sonar_dropout;                   // no sonar scan reaches the firmware
  double nan_probability = 0.0;                // per nav estimate / scan / profile: one value becomes NaN
  double nav_jump_time_s = -1.0;               // >= 0: the navigation estimate jumps by nav_jump_m then
  std::array<double, 2> nav_jump_m{0.0, 0.0};  // north, east
  double nav_jump_duration_s = -1.0;           // < 0: the offset stays; else it is corrected after this long
  // --- the CPU -------------------------------------------------------------------------------
  double planner_budget_scale = 1.0;  // evaluations per scheduler slice x this (0.5: a busier CPU)
  // --- the host ------------------------------------------------------------------------------
  // >= 0: at this simulated time the SIL process stops making progress for host_stall_wall_s of
  // wall-clock time (a wedged vehicle computer or a deadlocked driver). It exists so the
  // campaign's watchdog (--run-timeout) can be tested on any machine speed.
  double host_stall_s = -1.0;
  double host_stall_wall_s = 3600.0;

  bool any() const;
};

// What was injected and what the firmware's link accepted of it.
struct FaultCounters {
  std::uint64_t corrupted = 0;  // frames corrupted on the way in
  std::uint64_t forged_injected = 0;
  std::uint64_t forged_accepted = 0;  // target: 0
  std::uint64_t replayed_injected = 0;
  std::uint64_t replayed_accepted = 0;         // target: 0
  std::uint64_t nan_values = 0;                // sensor values set to NaN
  std::uint64_t hadcp_dropped = 0;             // profiles withheld by the dropout
  std::uint64_t sonar_dropped = 0;             // scans withheld by the dropout
  std::uint64_t leader_frames_suppressed = 0;  // what the silent leader did not send
};

// Shared state of one run's faults: parameters, the random stream, the counters, the time.
class FaultContext {
 public:
  FaultContext(const FaultParams& params, std::uint64_t seed)
      : params_(params), rng_(derive_rng(seed, stream::kFaults)) {}
  const FaultParams& params() const { return params_; }
  FaultCounters& counters() { return counters_; }
  const FaultCounters& counters() const { return counters_; }
  Pcg32& rng() { return rng_; }
  void set_time(hal::TimeUs t_us) { t_us_ = t_us; }
  hal::TimeUs time_us() const { return t_us_; }
  double time_s() const { return static_cast<double>(t_us_) * 1e-6; }

 private:
  FaultParams params_;
  Pcg32 rng_;
  FaultCounters counters_{};
  hal::TimeUs t_us_ = 0;
};

// The follower's modem as the firmware sees it: the real channel's frames, some corrupted, with
// the attacker's frames in between. Which frames the link accepted is read from its counters:
// Link::poll handles each frame before it asks for the next, so the change of
// LinkCounters::received between two receive() calls belongs to the frame returned first.
class FaultyModem final : public hal::Modem {
 public:
  FaultyModem(hal::Modem& inner, FaultContext& ctx, std::uint8_t leader_id, std::uint8_t follower_id)
      : inner_(inner), ctx_(ctx), leader_id_(leader_id), follower_id_(follower_id) {}
  // The follower's link, whose counters tell what was accepted; set before the first frame.
  void watch(const comms::Link* link) { link_ = link; }
  bool receive(hal::ModemFrame& out) override;
  bool transmit(const hal::ModemFrame& frame) override { return inner_.transmit(frame); }
  // After each firmware frame: attributes the last frame handed out, schedules attacks.
  void end_of_frame();

 private:
  enum class Origin : std::uint8_t { None, Channel, Forged, Replayed };
  void settle_previous();
  bool make_forgery(hal::ModemFrame& out);

  hal::Modem& inner_;
  FaultContext& ctx_;
  std::uint8_t leader_id_, follower_id_;
  const comms::Link* link_ = nullptr;
  Origin last_origin_ = Origin::None;
  std::uint32_t received_before_ = 0;
  static constexpr std::size_t kHeard = 32;      // the attacker's recording: the last intact frames
  std::array<hal::ModemFrame, kHeard> heard_{};  // fixed: nothing allocates inside a firmware frame
  std::size_t heard_next_ = 0, heard_count_ = 0;
  hal::ModemFrame last_frame_{};  // the last channel frame, before any corruption
  bool last_intact_ = false;
  double next_forge_s_ = -1.0, next_replay_s_ = -1.0;
  bool forge_pending_ = false, replay_pending_ = false;
  std::uint32_t forge_count_ = 0;
};

class FaultyNavigation final : public hal::Navigation {
 public:
  FaultyNavigation(hal::Navigation& inner, FaultContext& ctx) : inner_(inner), ctx_(ctx) {}
  bool latest(hal::NavEstimate& out) override;

 private:
  hal::Navigation& inner_;
  FaultContext& ctx_;
  hal::TimeUs last_time_us_ = ~hal::TimeUs{0};
  hal::NavEstimate last_{};
};

class FaultySonar final : public hal::Sonar {
 public:
  FaultySonar(hal::Sonar& inner, FaultContext& ctx) : inner_(inner), ctx_(ctx) {}
  bool poll(hal::SonarScan& out) override;

 private:
  hal::Sonar& inner_;
  FaultContext& ctx_;
};

class FaultyHadcp final : public hal::Hadcp {
 public:
  FaultyHadcp(hal::Hadcp& inner, FaultContext& ctx) : inner_(inner), ctx_(ctx) {}
  bool poll(hal::HadcpProfile& out) override;

 private:
  hal::Hadcp& inner_;
  FaultContext& ctx_;
};

}  // namespace rdv::sil::sim
