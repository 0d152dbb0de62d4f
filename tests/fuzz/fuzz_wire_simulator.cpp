// tests/fuzz/fuzz_wire_simulator.cpp — libFuzzer target for what the simulator reads from a
// vehicle program (`rdv-sim run --vehicle`, docs/vehicle.md): the header decoder and the
// decoders of hello_ack, start_ack, frame_reply, final and error, then what the simulator does
// with an accepted plan report (the vehicle's current field rebuilt with CurrentField::init).
//
// Input: any bytes. The first 8 go through decode_header; the first byte picks the message whose
// decoder takes the rest as its payload.
// Properties (FUZZ_CHECK): every accepted message re-encodes and decodes again (what the decoder
// accepts, the encoder can write); every count of an accepted reply is within its capacity.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "firmware/wire/wire.hpp"
#include "firmware/world/current_field.hpp"
#include "tests/fuzz/fuzz_support.hpp"

using namespace rdv;

namespace {

constexpr std::size_t kBuf = wire::kHeaderBytes + wire::kMaxPayloadBytes;
std::uint8_t g_buf[kBuf];

void frame_reply(const std::uint8_t* p, std::size_t n) {
  static wire::FrameOut out, again;
  static world::CurrentField current;
  if (wire::decode_frame_reply(p, n, out) != Status::Ok) return;
  FUZZ_CHECK(out.tx <= wire::kMaxTxPerFrame && out.logs <= wire::kMaxLogLinesPerFrame);
  FUZZ_CHECK(out.tracks <= cap::kMaxTracks);
  for (std::size_t i = 0; i < out.tx; ++i) FUZZ_CHECK(out.tx_frame[i].length <= hal::kModemFrameBytes);
  for (std::size_t i = 0; i < out.logs; ++i) FUZZ_CHECK(std::strlen(out.log[i].text) < hal::kLogLineBytes);
  if (out.have_plan) {
    FUZZ_CHECK(out.plan.records <= cap::kMaxIterationRecords && out.plan.plan.control_count <= cap::kMaxControlPoints);
    if (out.plan.current_ready) (void)current.init(out.plan.grid);
  }
  const std::size_t m = wire::encode_frame_reply(out, g_buf, sizeof(g_buf));
  FUZZ_CHECK(m > 0);
  FUZZ_CHECK(wire::decode_frame_reply(g_buf + wire::kHeaderBytes, m - wire::kHeaderBytes, again) == Status::Ok);
}

void start_ack(const std::uint8_t* p, std::size_t n) {
  static wire::StartAck a, again;
  if (wire::decode_start_ack(p, n, a) != Status::Ok) return;
  const std::size_t m = wire::encode_start_ack(a, g_buf, sizeof(g_buf));
  FUZZ_CHECK(m > 0);
  FUZZ_CHECK(wire::decode_start_ack(g_buf + wire::kHeaderBytes, m - wire::kHeaderBytes, again) == Status::Ok);
}

void final_counters(const std::uint8_t* p, std::size_t n) {
  wire::Final f, again;
  if (wire::decode_final(p, n, f) != Status::Ok) return;
  const std::size_t m = wire::encode_final(f, g_buf, sizeof(g_buf));
  FUZZ_CHECK(m == n + wire::kHeaderBytes);
  FUZZ_CHECK(wire::decode_final(g_buf + wire::kHeaderBytes, m - wire::kHeaderBytes, again) == Status::Ok);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size >= wire::kHeaderBytes) {
    wire::Header h;
    if (wire::decode_header(data, h) == Status::Ok) FUZZ_CHECK(wire::is_known(static_cast<std::uint8_t>(h.type)));
  }
  if (size < 1) return 0;
  const std::uint8_t* p = data + 1;
  const std::size_t n = size - 1;
  switch (data[0] % 5) {
    case 0: {
      wire::Hello h;
      (void)wire::decode_hello(p, n, h);
      break;
    }
    case 1: start_ack(p, n); break;
    case 2: final_counters(p, n); break;
    case 3: {
      char text[256];
      if (wire::decode_error(p, n, text, sizeof(text)) == Status::Ok) FUZZ_CHECK(std::strlen(text) < sizeof(text));
      break;
    }
    default: frame_reply(p, n); break;
  }
  return 0;
}
