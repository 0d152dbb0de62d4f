// Comms link: retries until acknowledged then stops, gives up after max retries, acks what it
// receives, ignores duplicates (re-acking them) and stale frames, survives a busy modem, counts
// every rejection by reason. The peer is played by the test with encode_frame directly.
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "firmware/comms/frame_codec.hpp"
#include "firmware/comms/link.hpp"
#include "hal/interfaces.hpp"
#include "tests/support/fakes.hpp"

#include <CppUTest/TestHarness.h>

using namespace rdv;
using namespace rdv::comms;

namespace {

using test::FakeModem;

constexpr std::uint8_t kLeader = 1;
constexpr std::uint8_t kFollower = 2;
constexpr hal::TimeUs kRetryUs = 10'000'000;
constexpr hal::TimeUs kSecond = 1'000'000;

LinkConfig follower_config(std::uint8_t max_retries = 3) {
  LinkConfig c;
  c.own_id = kFollower;
  c.retry_interval_us = kRetryUs;
  c.max_retries = max_retries;
  c.first_counter = 1;
  c.insecure_no_auth = true;  // these tests mean an unauthenticated link (LinkNoKey: the default)
  return c;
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

// A frame as the leader would send it (independently of the Link under test).
hal::ModemFrame from_leader(const Message& m, std::uint32_t counter, std::uint8_t dst = kFollower,
                            std::uint8_t src = kLeader) {
  hal::ModemFrame f;
  CHECK(encode_frame(m, src, dst, counter, f) == Status::Ok);
  return f;
}
hal::ModemFrame ack_from_leader(std::uint32_t acked, std::uint32_t counter) {
  Ack a;
  a.acked_counter = acked;
  return from_leader(Message::of(a), counter);
}

DecodedFrame decode_sent(const hal::ModemFrame& f) {
  DecodedFrame d;
  CHECK(decode_frame(f, d) == FrameError::None);
  return d;
}

std::uint32_t rejected(const Link& l, FrameError e) { return l.counters().rejected[static_cast<std::size_t>(e)]; }

// Polls from `from_us` to `to_us` (exclusive) every 100 ms, like a 10 Hz modem task.
void poll_span(Link& link, hal::TimeUs from_us, hal::TimeUs to_us) {
  for (hal::TimeUs t = from_us; t < to_us; t += kSecond / 10) link.poll(t);
}

}  // namespace

// ------------------------------------------------------------------------------------------------
TEST_GROUP(LinkSend) {
  FakeModem modem;
  Link link{modem};
  void setup() override { CHECK(link.configure(follower_config()) == Status::Ok); }
};

TEST(LinkSend, RetriesUntilAckedThenStops) {
  const Result<std::uint32_t> sent = link.send(Message::of(a_proceed()), kLeader, 0);
  CHECK(sent.ok());
  UNSIGNED_LONGS_EQUAL(1, sent.value());
  poll_span(link, 0, kRetryUs);  // first transmission at t = 0, nothing more inside the interval
  LONGS_EQUAL(1, modem.sent.size());
  poll_span(link, kRetryUs, kRetryUs + kSecond);  // one retry at the interval
  LONGS_EQUAL(2, modem.sent.size());
  MEMCMP_EQUAL(modem.sent[0].bytes, modem.sent[1].bytes, 32);  // same frame, same counter
  const DecodedFrame d = decode_sent(modem.sent[0]);
  CHECK(d.header.type == MessageType::Proceed);
  LONGS_EQUAL(kFollower, d.header.source_id);
  LONGS_EQUAL(kLeader, d.header.destination_id);

  modem.inbox.push_back(ack_from_leader(sent.value(), 500));
  poll_span(link, kRetryUs + kSecond, 20 * kRetryUs);
  LONGS_EQUAL(2, modem.sent.size());  // acknowledged: never sent again
  UNSIGNED_LONGS_EQUAL(1, link.counters().sent);
  UNSIGNED_LONGS_EQUAL(1, link.counters().retried);
  UNSIGNED_LONGS_EQUAL(1, link.counters().acked);
  UNSIGNED_LONGS_EQUAL(0, link.counters().given_up);
  SendOutcome o;
  CHECK_TRUE(link.pop_outcome(o));
  CHECK_TRUE(o.delivered);
  UNSIGNED_LONGS_EQUAL(sent.value(), o.counter);
  LONGS_EQUAL(2, o.transmissions);
  CHECK_FALSE(link.pop_outcome(o));
  LONGS_EQUAL(0, link.frames_pending());
}

TEST(LinkSend, GivesUpAfterMaxRetries) {
  const Result<std::uint32_t> sent = link.send(Message::of(a_proceed()), kLeader, 0);
  CHECK(sent.ok());
  poll_span(link, 0, 3 * kRetryUs + kRetryUs / 2);  // t = 0, 10, 20, 30 s: 1 + 3 retries
  LONGS_EQUAL(4, modem.sent.size());
  UNSIGNED_LONGS_EQUAL(0, link.counters().given_up);
  poll_span(link, 3 * kRetryUs + kRetryUs / 2, 10 * kRetryUs);  // the last retry's interval ends
  LONGS_EQUAL(4, modem.sent.size());
  UNSIGNED_LONGS_EQUAL(1, link.counters().sent);
  UNSIGNED_LONGS_EQUAL(3, link.counters().retried);
  UNSIGNED_LONGS_EQUAL(1, link.counters().given_up);
  UNSIGNED_LONGS_EQUAL(0, link.counters().acked);
  SendOutcome o;
  CHECK_TRUE(link.pop_outcome(o));
  CHECK_FALSE(o.delivered);
  LONGS_EQUAL(4, o.transmissions);
  LONGS_EQUAL(0, link.frames_pending());
  // A late ack for the abandoned frame matches nothing.
  modem.inbox.push_back(ack_from_leader(sent.value(), 900));
  link.poll(11 * kRetryUs);
  UNSIGNED_LONGS_EQUAL(1, link.counters().unmatched_acks);
}

TEST(LinkSend, RetryLimitsAtTheEndsOfTheirRange) {
  CHECK(link.configure(follower_config(0)) == Status::Ok);  // no retries: one transmission
  CHECK(link.send(Message::of(a_proceed()), kLeader, 0).ok());
  poll_span(link, 0, 5 * kRetryUs);
  LONGS_EQUAL(1, modem.sent.size());
  UNSIGNED_LONGS_EQUAL(1, link.counters().given_up);
  CHECK(link.configure(follower_config(255)) == Status::Ok);  // 1 + 255 transmissions
  modem.sent.clear();
  CHECK(link.send(Message::of(a_proceed()), kLeader, 0).ok());
  for (hal::TimeUs t = 0; t <= 300 * kRetryUs; t += kRetryUs) link.poll(t);
  LONGS_EQUAL(256, modem.sent.size());
  UNSIGNED_LONGS_EQUAL(1, link.counters().given_up);
  SendOutcome o;
  CHECK_TRUE(link.pop_outcome(o));
  LONGS_EQUAL(256, o.transmissions);
}

TEST(LinkSend, AckFromAnotherSourceOrForAnotherCounterDoesNotComplete) {
  const std::uint32_t c = link.send(Message::of(a_proceed()), kLeader, 0).value();
  link.poll(0);
  Ack a;
  a.acked_counter = c;
  modem.inbox.push_back(from_leader(Message::of(a), 10, kFollower, 3));  // vehicle 3, not 1
  modem.inbox.push_back(ack_from_leader(c + 1, 11));
  link.poll(kSecond);
  UNSIGNED_LONGS_EQUAL(2, link.counters().unmatched_acks);
  LONGS_EQUAL(1, link.frames_pending());
}

TEST(LinkSend, BusyModemKeepsTheFrameAndRetriesLater) {
  modem.busy = true;
  const std::uint32_t c = link.send(Message::of(a_proceed()), kLeader, 0).value();
  poll_span(link, 0, 5 * kSecond);
  LONGS_EQUAL(0, modem.sent.size());
  UNSIGNED_LONGS_EQUAL(50, link.counters().busy);
  UNSIGNED_LONGS_EQUAL(0, link.counters().sent);
  modem.busy = false;
  link.poll(5 * kSecond);
  LONGS_EQUAL(1, modem.sent.size());
  UNSIGNED_LONGS_EQUAL(1, link.counters().sent);
  UNSIGNED_LONGS_EQUAL(0, link.counters().retried);  // a refused hand-over is not a retry
  // The retry interval runs from the actual hand-over at 5 s, not from the send() at 0 s.
  poll_span(link, 5 * kSecond + 1, 5 * kSecond + kRetryUs);
  LONGS_EQUAL(1, modem.sent.size());
  link.poll(5 * kSecond + kRetryUs);
  LONGS_EQUAL(2, modem.sent.size());
  UNSIGNED_LONGS_EQUAL(c, decode_sent(modem.sent[1]).header.counter);
}

TEST(LinkSend, BroadcastIsSentOnceAndNeverRetried) {
  CHECK(link.send(Message::of(a_proceed()), kBroadcastId, 0).ok());
  poll_span(link, 0, 10 * kRetryUs);
  LONGS_EQUAL(1, modem.sent.size());
  UNSIGNED_LONGS_EQUAL(0, link.counters().retried);
  LONGS_EQUAL(0, link.frames_pending());
  SendOutcome o;
  CHECK_FALSE(link.pop_outcome(o));  // outcomes are for reliable frames only
}

TEST(LinkSend, RefusesWhatItCannotSendWithoutConsumingACounter) {
  Proceed bad = a_proceed();
  bad.follower_depth_m = 1200.0;
  CHECK(link.send(Message::of(bad), kLeader, 0).status() == Status::OutOfRange);
  bad.follower_depth_m = std::numeric_limits<double>::quiet_NaN();
  CHECK(link.send(Message::of(bad), kLeader, 0).status() == Status::NotFinite);
  CHECK(link.send(Message::of(Ack{}), kLeader, 0).status() == Status::InvalidArgument);
  CHECK(link.send(Message::of(a_proceed()), kFollower, 0).status() == Status::InvalidArgument);
  UNSIGNED_LONGS_EQUAL(1, link.next_counter());
  for (std::size_t i = 0; i < cap::kModemTxQueue; ++i) {
    UNSIGNED_LONGS_EQUAL(i + 1, link.send(Message::of(a_proceed()), kLeader, 0).value());
  }
  CHECK(link.send(Message::of(a_proceed()), kLeader, 0).status() == Status::Full);
  UNSIGNED_LONGS_EQUAL(1, link.counters().tx_queue_full);
}

TEST(LinkSend, FramesGoOutOldestFirstOnePerPoll) {
  const std::uint32_t a = link.send(Message::of(a_proceed()), kLeader, 0).value();
  const std::uint32_t b = link.send(Message::of(a_proceed()), kLeader, 0).value();
  link.poll(0);
  LONGS_EQUAL(1, modem.sent.size());
  link.poll(1);
  LONGS_EQUAL(2, modem.sent.size());
  UNSIGNED_LONGS_EQUAL(a, decode_sent(modem.sent[0]).header.counter);
  UNSIGNED_LONGS_EQUAL(b, decode_sent(modem.sent[1]).header.counter);
}

TEST(LinkSend, CounterIsNeverReusedAfterItRunsOut) {
  LinkConfig c = follower_config();
  c.first_counter = 0xFFFFFFFEu;
  CHECK(link.configure(c) == Status::Ok);
  UNSIGNED_LONGS_EQUAL(0xFFFFFFFEu, link.send(Message::of(a_proceed()), kLeader, 0).value());
  UNSIGNED_LONGS_EQUAL(0xFFFFFFFFu, link.send(Message::of(a_proceed()), kLeader, 0).value());
  CHECK(link.send(Message::of(a_proceed()), kLeader, 0).status() == Status::Full);
  UNSIGNED_LONGS_EQUAL(1, link.counters().counter_exhausted);
}

TEST(LinkSend, ConfigurationIsValidated) {
  Link other{modem};
  CHECK(other.send(Message::of(a_proceed()), kLeader, 0).status() == Status::NotReady);
  LinkConfig c = follower_config();
  c.own_id = kBroadcastId;
  CHECK(other.configure(c) == Status::InvalidArgument);
  c = follower_config();
  c.retry_interval_us = 0;
  CHECK(other.configure(c) == Status::InvalidArgument);
  c = follower_config();
  c.first_counter = 0;
  CHECK(other.configure(c) == Status::InvalidArgument);
}

// ------------------------------------------------------------------------------------------------
// Fail closed (docs/security.md): no authenticator and no insecure_no_auth: nothing in, nothing out.
TEST_GROUP(LinkNoKey) {
  FakeModem modem;
  Link link{modem};
  void setup() override {
    LinkConfig c = follower_config();
    c.insecure_no_auth = false;
    CHECK(link.configure(c) == Status::Ok);
  }
};

TEST(LinkNoKey, EveryFrameIsRefusedAndCountedNothingSent) {
  CHECK_TRUE(link.refuses_all());
  modem.inbox.push_back(from_leader(Message::of(a_request()), 100));
  modem.inbox.push_back(ack_from_leader(1, 101));
  hal::ModemFrame bad = from_leader(Message::of(a_request()), 102);
  bad.bytes[3] ^= 0x01;  // a corrupted frame is refused for the missing key first
  modem.inbox.push_back(bad);
  link.poll(0);
  ReceivedMessage r;
  CHECK_FALSE(link.receive(r));
  UNSIGNED_LONGS_EQUAL(3, link.counters().rejected_no_key);
  UNSIGNED_LONGS_EQUAL(3, link.counters().rejected_total());
  UNSIGNED_LONGS_EQUAL(0, link.counters().received);
  UNSIGNED_LONGS_EQUAL(0, link.counters().corrupted());
  CHECK(link.send(Message::of(a_proceed()), kLeader, 0).status() == Status::NotReady);
  for (int i = 0; i < 5; ++i) link.poll(static_cast<hal::TimeUs>(i) * kRetryUs);
  LONGS_EQUAL(0, modem.sent.size());
  UNSIGNED_LONGS_EQUAL(0, link.counters().sent);
}

TEST(LinkNoKey, TheInsecureFlagTalksUnauthenticated) {
  Link insecure{modem};
  CHECK(insecure.configure(follower_config()) == Status::Ok);
  CHECK_FALSE(insecure.refuses_all());
  modem.inbox.push_back(from_leader(Message::of(a_request()), 100));
  insecure.poll(0);
  ReceivedMessage r;
  CHECK_TRUE(insecure.receive(r));
  CHECK(insecure.send(Message::of(a_proceed()), kLeader, 0).ok());
  insecure.poll(1);
  UNSIGNED_LONGS_EQUAL(0, insecure.counters().rejected_no_key);
  UNSIGNED_LONGS_EQUAL(2, modem.sent.size());  // the ack, then the proceed
}

// ------------------------------------------------------------------------------------------------
TEST_GROUP(LinkReceive) {
  FakeModem modem;
  Link link{modem};
  void setup() override { CHECK(link.configure(follower_config()) == Status::Ok); }
  // Ack frames the follower sent, as (acked counter) in order.
  std::vector<std::uint32_t> acks_sent() {
    std::vector<std::uint32_t> v;
    for (const hal::ModemFrame& f : modem.sent) {
      const DecodedFrame d = decode_sent(f);
      if (d.header.type == MessageType::Ack) {
        LONGS_EQUAL(kLeader, d.header.destination_id);
        v.push_back(d.message.ack.acked_counter);
      }
    }
    return v;
  }
};

TEST(LinkReceive, DeliversARequestAndAcknowledgesIt) {
  hal::ModemFrame f = from_leader(Message::of(a_request()), 100);
  f.time_us = 1234;
  modem.inbox.push_back(f);
  link.poll(0);
  ReceivedMessage r;
  CHECK_TRUE(link.receive(r));
  CHECK(r.message.type == MessageType::RendezvousRequest);
  LONGS_EQUAL(7, r.message.request.request_id);
  DOUBLES_EQUAL(1800.0, r.message.request.rendezvous_time_s, 0.0);
  UNSIGNED_LONGS_EQUAL(100, r.header.counter);
  LONGS_EQUAL(kLeader, r.header.source_id);
  UNSIGNED_LONGS_EQUAL(1234, r.time_us);
  CHECK_FALSE(link.receive(r));
  LONGS_EQUAL(1, acks_sent().size());
  UNSIGNED_LONGS_EQUAL(100, acks_sent()[0]);
  UNSIGNED_LONGS_EQUAL(1, link.counters().received);
  UNSIGNED_LONGS_EQUAL(1, link.counters().acks_sent);
}

TEST(LinkReceive, DuplicateIsIgnoredButReacked) {
  const hal::ModemFrame f = from_leader(Message::of(a_request()), 100);
  modem.inbox.push_back(f);
  link.poll(0);
  modem.inbox.push_back(f);  // the leader missed our ack and resent
  link.poll(kSecond);
  modem.inbox.push_back(f);
  link.poll(2 * kSecond);
  ReceivedMessage r;
  CHECK_TRUE(link.receive(r));
  CHECK_FALSE(link.receive(r));  // delivered once
  UNSIGNED_LONGS_EQUAL(2, link.counters().duplicates);
  UNSIGNED_LONGS_EQUAL(1, link.counters().received);
  LONGS_EQUAL(3, acks_sent().size());  // every copy acked, so the sender stops
}

TEST(LinkReceive, StaleFramesAreIgnoredAndLateOnesInsideTheWindowAccepted) {
  modem.inbox.push_back(from_leader(Message::of(a_request()), 100));
  link.poll(0);
  // 100 - 50 >= the 32-counter window: stale, not delivered (re-acked so the sender stops).
  modem.inbox.push_back(from_leader(Message::of(a_request()), 50));
  link.poll(kSecond);
  // 100 - 69 = 31 < 32 and never seen: a resent frame overtaken by a newer one, accepted.
  modem.inbox.push_back(from_leader(Message::of(a_request()), 69));
  link.poll(2 * kSecond);
  // 100 - 68 = 32: just outside the window.
  modem.inbox.push_back(from_leader(Message::of(a_request()), 68));
  link.poll(3 * kSecond);
  ReceivedMessage r;
  CHECK_TRUE(link.receive(r));
  UNSIGNED_LONGS_EQUAL(100, r.header.counter);
  CHECK_TRUE(link.receive(r));
  UNSIGNED_LONGS_EQUAL(69, r.header.counter);
  CHECK_FALSE(link.receive(r));
  UNSIGNED_LONGS_EQUAL(2, link.counters().stale);
  UNSIGNED_LONGS_EQUAL(2, link.counters().received);
  // The window moves: a jump far ahead forgets the old bitmap, 69 is now stale.
  modem.inbox.push_back(from_leader(Message::of(a_request()), 1000));
  modem.inbox.push_back(from_leader(Message::of(a_request()), 69));
  link.poll(4 * kSecond);
  UNSIGNED_LONGS_EQUAL(3, link.counters().stale);
}

TEST(LinkReceive, CountersArePerSource) {
  modem.inbox.push_back(from_leader(Message::of(a_request()), 100, kFollower, kLeader));
  modem.inbox.push_back(from_leader(Message::of(a_request()), 5, kFollower, 3));
  link.poll(0);
  ReceivedMessage r;
  CHECK_TRUE(link.receive(r));
  CHECK_TRUE(link.receive(r));
  LONGS_EQUAL(3, r.header.source_id);
  UNSIGNED_LONGS_EQUAL(0, link.counters().stale);
}

TEST(LinkReceive, BroadcastIsDeliveredButNotAckedAndOthersTrafficIgnored) {
  modem.inbox.push_back(from_leader(Message::of(a_request()), 10, kBroadcastId));
  modem.inbox.push_back(from_leader(Message::of(a_request()), 11, 9));                   // for vehicle 9
  modem.inbox.push_back(from_leader(Message::of(a_request()), 12, kLeader, kFollower));  // echo
  link.poll(0);
  poll_span(link, 1, kSecond);
  ReceivedMessage r;
  CHECK_TRUE(link.receive(r));
  UNSIGNED_LONGS_EQUAL(10, r.header.counter);
  CHECK_FALSE(link.receive(r));
  LONGS_EQUAL(0, acks_sent().size());
  UNSIGNED_LONGS_EQUAL(2, link.counters().not_for_us);
}

TEST(LinkReceive, RejectionsAreCountedByReasonAndNeverDeliveredOrAcked) {
  const hal::ModemFrame good = from_leader(Message::of(a_request()), 100);
  hal::ModemFrame truncated = good;
  truncated.length = 31;
  hal::ModemFrame oversized = good;
  oversized.length = 40;
  hal::ModemFrame flipped = good;
  flipped.bytes[12] ^= 0x04;
  hal::ModemFrame version = good;
  version.bytes[0] = static_cast<std::uint8_t>(0x20 | (version.bytes[0] & 0x0F));
  hal::ModemFrame tagged = good;  // valid CRC, but a tag with no authenticator configured
  write_tag(tagged, 0xDEADBEEF);
  for (const hal::ModemFrame& f : {truncated, oversized, flipped, version, tagged}) {
    modem.inbox.push_back(f);
  }
  link.poll(0);
  poll_span(link, 1, kSecond);
  ReceivedMessage r;
  CHECK_FALSE(link.receive(r));
  LONGS_EQUAL(0, modem.sent.size());
  UNSIGNED_LONGS_EQUAL(2, rejected(link, FrameError::BadLength));
  UNSIGNED_LONGS_EQUAL(1, rejected(link, FrameError::BadCrc));
  UNSIGNED_LONGS_EQUAL(1, rejected(link, FrameError::UnknownVersion));
  UNSIGNED_LONGS_EQUAL(1, rejected(link, FrameError::BadTag));
  UNSIGNED_LONGS_EQUAL(5, link.counters().rejected_total());
  // A rejected frame does not advance the replay window: the genuine frame still gets in.
  modem.inbox.push_back(good);
  link.poll(kSecond);
  CHECK_TRUE(link.receive(r));
}

TEST(LinkReceive, FullDeliveryQueueDropsWithoutAckSoTheRetryGetsIn) {
  for (std::uint32_t c = 1; c <= cap::kModemRxQueue + 1; ++c) {  // one frame per poll
    modem.inbox.push_back(from_leader(Message::of(a_request()), c));
    link.poll(c * kSecond / 10);  // the mission never reads
  }
  poll_span(link, kSecond, 2 * kSecond);
  UNSIGNED_LONGS_EQUAL(1, link.counters().rx_queue_full);
  UNSIGNED_LONGS_EQUAL(cap::kModemRxQueue, acks_sent().size());
  ReceivedMessage r;
  while (link.receive(r)) {}
  modem.inbox.push_back(from_leader(Message::of(a_request()), cap::kModemRxQueue + 1));
  link.poll(3 * kSecond);
  CHECK_TRUE(link.receive(r));  // not a duplicate: it was never accepted
  UNSIGNED_LONGS_EQUAL(cap::kModemRxQueue + 1, r.header.counter);
}

TEST(LinkReceive, AckBurstBeyondTheAckQueueIsCountedAndRecoveredByRetries) {
  // Eight requests in one poll (impossible at ~3 s per frame, but bounded anyway): four acks
  // queue, four are refused and counted; the senders' retries are re-acked later.
  for (std::uint32_t c = 1; c <= cap::kModemRxQueue; ++c) {
    modem.inbox.push_back(from_leader(Message::of(a_request()), c));
  }
  link.poll(0);
  UNSIGNED_LONGS_EQUAL(cap::kModemRxQueue - cap::kModemAckQueue, link.counters().ack_queue_full);
  poll_span(link, 1, kSecond);
  LONGS_EQUAL(cap::kModemAckQueue, acks_sent().size());
  modem.inbox.push_back(from_leader(Message::of(a_request()), cap::kModemRxQueue));  // a retry
  link.poll(2 * kSecond);
  UNSIGNED_LONGS_EQUAL(1, link.counters().duplicates);
  UNSIGNED_LONGS_EQUAL(cap::kModemRxQueue, acks_sent().back());
}

TEST(LinkReceive, AcksWaitWhileTheModemIsBusy) {
  modem.busy = true;
  modem.inbox.push_back(from_leader(Message::of(a_request()), 100));
  poll_span(link, 0, kSecond);
  LONGS_EQUAL(1, link.acks_pending());
  modem.busy = false;
  link.poll(kSecond);
  LONGS_EQUAL(0, link.acks_pending());
  LONGS_EQUAL(1, acks_sent().size());
}

// ------------------------------------------------------------------------------------------------
// Two links through a channel the test controls: the leader's request and the follower's reply
// both get through a loss pattern, each side acts once per message.
namespace {
struct Channel {
  FakeModem a, b;  // a: leader's modem, b: follower's modem
  std::uint32_t frames = 0;
  std::uint32_t drop_mask = 0;  // bit i: drop the i-th frame put on the water
  void carry() {
    for (auto* m : {&a, &b}) {
      FakeModem& other = (m == &a) ? b : a;
      for (const hal::ModemFrame& f : m->sent) {
        const bool drop = frames < 32 && ((drop_mask >> frames) & 1u);
        ++frames;
        if (!drop) other.inbox.push_back(f);
      }
      m->sent.clear();
    }
  }
};
// A toy keyed checksum standing in for issue 7's MAC, to exercise the hook end to end.
class ToyAuthenticator final : public FrameAuthenticator {
 public:
  explicit ToyAuthenticator(std::uint64_t key) : key_(key) {}
  std::uint64_t tag(const std::uint8_t* bytes, std::size_t length) override {
    std::uint64_t h = key_;
    for (std::size_t i = 0; i < length; ++i) h = (h ^ bytes[i]) * 0x100000001B3ull;
    return h;
  }

