// The vehicle protocol's codec (firmware/wire, docs/vehicle.md): the header's byte layout and its
// refusals (magic, type, oversized length), round trips of the frame and its reply bit for bit,
// every count above its capacity refused, truncation and trailing bytes refused.
#include <cstdint>
#include <cstring>
#include <memory>

#include "firmware/port/linux/wire_hal.hpp"
#include "firmware/wire/wire.hpp"

#include <CppUTest/TestHarness.h>

using namespace rdv;
using namespace rdv::wire;

namespace {

constexpr std::size_t kBuf = kHeaderBytes + kMaxPayloadBytes;

FrameIn sample_frame() {
  FrameIn f;
  f.time_us = 123456789012ull;
  f.modem_busy = true;
  f.have_nav = true;
  f.nav.time_us = 42;
  f.nav.north_m = 1234.5678901234;
  f.nav.heading_rad = -1.25f;
  f.nav.valid = true;
  f.scans = 2;
  f.scan[1].count = 3;
  f.scan[1].contacts[2].range_m = 77.5f;
  f.profiles = 1;
  f.profile[0].count = 2;
  f.profile[0].cells[1].vel_east_mps = -0.375f;
  f.rx = 1;
  f.rx_frame[0].length = 32;
  for (int i = 0; i < 32; ++i) f.rx_frame[0].bytes[i] = static_cast<std::uint8_t>(i * 7);
  return f;
}

}  // namespace

TEST_GROUP(WireHeader){};

TEST(WireHeader, LayoutIsMagicTypeZeroLengthLittleEndian) {
  std::uint8_t h[kHeaderBytes];
  encode_header(h, MessageType::FrameReply, 0x00030201u);
  const std::uint8_t want[kHeaderBytes] = {'R', 'V', 0x83, 0, 0x01, 0x02, 0x03, 0x00};
  MEMCMP_EQUAL(want, h, kHeaderBytes);
  Header out;
  CHECK(decode_header(h, out) == Status::Ok);
  CHECK(out.type == MessageType::FrameReply);
  UNSIGNED_LONGS_EQUAL(0x00030201u, out.length);
}

TEST(WireHeader, RefusesBadMagicUnknownTypeAndOversizedLength) {
  std::uint8_t h[kHeaderBytes];
  Header out;
  encode_header(h, MessageType::Frame, 10);
  h[1] = 'X';
  CHECK(decode_header(h, out) == Status::Corrupt);
  encode_header(h, MessageType::Frame, 10);
  h[3] = 1;
  CHECK(decode_header(h, out) == Status::Corrupt);
  encode_header(h, MessageType::Frame, 10);
  h[2] = 0x42;
  CHECK(decode_header(h, out) == Status::Unsupported);
  encode_header(h, MessageType::Frame, static_cast<std::uint32_t>(kMaxPayloadBytes));
  CHECK(decode_header(h, out) == Status::Ok);
  encode_header(h, MessageType::Frame, static_cast<std::uint32_t>(kMaxPayloadBytes + 1));
  CHECK(decode_header(h, out) == Status::OutOfRange);
}

TEST_GROUP(WireMessages) { std::unique_ptr<std::uint8_t[]> buf{new std::uint8_t[kBuf]}; };

TEST(WireMessages, FrameRoundTripsBitForBit) {
  const FrameIn f = sample_frame();
  const std::size_t n = encode_frame(f, buf.get(), kBuf);
  CHECK(n > kHeaderBytes);
  auto back = std::make_unique<FrameIn>();
  CHECK(decode_frame(buf.get() + kHeaderBytes, n - kHeaderBytes, *back) == Status::Ok);
  UNSIGNED_LONGS_EQUAL(f.time_us, back->time_us);
  CHECK(back->modem_busy && !back->want_tracks && back->have_nav && back->nav.valid);
  CHECK(std::memcmp(&f.nav.north_m, &back->nav.north_m, sizeof(double)) == 0);
  CHECK(back->nav.heading_rad == -1.25f);
  UNSIGNED_LONGS_EQUAL(2, back->scans);
  CHECK(back->scan[1].contacts[2].range_m == 77.5f);
  CHECK(back->profile[0].cells[1].vel_east_mps == -0.375f);
  MEMCMP_EQUAL(f.rx_frame[0].bytes, back->rx_frame[0].bytes, 32);
}

TEST(WireMessages, FrameRefusesTruncationTrailingBytesAndCountsAboveCapacity) {
  const FrameIn f = sample_frame();
  const std::size_t n = encode_frame(f, buf.get(), kBuf);
  auto back = std::make_unique<FrameIn>();
  for (std::size_t cut = 0; cut < n - kHeaderBytes; ++cut)
    CHECK(decode_frame(buf.get() + kHeaderBytes, cut, *back) != Status::Ok);
  buf[n] = 0;
  CHECK(decode_frame(buf.get() + kHeaderBytes, n - kHeaderBytes + 1, *back) == Status::Corrupt);
  // The scan count (after time, flags, the nav flag and the nav estimate: 8 + 1 + 1 + 57 bytes).
  const std::size_t scans_at = kHeaderBytes + 8 + 1 + 1 + 57;
  UNSIGNED_LONGS_EQUAL(2, buf[scans_at]);
  buf[scans_at] = static_cast<std::uint8_t>(kMaxScansPerFrame + 1);
  CHECK(decode_frame(buf.get() + kHeaderBytes, n - kHeaderBytes, *back) == Status::OutOfRange);
  FrameIn too_many = f;
  too_many.rx = static_cast<std::uint8_t>(kMaxRxPerFrame + 1);
  UNSIGNED_LONGS_EQUAL(0, encode_frame(too_many, buf.get(), kBuf));
}

