// wire/wire.cpp — the vehicle protocol's codec (docs/vehicle.md). Every field is written in the
// order of the tables there; every decoder checks each count against its capacity before it
// reads, and refuses trailing bytes.
#include "firmware/wire/wire.hpp"

#include <cstring>

namespace rdv::wire {
namespace {

constexpr std::size_t kGridNodes = cap::kCurrentMaxNodesXY * cap::kCurrentMaxNodesXY * cap::kCurrentMaxLayers;

// FNV-1a over 32-bit words.
std::uint32_t mix(std::uint32_t h, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) {
    h ^= (v >> (8 * i)) & 0xffu;
    h *= 16777619u;
  }
  return h;
}

void put_text(Writer& w, const char* s, std::size_t max) {
  std::size_t n = 0;
  while (n < max && s[n] != '\0') ++n;
  w.u8(static_cast<std::uint8_t>(n));
  w.bytes(s, n);
}

// A length-prefixed text into a NUL-terminated buffer of capacity bytes; refuses NUL inside.
bool get_text(Reader& r, char* out, std::size_t capacity) {
  const std::size_t n = r.u8();
  const std::uint8_t* p = r.take(n);
  if (p == nullptr || n + 1 > capacity) return false;
  for (std::size_t i = 0; i < n; ++i) {
    if (p[i] == 0) return false;
    out[i] = static_cast<char>(p[i]);
  }
  out[n] = '\0';
  return true;
}

std::size_t finish(std::uint8_t* out, MessageType type, const Writer& w) {
  if (!w.ok() || w.size() < kHeaderBytes) return 0;
  const std::size_t payload = w.size() - kHeaderBytes;
  if (payload > kMaxPayloadBytes) return 0;
  encode_header(out, type, static_cast<std::uint32_t>(payload));
  return w.size();
}

Writer payload_writer(std::uint8_t* out, std::size_t capacity) {
  Writer w(out, capacity);
  for (std::size_t i = 0; i < kHeaderBytes; ++i) w.u8(0);  // the header, written by finish()
  return w;
}

// ---- the HAL types --------------------------------------------------------------------------
void put_nav(Writer& w, const hal::NavEstimate& n) {
  w.u64(n.time_us);
  w.f64(n.north_m);
  w.f64(n.east_m);
  w.f64(n.depth_m);
  w.f32(n.heading_rad);
  w.f32(n.pitch_rad);
  w.f32(n.vel_north_mps);
  w.f32(n.vel_east_mps);
  w.f32(n.vel_down_mps);
  w.f32(n.position_sigma_m);
  w.u8(n.valid ? 1 : 0);
}
void get_nav(Reader& r, hal::NavEstimate& n) {
  n.time_us = r.u64();
  n.north_m = r.f64();
  n.east_m = r.f64();
  n.depth_m = r.f64();
  n.heading_rad = r.f32();
  n.pitch_rad = r.f32();
  n.vel_north_mps = r.f32();
  n.vel_east_mps = r.f32();
  n.vel_down_mps = r.f32();
  n.position_sigma_m = r.f32();
  const std::uint8_t v = r.u8();
  if (v > 1) r.fail();
  n.valid = v == 1;
}

void put_scan(Writer& w, const hal::SonarScan& s) {
  w.u64(s.time_us);
  w.u8(s.count);
  for (std::size_t i = 0; i < s.count && i < hal::kSonarMaxContacts; ++i) {
    w.f32(s.contacts[i].range_m);
    w.f32(s.contacts[i].bearing_rad);
    w.f32(s.contacts[i].elevation_rad);
    w.f32(s.contacts[i].radius_m);
  }
}
void get_scan(Reader& r, hal::SonarScan& s) {
  s = hal::SonarScan{};
  s.time_us = r.u64();
  s.count = r.u8();
  if (s.count > hal::kSonarMaxContacts) {
    r.fail();
    return;
  }
  for (std::size_t i = 0; i < s.count; ++i) {
    s.contacts[i].range_m = r.f32();
    s.contacts[i].bearing_rad = r.f32();
    s.contacts[i].elevation_rad = r.f32();
    s.contacts[i].radius_m = r.f32();
  }
}

void put_profile(Writer& w, const hal::HadcpProfile& p) {
  w.u64(p.time_us);
  w.f32(p.beam_heading_rad);
  w.f32(p.depth_m);
  w.u8(p.count);
  for (std::size_t i = 0; i < p.count && i < hal::kHadcpMaxCells; ++i) {
    w.f32(p.cells[i].range_m);
    w.f32(p.cells[i].vel_north_mps);
    w.f32(p.cells[i].vel_east_mps);
    w.f32(p.cells[i].correlation);
  }
}
void get_profile(Reader& r, hal::HadcpProfile& p) {
  p = hal::HadcpProfile{};
  p.time_us = r.u64();
  p.beam_heading_rad = r.f32();
  p.depth_m = r.f32();
  p.count = r.u8();
  if (p.count > hal::kHadcpMaxCells) {
    r.fail();
    return;
  }
  for (std::size_t i = 0; i < p.count; ++i) {
    p.cells[i].range_m = r.f32();
    p.cells[i].vel_north_mps = r.f32();
    p.cells[i].vel_east_mps = r.f32();
    p.cells[i].correlation = r.f32();
  }
}

void put_modem(Writer& w, const hal::ModemFrame& f) {
  w.u64(f.time_us);
  const std::size_t n = f.length <= hal::kModemFrameBytes ? f.length : hal::kModemFrameBytes;
  w.u8(static_cast<std::uint8_t>(n));
  w.bytes(f.bytes, n);
}
void get_modem(Reader& r, hal::ModemFrame& f) {
  f = hal::ModemFrame{};
  f.time_us = r.u64();
  f.length = r.u8();
  if (f.length > hal::kModemFrameBytes) {
    r.fail();
    return;
  }
  r.bytes(f.bytes, f.length);
}

void put_setpoint(Writer& w, const hal::AutopilotSetpoint& s) {
  w.u64(s.time_us);
  w.f32(s.heading_rad);
  w.f32(s.speed_mps);
  w.f32(s.depth_m);
}
void get_setpoint(Reader& r, hal::AutopilotSetpoint& s) {
  s.time_us = r.u64();
  s.heading_rad = r.f32();
  s.speed_mps = r.f32();
  s.depth_m = r.f32();
}

void put_log(Writer& w, const LogLine& l) {
  w.u8(static_cast<std::uint8_t>(l.level));
  put_text(w, l.component, kMaxComponentBytes);
  put_text(w, l.text, hal::kLogLineBytes - 1);
}
void get_log(Reader& r, LogLine& l) {
  const std::uint8_t level = r.u8();
  if (level > static_cast<std::uint8_t>(hal::LogLevel::Error)) r.fail();
  l.level = static_cast<hal::LogLevel>(level);
  if (!get_text(r, l.component, sizeof(l.component)) || !get_text(r, l.text, sizeof(l.text))) r.fail();
}

void put_forecast(Writer& w, const world::ObstacleForecast& f) {
  w.u16(f.track_id);
  for (int i = 0; i < 3; ++i) w.f32(f.position_m[i]);
  for (int i = 0; i < 3; ++i) w.f32(f.velocity_mps[i]);
  w.f32(f.t0_s);
  w.f32(f.radius_m);
  w.f32(f.sigma0_m);
  w.f32(f.sigma_growth_m2_per_s);
  w.f32(f.sigma_v_mps);
  w.f32(f.accel_psd_m2_per_s3);
  w.f32(f.horizon_s);
}
void get_forecast(Reader& r, world::ObstacleForecast& f) {
  f.track_id = r.u16();
  for (int i = 0; i < 3; ++i) f.position_m[i] = r.f32();
  for (int i = 0; i < 3; ++i) f.velocity_mps[i] = r.f32();
  f.t0_s = r.f32();
  f.radius_m = r.f32();
  f.sigma0_m = r.f32();
  f.sigma_growth_m2_per_s = r.f32();
  f.sigma_v_mps = r.f32();
  f.accel_psd_m2_per_s3 = r.f32();
  f.horizon_s = r.f32();
}

void put_forecasts(Writer& w, std::uint8_t n, const world::ObstacleForecast* f) {
  w.u8(n);
  for (std::size_t i = 0; i < n; ++i) put_forecast(w, f[i]);
}
std::uint8_t get_forecasts(Reader& r, world::ObstacleForecast* f) {
  const std::uint8_t n = r.u8();
  if (n > cap::kMaxTracks) {
    r.fail();
    return 0;
  }
  for (std::size_t i = 0; i < n; ++i) get_forecast(r, f[i]);
  return n;
}

void put_grid_geometry(Writer& w, const hal::CurrentForecastView& g) {
  w.u16(g.nx);
  w.u16(g.ny);
  w.u16(g.nz);
  w.f32(g.spacing_xy_m);
  w.f32(g.spacing_z_m);
  w.f32(g.origin_north_m);
  w.f32(g.origin_east_m);
  w.f32(g.origin_depth_m);
  w.u64(g.valid_at_us);
}
// The node count, or 0 (and r failed) when it is above the capacity.
std::size_t get_grid_geometry(Reader& r, hal::CurrentForecastView& g) {
  g.nx = r.u16();
  g.ny = r.u16();
  g.nz = r.u16();
  g.spacing_xy_m = r.f32();
  g.spacing_z_m = r.f32();
  g.origin_north_m = r.f32();
  g.origin_east_m = r.f32();
  g.origin_depth_m = r.f32();
  g.valid_at_us = r.u64();
  const std::size_t n = static_cast<std::size_t>(g.nx) * g.ny * g.nz;
  if (n > kGridNodes) {
    r.fail();
    return 0;
  }
  return n;
}

// Plan: its image (the layout of this source revision, checked by the fingerprint), then its
// booleans again as bytes (the image's bool bytes are never read back).
void put_plan(Writer& w, const plan::Plan& p) {
  w.u32(static_cast<std::uint32_t>(sizeof(plan::Plan)));
  w.bytes(&p, sizeof(plan::Plan));
  w.u8(p.valid ? 1 : 0);
  w.u8(p.warm_started ? 1 : 0);
  w.u8(p.breakdown.feasible ? 1 : 0);
}
void get_plan(Reader& r, plan::Plan& p) {
  if (r.u32() != sizeof(plan::Plan)) {
    r.fail();
    return;
  }
  const std::uint8_t* img = r.take(sizeof(plan::Plan));
  if (img == nullptr) return;
  std::memcpy(static_cast<void*>(&p), img, sizeof(plan::Plan));
  p.valid = r.u8() != 0;
  p.warm_started = r.u8() != 0;
  p.breakdown.feasible = r.u8() != 0;
  if (p.control_count > cap::kMaxControlPoints) r.fail();
}

void put_plan_report(Writer& w, const PlanReport& p) {
  put_plan(w, p.plan);
  w.u32(p.episodes);
  w.u32(p.record_stride);
  w.u16(p.records);
  for (std::size_t i = 0; i < p.records && i < cap::kMaxIterationRecords; ++i) {
    w.f32(p.record[i].best_cost);
    w.f32(p.record[i].best_violation);
    w.u32(p.record[i].evaluations);
  }
  w.u8(p.tracker_ready ? 1 : 0);
  put_forecasts(w, p.forecasts, p.forecast);
  w.u8(p.current_ready ? 1 : 0);
  put_grid_geometry(w, p.grid);
  const std::size_t n = static_cast<std::size_t>(p.grid.nx) * p.grid.ny * p.grid.nz;
  for (std::size_t i = 0; i < n && i < kGridNodes; ++i) {
    w.f32(p.u[i]);
    w.f32(p.v[i]);
    w.f32(p.w[i]);
  }
}
void get_plan_report(Reader& r, PlanReport& p) {
  get_plan(r, p.plan);
  p.episodes = r.u32();
  p.record_stride = r.u32();
  p.records = r.u16();
  if (p.records > cap::kMaxIterationRecords) {
    r.fail();
    return;
  }
  for (std::size_t i = 0; i < p.records; ++i) {
    p.record[i].best_cost = r.f32();
    p.record[i].best_violation = r.f32();
    p.record[i].evaluations = r.u32();
  }
  p.tracker_ready = r.u8() != 0;
  p.forecasts = get_forecasts(r, p.forecast);
  p.current_ready = r.u8() != 0;
  const std::size_t n = get_grid_geometry(r, p.grid);
  if (n * 12 > r.left()) {
    r.fail();
    return;
  }
  for (std::size_t i = 0; i < n; ++i) {
    p.u[i] = r.f32();
    p.v[i] = r.f32();
    p.w[i] = r.f32();
  }
  p.grid.u_mps = p.u;
  p.grid.v_mps = p.v;
  p.grid.w_mps = p.w;
}

void put_telemetry(Writer& w, const Telemetry& t) {
  w.u8(t.mission_state);
  w.u8(t.has_request ? 1 : 0);
  w.u16(t.frames_pending);
  w.u32(t.replans);
  w.f32(t.cross_track_m);
  put_nav(w, t.nav);
  put_setpoint(w, t.setpoint);
  w.u32(t.sensor_rejections);
  w.u32(t.frame_overruns);
  w.f32(t.current_north_mps);
  w.f32(t.current_east_mps);
}
void get_telemetry(Reader& r, Telemetry& t) {
  t.mission_state = r.u8();
  if (t.mission_state > static_cast<std::uint8_t>(mission::MissionState::Failsafe)) r.fail();
  t.has_request = r.u8() != 0;
  t.frames_pending = r.u16();
  t.replans = r.u32();
  t.cross_track_m = r.f32();
  get_nav(r, t.nav);
  get_setpoint(r, t.setpoint);
  t.sensor_rejections = r.u32();
  t.frame_overruns = r.u32();
  t.current_north_mps = r.f32();
  t.current_east_mps = r.f32();
}

Status done(const Reader& r) {
  if (!r.ok()) return Status::Corrupt;
  return r.done() ? Status::Ok : Status::Corrupt;
}

}  // namespace

