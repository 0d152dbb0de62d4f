#include "firmware/comms/link.hpp"

#include "firmware/comms/crc16.hpp"

namespace rdv::comms {

namespace {

constexpr std::uint8_t kRecordMagic = 0x4C;  // 'L'
constexpr std::uint8_t kRecordFormat = 1;
// The 4-byte record the app wrote before the link kept its own (a native little-endian u32 R;
// the app then resumed at R + 1, so R + 1 is the bound).
constexpr std::size_t kLegacyRecordBytes = 4;

void put_be(std::uint8_t* p, std::uint64_t v, std::size_t bytes) {
  for (std::size_t i = 0; i < bytes; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * (bytes - 1 - i)));
}
std::uint64_t get_be(const std::uint8_t* p, std::size_t bytes) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < bytes; ++i) v = (v << 8) | p[i];
  return v;
}

}  // namespace

Status Link::configure(const LinkConfig& config) {
  if (config.own_id == kBroadcastId || config.retry_interval_us == 0 || config.first_counter == 0) {
    return Status::InvalidArgument;
  }
  if (config.authenticator != nullptr && !config.authenticator->keyed()) return Status::NotReady;
  config_ = config;
  next_counter_ = config.first_counter;
  counter_exhausted_ = false;
  counter_limit_ = kNoCounterLimit;
  windows_dirty_ = false;
  for (TxSlot& s : tx_) s = TxSlot{};
  for (Peer& p : peers_) p = Peer{};
  acks_.clear();
  rx_.clear();
  outcomes_.clear();
  counters_ = LinkCounters{};
  configured_ = false;
  if (config_.store != nullptr) {
    const Status s = load_record();
    if (s != Status::Ok) return s;
    // Nothing is reserved for this boot yet: reserve now; if the store refuses, every frame is
    // refused (counter_unreserved) until a later poll manages to store.
    counter_limit_ = next_counter_;
    (void)ensure_reserved();
  }
  configured_ = true;
  return Status::Ok;
}

Status Link::load_record() {
  std::uint8_t rec[kRecordMaxBytes] = {};
  const std::size_t n = config_.store->load(config_.record_key, rec, sizeof rec);
  if (n == 0) return Status::Ok;  // a fresh vehicle: start at first_counter
  std::uint64_t bound = 0;
  Peer restored[cap::kMaxLinkPeers]{};
  if (n == kLegacyRecordBytes) {
    bound = (static_cast<std::uint64_t>(rec[0]) | static_cast<std::uint64_t>(rec[1]) << 8 |
             static_cast<std::uint64_t>(rec[2]) << 16 | static_cast<std::uint64_t>(rec[3]) << 24) +
            1;
  } else {
    if (n < kRecordHeaderBytes + 2 || rec[0] != kRecordMagic || rec[1] != kRecordFormat) {
      return Status::Corrupt;
    }
    const std::size_t peers = rec[10];
    if (peers > cap::kMaxLinkPeers || n != kRecordHeaderBytes + peers * kRecordPeerBytes + 2) {
      return Status::Corrupt;
    }
    if (crc16_ccitt(rec, n - 2) != get_be(rec + n - 2, 2)) return Status::Corrupt;
    bound = get_be(rec + 2, 8);
    for (std::size_t i = 0; i < peers; ++i) {
      const std::uint8_t* q = rec + kRecordHeaderBytes + i * kRecordPeerBytes;
      Peer& p = restored[i];
      p.used = true;
      p.id = q[0];
      p.highest = static_cast<std::uint32_t>(get_be(q + 1, 4));
      p.seen = static_cast<std::uint32_t>(get_be(q + 5, 4));
      // The newest counter was accepted, so its bit is set; ids are unique and never broadcast.
      if (p.id == kBroadcastId || (p.seen & 1u) == 0 || p.highest == 0) return Status::Corrupt;
      for (std::size_t j = 0; j < i; ++j) {
        if (restored[j].id == p.id) return Status::Corrupt;
      }
    }
  }
  if (bound == 0 || bound > kNoCounterLimit) return Status::Corrupt;
  if (bound == kNoCounterLimit) {
    next_counter_ = 0xFFFFFFFFu;  // every counter has been reserved once: never send again
    counter_exhausted_ = true;
  } else if (bound > next_counter_) {
    next_counter_ = static_cast<std::uint32_t>(bound);
  }
  for (std::size_t i = 0; i < cap::kMaxLinkPeers; ++i) peers_[i] = restored[i];
  return Status::Ok;
}

