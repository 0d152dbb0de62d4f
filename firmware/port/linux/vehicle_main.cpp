// port/linux/vehicle_main.cpp — rdv-vehicle: the follower's firmware as a Linux program. It
// speaks the vehicle protocol (docs/vehicle.md) on stdin/stdout: Hello, MissionStart, then one
// Frame -> FrameReply exchange per lockstep frame until Finish (answered with Final). Diagnostics
// go to stderr. The same app, task table and scheduler as the in-process SIL and the board.
// Owns: the transport (blocking reads and writes of whole messages), the key file, and the
// fault-injection flags the simulator's tests use. Never: allocates in the frame loop (every
// buffer is static), or runs a frame before a Frame message asks for it.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "firmware/comms/authenticator.hpp"
#include "firmware/port/linux/wire_hal.hpp"
#include "firmware/wire/wire.hpp"

namespace {

using namespace rdv;
namespace lw = rdv::port::linux_wire;

constexpr std::size_t kBufferBytes = wire::kHeaderBytes + wire::kMaxPayloadBytes;
std::uint8_t g_rx[kBufferBytes];
std::uint8_t g_tx[kBufferBytes];
wire::FrameIn g_in;
wire::FrameOut g_out;
wire::StartAck g_start_ack;
wire::MissionStartView g_start;
wire::Final g_final;
lw::WireHal g_hal;
comms::SipHashAuthenticator g_auth;

// Fault injection for the simulator's tests (docs/vehicle.md, "Faults"): at frame N (0-based
// count of Frame messages) the vehicle exits, stops answering, answers garbage (no header),
// announces an oversized reply, or sends a frame reply whose payload does not decode.
struct FaultFlags {
  long die_at = -1, hang_at = -1, garbage_at = -1, oversize_at = -1, corrupt_at = -1;
  long version = wire::kProtocolVersion;
  const char* key_file = nullptr;  // --key-file: the link key (wins over the mission start's)
  bool insecure_no_key = false;    // --insecure-no-key: run the link unauthenticated (development)
};

// The link key of --key-file, checked: 32 hex digits with surrounding whitespace allowed.
char g_key_text[4097];
char g_key_hex[wire::kMaxKeyHexBytes + 1];
std::size_t g_key_length = 0;

bool read_key_file(const char* path) {
  std::FILE* f = std::fopen(path, "rb");
  if (f == nullptr) {
    std::fprintf(stderr, "rdv-vehicle: --key-file %s: cannot open it: %s\n", path, std::strerror(errno));
    return false;
  }
  const std::size_t n = std::fread(g_key_text, 1, sizeof(g_key_text), f);
  std::fclose(f);
  if (n == sizeof(g_key_text)) {
    std::fprintf(stderr, "rdv-vehicle: --key-file %s: not a key file (over 4 KiB)\n", path);
    return false;
  }
  std::size_t len = 0;
  const char* key = comms::trim_key_text(g_key_text, n, len);
  std::size_t at = 0;
  const comms::KeyTextProblem p = comms::check_key_text(key, len, at);
  if (p != comms::KeyTextProblem::None) {
    if (p == comms::KeyTextProblem::NotHex)
      std::fprintf(stderr, "rdv-vehicle: --key-file %s: character %zu ('%c') is not a hexadecimal digit\n", path,
                   at + 1, key[at]);
    else if (p == comms::KeyTextProblem::WrongLength)
      std::fprintf(stderr, "rdv-vehicle: --key-file %s: %zu characters: a key is exactly 32 hexadecimal digits\n", path,
                   len);
    else
      std::fprintf(stderr, "rdv-vehicle: --key-file %s: the key is %s\n", path, comms::to_string(p));
    return false;
  }
  std::memcpy(g_key_hex, key, len);
  g_key_length = len;
  return true;
}

bool read_all(std::uint8_t* p, std::size_t n) {
  while (n > 0) {
    const ssize_t r = ::read(0, p, n);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    p += r;
    n -= static_cast<std::size_t>(r);
  }
  return true;
}

bool write_all(const std::uint8_t* p, std::size_t n) {
  while (n > 0) {
    const ssize_t r = ::write(1, p, n);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    p += r;
    n -= static_cast<std::size_t>(r);
  }
  return true;
}

// One whole message into g_rx; false (with a line on stderr) at end of input or on a bad header.
bool read_message(wire::Header& h) {
  if (!read_all(g_rx, wire::kHeaderBytes)) return false;
  const Status s = wire::decode_header(g_rx, h);
  if (s != Status::Ok) {
    std::fprintf(stderr, "rdv-vehicle: refused a message header: %s\n", to_string(s));
    return false;
  }
  if (!read_all(g_rx + wire::kHeaderBytes, h.length)) {
    std::fprintf(stderr, "rdv-vehicle: input ended inside a %s message\n", wire::to_string(h.type));
    return false;
  }
  return true;
}

int refuse(const char* why) {
  std::fprintf(stderr, "rdv-vehicle: %s\n", why);
  const std::size_t n = wire::encode_error(why, g_tx, sizeof(g_tx));
  (void)write_all(g_tx, n);
  return 2;
}

long parse_long(const char* s) {
  char* end = nullptr;
  const long v = std::strtol(s, &end, 10);
  if (end == s || *end != '\0' || v < 0) {
    std::fprintf(stderr, "rdv-vehicle: not a non-negative integer: '%s'\n", s);
    std::exit(2);
  }
  return v;
}

FaultFlags parse_flags(int argc, char** argv) {
  FaultFlags f;
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    const bool has_value = i + 1 < argc;
    if (std::strcmp(a, "--insecure-no-key") == 0) {
      f.insecure_no_key = true;
      continue;
    }
    if (std::strcmp(a, "--key-file") == 0 && has_value) {
      f.key_file = argv[++i];
      continue;
    }
    if (std::strcmp(a, "--help") == 0) {
      std::printf(
          "usage: rdv-vehicle [--die-at N] [--hang-at N] [--garbage-at N] [--oversize-at N] [--corrupt-at N] "
          "[--protocol-version V] [--key-file PATH] [--insecure-no-key]\n"
          "  speaks the vehicle protocol (docs/vehicle.md) on stdin/stdout; the link key comes from\n"
          "  --key-file or the mission start; without one the vehicle refuses to start\n");
      std::exit(0);
    }
    long* target = std::strcmp(a, "--die-at") == 0             ? &f.die_at
                   : std::strcmp(a, "--hang-at") == 0          ? &f.hang_at
                   : std::strcmp(a, "--garbage-at") == 0       ? &f.garbage_at
                   : std::strcmp(a, "--oversize-at") == 0      ? &f.oversize_at
                   : std::strcmp(a, "--corrupt-at") == 0       ? &f.corrupt_at
                   : std::strcmp(a, "--protocol-version") == 0 ? &f.version
                                                               : nullptr;
    if (target == nullptr || !has_value) {
      std::fprintf(stderr, "rdv-vehicle: unknown option or missing value: '%s' (see --help)\n", a);
      std::exit(2);
    }
    *target = parse_long(argv[++i]);
  }
  return f;
}

