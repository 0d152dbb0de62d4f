// The authenticated link: every frame the link sends carries a SipHash-2-4 tag, every frame it
// receives is verified; a forged tag, a replayed counter and an old counter are each rejected,
// counted under its own reason and never delivered; channel corruption is counted as a CRC
// error, not a forgery; and across restarts (a new Link on the same MissionData) a counter is
// never reused and a frame accepted before the restart is not accepted again.
// The peer is played by the test: encode_frame + an independently computed tag.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <map>
#include <set>
#include <vector>

#include "firmware/comms/authenticator.hpp"
#include "firmware/comms/crc16.hpp"
#include "firmware/comms/frame_codec.hpp"
#include "firmware/comms/link.hpp"
#include "firmware/comms/siphash.hpp"
#include "firmware/core/rng.hpp"
#include "hal/interfaces.hpp"
#include "tests/support/fakes.hpp"

#include <CppUTest/TestHarness.h>

using namespace rdv;
using namespace rdv::comms;

namespace {

using test::FakeModem;

// Non-volatile records in a map; `refuse` makes store() fail (a worn or busy flash).
class FakeMissionData final : public hal::MissionData {
 public:
  hal::MapView map() const override { return {}; }
  hal::CurrentForecastView current_forecast() const override { return {}; }
  std::size_t load(std::uint16_t key, std::uint8_t* out, std::size_t capacity) override {
    const auto it = records.find(key);
    if (it == records.end()) return 0;
    const std::size_t n = std::min(it->second.size(), capacity);
    std::memcpy(out, it->second.data(), n);
    return n;
  }
  bool store(std::uint16_t key, const std::uint8_t* data, std::size_t length) override {
    ++store_calls;
    if (refuse) return false;
    records[key].assign(data, data + length);
    return true;
  }
  std::map<std::uint16_t, std::vector<std::uint8_t>> records;
  bool refuse = false;
  int store_calls = 0;
};

constexpr std::uint8_t kLeader = 1;
constexpr std::uint8_t kFollower = 2;
constexpr std::uint16_t kRecordKey = 1;
constexpr hal::TimeUs kSecond = 1'000'000;
// The reference implementation's test key 00 01 .. 0f: test data, never a real key.
const char* const kTestKeyHex = "000102030405060708090a0b0c0d0e0f";
const char* const kOtherKeyHex = "f0e0d0c0b0a090807060504030201000";

SipHashKey key_of(const char* hex) {
  SipHashKey k;
  CHECK(siphash_key_from_hex(hex, 32, k) == Status::Ok);
  return k;
}

RendezvousRequest a_request() {
  RendezvousRequest r;
  r.request_id = 7;
  r.north_m = 1500.0;
  r.east_m = 2500.0;
  r.depth_m = 40.0;
  r.leader_course_rad = 0.5f;
  r.leader_speed_mps = 2.0f;
  r.rendezvous_time_s = 1800.0;
  r.tolerance_s = 300.0;
  return r;
}

LeaderStatus a_status() {
  LeaderStatus s;
  s.north_m = 100.0;
  s.east_m = 200.0;
  s.depth_m = 10.0;
  s.course_rad = 1.0f;
  s.speed_mps = 1.5f;
  s.fix_time_s = 60.0;
  return s;
}

Proceed a_proceed() {
  Proceed p;
  p.request_id = 7;
  p.eta_s = 1790.0;
  p.planned_tf_s = 1500.0;
  p.follower_north_m = 10.0;
  p.follower_east_m = 20.0;
  p.follower_depth_m = 5.0;
  return p;
}

// A frame as the leader seals it: the tag is SipHash-2-4 of bytes 0..21 under `key_hex`.
hal::ModemFrame sealed(const Message& m, std::uint32_t counter, const char* key_hex = kTestKeyHex,
                       std::uint8_t source = kLeader, std::uint8_t destination = kFollower) {
  hal::ModemFrame f;
  CHECK(encode_frame(m, source, destination, counter, f) == Status::Ok);
  write_tag(f, siphash24(key_of(key_hex), f.bytes, kMacCoveredBytes));
  return f;
}

std::uint32_t counter_of(const hal::ModemFrame& f) {
  return static_cast<std::uint32_t>(f.bytes[3]) << 24 | static_cast<std::uint32_t>(f.bytes[4]) << 16 |
         static_cast<std::uint32_t>(f.bytes[5]) << 8 | f.bytes[6];
}

std::uint64_t tag_bytes_of(const hal::ModemFrame& f) {
  std::uint64_t t = 0;
  for (std::size_t i = 0; i < 8; ++i) t = (t << 8) | f.bytes[22 + i];
  return t;
}

std::uint32_t rejected(const Link& l, FrameError e) { return l.counters().rejected[static_cast<std::size_t>(e)]; }

int delivered(Link& l) {
  int n = 0;
  ReceivedMessage r;
  while (l.receive(r)) ++n;
  return n;
}

LinkConfig config_for(std::uint8_t id, FrameAuthenticator* auth, hal::MissionData* store = nullptr) {
  LinkConfig c;
  c.own_id = id;
  c.retry_interval_us = 10 * kSecond;
  c.max_retries = 2;
  c.first_counter = 1;
  c.authenticator = auth;
  c.store = store;
  c.record_key = kRecordKey;
  return c;
}

}  // namespace

