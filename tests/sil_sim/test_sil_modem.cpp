// Acoustic modem channel: a clean frame arrives exactly range / 1500 m/s + bits / bitrate after
// it was sent; half duplex (busy while transmitting or receiving, a frame arriving while the
// receiver transmits is lost); loss rises with range and size as DUNE's Gaussian profiles say;
// Gilbert-Elliott losses cluster with the chain's conditional probability; bit errors flip
// bits at the BER; records and events; determinism. References: the formulas written out here.
#include <bitset>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include <Eigen/Core>

#include "hal/types.hpp"
#include "sil/sim/modem_channel.hpp"

#include <CppUTest/TestHarness.h>

using namespace rdv;
using namespace rdv::sil::sim;

namespace {

constexpr hal::TimeUs kSec = 1000000u;

hal::ModemFrame frame_of(std::uint8_t length, std::uint8_t fill) {
  hal::ModemFrame f;
  f.length = length;
  for (std::uint8_t i = 0; i < length; ++i) f.bytes[i] = static_cast<std::uint8_t>(fill + 37u * i);
  return f;
}

void place(ModemChannel& ch, const Eigen::Vector3d& leader, const Eigen::Vector3d& follower) {
  ch.set_position(Endpoint::Leader, leader);
  ch.set_position(Endpoint::Follower, follower);
}

// Delivered fraction of n frames sent one every 10 s (never busy).
double delivered_fraction(const ModemChannelParams& p, std::uint64_t seed, double range, std::uint8_t length, int n) {
  ModemChannel ch(p, seed);
  place(ch, Eigen::Vector3d(0, 0, 50), Eigen::Vector3d(range, 0, 50));
  for (int i = 0; i < n; ++i)
    CHECK(ch.transmit(Endpoint::Leader, frame_of(length, 1), static_cast<hal::TimeUs>(i) * 10 * kSec));
  ch.advance(static_cast<hal::TimeUs>(n + 1) * 10 * kSec);
  return static_cast<double>(ch.stats().delivered) / n;
}

}  // namespace

TEST_GROUP(ModemChannel){};

TEST(ModemChannel, CleanFrameDelayIsRangeOverSoundSpeedPlusAirtime) {
  ModemChannel ch(ModemChannelParams::ideal(), 1);
  const Eigen::Vector3d a(0, 0, 50), b(1000, 2000, 150);
  place(ch, a, b);
  const hal::ModemFrame sent = frame_of(32, 9);
  const hal::TimeUs t0 = 10 * kSec;
  CHECK(ch.transmit(Endpoint::Leader, sent, t0));
  const double range = (b - a).norm();
  const double delay_s = range / 1500.0 + 32.0 * 8.0 / 80.0;  // 32 bytes at 80 bit/s = 3.2 s
  DOUBLES_EQUAL(3.2, ch.airtime_s(32), 1e-12);
  const auto arrival = static_cast<hal::TimeUs>(std::llround((10.0 + delay_s) * 1e6));
  hal::ModemFrame got;
  CHECK_FALSE(ch.receive(Endpoint::Follower, arrival - 2, got));
  CHECK(ch.receive(Endpoint::Follower, arrival + 1, got));
  // Within the microsecond rounding of each of the two terms.
  CHECK(got.time_us + 1 >= arrival && got.time_us <= arrival + 1);
  LONGS_EQUAL(32, got.length);
  for (int i = 0; i < 32; ++i) LONGS_EQUAL(sent.bytes[i], got.bytes[i]);
  CHECK_FALSE(ch.receive(Endpoint::Follower, arrival + 2, got));  // popped once
  CHECK_FALSE(ch.receive(Endpoint::Leader, arrival + 2, got));    // not echoed to the sender
  const FrameRecord& r = ch.records().at(0);
  CHECK(r.fate == FrameFate::Delivered);
  DOUBLES_EQUAL(range, r.range_m, 1e-9);
  UNSIGNED_LONGS_EQUAL(t0, r.send_us);
  UNSIGNED_LONGS_EQUAL(got.time_us, r.arrival_us);
  FrameRecord ev;
  CHECK(ch.pop_event(ev));
  LONGS_EQUAL(1, ev.id);
  CHECK_FALSE(ch.pop_event(ev));
}