const char* to_string(MessageType t) {
  switch (t) {
    case MessageType::Hello: return "hello";
    case MessageType::MissionStart: return "mission_start";
    case MessageType::Frame: return "frame";
    case MessageType::Finish: return "finish";
    case MessageType::HelloAck: return "hello_ack";
    case MessageType::StartAck: return "start_ack";
    case MessageType::FrameReply: return "frame_reply";
    case MessageType::Final: return "final";
    case MessageType::Error: return "error";
  }
  return "unknown";
}

bool is_known(std::uint8_t t) { return (t >= 0x01 && t <= 0x04) || (t >= 0x81 && t <= 0x85); }

std::uint32_t layout_fingerprint() {
  std::uint32_t h = 2166136261u;
  h = mix(h, kProtocolVersion);
  h = mix(h, static_cast<std::uint32_t>(sizeof(app::AppConfig)));
  h = mix(h, static_cast<std::uint32_t>(sizeof(plan::Plan)));
  h = mix(h, static_cast<std::uint32_t>(cap::kMaxControlPoints));
  h = mix(h, static_cast<std::uint32_t>(cap::kMaxTasks));
  h = mix(h, static_cast<std::uint32_t>(app::VehicleApp::task_count()));
  return h;
}

// ---- cursors ------------------------------------------------------------------------------------
void Writer::u8(std::uint8_t v) {
  if (at_ >= cap_) {
    ok_ = false;
    return;
  }
  buf_[at_++] = v;
}
void Writer::u16(std::uint16_t v) {
  u8(static_cast<std::uint8_t>(v));
  u8(static_cast<std::uint8_t>(v >> 8));
}
void Writer::u32(std::uint32_t v) {
  u16(static_cast<std::uint16_t>(v));
  u16(static_cast<std::uint16_t>(v >> 16));
}
void Writer::u64(std::uint64_t v) {
  u32(static_cast<std::uint32_t>(v));
  u32(static_cast<std::uint32_t>(v >> 32));
}
void Writer::f32(float v) {
  std::uint32_t b;
  std::memcpy(&b, &v, 4);
  u32(b);
}
void Writer::f64(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, 8);
  u64(b);
}
void Writer::bytes(const void* p, std::size_t n) {
  if (n > cap_ - at_ || (n > 0 && p == nullptr)) {
    ok_ = false;
    return;
  }
  if (n > 0) std::memcpy(buf_ + at_, p, n);
  at_ += n;
}