// ------------------------------------------------------------------------------------------------
TEST_GROUP(AuthLink) {
  FakeModem modem;
  Link link{modem};
  SipHashAuthenticator auth;
  hal::TimeUs now = 0;
  void setup() override {
    CHECK(auth.set_key_hex(kTestKeyHex, 32) == Status::Ok);
    CHECK(link.configure(config_for(kFollower, &auth)) == Status::Ok);
  }
  void deliver(const hal::ModemFrame& f) {
    modem.inbox.push_back(f);
    now += kSecond;
    link.poll(now);
  }
  // The three rejection reasons of a genuine-looking frame, each in its own counter.
  void check_reasons(std::uint32_t forged, std::uint32_t replayed, std::uint32_t old) {
    UNSIGNED_LONGS_EQUAL(forged, link.counters().forged());
    UNSIGNED_LONGS_EQUAL(replayed, link.counters().duplicates);
    UNSIGNED_LONGS_EQUAL(old, link.counters().stale);
  }
};

TEST(AuthLink, GenuineFrameAcceptedAndItsAckIsTagged) {
  deliver(sealed(Message::of(a_request()), 5));
  ReceivedMessage r;
  CHECK_TRUE(link.receive(r));
  UNSIGNED_LONGS_EQUAL(5, r.header.counter);
  LONGS_EQUAL(7, r.message.request.request_id);
  check_reasons(0, 0, 0);
  // The ack the link sent carries SipHash-2-4 of its bytes 0..21 under the shared key.
  LONGS_EQUAL(1, static_cast<long>(modem.sent.size()));
  const hal::ModemFrame& ack = modem.sent[0];
  CHECK(tag_bytes_of(ack) == siphash24(key_of(kTestKeyHex), ack.bytes, 22));
  CHECK(tag_bytes_of(ack) != 0);
}

TEST(AuthLink, EveryFrameSentCarriesItsTag) {
  for (int i = 0; i < 3; ++i) CHECK(link.send(Message::of(a_proceed()), kBroadcastId, now).ok());
  for (int i = 0; i < 3; ++i) link.poll(now += kSecond);
  LONGS_EQUAL(3, static_cast<long>(modem.sent.size()));
  for (const hal::ModemFrame& f : modem.sent) {
    CHECK(tag_bytes_of(f) == siphash24(key_of(kTestKeyHex), f.bytes, 22));
    DecodedFrame d;
    CHECK(decode_frame(f, d) == FrameError::None);  // the CRC was recomputed over the tag
  }
}

TEST(AuthLink, ForgedTagRejectedCountedNeverDelivered) {
  // A frame sealed under another key (an intruder with a modem), with a counter far ahead:
  // rejected as a forgery, not delivered, not acked, and it does not move the replay window.
  deliver(sealed(Message::of(a_request()), 0xFFFFFF00u, kOtherKeyHex));
  LONGS_EQUAL(0, delivered(link));
  LONGS_EQUAL(0, static_cast<long>(modem.sent.size()));
  check_reasons(1, 0, 0);
  // A genuine frame with a tag moved onto other header bytes (destination, counter): forged.
  hal::ModemFrame moved = sealed(Message::of(a_request()), 9);
  const std::uint64_t tag = tag_bytes_of(moved);
  moved.bytes[6] = static_cast<std::uint8_t>(moved.bytes[6] + 1);  // counter 10, old tag
  write_tag(moved, tag);                                           // valid CRC
  deliver(moved);
  // A frame with no tag at all (zeros), and one whose payload is garbage (type 9) with a wrong
  // tag: both forgeries, counted as such, never parsed.
  hal::ModemFrame untagged;
  CHECK(encode_frame(Message::of(a_request()), kLeader, kFollower, 11, untagged) == Status::Ok);
  deliver(untagged);
  hal::ModemFrame garbage = sealed(Message::of(a_request()), 12);
  garbage.bytes[0] = static_cast<std::uint8_t>((kFrameVersion << 4) | 9);
  write_tag(garbage, 0x0123456789ABCDEFull);
  deliver(garbage);
  LONGS_EQUAL(0, delivered(link));
  check_reasons(4, 0, 0);
  UNSIGNED_LONGS_EQUAL(0, rejected(link, FrameError::UnknownType));
  UNSIGNED_LONGS_EQUAL(0, link.counters().received);
  // The window did not move: a genuine frame with a low counter still gets in.
  deliver(sealed(Message::of(a_request()), 3));
  LONGS_EQUAL(1, delivered(link));
  check_reasons(4, 0, 0);
}

