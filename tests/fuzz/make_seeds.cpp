// tests/fuzz/make_seeds.cpp — writes the seed corpus of the fuzz targets (tests/fuzz/corpus/):
// real encoded frames of every message type and a link record (fuzz_frame_decoder), plausible
// HADCP/sonar records in the fuzz_hadcp_sonar input format, small valid PGM + metadata pairs
// (fuzz_map_loader; one is the default map downsampled), and one message of each kind of the
// vehicle protocol (fuzz_wire_vehicle, fuzz_wire_simulator) from the real wire encoders, so a
// layout change (a wire::kProtocolVersion bump) is one re-run away. The scenario seeds are the
// shipped scenarios/*.json, copied by hand. Run once after a format change:
//   build/fuzz/tests/fuzz/fuzz_make_seeds tests/fuzz/corpus .
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "firmware/comms/authenticator.hpp"
#include "firmware/comms/frame_codec.hpp"
#include "firmware/comms/link.hpp"
#include "firmware/wire/wire.hpp"
#include "hal/interfaces.hpp"
#include "sil/maps/map_loader.hpp"
#include "tests/fuzz/fuzz_support.hpp"
#include "tests/support/current_grids.hpp"

using namespace rdv;
using namespace rdv::comms;
using rdv::fuzz::ByteWriter;

