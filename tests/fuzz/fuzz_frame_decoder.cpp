// tests/fuzz/fuzz_frame_decoder.cpp — libFuzzer target for what arrives from the acoustic modem:
// the frame decoder (firmware/comms/frame_codec.hpp) and the link layer (firmware/comms/link.hpp),
// including the link's non-volatile record read back at configure().
//
// Input: any bytes. They are used as
//   1. one received frame, as is (any length), through decode_frame and check_envelope;
//   2. if 32 bytes, the same frame with its CRC made right, so the fuzzer gets past the CRC and
//      explores the header and payload checks;
//   3. a stream of 32-byte frames (the last one may be short) into three links: A without an
//      authenticator (frames as is), B with a SipHash key (each frame sealed with that key, so
//      the replay windows, acks and delivery are reached), C like A but resumed from a stored
//      record made of the input's first bytes (with its CRC made right when the flag bit of the
//      last byte is set).
// Properties (FUZZ_CHECK): an accepted frame re-encodes to exactly the same 32 bytes; every frame
// handed to a link is counted exactly once; a link without a key never delivers a tagged frame;
// a link with a key delivers only frames whose tag verifies; a link resumed from a record never
// uses a counter below the record's reservation bound.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "firmware/comms/authenticator.hpp"
#include "firmware/comms/crc16.hpp"
#include "firmware/comms/frame_codec.hpp"
#include "firmware/comms/link.hpp"
#include "firmware/comms/siphash.hpp"
#include "hal/interfaces.hpp"
#include "tests/fuzz/fuzz_support.hpp"

using namespace rdv;
using namespace rdv::comms;

namespace {

constexpr std::uint8_t kOwnId = 2;
constexpr std::size_t kMaxFrames = 16;  // frames per input: fills every queue (rx 8, tx 4, ack 4) and the peer table

// A modem fed from the fuzz input. Transmitted frames are checked by the caller's hook.
class FuzzModem final : public hal::Modem {
 public:
  bool receive(hal::ModemFrame& out) override {
    if (head_ == tail_) return false;
    out = inbox_[head_++];
    return true;
  }
  bool transmit(const hal::ModemFrame& frame) override {
    ++transmitted;
    FUZZ_CHECK(frame.length == kFrameBytes);
    DecodedFrame d;
    // What we send must be a frame we would accept ourselves (a tagged one decodes too: the tag
    // is checked by the link, not by decode_frame).
    FUZZ_CHECK(decode_frame(frame, d) == FrameError::None);
    FUZZ_CHECK(d.header.source_id == kOwnId);
    if (min_counter_sent > d.header.counter) min_counter_sent = d.header.counter;
    return (transmitted & 3u) != 0;  // every fourth attempt: busy (half duplex)
  }
  void push(const hal::ModemFrame& f) {
    if (tail_ < kMaxFrames) inbox_[tail_++] = f;
  }
  void reset() {
    head_ = tail_ = 0;
    transmitted = 0;
    min_counter_sent = 0xFFFFFFFFu;
  }
  std::uint32_t transmitted = 0;
  std::uint32_t min_counter_sent = 0xFFFFFFFFu;

 private:
  hal::ModemFrame inbox_[kMaxFrames]{};
  std::size_t head_ = 0, tail_ = 0;
};

// A record store holding one record taken from the input.
class FuzzStore final : public hal::MissionData {
 public:
  hal::MapView map() const override { return {}; }
  hal::CurrentForecastView current_forecast() const override { return {}; }
  std::size_t load(std::uint16_t, std::uint8_t* out, std::size_t capacity) override {
    const std::size_t n = length_ < capacity ? length_ : capacity;
    std::memcpy(out, record_, n);
    return n;
  }
  bool store(std::uint16_t, const std::uint8_t* data, std::size_t length) override {
    FUZZ_CHECK(data != nullptr && length <= sizeof record_);
    std::memcpy(record_, data, length);
    length_ = length;
    return true;
  }
  void set(const std::uint8_t* data, std::size_t length) {
    length_ = length < sizeof record_ ? length : sizeof record_;
    std::memcpy(record_, data, length_);
  }
  std::uint8_t* bytes() { return record_; }
  std::size_t length() const { return length_; }

