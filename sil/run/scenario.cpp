#include "sil/run/scenario.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "firmware/comms/siphash.hpp"
#include "firmware/core/fmath.hpp"
#include "firmware/core/rng.hpp"
#include "sil/common/format.hpp"
#include "sil/maps/map_loader.hpp"
#include "sil/run/json_fields.hpp"
#include "sil/run/scenario_check.hpp"

namespace rdv::sil::run {
namespace {

// Why a key text is not a key, in words that say what to fix (empty: it is one).
std::string key_problem(const std::string& hex) {
  std::size_t at = 0;
  const comms::KeyTextProblem p = comms::check_key_text(hex.c_str(), hex.size(), at);
  switch (p) {
    case comms::KeyTextProblem::None: return "";
    case comms::KeyTextProblem::Missing: return "is empty: a key is 32 hexadecimal digits (128 bits)";
    case comms::KeyTextProblem::WrongLength:
      return "has " + std::to_string(hex.size()) + " characters: a key is exactly 32 hexadecimal digits (128 bits)";
    case comms::KeyTextProblem::NotHex:
      return "character " + std::to_string(at + 1) + " ('" + std::string(1, hex[at]) +
             "') is not a hexadecimal digit: a key is 32 of 0-9, a-f";
    case comms::KeyTextProblem::AllZero: return "is all zero, the unset key: use a random one";
  }
  return "is not a key";
}

// A key file named by the scenario: as given, beside the scenario file, or in the source tree.
std::string read_key_file(const std::string& file, const std::string& scenario_file) {
  namespace fs = std::filesystem;
  std::string path = file;
  if (!fs::path(file).is_absolute() && !fs::exists(file)) {
    const fs::path beside = fs::path(scenario_file).parent_path() / file;
    const fs::path tree = fs::path(maps::default_data_dir()).parent_path().parent_path() / file;
    path = fs::exists(beside) ? beside.string() : fs::exists(tree) ? tree.string() : file;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError("modem.link_key_file", "cannot read the key file '" + file + "'");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (text.size() > 4096) throw ScenarioError("modem.link_key_file", "'" + file + "' is not a key file (over 4 KiB)");
  std::size_t n = 0;
  const char* key = comms::trim_key_text(text.data(), text.size(), n);
  const std::string hex(key, n);
  if (const std::string why = key_problem(hex); !why.empty())
    throw ScenarioError("modem.link_key_file", "the key in '" + path + "' " + why);
  return hex;
}

constexpr double kBig = 1e9;
constexpr double kDeg = fm::kPi / 180.0;

std::array<double, 3> vec3(Fields& f, const std::string& key, double hi) {
  const std::vector<double> v = f.numbers(key, 3, -kBig, hi);
  return {v[0], v[1], v[2]};
}

void read_currents(Fields f, Scenario& s) {
  VortexFieldParams& c = s.currents;
  s.currents_enabled = f.boolean("enabled", true);
  c.vortex_count = f.integer("vortices", c.vortex_count, 0, 1000);
  c.peak_speed_mps = f.number("peak_speed_mps", c.peak_speed_mps, 0.0, 5.0);
  c.radius_min_m = f.number("radius_min_m", c.radius_min_m, 1.0, 1e5);
  c.radius_max_m = f.number("radius_max_m", c.radius_max_m, c.radius_min_m, 1e5);
  c.layer_noise = f.number("layer_noise", c.layer_noise, 0.0, 5.0);
  c.layers = f.integer("layers", c.layers, 1, 10);
  c.gamma = f.number("gamma", c.gamma, 0.0, 1.0);
  c.update_period_s = f.number("update_period_s", c.update_period_s, 0.1, 3600.0);
  c.time_noise = f.number("time_noise", c.time_noise, 0.0, 5.0);
  c.update_rate = f.number("update_rate", c.update_rate, 0.0, 1.0);
  s.forecast_spacing_m = f.number("forecast_spacing_m", 0.0, 0.0, 1e5);
  // The forecast's error against the truth (docs/ocean-currents.md "A forecast with error"):
  // 0 = the truth sampled at t = 0. Meaningless without a current to be wrong about: there the
  // default is 0 and another value is refused.
  const bool flowing = s.currents_enabled && c.vortex_count > 0;
  s.forecast_error_rms_mps = f.number("forecast_error_rms_mps", flowing ? s.forecast_error_rms_mps : 0.0, 0.0, 1.0);
  if (!flowing && s.forecast_error_rms_mps > 0.0)
    throw ScenarioError("currents.forecast_error_rms_mps", "needs a current field (currents.enabled and vortices > 0)");
  c.seed = f.seed("seed", splitmix64(s.seed ^ 0xC0FFEEu));
  f.finish();
}

ObstacleTruthParams read_obstacle_group(Fields f, const Scenario& s, std::size_t index) {
  ObstacleTruthParams p;
  const std::string kind = f.choice("kind", "quasi_static", {"quasi_static", "moving", "dynamic"});
  p.kind = kind == "moving"    ? ObstacleKind::Moving
           : kind == "dynamic" ? ObstacleKind::Dynamic
                               : ObstacleKind::QuasiStatic;
  p.count = f.integer("count", p.count, 0, 64);
  p.radius_min_m = f.number("radius_min_m", p.radius_min_m, 0.1, 1000.0);
  p.radius_max_m = f.number("radius_max_m", p.radius_max_m, p.radius_min_m, 1000.0);
  const std::string placement = f.choice("placement", "along_leg", {"along_leg", "uniform"});
  p.placement = placement == "uniform" ? ObstaclePlacement::UniformVolume : ObstaclePlacement::AlongLeg;
  p.lateral_sigma_m = f.number("lateral_sigma_m", p.lateral_sigma_m, 0.0, 1e5);
  p.depth_sigma_m = f.number("depth_sigma_m", p.depth_sigma_m, 0.0, 1e4);
  p.keep_clear_m = f.number("keep_clear_m", p.keep_clear_m, 0.0, 1e4);
  p.sigma0_max_m = f.number("sigma0_max_m", p.sigma0_max_m, 0.0, 100.0);
  p.sigma_rate_mps = f.number("sigma_rate_mps", p.sigma_rate_mps, 0.0, 10.0);
  p.step_period_s = f.number("step_period_s", p.step_period_s, 0.1, 3600.0);
  p.step_min_m = f.number("step_min_m", p.step_min_m, 0.0, 100.0);
  p.step_max_m = f.number("step_max_m", p.step_max_m, p.step_min_m, 100.0);
  // The self-propulsion, the current drift and the radius update are the dynamic kind's (Eq. 18):
  // read (and resolved) for it only; given to another kind they would be ignored, so they are refused.
  if (p.kind == ObstacleKind::Dynamic) {
    p.speed_min_mps = f.number("speed_min_mps", p.speed_min_mps, 0.0, 5.0);
    p.speed_max_mps = f.number("speed_max_mps", p.speed_max_mps, p.speed_min_mps, 5.0);
    p.drift_gain = f.number("drift_gain", p.drift_gain, 0.0, 5.0);
    p.drift_sigma_per_m = f.number("drift_sigma_per_m", p.drift_sigma_per_m, 0.0, 1.0);  // B1-B3
  } else {
    for (const char* key : {"speed_min_mps", "speed_max_mps", "drift_gain", "drift_sigma_per_m"})
      if (f.has(key))
        throw ScenarioError(f.path() + "." + key, "applies to kind \"dynamic\" only (this group is \"" + kind + "\")");
  }
  p.seed = f.seed("seed", splitmix64(s.seed ^ (0x0B5700u + index)));
  f.finish();
  return p;
}

// The firmware's obstacle tracker: whether it forecasts tracks with its current belief (Eq. 18 on
// the vehicle), by default exactly when a group drifts with the water.
void read_tracker(Fields f, Scenario& s) {
  bool drifting = false;
  for (const ObstacleTruthParams& g : s.obstacles) drifting = drifting || drifts_with_water(g);
  world::ObstacleTrackerConfig& t = s.firmware.tracker;
  t.drift_with_current = f.boolean("drift_with_current", drifting);
  // The velocity prior (docs/ocean-obstacles.md "Velocity prior"), for an ablation: 1 m/s is the
  // tracker before it.
  t.initial_velocity_sigma_mps =
      static_cast<float>(f.number("initial_velocity_sigma_mps", t.initial_velocity_sigma_mps, 0.01, 10.0));
  f.finish();
}

void read_planner(Fields f, Scenario& s) {
  plan::PlannerConfig& p = s.firmware.planner;
  s.algorithm = f.choice("algorithm", s.algorithm, {"pso", "bbo", "de", "fa"});
  p.optimizer.population = static_cast<std::uint16_t>(f.integer("population", p.optimizer.population, 8, 100));
  p.optimizer.iterations = static_cast<std::uint16_t>(f.integer("iterations", p.optimizer.iterations, 1, 1000));
  s.firmware.mission.plan_iterations = p.optimizer.iterations;
  s.firmware.mission.replan_iterations =
      static_cast<std::uint16_t>(f.integer("replan_iterations", s.firmware.mission.replan_iterations, 1, 1000));
  p.control_points = static_cast<std::uint8_t>(
      f.integer("control_points", p.control_points, 3, static_cast<int>(cap::kMaxControlPoints)));
  p.route = f.boolean("route", p.route);
  p.route_obstacles = f.boolean("route_obstacles", p.route_obstacles);
  p.route_fit = f.boolean("route_fit", p.route_fit);
  s.firmware.mission.horizon = f.boolean("horizon", s.firmware.mission.horizon);
  p.max_control_points = static_cast<std::uint8_t>(
      f.integer("max_control_points", p.max_control_points, 3, static_cast<int>(cap::kMaxControlPoints)));
  p.samples = static_cast<std::uint16_t>(f.integer("samples", p.samples, 8, 128));
  p.evaluations_per_slice = static_cast<std::uint32_t>(
      f.integer("evaluations_per_slice", static_cast<int>(p.evaluations_per_slice), 1, 100000));
  p.optimizer.seed = f.seed("seed", splitmix64(s.seed ^ 0x91A7u));
  s.firmware.mission.replan_min_interval_s =
      static_cast<float>(f.number("replan_min_interval_s", s.firmware.mission.replan_min_interval_s, 0.0, 3600.0));
  s.firmware.current_significance_mps =
      static_cast<float>(f.number("current_significance_mps", s.firmware.current_significance_mps, 0.001, 10.0));
  Fields w = f.object("weights");
  plan::CostWeights& cw = p.weights;
  cw.coast_margin_m = static_cast<float>(w.number("coast_margin_m", cw.coast_margin_m, 0.1, 1000.0));
  cw.obstacle_margin_m = static_cast<float>(w.number("obstacle_margin_m", cw.obstacle_margin_m, 0.0, 1000.0));
  cw.b_collision = static_cast<float>(w.number("b_collision", cw.b_collision, 0.0, 1e9));
  cw.b_time_window = static_cast<float>(w.number("b_time_window", cw.b_time_window, 0.0, 1e9));
  w.finish();
  f.finish();
}

void read_limits(Fields f, Scenario& s) {
  plan::VehicleLimits& l = s.firmware.planner.limits;
  l.speed_mps = static_cast<float>(f.number("speed_mps", l.speed_mps, 0.1, 10.0));
  l.u_max_mps = static_cast<float>(f.number("u_max_mps", l.u_max_mps, 0.1, 20.0));
  l.v_max_mps = static_cast<float>(f.number("v_max_mps", l.v_max_mps, 0.01, 20.0));
  l.theta_max_rad = static_cast<float>(f.number("theta_max_deg", l.theta_max_rad / kDeg, 1.0, 89.0) * kDeg);
  l.r_max_radps = static_cast<float>(f.number("r_max_dps", l.r_max_radps / kDeg, 0.1, 180.0) * kDeg);
  f.finish();
}

// The sensors' objects: "sonar", "hadcp" and "navigation" (docs/scenarios.md).
void read_sensors(Fields& top, Scenario& s) {
  Fields so = top.object("sonar");
  s.sonar.rate_hz = so.number("rate_hz", s.sonar.rate_hz, 0.1, 50.0);
  s.sonar.horizontal_fov_deg = so.number("fov_deg", s.sonar.horizontal_fov_deg, 1.0, 360.0);
  s.sonar.max_range_m = so.number("max_range_m", s.sonar.max_range_m, 1.0, 1000.0);
  s.sonar.p_detect = so.number("p_detect", s.sonar.p_detect, 0.0, 1.0);
  s.sonar.range_sigma_m = so.number("range_sigma_m", s.sonar.range_sigma_m, 0.0, 100.0);
  s.sonar.bearing_sigma_deg = so.number("bearing_sigma_deg", s.sonar.bearing_sigma_deg, 0.0, 90.0);
  s.sonar.false_contacts_per_ping = so.number("false_contacts_per_ping", s.sonar.false_contacts_per_ping, 0.0, 32.0);
  s.sonar.occlusion = so.boolean("occlusion", s.sonar.occlusion);
  s.sonar.coast_returns = so.boolean("coast_returns", s.sonar.coast_returns);
  s.sonar.radius_from_extent = so.boolean("radius_from_extent", s.sonar.radius_from_extent);
  s.sonar.range_size_detection = so.boolean("range_size_detection", s.sonar.range_size_detection);
  s.sonar.beam_width_deg = so.number("beam_width_deg", s.sonar.beam_width_deg, 0.1, 30.0);
  s.sonar.r50_m = so.number("r50_m", s.sonar.r50_m, 1.0, 10000.0);
  s.sonar.coast_p_detect = so.number("coast_p_detect", s.sonar.coast_p_detect, 0.0, 1.0);
  so.finish();

  Fields ha = top.object("hadcp");
  s.hadcp.ping_period_s = ha.number("ping_period_s", s.hadcp.ping_period_s, 0.1, 3600.0);
  s.hadcp.cell_count = ha.integer("cell_count", s.hadcp.cell_count, 1, 32);
  s.hadcp.cell_m = ha.number("cell_m", s.hadcp.cell_m, 0.1, 50.0);
  s.hadcp.noise_fraction = ha.number("noise_fraction", s.hadcp.noise_fraction, 0.0, 1.0);
  s.hadcp.noise_floor_mps = ha.number("noise_floor_mps", s.hadcp.noise_floor_mps, 0.0, 1.0);
  s.hadcp.heading_sigma_deg = ha.number("heading_sigma_deg", s.hadcp.heading_sigma_deg, 0.0, 30.0);
  ha.finish();

  Fields na = top.object("navigation");
  s.navigation.position_sigma_m = na.number("position_sigma_m", s.navigation.position_sigma_m, 0.0, 1000.0);
  s.navigation.position_bound_m = na.number("position_bound_m", s.navigation.position_bound_m, 0.0, 1000.0);
  s.navigation.correlation_time_s = na.number("correlation_time_s", s.navigation.correlation_time_s, 1.0, 1e6);
  na.finish();
}

sim::FaultWindow window(Fields& f, const std::string& key, const sim::FaultWindow& def) {
  const std::vector<double> v = f.numbers_or(key, {def.start_s, def.duration_s}, -1.0, 1e6);
  if (v.size() != 2)
    throw ScenarioError(f.path().empty() ? key : f.path() + "." + key, "must be [start_s, duration_s]");
  return sim::FaultWindow{v[0], v[1]};
}

// The "faults" object (docs/reliability.md, "Fault injection"). Defaults are the current values,
// so the CLI's --fault items override a scenario's faults one field at a time.
void read_faults(Fields f, sim::FaultParams& p) {
  p.modem_loss = f.number("modem_loss", p.modem_loss, 0.0, 0.95);
  p.burst_rate = f.number("burst_rate", p.burst_rate, 0.0, 1.0);
  p.burst_mean_frames = f.number("burst_mean_frames", p.burst_mean_frames, 1.0, 1000.0);
  p.corrupt_probability = f.number("corrupt_probability", p.corrupt_probability, 0.0, 1.0);
  p.forged_period_s = f.number("forged_period_s", p.forged_period_s, 0.0, 86400.0);
  p.replay_period_s = f.number("replay_period_s", p.replay_period_s, 0.0, 86400.0);
  p.attack_start_s = f.number("attack_start_s", p.attack_start_s, 0.0, 86400.0);
  p.leader_silent_s = f.number("leader_silent_s", p.leader_silent_s, -1.0, 86400.0);
  p.hadcp_dropout = window(f, "hadcp_dropout", p.hadcp_dropout);
  p.sonar_dropout = window(f, "sonar_dropout", p.sonar_dropout);
  p.nan_probability = f.number("nan_probability", p.nan_probability, 0.0, 1.0);
  p.nav_jump_time_s = f.number("nav_jump_time_s", p.nav_jump_time_s, -1.0, 86400.0);
  const std::vector<double> jump = f.numbers_or("nav_jump_m", {p.nav_jump_m[0], p.nav_jump_m[1]}, -1e4, 1e4);
  if (jump.size() != 2)
    throw ScenarioError(f.path().empty() ? "nav_jump_m" : f.path() + ".nav_jump_m", "must be [north_m, east_m]");
  p.nav_jump_m = {jump[0], jump[1]};
  p.nav_jump_duration_s = f.number("nav_jump_duration_s", p.nav_jump_duration_s, -1.0, 86400.0);
  p.planner_budget_scale = f.number("planner_budget_scale", p.planner_budget_scale, 0.01, 1.0);
  p.host_stall_s = f.number("host_stall_s", p.host_stall_s, -1.0, 86400.0);
  p.host_stall_wall_s = f.number("host_stall_wall_s", p.host_stall_wall_s, 0.001, 86400.0);
  f.finish();
}

// A scenario may start from another: {"base": "../scenario4.json", ...} is the base file with
// this file's fields merged over it (RFC 7386 JSON merge patch). Paths are relative to the file
// that names them; bases may chain, at most kMaxBaseDepth deep.
constexpr int kMaxBaseDepth = 4;
bool resolve_base(nlohmann::json& j, const std::string& path, int depth, std::string& error) {
  if (!j.is_object() || !j.contains("base")) return true;
  if (!j["base"].is_string()) {
    error = path + ": base: must be a string (the path of the base scenario)";
    return false;
  }
  if (depth >= kMaxBaseDepth) {
    error = path + ": base: more than " + std::to_string(kMaxBaseDepth) + " levels of base scenarios (a cycle?)";
    return false;
  }
  std::filesystem::path base = j["base"].get<std::string>();
  if (base.is_relative()) base = std::filesystem::path(path).parent_path() / base;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(base, ec)) {  // never a FIFO, a device or a directory (it could block)
    error = path + ": base: cannot open " + base.string() + " (not a regular file)";
    return false;
  }
  std::ifstream in(base, std::ios::binary);
  if (!in) {
    error = path + ": base: cannot open " + base.string();
    return false;
  }
  nlohmann::json b;
  try {
    b = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    error = base.string() + ": not valid JSON: " + e.what();
    return false;
  }
  if (!b.is_object()) {
    error = base.string() + ": the scenario must be a JSON object";
    return false;
  }
  if (!resolve_base(b, base.string(), depth + 1, error)) return false;
  j.erase("base");
  b.merge_patch(j);
  j = std::move(b);
  return true;
}

}  // namespace

bool apply_fault_options(Scenario& s, const std::vector<std::string>& items, std::string& error) {
  nlohmann::json j = nlohmann::json::object();
  for (const std::string& item : items) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0) {
      error = "--fault " + item + ": expected KEY=VALUE (for example modem_loss=0.6)";
      return false;
    }
    const std::string key = item.substr(0, eq);
    try {
      j[key] = nlohmann::json::parse(item.substr(eq + 1));
    } catch (const nlohmann::json::exception&) {
      error = "--fault " + key + ": the value is not a number or a JSON array: " + item.substr(eq + 1);
      return false;
    }
  }
  try {
    read_faults(Fields(j, "--fault"), s.faults);
  } catch (const ScenarioError& e) {
    error = e.field_path + ": " + e.why;
    return false;
  }
  return true;
}