bool Link::store_record(std::uint64_t new_limit) {
  std::uint8_t rec[kRecordMaxBytes] = {};
  rec[0] = kRecordMagic;
  rec[1] = kRecordFormat;
  put_be(rec + 2, new_limit, 8);
  std::size_t peers = 0;
  for (const Peer& p : peers_) {
    if (!p.used) continue;
    std::uint8_t* q = rec + kRecordHeaderBytes + peers * kRecordPeerBytes;
    q[0] = p.id;
    put_be(q + 1, p.highest, 4);
    put_be(q + 5, p.seen, 4);
    ++peers;
  }
  rec[10] = static_cast<std::uint8_t>(peers);
  const std::size_t n = kRecordHeaderBytes + peers * kRecordPeerBytes + 2;
  put_be(rec + n - 2, crc16_ccitt(rec, n - 2), 2);
  if (!config_.store->store(config_.record_key, rec, n)) {
    ++counters_.record_store_failed;
    return false;
  }
  ++counters_.records_stored;
  counter_limit_ = new_limit;
  windows_dirty_ = false;
  return true;
}

bool Link::ensure_reserved() {
  // Nothing left to reserve once the bound reaches 2^32 (or without a store).
  if (config_.store == nullptr || counter_exhausted_ || counter_limit_ >= kNoCounterLimit) return true;
  const std::uint64_t next = next_counter_;
  if (counter_limit_ - next >= kCounterReserveLowWater) return true;
  const std::uint64_t want = next + kCounterReserveAhead;
  return store_record(want < kNoCounterLimit ? want : kNoCounterLimit);
}

std::size_t Link::frames_pending() const {
  std::size_t n = 0;
  for (const TxSlot& s : tx_) n += s.used ? 1u : 0u;
  return n;
}

Status Link::encode_sealed(const Message& m, std::uint8_t destination_id, hal::ModemFrame& out,
                           std::uint32_t& counter) {
  if (counter_exhausted_) {
    ++counters_.counter_exhausted;
    return Status::Full;
  }
  if (config_.authenticator != nullptr && !config_.authenticator->keyed()) return Status::NotReady;
  // The counter must be durably reserved before any frame carries it (never reused after a
  // restart). Normally poll() has reserved ahead; this catches a burst of frames in one poll.
  if (next_counter_ >= counter_limit_ && !(ensure_reserved() && next_counter_ < counter_limit_)) {
    ++counters_.counter_unreserved;
    return Status::NotReady;
  }
  const Status s = encode_frame(m, config_.own_id, destination_id, next_counter_, out);
  if (s != Status::Ok) return s;  // no counter consumed by a frame that was never built
  if (config_.authenticator != nullptr) {
    write_tag(out, config_.authenticator->tag(out.bytes, kMacCoveredBytes));
  }
  counter = next_counter_;
  // Never reuse a counter: after 2^32 - 1 frames (400 years at one frame per 3 s) the link stops.
  if (next_counter_ == 0xFFFFFFFFu) {
    counter_exhausted_ = true;
  } else {
    ++next_counter_;
  }
  return Status::Ok;
}

Result<std::uint32_t> Link::send(const Message& message, std::uint8_t destination_id, hal::TimeUs now_us) {
  if (!configured_ || refuses_all()) return Status::NotReady;  // fail closed: no key, no frame
  if (message.type == MessageType::Ack || destination_id == config_.own_id) {
    return Status::InvalidArgument;
  }
  TxSlot* slot = nullptr;
  for (TxSlot& s : tx_) {
    if (!s.used) {
      slot = &s;
      break;
    }
  }
  if (slot == nullptr) {
    ++counters_.tx_queue_full;
    return Status::Full;
  }
  hal::ModemFrame frame{};
  std::uint32_t counter = 0;
  const Status s = encode_sealed(message, destination_id, frame, counter);
  if (s != Status::Ok) return s;
  frame.time_us = now_us;
  slot->used = true;
  slot->reliable = needs_ack(message.type) && destination_id != kBroadcastId;
  slot->transmissions = 0;
  slot->destination_id = destination_id;
  slot->type = message.type;
  slot->counter = counter;
  slot->due_us = now_us;
  slot->frame = frame;
  return counter;
}