TEST(ModemChannel, HalfDuplexBusyWhileTransmittingOrReceiving) {
  ModemChannel ch(ModemChannelParams::ideal(), 2);
  place(ch, Eigen::Vector3d(0, 0, 50), Eigen::Vector3d(1500, 0, 50));  // 1 s apart
  const hal::ModemFrame f = frame_of(32, 3);
  CHECK(ch.transmit(Endpoint::Leader, f, 0));  // on the air [0, 3.2) s, at the follower [1, 4.2) s
  CHECK_FALSE(ch.busy(Endpoint::Follower, kSec / 2));
  CHECK(ch.receiving(Endpoint::Follower, 2 * kSec));
  CHECK_FALSE(ch.transmit(Endpoint::Follower, f, 2 * kSec));  // busy receiving
  CHECK(ch.transmitting(Endpoint::Leader, 3 * kSec));
  CHECK_FALSE(ch.transmit(Endpoint::Leader, f, 3 * kSec));    // busy transmitting
  CHECK(ch.transmit(Endpoint::Leader, f, 3200000u));          // free at 3.2 s; at the follower [4.2, 7.4)
  CHECK_FALSE(ch.transmit(Endpoint::Follower, f, 4200000u));  // the second frame starts arriving
  hal::ModemFrame got;
  CHECK(ch.receive(Endpoint::Follower, 4200000u, got));
  UNSIGNED_LONGS_EQUAL(4200000u, got.time_us);
  CHECK(ch.transmit(Endpoint::Follower, f, 7400000u));  // free once the second has arrived
  ch.advance(20 * kSec);
  LONGS_EQUAL(3, ch.stats().busy_refusals);
  LONGS_EQUAL(3, ch.stats().delivered);
  LONGS_EQUAL(0, ch.stats().lost);
}

TEST(ModemChannel, FrameArrivingWhileReceiverTransmitsIsLost) {
  ModemChannel ch(ModemChannelParams::ideal(), 3);
  place(ch, Eigen::Vector3d(0, 0, 50), Eigen::Vector3d(1500, 0, 50));  // 1 s apart
  const hal::ModemFrame f = frame_of(32, 4);
  // Both talk at once: each frame reaches the other while it is still transmitting.
  CHECK(ch.transmit(Endpoint::Leader, f, 0));
  CHECK(ch.transmit(Endpoint::Follower, f, 0));
  ch.advance(10 * kSec);
  LONGS_EQUAL(2, ch.stats().lost);
  LONGS_EQUAL(2, ch.stats().lost_by_reason[static_cast<int>(LossReason::HalfDuplex)]);
  FrameRecord ev;
  CHECK(ch.pop_event(ev));
  CHECK(ev.fate == FrameFate::Lost && ev.reason == LossReason::HalfDuplex);
  // Follower: 1 byte (0.1 s) on the air [20.5, 20.6), at the leader [21.5, 21.6). Leader: 32
  // bytes on the air [20.7, 23.9), at the follower [21.7, 24.9). The follower's frame reaches
  // the leader while it transmits (lost); the leader's reaches a follower long silent.
  CHECK(ch.transmit(Endpoint::Follower, frame_of(1, 0), 20 * kSec + 500000u));
  CHECK(ch.transmit(Endpoint::Leader, f, 20 * kSec + 700000u));
  ch.advance(40 * kSec);
  const auto& rec = ch.records();
  CHECK(rec[2].fate == FrameFate::Lost && rec[2].reason == LossReason::HalfDuplex);
  CHECK(rec[3].fate == FrameFate::Delivered);
  // Follower [50, 53.2) -> leader [51, 54.2); leader 8 bytes [50.5, 51.3) -> follower
  // [51.5, 52.3): each arrives while the other is on the air.
  CHECK(ch.transmit(Endpoint::Follower, f, 50 * kSec));
  CHECK(ch.transmit(Endpoint::Leader, frame_of(8, 1), 50 * kSec + 500000u));
  ch.advance(60 * kSec);
  CHECK(rec[4].fate == FrameFate::Lost && rec[4].reason == LossReason::HalfDuplex);
  CHECK(rec[5].fate == FrameFate::Lost && rec[5].reason == LossReason::HalfDuplex);
  LONGS_EQUAL(1, ch.stats().delivered);
}