 private:
  std::uint8_t record_[Link::kRecordMaxBytes]{};
  std::size_t length_ = 0;
};

SipHashKey test_key() {
  SipHashKey k;
  for (std::size_t i = 0; i < kSipHashKeyBytes; ++i) k.bytes[i] = static_cast<std::uint8_t>(0xA0 + i);
  return k;
}

void put_crc(std::uint8_t* bytes, std::size_t length) {
  const std::uint16_t crc = crc16_ccitt(bytes, length - 2);
  bytes[length - 2] = static_cast<std::uint8_t>(crc >> 8);
  bytes[length - 1] = static_cast<std::uint8_t>(crc & 0xFFu);
}

// check_envelope on the raw-pointer form is internal to the codec: go through a ModemFrame.
bool check_envelope_ok(const std::uint8_t* bytes) {
  hal::ModemFrame f{};
  f.length = static_cast<std::uint8_t>(kFrameBytes);
  std::memcpy(f.bytes, bytes, kFrameBytes);
  return check_envelope(f) == FrameError::None;
}

// An accepted frame is canonical: encoding what was decoded gives back the very same bytes.
void check_decoded(const std::uint8_t* bytes, std::size_t length, FrameError e, const DecodedFrame& d) {
  if (e != FrameError::None) return;
  FUZZ_CHECK(length == kFrameBytes);
  FUZZ_CHECK(check_envelope_ok(bytes));
  hal::ModemFrame again{};
  FUZZ_CHECK(encode_frame(d.message, d.header.source_id, d.header.destination_id, d.header.counter, again) ==
             Status::Ok);
  write_tag(again, d.header.tag);
  FUZZ_CHECK(again.length == kFrameBytes);
  FUZZ_CHECK(std::memcmp(again.bytes, bytes, kFrameBytes) == 0);
}

void check_link_accounting(const Link& link, std::uint32_t frames_in) {
  const LinkCounters& c = link.counters();
  const std::uint64_t accounted = std::uint64_t{c.received} + c.rejected_total() + c.duplicates + c.stale +
                                  c.not_for_us + c.peer_table_full + c.rx_queue_full;
  FUZZ_CHECK(accounted == frames_in);
}

FuzzModem g_modem_a, g_modem_b, g_modem_c;
Link g_link_a(g_modem_a), g_link_b(g_modem_b), g_link_c(g_modem_c);
SipHashAuthenticator g_auth;
FuzzStore g_store;

// Drains a link's deliveries; `keyed` links must only deliver frames whose tag verifies.
void drain(Link& link, bool keyed) {
  ReceivedMessage r;
  while (link.receive(r)) {
    FUZZ_CHECK(r.header.source_id != kOwnId);
    FUZZ_CHECK(r.header.destination_id == kOwnId || r.header.destination_id == kBroadcastId);
    if (!keyed) {
      FUZZ_CHECK(r.header.tag == 0);
      continue;
    }
    hal::ModemFrame f{};
    FUZZ_CHECK(encode_frame(r.message, r.header.source_id, r.header.destination_id, r.header.counter, f) == Status::Ok);
    FUZZ_CHECK(g_auth.tag(f.bytes, kMacCoveredBytes) == r.header.tag);
  }
  SendOutcome o;
  while (link.pop_outcome(o)) {}
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  FUZZ_CHECK(g_auth.set_key(test_key()) == Status::Ok);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // 1. The bytes as one received frame.
  DecodedFrame d;
  FrameError e = decode_frame(data, size, d);
  check_decoded(data, size, e, d);
  hal::ModemFrame raw{};
  raw.length = static_cast<std::uint8_t>(size > 255 ? 255 : size);  // > 32: must be refused
  std::memcpy(raw.bytes, data, size < kFrameBytes ? size : kFrameBytes);
  e = decode_frame(raw, d);
  if (size != kFrameBytes) FUZZ_CHECK(e == FrameError::BadLength);
  if (size > kFrameBytes) FUZZ_CHECK(check_envelope(raw) == FrameError::BadLength);

  // 2. The same frame with a right CRC.
  if (size == kFrameBytes) {
    std::uint8_t fixed[kFrameBytes];
    std::memcpy(fixed, data, kFrameBytes);
    put_crc(fixed, kFrameBytes);
    e = decode_frame(fixed, kFrameBytes, d);
    FUZZ_CHECK(e != FrameError::BadCrc && e != FrameError::BadLength);
    check_decoded(fixed, kFrameBytes, e, d);
  }

  // 3. A stream of frames into the links.
  LinkConfig cfg;
  cfg.own_id = kOwnId;
  cfg.retry_interval_us = 2'000'000;
  cfg.max_retries = 2;
  cfg.insecure_no_auth = true;  // link A: unauthenticated; B: keyed; C: resumes a record
  g_modem_a.reset();
  g_modem_b.reset();
  g_modem_c.reset();
  FUZZ_CHECK(g_link_a.configure(cfg) == Status::Ok);
  LinkConfig cfg_b = cfg;
  cfg_b.authenticator = &g_auth;
  FUZZ_CHECK(g_link_b.configure(cfg_b) == Status::Ok);

  // Link C resumes from a record made of the first bytes of the input.
  g_store.set(data, size);
  if (size > 0 && (data[size - 1] & 1u) != 0 && g_store.length() >= 3) put_crc(g_store.bytes(), g_store.length());
  std::uint64_t bound = 0;  // the record's reservation bound (format 1, docs in link.hpp)
  const std::size_t rec_n = g_store.length();
  const std::uint8_t* rec = g_store.bytes();
  if (rec_n >= Link::kRecordHeaderBytes + 2 && rec[0] == 'L' && rec[1] == 1) {
    for (int i = 0; i < 8; ++i) bound = (bound << 8) | rec[2 + i];
  }
  LinkConfig cfg_c = cfg;
  cfg_c.store = &g_store;
  cfg_c.record_key = 7;
  const bool c_ok = g_link_c.configure(cfg_c) == Status::Ok;
  if (c_ok && bound > 0) {
    const std::uint64_t limit = bound < 0xFFFFFFFFu ? bound : 0xFFFFFFFFu;
    FUZZ_CHECK(g_link_c.next_counter() >= limit);
  }

  std::uint32_t frames = 0;
  hal::TimeUs now = 1'000'000;
  for (std::size_t off = 0; off < size && frames < kMaxFrames; off += kFrameBytes, ++frames) {
    const std::size_t n = size - off < kFrameBytes ? size - off : kFrameBytes;
    hal::ModemFrame f{};
    f.time_us = now;
    f.length = static_cast<std::uint8_t>(n);
    std::memcpy(f.bytes, data + off, n);
    g_modem_a.push(f);
    g_modem_c.push(f);
    if (n == kFrameBytes) write_tag(f, g_auth.tag(f.bytes, kMacCoveredBytes));
    g_modem_b.push(f);

    // Now and then the mission sends something, so acks can match and retries run.
    if ((data[off] & 0x30u) == 0x30u) {
      const Message m = Message::of(Proceed{static_cast<std::uint16_t>(frames), 100.0, 50.0, 10.0, 20.0, 5.0});
      const std::uint8_t dest = data[off] & 0x0Fu;
      (void)g_link_a.send(m, dest, now);
      (void)g_link_b.send(m, dest, now);
      if (c_ok) (void)g_link_c.send(m, dest, now);
    }
    g_link_a.poll(now);
    g_link_b.poll(now);
    if (c_ok) g_link_c.poll(now);
    drain(g_link_a, false);
    drain(g_link_b, true);
    if (c_ok) drain(g_link_c, false);
    now += static_cast<hal::TimeUs>(data[off]) * 100'000;
  }
  check_link_accounting(g_link_a, frames);
  check_link_accounting(g_link_b, frames);
  if (c_ok) {
    check_link_accounting(g_link_c, frames);
    if (bound > 0 && g_modem_c.transmitted > 0) FUZZ_CHECK(g_modem_c.min_counter_sent >= bound);
  }
  return 0;
}