// The whole 64-bit tag is compared: a forger who got the low half right (a 32-bit guess, or a
// tag truncated on the way) is still refused, and so is one with only the low half wrong.
TEST(AuthLink, TagWrongInEitherHalfIsAForgery) {
  for (const std::uint64_t flip : {0x0000000100000000ull, 0x8000000000000000ull, 0x0000000000000001ull}) {
    hal::ModemFrame f = sealed(Message::of(a_request()), 30);
    write_tag(f, tag_bytes_of(f) ^ flip);  // valid CRC
    deliver(f);
  }
  LONGS_EQUAL(0, delivered(link));
  check_reasons(3, 0, 0);
  deliver(sealed(Message::of(a_request()), 30));  // the genuine frame still gets in
  LONGS_EQUAL(1, delivered(link));
}

TEST(AuthLink, ReplayedCounterRejectedCountedNeverDelivered) {
  const hal::ModemFrame genuine = sealed(Message::of(a_request()), 20);
  deliver(genuine);
  LONGS_EQUAL(1, delivered(link));
  for (int i = 0; i < 3; ++i) deliver(genuine);  // a recorded frame played back, byte for byte
  LONGS_EQUAL(0, delivered(link));
  check_reasons(0, 3, 0);
  // Also an in-window replay after newer frames (counter 20 while 25 is the newest).
  deliver(sealed(Message::of(a_status()), 25));
  LONGS_EQUAL(1, delivered(link));
  deliver(genuine);
  LONGS_EQUAL(0, delivered(link));
  check_reasons(0, 4, 0);
}

TEST(AuthLink, OldCounterRejectedCountedNeverDelivered) {
  const hal::ModemFrame captured = sealed(Message::of(a_request()), 100);
  deliver(captured);
  LONGS_EQUAL(1, delivered(link));
  // The leader moves on past the window (its heartbeats), then the captured frame comes back.
  for (std::uint32_t c = 101; c <= 100 + kReplayWindow; ++c) {
    deliver(sealed(Message::of(a_status()), c));
    LONGS_EQUAL(1, delivered(link));
  }
  deliver(captured);
  // A genuine frame never seen but below the window (e.g. held back by an attacker) is old too.
  deliver(sealed(Message::of(a_request()), 50));
  LONGS_EQUAL(0, delivered(link));
  check_reasons(0, 0, 2);
}

TEST(AuthLink, ChannelCorruptionIsCountedAsCrcNotForgery) {
  const hal::ModemFrame genuine = sealed(Message::of(a_request()), 7);
  // Every single-bit error, tag bytes included.
  for (std::size_t bit = 0; bit < 8 * kFrameBytes; ++bit) {
    hal::ModemFrame f = genuine;
    f.bytes[bit / 8] = static_cast<std::uint8_t>(f.bytes[bit / 8] ^ (0x80u >> (bit % 8)));
    deliver(f);
  }
  // Every burst of up to 16 bits (CRC-16 detects them all), from random content, at every start.
  Pcg32 rng(7, 1);
  std::uint32_t bursts = 0;
  for (std::size_t start = 0; start + 16 <= 8 * kFrameBytes; start += 3) {
    hal::ModemFrame f = genuine;
    const std::uint32_t len = 2 + rng.bounded(15);  // 2..16 bits, first and last flipped
    const std::uint32_t pattern = rng.next_u32() | 1u | (1u << (len - 1));
    for (std::uint32_t i = 0; i < len; ++i) {
      if ((pattern >> i) & 1u) {
        const std::size_t b = start + i;
        f.bytes[b / 8] = static_cast<std::uint8_t>(f.bytes[b / 8] ^ (0x80u >> (b % 8)));
      }
    }
    deliver(f);
    ++bursts;
  }
  LONGS_EQUAL(0, delivered(link));
  check_reasons(0, 0, 0);
  // Flips in the 4 version bits are refused before the CRC (a later version may move it).
  const std::uint32_t version = rejected(link, FrameError::UnknownVersion);
  UNSIGNED_LONGS_EQUAL(8 * kFrameBytes + bursts, rejected(link, FrameError::BadCrc) + version);
  CHECK(version >= 4);
  // The intact frame still gets in: the errors did not touch the replay window.
  deliver(genuine);
  LONGS_EQUAL(1, delivered(link));
}