std::uint8_t Reader::u8() {
  if (!ok_ || at_ >= size_) {
    ok_ = false;
    return 0;
  }
  return buf_[at_++];
}
std::uint16_t Reader::u16() {
  const std::uint16_t lo = u8();
  return static_cast<std::uint16_t>(lo | (static_cast<std::uint16_t>(u8()) << 8));
}
std::uint32_t Reader::u32() {
  const std::uint32_t lo = u16();
  return lo | (static_cast<std::uint32_t>(u16()) << 16);
}
std::uint64_t Reader::u64() {
  const std::uint64_t lo = u32();
  return lo | (static_cast<std::uint64_t>(u32()) << 32);
}
float Reader::f32() {
  const std::uint32_t b = u32();
  float v;
  std::memcpy(&v, &b, 4);
  return v;
}
double Reader::f64() {
  const std::uint64_t b = u64();
  double v;
  std::memcpy(&v, &b, 8);
  return v;
}
const std::uint8_t* Reader::take(std::size_t n) {
  if (!ok_ || n > size_ - at_) {
    ok_ = false;
    return nullptr;
  }
  const std::uint8_t* p = buf_ + at_;
  at_ += n;
  return p;
}
void Reader::bytes(void* p, std::size_t n) {
  const std::uint8_t* src = take(n);
  if (src != nullptr && n > 0) std::memcpy(p, src, n);
}

