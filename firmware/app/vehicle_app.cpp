#include "firmware/app/vehicle_app.hpp"

#include <cmath>

#include "firmware/core/text.hpp"

namespace rdv::app {
namespace {

RDV_CHECK_TASK_TABLE(VehicleApp::kTaskTable, VehicleApp::kLoopHz, cap::kMaxTasks);

float seconds(hal::TimeUs t) { return static_cast<float>(static_cast<double>(t) * 1e-6); }

}  // namespace

VehicleApp::VehicleApp(const VehicleHal& hal)
    : hal_(hal),
      mission_(planner_, guidance_, coast_, current_, tracker_),
      link_(hal.modem),
      scheduler_(kTaskTable, kLoopHz, hal.clock, hal.log, *this) {}

const sched::TaskStats& VehicleApp::task_stats(std::size_t i) const { return scheduler_.stats(i); }

Status VehicleApp::init(const AppConfig& config) {
  config_ = config;
  ready_ = false;
  LineBuilder<hal::kLogLineBytes> line;
  Status s = coast_.init(hal_.data.map());
  if (s != Status::Ok) {
    line.put("map init failed: ").put(to_string(s));
    log(hal::LogLevel::Error, "app", line.c_str());
    return s;
  }
  s = current_.init(hal_.data.current_forecast());
  if (s != Status::Ok) {
    line.put("current forecast init failed: ").put(to_string(s));
    log(hal::LogLevel::Error, "app", line.c_str());
    return s;
  }
  current_.set_significance_mps(config.current_significance_mps);
  world::OperatingVolume volume;
  volume.north_min_m = config.mission.volume_min_m.x();
  volume.north_max_m = config.mission.volume_max_m.x();
  volume.east_min_m = config.mission.volume_min_m.y();
  volume.east_max_m = config.mission.volume_max_m.y();
  volume.depth_min_m = config.mission.volume_min_m.z();
  volume.depth_max_m = config.mission.volume_max_m.z();
  s = tracker_.init(config.tracker, volume);
  if (s != Status::Ok) {
    line.put("obstacle tracker init failed: ").put(to_string(s));
    log(hal::LogLevel::Error, "app", line.c_str());
    return s;
  }
  s = planner_.configure(config.planner);
  if (s != Status::Ok) {
    line.put("planner configuration refused: ").put(to_string(s));
    log(hal::LogLevel::Error, "app", line.c_str());
    return s;
  }
  guidance_.configure(config.guidance);
  s = mission_.configure(config.mission);
  if (s != Status::Ok) {
    line.put("mission configuration refused: ").put(to_string(s));
    log(hal::LogLevel::Error, "app", line.c_str());
    return s;
  }
  // The link keeps its own non-volatile record (docs/security.md): a counter reservation stored
  // before any frame carries a counter (never reused across restarts) and the peers' replay
  // windows (a frame accepted before a restart is not accepted again after it).
  comms::LinkConfig link_config = config.link;
  link_config.store = &hal_.data;
  link_config.record_key = kRecordLinkCounter;
  s = link_.configure(link_config);
  if (s != Status::Ok) {
    line.put("modem link configuration refused: ").put(to_string(s));
    log(hal::LogLevel::Error, "app", line.c_str());
    return s;
  }
  ready_ = true;
  log(hal::LogLevel::Info, "app", "init complete");
  return Status::Ok;
}

void VehicleApp::run_frame() {
  if (ready_) scheduler_.run_frame();
}

void VehicleApp::task_navigation(VehicleApp& a) {
  hal::NavEstimate n;
  if (a.hal_.navigation.latest(n)) {
    const bool finite =
        std::isfinite(n.north_m) && std::isfinite(n.east_m) && std::isfinite(n.depth_m) && std::isfinite(n.heading_rad);
    if (finite) {
      a.nav_ = n;
    } else {
      ++a.sensor_rejections_;  // a NaN pose is never stored; the last good one stays
    }
  }
}

void VehicleApp::task_sonar(VehicleApp& a) {
  hal::SonarScan scan;
  while (a.hal_.sonar.poll(scan)) {
    if (a.nav_.valid) (void)a.tracker_.update(scan, a.nav_);  // bad contacts are counted inside
  }
  if (a.tracker_.ready()) (void)a.tracker_.advance_to(a.hal_.clock.now_us());
}

void VehicleApp::task_hadcp(VehicleApp& a) {
  hal::HadcpProfile p;
  while (a.hal_.hadcp.poll(p)) {
    if (a.nav_.valid) (void)a.current_.assimilate(p, a.nav_);  // bad cells are counted inside
  }
}

void VehicleApp::task_modem(VehicleApp& a) {
  const hal::TimeUs now = a.hal_.clock.now_us();
  a.link_.poll(now);
  comms::ReceivedMessage rx;
  while (a.link_.receive(rx)) {
    if (rx.header.source_id != a.config_.leader_id) continue;
    a.mission_.on_leader_heard(seconds(now));
    if (rx.message.type == comms::MessageType::RendezvousRequest)
      a.mission_.on_request(rx.message.request, seconds(now));
  }
  comms::Message out;
  while (a.mission_.pop_outgoing(out)) {
    const Result<std::uint32_t> sent = a.link_.send(out, a.config_.leader_id, now);
    LineBuilder<hal::kLogLineBytes> line;
    line.put("type=")
        .put(sent.ok() ? "message_queued" : "message_refused")
        .put(" message=")
        .put(comms::to_string(out.type));
    if (!sent.ok())
      line.put(" reason=").put(to_string(sent.status()));
    else
      line.put(" counter=").put_u64(sent.value());
    a.log(sent.ok() ? hal::LogLevel::Info : hal::LogLevel::Warn, "event", line.c_str());
  }
  comms::SendOutcome o;
  while (a.link_.pop_outcome(o)) {
    LineBuilder<hal::kLogLineBytes> line;
    line.put("type=")
        .put(o.delivered ? "message_acked" : "message_given_up")
        .put(" message=")
        .put(comms::to_string(o.type));
    line.put(" counter=").put_u64(o.counter).put(" transmissions=").put_u64(o.transmissions);
    a.log(o.delivered ? hal::LogLevel::Info : hal::LogLevel::Warn, "event", line.c_str());
  }
  // The counter reservation and the replay windows are stored by the link itself (in poll and
  // before a frame would carry an unreserved counter): nothing to persist here.
}

void VehicleApp::task_mission(VehicleApp& a) {
  a.mission_.tick(a.nav_, a.now_s());
  mission::MissionEvent e;
  while (a.mission_.pop_event(e)) a.log_event(e);
}

void VehicleApp::task_planner(VehicleApp& a) { (void)a.planner_.slice(); }

void VehicleApp::task_guidance(VehicleApp& a) {
  if (!a.nav_.valid) return;  // no estimate yet: the autopilot keeps its last setpoint
  a.setpoint_ = a.guidance_.update(a.nav_, a.current_.ready() ? &a.current_ : nullptr);
  a.hal_.autopilot.command(a.setpoint_);
}

void VehicleApp::task_telemetry(VehicleApp& a) {
  LineBuilder<hal::kLogLineBytes> line;
  line.put("state=").put(mission::to_string(a.mission_.state()));
  line.put(" guidance=").put(mission::to_string(a.guidance_.mode()));
  line.put(" n=").put_fixed(a.nav_.north_m, 1).put(" e=").put_fixed(a.nav_.east_m, 1);
  line.put(" d=").put_fixed(a.nav_.depth_m, 1).put(" xtrack=").put_fixed(a.guidance_.cross_track_m(), 1);
  line.put(" tracks=").put_u64(a.tracker_.confirmed_count()).put(" current_v=").put_u64(a.current_.version());
  line.put(" replans=").put_u64(a.mission_.replans());
  a.log(hal::LogLevel::Info, "telemetry", line.c_str());
}

void VehicleApp::log_event(const mission::MissionEvent& e) {
  LineBuilder<hal::kLogLineBytes> line;
  line.put("type=").put(mission::to_string(e.type)).put(" t=").put_fixed(e.time_s, 3);
  line.put(" request=").put_u64(e.request_id);
  switch (e.type) {
    case mission::MissionEventType::PlanAccepted:
    case mission::MissionEventType::ReplanAccepted:
    case mission::MissionEventType::AvoidanceAccepted:
      line.put(" tf=").put_fixed(e.value_a, 1).put(" cost=").put_fixed(e.value_b, 6);
      line.put(" first_feasible_eval=").put_u64(e.evaluations);
      if (e.type != mission::MissionEventType::PlanAccepted)
        line.put(" reason=").put(plan::to_string(static_cast<plan::ReplanReason>(e.code)));
      break;
    case mission::MissionEventType::PlanFailed:
    case mission::MissionEventType::ReplanRejected:
      line.put(" best_tf=").put_fixed(e.value_a, 1).put(" best_cost=").put_fixed(e.value_b, 6);
      break;
    case mission::MissionEventType::ReplanStarted:
      line.put(" reason=").put(plan::to_string(static_cast<plan::ReplanReason>(e.code)));
      line.put(" path_collision=").put_fixed(e.value_a, 4).put(" path_obstacle_clearance_m=").put_fixed(e.value_b, 1);
      break;
    case mission::MissionEventType::CancelSent:
    case mission::MissionEventType::RequestRejected:
      line.put(" reason=").put(comms::to_string(static_cast<comms::CancelReason>(e.code)));
      break;
    case mission::MissionEventType::ProceedSent: line.put(" eta=").put_fixed(e.value_a, 1); break;
    case mission::MissionEventType::RequestReceived: line.put(" tr=").put_fixed(e.value_a, 1); break;
    case mission::MissionEventType::Arrived:
    case mission::MissionEventType::Met:
    case mission::MissionEventType::Failsafe: line.put(" t_minus_tr=").put_fixed(e.value_a, 1); break;
    case mission::MissionEventType::ModemSilence: line.put(" silent_s=").put_fixed(e.value_a, 1); break;
    case mission::MissionEventType::LoiterMoved:
    case mission::MissionEventType::LoiterHold:
    case mission::MissionEventType::EvadeHold:
    case mission::MissionEventType::EvadeEnd:
      line.put(" north=").put_fixed(e.value_a, 1).put(" east=").put_fixed(e.value_b, 1);
      break;
  }
  hal_.log.write(hal::LogLevel::Info, "event", line.c_str());
}

}  // namespace rdv::app
