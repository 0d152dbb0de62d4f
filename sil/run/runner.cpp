#include "sil/run/runner.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>

#include "firmware/comms/authenticator.hpp"
#include "firmware/comms/link.hpp"
#include "firmware/plan/bspline.hpp"
#include "firmware/world/coast_map.hpp"
#include "firmware/core/fmath.hpp"
#include "sil/common/format.hpp"
#include "sil/geo/geojson.hpp"
#include "sil/maps/map_loader.hpp"
#include "sil/ocean/currents_grid.hpp"
#include "sil/plot/svg.hpp"
#include "sil/report/run_files.hpp"
#include "sil/report/run_logs.hpp"  // report logs (sil/report)
#include "sil/run/firmware_scope.hpp"
#include "sil/run/run_log.hpp"
#include "sil/sim/faults.hpp"
#include "sil/sim/sil_hal.hpp"
#include "sil/sim/sim_clock.hpp"

namespace rdv::sil::run {
namespace {

constexpr std::uint8_t kFollowerId = 1;
constexpr std::uint8_t kLeaderId = 2;
using fm::kPi;

std::string resolve(const std::string& file, const std::string& scenario_file) {
  namespace fs = std::filesystem;
  if (file.empty() || fs::path(file).is_absolute() || fs::exists(file)) return file;
  const fs::path beside = fs::path(scenario_file).parent_path() / file;
  if (fs::exists(beside)) return beside.string();
  const fs::path data = fs::path(maps::default_data_dir()).parent_path().parent_path() / file;  // source tree
  if (fs::exists(data)) return data.string();
  return file;
}

// The whole simulated world of one run. Heap-allocated: the firmware app alone is ~1 MB.
struct World {
  sim::SimClock clock;
  maps::LoadedMap map;
  std::unique_ptr<world::CoastMap> truth_coast = std::make_unique<world::CoastMap>();
  std::unique_ptr<LambVortexField> currents;
  ForecastGrid forecast;
  std::unique_ptr<ObstacleTruth> obstacles;
  std::unique_ptr<sim::Follower> follower;
  std::unique_ptr<sim::Leader> leader;
  std::unique_ptr<sim::ModemChannel> channel;
  std::unique_ptr<sim::SilNavigation> nav;
  std::unique_ptr<sim::SilSonar> sonar;
  std::unique_ptr<sim::SilHadcp> hadcp;
  std::unique_ptr<sim::SilModem> follower_modem, leader_modem;
  // Fault injection (issue 7): decorators between the SIL backends and the firmware; with no
  // fault configured they pass everything through and draw nothing.
  std::unique_ptr<sim::FaultContext> faults;
  std::unique_ptr<sim::FaultyNavigation> faulty_nav;
  std::unique_ptr<sim::FaultySonar> faulty_sonar;
  std::unique_ptr<sim::FaultyHadcp> faulty_hadcp;
  std::unique_ptr<sim::FaultyModem> faulty_modem;
  sim::SilAutopilot autopilot;
  sim::SilMissionData data;
  std::unique_ptr<RunLog> log;
  std::unique_ptr<app::VehicleApp> app;
  std::unique_ptr<comms::Link> leader_link;
  comms::SipHashAuthenticator follower_auth, leader_auth;
};

Eigen::Vector3d current_at(const World& w, double n, double e, double d) {
  if (!w.currents) return Eigen::Vector3d::Zero();
  const CurrentVelocity c = w.currents->velocity(n, e, d);
  return Eigen::Vector3d(c.u_mps, c.v_mps, c.w_mps);
}

void write_svg(const World& w, const Scenario& s, const RunSummary& sum,
               const std::vector<std::array<double, 3>>& flown, const std::array<double, 3>& point,
               const std::string& path) {
  plot::Viewport vp;
  vp.x0 = 0.0;
  vp.x1 = w.map.cols * w.map.cell_m;
  vp.y0 = 0.0;
  vp.y1 = w.map.rows * w.map.cell_m;
  vp.width_px = 700;
  vp.height_px = 700 * (vp.y1 - vp.y0) / (vp.x1 - vp.x0);
  plot::Svg svg(vp);
  svg.rect_px(0, 0, vp.width_px, vp.height_px, "fill:#dbe9f6");
  const double cell = w.map.cell_m;
  for (int r = 0; r < w.map.rows; ++r) {  // land as row runs
    int c = 0;
    while (c < w.map.cols) {
      if (w.map.water[static_cast<std::size_t>(r) * w.map.cols + c] != 0) {
        ++c;
        continue;
      }
      int c1 = c;
      while (c1 < w.map.cols && w.map.water[static_cast<std::size_t>(r) * w.map.cols + c1] == 0) ++c1;
      svg.rect(c * cell, (w.map.rows - 1 - r) * cell, (c1 - c) * cell, cell, "fill:#c8a36a;stroke:none");
      c = c1;
    }
  }
  if (w.currents) {  // the truth current at the start, at the follower's depth
    LambVortexField field = *w.currents;
    field.advance_to(0.0);
    const double step = (vp.x1 - vp.x0) / 18.0;
    for (double n = step / 2; n < vp.y1; n += step)
      for (double e = step / 2; e < vp.x1; e += step) {
        const CurrentVelocity c = field.velocity(n, e, s.follower.start[2]);
        svg.arrow(e, n, c.v_mps * step * 0.6, c.u_mps * step * 0.6, "stroke:#3a6ea5;stroke-width:1;fill:none");
      }
  }
  for (const TruthObstacle& o : w.obstacles->obstacles()) {
    svg.circle(o.initial_position_m.y(), o.initial_position_m.x(), o.nominal_radius_m + 2 * o.sigma0_m,
               "fill:none;stroke:#2e8b57;stroke-dasharray:3,2");
    svg.circle(o.position_m.y(), o.position_m.x(), o.boundary_m(), "fill:#2e8b57;fill-opacity:0.25;stroke:#2e8b57");
  }
  for (std::size_t i = 0; i < sum.plans.size(); ++i) {
    std::vector<double> xs, ys;
    for (const auto& p : sum.plans[i].points) {
      xs.push_back(p[1]);
      ys.push_back(p[0]);
    }
    svg.polyline(xs, ys,
                 i == 0 ? "stroke:#e07b00;stroke-width:2;stroke-dasharray:6,3" : "stroke:#f0b060;stroke-width:1");
  }
  std::vector<double> fx, fy;
  for (const auto& p : flown) {
    fx.push_back(p[1]);
    fy.push_back(p[0]);
  }
  svg.polyline(fx, fy, "stroke:#b0171f;stroke-width:2.5");
  svg.circle(s.follower.start[1], s.follower.start[0], 30, "fill:#b0171f");
  svg.rect(point[1] - 30, point[0] - 30, 60, 60, "fill:#ffd700;stroke:#000");
  svg.text_px(8, vp.height_px + 16,
              s.name + " / " + sum.algorithm + " / seed " + std::to_string(sum.seed) + ": " + sum.outcome,
              "font-size:13px");
  svg.text_px(8, vp.height_px + 34,
              "red: flown; orange dashed: first plan; light orange: re-plans; green: obstacles (2-sigma); "
              "blue: current at start; yellow: rendezvous",
              "font-size:11px");
  svg.write(path, 44);
}

}  // namespace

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
  j["sim_time_s"] = s.sim_time_s;
  j["transit_s"] = s.transit_s;
  j["water_distance_m"] = s.water_distance_m;
  j["ground_distance_m"] = s.ground_distance_m;
  j["along_track_current_mps"] = s.along_track_current_mps;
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

RunSummary run_mission(const Scenario& s, const RunOptions& opt, std::string& error) {
  const auto wall0 = std::chrono::steady_clock::now();
  RunSummary sum;
  sum.scenario = s.name;
  sum.algorithm = s.algorithm;
  sum.seed = s.seed;
  sum.outcome = "init_failed";
  if (!opt.out_dir.empty()) std::filesystem::create_directories(opt.out_dir);
  auto w = std::make_unique<World>();

  // --- map ----------------------------------------------------------------------------------
  if (s.map.open_water) {
    w->map.rows = static_cast<std::uint16_t>(std::lround(s.map.size_north_m / s.map.cell_m));
    w->map.cols = static_cast<std::uint16_t>(std::lround(s.map.size_east_m / s.map.cell_m));
    w->map.cell_m = s.map.cell_m;
    w->map.meta.cell_m = s.map.cell_m;
    w->map.meta.rows = w->map.rows;
    w->map.meta.cols = w->map.cols;
    w->map.meta.name = "open_water";
    w->map.water.assign(static_cast<std::size_t>(w->map.rows) * w->map.cols, 255);
  } else {
    const std::string path = resolve(s.map.file, s.file);
    maps::Loaded<maps::LoadedMap> m = maps::load_map(path);
    if (!m.ok()) {
      error = s.file + ": map.file: " + m.error();
      return sum;
    }
    w->map = std::move(m.value());
  }
  const hal::MapView view = w->map.view();
  if (w->truth_coast->init(view) != Status::Ok) {
    error = s.file + ": map: the raster was refused by the coast map (size or cell)";
    return sum;
  }
  const double extent_n = w->map.rows * w->map.meta.cell_m, extent_e = w->map.cols * w->map.meta.cell_m;

  // --- the rendezvous and the leader --------------------------------------------------------
  const double tr_abs = s.rendezvous.request_time_s + s.rendezvous.tr_s;
  sim::LeaderParams lp;
  lp.corners =
      sim::LeaderParams::rectangle_corners(Eigen::Vector2d(s.leader.centre_north_m, s.leader.centre_east_m),
                                           s.leader.length_m, s.leader.width_m, s.leader.course_deg * kPi / 180.0);
  lp.speed_mps = s.leader.speed_mps;
  lp.depth_m = s.leader.depth_m;
  w->leader = std::make_unique<sim::Leader>(lp);
  // Phase the pattern so that the leader is at its first corner at the rendezvous time.
  {
    const double per = w->leader->perimeter_m();
    const double travelled = std::fmod(lp.speed_mps * std::max(0.0, tr_abs), per);
    lp.start_offset_m = std::fmod(per - travelled, per);
    w->leader = std::make_unique<sim::Leader>(lp);
  }
  std::array<double, 3> point;
  if (s.rendezvous.point) {
    point = *s.rendezvous.point;
  } else {
    const Eigen::Vector3d p = w->leader->state_at(std::max(0.0, tr_abs)).position_m;
    point = {p.x(), p.y(), p.z()};
  }

  // --- ocean truth ----------------------------------------------------------------------------
  VortexFieldParams cp = s.currents;
  cp.north_size_m = extent_n;
  cp.east_size_m = extent_e;
  try {
    if (s.currents_enabled && cp.vortex_count > 0) {
      w->currents = std::make_unique<LambVortexField>(cp);
      w->forecast = sample_forecast(*w->currents, default_forecast_grid(cp));
    } else {
      w->forecast.spec = default_forecast_grid(cp);
      const std::size_t n = static_cast<std::size_t>(w->forecast.spec.nx) * w->forecast.spec.ny * w->forecast.spec.nz;
      w->forecast.u_mps.assign(n, 0.0f);
      w->forecast.v_mps.assign(n, 0.0f);
      w->forecast.w_mps.assign(n, 0.0f);
    }
    std::vector<ObstacleTruthParams> groups = s.obstacles;
    for (ObstacleTruthParams& g : groups) {
      g.start_m = Vec3d(s.follower.start[0], s.follower.start[1], s.follower.start[2]);
      g.destination_m = Vec3d(point[0], point[1], point[2]);
      g.north_min_m = 0.0;
      g.north_max_m = extent_n;
      g.east_min_m = 0.0;
      g.east_max_m = extent_e;
      g.depth_min_m = 0.0;
      g.depth_max_m = s.depth_max_m;
    }
    w->obstacles = std::make_unique<ObstacleTruth>(groups);
    sim::ModemChannelParams mp = s.modem;
    if (s.faults.modem_loss > 0.0) mp.extra_loss_probability = std::max(mp.extra_loss_probability, s.faults.modem_loss);
    if (s.faults.burst_rate > 0.0) {  // bursts that lose every frame, of the given mean length
      mp.p_good_to_bad = s.faults.burst_rate;
      mp.p_bad_to_good = 1.0 / s.faults.burst_mean_frames;
      mp.loss_in_bad = 1.0;
    }
    w->channel = std::make_unique<sim::ModemChannel>(mp, s.seed);
    w->nav = std::make_unique<sim::SilNavigation>(s.navigation, s.seed);
    w->sonar = std::make_unique<sim::SilSonar>(s.sonar, s.seed);
    w->hadcp = std::make_unique<sim::SilHadcp>(s.hadcp, s.seed);
  } catch (const std::exception& e) {
    error = s.file + ": " + e.what();
    return sum;
  }
  sim::FollowerState fs;
  fs.position_m = Eigen::Vector3d(s.follower.start[0], s.follower.start[1], s.follower.start[2]);
  fs.heading_rad = s.follower.heading_deg * kPi / 180.0;
  fs.water_speed_mps = s.firmware.planner.limits.speed_mps;
  sim::FollowerParams fp = s.follower.dynamics;
  fp.depth_max_m = s.depth_max_m;
  w->follower = std::make_unique<sim::Follower>(fp, fs);
  w->follower_modem = std::make_unique<sim::SilModem>(*w->channel, sim::Endpoint::Follower, w->clock);
  w->leader_modem = std::make_unique<sim::SilModem>(*w->channel, sim::Endpoint::Leader, w->clock);
  w->faults = std::make_unique<sim::FaultContext>(s.faults, s.seed);
  w->faulty_nav = std::make_unique<sim::FaultyNavigation>(*w->nav, *w->faults);
  w->faulty_sonar = std::make_unique<sim::FaultySonar>(*w->sonar, *w->faults);
  w->faulty_hadcp = std::make_unique<sim::FaultyHadcp>(*w->hadcp, *w->faults);
  w->faulty_modem = std::make_unique<sim::FaultyModem>(*w->follower_modem, *w->faults, kLeaderId, kFollowerId);
  w->data.set_map(view);
  w->data.set_forecast(w->forecast.view());
  w->log = std::make_unique<RunLog>(w->clock, opt.out_dir, opt.quiet);

  // --- the firmware ---------------------------------------------------------------------------
  app::AppConfig cfg = s.firmware;
  cfg.leader_id = kLeaderId;
  cfg.link.own_id = kFollowerId;
  cfg.planner.limits.depth_min_m = 0.0f;
  cfg.planner.limits.depth_max_m = static_cast<float>(s.depth_max_m);
  cfg.mission.volume_min_m = Vec3f(0.0f, 0.0f, 0.0f);
  cfg.mission.volume_max_m =
      Vec3f(static_cast<float>(extent_n), static_cast<float>(extent_e), static_cast<float>(s.depth_max_m));
  cfg.mission.loiter_centre_m = Vec3f(static_cast<float>(s.follower.start[0]), static_cast<float>(s.follower.start[1]),
                                      static_cast<float>(s.follower.start[2]));
  cfg.mission.loiter_radius_m = static_cast<float>(s.follower.loiter_radius_m);
  cfg.mission.evade_distance_m = static_cast<float>(s.follower.evade_distance_m);
  cfg.guidance.speed_mps = s.firmware.planner.limits.speed_mps;
  cfg.tracker.max_range_m = static_cast<float>(s.sonar.max_range_m + 100.0);
  if (s.faults.planner_budget_scale != 1.0)  // a busier CPU: fewer cost evaluations per slice
    cfg.planner.evaluations_per_slice = std::max<std::uint32_t>(
        1u, static_cast<std::uint32_t>(std::lround(cfg.planner.evaluations_per_slice * s.faults.planner_budget_scale)));
  if (!s.link_key_hex.empty()) {
    if (w->follower_auth.set_key_hex(s.link_key_hex.c_str(), s.link_key_hex.size()) != Status::Ok ||
        w->leader_auth.set_key_hex(s.link_key_hex.c_str(), s.link_key_hex.size()) != Status::Ok) {
      error = s.file + ": modem.link_key: refused (all-zero or malformed key)";
      return sum;
    }
    cfg.link.authenticator = &w->follower_auth;
  }
  w->app = std::make_unique<app::VehicleApp>(app::VehicleHal{
      w->clock, *w->faulty_nav, *w->faulty_sonar, *w->faulty_hadcp, *w->faulty_modem, w->autopilot, *w->log, w->data});
  Status init_status;
  {
    set_fp_trap_context("the firmware's init", 0);
    const FpTrapScope traps(opt.fp_traps);  // the firmware's code only (sil/run/fp_traps.hpp)
    init_status = w->app->init(cfg);
  }
  if (const Status st = init_status; st != Status::Ok) {
    error = s.file + ": firmware init refused the scenario: " + to_string(st) + " (see log.txt)";
    return sum;
  }
  w->faulty_modem->watch(&w->app->link());
  w->leader_link = std::make_unique<comms::Link>(*w->leader_modem);
  comms::LinkConfig leader_cfg = s.firmware.link;
  leader_cfg.own_id = kLeaderId;
  leader_cfg.store = nullptr;
  if (!s.link_key_hex.empty()) leader_cfg.authenticator = &w->leader_auth;
  (void)w->leader_link->configure(leader_cfg);

  // --- logs -------------------------------------------------------------------------------------
  // Columns: sil/report/run_files.hpp, shared with the report that reads them.
  report::CsvWriter<report::kFollowerCsv> f_follower;
  report::CsvWriter<report::kNavigationCsv> f_nav;
  report::CsvWriter<report::kSetpointCsv> f_setpoint;
  report::CsvWriter<report::kLeaderCsv> f_leader;
  report::CsvWriter<report::kObstaclesCsv> f_obstacles;
  report::CsvWriter<report::kTracksCsv> f_tracks;
  report::CsvWriter<report::kModemCsv> f_modem;
  report::CsvWriter<report::kPlansCsv> f_plans;
  f_follower.open(opt.out_dir);
  f_nav.open(opt.out_dir);
  f_setpoint.open(opt.out_dir);
  f_leader.open(opt.out_dir);
  f_obstacles.open(opt.out_dir);
  f_tracks.open(opt.out_dir);
  f_modem.open(opt.out_dir);
  f_plans.open(opt.out_dir);
  // --- report logs (sil/report/run_logs.hpp): convergence, planned and flown states, current
  // snapshots, land mask, limits. Read-only hooks; no-ops without an output directory. ----------
  report::ReportLogs report_logs;
  report_logs.open(opt.out_dir, s, w->map, *w->app, point, tr_abs);
  // --- end report logs -----------------------------------------------------------------------

  // --- the lockstep loop ------------------------------------------------------------------------
  const double dt = 1.0 / app::VehicleApp::kLoopHz;
  const hal::TimeUs frame_us = 1000000u / app::VehicleApp::kLoopHz;
  const auto frames = static_cast<std::uint64_t>(s.duration_s / dt);
  std::vector<std::array<double, 3>> flown;
  std::vector<bool> touching(w->obstacles->size(), false);
  sum.min_clearance_per_obstacle_m.assign(w->obstacles->size(), 1e9);
  bool on_land = false;
  bool request_sent = false, new_request_sent = false;
  double next_status_s = s.rendezvous.request_time_s;
  std::uint32_t last_episode = 0;
  double stop_at = -1.0;
  double first_request_rx = -1.0;
  plan::BSplineBasis basis;
  (void)basis.init(cfg.planner.control_points, cfg.planner.degree, cfg.planner.samples);
  const sim::CurrentFn current_fn = [&w](double n, double e, double d, double) { return current_at(*w, n, e, d); };
  std::uint16_t request_id = 1;
  bool reply_received = false;
  double resend_at = -1.0;
  double current_tr_abs = tr_abs;
  bool silence_logged = false;
  bool stall_done = false;  // the host stall fault happens once
  double first_plan_wall_s = 0.0;
  double along_integral = 0.0;  // integral of the along-track current over the transit (m)
  auto send_request = [&](const std::array<double, 3>& p, double tr) {
    comms::RendezvousRequest r;
    r.request_id = request_id;
    r.north_m = p[0];
    r.east_m = p[1];
    r.depth_m = p[2];
    const sim::LeaderState ls = w->leader->state_at(w->clock.now_us() * 1e-6);
    r.leader_course_rad = static_cast<float>(ls.course_rad);
    r.leader_speed_mps = static_cast<float>(ls.speed_mps);
    r.rendezvous_time_s = tr;
    r.tolerance_s = s.rendezvous.eps_s;
    const Result<std::uint32_t> sent = w->leader_link->send(comms::Message::of(r), kFollowerId, w->clock.now_us());
    w->log->event("leader", {{"type", sent.ok() ? "request_sent" : "request_refused"},
                             {"request", request_id},
                             {"north_m", p[0]},
                             {"east_m", p[1]},
                             {"depth_m", p[2]},
                             {"tr_s", tr},
                             {"eps_s", s.rendezvous.eps_s}});
  };

  std::uint64_t f = 0;
  for (; f < frames; ++f) {
    const hal::TimeUs t_us = f * frame_us;
    const double t = static_cast<double>(t_us) * 1e-6;
    w->clock.set_frame_start(t_us);
    // Truth.
    if (w->currents) w->currents->advance_to(t);
    w->obstacles->advance(dt, [&w](double n, double e, double d) { return current_at(*w, n, e, d); });
    if (f > 0) {
      const hal::AutopilotSetpoint sp =
          w->autopilot.has_setpoint()
              ? w->autopilot.setpoint()
              : hal::AutopilotSetpoint{t_us, static_cast<float>(fs.heading_rad), static_cast<float>(fs.water_speed_mps),
                                       static_cast<float>(s.follower.start[2])};
      w->follower->step(dt, t - dt, sp, current_fn);
    }
    const sim::VehiclePose pose = w->follower->pose();
    std::vector<sim::TruthObstacle> seen;
    for (const TruthObstacle& o : w->obstacles->obstacles()) seen.push_back({o.id, o.position_m, o.nominal_radius_m});
    w->nav->update(t_us, pose);
    if (w->sonar->due(t_us)) w->sonar->update(t_us, pose, seen);
    if (w->hadcp->due(t_us)) w->hadcp->update(t_us, pose, current_fn);
    const sim::LeaderState ls = w->leader->state_at(t);
    w->channel->set_position(sim::Endpoint::Leader, ls.position_m);
    w->channel->set_position(sim::Endpoint::Follower, pose.position_m);
    w->channel->advance(t_us);
    sim::FrameRecord rec;
    while (w->channel->pop_event(rec)) {
      f_modem.row(fixed(rec.send_us * 1e-6, 3), rec.id, sim::to_string(rec.from), sim::to_string(rec.to),
                  static_cast<int>(rec.length), fixed(rec.range_m, 1), fixed(rec.p_delivery, 4),
                  rec.fate == sim::FrameFate::Delivered ? "delivered" : "lost", static_cast<int>(rec.reason),
                  fixed(rec.arrival_us * 1e-6, 3), rec.bit_flips);
      ++sum.frames_sent;
      if (rec.fate == sim::FrameFate::Lost) {
        ++sum.frames_lost;
        w->log->event("channel", {{"type", "message_lost"},
                                  {"frame", rec.id},
                                  {"from", sim::to_string(rec.from)},
                                  {"range_m", std::round(rec.range_m)}});
      }
    }
    // The leader: first request, heartbeats, a moved rendezvous, replies. A silent leader (fault)
    // sends nothing and hears nothing from then on (its modem is dead).
    const bool leader_silent = s.faults.leader_silent_s >= 0.0 && t >= s.faults.leader_silent_s;
    if (leader_silent && !silence_logged) {
      silence_logged = true;
      w->log->event("fault", {{"type", "leader_silent"}});
    }
    if (leader_silent) {
      if (!request_sent && t >= s.rendezvous.request_time_s) {
        request_sent = true;
        ++w->faults->counters().leader_frames_suppressed;
      }
      if (request_sent && t >= next_status_s) {
        next_status_s += s.rendezvous.status_period_s;
        ++w->faults->counters().leader_frames_suppressed;
      }
    }
    if (leader_silent) {
    } else if (!request_sent && t >= s.rendezvous.request_time_s) {
      request_sent = true;
      send_request(point, tr_abs);
    }
    // The leader keeps broadcasting the rendezvous until the follower answers (paper Sec. 2):
    // a request the link gave up on is sent again.
    if (!leader_silent && resend_at >= 0.0 && t >= resend_at && !reply_received) {
      resend_at = -1.0;
      send_request(point, current_tr_abs);
    }
    if (!leader_silent && s.rendezvous.new_request_time_s >= 0.0 && !new_request_sent &&
        t >= s.rendezvous.new_request_time_s) {
      new_request_sent = true;
      ++request_id;
      point = s.rendezvous.new_point;
      reply_received = false;
      current_tr_abs = s.rendezvous.new_request_time_s + s.rendezvous.new_tr_s;
      send_request(point, current_tr_abs);
    }
    if (!leader_silent && request_sent && t >= next_status_s) {
      next_status_s += s.rendezvous.status_period_s;
      comms::LeaderStatus st;
      st.north_m = ls.position_m.x();
      st.east_m = ls.position_m.y();
      st.depth_m = ls.position_m.z();
      st.course_rad = static_cast<float>(ls.course_rad);
      st.speed_mps = static_cast<float>(ls.speed_mps);
      st.fix_time_s = t;
      (void)w->leader_link->send(comms::Message::of(st), kFollowerId, t_us);
    }
    if (!leader_silent) w->leader_link->poll(t_us);
    comms::ReceivedMessage rx;
    while (w->leader_link->receive(rx)) {
      if (rx.message.type == comms::MessageType::Proceed || rx.message.type == comms::MessageType::Cancel)
        reply_received = true;
      if (rx.message.type == comms::MessageType::Proceed)
        w->log->event("leader", {{"type", "proceed_received"},
                                 {"request", rx.message.proceed.request_id},
                                 {"eta_s", rx.message.proceed.eta_s}});
      else if (rx.message.type == comms::MessageType::Cancel) {
        w->log->event("leader", {{"type", "cancel_received"},
                                 {"request", rx.message.cancel.request_id},
                                 {"reason", comms::to_string(rx.message.cancel.reason)}});
      }
    }
    comms::SendOutcome outcome;
    while (w->leader_link->pop_outcome(outcome)) {
      if (!outcome.delivered) {
        w->log->event("leader", {{"type", "message_given_up"}, {"message", comms::to_string(outcome.type)}});
        if (outcome.type == comms::MessageType::RendezvousRequest) resend_at = t + 30.0;
      }
    }

    // The host stall (fault): the process stops making progress, as a wedged vehicle computer
    // would. Everything logged so far is flushed first, so the watchdog's kill loses nothing.
    if (s.faults.host_stall_s >= 0.0 && t >= s.faults.host_stall_s && !stall_done) {
      stall_done = true;
      w->log->event("fault", {{"type", "host_stall"}, {"wall_s", s.faults.host_stall_wall_s}});
      w->log->flush();
      std::this_thread::sleep_for(std::chrono::duration<double>(s.faults.host_stall_wall_s));
    }

    // One scheduler frame of the unchanged firmware.
    {
      FirmwareFrameHooks& hooks = firmware_frame_hooks();
      set_inside_firmware_frame(true);
      w->faults->set_time(t_us);
      if (hooks.enter != nullptr) hooks.enter();
      set_fp_trap_context("a firmware frame", t_us);
      const auto frame_wall0 = std::chrono::steady_clock::now();
      {
        const FpTrapScope traps(opt.fp_traps);
        w->app->run_frame();
      }
      // Wall time to the first plan: the firmware's own frames from the request's arrival to the
      // first accepted plan (the SIL's truth and logging are not counted). Not reproducible:
      // reported in timing.json only.
      if (sum.plans.empty() && w->app->mission().has_request())
        first_plan_wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - frame_wall0).count();
      if (hooks.leave != nullptr) hooks.leave();
      set_inside_firmware_frame(false);
      w->faulty_modem->end_of_frame();
    }

    // Accepted plans, sampled with the firmware's own basis (read-only).
    const plan::Plan& cur = w->app->planner().current();
    if (cur.valid && cur.episode != last_episode) {
      last_episode = cur.episode;
      PathRecord pr;
      pr.accepted_s = t;
      pr.episode = cur.episode;
      pr.tf_s = cur.breakdown.tf_s;
      pr.cost = cur.breakdown.total;
      pr.first_feasible_eval = cur.first_feasible_evaluation;
      Vec3f pts[cap::kMaxSamples];
      basis.evaluate(cur.control_m, pts);
      for (std::uint16_t k = 0; k < basis.samples(); ++k) {
        pr.points.push_back({pts[k].x(), pts[k].y(), pts[k].z()});
        f_plans.row(fixed(t, 3), sum.plans.size(), cur.episode, k, "", fixed(pts[k].x(), 2), fixed(pts[k].y(), 2),
                    fixed(pts[k].z(), 2));
      }
      if (sum.plans.empty()) {
        sum.first_feasible_eval = cur.first_feasible_evaluation;
        sum.first_plan_wall_ms = first_plan_wall_s * 1e3;
      }
      report_logs.plan_accepted(t, sum.plans.size(), *w->app);  // report logs: before push_back
      sum.plans.push_back(std::move(pr));
    }
    report_logs.frame(t, f, pose, w->currents.get());  // report logs

    // Current use over the transit (truth): through-water and over-ground distance, and the
    // current's component along the ground track, integrated over the frames in transit.
    if (w->app->mission().state() == mission::MissionState::Transit) {
      const Eigen::Vector3d c = current_at(*w, pose.position_m.x(), pose.position_m.y(), pose.position_m.z());
      const Eigen::Vector2d g = pose.ground_velocity_mps.head<2>();
      const double gs = g.norm();
      sum.transit_s += dt;
      sum.water_distance_m += pose.water_speed_mps * dt;
      sum.ground_distance_m += gs * dt;
      if (gs > 1e-6) along_integral += c.head<2>().dot(g / gs) * dt;
    }
    // Truth clearances: the follower against the coast and every obstacle's physical sphere.
    const double coast =
        w->truth_coast->clearance_m(static_cast<float>(pose.position_m.x()), static_cast<float>(pose.position_m.y()));
    sum.min_coast_clearance_m = std::min(sum.min_coast_clearance_m, coast);
    if (coast < 0.0 && !on_land) ++sum.collisions;
    on_land = coast < 0.0;
    for (std::size_t i = 0; i < w->obstacles->size(); ++i) {
      const TruthObstacle& o = (*w->obstacles)[i];
      const double d = (pose.position_m - o.position_m).norm() - o.nominal_radius_m;
      sum.min_clearance_per_obstacle_m[i] = std::min(sum.min_clearance_per_obstacle_m[i], d);
      sum.min_obstacle_clearance_m = std::min(sum.min_obstacle_clearance_m, d);
      if (d < 0.0 && !touching[i]) {
        ++sum.collisions;
        w->log->event("truth", {{"type", "collision"}, {"obstacle", o.id}, {"depth_m", -d}});
      }
      touching[i] = d < 0.0;
    }
    // Streams at 2 Hz (obstacles and tracks at 0.5 Hz).
    if (f % 10 == 0) {
      const Eigen::Vector3d c = current_at(*w, pose.position_m.x(), pose.position_m.y(), pose.position_m.z());
      f_follower.row(fixed(t, 2), fixed(pose.position_m.x(), 2), fixed(pose.position_m.y(), 2),
                     fixed(pose.position_m.z(), 2), fixed(pose.heading_rad, 4), fixed(pose.pitch_rad, 4),
                     fixed(pose.water_speed_mps, 3), fixed(pose.ground_velocity_mps.head<2>().norm(), 3),
                     fixed(c.x(), 3), fixed(c.y(), 3), fixed(c.z(), 4), fixed(coast, 1),
                     mission::to_string(w->app->mission().state()));
      const hal::NavEstimate& n = w->app->nav();
      f_nav.row(fixed(t, 2), fixed(n.north_m, 2), fixed(n.east_m, 2), fixed(n.depth_m, 2), fixed(n.heading_rad, 4),
                fixed(std::hypot(n.north_m - pose.position_m.x(), n.east_m - pose.position_m.y()), 2));
      const hal::AutopilotSetpoint& sp = w->app->setpoint();
      f_setpoint.row(fixed(t, 2), fixed(sp.heading_rad, 4), fixed(sp.speed_mps, 3), fixed(sp.depth_m, 2),
                     fixed(w->app->guidance().cross_track_m(), 2));
      f_leader.row(fixed(t, 2), fixed(ls.position_m.x(), 2), fixed(ls.position_m.y(), 2), fixed(ls.position_m.z(), 2),
                   fixed(ls.course_rad, 4));
      flown.push_back({pose.position_m.x(), pose.position_m.y(), pose.position_m.z()});
    }
    if (f % 40 == 0) {
      for (std::size_t i = 0; i < w->obstacles->size(); ++i) {
        const TruthObstacle& o = (*w->obstacles)[i];
        f_obstacles.row(fixed(t, 2), o.id, to_string(o.kind), fixed(o.position_m.x(), 2), fixed(o.position_m.y(), 2),
                        fixed(o.position_m.z(), 2), fixed(o.nominal_radius_m, 2), fixed(o.sigma_m, 2),
                        fixed(o.boundary_m(), 2),
                        fixed((pose.position_m - o.position_m).norm() - o.nominal_radius_m, 1));
      }
      world::ObstacleForecast fc[cap::kMaxTracks];
      const std::size_t nf = w->app->tracker().forecasts(fc, cap::kMaxTracks);
      for (std::size_t i = 0; i < nf; ++i)
        f_tracks.row(fixed(t, 2), fc[i].track_id, fixed(fc[i].position_m.x(), 2), fixed(fc[i].position_m.y(), 2),
                     fixed(fc[i].position_m.z(), 2), fixed(fc[i].boundary_at(static_cast<float>(t)), 2));
    }

    // When to stop: a while after the rendezvous, a failsafe past the window, or a cancel.
    const mission::MissionState ms = w->app->mission().state();
    if (first_request_rx < 0.0 && w->app->mission().has_request()) first_request_rx = t;
    if (stop_at < 0.0) {
      if (ms == mission::MissionState::Met) {
        sum.met_time_s = t;
        stop_at = t + 10.0;
      } else if (ms == mission::MissionState::Failsafe && t > tr_abs + s.rendezvous.eps_s) {
        stop_at = t + 10.0;
      } else if (ms == mission::MissionState::Loiter && w->app->mission().has_request() &&
                 (s.rendezvous.new_request_time_s < 0.0 || new_request_sent) && w->app->link().frames_pending() == 0 &&
                 w->leader_link->frames_pending() == 0) {
        stop_at = t + 30.0;  // cancelled and delivered: nothing more will happen
      }
    } else if (t >= stop_at) {
      ++f;
      break;
    }
  }
  sum.sim_time_s = static_cast<double>(f) * dt;
  if (sum.transit_s > 0.0) sum.along_track_current_mps = along_integral / sum.transit_s;
  report_logs.close(sum.sim_time_s);  // report logs

