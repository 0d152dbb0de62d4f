#include "sil/run/world.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "firmware/core/fmath.hpp"
#include "sil/common/format.hpp"
#include "sil/run/fp_traps.hpp"
#include "sil/run/json_fields.hpp"

namespace rdv::sil::run {
namespace {

// A file named by the scenario: as given, else beside the scenario file, else in the source tree.
std::string resolve(const std::string& file, const std::string& scenario_file) {
  namespace fs = std::filesystem;
  if (file.empty() || fs::path(file).is_absolute() || fs::exists(file)) return file;
  const fs::path beside = fs::path(scenario_file).parent_path() / file;
  if (fs::exists(beside)) return beside.string();
  const fs::path data = fs::path(maps::default_data_dir()).parent_path().parent_path() / file;  // source tree
  if (fs::exists(data)) return data.string();
  return file;
}

bool build_map(World& w, const Scenario& s, std::string& error) {
  std::string field, reason;
  if (load_world_map(s, w.map, *w.truth_coast, field, reason)) return true;
  error = s.file + ": " + field + ": " + reason;
  return false;
}

// The leader's pattern, phased so that the leader is at its first corner at the rendezvous time,
// and the rendezvous point (given, or where the leader will then be).
void build_leader(World& w, const Scenario& s) {
  w.tr_abs_s = s.rendezvous.request_time_s + s.rendezvous.tr_s;
  w.leader = std::make_unique<sim::Leader>(phased_leader(s, w.tr_abs_s));
  w.rendezvous_point = first_rendezvous_point(s, *w.leader, w.tr_abs_s);
}

// Currents and their forecast, obstacles, the modem channel (with the channel faults) and the
// sensors. Their constructors throw std::invalid_argument on bad parameters.
void build_ocean_and_sensors(World& w, const Scenario& s, double extent_n, double extent_e) {
  VortexFieldParams cp = s.currents;
  cp.north_size_m = extent_n;
  cp.east_size_m = extent_e;
  if (s.currents_enabled && cp.vortex_count > 0) {
    w.currents = std::make_unique<LambVortexField>(cp);
    ForecastErrorVolume volume;
    volume.depth_max_m = s.depth_max_m;
    ErrorForecast f = make_error_forecast(*w.currents, default_forecast_grid(cp, s.forecast_spacing_m),
                                          s.forecast_error_rms_mps, volume);
    w.forecast = std::move(f.grid);
    w.forecast_volume_rms_mps = f.measured_rms_mps;
    w.forecast_amplitude = f.amplitude;
  } else {
    w.forecast.spec = default_forecast_grid(cp, s.forecast_spacing_m);
    const std::size_t n = static_cast<std::size_t>(w.forecast.spec.nx) * w.forecast.spec.ny * w.forecast.spec.nz;
    w.forecast.u_mps.assign(n, 0.0f);
    w.forecast.v_mps.assign(n, 0.0f);
    w.forecast.w_mps.assign(n, 0.0f);
  }
  if (w.forecast_only->init(w.forecast.view()) != Status::Ok)
    throw std::invalid_argument("currents: the forecast grid is refused by CurrentField::init");
  w.obstacles = place_obstacles(obstacle_groups(s, w.rendezvous_point, extent_n, extent_e));
  sim::ModemChannelParams mp = s.modem;
  if (s.faults.modem_loss > 0.0) mp.extra_loss_probability = std::max(mp.extra_loss_probability, s.faults.modem_loss);
  if (s.faults.burst_rate > 0.0) {  // bursts that lose every frame, of the given mean length
    mp.p_good_to_bad = s.faults.burst_rate;
    mp.p_bad_to_good = 1.0 / s.faults.burst_mean_frames;
    mp.loss_in_bad = 1.0;
  }
  w.channel = std::make_unique<sim::ModemChannel>(mp, s.seed);
  w.nav = std::make_unique<sim::SilNavigation>(s.navigation, s.seed);
  w.sonar = std::make_unique<sim::SilSonar>(s.sonar, s.seed);
  w.sonar->set_coast(w.truth_coast.get());  // the beams hit the true coast (occlusion, coast echoes)
  w.hadcp = std::make_unique<sim::SilHadcp>(s.hadcp, s.seed);
}

// The follower vehicle, both modems on the channel, the fault decorators the firmware reads
// through, the mission data (map, forecast) and the log.
void build_follower_side(World& w, const Scenario& s, const RunOptions& opt) {
  sim::FollowerState fs;
  fs.position_m = Eigen::Vector3d(s.follower.start[0], s.follower.start[1], s.follower.start[2]);
  fs.heading_rad = s.follower.heading_deg * fm::kPi / 180.0;
  fs.water_speed_mps = s.firmware.planner.limits.speed_mps;
  sim::FollowerParams fp = s.follower.dynamics;
  fp.depth_max_m = s.depth_max_m;
  w.follower = std::make_unique<sim::Follower>(fp, fs);
  w.hold_setpoint =
      hal::AutopilotSetpoint{0, static_cast<float>(fs.heading_rad), static_cast<float>(fs.water_speed_mps),
                             static_cast<float>(s.follower.start[2])};
  w.follower_modem = std::make_unique<sim::SilModem>(*w.channel, sim::Endpoint::Follower, w.clock);
  w.leader_modem = std::make_unique<sim::SilModem>(*w.channel, sim::Endpoint::Leader, w.clock);
  w.faults = std::make_unique<sim::FaultContext>(s.faults, s.seed);
  w.faulty_nav = std::make_unique<sim::FaultyNavigation>(*w.nav, *w.faults);
  w.faulty_sonar = std::make_unique<sim::FaultySonar>(*w.sonar, *w.faults);
  w.faulty_hadcp = std::make_unique<sim::FaultyHadcp>(*w.hadcp, *w.faults);
  w.faulty_modem = std::make_unique<sim::FaultyModem>(*w.follower_modem, *w.faults, kLeaderId, kFollowerId);
  w.data.set_map(w.map.view());
  w.data.set_forecast(w.forecast.view());
  w.log = std::make_unique<RunLog>(w.clock, opt.out_dir, opt.quiet);
}

// The firmware's configuration: the scenario's, fitted to the operating volume, the vehicles'
// ids, the sonar's range and a busier CPU (fault).
app::AppConfig firmware_config(const Scenario& s, double extent_n, double extent_e) {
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
  // What the firmware knows of the obstacles' model (docs/ocean-obstacles.md "Forecast with the
  // current"): that some drift with the water (Eq. 18; the scenario's tracker.drift_with_current,
  // on by default when a group drifts_with_water) and their radius-growth coefficient (B1-B3);
  // never an obstacle's state, which it estimates from sonar.
  for (const ObstacleTruthParams& g : s.obstacles)
    if (drifts_with_water(g))
      cfg.tracker.drift_sigma_per_m = std::max(cfg.tracker.drift_sigma_per_m, static_cast<float>(g.drift_sigma_per_m));
  if (s.faults.planner_budget_scale != 1.0)  // a busier CPU: fewer cost evaluations per slice
    cfg.planner.evaluations_per_slice = std::max<std::uint32_t>(
        1u, static_cast<std::uint32_t>(std::lround(cfg.planner.evaluations_per_slice * s.faults.planner_budget_scale)));
  return cfg;
}

// The link keys, the firmware app and its init, and the leader's end of the link.
bool build_firmware(World& w, const Scenario& s, const RunOptions& opt, std::string& error) {
  if (!s.link_key_hex.empty()) {
    if (w.follower_auth.set_key_hex(s.link_key_hex.c_str(), s.link_key_hex.size()) != Status::Ok ||
        w.leader_auth.set_key_hex(s.link_key_hex.c_str(), s.link_key_hex.size()) != Status::Ok) {
      error = s.file + ": modem.link_key: refused (all-zero or malformed key)";
      return false;
    }
    w.config.link.authenticator = &w.follower_auth;
  }
  w.config.link.insecure_no_auth = s.insecure_no_key;  // else no key: the link refuses every frame
  Status init_status;
  if (!opt.vehicle.command.empty()) {  // the firmware in a vehicle program (vehicle_link.hpp)
    w.remote = std::make_unique<RemoteVehicle>(opt.vehicle, *w.truth_coast, w.config);
    if (!w.remote->start(w, s.link_key_hex, init_status)) {
      error = w.remote->error();
      return false;
    }
    w.vehicle = w.remote.get();
  } else {
    w.app = std::make_unique<app::VehicleApp>(app::VehicleHal{w.clock, *w.faulty_nav, *w.faulty_sonar, *w.faulty_hadcp,
                                                              *w.faulty_modem, w.autopilot, *w.log, w.data});
    {
      set_fp_trap_context("the firmware's init", 0);
      const FpTrapScope traps(opt.fp_traps);  // the firmware's code only (sil/run/fp_traps.hpp)
      init_status = w.app->init(w.config);
    }
    w.app_view = std::make_unique<AppView>(*w.app);
    w.vehicle = w.app_view.get();
  }
  if (init_status != Status::Ok) {
    error = s.file + ": firmware init refused the scenario: " + to_string(init_status) + " (see log.txt)";
    return false;
  }
  if (w.app) w.faulty_modem->watch(&w.app->link());
  w.leader_link = std::make_unique<comms::Link>(*w.leader_modem);
  comms::LinkConfig leader_cfg = s.firmware.link;
  leader_cfg.own_id = kLeaderId;
  leader_cfg.store = nullptr;
  if (!s.link_key_hex.empty()) leader_cfg.authenticator = &w.leader_auth;
  leader_cfg.insecure_no_auth = s.insecure_no_key;
  (void)w.leader_link->configure(leader_cfg);
  return true;
}

}  // namespace

bool load_world_map(const Scenario& s, maps::LoadedMap& map, world::CoastMap& coast, std::string& field,
                    std::string& reason) {
  if (s.map.open_water) {
    map.rows = static_cast<std::uint16_t>(std::lround(s.map.size_north_m / s.map.cell_m));
    map.cols = static_cast<std::uint16_t>(std::lround(s.map.size_east_m / s.map.cell_m));
    map.cell_m = s.map.cell_m;
    map.meta.cell_m = s.map.cell_m;
    map.meta.rows = map.rows;
    map.meta.cols = map.cols;
    map.meta.name = "open_water";
    map.water.assign(static_cast<std::size_t>(map.rows) * map.cols, 255);
  } else {
    maps::Loaded<maps::LoadedMap> m = maps::load_map(resolve(s.map.file, s.file));
    if (!m.ok()) {
      field = "map.file";
      reason = m.error();
      return false;
    }
    map = std::move(m.value());
  }
  if (coast.init(map.view()) != Status::Ok) {
    field = "map";
    reason = "the raster was refused by the coast map (size or cell)";
    return false;
  }
  return true;
}

sim::LeaderParams phased_leader(const Scenario& s, double tr_abs_s) {
  sim::LeaderParams lp;
  lp.corners =
      sim::LeaderParams::rectangle_corners(Eigen::Vector2d(s.leader.centre_north_m, s.leader.centre_east_m),
                                           s.leader.length_m, s.leader.width_m, s.leader.course_deg * fm::kPi / 180.0);
  lp.speed_mps = s.leader.speed_mps;
  lp.depth_m = s.leader.depth_m;
  const double per = sim::Leader(lp).perimeter_m();
  const double travelled = std::fmod(lp.speed_mps * std::max(0.0, tr_abs_s), per);
  lp.start_offset_m = std::fmod(per - travelled, per);
  return lp;
}

std::array<double, 3> first_rendezvous_point(const Scenario& s, const sim::Leader& leader, double tr_abs_s) {
  if (s.rendezvous.point) return *s.rendezvous.point;
  const Eigen::Vector3d p = leader.state_at(std::max(0.0, tr_abs_s)).position_m;
  return {p.x(), p.y(), p.z()};
}

std::vector<ObstacleTruthParams> obstacle_groups(const Scenario& s, const std::array<double, 3>& point, double extent_n,
                                                 double extent_e) {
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
  return groups;
}

std::unique_ptr<ObstacleTruth> place_obstacles(const std::vector<ObstacleTruthParams>& groups) {
  auto truth = std::make_unique<ObstacleTruth>();
  for (std::size_t i = 0; i < groups.size(); ++i) {
    try {
      truth->add(groups[i]);  // as ObstacleTruth(groups) does, one group at a time: the same draws
    } catch (const std::invalid_argument& e) {
      const ObstacleTruthParams& g = groups[i];
      throw ScenarioError(
          "obstacles[" + std::to_string(i) + "]",
          std::string(e.what()) + " (start-point distance " + general((g.destination_m - g.start_m).norm(), 6) +
              " m; each obstacle keeps its radius + 2 sigma0 + keep_clear_m = up to " +
              general(g.radius_max_m + 2.0 * g.sigma0_max_m + g.keep_clear_m, 6) + " m from both, inside the volume)");
    }
  }
  return truth;
}

Eigen::Vector3d World::current_at(double north_m, double east_m, double depth_m) const {
  if (!currents) return Eigen::Vector3d::Zero();
  const CurrentVelocity c = currents->velocity(north_m, east_m, depth_m);
  return Eigen::Vector3d(c.u_mps, c.v_mps, c.w_mps);
}

std::unique_ptr<World> build_world(const Scenario& s, const RunOptions& opt, std::string& error) {
  auto w = std::make_unique<World>();
  w->clock.set_cpu_timed(opt.cpu_timed_clock);
  if (!build_map(*w, s, error)) return nullptr;
  const double extent_n = w->map.rows * w->map.meta.cell_m, extent_e = w->map.cols * w->map.meta.cell_m;
  build_leader(*w, s);
  try {
    build_ocean_and_sensors(*w, s, extent_n, extent_e);
  } catch (const std::exception& e) {
    error = s.file + ": " + e.what();
    return nullptr;
  }
  build_follower_side(*w, s, opt);
  w->config = firmware_config(s, extent_n, extent_e);
  if (!build_firmware(*w, s, opt, error)) return nullptr;
  return w;
}

}  // namespace rdv::sil::run