TEST(ModemChannel, RejectsBadLengthsAndTimeGoingBack) {
  ModemChannel ch(ModemChannelParams::ideal(), 4);
  CHECK_FALSE(ch.transmit(Endpoint::Leader, frame_of(0, 0), 0));
  hal::ModemFrame big = frame_of(32, 0);
  big.length = 33;
  CHECK_FALSE(ch.transmit(Endpoint::Leader, big, 0));
  CHECK(ch.transmit(Endpoint::Leader, frame_of(4, 0), 10 * kSec));
  CHECK_FALSE(ch.transmit(Endpoint::Follower, frame_of(4, 0), 5 * kSec));
  LONGS_EQUAL(3, ch.stats().invalid_refusals);
}

TEST(ModemChannel, LossRisesWithRangeAsDuneModels) {
  const ModemChannelParams p = ModemChannelParams::dune_defaults();  // 750 m, 200 bytes, 3000 m
  const int n = 4000;
  double prev = 1.0;
  for (double range : {100.0, 600.0, 1200.0, 1800.0}) {
    const double expected =
        std::exp(-range * range / (2 * 750.0 * 750.0)) * std::exp(-32.0 * 32.0 / (2 * 200.0 * 200.0));
    const double got = delivered_fraction(p, 5, range, 32, n);
    DOUBLES_EQUAL(expected, got, 4.0 * std::sqrt(expected * (1 - expected) / n) + 1e-9);
    CHECK(got < prev);
    prev = got;
  }
  // Beyond DUNE's 3000 m nothing arrives, and the record says why.
  ModemChannel ch(p, 6);
  place(ch, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(3100, 0, 0));
  CHECK(ch.transmit(Endpoint::Leader, frame_of(8, 0), 0));
  ch.advance(10 * kSec);
  CHECK(ch.records()[0].reason == LossReason::OutOfRange);
  DOUBLES_EQUAL(0.0, ch.delivery_probability(3100.0, 8), 0.0);
}

TEST(ModemChannel, LossRisesWithFrameSize) {
  ModemChannelParams p = ModemChannelParams::ideal();
  p.size_sigma_bytes = 20.0;  // exaggerated so that 32-byte frames feel it
  const int n = 4000;
  const double small = delivered_fraction(p, 7, 500, 8, n), large = delivered_fraction(p, 7, 500, 32, n);
  const double e8 = std::exp(-64.0 / 800.0), e32 = std::exp(-1024.0 / 800.0);
  DOUBLES_EQUAL(e8, small, 4.0 * std::sqrt(e8 * (1 - e8) / n));
  DOUBLES_EQUAL(e32, large, 4.0 * std::sqrt(e32 * (1 - e32) / n));
  CHECK(large < small);
}