  // --- the verdict ------------------------------------------------------------------------------
  const mission::MissionState ms = w->app->mission().state();
  for (const auto& e : w->log->events()) {
    if (e.value("source", "") == "follower" && e.value("type", "") == "cancel_sent" && sum.cancel_reason.empty())
      sum.cancel_reason = e.value("reason", "");
  }
  sum.tr_abs_s = tr_abs;
  sum.eps_s = s.rendezvous.eps_s;
  sum.replans = w->app->mission().replans();
  sum.plans_accepted = static_cast<std::uint32_t>(sum.plans.size());
  const comms::LinkCounters& lc = w->app->link().counters();
  sum.retries = lc.retried + w->leader_link->counters().retried;
  sum.given_up = lc.given_up + w->leader_link->counters().given_up;
  for (std::size_t i = 0; i < w->app->task_count(); ++i) {
    sum.sched_overruns += w->app->task_stats(i).overruns;
    sum.sched_skips += w->app->task_stats(i).skips;
  }
  sum.frame_overruns = w->app->frame_overruns();
  sum.link_bad_crc = lc.corrupted();
  sum.link_bad_tag = lc.forged();
  sum.link_duplicates = lc.duplicates;
  sum.link_stale = lc.stale;
  sum.link_rejected = lc.rejected_total();
  sum.sensor_rejections = w->app->sensor_rejections();
  sum.faults_configured = s.faults.any();
  sum.faults = w->faults->counters();
  if (sum.met_time_s >= 0.0) {
    sum.arrival_error_s = sum.met_time_s - tr_abs;
    sum.tf_s = sum.met_time_s - s.rendezvous.request_time_s;
  }
  const bool in_window = sum.met_time_s >= 0.0 && std::fabs(sum.arrival_error_s) <= s.rendezvous.eps_s;
  if (sum.collisions > 0)
    sum.outcome = "collision";
  else if (ms == mission::MissionState::Met)
    sum.outcome = in_window ? "met" : "met_late";
  else if (ms == mission::MissionState::Failsafe)
    sum.outcome = "failsafe";
  else if (!sum.cancel_reason.empty())
    sum.outcome = "cancelled";
  else
    sum.outcome = "timeout";
  sum.success = sum.outcome == "met";
  w->log->event("sil", {{"type", "summary"},
                        {"outcome", sum.outcome},
                        {"tf_s", sum.tf_s},
                        {"tr_s", s.rendezvous.tr_s},
                        {"arrival_error_s", sum.arrival_error_s},
                        {"min_coast_clearance_m", sum.min_coast_clearance_m},
                        {"min_obstacle_clearance_m", sum.min_obstacle_clearance_m},
                        {"replans", sum.replans}});
  if (!opt.out_dir.empty()) {
    std::ofstream sj(report::path_in(opt.out_dir, report::kSummaryJson));
    sj << summary_json(sum) << '\n';
    report::CsvWriter<report::kSchedulerCsv> sc;
    sc.open(opt.out_dir);
    for (std::size_t i = 0; i < w->app->task_count(); ++i) {
      const auto& t = w->app->task(i);
      const auto& st = w->app->task_stats(i);
      sc.row(t.name, t.rate_hz, t.budget_us, st.runs, st.slips, st.overruns, st.skips, st.max_us, st.mean_us());
    }
    if (opt.write_svg) write_svg(*w, s, sum, flown, point, report::path_in(opt.out_dir, report::kMapSvg));
    // GeoJSON in WGS84 (PROJ, from the map's UTM metadata) for QGIS; a map without a UTM
    // georeference (open water) has nothing to export to.
    if (view.utm_zone != 0) {
      geo::MapGeoref georef;
      std::string gerr;
      if (georef.open(view, gerr)) {
        std::vector<geo::GeoPath> paths;
        for (std::size_t i = 0; i < sum.plans.size(); ++i)
          paths.push_back(geo::planned_path(static_cast<int>(i), sum.plans[i].accepted_s, sum.plans[i].tf_s,
                                            sum.plans[i].cost, sum.plans[i].points));
        paths.push_back(geo::flown_path(flown));
        std::vector<geo::GeoCircle> circles;
        for (const TruthObstacle& o : w->obstacles->obstacles()) {
          geo::GeoCircle c;
          c.id = o.id;
          c.kind = to_string(o.kind);
          c.north_m = o.position_m.x();
          c.east_m = o.position_m.y();
          c.radius_m = o.nominal_radius_m;
          c.sigma_m = o.sigma_m;
          c.t_s = sum.sim_time_s;
          circles.push_back(c);
        }
        std::vector<geo::GeoPoint> points{geo::start_point(s.follower.start[0], s.follower.start[1]),
                                          geo::rendezvous_point(point[0], point[1], tr_abs)};
        const nlohmann::json fc = geo::make_feature_collection(georef, paths, circles, points, gerr);
        if (!fc.is_null()) (void)geo::write_geojson(report::path_in(opt.out_dir, report::kMissionGeojson), fc, gerr);
      }
      if (!gerr.empty()) w->log->event("sil", {{"type", "geojson_failed"}, {"error", gerr}});
    }
  }
  w->log->flush();
  sum.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return sum;
}

}  // namespace rdv::sil::run