void Link::poll(hal::TimeUs now_us) {
  if (!configured_) return;
  hal::ModemFrame frame{};
  for (std::size_t i = 0; i < cap::kModemRxQueue && modem_.receive(frame); ++i) {
    handle_frame(frame);
  }
  // Store the record (at most once per poll) when the reservation runs low or a replay window
  // moved, before the caller acts on what was just delivered: after a restart, the frames
  // accepted now are replays. A refused store is counted and retried on the next poll.
  if (config_.store != nullptr) {
    const bool reserved = ensure_reserved();  // stores only when low (and then clears dirty)
    if (reserved && windows_dirty_) (void)store_record(counter_limit_);
  }
  for (TxSlot& s : tx_) {
    if (s.used && s.reliable && s.transmissions > config_.max_retries && now_us >= s.due_us) {
      ++counters_.given_up;
      finish(s, false);
    }
  }
  transmit_one(now_us);
}

void Link::transmit_one(hal::TimeUs now_us) {
  // Acks first: they are what lets the peer stop resending, and they are sent only once.
  if (!acks_.empty()) {
    hal::ModemFrame f = acks_.peek(0).value().frame;
    f.time_us = now_us;
    if (!modem_.transmit(f)) {
      ++counters_.busy;  // half duplex: keep it, try on the next poll
      return;
    }
    PendingAck done{};
    (void)acks_.pop(done);
    ++counters_.sent;
    ++counters_.acks_sent;
    return;
  }
  // Then the oldest due data frame (lowest counter: first queued, first sent).
  TxSlot* next = nullptr;
  for (TxSlot& s : tx_) {
    if (s.used && now_us >= s.due_us && (next == nullptr || s.counter < next->counter)) next = &s;
  }
  if (next == nullptr) return;
  next->frame.time_us = now_us;
  if (!modem_.transmit(next->frame)) {
    ++counters_.busy;
    return;
  }
  if (next->transmissions == 0) {
    ++counters_.sent;
  } else {
    ++counters_.retried;
  }
  ++next->transmissions;
  if (!next->reliable) {
    next->used = false;  // best effort: handed over once, done
    return;
  }
  // The retry clock starts when the modem takes the frame, not when it was queued.
  next->due_us = now_us + config_.retry_interval_us;
}

void Link::finish(TxSlot& slot, bool delivered) {
  SendOutcome o;
  o.counter = slot.counter;
  o.type = slot.type;
  o.destination_id = slot.destination_id;
  o.delivered = delivered;
  o.transmissions = slot.transmissions;
  outcomes_.push_overwrite(o);  // the mission reads these; if it does not, the oldest go (counted)
  slot = TxSlot{};
}

bool Link::tag_ok(const hal::ModemFrame& frame, std::uint64_t tag) {
  if (config_.authenticator == nullptr) return tag == 0;
  if (!config_.authenticator->keyed()) return false;
  const std::uint64_t expected = config_.authenticator->tag(frame.bytes, kMacCoveredBytes);
  // Compare without an early exit, so the time taken does not reveal the matching prefix.
  std::uint64_t diff = expected ^ tag;
  diff |= diff >> 32;
  return static_cast<std::uint32_t>(diff) == 0;
}

Link::Peer* Link::peer_for(std::uint8_t id) {
  Peer* free_slot = nullptr;
  for (Peer& p : peers_) {
    if (p.used && p.id == id) return &p;
    if (!p.used && free_slot == nullptr) free_slot = &p;
  }
  if (free_slot != nullptr) {
    *free_slot = Peer{};
    free_slot->id = id;
  }
  return free_slot;  // not marked used until a frame from it is accepted
}

Link::Freshness Link::freshness(const Peer& p, std::uint32_t counter) {
  if (!p.used || counter > p.highest) return Freshness::New;
  const std::uint32_t behind = p.highest - counter;
  if (behind >= kReplayWindow) return Freshness::Stale;
  return ((p.seen >> behind) & 1u) ? Freshness::Duplicate : Freshness::New;
}