// ---- header ------------------------------------------------------------------------------------
void encode_header(std::uint8_t* out, MessageType type, std::uint32_t length) {
  out[0] = kMagic0;
  out[1] = kMagic1;
  out[2] = static_cast<std::uint8_t>(type);
  out[3] = 0;
  for (int i = 0; i < 4; ++i) out[4 + i] = static_cast<std::uint8_t>(length >> (8 * i));
}

Status decode_header(const std::uint8_t* in, Header& out) {
  if (in[0] != kMagic0 || in[1] != kMagic1 || in[3] != 0) return Status::Corrupt;
  if (!is_known(in[2])) return Status::Unsupported;
  out.type = static_cast<MessageType>(in[2]);
  out.length = 0;
  for (int i = 0; i < 4; ++i) out.length |= static_cast<std::uint32_t>(in[4 + i]) << (8 * i);
  return out.length > kMaxPayloadBytes ? Status::OutOfRange : Status::Ok;
}

// ---- messages ----------------------------------------------------------------------------------
std::size_t encode_hello(MessageType type, const Hello& h, std::uint8_t* out, std::size_t capacity) {
  Writer w = payload_writer(out, capacity);
  w.u16(h.version);
  w.u32(h.fingerprint);
  if (type == MessageType::HelloAck) {
    w.u8(h.accepted ? 1 : 0);
    put_text(w, h.reason, sizeof(h.reason) - 1);
  }
  return finish(out, type, w);
}