TEST(ModemChannel, GilbertElliottLossesCluster) {
  ModemChannelParams ge = ModemChannelParams::ideal();
  ge.p_good_to_bad = 0.05;
  ge.p_bad_to_good = 0.2;
  ge.loss_in_good = 0.0;
  ge.loss_in_bad = 1.0;
  ModemChannelParams indep = ModemChannelParams::ideal();
  indep.extra_loss_probability = 0.2;  // the same average loss, independent
  const int n = 40000;
  auto run = [&](const ModemChannelParams& p, double& loss, double& loss_after_loss, double& mean_burst) {
    ModemChannel ch(p, 8);
    place(ch, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(100, 0, 0));
    for (int i = 0; i < n; ++i) ch.transmit(Endpoint::Leader, frame_of(4, 0), static_cast<hal::TimeUs>(i) * kSec);
    ch.advance(static_cast<hal::TimeUs>(n + 5) * kSec);
    int lost = 0, pairs = 0, both = 0, bursts = 0;
    bool prev = false;
    for (const FrameRecord& r : ch.records()) {
      const bool l = r.fate == FrameFate::Lost;
      lost += l;
      if (prev) {
        ++pairs;
        both += l;
      }
      if (l && !prev) ++bursts;
      prev = l;
    }
    loss = static_cast<double>(lost) / n;
    loss_after_loss = static_cast<double>(both) / pairs;
    mean_burst = static_cast<double>(lost) / bursts;
  };
  double l1, c1, b1, l2, c2, b2;
  run(ge, l1, c1, b1);
  run(indep, l2, c2, b2);
  // Stationary bad-state probability p_gb / (p_gb + p_bg) = 0.2; P(loss | loss) = 1 - p_bg;
  // bursts are geometric with mean 1 / p_bg = 5 frames.
  ModemChannel probe(ge, 0);
  DOUBLES_EQUAL(0.2, probe.burst_stationary_loss(), 1e-12);
  DOUBLES_EQUAL(0.2, l1, 0.02);
  DOUBLES_EQUAL(0.8, c1, 0.02);
  DOUBLES_EQUAL(5.0, b1, 0.4);
  // Independent losses of the same rate do not cluster.
  DOUBLES_EQUAL(0.2, l2, 0.01);
  DOUBLES_EQUAL(0.2, c2, 0.02);
  DOUBLES_EQUAL(1.25, b2, 0.05);  // 1 / (1 - 0.2)
}

TEST(ModemChannel, BitErrorsFlipBitsAtTheBer) {
  ModemChannelParams p = ModemChannelParams::ideal();
  p.bit_error_rate = 1e-3;
  ModemChannel ch(p, 9);
  place(ch, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(100, 0, 0));
  const int n = 2000;
  long counted = 0;
  for (int i = 0; i < n; ++i) {
    const hal::ModemFrame sent = frame_of(32, static_cast<std::uint8_t>(i));
    CHECK(ch.transmit(Endpoint::Leader, sent, static_cast<hal::TimeUs>(i) * 10 * kSec));
    hal::ModemFrame got;
    CHECK(ch.receive(Endpoint::Follower, static_cast<hal::TimeUs>(i) * 10 * kSec + 5 * kSec, got));
    for (int b = 0; b < 32; ++b) counted += static_cast<long>(std::bitset<8>(sent.bytes[b] ^ got.bytes[b]).count());
  }
  const double expected = 256.0 * n * 1e-3;  // 512 flips
  DOUBLES_EQUAL(expected, static_cast<double>(counted), 4.0 * std::sqrt(expected));
  LONGS_EQUAL(counted, static_cast<long>(ch.stats().bit_flips));
  long in_records = 0;
  for (const FrameRecord& r : ch.records()) in_records += r.bit_flips;
  LONGS_EQUAL(counted, in_records);
  // P(frame has >= 1 flip) = 1 - (1 - BER)^256.
  const double q = 1.0 - std::pow(1.0 - 1e-3, 256.0);
  DOUBLES_EQUAL(q, static_cast<double>(ch.stats().frames_with_bit_errors) / n, 4.0 * std::sqrt(q * (1 - q) / n));
}