 private:
  std::uint64_t key_;
};
}  // namespace

TEST_GROUP(LinkPair) {
  Channel ch;
  Link leader{ch.a};
  Link follower{ch.b};
  void configure(FrameAuthenticator * la, FrameAuthenticator * fa) {
    LinkConfig lc = follower_config(5);
    lc.own_id = kLeader;
    lc.first_counter = 1000;
    lc.authenticator = la;
    LinkConfig fc = follower_config(5);
    fc.authenticator = fa;
    CHECK(leader.configure(lc) == Status::Ok);
    CHECK(follower.configure(fc) == Status::Ok);
  }
  void step(hal::TimeUs t) {
    leader.poll(t);
    follower.poll(t);
    ch.carry();
  }
};

TEST(LinkPair, RequestAndProceedGetThroughLossyChannel) {
  configure(nullptr, nullptr);
  ch.drop_mask = 0b1011;  // request lost, its retry's ack lost, ...
  CHECK(leader.send(Message::of(a_request()), kFollower, 0).ok());
  int requests = 0, proceeds = 0;
  for (hal::TimeUs t = 0; t < 100 * kSecond; t += kSecond / 10) {
    step(t);
    ReceivedMessage r;
    while (follower.receive(r)) {
      ++requests;
      CHECK(follower.send(Message::of(a_proceed()), kLeader, t).ok());
    }
    while (leader.receive(r)) ++proceeds;
  }
  LONGS_EQUAL(1, requests);  // acted on once despite the retries
  LONGS_EQUAL(1, proceeds);
  UNSIGNED_LONGS_EQUAL(1, leader.counters().acked);
  UNSIGNED_LONGS_EQUAL(1, follower.counters().acked);
  CHECK(leader.counters().retried >= 1);
  UNSIGNED_LONGS_EQUAL(0, leader.counters().given_up + follower.counters().given_up);
  LONGS_EQUAL(0, leader.frames_pending() + follower.frames_pending());
}

TEST(LinkPair, AuthenticatorHookSealsAndVerifies) {
  ToyAuthenticator key1(0x1234), key2(0x9999);
  configure(&key1, &key1);
  CHECK(leader.send(Message::of(a_request()), kFollower, 0).ok());
  for (hal::TimeUs t = 0; t < 5 * kSecond; t += kSecond / 10) step(t);
  ReceivedMessage r;
  CHECK_TRUE(follower.receive(r));
  UNSIGNED_LONGS_EQUAL(1, leader.counters().acked);
  // A sender with the wrong key is refused as BadTag, never delivered.
  configure(&key2, &key1);
  CHECK(leader.send(Message::of(a_request()), kFollower, 0).ok());
  for (hal::TimeUs t = 0; t < 5 * kSecond; t += kSecond / 10) step(t);
  CHECK_FALSE(follower.receive(r));
  UNSIGNED_LONGS_EQUAL(1, rejected(follower, FrameError::BadTag));
}
