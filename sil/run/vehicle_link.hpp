// sil/run/vehicle_link.hpp — the firmware under test, as the SIL reads it: in this process (the
// app itself) or in a vehicle program at the far end of the vehicle protocol (docs/vehicle.md,
// `rdv-sim run --vehicle "<command>"`). The recorder, the report logs, the truth monitor and the
// summary read only a VehicleView, so both give the same files byte for byte.
// Owns: the view of the firmware's state; for a vehicle program, the child process, its pipes,
// the per-frame timeout, and the state its replies carried. Never: changes the firmware's inputs
// beyond what the in-process HAL would hand it, or waits on the child without a deadline.
#pragma once
#include <sys/types.h>

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "firmware/app/vehicle_app.hpp"
#include "firmware/plan/bspline.hpp"
#include "firmware/wire/wire.hpp"
#include "firmware/world/current_field.hpp"
#include "sil/report/run_logs.hpp"

namespace rdv::sil::run {

struct World;

using report::PlanDetails;

class VehicleView {
 public:
  virtual ~VehicleView() = default;
  virtual mission::MissionState state() const = 0;
  virtual bool has_request() const = 0;
  virtual std::size_t frames_pending() const = 0;
  virtual std::uint32_t replans() const = 0;
  virtual const hal::NavEstimate& nav() const = 0;
  virtual const hal::AutopilotSetpoint& setpoint() const = 0;
  virtual float cross_track_m() const = 0;
  // The tracker's forecasts (a vehicle program sends them on the frames the runner asks for).
  virtual std::size_t forecasts(world::ObstacleForecast* out, std::size_t capacity) const = 0;
  virtual const plan::Plan& current_plan() const = 0;
  virtual PlanDetails plan_details() const = 0;
  virtual const comms::LinkCounters& link_counters() const = 0;
  virtual const sched::TaskStats& task_stats(std::size_t i) const = 0;
  virtual std::uint32_t frame_overruns() const = 0;
  virtual std::uint32_t sensor_rejections() const = 0;
  // VehicleApp::current_at_nav(): the firmware's current estimate (north, east) at its nav.
  virtual std::array<float, 2> current_estimate() const = 0;
};

// The app in this process.
class AppView final : public VehicleView {
 public:
  explicit AppView(const app::VehicleApp& app);
  mission::MissionState state() const override { return app_.mission().state(); }
  bool has_request() const override { return app_.mission().has_request(); }
  std::size_t frames_pending() const override { return app_.link().frames_pending(); }
  std::uint32_t replans() const override { return app_.mission().replans(); }
  const hal::NavEstimate& nav() const override { return app_.nav(); }
  const hal::AutopilotSetpoint& setpoint() const override { return app_.setpoint(); }
  float cross_track_m() const override { return app_.guidance().cross_track_m(); }
  std::size_t forecasts(world::ObstacleForecast* out, std::size_t capacity) const override {
    return app_.tracker().forecasts(out, capacity);
  }
  const plan::Plan& current_plan() const override { return app_.planner().current(); }
  PlanDetails plan_details() const override;
  const comms::LinkCounters& link_counters() const override { return app_.link().counters(); }
  const sched::TaskStats& task_stats(std::size_t i) const override { return app_.task_stats(i); }
  std::uint32_t frame_overruns() const override { return app_.frame_overruns(); }
  std::uint32_t sensor_rejections() const override { return app_.sensor_rejections(); }
  std::array<float, 2> current_estimate() const override {
    const Vec3f c = app_.current_at_nav();
    return {c.x(), c.y()};
  }

 private:
  const app::VehicleApp& app_;
  std::unique_ptr<world::ObstacleForecast[]> forecasts_;
};

struct VehicleOptions {
  std::string command;             // run with /bin/sh -c; empty: the firmware runs in this process
  double frame_timeout_s = 10.0;   // per frame (and per end exchange)
  double start_timeout_s = 120.0;  // the handshake and the firmware's init (the map's field)
};

// A vehicle program over pipes. Every failure returns false with error() set; the caller ends
// the run with outcome "vehicle_fault".
class RemoteVehicle final : public VehicleView {
 public:
  RemoteVehicle(const VehicleOptions& options, const world::CoastMap& coast, const app::AppConfig& config);
  ~RemoteVehicle() override;
  RemoteVehicle(const RemoteVehicle&) = delete;
  RemoteVehicle& operator=(const RemoteVehicle&) = delete;

  // Starts the command, shakes hands, sends the mission start and writes the init's log lines
  // to w.log. init_status: the firmware's init verdict (Ok, or why it refused).
  bool start(World& w, const std::string& key_hex, Status& init_status);
  // One lockstep frame at t_us: the drivers' deliveries out, the firmware's outputs into the world.
  bool frame(World& w, hal::TimeUs t_us, bool want_tracks, std::uint64_t frame_index);
  // Finish and Final (the end counters), then the child's exit.
  bool finish();
  // Kills the child (after a fault) and reaps it.
  void stop();
  const std::string& error() const { return error_; }

  mission::MissionState state() const override;
  bool has_request() const override { return reply_->telemetry.has_request; }
  std::size_t frames_pending() const override { return reply_->telemetry.frames_pending; }
  std::uint32_t replans() const override { return reply_->telemetry.replans; }
  const hal::NavEstimate& nav() const override { return reply_->telemetry.nav; }
  const hal::AutopilotSetpoint& setpoint() const override { return reply_->telemetry.setpoint; }
  float cross_track_m() const override { return reply_->telemetry.cross_track_m; }
  std::size_t forecasts(world::ObstacleForecast* out, std::size_t capacity) const override;
  const plan::Plan& current_plan() const override { return plan_->plan; }
  PlanDetails plan_details() const override;
  const comms::LinkCounters& link_counters() const override { return final_.link; }
  const sched::TaskStats& task_stats(std::size_t i) const override { return final_.task[i]; }
  std::uint32_t frame_overruns() const override { return reply_->telemetry.frame_overruns; }
  std::uint32_t sensor_rejections() const override { return reply_->telemetry.sensor_rejections; }
  std::array<float, 2> current_estimate() const override {
    return {reply_->telemetry.current_north_mps, reply_->telemetry.current_east_mps};
  }

 private:
  bool fail(const std::string& what);
  bool send(std::size_t bytes, double timeout_s);
  // Reads one message into rx_; `expect` is the type wanted (an Error message is reported).
  bool receive(wire::MessageType expect, double timeout_s, std::uint32_t& length);
  bool read_exact(std::uint8_t* p, std::size_t n, double deadline_s);
  std::string exit_status();
  bool handshake();
  void apply_plan_report();

  VehicleOptions options_;
  const world::CoastMap& coast_;
  app::AppConfig config_;
  pid_t pid_ = -1;
  int to_child_ = -1, from_child_ = -1;
  std::string error_;
  std::string context_ = "the handshake";
  std::unique_ptr<std::uint8_t[]> tx_, rx_;
  std::unique_ptr<wire::FrameIn> in_;
  std::unique_ptr<wire::FrameOut> reply_;
  std::unique_ptr<wire::PlanReport> plan_;  // the last plan report
  std::unique_ptr<wire::StartAck> start_ack_;
  std::unique_ptr<world::CurrentField> current_;  // the vehicle's current field at the last plan
  plan::BSplineBasis basis_;
  wire::Final final_{};
};

}  // namespace rdv::sil::run