void Link::mark_seen(Peer& p, std::uint32_t counter) {
  if (!p.used) {
    p.used = true;
    p.highest = counter;
    p.seen = 1;
    return;
  }
  if (counter > p.highest) {
    const std::uint32_t shift = counter - p.highest;
    p.seen = shift >= kReplayWindow ? 1u : ((p.seen << shift) | 1u);
    p.highest = counter;
  } else {
    p.seen |= 1u << (p.highest - counter);
  }
}

void Link::queue_ack(std::uint8_t destination_id, std::uint32_t acked_counter) {
  for (std::size_t i = 0; i < acks_.size(); ++i) {
    const PendingAck a = acks_.peek(i).value();
    if (a.destination_id == destination_id && a.acked_counter == acked_counter) return;
  }
  if (acks_.full()) {
    ++counters_.ack_queue_full;
    return;
  }
  PendingAck a;
  a.destination_id = destination_id;
  a.acked_counter = acked_counter;
  Ack ack;
  ack.acked_counter = acked_counter;
  std::uint32_t counter = 0;
  if (encode_sealed(Message::of(ack), destination_id, a.frame, counter) != Status::Ok) return;
  (void)acks_.push(a);
}

void Link::handle_ack(std::uint8_t source_id, std::uint32_t acked_counter) {
  for (TxSlot& s : tx_) {
    if (s.used && s.reliable && s.transmissions > 0 && s.counter == acked_counter && s.destination_id == source_id) {
      ++counters_.acked;
      finish(s, true);
      return;
    }
  }
  ++counters_.unmatched_acks;
}

void Link::handle_frame(const hal::ModemFrame& frame) {
  // Order (docs/security.md): length, version, CRC (channel errors), then the tag (forgery),
  // and only then the payload is parsed and the counter compared with the replay window, so a
  // forged frame is counted as one whatever it holds and never moves a window.
  if (refuses_all()) {  // fail closed: without a key nothing is accepted (nor acknowledged)
    ++counters_.rejected_no_key;
    return;
  }
  const FrameError envelope = check_envelope(frame);
  if (envelope != FrameError::None) {
    ++counters_.rejected[static_cast<std::size_t>(envelope)];
    return;
  }
  if (!tag_ok(frame, read_tag(frame))) {
    ++counters_.rejected[static_cast<std::size_t>(FrameError::BadTag)];
    return;
  }
  DecodedFrame d;
  const FrameError e = decode_frame(frame, d);
  if (e != FrameError::None) {
    ++counters_.rejected[static_cast<std::size_t>(e)];
    return;
  }
  const FrameHeader& h = d.header;
  const bool to_us = h.destination_id == config_.own_id;
  if ((!to_us && h.destination_id != kBroadcastId) || h.source_id == config_.own_id) {
    ++counters_.not_for_us;
    return;
  }
  Peer* peer = peer_for(h.source_id);
  if (peer == nullptr) {
    ++counters_.peer_table_full;
    return;
  }
  const bool wants_ack = to_us && needs_ack(h.type);
  switch (freshness(*peer, h.counter)) {
    case Freshness::Duplicate:
      ++counters_.duplicates;
      // The sender is still resending: our ack was lost. Ack again, deliver nothing.
      if (wants_ack) queue_ack(h.source_id, h.counter);
      return;
    case Freshness::Stale:
      ++counters_.stale;
      // "Stop sending this frame: I hold it or something newer from you."
      if (wants_ack) queue_ack(h.source_id, h.counter);
      return;
    case Freshness::New: break;
  }
  if (h.type == MessageType::Ack) {
    mark_seen(*peer, h.counter);
    windows_dirty_ = true;
    ++counters_.received;
    handle_ack(h.source_id, d.message.ack.acked_counter);
    return;
  }
  ReceivedMessage r;
  r.header = h;
  r.message = d.message;
  r.time_us = frame.time_us;
  if (rx_.push(r) != Status::Ok) {
    // Not marked seen and not acked: the sender's retry gets another chance once we drain.
    ++counters_.rx_queue_full;
    return;
  }
  mark_seen(*peer, h.counter);
  windows_dirty_ = true;
  ++counters_.received;
  if (wants_ack) queue_ack(h.source_id, h.counter);
}

}  // namespace rdv::comms
