// comms/link.hpp — the link layer between the mission logic and hal::Modem: counters, retries
// until acknowledged, acknowledgements, tag verification, anti-replay, counted rejections.
// Owns: fixed tx/ack/rx queues (core/capacity.hpp), per-peer replay windows, link counters, and
// their non-volatile record (docs/security.md). Never: allocates, blocks, reads a clock, sends a
// counter not durably reserved, or delivers a forged, corrupted, replayed or stale frame.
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

// The MAC hook (comms::SipHashAuthenticator, firmware/comms/authenticator.hpp): computes the
// tag over bytes [0, kMacCoveredBytes) of an encoded frame. Without one the link fails closed:
// it refuses every received frame (rejected_no_key) and sends nothing, unless
// LinkConfig::insecure_no_auth says otherwise (then tags are sent as zero and a received
// non-zero tag is rejected as BadTag).
class FrameAuthenticator {
 public:
  virtual std::uint64_t tag(const std::uint8_t* bytes, std::size_t length) = 0;
  // False while the authenticator has no key: a Link refuses to configure with it, and never
  // seals or accepts a frame through it.
  virtual bool keyed() const { return true; }

 protected:
  ~FrameAuthenticator() = default;
};

struct LinkConfig {
  std::uint8_t own_id = 1;  // 0..254 (255 is broadcast)
  // Time from handing a reliable frame to the modem until it is sent again. Must exceed the
  // round trip: 2 x (airtime ~3 s + range / 1500 m/s) + the peer's turnaround; 20 s covers
  // about 5 km of range at 80 bit/s.
  hal::TimeUs retry_interval_us = 20'000'000;
  std::uint8_t max_retries = 5;  // retransmissions after the first, then give up
  // The first counter when there is no stored record (a fresh vehicle). With `store`, the
  // stored reservation overrides it whenever it is higher (a counter is never reused).
  std::uint32_t first_counter = 1;
  FrameAuthenticator* authenticator = nullptr;
  // Development only: without an authenticator, talk unauthenticated (zero tags) instead of
  // refusing every frame. Ignored when an authenticator is set.
  bool insecure_no_auth = false;
  // Non-volatile link state (counter reservation + replay windows) in record `record_key`, so a
  // restart neither reuses a counter nor accepts a replay of a frame from before it. Null: RAM
  // only (tests, a link that never restarts).
  hal::MissionData* store = nullptr;
  std::uint16_t record_key = 0;
};

// Counters are reserved in blocks: the record holds a bound B such that no counter >= B has
// ever been used; a new bound (next + kCounterReserveAhead) is stored before the link gets
// within kCounterReserveLowWater of the old one. A restart wastes at most one block.
inline constexpr std::uint32_t kCounterReserveAhead = 32;
inline constexpr std::uint32_t kCounterReserveLowWater = 16;