TEST(AuthLink, KeylessAuthenticatorRefused) {
  SipHashAuthenticator none;
  Link other{modem};
  CHECK(other.configure(config_for(kFollower, &none)) == Status::NotReady);
  // A key cleared while running: nothing is sealed or accepted any more.
  auth.clear();
  CHECK(link.send(Message::of(a_proceed()), kLeader, now).status() == Status::NotReady);
  deliver(sealed(Message::of(a_request()), 5));
  LONGS_EQUAL(0, delivered(link));
  check_reasons(1, 0, 0);
}

TEST(AuthLink, TwoAuthenticatedLinksTalk) {
  FakeModem leader_modem;
  Link leader{leader_modem};
  SipHashAuthenticator leader_auth;
  CHECK(leader_auth.set_key_hex(kTestKeyHex, 32) == Status::Ok);
  CHECK(leader.configure(config_for(kLeader, &leader_auth)) == Status::Ok);
  CHECK(leader.send(Message::of(a_request()), kFollower, 0).ok());
  for (int i = 0; i < 4; ++i) {
    leader.poll(now += kSecond);
    for (const hal::ModemFrame& f : leader_modem.sent) modem.inbox.push_back(f);
    leader_modem.sent.clear();
    link.poll(now);
    for (const hal::ModemFrame& f : modem.sent) leader_modem.inbox.push_back(f);
    modem.sent.clear();
  }
  LONGS_EQUAL(1, delivered(link));
  UNSIGNED_LONGS_EQUAL(1, leader.counters().acked);
  check_reasons(0, 0, 0);
  UNSIGNED_LONGS_EQUAL(0, leader.counters().forged());
}

// ------------------------------------------------------------------------------------------------
TEST_GROUP(AuthRestart) {
  FakeMissionData md;
  SipHashAuthenticator auth;
  hal::TimeUs now = 0;
  void setup() override { CHECK(auth.set_key_hex(kTestKeyHex, 32) == Status::Ok); }
  // One life of the follower's firmware: configure from the store, send `frames` broadcasts
  // and answer `requests` leader requests (acks also consume counters); returns every counter
  // it put on the air. The Link object is then dropped without any shutdown: a crash.
  std::vector<std::uint32_t> life(int frames, int requests, std::uint32_t& leader_counter) {
    FakeModem modem;
    Link link{modem};
    CHECK(link.configure(config_for(kFollower, &auth, &md)) == Status::Ok);
    for (int i = 0; i < frames || requests > 0; ++i) {
      if (requests > 0) {
        modem.inbox.push_back(sealed(Message::of(a_request()), ++leader_counter));
        --requests;
      }
      if (i < frames) CHECK(link.send(Message::of(a_proceed()), kBroadcastId, now).ok());
      // One frame goes on the air per poll: poll until nothing waits.
      for (int k = 0; k < 4 && (k == 0 || link.frames_pending() + link.acks_pending() > 0); ++k) {
        link.poll(now += kSecond);
      }
      (void)delivered(link);
    }
    for (int i = 0; i < 4; ++i) link.poll(now += kSecond);  // flush queued acks
    std::vector<std::uint32_t> counters;
    for (const hal::ModemFrame& f : modem.sent) counters.push_back(counter_of(f));
    return counters;
  }
  std::uint64_t stored_bound() {
    const std::vector<std::uint8_t>& r = md.records.at(kRecordKey);
    std::uint64_t b = 0;
    for (std::size_t i = 2; i < 10; ++i) b = (b << 8) | r[i];
    return b;
  }
};