int handshake(const FaultFlags& flags) {
  wire::Header h;
  if (!read_message(h)) return 1;
  wire::Hello hello;
  if (h.type != wire::MessageType::Hello ||
      wire::decode_hello(g_rx + wire::kHeaderBytes, h.length, hello) != Status::Ok)
    return refuse("expected a hello message first");
  wire::Hello ack;
  ack.version = static_cast<std::uint16_t>(flags.version);
  ack.fingerprint = wire::layout_fingerprint();
  ack.accepted = hello.version == ack.version && hello.fingerprint == ack.fingerprint;
  if (!ack.accepted)
    std::snprintf(ack.reason, sizeof(ack.reason),
                  hello.version != ack.version ? "protocol version mismatch: simulator %u, vehicle %u"
                                               : "layout fingerprint mismatch (simulator %u, vehicle %u): "
                                                 "build both from the same source",
                  hello.version != ack.version ? hello.version : static_cast<unsigned>(hello.fingerprint),
                  hello.version != ack.version ? ack.version : static_cast<unsigned>(ack.fingerprint));
  const std::size_t n = wire::encode_hello(wire::MessageType::HelloAck, ack, g_tx, sizeof(g_tx));
  if (!write_all(g_tx, n)) return 1;
  if (!ack.accepted) {
    std::fprintf(stderr, "rdv-vehicle: refused the simulator: %s\n", ack.reason);
    return 2;
  }
  return 0;
}

int start_mission(app::VehicleApp& app, const FaultFlags& flags) {
  wire::Header h;
  if (!read_message(h)) return 1;
  if (h.type != wire::MessageType::MissionStart) return refuse("expected a mission_start message after the hello");
  const Status s = wire::decode_mission_start(g_rx + wire::kHeaderBytes, h.length, g_start);
  if (s != Status::Ok) return refuse("malformed mission_start message");
  if (g_hal.data.load(g_start) != Status::Ok) return refuse("mission_start: map or forecast beyond capacity");
  g_start_ack = wire::StartAck{};
  std::uint32_t dropped = 0;
  g_hal.log.collect_into(g_start_ack.log, &g_start_ack.logs, &dropped, wire::kMaxLogLinesPerFrame);
  app::AppConfig config = g_start.config;
  config.link.insecure_no_auth = false;  // only this program's own flag says so
  // Fail closed: a link key from --key-file or the mission start, or no start at all (unless
  // the development flag says otherwise, loudly).
  const char* key = g_key_length > 0 ? g_key_hex : g_start.key_hex;
  const std::size_t key_length = g_key_length > 0 ? g_key_length : g_start.key_length;
  if (key_length > 0) {
    if (g_auth.set_key_hex(key, key_length) != Status::Ok)
      return refuse("mission_start: the link key is malformed or all zero");
    config.link.authenticator = &g_auth;
  } else if (flags.insecure_no_key) {
    config.link.insecure_no_auth = true;
  } else {
    return refuse(
        "no link key: give --key-file PATH or a scenario key (modem.link_key_file); the vehicle refuses to run "
        "an unauthenticated link (--insecure-no-key: development only)");
  }
  const Status init = app.init(config);
  g_start_ack.status = static_cast<std::uint8_t>(init);
  const std::size_t n = wire::encode_start_ack(g_start_ack, g_tx, sizeof(g_tx));
  if (n == 0 || !write_all(g_tx, n)) return 1;
  return init == Status::Ok ? 0 : 2;
}

