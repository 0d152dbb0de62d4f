// sil/run/vehicle_link.cpp — the firmware under test in this process or in a vehicle program
// (vehicle_link.hpp; the protocol: docs/vehicle.md).
#include "sil/run/vehicle_link.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <thread>

#include "sil/common/format.hpp"
#include "sil/run/world.hpp"

namespace rdv::sil::run {
namespace {

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

constexpr std::size_t kBufferBytes = wire::kHeaderBytes + wire::kMaxPayloadBytes;

}  // namespace

// ---- in process -------------------------------------------------------------------------------

AppView::AppView(const app::VehicleApp& app)
    : app_(app), forecasts_(std::make_unique<world::ObstacleForecast[]>(cap::kMaxTracks)) {}

PlanDetails AppView::plan_details() const {
  const plan::Planner& planner = app_.planner();
  const plan::Optimizer& opt = planner.optimizer();
  PlanDetails d;
  d.episodes = planner.episodes();
  d.record_count = opt.records();
  d.records = d.record_count > 0 ? &opt.record(0) : nullptr;
  d.record_stride = opt.record_stride();
  d.basis = &planner.basis();
  d.coast = app_.coast().ready() ? &app_.coast() : nullptr;
  d.current = app_.current().ready() ? &app_.current() : nullptr;
  d.forecast_count = app_.tracker().ready() ? app_.tracker().forecasts(forecasts_.get(), cap::kMaxTracks) : 0;
  d.forecasts = forecasts_.get();
  return d;
}

// ---- a vehicle program ------------------------------------------------------------------------

RemoteVehicle::RemoteVehicle(const VehicleOptions& options, const world::CoastMap& coast, const app::AppConfig& config)
    : options_(options),
      coast_(coast),
      config_(config),
      tx_(std::make_unique<std::uint8_t[]>(kBufferBytes)),
      rx_(std::make_unique<std::uint8_t[]>(kBufferBytes)),
      in_(std::make_unique<wire::FrameIn>()),
      reply_(std::make_unique<wire::FrameOut>()),
      plan_(std::make_unique<wire::PlanReport>()),
      start_ack_(std::make_unique<wire::StartAck>()),
      current_(std::make_unique<world::CurrentField>()) {}

RemoteVehicle::~RemoteVehicle() { stop(); }

bool RemoteVehicle::fail(const std::string& what) {
  if (error_.empty()) error_ = "vehicle fault during " + context_ + ": " + what;
  stop();
  return false;
}

void RemoteVehicle::stop() {
  if (to_child_ >= 0) ::close(to_child_);
  if (from_child_ >= 0) ::close(from_child_);
  to_child_ = from_child_ = -1;
  if (pid_ > 0) {
    ::kill(-pid_, SIGKILL);  // the command's whole process group (sh, qemu, the program)
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
  }
}

std::string RemoteVehicle::exit_status() {
  if (pid_ <= 0) return "it is gone";
  int status = 0;
  // It closed its output: give it a moment to be reaped, then say how it ended.
  for (int i = 0; i < 50; ++i) {
    const pid_t r = ::waitpid(pid_, &status, WNOHANG);
    if (r == pid_) {
      pid_ = -1;
      if (WIFEXITED(status)) return "the vehicle process exited with status " + std::to_string(WEXITSTATUS(status));
      if (WIFSIGNALED(status)) return "the vehicle process was killed by signal " + std::to_string(WTERMSIG(status));
      return "the vehicle process ended";
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return "the vehicle process closed its output";
}

bool RemoteVehicle::send(std::size_t bytes, double timeout_s) {
  if (bytes == 0) return fail("a message did not fit the protocol's limits (simulator side)");
  const double deadline = now_s() + timeout_s;
  std::size_t at = 0;
  while (at < bytes) {
    pollfd p{to_child_, POLLOUT, 0};
    const int left_ms = static_cast<int>((deadline - now_s()) * 1e3);
    if (left_ms <= 0) return fail("the vehicle did not read its input within " + general(timeout_s, 6) + " s");
    const int r = ::poll(&p, 1, left_ms);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) continue;
    const ssize_t n = ::write(to_child_, tx_.get() + at, bytes - at);
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) continue;
    if (n <= 0) return fail(exit_status() + " (its input is closed)");
    at += static_cast<std::size_t>(n);
  }
  return true;
}

bool RemoteVehicle::read_exact(std::uint8_t* out, std::size_t n, double deadline) {
  std::size_t at = 0;
  while (at < n) {
    pollfd p{from_child_, POLLIN, 0};
    const int left_ms = static_cast<int>((deadline - now_s()) * 1e3);
    if (left_ms <= 0) return false;
    const int r = ::poll(&p, 1, left_ms);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) continue;
    const ssize_t got = ::read(from_child_, out + at, n - at);
    if (got < 0 && (errno == EAGAIN || errno == EINTR)) continue;
    if (got <= 0) {
      error_ = "vehicle fault during " + context_ + ": " + exit_status();
      return false;
    }
    at += static_cast<std::size_t>(got);
  }
  return true;
}