TEST(ModemChannel, SameSeedSameRecordsOtherSeedDiffers) {
  auto run = [](std::uint64_t seed) {
    ModemChannel ch(ModemChannelParams{}, seed);  // defaults: every loss term on
    std::vector<int> out;
    for (int i = 0; i < 400; ++i) {
      place(ch, Eigen::Vector3d(0, 0, 50), Eigen::Vector3d(500.0 + 10.0 * i, 0, 50));
      const Endpoint from = (i % 3 == 0) ? Endpoint::Follower : Endpoint::Leader;
      ch.transmit(from, frame_of(32, static_cast<std::uint8_t>(i)), static_cast<hal::TimeUs>(i) * 12 * kSec);
    }
    ch.advance(10000 * kSec);
    for (const FrameRecord& r : ch.records()) {
      out.push_back(static_cast<int>(r.fate));
      out.push_back(static_cast<int>(r.reason));
      out.push_back(r.bit_flips);
    }
    return out;
  };
  CHECK(run(5) == run(5));
  CHECK(run(5) != run(6));
}

TEST(ModemChannel, DirectionsUseIndependentStreams) {
  // Leader traffic must not change what happens to the follower's frames.
  ModemChannelParams p;
  p.extra_loss_probability = 0.3;
  auto follower_fates = [&](bool leader_talks) {
    ModemChannel ch(p, 10);
    place(ch, Eigen::Vector3d(0, 0, 50), Eigen::Vector3d(800, 0, 50));
    std::vector<int> fates;
    for (int i = 0; i < 200; ++i) {
      const hal::TimeUs t = static_cast<hal::TimeUs>(i) * 20 * kSec;
      ch.transmit(Endpoint::Follower, frame_of(16, 0), t);
      if (leader_talks) ch.transmit(Endpoint::Leader, frame_of(16, 0), t + 10 * kSec);
    }
    ch.advance(10000 * kSec);
    for (const FrameRecord& r : ch.records())
      if (r.from == Endpoint::Follower) fates.push_back(static_cast<int>(r.reason));
    return fates;
  };
  CHECK(follower_fates(false) == follower_fates(true));
}

TEST(ModemChannel, GoldenHashOfRecords) {
  // Bit-identical channel outcomes on every target (same hash on x86-64 and aarch64).
  ModemChannelParams p;
  p.extra_loss_probability = 0.1;
  p.bit_error_rate = 1e-3;
  ModemChannel ch(p, 42);
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](std::uint64_t v) {
    for (int i = 0; i < 8; ++i) {
      h ^= (v >> (8 * i)) & 0xFFu;
      h *= 1099511628211ull;
    }
  };
  for (int i = 0; i < 300; ++i) {
    place(ch, Eigen::Vector3d(0, 0, 50), Eigen::Vector3d(300.0 + 17.0 * i, 5.0 * i, 60));
    const Endpoint from = (i % 4 == 0) ? Endpoint::Follower : Endpoint::Leader;
    ch.transmit(from, frame_of(static_cast<std::uint8_t>(1 + i % 32), static_cast<std::uint8_t>(i)),
                static_cast<hal::TimeUs>(i) * 6 * kSec + 12345u);
    hal::ModemFrame got;
    const Endpoint to = from == Endpoint::Leader ? Endpoint::Follower : Endpoint::Leader;
    while (ch.receive(to, static_cast<hal::TimeUs>(i) * 6 * kSec + 12345u, got)) {
      mix(got.time_us);
      for (int b = 0; b < got.length; ++b) mix(got.bytes[b]);
    }
  }
  ch.advance(100000 * kSec);
  for (const FrameRecord& r : ch.records()) {
    mix(r.arrival_us);
    mix(static_cast<std::uint64_t>(r.reason));
    mix(r.bit_flips);
  }
  std::printf("modem golden hash %016llx\n", static_cast<unsigned long long>(h));
  UNSIGNED_LONGS_EQUAL(0x8eaa777a6db95059ull, h);
}
