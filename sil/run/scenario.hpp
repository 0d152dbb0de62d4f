// sil/run/scenario.hpp — one SIL scenario, read from a JSON file with every parameter and seed
// (docs/scenarios.md). Strict: an unknown field, a wrong type or a value out of range is an
// error naming the file, the field and the reason (the CLI exits with code 2); so is a scenario
// that cannot be flown in the world it describes (sil/run/scenario_check.hpp). The defaults
// alone make a mission that flies on the default map (scenario 4's geometry).
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "firmware/app/vehicle_app.hpp"
#include "sil/ocean/currents_truth.hpp"
#include "sil/ocean/obstacles_truth.hpp"
#include "sil/sim/faults.hpp"
#include "sil/sim/modem_channel.hpp"
#include "sil/sim/sensors.hpp"
#include "sil/sim/vehicles.hpp"

namespace rdv::sil::run {

struct MapSpec {
  std::string file;         // PGM path (relative to the scenario file or the source tree), or empty
  bool open_water = false;  // no coast: an all-water raster of size_m at cell_m
  double size_north_m = 3500.0, size_east_m = 3500.0, cell_m = 10.0;
};

struct RendezvousSpec {
  double request_time_s = 20.0;                // the leader's first broadcast
  double tr_s = 1800.0;                        // Tr, counted from the first broadcast
  double eps_s = 300.0;                        // Eq. 12 threshold
  std::optional<std::array<double, 3>> point;  // default: where the leader will be at Tr
  double status_period_s = 120.0;              // leader heartbeats (LeaderStatus)
  double new_request_time_s = -1.0;            // < 0: none; else the leader moves the rendezvous then
  std::array<double, 3> new_point{0.0, 0.0, 0.0};
  double new_tr_s = 0.0;
};

// The defaults of the leader and the follower are scenario 4's (scenarios/scenario4.json), so
// that {"name": "x"} flies on the default map: a start in open water and a pattern clear of land.
struct LeaderSpec {
  double centre_north_m = 3000.0, centre_east_m = 900.0;
  double length_m = 400.0, width_m = 200.0, course_deg = 90.0;
  double speed_mps = 1.5, depth_m = 30.0;
};

struct FollowerSpec {
  std::array<double, 3> start{1000.0, 2450.0, 30.0};
  double heading_deg = 0.0;
  double loiter_radius_m = 150.0;
  double evade_distance_m = 60.0;  // firmware MissionConfig::evade_distance_m (docs/mission.md)
  sim::FollowerParams dynamics{};
};

struct Scenario {
  std::string file;  // where it was read from
  std::string name;
  std::string description;
  // Campaigns derive run seeds from this key instead of the file's name when set, so variants of
  // a scenario (the fault files) meet the same instances as the scenario itself.
  std::string instance_key;
  std::uint64_t seed = 1;  // base seed: every component seed is derived from it unless given
  double duration_s = 2400.0;
  double depth_max_m = 200.0;  // operating volume depth (docs/model.md allows 1000 m)
  MapSpec map;
  VortexFieldParams currents;
  bool currents_enabled = true;
  double forecast_spacing_m = 0.0;  // currents.forecast_spacing_m: 0 = default_forecast_grid's own
  // currents.forecast_error_rms_mps: the initial forecast's horizontal RMS error against the truth
  // over the volume (sil/ocean/currents_forecast.hpp); 0 = the truth sampled at t = 0.
  double forecast_error_rms_mps = 0.15;
  std::vector<ObstacleTruthParams> obstacles;
  FollowerSpec follower;
  LeaderSpec leader;
  RendezvousSpec rendezvous;
  sim::SonarParams sonar;
  sim::HadcpParams hadcp;
  sim::NavigationParams navigation;
  sim::ModemChannelParams modem;
  // planner (algorithm, budget), limits, weights, mission, link, tracker (tracker.drift_with_current:
  // forecast obstacles with the current belief; default: the scenario has a group drifts_with_water)
  app::AppConfig firmware;
  std::string algorithm = "de";
  std::string link_key_hex;      // 32 hex digits: the pre-shared SipHash-2-4 key of both vehicles (issue 7)
  bool insecure_no_key = false;  // modem.insecure_no_key: no key, the link unauthenticated (development)
  sim::FaultParams faults;       // injected faults (issue 7; docs/reliability.md); none by default
};

struct LoadResult {
  std::optional<Scenario> scenario;
  std::string error;                  // "<file>: <field>: <reason>"
  std::vector<std::string> warnings;  // "<file>: <field>: <what>": runs, but the firmware must refuse it
  // The scenario as read (`rdv-sim check`): its base chain merged and every field written out,
  // given or default (component seeds derived, the default rendezvous point computed); loaded
  // again it is the same scenario. JSON, indented.
  std::string resolved_json;
};

// Reads the file with the strict reader, then checks it against its world (check_world in
// sil/run/scenario_check.hpp): one of `scenario` or `error`.
LoadResult load_scenario(const std::string& path);
// The same from the file's text; `path` names it in errors and resolves relative map files.
LoadResult load_scenario_text(const std::string& text, const std::string& path);
// Re-derives every component seed from `seed` (the CLI's --seed).
void reseed(Scenario& s, std::uint64_t seed);
bool set_algorithm(Scenario& s, const std::string& name);
// A dynamic group that the water carries (count > 0, drift_gain > 0): such a group makes the
// firmware's drift forecast (tracker.drift_with_current) on by default, and gives the tracker its
// drift_sigma_per_m (firmware_config in sil/run/world.cpp).
bool drifts_with_water(const ObstacleTruthParams& g);
// `rdv-sim run --fault KEY=VALUE`: the same fields as the scenario's "faults" object, read by the
// same strict reader (VALUE is JSON: a number, or an array such as [600,120]). Returns false
// with "--fault KEY: reason" on a bad item.
bool apply_fault_options(Scenario& s, const std::vector<std::string>& items, std::string& error);

}  // namespace rdv::sil::run