Status decode_hello(const std::uint8_t* p, std::size_t n, Hello& out) {
  Reader r(p, n);
  out.version = r.u16();
  out.fingerprint = r.u32();
  out.accepted = true;
  out.reason[0] = '\0';
  if (r.ok() && !r.done()) {  // the HelloAck's verdict
    const std::uint8_t a = r.u8();
    if (a > 1) r.fail();
    out.accepted = a == 1;
    if (!get_text(r, out.reason, sizeof(out.reason))) r.fail();
  }
  return done(r);
}

std::size_t encode_mission_start(const hal::MapView& map, const hal::CurrentForecastView& f,
                                 const app::AppConfig& config, const char* key_hex, std::size_t key_length,
                                 std::uint8_t* out, std::size_t capacity) {
  Writer w = payload_writer(out, capacity);
  w.u16(map.rows);
  w.u16(map.cols);
  w.f32(map.cell_m);
  w.f64(map.origin_north_m);
  w.f64(map.origin_east_m);
  w.f64(map.utm_easting0_m);
  w.f64(map.utm_northing0_m);
  w.i16(map.utm_zone);
  w.bytes(map.water, static_cast<std::size_t>(map.rows) * map.cols);
  put_grid_geometry(w, f);
  const std::size_t n = static_cast<std::size_t>(f.nx) * f.ny * f.nz;
  for (const float* c : {f.u_mps, f.v_mps, f.w_mps})
    for (std::size_t i = 0; i < n; ++i) w.f32(c == nullptr ? 0.0f : c[i]);
  app::AppConfig image = config;  // the vehicle sets its own pointers
  image.link.authenticator = nullptr;
  image.link.store = nullptr;
  w.u32(static_cast<std::uint32_t>(sizeof(app::AppConfig)));
  w.bytes(&image, sizeof(app::AppConfig));
  if (key_length > kMaxKeyHexBytes) return 0;
  w.u8(static_cast<std::uint8_t>(key_length));
  w.bytes(key_hex, key_length);
  return finish(out, MessageType::MissionStart, w);
}