TEST(AuthRestart, CrashAtAnyPointNeverReusesACounter) {
  // Crash after 0..80 frames, then a second life: its counters are all above the first's.
  for (int crash_after = 0; crash_after <= 80; ++crash_after) {
    md = FakeMissionData{};
    std::uint32_t leader_counter = 0;
    const std::vector<std::uint32_t> first = life(crash_after, crash_after % 7, leader_counter);
    const std::vector<std::uint32_t> second = life(5, 1, leader_counter);
    const std::uint32_t max_first = first.empty() ? 0 : *std::max_element(first.begin(), first.end());
    for (std::uint32_t c : second) CHECK(c > max_first);
    // Every counter used is below the bound stored before it went on the air.
    for (std::uint32_t c : second) CHECK(c < stored_bound());
  }
}

TEST(AuthRestart, ManyRestartsAllCountersUniqueAndFewStores) {
  std::set<std::uint32_t> seen;
  std::uint32_t leader_counter = 0;
  std::size_t frames = 0;
  Pcg32 rng(11, 2);
  for (int restart = 0; restart < 20; ++restart) {
    const std::vector<std::uint32_t> c =
        life(static_cast<int>(rng.bounded(60)), static_cast<int>(rng.bounded(5)), leader_counter);
    for (std::uint32_t x : c) CHECK_TRUE(seen.insert(x).second);  // never reused
    frames += c.size();
  }
  // Reserving 32 ahead at a low-water mark of 16: about one store per 16 counters plus one per
  // boot, and one per accepted leader frame (its replay window) -- not one per frame sent.
  CHECK(md.store_calls <= static_cast<int>(frames / 16 + 20 + 20 * 5 + 20));
  CHECK(frames > 400);
}

TEST(AuthRestart, RefusedStoreMeansNoFrameOnTheAir) {
  md.refuse = true;
  FakeModem modem;
  Link link{modem};
  CHECK(link.configure(config_for(kFollower, &auth, &md)) == Status::Ok);
  CHECK(link.send(Message::of(a_proceed()), kBroadcastId, 0).status() == Status::NotReady);
  link.poll(kSecond);
  LONGS_EQUAL(0, static_cast<long>(modem.sent.size()));
  UNSIGNED_LONGS_EQUAL(1, link.counters().counter_unreserved);
  CHECK(link.counters().record_store_failed >= 2);
  // The store comes back: the next poll reserves, and the first counter is used.
  md.refuse = false;
  link.poll(2 * kSecond);
  const Result<std::uint32_t> c = link.send(Message::of(a_proceed()), kBroadcastId, 2 * kSecond);
  CHECK(c.ok());
  UNSIGNED_LONGS_EQUAL(1, c.value());
  // The store fails again: the link keeps to the block it reserved, then stops.
  md.refuse = true;
  const std::uint64_t bound = stored_bound();
  int accepted = 0;
  for (int i = 0; i < 100; ++i) {
    const Result<std::uint32_t> r = link.send(Message::of(a_proceed()), kBroadcastId, 3 * kSecond);
    if (r.ok()) {
      CHECK(r.value() < bound);
      ++accepted;
    }
    link.poll(3 * kSecond + i);
  }
  LONGS_EQUAL(static_cast<long>(bound) - 2, accepted);
  for (const hal::ModemFrame& f : modem.sent) CHECK(counter_of(f) < bound);
}

TEST(AuthRestart, ReceiverRestartRejectsReplaysOfFramesFromBefore) {
  const hal::ModemFrame old = sealed(Message::of(a_request()), 5);
  const hal::ModemFrame newest = sealed(Message::of(a_request()), 40);
  {
    FakeModem modem;
    Link link{modem};
    CHECK(link.configure(config_for(kFollower, &auth, &md)) == Status::Ok);
    modem.inbox.push_back(old);
    modem.inbox.push_back(newest);
    link.poll(kSecond);
    LONGS_EQUAL(2, delivered(link));
  }  // crash
  FakeModem modem;
  Link link{modem};
  CHECK(link.configure(config_for(kFollower, &auth, &md)) == Status::Ok);
  modem.inbox.push_back(newest);  // replayed after the restart
  modem.inbox.push_back(old);
  link.poll(2 * kSecond);
  LONGS_EQUAL(0, delivered(link));
  UNSIGNED_LONGS_EQUAL(1, link.counters().duplicates);
  UNSIGNED_LONGS_EQUAL(1, link.counters().stale);
  modem.inbox.push_back(sealed(Message::of(a_request()), 41));  // the leader carries on
  link.poll(3 * kSecond);
  LONGS_EQUAL(1, delivered(link));
}

