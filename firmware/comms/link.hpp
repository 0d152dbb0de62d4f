// comms/link.hpp — the link layer between the mission logic and hal::Modem: counters, retries
// until acknowledged, acknowledgements, duplicate/stale suppression, counted rejections.
// Owns: fixed tx/ack/rx queues (core/capacity.hpp), per-peer replay windows, link counters.
// Never: allocates, blocks, reads a clock (mission time comes in as an argument), or delivers
// a frame that failed a check, a duplicate, or a frame older than the replay window.
#pragma once
#include <cstddef>
#include <cstdint>

#include "firmware/comms/frame_codec.hpp"
#include "firmware/comms/messages.hpp"
#include "firmware/core/capacity.hpp"
#include "firmware/core/ring_buffer.hpp"
#include "firmware/core/status.hpp"
#include "hal/interfaces.hpp"

namespace rdv::comms {

// The MAC hook for issue 7 (SipHash-2-4 or AES-CMAC truncated to 64 bits): computes the tag
// over bytes [0, kMacCoveredBytes) of an encoded frame. Without one, tags are sent as zero and
// a received non-zero tag is rejected as BadTag.
class FrameAuthenticator {
 public:
  virtual std::uint64_t tag(const std::uint8_t* bytes, std::size_t length) = 0;

 protected:
  ~FrameAuthenticator() = default;
};

struct LinkConfig {
  std::uint8_t own_id = 1;  // 0..254 (255 is broadcast)
  // Time from handing a reliable frame to the modem until it is sent again. Must exceed the
  // round trip: 2 x (airtime ~3 s + range / 1500 m/s) + the peer's turnaround; 20 s covers
  // about 5 km of range at 80 bit/s.
  hal::TimeUs retry_interval_us = 20'000'000;
  std::uint8_t max_retries = 5;    // retransmissions after the first, then give up
  std::uint32_t first_counter = 1; // issue 7 restores this from MissionData (never reused)
  FrameAuthenticator* authenticator = nullptr;
};

// Counters since configure(). `rejected` is indexed by FrameError.
struct LinkCounters {
  std::uint32_t sent = 0;              // frames handed to the modem the first time (incl. acks)
  std::uint32_t retried = 0;           // retransmissions of unacknowledged frames
  std::uint32_t acked = 0;             // reliable frames acknowledged by their destination
  std::uint32_t given_up = 0;          // reliable frames dropped after max_retries
  std::uint32_t acks_sent = 0;         // acknowledgements handed to the modem (part of `sent`)
  std::uint32_t busy = 0;              // transmit() refused (half duplex): frame kept for later
  std::uint32_t tx_queue_full = 0;     // send() refused for lack of a slot
  std::uint32_t ack_queue_full = 0;    // an ack not queued (the peer's retry will ask again)
  std::uint32_t received = 0;          // frames accepted (delivered messages and acks)
  std::uint32_t rejected[kFrameErrorCount] = {};
  std::uint32_t duplicates = 0;        // counter already seen from that source
  std::uint32_t stale = 0;             // counter older than the replay window
  std::uint32_t not_for_us = 0;        // another destination, or our own source id
  std::uint32_t unmatched_acks = 0;    // an ack for nothing we wait on (late or foreign)
  std::uint32_t rx_queue_full = 0;     // accepted frame not deliverable: dropped, not acked
  std::uint32_t peer_table_full = 0;   // a source beyond kMaxLinkPeers
  std::uint32_t counter_exhausted = 0; // send() refused: the 32-bit counter is used up
  std::uint32_t rejected_total() const {
    std::uint32_t n = 0;
    for (std::uint32_t r : rejected) n += r;
    return n;
  }
};

struct ReceivedMessage {
  FrameHeader header{};  // source, counter (monotonic per source: orders messages), ...
  Message message{};
  hal::TimeUs time_us = 0;  // reception time reported by the modem
};

// The end of a reliable send: delivered (acknowledged) or given up.
struct SendOutcome {
  std::uint32_t counter = 0;
  MessageType type = MessageType::Ack;
  std::uint8_t destination_id = 0;
  bool delivered = false;
  std::uint16_t transmissions = 0;
};

// Frames older than this many counters behind the newest from a source are stale. Inside the
// window an unseen counter is accepted: a resent frame may carry an older counter than an ack
// the same sender sent after it.
inline constexpr std::uint32_t kReplayWindow = 32;

class Link {
 public:
  explicit Link(hal::Modem& modem) : modem_(modem) {}
  Link(const Link&) = delete;
  Link& operator=(const Link&) = delete;