Status decode_mission_start(const std::uint8_t* p, std::size_t n, MissionStartView& out) {
  Reader r(p, n);
  out.map.rows = r.u16();
  out.map.cols = r.u16();
  out.map.cell_m = r.f32();
  out.map.origin_north_m = r.f64();
  out.map.origin_east_m = r.f64();
  out.map.utm_easting0_m = r.f64();
  out.map.utm_northing0_m = r.f64();
  out.map.utm_zone = r.i16();
  const std::size_t cells = static_cast<std::size_t>(out.map.rows) * out.map.cols;
  if (cells > cap::kMapMaxCells) return Status::OutOfRange;
  out.map.water = r.take(cells);
  const std::size_t nodes = get_grid_geometry(r, out.forecast);
  if (!r.ok()) return nodes == 0 && r.left() > 0 ? Status::OutOfRange : Status::Corrupt;
  out.forecast_u = r.take(4 * nodes);
  out.forecast_v = r.take(4 * nodes);
  out.forecast_w = r.take(4 * nodes);
  if (r.u32() != sizeof(app::AppConfig)) return Status::Corrupt;
  const std::uint8_t* img = r.take(sizeof(app::AppConfig));
  if (img != nullptr) std::memcpy(static_cast<void*>(&out.config), img, sizeof(app::AppConfig));
  out.config.link.authenticator = nullptr;
  out.config.link.store = nullptr;
  out.key_length = r.u8();
  if (out.key_length > kMaxKeyHexBytes) return Status::OutOfRange;
  r.bytes(out.key_hex, out.key_length);
  out.key_hex[r.ok() ? out.key_length : 0] = '\0';
  return done(r);
}

std::size_t encode_frame(const FrameIn& f, std::uint8_t* out, std::size_t capacity) {
  if (f.scans > kMaxScansPerFrame || f.profiles > kMaxProfilesPerFrame || f.rx > kMaxRxPerFrame) return 0;
  Writer w = payload_writer(out, capacity);
  w.u64(f.time_us);
  w.u8(static_cast<std::uint8_t>((f.modem_busy ? 1u : 0u) | (f.want_tracks ? 2u : 0u)));
  w.u8(f.have_nav ? 1 : 0);
  if (f.have_nav) put_nav(w, f.nav);
  w.u8(f.scans);
  for (std::size_t i = 0; i < f.scans; ++i) put_scan(w, f.scan[i]);
  w.u8(f.profiles);
  for (std::size_t i = 0; i < f.profiles; ++i) put_profile(w, f.profile[i]);
  w.u8(f.rx);
  for (std::size_t i = 0; i < f.rx; ++i) put_modem(w, f.rx_frame[i]);
  return finish(out, MessageType::Frame, w);
}

Status decode_frame(const std::uint8_t* p, std::size_t n, FrameIn& out) {
  Reader r(p, n);
  out.time_us = r.u64();
  const std::uint8_t flags = r.u8();
  if ((flags & ~3u) != 0) return Status::Corrupt;
  out.modem_busy = (flags & 1u) != 0;
  out.want_tracks = (flags & 2u) != 0;
  const std::uint8_t nav = r.u8();
  if (nav > 1) return Status::Corrupt;
  out.have_nav = nav == 1;
  if (out.have_nav) get_nav(r, out.nav);
  out.scans = r.u8();
  if (out.scans > kMaxScansPerFrame) return Status::OutOfRange;
  for (std::size_t i = 0; i < out.scans && r.ok(); ++i) get_scan(r, out.scan[i]);
  out.profiles = r.u8();
  if (out.profiles > kMaxProfilesPerFrame) return Status::OutOfRange;
  for (std::size_t i = 0; i < out.profiles && r.ok(); ++i) get_profile(r, out.profile[i]);
  out.rx = r.u8();
  if (out.rx > kMaxRxPerFrame) return Status::OutOfRange;
  for (std::size_t i = 0; i < out.rx && r.ok(); ++i) get_modem(r, out.rx_frame[i]);
  return done(r);
}

