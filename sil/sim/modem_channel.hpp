// sil/sim/modem_channel.hpp — the acoustic link between the leader and the follower: propagation
// delay (range / sound speed) plus airtime (bits / bitrate), half duplex, loss that rises with
// range and frame size (LSTS DUNE's acoustic modem simulator), extra and burst (Gilbert-Elliott)
// loss, and independent bit errors. Every frame leaves a record. Model and sources: docs/sil.md.
// Host-only. Never: read a clock (time is passed in), or draw outside its two Pcg32 streams.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "firmware/core/ring_buffer.hpp"
#include "firmware/core/rng.hpp"
#include "hal/types.hpp"
#include "sil/sim/truth.hpp"

namespace rdv::sil::sim {

enum class Endpoint : std::uint8_t { Leader = 0, Follower = 1 };
const char* to_string(Endpoint e);

struct ModemChannelParams {
  double sound_speed_mps = 1500.0;  // nominal sea-water sound speed (docs/model.md)
  double bitrate_bps = 80.0;        // WHOI Micro-Modem rate 0 (FH-FSK): 32 bytes in 3.2 s
  int overhead_bits = 0;            // added to 8 * length for the airtime (preamble, header)
  // DUNE (src/Simulators/AcousticModem/SimulatedDriver.hpp, deliverySucceeds):
  //   P = exp(-d^2 / (2 range_sigma^2)) * exp(-n^2 / (2 size_sigma^2)), and 0 beyond max_range.
  // DUNE's defaults are 750 m, 200 bytes and 3000 m, for its short-range modems; a rate-0
  // FH-FSK link reaches several km, so the defaults here are wider (DUNE's via dune_defaults()).
  double range_sigma_m = 3000.0;
  double size_sigma_bytes = 200.0;
  double max_range_m = 6000.0;
  double extra_loss_probability = 0.0;  // independent of everything else (scenario knob)
  // Gilbert-Elliott burst loss, one two-state Markov chain per direction, stepped once per
  // frame sent in that direction: Good -> Bad with p_good_to_bad, Bad -> Good with p_bad_to_good;
  // a frame is lost with loss_in_good / loss_in_bad by the state it is sent in.
  double p_good_to_bad = 0.01;
  double p_bad_to_good = 0.3;
  double loss_in_good = 0.0;
  double loss_in_bad = 0.8;
  double bit_error_rate = 1e-5;  // independent flips of delivered bits

  static ModemChannelParams dune_defaults();
  // A link that loses nothing and flips nothing (delay and half duplex only), for tests.
  static ModemChannelParams ideal();
};

enum class FrameFate : std::uint8_t { InFlight, Delivered, Lost };
enum class LossReason : std::uint8_t {
  None,
  OutOfRange,    // beyond max_range_m: never heard
  RangeAndSize,  // the DUNE delivery draw failed
  Burst,         // Gilbert-Elliott chain lost it
  Extra,         // extra_loss_probability
  HalfDuplex,    // the receiver was transmitting while the frame arrived
};
const char* to_string(LossReason r);
const char* to_string(FrameFate f);

struct FrameRecord {
  std::uint32_t id = 0;  // send order, from 1
  Endpoint from = Endpoint::Leader;
  Endpoint to = Endpoint::Follower;
  hal::TimeUs send_us = 0;
  hal::TimeUs rx_start_us = 0;  // first bit at the receiver: send + range / c
  hal::TimeUs arrival_us = 0;   // last bit: rx_start + airtime (when delivered, if delivered)
  std::uint8_t length = 0;
  double range_m = 0.0;          // between the endpoints at send time (3-D)
  double p_delivery = 0.0;       // DUNE's range-and-size probability
  bool burst_bad_state = false;  // the Gilbert-Elliott state the frame was sent in
  FrameFate fate = FrameFate::InFlight;
  LossReason reason = LossReason::None;
  std::uint16_t bit_flips = 0;  // flips applied (delivered frames only)
};

struct ModemChannelStats {
  std::uint64_t sent = 0;
  std::uint64_t delivered = 0;
  std::uint64_t lost = 0;
  std::uint64_t lost_by_reason[6] = {};  // indexed by LossReason
  std::uint64_t busy_refusals = 0;       // transmit() refused: endpoint transmitting or receiving
  std::uint64_t invalid_refusals = 0;    // transmit() refused: length 0 or > kModemFrameBytes, time back
  std::uint64_t frames_with_bit_errors = 0;
  std::uint64_t bit_flips = 0;
  std::uint64_t rx_queue_dropped = 0;  // delivered frames pushed out of a full receive queue
  std::uint64_t events_dropped = 0;    // settled records pushed out of a full event queue
};

// The calls the firmware reaches through hal::Modem (transmit, receive) do not allocate in
// steady state: queues are fixed rings and the record list is reserved for kReservedRecords
// frames at construction (beyond that it grows).
class ModemChannel {
 public:
  static constexpr std::size_t kRxQueueFrames = 16;  // per endpoint, like a modem's buffer
  static constexpr std::size_t kEventQueue = 256;    // settled records waiting for pop_event
  static constexpr std::size_t kReservedRecords = 8192;