bool drifts_with_water(const ObstacleTruthParams& g) {
  return g.kind == ObstacleKind::Dynamic && g.count > 0 && g.drift_gain > 0.0;
}

bool set_algorithm(Scenario& s, const std::string& name) {
  using plan::Algorithm;
  if (name == "pso")
    s.firmware.planner.optimizer.algorithm = Algorithm::Pso;
  else if (name == "bbo")
    s.firmware.planner.optimizer.algorithm = Algorithm::Bbo;
  else if (name == "de")
    s.firmware.planner.optimizer.algorithm = Algorithm::De;
  else if (name == "fa")
    s.firmware.planner.optimizer.algorithm = Algorithm::Fa;
  else
    return false;
  s.algorithm = name;
  // BBO keeps 40 and makes 40 by migration at the paper's 100; scale for smaller populations.
  const std::uint16_t pop = s.firmware.planner.optimizer.population;
  s.firmware.planner.optimizer.bbo.keep = static_cast<std::uint16_t>(pop * 2 / 5);
  s.firmware.planner.optimizer.bbo.new_from_migration = static_cast<std::uint16_t>(pop * 2 / 5);
  return true;
}

void reseed(Scenario& s, std::uint64_t seed) {
  s.seed = seed;
  s.currents.seed = splitmix64(seed ^ 0xC0FFEEu);
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) s.obstacles[i].seed = splitmix64(seed ^ (0x0B5700u + i));
  s.firmware.planner.optimizer.seed = splitmix64(seed ^ 0x91A7u);
}