std::size_t encode_frame_reply(const FrameOut& f, std::uint8_t* out, std::size_t capacity) {
  if (f.tx > kMaxTxPerFrame || f.logs > kMaxLogLinesPerFrame) return 0;
  Writer w = payload_writer(out, capacity);
  w.u64(f.time_us);
  w.u32(f.commands);
  if (f.commands > 0) put_setpoint(w, f.command);
  w.u8(f.tx);
  for (std::size_t i = 0; i < f.tx; ++i) put_modem(w, f.tx_frame[i]);
  w.u16(f.logs);
  w.u32(f.logs_dropped);
  for (std::size_t i = 0; i < f.logs; ++i) put_log(w, f.log[i]);
  put_telemetry(w, f.telemetry);
  w.u8(f.have_tracks ? 1 : 0);
  if (f.have_tracks) put_forecasts(w, f.tracks, f.track);
  w.u8(f.have_plan ? 1 : 0);
  if (f.have_plan) put_plan_report(w, f.plan);
  return finish(out, MessageType::FrameReply, w);
}

Status decode_frame_reply(const std::uint8_t* p, std::size_t n, FrameOut& out) {
  Reader r(p, n);
  out.time_us = r.u64();
  out.commands = r.u32();
  if (out.commands > 0) get_setpoint(r, out.command);
  out.tx = r.u8();
  if (out.tx > kMaxTxPerFrame) return Status::OutOfRange;
  for (std::size_t i = 0; i < out.tx && r.ok(); ++i) get_modem(r, out.tx_frame[i]);
  out.logs = r.u16();
  out.logs_dropped = r.u32();
  if (out.logs > kMaxLogLinesPerFrame) return Status::OutOfRange;
  for (std::size_t i = 0; i < out.logs && r.ok(); ++i) get_log(r, out.log[i]);
  get_telemetry(r, out.telemetry);
  const std::uint8_t tracks = r.u8();
  if (tracks > 1) return Status::Corrupt;
  out.have_tracks = tracks == 1;
  out.tracks = out.have_tracks ? get_forecasts(r, out.track) : 0;
  const std::uint8_t plan = r.u8();
  if (plan > 1) return Status::Corrupt;
  out.have_plan = plan == 1;
  if (out.have_plan && r.ok()) get_plan_report(r, out.plan);
  return done(r);
}

std::size_t encode_start_ack(const StartAck& a, std::uint8_t* out, std::size_t capacity) {
  if (a.logs > kMaxLogLinesPerFrame) return 0;
  Writer w = payload_writer(out, capacity);
  w.u8(a.status);
  w.u16(a.logs);
  for (std::size_t i = 0; i < a.logs; ++i) put_log(w, a.log[i]);
  return finish(out, MessageType::StartAck, w);
}

Status decode_start_ack(const std::uint8_t* p, std::size_t n, StartAck& out) {
  Reader r(p, n);
  out.status = r.u8();
  out.logs = r.u16();
  if (out.logs > kMaxLogLinesPerFrame) return Status::OutOfRange;
  for (std::size_t i = 0; i < out.logs && r.ok(); ++i) get_log(r, out.log[i]);
  return done(r);
}

std::size_t encode_final(const Final& f, std::uint8_t* out, std::size_t capacity) {
  static_assert(sizeof(comms::LinkCounters) % 4 == 0, "LinkCounters is a list of u32");
  if (f.tasks > cap::kMaxTasks) return 0;
  Writer w = payload_writer(out, capacity);
  std::uint32_t words[sizeof(comms::LinkCounters) / 4];
  std::memcpy(words, &f.link, sizeof(words));
  w.u16(static_cast<std::uint16_t>(sizeof(words) / 4));
  for (std::uint32_t v : words) w.u32(v);
  w.u8(f.tasks);
  for (std::size_t i = 0; i < f.tasks; ++i) {
    const sched::TaskStats& t = f.task[i];
    w.u32(t.runs);
    w.u32(t.slips);
    w.u32(t.overruns);
    w.u32(t.skips);
    w.u32(t.max_us);
    w.u64(t.total_us);
  }
  return finish(out, MessageType::Final, w);
}

