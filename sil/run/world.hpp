// sil/run/world.hpp — the simulated world of one mission run, built from a scenario: the map and
// its truth coast; the leader's pattern, phased so that it is at its first corner at the
// rendezvous time, and the rendezvous point; the ocean truth (currents, the forecast sampled from
// them, obstacles); the follower; the simulated sensors and the modem channel; the fault
// decorators between them and the firmware; the firmware app with its configuration; and the
// leader's end of the acoustic link.
// Owns: every object the lockstep loop (sil/run/runner.cpp) moves or reads, and the order they
// are made in. Never: steps time, draws a random number itself (each component seeds its own
// stream from the scenario's seed), or writes a file but through its RunLog (log.txt,
// events.jsonl).
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "firmware/app/vehicle_app.hpp"
#include "firmware/comms/authenticator.hpp"
#include "firmware/comms/link.hpp"
#include "firmware/world/coast_map.hpp"
#include "sil/maps/map_loader.hpp"
#include "firmware/world/current_field.hpp"
#include "sil/ocean/currents_forecast.hpp"
#include "sil/ocean/currents_grid.hpp"
#include "sil/ocean/currents_truth.hpp"
#include "sil/ocean/obstacles_truth.hpp"
#include "sil/run/run_log.hpp"
#include "sil/run/runner.hpp"
#include "sil/run/scenario.hpp"
#include "sil/run/vehicle_link.hpp"
#include "sil/sim/faults.hpp"
#include "sil/sim/modem_channel.hpp"
#include "sil/sim/sil_hal.hpp"
#include "sil/sim/sim_clock.hpp"
#include "sil/sim/vehicles.hpp"

namespace rdv::sil::run {

inline constexpr std::uint8_t kFollowerId = 1;
inline constexpr std::uint8_t kLeaderId = 2;

// Heap-allocated (build_world): the firmware app alone is ~1 MB.
struct World {
  sim::SimClock clock;
  maps::LoadedMap map;
  std::unique_ptr<world::CoastMap> truth_coast = std::make_unique<world::CoastMap>();
  std::unique_ptr<LambVortexField> currents;  // null: no currents
  ForecastGrid forecast;  // what the firmware is given (the truth sampled, or a forecast with error)
  // The forecast as given, never corrected: what the firmware would believe without HADCP. And
  // the forecast's error as measured over the volume when it was made (-1: no currents).
  std::unique_ptr<world::CurrentField> forecast_only = std::make_unique<world::CurrentField>();
  double forecast_volume_rms_mps = -1.0;
  double forecast_amplitude = 0.0;  // the calibrated perturbation (0: the truth sampled)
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
  // What the follower holds until the autopilot has a setpoint: its start heading, the planner's
  // speed and the start depth (time_us is set each frame).
  hal::AutopilotSetpoint hold_setpoint;
  sim::SilMissionData data;
  std::unique_ptr<RunLog> log;
  app::AppConfig config;                 // what the firmware was initialised with
  std::unique_ptr<app::VehicleApp> app;  // null when the firmware runs in a vehicle program
  std::unique_ptr<AppView> app_view;
  std::unique_ptr<RemoteVehicle> remote;  // `rdv-sim run --vehicle` (vehicle_link.hpp)
  const VehicleView* vehicle = nullptr;   // what the recorder and the summary read: one of the two
  std::unique_ptr<comms::Link> leader_link;
  comms::SipHashAuthenticator follower_auth, leader_auth;
  // The first request: its point (given, or where the leader will be) and rendezvous time.
  std::array<double, 3> rendezvous_point{};
  double tr_abs_s = 0.0;

  // The truth current (zero without currents) at the field's present time.
  Eigen::Vector3d current_at(double north_m, double east_m, double depth_m) const;
};

// Builds the world of `s`: logs go to opt.out_dir (quiet: not on stdout), the firmware's init runs
// under opt.fp_traps, or in the vehicle program of opt.vehicle.command. On a setup error: nullptr
// and `error` ("<scenario file>: <what>"; a vehicle program's failure starts with
// kVehicleFaultPrefix).
inline constexpr const char* kVehicleFaultPrefix = "vehicle fault";
std::unique_ptr<World> build_world(const Scenario& s, const RunOptions& opt, std::string& error);

// The parts of the world that the scenario's load-time check (sil/run/scenario_check.hpp) needs
// as well, made by the same code for the run and for the check: what is checked is what flies.
// The map file (or the open-water raster) and its truth coast field. On failure: false with
// `field` ("map.file" or "map") and `reason`.
bool load_world_map(const Scenario& s, maps::LoadedMap& map, world::CoastMap& coast, std::string& field,
                    std::string& reason);
// The leader's pattern, phased so that the leader is at its first corner at mission time tr_abs_s.
sim::LeaderParams phased_leader(const Scenario& s, double tr_abs_s);
// The first request's point: the scenario's, or where `leader` is at tr_abs_s.
std::array<double, 3> first_rendezvous_point(const Scenario& s, const sim::Leader& leader, double tr_abs_s);
// The scenario's obstacle groups, placed between the start and `point` in the volume (the map's
// extent, depth 0 .. depth_max_m).
std::vector<ObstacleTruthParams> obstacle_groups(const Scenario& s, const std::array<double, 3>& point, double extent_n,
                                                 double extent_e);
// Draws the groups in order; a group that cannot be placed throws ScenarioError("obstacles[i]", why).
std::unique_ptr<ObstacleTruth> place_obstacles(const std::vector<ObstacleTruthParams>& groups);

}  // namespace rdv::sil::run