bool RemoteVehicle::receive(wire::MessageType expect, double timeout_s, std::uint32_t& length) {
  const double deadline = now_s() + timeout_s;
  const auto timed_out = [&] {
    return error_.empty() ? fail("no answer within " + general(timeout_s, 6) + " s (the vehicle hangs)") : fail("");
  };
  if (!read_exact(rx_.get(), wire::kHeaderBytes, deadline)) return timed_out();
  wire::Header h;
  const Status s = wire::decode_header(rx_.get(), h);
  if (s == Status::OutOfRange) {
    std::uint32_t announced = 0;
    for (int i = 0; i < 4; ++i) announced |= static_cast<std::uint32_t>(rx_[4 + i]) << (8 * i);
    return fail("oversized message: a " + std::string(wire::to_string(h.type)) + " of " + std::to_string(announced) +
                " bytes announced, the limit is " + std::to_string(wire::kMaxPayloadBytes));
  }
  if (s != Status::Ok)
    return fail(std::string("malformed message: ") +
                (s == Status::Unsupported ? "unknown message type " + std::to_string(rx_[2]) : "bad header magic"));
  if (!read_exact(rx_.get() + wire::kHeaderBytes, h.length, deadline)) return timed_out();
  length = h.length;
  if (h.type == wire::MessageType::Error) {
    char text[256] = {};
    if (wire::decode_error(rx_.get() + wire::kHeaderBytes, length, text, sizeof(text)) != Status::Ok)
      return fail("malformed error message");
    return fail(std::string("the vehicle refused: ") + text);
  }
  if (h.type != expect)
    return fail(std::string("malformed exchange: expected ") + wire::to_string(expect) + ", got " +
                wire::to_string(h.type));
  return true;
}

bool RemoteVehicle::handshake() {
  wire::Hello hello;
  hello.fingerprint = wire::layout_fingerprint();
  if (!send(wire::encode_hello(wire::MessageType::Hello, hello, tx_.get(), kBufferBytes), options_.start_timeout_s))
    return false;
  std::uint32_t n = 0;
  if (!receive(wire::MessageType::HelloAck, options_.start_timeout_s, n)) return false;
  wire::Hello ack;
  if (wire::decode_hello(rx_.get() + wire::kHeaderBytes, n, ack) != Status::Ok) return fail("malformed hello_ack");
  if (ack.version != wire::kProtocolVersion)
    return fail("protocol version mismatch: the simulator speaks version " + std::to_string(wire::kProtocolVersion) +
                ", the vehicle version " + std::to_string(ack.version));
  if (!ack.accepted) return fail(std::string("the vehicle refused the handshake: ") + ack.reason);
  if (ack.fingerprint != hello.fingerprint)
    return fail("layout fingerprint mismatch: build the simulator and the vehicle from the same source");
  return true;
}

