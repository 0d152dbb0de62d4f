// wire/wire.hpp — the vehicle protocol: the lockstep byte-stream messages between a simulator (or
// a vehicle integration) and the vehicle program rdv-vehicle (docs/vehicle.md has every byte).
// Each message is an 8-byte header ('R' 'V', type, 0, payload length u32 LE) and its payload;
// every number is little-endian, floats are IEEE-754 bit patterns.
// Owns: the message types, the protocol version, the size limits, and the codec of every payload
// into and out of caller-owned buffers and fixed-size structs. Never: allocates, reads or writes a
// file descriptor (the transport is the caller's), or trusts a length it has not checked against
// both the buffer and the message's own limit.
#pragma once
#include <cstddef>
#include <cstdint>

#include "firmware/app/vehicle_app.hpp"
#include "firmware/core/status.hpp"
#include "hal/types.hpp"

namespace rdv::wire {

// Bump on any change of a payload's layout; a peer with another version is refused at Hello.
inline constexpr std::uint16_t kProtocolVersion = 2;
inline constexpr std::size_t kHeaderBytes = 8;
inline constexpr std::uint8_t kMagic0 = 'R', kMagic1 = 'V';
// Largest payload either side accepts: the mission start (a kMapMaxCells raster, the largest
// current forecast and the configuration image) and the plan report (the current field) fit.
inline constexpr std::size_t kMaxPayloadBytes = std::size_t{512} * 1024;

// The driver buffers of the vehicle backend, as deep as the SIL's (sil/sim/sil_hal.hpp,
// modem_channel.hpp): a full buffer drops its oldest item, so what the firmware polls is the
// same whether the frames arrive one by one or were queued in the simulator.
inline constexpr std::size_t kSonarQueue = 8;
inline constexpr std::size_t kHadcpQueue = 4;
inline constexpr std::size_t kModemRxQueue = 16;
// Per frame: what a frame message may carry, what a reply may carry.
inline constexpr std::size_t kMaxScansPerFrame = kSonarQueue;
inline constexpr std::size_t kMaxProfilesPerFrame = kHadcpQueue;
inline constexpr std::size_t kMaxRxPerFrame = kModemRxQueue;
inline constexpr std::size_t kMaxTxPerFrame = 4;
inline constexpr std::size_t kMaxLogLinesPerFrame = 128;
inline constexpr std::size_t kMaxComponentBytes = 31;
inline constexpr std::size_t kMaxKeyHexBytes = 64;

enum class MessageType : std::uint8_t {
  Hello = 0x01,         // sim -> vehicle: version, layout fingerprint
  MissionStart = 0x02,  // sim -> vehicle: map, forecast, configuration, link key
  Frame = 0x03,         // sim -> vehicle: time and sensor data of one lockstep frame
  Finish = 0x04,        // sim -> vehicle: the run is over; answer with Final and exit
  HelloAck = 0x81,      // vehicle -> sim: its version and fingerprint, accepted or refused
  StartAck = 0x82,      // vehicle -> sim: the init status and the init's log lines
  FrameReply = 0x83,    // vehicle -> sim: setpoint, modem tx, log lines, telemetry
  Final = 0x84,         // vehicle -> sim: the end counters (link, scheduler)
  Error = 0x85,         // either way: a refusal in words, then the sender stops
};
const char* to_string(MessageType t);
bool is_known(std::uint8_t type);

// A fingerprint of the layouts the configuration and plan images depend on (sizes of the
// imaged structs, the capacities): two builds that differ in one are refused at Hello.
std::uint32_t layout_fingerprint();

// ---- byte cursors over caller memory -------------------------------------------------------------
class Writer {
 public:
  Writer(std::uint8_t* buf, std::size_t capacity) : buf_(buf), cap_(capacity) {}
  void u8(std::uint8_t v);
  void u16(std::uint16_t v);
  void u32(std::uint32_t v);
  void u64(std::uint64_t v);
  void i16(std::int16_t v) { u16(static_cast<std::uint16_t>(v)); }
  void f32(float v);
  void f64(double v);
  void bytes(const void* p, std::size_t n);
  std::size_t size() const { return at_; }
  bool ok() const { return ok_; }  // false once anything did not fit