TEST(AuthRestart, RecordLayoutIsTheDocumentedOne) {
  FakeModem modem;
  Link link{modem};
  CHECK(link.configure(config_for(kFollower, &auth, &md)) == Status::Ok);
  modem.inbox.push_back(sealed(Message::of(a_status()), 0x01020304u));
  link.poll(kSecond);
  const std::vector<std::uint8_t>& r = md.records.at(kRecordKey);
  // 'L', format 1, bound 1 + 32 (u64 BE), 1 peer: id 1, newest 0x01020304 (BE), seen 1 (BE),
  // CRC-16/CCITT-FALSE (BE) computed here bit by bit.
  std::vector<std::uint8_t> want = {0x4C, 1, 0, 0, 0, 0, 0, 0, 0, 33, 1, kLeader, 1, 2, 3, 4, 0, 0, 0, 1};
  std::uint16_t crc = 0xFFFF;
  for (std::uint8_t b : want) {
    crc = static_cast<std::uint16_t>(crc ^ (b << 8));
    for (int i = 0; i < 8; ++i) crc = static_cast<std::uint16_t>((crc & 0x8000) ? (crc << 1) ^ 0x1021 : crc << 1);
  }
  want.push_back(static_cast<std::uint8_t>(crc >> 8));
  want.push_back(static_cast<std::uint8_t>(crc));
  LONGS_EQUAL(static_cast<long>(want.size()), static_cast<long>(r.size()));
  MEMCMP_EQUAL(want.data(), r.data(), want.size());
}

TEST(AuthRestart, CorruptRecordRefusesToConfigure) {
  FakeModem modem;
  {
    Link link{modem};
    CHECK(link.configure(config_for(kFollower, &auth, &md)) == Status::Ok);
  }
  const std::vector<std::uint8_t> good = md.records.at(kRecordKey);
  for (std::size_t i = 0; i < good.size(); ++i) {
    md.records[kRecordKey] = good;
    md.records[kRecordKey][i] ^= 0x10;
    Link link{modem};
    CHECK(link.configure(config_for(kFollower, &auth, &md)) == Status::Corrupt);
    CHECK(link.send(Message::of(a_proceed()), kBroadcastId, 0).status() == Status::NotReady);
  }
  md.records[kRecordKey] = std::vector<std::uint8_t>(good.begin(), good.end() - 1);  // torn
  Link link{modem};
  CHECK(link.configure(config_for(kFollower, &auth, &md)) == Status::Corrupt);
}

TEST(AuthRestart, LegacyAppRecordResumesAfterIt) {
  // The 4-byte little-endian record the app wrote before the link kept its own: R = 100.
  md.records[kRecordKey] = {100, 0, 0, 0};
  FakeModem modem;
  Link link{modem};
  CHECK(link.configure(config_for(kFollower, &auth, &md)) == Status::Ok);
  const Result<std::uint32_t> c = link.send(Message::of(a_proceed()), kBroadcastId, 0);
  CHECK(c.ok());
  UNSIGNED_LONGS_EQUAL(101, c.value());
}

TEST(AuthRestart, ConfiguredFirstCounterAboveTheRecordWins) {
  md.records[kRecordKey] = {100, 0, 0, 0};
  FakeModem modem;
  Link link{modem};
  LinkConfig c = config_for(kFollower, &auth, &md);
  c.first_counter = 5000;
  CHECK(link.configure(c) == Status::Ok);
  UNSIGNED_LONGS_EQUAL(5000, link.send(Message::of(a_proceed()), kBroadcastId, 0).value());
}

TEST(AuthRestart, AllCountersReservedMeansSilence) {
  FakeModem modem;
  {
    Link link{modem};
    LinkConfig c = config_for(kFollower, &auth, &md);
    c.first_counter = 0xFFFFFFF0u;
    CHECK(link.configure(c) == Status::Ok);
    CHECK(stored_bound() == (std::uint64_t{1} << 32));  // reservation saturates at 2^32
  }
  Link link{modem};
  CHECK(link.configure(config_for(kFollower, &auth, &md)) == Status::Ok);
  CHECK(link.send(Message::of(a_proceed()), kBroadcastId, 0).status() == Status::Full);
  UNSIGNED_LONGS_EQUAL(1, link.counters().counter_exhausted);
}
