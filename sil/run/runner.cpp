#include "sil/run/runner.hpp"

#include "sil/run/cpu_model.hpp"

#include <chrono>
#include <filesystem>
#include <memory>
#include <thread>

#include "sil/run/cpu_model.hpp"
#include "sil/run/current_grader.hpp"
#include "sil/run/firmware_scope.hpp"
#include "sil/run/leader_script.hpp"
#include "sil/run/run_recorder.hpp"
#include "sil/run/truth_monitor.hpp"
#include "sil/run/world.hpp"

namespace rdv::sil::run {

FirmwareFrameHooks& firmware_frame_hooks() {
  static FirmwareFrameHooks hooks;
  return hooks;
}
namespace {
bool g_inside_firmware_frame = false;
}
bool inside_firmware_frame() { return g_inside_firmware_frame; }
void set_inside_firmware_frame(bool inside) { g_inside_firmware_frame = inside; }

std::string summary_json(const RunSummary& s) {
  nlohmann::json j;
  j["scenario"] = s.scenario;
  j["algorithm"] = s.algorithm;
  j["seed"] = s.seed;
  j["outcome"] = s.outcome;
  j["success"] = s.success;
  j["tr_abs_s"] = s.tr_abs_s;
  j["eps_s"] = s.eps_s;
  j["met_time_s"] = s.met_time_s;
  j["tf_s"] = s.tf_s;
  j["arrival_error_s"] = s.arrival_error_s;
  nlohmann::json contacts = nlohmann::json::array();
  for (const RunSummary::Contact& c : s.truth.contacts) {
    nlohmann::json cj = {{"t_s", c.t_s}, {"with", c.with}};
    if (c.with == "obstacle") {
      cj["obstacle"] = c.obstacle;
      cj["depth_m"] = c.depth_m;
    }
    contacts.push_back(cj);
  }
  j["truth"] = {{"met", s.success},
                {"met_time_s", s.met_time_s},
                {"arrival_time_s", s.truth.arrival_time_s},
                {"distance_at_tr_m", s.truth.distance_at_tr_m},
                {"final_distance_m", s.truth.final_distance_m},
                {"leader_distance_m", s.truth.leader_distance_m},
                {"min_distance_in_window_m", s.truth.min_distance_in_window_m},
                {"contacts", contacts}};
  j["firmware"] = {{"outcome", s.firmware.outcome},
                   {"met_time_s", s.firmware.met_time_s},
                   {"final_state", s.firmware.final_state},
                   {"request_received_s", s.firmware.request_received_s}};
  j["verdict_disagrees"] = s.verdict_disagrees;
  j["min_coast_clearance_m"] = s.min_coast_clearance_m;
  j["min_obstacle_clearance_m"] = s.min_obstacle_clearance_m;
  j["min_clearance_per_obstacle_m"] = s.min_clearance_per_obstacle_m;
  j["collisions"] = s.collisions;
  j["replans"] = s.replans;
  j["plans_accepted"] = s.plans_accepted;
  j["first_feasible_eval"] = s.first_feasible_eval;
  j["cancel_reason"] = s.cancel_reason;
  j["frames_sent"] = s.frames_sent;
  j["frames_lost"] = s.frames_lost;
  j["retries"] = s.retries;
  j["given_up"] = s.given_up;
  j["sched_overruns"] = s.sched_overruns;
  j["sched_skips"] = s.sched_skips;
  j["frame_overruns"] = s.frame_overruns;
  if (!s.cpu_profile.empty()) {  // the task-time model: absent otherwise (output unchanged)
    j["cpu_model"] = {{"profile", s.cpu_profile},
                      {"scale", s.cpu_scale},
                      {"calibration", s.cpu_calibration},
                      {"firmware_frames_missed", s.firmware_frames_missed},
                      {"first_plan_latency_s", s.first_plan_latency_s}};
  }
  j["sim_time_s"] = s.sim_time_s;
  j["transit_s"] = s.transit_s;
  j["water_distance_m"] = s.water_distance_m;
  j["ground_distance_m"] = s.ground_distance_m;
  j["along_track_current_mps"] = s.along_track_current_mps;
  const RunSummary::CurrentError& ce = s.current_error;
  j["current_error"] = {{"forecast_error_rms_mps", ce.forecast_error_rms_mps},
                        {"volume_rms_mps", ce.volume_rms_mps},
                        {"amplitude", ce.amplitude},
                        {"forecast_track_rms_mps", ce.forecast_track_rms_mps},
                        {"estimate_track_rms_mps", ce.estimate_track_rms_mps},
                        {"samples", ce.samples}};
  j["link"] = {{"bad_crc", s.link_bad_crc}, {"bad_tag", s.link_bad_tag},   {"duplicates", s.link_duplicates},
               {"stale", s.link_stale},     {"rejected", s.link_rejected}, {"sensor_rejections", s.sensor_rejections}};
  if (s.faults_configured) {
    const sim::FaultCounters& f = s.faults;
    j["faults"] = {{"corrupted", f.corrupted},
                   {"forged_injected", f.forged_injected},
                   {"forged_accepted", f.forged_accepted},
                   {"replayed_injected", f.replayed_injected},
                   {"replayed_accepted", f.replayed_accepted},
                   {"nan_values", f.nan_values},
                   {"hadcp_dropped", f.hadcp_dropped},
                   {"sonar_dropped", f.sonar_dropped},
                   {"leader_frames_suppressed", f.leader_frames_suppressed}};
  }
  return j.dump(2);
}

namespace {

// The truth moves one frame (currents, obstacles, the follower under the autopilot's setpoint)
// and the simulated sensors sample it. Returns the follower's pose at t.
sim::VehiclePose advance_truth(World& w, std::uint64_t f, hal::TimeUs t_us, double t, double dt,
                               const sim::CurrentFn& current) {
  if (w.currents) w.currents->advance_to(t);
  w.obstacles->advance(dt, [&w](double n, double e, double d) { return w.current_at(n, e, d); });
  if (f > 0) {
    hal::AutopilotSetpoint sp = w.hold_setpoint;
    sp.time_us = t_us;
    w.follower->step(dt, t - dt, w.autopilot.has_setpoint() ? w.autopilot.setpoint() : sp, current);
  }
  const sim::VehiclePose pose = w.follower->pose();
  std::vector<sim::TruthObstacle> seen;
  for (const TruthObstacle& o : w.obstacles->obstacles()) seen.push_back({o.id, o.position_m, o.nominal_radius_m});
  w.nav->update(t_us, pose);
  if (w.sonar->due(t_us)) w.sonar->update(t_us, pose, seen);
  if (w.hadcp->due(t_us)) w.hadcp->update(t_us, pose, current);
  return pose;
}

// The channel moves with both vehicles and settles the frames due by t_us.
void exchange_frames(World& w, hal::TimeUs t_us, const sim::VehiclePose& pose, const sim::LeaderState& leader,
                     RunRecorder& rec, RunSummary& sum) {
  w.channel->set_position(sim::Endpoint::Leader, leader.position_m);
  w.channel->set_position(sim::Endpoint::Follower, pose.position_m);
  w.channel->advance(t_us);
  sim::FrameRecord frame;
  while (w.channel->pop_event(frame)) rec.channel_frame(frame, sum);
}

// The host stall (fault), once: the process stops making progress, as a wedged vehicle computer
// would. Everything logged so far is flushed first, so the watchdog's kill loses nothing.
void host_stall_if_due(World& w, const sim::FaultParams& f, double t, bool& done) {
  if (f.host_stall_s < 0.0 || t < f.host_stall_s || done) return;
  done = true;
  w.log->event("fault", {{"type", "host_stall"}, {"wall_s", f.host_stall_wall_s}});
  w.log->flush();
  std::this_thread::sleep_for(std::chrono::duration<double>(f.host_stall_wall_s));
}

// One scheduler frame of the unchanged firmware, inside the firmware scope (heap hooks, FP
// traps). Returns its wall time (s; not reproducible: timing.json only).
double firmware_frame(World& w, hal::TimeUs t_us, bool fp_traps) {
  FirmwareFrameHooks& hooks = firmware_frame_hooks();
  set_inside_firmware_frame(true);
  w.faults->set_time(t_us);
  if (hooks.enter != nullptr) hooks.enter();
  set_fp_trap_context("a firmware frame", t_us);
  const auto wall0 = std::chrono::steady_clock::now();
  {
    const FpTrapScope traps(fp_traps);
    w.app->run_frame();
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (hooks.leave != nullptr) hooks.leave();
  set_inside_firmware_frame(false);
  w.faulty_modem->end_of_frame();
  return wall_s;
}

// The firmware's and both links' counters, and what the faults injected.
void read_counters(const World& w, const Scenario& s, RunSummary& sum) {
  const VehicleView& v = *w.vehicle;
  sum.replans = v.replans();
  sum.plans_accepted = static_cast<std::uint32_t>(sum.plans.size());
  const comms::LinkCounters& lc = v.link_counters();
  sum.retries = lc.retried + w.leader_link->counters().retried;
  sum.given_up = lc.given_up + w.leader_link->counters().given_up;
  for (std::size_t i = 0; i < app::VehicleApp::task_count(); ++i) {
    const sched::TaskStats& ts = v.task_stats(i);
    sum.sched_overruns += ts.overruns;
    sum.sched_skips += ts.skips;
    sum.tasks.push_back({app::VehicleApp::task(i).name, app::VehicleApp::task(i).budget_us, ts.runs, ts.max_us,
                         ts.mean_us(), ts.overruns, ts.skips});
  }
  sum.frame_overruns = v.frame_overruns();
  sum.link_bad_crc = lc.corrupted();
  sum.link_bad_tag = lc.forged();
  sum.link_duplicates = lc.duplicates;
  sum.link_stale = lc.stale;
  sum.link_rejected = lc.rejected_total();
  sum.sensor_rejections = v.sensor_rejections();
  sum.faults_configured = s.faults.any();
  sum.faults = w.faults->counters();
}

// One frame of the firmware, here or in the vehicle program; false on a vehicle fault.
bool vehicle_frame(World& w, std::uint64_t f, hal::TimeUs t_us, bool fp_traps, double& wall_s) {
  if (!w.remote) {
    wall_s = firmware_frame(w, t_us, fp_traps);
    return true;
  }
  const auto wall0 = std::chrono::steady_clock::now();
  const bool ok = w.remote->frame(w, t_us, f % 40 == 0, f);  // tracks.csv samples every 40th frame
  wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return ok;
}

void log_summary(RunLog& log, const RunSummary& sum, const Scenario& s) {
  log.event("sil", {{"type", "summary"},
                    {"outcome", sum.outcome},
                    {"tf_s", sum.tf_s},
                    {"tr_s", s.rendezvous.tr_s},
                    {"arrival_error_s", sum.arrival_error_s},
                    {"min_coast_clearance_m", sum.min_coast_clearance_m},
                    {"min_obstacle_clearance_m", sum.min_obstacle_clearance_m},
                    {"replans", sum.replans}});
}

// The task-time model (sil/run/cpu_model.hpp): the clock charges the firmware's work.
bool start_cpu_model(World& w, const RunOptions& opt, RunSummary& sum, std::string& error) {
  CpuProfile p;
  if (!cpu_profile(opt.cpu_profile, opt.cpu_scale, p, error)) return false;
  w.clock.set_work_meter(work_meter(*w.app, p));
  sum.cpu_profile = p.name;
  sum.cpu_scale = p.scale;
  sum.cpu_calibration = p.calibration;
  return true;
}

}  // namespace

RunSummary run_mission(const Scenario& s, const RunOptions& opt, std::string& error) {
  const auto wall0 = std::chrono::steady_clock::now();
  RunSummary sum;
  sum.scenario = s.name;
  sum.algorithm = s.algorithm;
  sum.seed = s.seed;
  sum.outcome = "init_failed";
  if (!opt.out_dir.empty()) std::filesystem::create_directories(opt.out_dir);
  const std::unique_ptr<World> w = build_world(s, opt, error);
  if (!w) {
    if (error.rfind(kVehicleFaultPrefix, 0) == 0) sum.outcome = "vehicle_fault";
    return sum;
  }
  if (!opt.cpu_profile.empty() && w->remote) {  // the model charges the in-process firmware's work
    error = "--cpu-profile/--cpu-scale run the firmware in process: not with --vehicle (docs/vehicle.md)";
    return sum;
  }
  if (!opt.cpu_profile.empty() && !start_cpu_model(*w, opt, sum, error)) return sum;
  RunRecorder rec(opt, s, *w);
  TruthMonitor truth(*w, s, *w->log);
  CurrentGrader current_grade(*w, s);
  ScriptedLeader leader(leader_script(s, w->rendezvous_point, w->tr_abs_s), *w->leader_link, *w->leader, w->clock,
                        *w->log, w->faults->counters());
  const sim::CurrentFn current = [&w](double n, double e, double d, double) { return w->current_at(n, e, d); };
  const double dt = 1.0 / app::VehicleApp::kLoopHz;
  const hal::TimeUs frame_us = 1000000u / app::VehicleApp::kLoopHz;
  const auto frames = static_cast<std::uint64_t>(s.duration_s / dt);
  bool stalled = false;
  double first_plan_wall_s = 0.0;
  double first_request_s = -1.0;
  std::uint64_t f = 0;
  std::string vehicle_fault;
  const VehicleView& vehicle = *w->vehicle;
  for (; f < frames; ++f) {  // the lockstep loop: truth, channel, leader, firmware, then the records
    const hal::TimeUs t_us = f * frame_us;
    const double t = static_cast<double>(t_us) * 1e-6;
    w->clock.set_frame_start(t_us);
    const sim::VehiclePose pose = advance_truth(*w, f, t_us, t, dt, current);
    const sim::LeaderState ls = w->leader->state_at(t);
    exchange_frames(*w, t_us, pose, ls, rec, sum);
    leader.step(t, t_us, ls);
    host_stall_if_due(*w, s.faults, t, stalled);
    // The task-time model: a frame still running at this boundary leaves the firmware out.
    const bool busy = w->clock.busy_at(t_us);
    double frame_wall_s = 0.0;
    if (busy) {
      ++sum.firmware_frames_missed;
      w->faulty_modem->end_of_frame();
    } else if (!vehicle_frame(*w, f, t_us, opt.fp_traps, frame_wall_s)) {
      vehicle_fault = w->remote->error();
      ++f;
      break;
    }
    if (first_request_s < 0.0 && vehicle.has_request()) first_request_s = t;
    if (sum.first_plan_latency_s < 0.0 && first_request_s >= 0.0 && vehicle.current_plan().valid)
      sum.first_plan_latency_s = t - first_request_s;
    // Wall time to the first plan: the firmware's own frames from the request's arrival to the
    // first accepted plan (the SIL's truth and logging are not counted).
    if (sum.plans.empty() && vehicle.has_request()) first_plan_wall_s += frame_wall_s;
    rec.plans(t, first_plan_wall_s, sum);
    truth.observe(t, dt, pose, ls.position_m, {leader.point(), leader.tr_abs_s()}, vehicle.state());
    current_grade.observe();
    rec.streams(f, t, pose, ls, truth.coast_clearance_m());
    const bool settled = leader.all_requests_made() && vehicle.frames_pending() == 0 && leader.link_idle();
    if (truth.over(t, vehicle.state(), vehicle.has_request(), settled)) {
      ++f;
      break;
    }
  }
  if (vehicle_fault.empty() && w->remote && !w->remote->finish()) vehicle_fault = w->remote->error();
  sum.sim_time_s = static_cast<double>(f) * dt;
  rec.close_report_logs(sum.sim_time_s);
  truth.verdict(sum, vehicle.state());
  current_grade.fill(sum);
  read_counters(*w, s, sum);
  if (!vehicle_fault.empty()) {  // the run ended on the vehicle program's fault, not on its merits
    sum.outcome = "vehicle_fault";
    sum.success = false;
    error = vehicle_fault;
    w->log->event("sil", {{"type", "vehicle_fault"}, {"error", vehicle_fault}});
  }
  log_summary(*w->log, sum, s);
  rec.finish(sum, leader.point());
  w->log->flush();
  sum.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return sum;
}

}  // namespace rdv::sil::run