Status decode_final(const std::uint8_t* p, std::size_t n, Final& out) {
  Reader r(p, n);
  std::uint32_t words[sizeof(comms::LinkCounters) / 4];
  if (r.u16() != sizeof(words) / 4) return Status::Corrupt;
  for (std::uint32_t& v : words) v = r.u32();
  std::memcpy(&out.link, words, sizeof(words));
  out.tasks = r.u8();
  if (out.tasks > cap::kMaxTasks) return Status::OutOfRange;
  for (std::size_t i = 0; i < out.tasks; ++i) {
    sched::TaskStats& t = out.task[i];
    t.runs = r.u32();
    t.slips = r.u32();
    t.overruns = r.u32();
    t.skips = r.u32();
    t.max_us = r.u32();
    t.total_us = r.u64();
  }
  return done(r);
}

std::size_t encode_empty(MessageType type, std::uint8_t* out, std::size_t capacity) {
  Writer w = payload_writer(out, capacity);
  return finish(out, type, w);
}

std::size_t encode_error(const char* text, std::uint8_t* out, std::size_t capacity) {
  Writer w = payload_writer(out, capacity);
  put_text(w, text, 255);
  return finish(out, MessageType::Error, w);
}

Status decode_error(const std::uint8_t* p, std::size_t n, char* text, std::size_t capacity) {
  Reader r(p, n);
  if (!get_text(r, text, capacity)) return Status::Corrupt;
  return done(r);
}

// ---- telemetry of the app ------------------------------------------------------------------------
void fill_telemetry(const app::VehicleApp& a, Telemetry& t) {
  t.mission_state = static_cast<std::uint8_t>(a.mission().state());
  t.has_request = a.mission().has_request();
  t.frames_pending = static_cast<std::uint16_t>(a.link().frames_pending());
  t.replans = a.mission().replans();
  t.cross_track_m = a.guidance().cross_track_m();
  t.nav = a.nav();
  t.setpoint = a.setpoint();
  t.sensor_rejections = a.sensor_rejections();
  t.frame_overruns = a.frame_overruns();
  const Vec3f c = a.current_at_nav();
  t.current_north_mps = c.x();
  t.current_east_mps = c.y();
}

std::uint8_t fill_forecasts(const app::VehicleApp& a, world::ObstacleForecast* out) {
  return static_cast<std::uint8_t>(a.tracker().forecasts(out, cap::kMaxTracks));
}

void fill_plan_report(const app::VehicleApp& a, PlanReport& out) {
  const plan::Planner& planner = a.planner();
  const plan::Optimizer& opt = planner.optimizer();
  out.plan = planner.current();
  out.episodes = planner.episodes();
  out.record_stride = opt.record_stride();
  out.records = opt.records();
  for (std::uint16_t i = 0; i < out.records; ++i) out.record[i] = opt.record(i);
  out.tracker_ready = a.tracker().ready();
  out.forecasts = out.tracker_ready ? fill_forecasts(a, out.forecast) : 0;
  const world::CurrentField& c = a.current();
  out.current_ready = c.ready();
  out.grid = hal::CurrentForecastView{};
  if (!c.ready()) return;
  out.grid.nx = c.nx();
  out.grid.ny = c.ny();
  out.grid.nz = c.nz();
  out.grid.spacing_xy_m = c.spacing_xy_m();
  out.grid.spacing_z_m = c.spacing_z_m();
  out.grid.origin_north_m = c.origin_north_m();
  out.grid.origin_east_m = c.origin_east_m();
  out.grid.origin_depth_m = c.origin_depth_m();
  for (std::uint16_t k = 0; k < c.nz(); ++k)
    for (std::uint16_t j = 0; j < c.ny(); ++j)
      for (std::uint16_t i = 0; i < c.nx(); ++i) {
        const std::size_t q = (static_cast<std::size_t>(k) * c.ny() + j) * c.nx() + i;
        const Vec3f v = c.node(i, j, k);
        out.u[q] = v.x();
        out.v[q] = v.y();
        out.w[q] = v.z();
      }
}

}  // namespace rdv::wire