// Counters since configure(). `rejected` is indexed by FrameError.
struct LinkCounters {
  std::uint32_t sent = 0;            // frames handed to the modem the first time (incl. acks)
  std::uint32_t retried = 0;         // retransmissions of unacknowledged frames
  std::uint32_t acked = 0;           // reliable frames acknowledged by their destination
  std::uint32_t given_up = 0;        // reliable frames dropped after max_retries
  std::uint32_t acks_sent = 0;       // acknowledgements handed to the modem (part of `sent`)
  std::uint32_t busy = 0;            // transmit() refused (half duplex): frame kept for later
  std::uint32_t tx_queue_full = 0;   // send() refused for lack of a slot
  std::uint32_t ack_queue_full = 0;  // an ack not queued (the peer's retry will ask again)
  std::uint32_t received = 0;        // frames accepted (delivered messages and acks)
  // Every refused frame by reason. rejected[BadCrc] is channel corruption; rejected[BadTag] is a
  // frame with a good CRC whose MAC does not verify: a forgery (or a wrong key).
  std::uint32_t rejected[kFrameErrorCount] = {};
  std::uint32_t duplicates = 0;           // replayed counter: already accepted from that source
  std::uint32_t stale = 0;                // old counter: below that source's replay window
  std::uint32_t not_for_us = 0;           // another destination, or our own source id
  std::uint32_t unmatched_acks = 0;       // an ack for nothing we wait on (late or foreign)
  std::uint32_t rx_queue_full = 0;        // accepted frame not deliverable: dropped, not acked
  std::uint32_t peer_table_full = 0;      // a source beyond kMaxLinkPeers
  std::uint32_t counter_exhausted = 0;    // send() refused: the 32-bit counter is used up
  std::uint32_t counter_unreserved = 0;   // a frame refused: its counter is not durably reserved
  std::uint32_t records_stored = 0;       // non-volatile link records written
  std::uint32_t record_store_failed = 0;  // MissionData::store refused (retried next poll)
  // A frame refused because the link has no key (no authenticator, not insecure_no_auth).
  std::uint32_t rejected_no_key = 0;
  std::uint32_t forged() const { return rejected[static_cast<std::size_t>(FrameError::BadTag)]; }
  std::uint32_t corrupted() const { return rejected[static_cast<std::size_t>(FrameError::BadCrc)]; }
  std::uint32_t rejected_total() const {
    std::uint32_t n = 0;
    for (std::uint32_t r : rejected) n += r;
    return n + rejected_no_key;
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
  static constexpr std::uint64_t kNoCounterLimit = std::uint64_t{1} << 32;
  // The stored record: 'L', format 1, reservation bound (u64 BE), peer count, per peer id +
  // newest counter (u32 BE) + seen bitmap (u32 BE), CRC-16/CCITT-FALSE (BE) of all before it.
  static constexpr std::size_t kRecordHeaderBytes = 11;
  static constexpr std::size_t kRecordPeerBytes = 9;
  static constexpr std::size_t kRecordMaxBytes = kRecordHeaderBytes + kRecordPeerBytes * cap::kMaxLinkPeers + 2;

  explicit Link(hal::Modem& modem) : modem_(modem) {}
  Link(const Link&) = delete;
  Link& operator=(const Link&) = delete;

  // Resets queues, peers and counters. With `store`, resumes from the stored record (counter
  // reservation, replay windows) and stores a new reservation. InvalidArgument for own_id 255,
  // a zero retry interval or a zero first counter; NotReady for an authenticator without a key;
  // Corrupt for a stored record that fails its checks (the link stays unconfigured: a vehicle
  // that cannot know its counter must not talk).
  [[nodiscard]] Status configure(const LinkConfig& config);

  // Queues a message for `destination_id` (kBroadcastId: sent once, never acknowledged).
  // Request/Proceed/Cancel to a unicast id are resent until acknowledged. Returns the frame
  // counter, or: NotReady (also: no key and not insecure_no_auth), InvalidArgument (Ack type, own id as destination), OutOfRange /
  // NotFinite (a field the frame cannot carry), Full (no tx slot, or counter exhausted).
  [[nodiscard]] Result<std::uint32_t> send(const Message& message, std::uint8_t destination_id, hal::TimeUs now_us);

  // One bounded step: drains up to kModemRxQueue received frames, then gives up expired
  // frames, then hands at most one frame (acks first) to the modem.
  void poll(hal::TimeUs now_us);

  bool receive(ReceivedMessage& out) { return rx_.pop(out) == Status::Ok; }
  bool pop_outcome(SendOutcome& out) { return outcomes_.pop(out) == Status::Ok; }

  const LinkCounters& counters() const { return counters_; }
  std::uint32_t outcomes_dropped() const { return outcomes_.dropped(); }
  std::uint32_t next_counter() const { return next_counter_; }
  // Exclusive bound of the counters durably reserved (2^32 without a store).
  std::uint64_t counter_limit() const { return counter_limit_; }
  // Configured with no authenticator and without insecure_no_auth: every frame is refused.
  bool refuses_all() const { return config_.authenticator == nullptr && !config_.insecure_no_auth; }
  std::size_t frames_pending() const;  // data frames not yet done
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
  Status load_record();
  bool store_record(std::uint64_t new_limit);
  bool ensure_reserved();
  bool tag_ok(const hal::ModemFrame& frame, std::uint64_t tag);
  Peer* peer_for(std::uint8_t id);
  static Freshness freshness(const Peer& p, std::uint32_t counter);
  static void mark_seen(Peer& p, std::uint32_t counter);
  void handle_ack(std::uint8_t source_id, std::uint32_t acked_counter);
  void queue_ack(std::uint8_t destination_id, std::uint32_t acked_counter);
  Status encode_sealed(const Message& m, std::uint8_t destination_id, hal::ModemFrame& out, std::uint32_t& counter);
  void finish(TxSlot& slot, bool delivered);
  void transmit_one(hal::TimeUs now_us);

  hal::Modem& modem_;
  LinkConfig config_{};
  bool configured_ = false;
  bool counter_exhausted_ = false;
  std::uint32_t next_counter_ = 1;
  std::uint64_t counter_limit_ = kNoCounterLimit;
  bool windows_dirty_ = false;  // a replay window changed since the last stored record
  TxSlot tx_[cap::kModemTxQueue]{};
  RingBuffer<PendingAck, cap::kModemAckQueue> acks_{};
  RingBuffer<ReceivedMessage, cap::kModemRxQueue> rx_{};
  RingBuffer<SendOutcome, cap::kModemTxQueue> outcomes_{};
  Peer peers_[cap::kMaxLinkPeers]{};
  LinkCounters counters_{};
};

}  // namespace rdv::comms