LoadResult load_scenario(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    LoadResult out;
    out.error = path + ": cannot open the file";
    return out;
  }
  std::ostringstream text;
  text << in.rdbuf();
  return load_scenario_text(text.str(), path);
}

LoadResult load_scenario_text(const std::string& text, const std::string& path) {
  LoadResult out;
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    out.error = path + ": not valid JSON (byte " + std::to_string(e.byte) + "): " + e.what();
    return out;
  } catch (const nlohmann::json::exception& e) {  // e.g. out_of_range 406: a number overflows double
    out.error = path + ": not valid JSON: " + e.what();
    return out;
  }
  if (!resolve_base(j, path, 0, out.error)) return out;
  try {
    Scenario s;
    s.file = path;
    nlohmann::json resolved = nlohmann::json::object();
    Fields top(j, "", &resolved);
    s.name = top.text("name", std::filesystem::path(path).stem().string());
    s.description = top.text("description", "");
    s.instance_key = top.text("instance_key", "");
    s.seed = top.seed("seed", 1);
    s.duration_s = top.number("duration_s", s.duration_s, 1.0, 86400.0);
    s.depth_max_m = top.number("depth_max_m", s.depth_max_m, 1.0, 1000.0);

    Fields m = top.object("map");
    s.map.open_water = m.boolean("open_water", false);
    s.map.file = m.text("file", s.map.open_water ? "" : "sil/data/maps/no_oygarden_skerries.pgm");
    s.map.size_north_m = m.number("size_north_m", s.map.size_north_m, 10.0, 1e6);
    s.map.size_east_m = m.number("size_east_m", s.map.size_east_m, 10.0, 1e6);
    s.map.cell_m = m.number("cell_m", s.map.cell_m, 0.1, 1e4);
    m.finish();

    read_currents(top.object("currents"), s);
    std::size_t gi = 0;
    for (Fields g : top.objects("obstacles")) s.obstacles.push_back(read_obstacle_group(std::move(g), s, gi++));
    read_tracker(top.object("tracker"), s);  // after the obstacles: its default depends on them

    Fields fo = top.object("follower");
    s.follower.start = fo.has("start") ? vec3(fo, "start", kBig) : s.follower.start;
    fo.record("start", s.follower.start);
    s.follower.heading_deg = fo.number("heading_deg", 0.0, -360.0, 360.0);
    s.follower.loiter_radius_m = fo.number("loiter_radius_m", s.follower.loiter_radius_m, 5.0, 5000.0);
    s.follower.evade_distance_m = fo.number("evade_distance_m", s.follower.evade_distance_m, -1.0, 5000.0);
    fo.finish();

    Fields le = top.object("leader");
    s.leader.centre_north_m = le.number("centre_north_m", s.leader.centre_north_m, -kBig, kBig);
    s.leader.centre_east_m = le.number("centre_east_m", s.leader.centre_east_m, -kBig, kBig);
    s.leader.length_m = le.number("length_m", s.leader.length_m, 1.0, 1e5);
    s.leader.width_m = le.number("width_m", s.leader.width_m, 1.0, 1e5);
    s.leader.course_deg = le.number("course_deg", s.leader.course_deg, -360.0, 360.0);
    s.leader.speed_mps = le.number("speed_mps", s.leader.speed_mps, 0.1, 10.0);
    s.leader.depth_m = le.number("depth_m", s.leader.depth_m, 0.0, 1000.0);
    le.finish();

    Fields r = top.object("rendezvous");
    s.rendezvous.request_time_s = r.number("request_time_s", s.rendezvous.request_time_s, 0.0, 86400.0);
    s.rendezvous.tr_s = r.number("tr_s", s.rendezvous.tr_s, -86400.0, 86400.0);
    s.rendezvous.eps_s = r.number("eps_s", s.rendezvous.eps_s, 1.0, 2047.0);
    if (r.has("point")) s.rendezvous.point = vec3(r, "point", kBig);
    s.rendezvous.status_period_s = r.number("status_period_s", s.rendezvous.status_period_s, 1.0, 86400.0);
    s.rendezvous.new_request_time_s = r.number("new_request_time_s", -1.0, -1.0, 86400.0);
    if (s.rendezvous.new_request_time_s >= 0.0 && s.rendezvous.new_request_time_s < s.rendezvous.request_time_s)
      throw ScenarioError(r.path() + ".new_request_time_s",  // the leader moves a rendezvous it has asked for
                          "must not be before request_time_s (" + fixed(s.rendezvous.request_time_s, 1) + " s)");
    if (r.has("new_point")) s.rendezvous.new_point = vec3(r, "new_point", kBig);
    r.record("new_point", s.rendezvous.new_point);
    s.rendezvous.new_tr_s = r.number("new_tr_s", 0.0, -86400.0, 86400.0);
    r.finish();

    read_sensors(top, s);

    Fields mo = top.object("modem");
    s.modem.bitrate_bps = mo.number("bitrate_bps", s.modem.bitrate_bps, 1.0, 1e6);
    s.modem.range_sigma_m = mo.number("range_sigma_m", s.modem.range_sigma_m, 1.0, 1e6);
    s.modem.max_range_m = mo.number("max_range_m", s.modem.max_range_m, 1.0, 1e6);
    s.modem.extra_loss_probability = mo.number("extra_loss", s.modem.extra_loss_probability, 0.0, 0.99);
    s.modem.p_good_to_bad = mo.number("burst_p_good_to_bad", s.modem.p_good_to_bad, 0.0, 1.0);
    s.modem.p_bad_to_good = mo.number("burst_p_bad_to_good", s.modem.p_bad_to_good, 0.0, 1.0);
    s.modem.loss_in_bad = mo.number("burst_loss", s.modem.loss_in_bad, 0.0, 1.0);
    s.modem.bit_error_rate = mo.number("bit_error_rate", s.modem.bit_error_rate, 0.0, 0.1);
    s.firmware.link.retry_interval_us =
        static_cast<hal::TimeUs>(mo.number("retry_interval_s", 20.0, 1.0, 3600.0) * 1e6);
    s.firmware.link.max_retries =
        static_cast<std::uint8_t>(mo.integer("max_retries", s.firmware.link.max_retries, 0, 255));
    // Keys are configuration, never in source: the pre-shared key comes from a key file the
    // scenario names (the shipped ones: scenarios/keys/), or inline (tests).
    // Fail closed (docs/security.md): a scenario that names no key gets scenario 4's key file;
    // only insecure_no_key flies without one (development only, loud in the log).
    s.link_key_hex = mo.text("link_key", "");
    s.insecure_no_key = mo.boolean("insecure_no_key", false);
    if (s.insecure_no_key && (!s.link_key_hex.empty() || mo.has("link_key_file")))
      throw ScenarioError("modem.insecure_no_key", "flies with no key: give it without link_key and link_key_file");
    const bool default_key = s.link_key_hex.empty() && !s.insecure_no_key;
    const std::string key_file = mo.text("link_key_file", default_key ? "scenarios/keys/dev-link.key" : "");
    if (!s.link_key_hex.empty() && !key_file.empty())
      throw ScenarioError("modem.link_key_file", "give link_key or link_key_file, not both");
    if (!key_file.empty()) s.link_key_hex = read_key_file(key_file, s.file);
    if (const std::string why = key_problem(s.link_key_hex); !s.link_key_hex.empty() && !why.empty())
      throw ScenarioError("modem.link_key", "the key " + why);
    mo.finish();

    read_planner(top.object("planner"), s);
    read_limits(top.object("limits"), s);
    read_faults(top.object("faults"), s.faults);
    top.finish();

    if (!set_algorithm(s, s.algorithm)) throw ScenarioError("planner.algorithm", "unknown");
    // The world's rules (sil/run/scenario_check.hpp): a scenario that cannot be flown is refused here.
    resolved["rendezvous"]["point"] = check_world(s, out.warnings);
    out.resolved_json = resolved.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
    out.scenario = std::move(s);
  } catch (const ScenarioError& e) {
    out.error = path + ": " + e.field_path + ": " + e.why;
  }
  return out;
}

}  // namespace rdv::sil::run