bool RemoteVehicle::start(World& w, const std::string& key_hex, Status& init_status) {
  int in_pipe[2], out_pipe[2];
  if (::pipe(in_pipe) != 0) return fail(std::string("pipe: ") + std::strerror(errno));
  if (::pipe(out_pipe) != 0) {
    ::close(in_pipe[0]);
    ::close(in_pipe[1]);
    return fail(std::string("pipe: ") + std::strerror(errno));
  }
  ::signal(SIGPIPE, SIG_IGN);  // a dead vehicle is an EPIPE to report, not a signal
  pid_ = ::fork();
  if (pid_ < 0) return fail(std::string("fork: ") + std::strerror(errno));
  if (pid_ == 0) {
    ::setpgid(0, 0);
    ::dup2(in_pipe[0], 0);
    ::dup2(out_pipe[1], 1);
    for (int fd : {in_pipe[0], in_pipe[1], out_pipe[0], out_pipe[1]}) ::close(fd);
    ::execl("/bin/sh", "sh", "-c", options_.command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::setpgid(pid_, pid_);
  ::close(in_pipe[0]);
  ::close(out_pipe[1]);
  to_child_ = in_pipe[1];
  from_child_ = out_pipe[0];
  for (int fd : {to_child_, from_child_}) {
    ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);
    ::fcntl(fd, F_SETFD, FD_CLOEXEC);
  }
  if (!handshake()) return false;
  context_ = "the mission start";
  const std::size_t n = wire::encode_mission_start(w.data.map(), w.data.current_forecast(), config_, key_hex.c_str(),
                                                   key_hex.size(), tx_.get(), kBufferBytes);
  if (!send(n, options_.start_timeout_s)) return false;
  std::uint32_t len = 0;
  if (!receive(wire::MessageType::StartAck, options_.start_timeout_s, len)) return false;
  if (wire::decode_start_ack(rx_.get() + wire::kHeaderBytes, len, *start_ack_) != Status::Ok)
    return fail("malformed start_ack");
  for (std::size_t i = 0; i < start_ack_->logs; ++i)
    w.log->write(start_ack_->log[i].level, start_ack_->log[i].component, start_ack_->log[i].text);
  init_status = static_cast<Status>(start_ack_->status);
  return true;
}

bool RemoteVehicle::frame(World& w, hal::TimeUs t_us, bool want_tracks, std::uint64_t frame_index) {
  context_ = "frame " + std::to_string(frame_index) + " (t = " + fixed(static_cast<double>(t_us) * 1e-6, 2) + " s)";
  wire::FrameIn& in = *in_;
  w.faults->set_time(t_us);
  // What the in-process firmware would read from its drivers this frame (sil_hal.hpp): the
  // latest navigation estimate, every queued scan, profile and received modem frame.
  in.time_us = t_us;
  in.want_tracks = want_tracks;
  in.have_nav = w.faulty_nav->latest(in.nav);
  in.scans = 0;
  while (in.scans < wire::kMaxScansPerFrame && w.faulty_sonar->poll(in.scan[in.scans])) ++in.scans;
  in.profiles = 0;
  while (in.profiles < wire::kMaxProfilesPerFrame && w.faulty_hadcp->poll(in.profile[in.profiles])) ++in.profiles;
  in.rx = 0;
  while (in.rx < wire::kMaxRxPerFrame && w.faulty_modem->receive(in.rx_frame[in.rx])) ++in.rx;
  in.modem_busy = w.channel->busy(sim::Endpoint::Follower, t_us);
  if (!send(wire::encode_frame(in, tx_.get(), kBufferBytes), options_.frame_timeout_s)) return false;
  std::uint32_t n = 0;
  if (!receive(wire::MessageType::FrameReply, options_.frame_timeout_s, n)) return false;
  wire::FrameOut& out = *reply_;
  const Status s = wire::decode_frame_reply(rx_.get() + wire::kHeaderBytes, n, out);
  if (s != Status::Ok) return fail(std::string("malformed frame_reply: ") + to_string(s));
  if (out.time_us != t_us) return fail("the reply is for another frame (t = " + std::to_string(out.time_us) + " us)");
  for (std::size_t i = 0; i < out.logs; ++i) w.log->write(out.log[i].level, out.log[i].component, out.log[i].text);
  if (out.logs_dropped > 0) return fail(std::to_string(out.logs_dropped) + " log lines did not fit the reply");
  for (std::size_t i = 0; i < out.tx; ++i) {
    if (!w.faulty_modem->transmit(out.tx_frame[i]))
      return fail("the modem refused a frame the vehicle's driver had accepted (the busy rule differs)");
  }
  // Only the last setpoint moves the follower (SilAutopilot keeps the latest); the count is the
  // vehicle's to report, never a loop bound here.
  if (out.commands > 0) w.autopilot.command(out.command);
  if (out.have_plan) apply_plan_report();
  w.faulty_modem->end_of_frame();
  return true;
}

void RemoteVehicle::apply_plan_report() {
  *plan_ = reply_->plan;
  const plan::PlannerConfig& pc = config_.planner;
  (void)basis_.init(plan_->plan.control_count, pc.degree, pc.samples);
  // The vehicle's current field, rebuilt from its nodes: init copies them bit for bit.
  if (!plan_->current_ready || current_->init(plan_->grid) != Status::Ok) *current_ = world::CurrentField{};
}

bool RemoteVehicle::finish() {
  context_ = "the end of the run";
  if (!send(wire::encode_empty(wire::MessageType::Finish, tx_.get(), kBufferBytes), options_.frame_timeout_s))
    return false;
  std::uint32_t n = 0;
  if (!receive(wire::MessageType::Final, options_.frame_timeout_s, n)) return false;
  if (wire::decode_final(rx_.get() + wire::kHeaderBytes, n, final_) != Status::Ok) return fail("malformed final");
  if (final_.tasks != app::VehicleApp::task_count())
    return fail("the vehicle's task table differs from the simulator's");
  const double deadline = now_s() + options_.frame_timeout_s;
  while (pid_ > 0 && now_s() < deadline) {
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return fail("the vehicle process did not exit cleanly");
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
  stop();
  return true;
}

mission::MissionState RemoteVehicle::state() const {
  return static_cast<mission::MissionState>(reply_->telemetry.mission_state);
}

std::size_t RemoteVehicle::forecasts(world::ObstacleForecast* out, std::size_t capacity) const {
  const std::size_t n = reply_->tracks < capacity ? reply_->tracks : capacity;
  for (std::size_t i = 0; i < n; ++i) out[i] = reply_->track[i];
  return n;
}

PlanDetails RemoteVehicle::plan_details() const {
  PlanDetails d;
  d.episodes = plan_->episodes;
  d.record_count = plan_->records;
  d.records = plan_->record;
  d.record_stride = plan_->record_stride;
  d.basis = &basis_;
  d.coast = coast_.ready() ? &coast_ : nullptr;
  d.current = current_->ready() ? current_.get() : nullptr;
  d.forecast_count = plan_->tracker_ready ? plan_->forecasts : 0;
  d.forecasts = plan_->forecast;
  return d;
}

}  // namespace rdv::sil::run