namespace {

std::string g_dir;

void write(const std::string& target, const std::string& name, const std::vector<std::uint8_t>& bytes) {
  const std::string dir = g_dir + "/" + target;
  std::filesystem::create_directories(dir);
  std::ofstream out(dir + "/" + name, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out) {
    std::fprintf(stderr, "cannot write %s/%s\n", dir.c_str(), name.c_str());
    std::exit(1);
  }
}

std::vector<std::uint8_t> frame(const Message& m, std::uint8_t src, std::uint8_t dst, std::uint32_t counter,
                                FrameAuthenticator* auth = nullptr) {
  hal::ModemFrame f{};
  if (encode_frame(m, src, dst, counter, f) != Status::Ok) {
    std::fprintf(stderr, "encode_frame failed\n");
    std::exit(1);
  }
  if (auth != nullptr) write_tag(f, auth->tag(f.bytes, kMacCoveredBytes));
  return {f.bytes, f.bytes + f.length};
}

void append(std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) { a.insert(a.end(), b.begin(), b.end()); }

// The fuzz target's key (fuzz_frame_decoder.cpp test_key): a sealed seed passes link B's MAC.
SipHashKey fuzz_key() {
  SipHashKey k;
  for (std::size_t i = 0; i < kSipHashKeyBytes; ++i) k.bytes[i] = static_cast<std::uint8_t>(0xA0 + i);
  return k;
}

class OneFrameModem final : public hal::Modem {
 public:
  bool receive(hal::ModemFrame& out) override {
    if (frame.length == 0) return false;
    out = frame;
    frame.length = 0;
    return true;
  }
  bool transmit(const hal::ModemFrame&) override { return true; }
  hal::ModemFrame frame{};
};
class Store final : public hal::MissionData {
 public:
  hal::MapView map() const override { return {}; }
  hal::CurrentForecastView current_forecast() const override { return {}; }
  std::size_t load(std::uint16_t, std::uint8_t*, std::size_t) override { return 0; }
  bool store(std::uint16_t, const std::uint8_t* data, std::size_t length) override {
    record.assign(data, data + length);
    return true;
  }
  std::vector<std::uint8_t> record;
};

void frame_seeds() {
  const char* t = "fuzz_frame_decoder";
  RendezvousRequest rq{7, 1500.0, 2500.0, 40.0, 0.5f, 2.0f, 1800.0, 300.0};
  Proceed pr{7, 1790.0, 1500.0, 10.0, 20.0, 5.0};
  Cancel ca{7, CancelReason::PointOnLand, 100.0, -200.0, 30.0};
  Ack ak{41};
  LeaderStatus ls{-300.5, 65535.875, 1000.0, -3.1f, 10.0f, 2097151.5};
  write(t, "request", frame(Message::of(rq), 1, 2, 41));
  write(t, "request_broadcast", frame(Message::of(rq), 1, kBroadcastId, 42));
  write(t, "proceed", frame(Message::of(pr), 1, 2, 43));
  write(t, "cancel", frame(Message::of(ca), 3, 2, 44));
  write(t, "ack", frame(Message::of(ak), 1, 2, 45));
  write(t, "leader_status", frame(Message::of(ls), 1, kBroadcastId, 46));
  SipHashAuthenticator auth;
  if (auth.set_key(fuzz_key()) != Status::Ok) std::exit(1);
  write(t, "request_sealed", frame(Message::of(rq), 1, 2, 47, &auth));
  // A conversation: request, its resend (duplicate), a status, an ack of our first frame, an
  // old counter (stale), a cancel from another peer.
  std::vector<std::uint8_t> s;
  append(s, frame(Message::of(rq), 1, 2, 100));
  append(s, frame(Message::of(rq), 1, 2, 100));
  append(s, frame(Message::of(ls), 1, kBroadcastId, 101));
  append(s, frame(Message::of(Ack{1}), 1, 2, 102));
  append(s, frame(Message::of(pr), 1, 2, 20));
  append(s, frame(Message::of(ca), 3, 2, 5));
  write(t, "conversation", s);
  std::vector<std::uint8_t> sealed;
  append(sealed, frame(Message::of(rq), 1, 2, 100, &auth));
  append(sealed, frame(Message::of(Ack{1}), 1, 2, 101, &auth));
  write(t, "conversation_sealed", sealed);
  // Link records as the link writes them (no peer, then one), for link C's resume path.
  OneFrameModem modem;
  Store store;
  Link link(modem);
  LinkConfig cfg;
  cfg.own_id = 2;
  cfg.insecure_no_auth = true;
  cfg.store = &store;
  cfg.first_counter = 1000;
  if (link.configure(cfg) != Status::Ok) std::exit(1);
  write(t, "link_record_fresh", store.record);
  if (encode_frame(Message::of(rq), 1, 2, 500, modem.frame) != Status::Ok) std::exit(1);
  link.poll(1'000'000);
  write(t, "link_record_one_peer", store.record);
}

// --- fuzz_hadcp_sonar: the reader's layout (fuzz_hadcp_sonar.cpp) ------------------------------
void put_time_delta(ByteWriter& w, int delta_ms) {
  w.u8(0);
  w.be(static_cast<std::uint16_t>(static_cast<std::int16_t>(delta_ms)), 2);
}
void put_nav(ByteWriter& w, int delta_ms, double n, double e, double d, float heading, bool valid = true) {
  put_time_delta(w, delta_ms);
  w.f64(n, -500.0, 4000.0);
  w.f64(e, -500.0, 4000.0);
  w.f64(d, -10.0, 1010.0);
  w.f32(heading, -7.0f, 7.0f);
  w.f32(0.0f, -1.6f, 1.6f);
  w.f32(1.5f * std::cos(heading), -3.0f, 3.0f);
  w.f32(1.5f * std::sin(heading), -3.0f, 3.0f);
  w.f32(0.0f, -3.0f, 3.0f);
  w.f32(2.0f, 0.0f, 50.0f);
  w.flag(valid);
}
void put_profile(ByteWriter& w, float beam, float depth, int cells, float vn, float ve) {
  put_time_delta(w, 0);
  w.f32(beam, -7.0f, 7.0f);
  w.f32(depth, -10.0f, 1010.0f);
  w.u8(static_cast<std::uint8_t>(cells));
  for (int c = 0; c < cells; ++c) {
    w.f32(5.0f + 4.0f * static_cast<float>(c), -10.0f, 200.0f);
    w.f32(vn, -6.0f, 6.0f);
    w.f32(ve, -6.0f, 6.0f);
    w.f32(0.9f, -0.2f, 1.2f);
  }
}
// A contact at (range, bearing) in the horizontal plane of a level vehicle.
void put_scan(ByteWriter& w, const std::vector<std::array<float, 2>>& contacts) {
  put_time_delta(w, 0);
  w.u8(static_cast<std::uint8_t>(contacts.size()));
  for (const auto& c : contacts) {
    w.f32(c[0], -10.0f, 250.0f);
    w.f32(c[1], -4.0f, 4.0f);
    w.f32(0.0f, -2.0f, 2.0f);
    w.f32(8.0f, -5.0f, 300.0f);
  }
}

void hadcp_sonar_seeds() {
  const char* t = "fuzz_hadcp_sonar";
  {  // HADCP profiles along a northward leg, fixed grid.
    ByteWriter w;
    w.u8(0);
    for (int i = 0; i < 6; ++i) {
      w.u8(0);
      put_nav(w, 2000, 1000.0 + 3.0 * i, 1000.0, 30.0, 0.0f);
      put_profile(w, 1.5708f, 30.0f, 16, 0.3f, -0.2f);
    }
    write(t, "hadcp_leg", w.bytes);
  }
  {  // Sonar: an obstacle 100 m ahead and one 60 m to starboard, seen from a vehicle closing in.
    ByteWriter w;
    w.u8(0);
    for (int i = 0; i < 8; ++i) {
      w.u8(1);
      const double n = 1000.0 + 3.0 * i;
      put_nav(w, 2000, n, 1000.0, 30.0, 0.0f);
      const float ahead = static_cast<float>(1100.0 - n);
      const float side_r = static_cast<float>(std::hypot(1030.0 - n, 60.0));
      const float side_b = static_cast<float>(std::atan2(60.0, 1030.0 - n));
      put_scan(w, {{ahead, 0.0f}, {side_r, side_b}});
    }
    write(t, "sonar_two_obstacles", w.bytes);
  }
  {  // Mixed, with advance_to, a grid from the input, one invalid nav and one NaN cell.
    ByteWriter w;
    w.u8(1);
    w.u8(10);
    w.u8(10);
    w.u8(4);
    w.f32(400.0f, 0.0f, 1000.0f);
    w.f32(30.0f, 0.0f, 200.0f);
    w.f32(0.0f, -1000.0f, 1000.0f);
    w.f32(0.0f, -1000.0f, 1000.0f);
    w.f32(0.0f, -10.0f, 100.0f);
    w.f32(0.1f, -25.0f, 25.0f);
    w.f32(0.1f, -25.0f, 25.0f);
    w.f32(0.0f, -1.0f, 1.0f);
    for (int i = 0; i < 6; ++i) {
      w.u8(static_cast<std::uint8_t>(i % 2 == 0 ? 2 : 1));
      put_nav(w, 1000, 2000.0 + 1.5 * i, 1500.0, 45.0, 0.3f, i != 4);
      if (i % 2 == 0) {
        put_profile(w, 1.87f, 45.0f, 8, -0.4f, 0.1f);
      } else {
        put_scan(w, {{120.0f, 0.1f}});
      }
    }
    w.u8(0);
    put_nav(w, 1000, 2010.0, 1500.0, 45.0, 0.3f);
    put_time_delta(w, 0);
    w.f32(0.0f, -7.0f, 7.0f);
    w.f32(45.0f, -10.0f, 1010.0f);
    w.u8(2);
    w.special(0);  // NaN range
    w.f32(0.1f, -6.0f, 6.0f);
    w.f32(0.1f, -6.0f, 6.0f);
    w.f32(0.9f, -0.2f, 1.2f);
    w.f32(20.0f, -10.0f, 200.0f);
    w.special(1);  // +inf velocity
    w.f32(0.1f, -6.0f, 6.0f);
    w.f32(0.9f, -0.2f, 1.2f);
    write(t, "mixed_grid_from_input", w.bytes);
  }
}

// --- fuzz_map_loader: "<pgm>\n--RDV-METADATA--\n<txt>" -------------------------------------------
std::vector<std::uint8_t> read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void map_pair(const std::string& name, const sil::maps::GreyRaster& r, const sil::maps::MapMetadata& m) {
  const std::string tmp = std::filesystem::temp_directory_path().string() + "/rdv_seed_" + name;
  if (!sil::maps::write_pgm(tmp + ".pgm", r, "seed").empty() || !sil::maps::write_metadata(tmp + ".txt", m).empty()) {
    std::fprintf(stderr, "cannot write %s\n", tmp.c_str());
    std::exit(1);
  }
  const auto check = sil::maps::load_map(tmp + ".pgm");
  if (!check.ok()) {
    std::fprintf(stderr, "seed map %s does not load: %s\n", name.c_str(), check.error().c_str());
    std::exit(1);
  }
  std::vector<std::uint8_t> bytes = read_all(tmp + ".pgm");
  const char sep[] = "\n--RDV-METADATA--\n";
  bytes.insert(bytes.end(), sep, sep + sizeof sep - 1);
  append(bytes, read_all(tmp + ".txt"));
  write("fuzz_map_loader", name, bytes);
  std::filesystem::remove(tmp + ".pgm");
  std::filesystem::remove(tmp + ".txt");
}

void map_seeds(const std::string& source_dir) {
  {  // 16 x 12 local grid: a bay.
    sil::maps::GreyRaster r;
    r.cols = 16;
    r.rows = 12;
    for (int y = 0; y < 12; ++y)
      for (int x = 0; x < 16; ++x) r.pixels.push_back((x + y < 8 || x > 13) ? 0 : 255);
    sil::maps::MapMetadata m;
    m.name = "seed_bay";
    m.cols = 16;
    m.rows = 12;
    m.cell_m = 10.0;
    m.e_max_m = 160.0;
    m.n_max_m = 120.0;
    m.water_fraction = 0.7;
    m.extra.emplace_back("note", "fuzz seed");
    map_pair("local_bay", r, m);
  }
  {  // The default map, downsampled 10 x (35 x 35 at 100 m/pixel), same UTM extent.
    const auto full = sil::maps::load_map(source_dir + "/sil/data/maps/no_oygarden_skerries.pgm");
    if (!full.ok()) {
      std::fprintf(stderr, "%s\n", full.error().c_str());
      std::exit(1);
    }
    const auto& f = full.value();
    sil::maps::GreyRaster r;
    r.cols = static_cast<std::uint16_t>(f.cols / 10);
    r.rows = static_cast<std::uint16_t>(f.rows / 10);
    for (int y = 0; y < r.rows; ++y)
      for (int x = 0; x < r.cols; ++x)
        r.pixels.push_back(f.water[static_cast<std::size_t>(y * 10 + 5) * f.cols + x * 10 + 5] ? 255 : 0);
    sil::maps::MapMetadata m = f.meta;
    m.cols = r.cols;
    m.rows = r.rows;
    m.cell_m = f.cell_m * 10.0;
    m.water_fraction = -1.0;
    m.extra.clear();
    map_pair("oygarden_35x35_utm", r, m);
  }
  // The shipped metadata files alone (no separator: both parsers see the whole input).
  for (const char* n : {"no_oygarden_skerries", "sa_portlincoln_35km", "sa_sjb_reevesby"}) {
    write("fuzz_map_loader", std::string(n) + "_metadata", read_all(source_dir + "/sil/data/maps/" + n + ".txt"));
  }
}

// --- fuzz_wire_vehicle, fuzz_wire_simulator: one message of each kind, as the peer encodes it --
// Their input is a selector byte (the message: its value modulo the target's message count),
// then the payload without its 8-byte header.
constexpr std::size_t kWireBuf = wire::kHeaderBytes + wire::kMaxPayloadBytes;

void wire_seed(const char* target, const char* name, std::uint8_t selector, const std::uint8_t* msg, std::size_t n) {
  if (n < wire::kHeaderBytes) {
    std::fprintf(stderr, "encoding the %s seed %s failed\n", target, name);
    std::exit(1);
  }
  std::vector<std::uint8_t> bytes{selector};
  bytes.insert(bytes.end(), msg + wire::kHeaderBytes, msg + n);
  write(target, name, bytes);
}

wire::LogLine log_line(const char* component, const char* text) {
  wire::LogLine l;
  l.level = hal::LogLevel::Info;
  std::snprintf(l.component, sizeof(l.component), "%s", component);
  std::snprintf(l.text, sizeof(l.text), "%s", text);
  return l;
}

hal::ModemFrame counting_frame(hal::TimeUs t, std::uint8_t length) {
  hal::ModemFrame f{};
  f.time_us = t;
  f.length = length;
  for (std::uint8_t i = 0; i < length; ++i) f.bytes[i] = i;
  return f;
}

const hal::NavEstimate kSeedNav{1000, 1000.5, 2000.25, 30.0, 0.5f, 0.01f, 1.2f, 0.3f, 0.0f, 2.0f, true};

world::ObstacleForecast seed_forecast() {
  world::ObstacleForecast f{};
  f.track_id = 7;
  f.position_m = Vec3f(100.0f, 200.0f, 30.0f);
  f.velocity_mps = Vec3f(0.1f, 0.0f, 0.0f);
  f.radius_m = 10.0f;
  f.sigma0_m = 5.0f;
  f.sigma_growth_m2_per_s = 3.0f;
  f.sigma_v_mps = 0.1f;
  f.accel_psd_m2_per_s3 = 0.01f;
  f.horizon_s = 600.0f;
  return f;
}

// A frame reply with a setpoint, a transmitted frame, two log lines, the telemetry (protocol 2:
// with the current estimate at the app's nav) and one track; with `plan`, a plan report with
// two records, one forecast and a 3 x 3 x 2 current grid.
void frame_reply_seed(std::uint8_t* buf, const char* name, bool plan) {
  static wire::FrameOut f;
  f = wire::FrameOut{};
  f.time_us = 50000;
  f.commands = 1;
  f.command = hal::AutopilotSetpoint{50000, 0.5f, 1.5f, 30.0f};
  f.tx = 1;
  f.tx_frame[0] = counting_frame(9000, 32);
  f.logs = 2;
  f.log[0] = log_line("event", "type=plan_accepted t=12.000 request=1 tf=1700.0");
  f.log[1] = log_line("telemetry", "state=transit");
  wire::Telemetry& t = f.telemetry;
  t.mission_state = 2;
  t.has_request = true;
  t.frames_pending = 1;
  t.replans = 3;
  t.cross_track_m = 1.5f;
  t.nav = kSeedNav;
  t.setpoint = f.command;
  t.current_north_mps = 0.12f;
  t.current_east_mps = -0.05f;
  f.have_tracks = true;
  f.tracks = 1;
  f.track[0] = seed_forecast();
  if (plan) {
    wire::PlanReport& p = f.plan;
    f.have_plan = true;
    p.episodes = 2;
    p.record_stride = 10;
    p.records = 2;
    p.record[0] = plan::IterationRecord{120.5f, 3.0f, 100};
    p.record[1] = plan::IterationRecord{98.25f, 0.0f, 1100};
    p.tracker_ready = true;
    p.forecasts = 1;
    p.forecast[0] = seed_forecast();
    p.current_ready = true;
    p.grid.nx = 3;
    p.grid.ny = 3;
    p.grid.nz = 2;
    p.grid.spacing_xy_m = 1000.0f;
    p.grid.spacing_z_m = 100.0f;
    for (std::size_t i = 0; i < 18; ++i) {
      p.u[i] = 0.1f * static_cast<float>(i % 3);
      p.v[i] = -0.05f;
      p.w[i] = 0.0f;
    }
  }
  wire_seed("fuzz_wire_simulator", name, 4, buf, wire::encode_frame_reply(f, buf, kWireBuf));
}

// What the simulator reads (fuzz_wire_simulator.cpp: 0 hello_ack, 1 start_ack, 2 final, 3 error,
// 4 frame_reply).
void wire_simulator_seeds(std::uint8_t* buf) {
  const char* t = "fuzz_wire_simulator";
  wire::Hello refused;  // an older vehicle refusing our version
  refused.version = static_cast<std::uint16_t>(wire::kProtocolVersion - 1);
  refused.fingerprint = 0x12345678;
  refused.accepted = false;
  std::snprintf(refused.reason, sizeof(refused.reason), "protocol version mismatch");
  wire_seed(t, "hello_ack", 0, buf, wire::encode_hello(wire::MessageType::HelloAck, refused, buf, kWireBuf));
  static wire::StartAck ack;
  ack.logs = 1;
  ack.log[0] = log_line("app", "init complete");
  wire_seed(t, "start_ack", 1, buf, wire::encode_start_ack(ack, buf, kWireBuf));
  wire::Final fin;
  fin.link.sent = 12;
  fin.link.acked = 10;
  fin.link.received = 9;
  fin.tasks = 2;
  fin.task[0] = sched::TaskStats{100, 0, 1, 2, 900, 40000};
  fin.task[1] = sched::TaskStats{20, 1, 0, 0, 5000, 60000};
  wire_seed(t, "final", 2, buf, wire::encode_final(fin, buf, kWireBuf));
  wire_seed(t, "error", 3, buf, wire::encode_error("malformed frame message", buf, kWireBuf));
  frame_reply_seed(buf, "frame_reply", false);
  frame_reply_seed(buf, "frame_reply_plan", true);
}

// What the vehicle reads (fuzz_wire_vehicle.cpp: 0 hello, 1 mission_start, 2 frame).
void wire_vehicle_seeds(std::uint8_t* buf) {
  const char* t = "fuzz_wire_vehicle";
  wire::Hello hello;
  hello.fingerprint = 0x12345678;
  wire_seed(t, "hello", 0, buf, wire::encode_hello(wire::MessageType::Hello, hello, buf, kWireBuf));
  // A 4 x 5 all-water map at 100 m with a UTM origin, a 2 x 2 x 1 forecast, the default
  // configuration and a 32-digit key.
  std::uint8_t water[20];
  std::memset(water, 0xFF, sizeof(water));
  hal::MapView map{};
  map.rows = 4;
  map.cols = 5;
  map.cell_m = 100.0f;
  map.origin_north_m = 400.0;
  map.utm_easting0_m = 500000.0;
  map.utm_northing0_m = 4000000.0;
  map.utm_zone = 33;
  map.water = water;
  const float u[4] = {0.1f, 0.1f, 0.1f, 0.1f}, zero[4] = {};
  const hal::CurrentForecastView grid = test::grid_view(u, zero, zero, 2, 2, 1, 1000.0f, 1.0f);
  static const app::AppConfig config{};
  const char* key = "7f3a9c21e4b05d6890a1b2c3d4e5f607";
  wire_seed(t, "mission_start_small", 1, buf,
            wire::encode_mission_start(map, grid, config, key, std::strlen(key), buf, kWireBuf));
  static wire::FrameIn empty, full;
  wire_seed(t, "frame_empty", 2, buf, wire::encode_frame(empty, buf, kWireBuf));
  // Navigation, two scans (two contacts, none), a three-cell profile and two received frames.
  full.time_us = 50000;
  full.modem_busy = true;
  full.want_tracks = true;
  full.have_nav = true;
  full.nav = kSeedNav;
  full.scans = 2;
  full.scan[0].time_us = 5000;
  full.scan[0].count = 2;
  full.scan[0].contacts[0] = hal::SonarContact{50.0f, 0.0f, 0.0f, 3.0f};
  full.scan[0].contacts[1] = hal::SonarContact{51.0f, 0.1f, 0.0f, 3.0f};
  full.scan[1].time_us = 5000;
  full.profiles = 1;
  full.profile[0].time_us = 7000;
  full.profile[0].beam_heading_rad = 1.0f;
  full.profile[0].depth_m = 30.0f;
  full.profile[0].count = 3;
  for (std::uint8_t i = 0; i < 3; ++i)
    full.profile[0].cells[i] = hal::HadcpCell{4.0f * static_cast<float>(i + 1), 0.2f, -0.1f, 0.9f};
  full.rx = 2;
  full.rx_frame[0] = counting_frame(9000, 32);
  full.rx_frame[1] = counting_frame(9000, 5);
  wire_seed(t, "frame_full", 2, buf, wire::encode_frame(full, buf, kWireBuf));
}

void wire_seeds() {
  std::vector<std::uint8_t> buf(kWireBuf);
  wire_simulator_seeds(buf.data());
  wire_vehicle_seeds(buf.data());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s <corpus dir> <source dir>\n", argv[0]);
    return 2;
  }
  g_dir = argv[1];
  frame_seeds();
  hadcp_sonar_seeds();
  map_seeds(argv[2]);
  wire_seeds();
  std::printf("seeds written under %s\n", g_dir.c_str());
  return 0;
}