  // Throws std::invalid_argument on bad parameters. Streams: derive_rng(seed,
  // stream::kModemLeaderToFollower) and derive_rng(seed, stream::kModemFollowerToLeader).
  ModemChannel(const ModemChannelParams& params, std::uint64_t seed);

  // Where each endpoint is now (NED, m); transmit() uses the positions at the send time.
  void set_position(Endpoint e, const Eigen::Vector3d& position_m);
  const Eigen::Vector3d& position(Endpoint e) const { return position_[index(e)]; }

  // Sends frame.bytes[0..length) from `from` to the other endpoint at now_us. Returns false,
  // and sends nothing, when `from` is busy (transmitting, or receiving a frame it will hear),
  // the length is 0 or above hal::kModemFrameBytes, or now_us is before the last call's time.
  // Every random draw of the frame happens here, in a fixed order, so outcomes depend only on
  // the seed and the sequence of frames, not on how often the caller polls.
  bool transmit(Endpoint from, const hal::ModemFrame& frame, hal::TimeUs now_us);

  // Pops the next frame delivered to `to` by now_us (arrival order); frame.time_us = arrival.
  // At most kRxQueueFrames wait per endpoint; older ones are dropped and counted.
  bool receive(Endpoint to, hal::TimeUs now_us, hal::ModemFrame& out);

  // Settles every frame whose arrival time is <= now_us (delivered or lost). transmit and
  // receive call it; the SIL may call it every frame to get events promptly.
  void advance(hal::TimeUs now_us);

  // Pops the next settled frame record (settling order) — the SIL prints "message lost" here.
  bool pop_event(FrameRecord& out);

  bool transmitting(Endpoint e, hal::TimeUs now_us) const;
  bool receiving(Endpoint e, hal::TimeUs now_us) const;
  bool busy(Endpoint e, hal::TimeUs now_us) const { return transmitting(e, now_us) || receiving(e, now_us); }

  // Airtime of a frame of `length` bytes, and the DUNE delivery probability (no randomness).
  double airtime_s(std::size_t length) const;
  double delivery_probability(double range_m, std::size_t length) const;
  // Stationary Gilbert-Elliott loss: pi_bad * loss_in_bad + (1 - pi_bad) * loss_in_good.
  double burst_stationary_loss() const;

  const std::vector<FrameRecord>& records() const { return records_; }  // every frame, send order
  const ModemChannelStats& stats() const { return stats_; }
  const ModemChannelParams& params() const { return params_; }

 private:
  struct InFlight {
    std::uint32_t record = 0;  // index into records_
    hal::ModemFrame frame{};   // with bit errors applied
    bool hearable = false;     // passed every random loss check (still subject to half duplex)
  };
  struct Interval {
    hal::TimeUs start_us, end_us;
  };
  static int index(Endpoint e) { return static_cast<int>(e); }
  static Endpoint other(Endpoint e) { return e == Endpoint::Leader ? Endpoint::Follower : Endpoint::Leader; }
  bool overlaps_tx(Endpoint e, hal::TimeUs a_us, hal::TimeUs b_us) const;
  void prune_tx_history();

  ModemChannelParams params_;
  Pcg32 rng_[2];                        // by sender
  bool burst_bad_[2] = {false, false};  // Gilbert-Elliott state by sender
  Eigen::Vector3d position_[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::vector<Interval> tx_[2];                        // recent transmissions by endpoint
  std::vector<InFlight> in_flight_;                    // kept sorted by (arrival, id)
  RingBuffer<hal::ModemFrame, kRxQueueFrames> rx_[2];  // delivered, waiting for receive()
  RingBuffer<FrameRecord, kEventQueue> events_;
  std::vector<FrameRecord> records_;
  ModemChannelStats stats_{};
  hal::TimeUs last_us_ = 0;
};

}  // namespace rdv::sil::sim