// The injected faults of frame `count`; true when the vehicle must stop answering normally.
bool inject(const FaultFlags& f, long count) {
  if (count == f.die_at) std::_Exit(9);
  if (count == f.hang_at) {
    for (;;) ::pause();
  }
  if (count == f.garbage_at) {
    static const std::uint8_t garbage[16] = {'n', 'o', 't', ' ', 'a', ' ', 'm', 'e',
                                             's', 's', 'a', 'g', 'e', '!', 0,   0};
    (void)write_all(garbage, sizeof(garbage));
    return true;
  }
  if (count == f.corrupt_at) {
    std::uint8_t message[wire::kHeaderBytes + 3] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 2, 3};
    wire::encode_header(message, wire::MessageType::FrameReply, 3);
    (void)write_all(message, sizeof(message));
    return true;
  }
  if (count == f.oversize_at) {
    std::uint8_t header[wire::kHeaderBytes];
    wire::encode_header(header, wire::MessageType::FrameReply, 0x7fffffffu);
    (void)write_all(header, sizeof(header));
    return true;
  }
  return false;
}

int run_frames(app::VehicleApp& app, const FaultFlags& flags) {
  std::uint32_t last_episode = 0;
  for (long count = 0;; ++count) {
    wire::Header h;
    if (!read_message(h)) return 1;
    if (h.type == wire::MessageType::Finish) break;
    if (h.type != wire::MessageType::Frame) return refuse("expected a frame or finish message");
    if (wire::decode_frame(g_rx + wire::kHeaderBytes, h.length, g_in) != Status::Ok)
      return refuse("malformed frame message");
    if (inject(flags, count)) return 3;
    g_out.time_us = g_in.time_us;
    g_out.commands = 0;
    g_out.tx = 0;
    g_out.logs = 0;
    g_out.logs_dropped = 0;
    g_hal.begin_frame(g_in, g_out);
    app.run_frame();
    wire::fill_telemetry(app, g_out.telemetry);
    g_out.have_tracks = g_in.want_tracks;
    g_out.tracks = g_in.want_tracks ? wire::fill_forecasts(app, g_out.track) : 0;
    const plan::Plan& cur = app.planner().current();
    g_out.have_plan = cur.valid && cur.episode != last_episode;
    if (g_out.have_plan) {
      last_episode = cur.episode;
      wire::fill_plan_report(app, g_out.plan);
    }
    const std::size_t n = wire::encode_frame_reply(g_out, g_tx, sizeof(g_tx));
    if (n == 0) return refuse("a frame reply did not fit its message");
    if (!write_all(g_tx, n)) return 1;
  }
  g_final.link = app.link().counters();
  g_final.tasks = static_cast<std::uint8_t>(app::VehicleApp::task_count());
  for (std::size_t i = 0; i < app::VehicleApp::task_count(); ++i) g_final.task[i] = app.task_stats(i);
  const std::size_t n = wire::encode_final(g_final, g_tx, sizeof(g_tx));
  return n > 0 && write_all(g_tx, n) ? 0 : 1;
}

app::VehicleApp g_app(app::VehicleHal{g_hal.clock, g_hal.navigation, g_hal.sonar, g_hal.hadcp, g_hal.modem,
                                      g_hal.autopilot, g_hal.log, g_hal.data});

}  // namespace

int main(int argc, char** argv) {
  const FaultFlags flags = parse_flags(argc, argv);
  if (flags.key_file != nullptr && !read_key_file(flags.key_file)) return 2;
  if (flags.insecure_no_key && flags.key_file == nullptr)
    std::fprintf(stderr,
                 "rdv-vehicle: INSECURE: --insecure-no-key: without a key in the mission start the modem link runs "
                 "UNAUTHENTICATED and accepts forged and replayed frames; development only\n");
  if (const int rc = handshake(flags); rc != 0) return rc;
  if (const int rc = start_mission(g_app, flags); rc != 0) return rc;
  return run_frames(g_app, flags);
}