  // Resets queues, peers and counters. InvalidArgument for own_id 255, a zero retry interval
  // or a zero first counter.
  [[nodiscard]] Status configure(const LinkConfig& config);

  // Queues a message for `destination_id` (kBroadcastId: sent once, never acknowledged).
  // Request/Proceed/Cancel to a unicast id are resent until acknowledged. Returns the frame
  // counter, or: NotReady, InvalidArgument (Ack type, own id as destination), OutOfRange /
  // NotFinite (a field the frame cannot carry), Full (no tx slot, or counter exhausted).
  [[nodiscard]] Result<std::uint32_t> send(const Message& message, std::uint8_t destination_id,
                                           hal::TimeUs now_us);

  // One bounded step: drains up to kModemRxQueue received frames, then gives up expired
  // frames, then hands at most one frame (acks first) to the modem.
  void poll(hal::TimeUs now_us);

  bool receive(ReceivedMessage& out) { return rx_.pop(out) == Status::Ok; }
  bool pop_outcome(SendOutcome& out) { return outcomes_.pop(out) == Status::Ok; }

  const LinkCounters& counters() const { return counters_; }
  std::uint32_t outcomes_dropped() const { return outcomes_.dropped(); }
  std::uint32_t next_counter() const { return next_counter_; }  // persist this (issue 7)
  std::size_t frames_pending() const;                            // data frames not yet done
  std::size_t acks_pending() const { return acks_.size(); }

 private:
  struct TxSlot {
    bool used = false;
    bool reliable = false;
    std::uint16_t transmissions = 0;  // up to 1 + 255 retries: wider than max_retries
    std::uint8_t destination_id = 0;
    MessageType type = MessageType::Ack;
    std::uint32_t counter = 0;
    hal::TimeUs due_us = 0;
    hal::ModemFrame frame{};
  };
  struct PendingAck {
    std::uint8_t destination_id = 0;
    std::uint32_t acked_counter = 0;
    hal::ModemFrame frame{};
  };
  struct Peer {
    bool used = false;
    std::uint8_t id = 0;
    std::uint32_t highest = 0;  // newest counter accepted
    std::uint32_t seen = 0;     // bit i: counter (highest - i) accepted
  };
  enum class Freshness : std::uint8_t { New, Duplicate, Stale };

  void handle_frame(const hal::ModemFrame& frame);
  bool tag_ok(const hal::ModemFrame& frame, std::uint64_t tag);
  Peer* peer_for(std::uint8_t id);
  static Freshness freshness(const Peer& p, std::uint32_t counter);
  static void mark_seen(Peer& p, std::uint32_t counter);
  void handle_ack(std::uint8_t source_id, std::uint32_t acked_counter);
  void queue_ack(std::uint8_t destination_id, std::uint32_t acked_counter);
  Status encode_sealed(const Message& m, std::uint8_t destination_id, hal::ModemFrame& out,
                       std::uint32_t& counter);
  void finish(TxSlot& slot, bool delivered);
  void transmit_one(hal::TimeUs now_us);

  hal::Modem& modem_;
  LinkConfig config_{};
  bool configured_ = false;
  bool counter_exhausted_ = false;
  std::uint32_t next_counter_ = 1;
  TxSlot tx_[cap::kModemTxQueue]{};
  RingBuffer<PendingAck, cap::kModemAckQueue> acks_{};
  RingBuffer<ReceivedMessage, cap::kModemRxQueue> rx_{};
  RingBuffer<SendOutcome, cap::kModemTxQueue> outcomes_{};
  Peer peers_[cap::kMaxLinkPeers]{};
  LinkCounters counters_{};
};

}  // namespace rdv::comms
