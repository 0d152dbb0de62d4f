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
  tracker_.set_chart(&coast_);      // coast echoes are rejected by the chart
  tracker_.set_current(&current_);  // drifting obstacles are forecast with the current belief (Eq. 18)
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
  // Fail closed (docs/security.md): a link with no key talks only under the development flag.
  if (link_.refuses_all()) {
    log(hal::LogLevel::Error, "app", "modem link: no key: every frame is refused");
  } else if (link_config.authenticator == nullptr) {
    log(hal::LogLevel::Warn, "app",
        "INSECURE: modem link without a key: frames are not authenticated (development only)");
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

Vec3f VehicleApp::current_at_nav() const {
  if (!nav_.valid || !current_.ready()) return Vec3f::Zero();
  return current_.sample(static_cast<float>(nav_.north_m), static_cast<float>(nav_.east_m),
                         static_cast<float>(nav_.depth_m));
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

namespace {

// One mission event as a log line: the common fields, then the payload's, each under the key and
// with the decimals mission/event_names.hpp declares (the SIL reads them back by the same keys).
using EventLine = LineBuilder<hal::kLogLineBytes>;

EventLine& key(EventLine& line, const mission::LogKey& k) { return line.put(' ').put(k.name).put('='); }
EventLine& number(EventLine& line, const mission::LogKey& k, float v) { return key(line, k).put_fixed(v, k.decimals); }

void put_payload(EventLine& line, mission::MissionEventType type, const mission::AcceptedPath& p) {
  using K = mission::AcceptedPath::Keys;
  number(line, K::kTf, p.tf_s);
  number(line, K::kCost, p.cost);
  key(line, K::kFirstFeasibleEval).put_u64(p.first_feasible_eval);
  if (type != mission::MissionEventType::PlanAccepted) key(line, K::kReason).put(plan::to_string(p.reason));
}
void put_payload(EventLine& line, mission::MissionEventType, const mission::RefusedCandidate& p) {
  number(line, mission::RefusedCandidate::Keys::kBestTf, p.best_tf_s);
  number(line, mission::RefusedCandidate::Keys::kBestCost, p.best_cost);
}
void put_payload(EventLine& line, mission::MissionEventType, const mission::ReplanTrigger& p) {
  using K = mission::ReplanTrigger::Keys;
  key(line, K::kReason).put(plan::to_string(p.reason));
  number(line, K::kPathCollision, p.path_collision);
  number(line, K::kPathObstacleClearance, p.path_obstacle_clearance_m);
  // Only for the trigger they describe, so the other re-plans' lines keep their keys.
  if (p.reason != plan::ReplanReason::BoundViolation) return;
  key(line, K::kBound).put(plan::to_string(p.bound));
  if (p.bound == plan::PathBound::Late) number(line, K::kPredictedArrival, p.predicted_arrival_s);
}
void put_payload(EventLine& line, mission::MissionEventType, const mission::CancelCause& p) {
  key(line, mission::CancelCause::Keys::kReason).put(comms::to_string(p.reason));
}
void put_payload(EventLine& line, mission::MissionEventType, const mission::ProceedEta& p) {
  number(line, mission::ProceedEta::Keys::kEta, p.eta_s);
}
void put_payload(EventLine& line, mission::MissionEventType, const mission::RequestTime& p) {
  number(line, mission::RequestTime::Keys::kTr, p.tr_s);
}
void put_payload(EventLine& line, mission::MissionEventType, const mission::WindowTime& p) {
  number(line, mission::WindowTime::Keys::kTMinusTr, p.t_minus_tr_s);
}
void put_payload(EventLine& line, mission::MissionEventType, const mission::SilenceLength& p) {
  number(line, mission::SilenceLength::Keys::kSilent, p.silent_s);
}
void put_payload(EventLine& line, mission::MissionEventType, const mission::HoldPlace& p) {
  number(line, mission::HoldPlace::Keys::kNorth, p.north_m);
  number(line, mission::HoldPlace::Keys::kEast, p.east_m);
}

}  // namespace

void VehicleApp::log_event(const mission::MissionEvent& e) {
  namespace key_of = mission::event_key;
  EventLine line;
  line.put(key_of::kType.name).put('=').put(mission::to_string(e.type()));
  number(line, key_of::kTime, e.time_s());
  key(line, key_of::kRequest).put_u64(e.request_id());
  mission::visit_payload(e, [&](const auto& payload) { put_payload(line, e.type(), payload); });
  hal_.log.write(hal::LogLevel::Info, "event", line.c_str());
}

}  // namespace rdv::app