 private:
  std::uint8_t* buf_;
  std::size_t cap_, at_ = 0;
  bool ok_ = true;
};

class Reader {
 public:
  Reader(const std::uint8_t* buf, std::size_t size) : buf_(buf), size_(size) {}
  std::uint8_t u8();
  std::uint16_t u16();
  std::uint32_t u32();
  std::uint64_t u64();
  std::int16_t i16() { return static_cast<std::int16_t>(u16()); }
  float f32();
  double f64();
  void bytes(void* p, std::size_t n);
  const std::uint8_t* take(std::size_t n);  // a view of the next n bytes, nullptr if short
  bool ok() const { return ok_; }           // false once a read ran past the end
  bool done() const { return ok_ && at_ == size_; }
  std::size_t left() const { return size_ - at_; }
  void fail() { ok_ = false; }

 private:
  const std::uint8_t* buf_;
  std::size_t size_, at_ = 0;
  bool ok_ = true;
};

// ---- header ----------------------------------------------------------------------------------------
struct Header {
  MessageType type = MessageType::Error;
  std::uint32_t length = 0;
};
void encode_header(std::uint8_t* out, MessageType type, std::uint32_t length);
// Corrupt: bad magic or reserved byte; Unsupported: unknown type; OutOfRange: length above
// kMaxPayloadBytes (an oversized message is refused before it is read).
Status decode_header(const std::uint8_t* in, Header& out);

// ---- the messages ------------------------------------------------------------------------------------
struct Hello {
  std::uint16_t version = kProtocolVersion;
  std::uint32_t fingerprint = 0;
  bool accepted = true;   // HelloAck only
  char reason[120] = {};  // HelloAck only, when refused
};

// Sim -> vehicle, one lockstep frame: the clock, whether the modem is busy at the frame's start
// (transmitting or hearing a frame), and what the drivers delivered since the last frame.
struct FrameIn {
  hal::TimeUs time_us = 0;
  bool modem_busy = false;
  bool want_tracks = false;  // telemetry: include the tracker's forecasts in the reply
  bool have_nav = false;
  hal::NavEstimate nav{};
  std::uint8_t scans = 0, profiles = 0, rx = 0;
  hal::SonarScan scan[kMaxScansPerFrame]{};
  hal::HadcpProfile profile[kMaxProfilesPerFrame]{};
  hal::ModemFrame rx_frame[kMaxRxPerFrame]{};
};

struct LogLine {
  hal::LogLevel level = hal::LogLevel::Info;
  char component[kMaxComponentBytes + 1] = {};
  char text[hal::kLogLineBytes] = {};
};

// The firmware's state the simulator records each frame (docs/vehicle.md, "Telemetry").
struct Telemetry {
  std::uint8_t mission_state = 0;
  bool has_request = false;
  std::uint16_t frames_pending = 0;
  std::uint32_t replans = 0;
  float cross_track_m = 0.0f;
  hal::NavEstimate nav{};
  hal::AutopilotSetpoint setpoint{};
  std::uint32_t sensor_rejections = 0;
  std::uint32_t frame_overruns = 0;
  float current_north_mps = 0.0f;  // VehicleApp::current_at_nav(): the estimate at the app's nav
  float current_east_mps = 0.0f;
};

// What the planner accepted, with what the report re-evaluates it over (sent once per plan).
struct PlanReport {
  plan::Plan plan{};
  std::uint32_t episodes = 0;
  std::uint32_t record_stride = 1;
  std::uint16_t records = 0;
  plan::IterationRecord record[cap::kMaxIterationRecords]{};
  bool tracker_ready = false;
  std::uint8_t forecasts = 0;
  world::ObstacleForecast forecast[cap::kMaxTracks]{};
  bool current_ready = false;
  hal::CurrentForecastView grid{};  // geometry; values in u/v/w below, node order of the view
  float u[cap::kCurrentMaxNodesXY * cap::kCurrentMaxNodesXY * cap::kCurrentMaxLayers]{};
  float v[cap::kCurrentMaxNodesXY * cap::kCurrentMaxNodesXY * cap::kCurrentMaxLayers]{};
  float w[cap::kCurrentMaxNodesXY * cap::kCurrentMaxNodesXY * cap::kCurrentMaxLayers]{};
};

// Vehicle -> sim, the answer to one frame.
struct FrameOut {
  hal::TimeUs time_us = 0;     // the frame's time, echoed
  std::uint32_t commands = 0;  // autopilot commands this frame; the last one below
  hal::AutopilotSetpoint command{};
  std::uint8_t tx = 0;
  hal::ModemFrame tx_frame[kMaxTxPerFrame]{};
  std::uint16_t logs = 0;
  std::uint32_t logs_dropped = 0;  // lines beyond kMaxLogLinesPerFrame (lost: a fault)
  LogLine log[kMaxLogLinesPerFrame]{};
  Telemetry telemetry{};
  bool have_tracks = false;
  std::uint8_t tracks = 0;
  world::ObstacleForecast track[cap::kMaxTracks]{};
  bool have_plan = false;
  PlanReport plan{};
};

struct StartAck {
  std::uint8_t status = 0;  // a core Status code: 0 is Ok
  std::uint16_t logs = 0;
  LogLine log[kMaxLogLinesPerFrame]{};
};

struct Final {
  comms::LinkCounters link{};
  std::uint8_t tasks = 0;
  sched::TaskStats task[cap::kMaxTasks]{};
};

// Mission start: the map's and the forecast's geometry with views into the payload (valid while
// the payload buffer is), the configuration image and the link key.
struct MissionStartView {
  hal::MapView map{};
  hal::CurrentForecastView forecast{};
  const std::uint8_t* forecast_u = nullptr;  // nx*ny*nz little-endian floats each
  const std::uint8_t* forecast_v = nullptr;
  const std::uint8_t* forecast_w = nullptr;
  app::AppConfig config{};
  std::uint8_t key_length = 0;
  char key_hex[kMaxKeyHexBytes + 1] = {};
};

// Encoders write header + payload into out (capacity bytes) and return the total size, 0 when
// it does not fit. Decoders take a payload (header removed) and return Ok or why not: Corrupt
// (short, trailing bytes, a bad field), OutOfRange (a count above its capacity).
std::size_t encode_hello(MessageType type, const Hello& h, std::uint8_t* out, std::size_t capacity);
Status decode_hello(const std::uint8_t* p, std::size_t n, Hello& out);
std::size_t encode_mission_start(const hal::MapView& map, const hal::CurrentForecastView& forecast,
                                 const app::AppConfig& config, const char* key_hex, std::size_t key_length,
                                 std::uint8_t* out, std::size_t capacity);
Status decode_mission_start(const std::uint8_t* p, std::size_t n, MissionStartView& out);
std::size_t encode_frame(const FrameIn& f, std::uint8_t* out, std::size_t capacity);
Status decode_frame(const std::uint8_t* p, std::size_t n, FrameIn& out);
std::size_t encode_frame_reply(const FrameOut& f, std::uint8_t* out, std::size_t capacity);
Status decode_frame_reply(const std::uint8_t* p, std::size_t n, FrameOut& out);
std::size_t encode_start_ack(const StartAck& a, std::uint8_t* out, std::size_t capacity);
Status decode_start_ack(const std::uint8_t* p, std::size_t n, StartAck& out);
std::size_t encode_final(const Final& f, std::uint8_t* out, std::size_t capacity);
Status decode_final(const std::uint8_t* p, std::size_t n, Final& out);
std::size_t encode_empty(MessageType type, std::uint8_t* out, std::size_t capacity);
std::size_t encode_error(const char* text, std::uint8_t* out, std::size_t capacity);
Status decode_error(const std::uint8_t* p, std::size_t n, char* text, std::size_t capacity);

// The telemetry of `a` after its frame, and its plan report (the caller decides when).
void fill_telemetry(const app::VehicleApp& a, Telemetry& out);
void fill_plan_report(const app::VehicleApp& a, PlanReport& out);
std::uint8_t fill_forecasts(const app::VehicleApp& a, world::ObstacleForecast* out);

}  // namespace rdv::wire