TEST(WireMessages, FrameReplyRoundTripsWithLogsTracksAndPlan) {
  auto f = std::make_unique<FrameOut>();
  f->time_us = 50000;
  f->commands = 2;
  f->command.heading_rad = 0.5f;
  f->tx = 1;
  f->tx_frame[0].length = 5;
  f->logs = 1;
  std::strcpy(f->log[0].component, "event");
  std::strcpy(f->log[0].text, "type=plan_accepted t=1.000");
  f->telemetry.mission_state = 2;
  f->telemetry.frames_pending = 3;
  f->have_tracks = true;
  f->tracks = 1;
  f->track[0].track_id = 9;
  f->have_plan = true;
  f->plan.plan.valid = true;
  f->plan.plan.episode = 4;
  f->plan.plan.control_count = 5;
  f->plan.records = 2;
  f->plan.record[1].evaluations = 777;
  f->plan.current_ready = true;
  f->plan.grid.nx = 2;
  f->plan.grid.ny = 2;
  f->plan.grid.nz = 1;
  f->plan.v[3] = 0.25f;
  const std::size_t n = encode_frame_reply(*f, buf.get(), kBuf);
  CHECK(n > kHeaderBytes);
  auto back = std::make_unique<FrameOut>();
  CHECK(decode_frame_reply(buf.get() + kHeaderBytes, n - kHeaderBytes, *back) == Status::Ok);
  UNSIGNED_LONGS_EQUAL(2, back->commands);
  CHECK(back->command.heading_rad == 0.5f);
  UNSIGNED_LONGS_EQUAL(5, back->tx_frame[0].length);
  STRCMP_EQUAL("event", back->log[0].component);
  STRCMP_EQUAL("type=plan_accepted t=1.000", back->log[0].text);
  UNSIGNED_LONGS_EQUAL(3, back->telemetry.frames_pending);
  UNSIGNED_LONGS_EQUAL(9, back->track[0].track_id);
  CHECK(back->have_plan && back->plan.plan.valid);
  UNSIGNED_LONGS_EQUAL(4, back->plan.plan.episode);
  UNSIGNED_LONGS_EQUAL(777, back->plan.record[1].evaluations);
  CHECK(back->plan.v[3] == 0.25f);
  CHECK(back->plan.grid.v_mps == back->plan.v);
  // A mission state beyond the last one is refused.
  f->telemetry.mission_state = 200;
  const std::size_t m = encode_frame_reply(*f, buf.get(), kBuf);
  CHECK(decode_frame_reply(buf.get() + kHeaderBytes, m - kHeaderBytes, *back) == Status::Corrupt);
}

TEST(WireMessages, HelloCarriesVersionAndVerdict) {
  Hello h;
  h.version = 7;
  h.fingerprint = layout_fingerprint();
  h.accepted = false;
  std::strcpy(h.reason, "protocol version mismatch");
  const std::size_t n = encode_hello(MessageType::HelloAck, h, buf.get(), kBuf);
  Hello back;
  CHECK(decode_hello(buf.get() + kHeaderBytes, n - kHeaderBytes, back) == Status::Ok);
  UNSIGNED_LONGS_EQUAL(7, back.version);
  CHECK(!back.accepted);
  STRCMP_EQUAL("protocol version mismatch", back.reason);
  const std::uint8_t want[6] = {7,
                                0,
                                static_cast<std::uint8_t>(h.fingerprint),
                                static_cast<std::uint8_t>(h.fingerprint >> 8),
                                static_cast<std::uint8_t>(h.fingerprint >> 16),
                                static_cast<std::uint8_t>(h.fingerprint >> 24)};
  MEMCMP_EQUAL(want, buf.get() + kHeaderBytes, 6);
}

TEST(WireMessages, FinalRoundTripsTheCounters) {
  Final f;
  f.link.retried = 11;
  f.link.rejected[1] = 5;
  f.tasks = 8;
  f.task[7].total_us = 1ull << 40;
  const std::size_t n = encode_final(f, buf.get(), kBuf);
  Final back;
  CHECK(decode_final(buf.get() + kHeaderBytes, n - kHeaderBytes, back) == Status::Ok);
  UNSIGNED_LONGS_EQUAL(11, back.link.retried);
  UNSIGNED_LONGS_EQUAL(5, back.link.rejected[1]);
  CHECK(back.task[7].total_us == (1ull << 40));
}

// The vehicle backend's modem answers as the SIL channel would (docs/vehicle.md, "Lockstep").
TEST_GROUP(WireModemRule){};

TEST(WireModemRule, RefusesWhenBusyAfterOneFrameAndForBadLengths) {
  port::linux_wire::WireModem modem;
  auto in = std::make_unique<FrameIn>();
  auto out = std::make_unique<FrameOut>();
  hal::ModemFrame f;
  f.length = 32;
  in->modem_busy = true;
  modem.begin_frame(*in, *out);
  CHECK_FALSE(modem.transmit(f));  // busy at the frame's start (transmitting or hearing)
  in->modem_busy = false;
  modem.begin_frame(*in, *out);
  f.length = 0;
  CHECK_FALSE(modem.transmit(f));
  f.length = 33;
  CHECK_FALSE(modem.transmit(f));
  f.length = 32;
  CHECK_TRUE(modem.transmit(f));
  CHECK_FALSE(modem.transmit(f));  // the first frame is on the air
  UNSIGNED_LONGS_EQUAL(1, out->tx);
}
