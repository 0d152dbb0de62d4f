// tests/fuzz/fuzz_wire_vehicle.cpp — libFuzzer target for what the vehicle program rdv-vehicle
// reads from the simulator (docs/vehicle.md): the header decoder and the decoders of hello,
// mission_start and frame, then the vehicle's HAL backend fed with what was accepted.
//
// Input: any bytes. The first 8 go through decode_header; the first byte picks the message
// (hello, mission_start, frame) whose decoder takes the rest as its payload.
// Properties (FUZZ_CHECK): an accepted frame re-encodes to exactly its payload (the encoding is
// canonical); an accepted mission start loads into the backend's fixed storage or is refused
// with a status, never past its capacity; the drivers' queues hand out what was delivered.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>

#include "firmware/port/linux/wire_hal.hpp"
#include "firmware/wire/wire.hpp"
#include "tests/fuzz/fuzz_support.hpp"

using namespace rdv;

namespace {

constexpr std::size_t kBuf = wire::kHeaderBytes + wire::kMaxPayloadBytes;

void frame(const std::uint8_t* p, std::size_t n) {
  static wire::FrameIn in;
  static wire::FrameOut out;
  static port::linux_wire::WireHal hal;
  static std::uint8_t buf[kBuf];
  if (wire::decode_frame(p, n, in) != Status::Ok) return;
  const std::size_t m = wire::encode_frame(in, buf, sizeof(buf));
  FUZZ_CHECK(m == n + wire::kHeaderBytes);
  FUZZ_CHECK(std::memcmp(buf + wire::kHeaderBytes, p, n) == 0);
  hal.begin_frame(in, out);
  hal::SonarScan scan;
  std::size_t scans = 0;
  while (hal.sonar.poll(scan)) ++scans;
  FUZZ_CHECK(scans <= wire::kSonarQueue);
  hal::ModemFrame rx;
  while (hal.modem.receive(rx)) FUZZ_CHECK(rx.length <= hal::kModemFrameBytes);
  hal::NavEstimate nav;
  FUZZ_CHECK(!in.have_nav || hal.navigation.latest(nav));
}

void mission_start(const std::uint8_t* p, std::size_t n) {
  static wire::MissionStartView view;
  static port::linux_wire::WireMissionData data;
  if (wire::decode_mission_start(p, n, view) != Status::Ok) return;
  FUZZ_CHECK(view.key_length <= wire::kMaxKeyHexBytes);
  if (data.load(view) != Status::Ok) return;
  const hal::MapView m = data.map();
  FUZZ_CHECK(static_cast<std::size_t>(m.rows) * m.cols <= cap::kMapMaxCells);
  const hal::CurrentForecastView f = data.current_forecast();
  FUZZ_CHECK(f.u_mps != nullptr && f.v_mps != nullptr && f.w_mps != nullptr);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size >= wire::kHeaderBytes) {
    wire::Header h;
    if (wire::decode_header(data, h) == Status::Ok) FUZZ_CHECK(h.length <= wire::kMaxPayloadBytes);
  }
  if (size < 1) return 0;
  const std::uint8_t* p = data + 1;
  const std::size_t n = size - 1;
  switch (data[0] % 3) {
    case 0: {
      wire::Hello h;
      if (wire::decode_hello(p, n, h) == Status::Ok) FUZZ_CHECK(h.reason[sizeof(h.reason) - 1] == '\0');
      break;
    }
    case 1: mission_start(p, n); break;
    default: frame(p, n); break;
  }
  return 0;
}
