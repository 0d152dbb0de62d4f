// The load-time check of a scenario against its world (sil/run/scenario_check.hpp): each rule
// refuses its case naming the file and the field; a rendezvous point on land only warns; the
// defaults alone ({"name": "x"}) make a mission that loads without a warning; every shipped
// scenario (the paper's four, the fault profiles, the test and campaign files that fly) passes;
// a campaign checks every run seed's obstacle placement; the resolved scenario that `rdv-sim
// check` prints loads again to the same scenario. Loading only: fast (no mission is flown
// here but the minimal one, in the `slow` group MinimalScenarioFlies).
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "firmware/world/coast_map.hpp"
#include "sil/maps/map_loader.hpp"
#include "sil/run/runner.hpp"
#include "sil/run/scenario.hpp"
#include "sil/run/scenario_check.hpp"
#include "sil/run/world.hpp"

#include "tests/support/sil_group.hpp"

using namespace rdv::sil::run;

namespace {

std::string src(const std::string& rel) { return std::string(RDV_SOURCE_DIR) + "/" + rel; }
// Scenarios given as text are named as if they were in tests/sil_mission/data/ (map files and
// bases resolve from there).
const std::string kPath = src("tests/sil_mission/data/inline.json");

LoadResult load(const std::string& text) { return load_scenario_text(text, kPath); }

void check_refused(const std::string& text, const std::string& field, const std::string& why) {
  const LoadResult r = load(text);
  const std::string msg = text + " -> " + (r.scenario ? std::string("loaded") : r.error);
  CHECK_TEXT(!r.scenario.has_value(), msg.c_str());
  CHECK_TEXT(r.error.rfind(kPath + ": " + field + ": ", 0) == 0, msg.c_str());
  CHECK_TEXT(r.error.find(why) != std::string::npos, msg.c_str());
}

void check_loads(const std::string& text) {
  const LoadResult r = load(text);
  CHECK_TEXT(r.scenario.has_value(), (text + " -> " + r.error).c_str());
}

// The first cell centre of the default map whose clearance lies in (lo, hi): a start there is in
// water but inside the planner's coast margin. Found on the map, not written down.
bool coastal_water(double lo, double hi, double& north_m, double& east_m) {
  static rdv::world::CoastMap coast;  // ~1 MB: static, never on the stack
  const auto m = rdv::sil::maps::load_map(rdv::sil::maps::default_map_path());
  if (!m.ok() || coast.init(m.value().view()) != rdv::Status::Ok) return false;
  for (std::uint16_t r = 0; r < coast.rows(); ++r)
    for (std::uint16_t c = 0; c < coast.cols(); ++c) {
      const float d = coast.cell_clearance_m(r, c);
      if (d > lo && d < hi) {
        north_m = coast.cell_north_m(r);
        east_m = coast.cell_east_m(c);
        return true;
      }
    }
  return false;
}

std::string vec(double a, double b, double c) {
  return "[" + std::to_string(a) + ", " + std::to_string(b) + ", " + std::to_string(c) + "]";
}

}  // namespace

TEST_GROUP_BASE(ScenarioDefaults, rdv::test::SilGroup){};

// Every field but `name` has a default, and the defaults make a mission that can be flown on
// the default map (scenario 4's geometry): no refusal and no warning.
TEST(ScenarioDefaults, TheMinimalScenarioLoadsWithoutAWarning) {
  const LoadResult r = load(R"({"name": "x"})");
  CHECK_TEXT(r.scenario.has_value(), r.error.c_str());
  CHECK_TEXT(r.warnings.empty(), r.warnings.empty() ? "" : r.warnings.front().c_str());
  CHECK_FALSE(r.scenario->map.open_water);
  CHECK_FALSE(r.scenario->rendezvous.point.has_value());
}

TEST_GROUP_BASE(ScenarioCheck, rdv::test::SilGroup){};

TEST(ScenarioCheck, FollowerStartOnLandIsRefused) {
  // (500, 500) was the default start: land on the default map.
  check_refused(R"({"follower": {"start": [500, 500, 30]}})", "follower.start", "is on land");
}

TEST(ScenarioCheck, FollowerStartInsideTheCoastMarginIsRefused) {
  double n = 0.0, e = 0.0;
  CHECK_TRUE(coastal_water(5.0, 15.0, n, e));  // water, closer than the 20 m margin
  check_refused(R"({"follower": {"start": )" + vec(n, e, 30) + "}}", "follower.start",
                "inside the planner's coast margin (planner.weights.coast_margin_m 20 m)");
  // The margin is the scenario's planner setting: a smaller one admits the same start.
  check_loads(R"({"follower": {"start": )" + vec(n, e, 30) + R"(}, "planner": {"weights": {"coast_margin_m": 2}}})");
  // In open water the map's edge is the coast.
  check_refused(R"({"map": {"open_water": true}, "follower": {"start": [10, 1000, 30]}})", "follower.start",
                "from the coast or the map's edge");
}

TEST(ScenarioCheck, FollowerStartOutsideTheMapOrTheVolumeIsRefused) {
  check_refused(R"({"follower": {"start": [-10, 1000, 30]}})", "follower.start", "is outside the map");
  check_refused(R"({"follower": {"start": [1000, 3600, 30]}})", "follower.start", "is outside the map");
  check_refused(R"({"follower": {"start": [1000, 2450, 250]}})", "follower.start",
                "depth 250 m is outside the volume (0 .. depth_max_m 200 m)");
  check_refused(R"({"follower": {"start": [1000, 2450, -1]}})", "follower.start", "outside the volume");
}

TEST(ScenarioCheck, LeaderPatternCrossingLandOrLeavingTheMapIsRefused) {
  // A 600 x 300 m rectangle whose western leg (east 500 m) runs over the land at (500, 500).
  check_refused(R"({"leader": {"centre_north_m": 500, "centre_east_m": 650, "length_m": 600, "width_m": 300,
                  "course_deg": 0}})",
                "leader", "crosses land near (500, 500)");
  // The default 400 x 200 m pattern on course 90 reaches 100 m north of its centre: at 3400 m its
  // corners lie on the edge of a 3500 m map, which is out.
  check_refused(R"({"map": {"open_water": true}, "leader": {"centre_north_m": 3400}})", "leader",
                "leaves the map at its corner (3500, 700)");
  check_loads(R"({"map": {"open_water": true}, "leader": {"centre_north_m": 3000}})");
}

TEST(ScenarioCheck, MovedRendezvousOnLandOrOutsideIsRefused) {
  const std::string moved = R"("new_request_time_s": 300, "new_tr_s": 1200, "new_point": )";
  check_refused(R"({"rendezvous": {)" + moved + "[500, 500, 30]}}", "rendezvous.new_point", "is on land");
  check_refused(R"({"rendezvous": {)" + moved + "[1000, 4000, 30]}}", "rendezvous.new_point", "is outside the volume");
  check_loads(R"({"rendezvous": {)" + moved + "[1000, 2450, 30]}}");
}

TEST(ScenarioCheck, RendezvousTimeAtOrBeforeTheRequestIsRefused) {
  check_refused(R"({"rendezvous": {"tr_s": -5}})", "rendezvous.tr_s", "at or before the request");
  check_refused(R"({"rendezvous": {"tr_s": 0}})", "rendezvous.tr_s", "must be > 0 s");
  check_refused(R"({"rendezvous": {"new_request_time_s": 300, "new_point": [1000, 2450, 30]}})", "rendezvous.new_tr_s",
                "at or before the request");  // new_tr_s not given: 0
  check_loads(R"({"rendezvous": {"tr_s": 1}})");
}

TEST(ScenarioCheck, EpsNotPositiveIsRefused) {
  check_refused(R"({"rendezvous": {"eps_s": 0}})", "rendezvous.eps_s", "must be in [1, 2047], got 0");
  check_refused(R"({"rendezvous": {"eps_s": -300}})", "rendezvous.eps_s", "must be in [1, 2047]");
}

TEST(ScenarioCheck, DurationEndingBeforeTheArrivalWindowClosesIsRefused) {
  // Defaults: request 20 s + Tr 1800 s + eps 300 s = 2120 s.
  check_refused(R"({"duration_s": 2119})", "duration_s", "ends before the arrival window closes at Tr + eps = 2120 s");
  check_loads(R"({"duration_s": 2120})");
  check_refused(R"({"duration_s": 2400, "rendezvous": {"new_request_time_s": 600, "new_tr_s": 1600,
                  "new_point": [1000, 2450, 30]}})",
                "duration_s", "2500 s of mission time (new_request_time_s + new_tr_s + eps_s)");
}

TEST(ScenarioCheck, ObstaclesThatCannotBePlacedAreRefused) {
  check_refused(R"({"obstacles": [{"count": 2}, {"count": 3, "keep_clear_m": 5000}]})", "obstacles[1]",
                "could not place obstacle 0");
  check_loads(R"({"obstacles": [{"count": 2}, {"count": 3}]})");
}

TEST(ScenarioCheck, DynamicObstacleFieldsAreCheckedAtLoad) {
  // Eq. 18's fields belong to the dynamic kind: on another kind they would be ignored.
  check_refused(R"({"obstacles": [{"kind": "moving", "count": 1, "drift_sigma_per_m": 0.01}]})",
                "obstacles[0].drift_sigma_per_m", "applies to kind \"dynamic\" only (this group is \"moving\")");
  check_refused(R"({"obstacles": [{"count": 1}, {"kind": "quasi_static", "count": 1, "drift_gain": 1}]})",
                "obstacles[1].drift_gain", "applies to kind \"dynamic\" only");
  check_refused(R"({"obstacles": [{"kind": "moving", "count": 1, "speed_max_mps": 0.3}]})",
                "obstacles[0].speed_max_mps", "applies to kind \"dynamic\" only");
  check_refused(R"({"obstacles": [{"kind": "dynamic", "count": 1, "drift_sigma_per_m": -0.01}]})",
                "obstacles[0].drift_sigma_per_m", "must be in [0, 1]");
  check_refused(R"({"obstacles": [{"kind": "dynamic", "count": 1, "drift_sigma_per_m": 1.5}]})",
                "obstacles[0].drift_sigma_per_m", "must be in [0, 1]");
  check_refused(R"({"obstacles": [{"kind": "dynamic", "count": 1, "drift_sigma_per_m": "big"}]})",
                "obstacles[0].drift_sigma_per_m", "must be a number");
  const LoadResult r = load(
      R"({"obstacles": [{"kind": "dynamic", "count": 2, "speed_max_mps": 0.2, "drift_gain": 1, "drift_sigma_per_m": 0.01}]})");
  CHECK_TEXT(r.scenario.has_value(), r.error.c_str());
  DOUBLES_EQUAL(0.01, r.scenario->obstacles[0].drift_sigma_per_m, 0.0);
  CHECK(r.scenario->obstacles[0].kind == rdv::sil::ObstacleKind::Dynamic);
}

// tracker.drift_with_current reaches the firmware's tracker as loaded: by default on exactly when a
// group drifts with the water (the rule firmware_config had before the switch), else as given.
bool tracker_drifts(const std::string& text, float* drift_sigma_per_m = nullptr) {
  const LoadResult r = load(text);
  CHECK_TEXT(r.scenario.has_value(), (text + " -> " + r.error).c_str());
  std::string error;
  const std::unique_ptr<World> w = build_world(*r.scenario, RunOptions{}, error);
  CHECK_TEXT(w != nullptr && w->app != nullptr, (text + " -> " + error).c_str());
  const rdv::world::ObstacleTrackerConfig& c = w->app->tracker().config();
  CHECK_EQUAL(r.scenario->firmware.tracker.drift_with_current, c.drift_with_current);
  if (drift_sigma_per_m != nullptr) *drift_sigma_per_m = c.drift_sigma_per_m;
  return c.drift_with_current;
}

TEST(ScenarioCheck, TrackerDriftSwitchReachesTheFirmwareTracker) {
  const std::string water = R"("map": {"open_water": true})";
  const std::string drifting =
      R"("obstacles": [{"kind": "dynamic", "count": 2, "speed_max_mps": 0.2, "drift_gain": 1, "drift_sigma_per_m": 0.01}])";
  float sigma = 0.0f;
  CHECK(tracker_drifts("{" + water + ", " + drifting + "}", &sigma));
  DOUBLES_EQUAL(0.01, sigma, 1e-9);
  CHECK(!tracker_drifts("{" + water + "}"));
  CHECK(!tracker_drifts("{" + water + R"(, "obstacles": [{"kind": "dynamic", "count": 2, "drift_gain": 0}]})"));
  CHECK(!tracker_drifts("{" + water + ", " + drifting + R"(, "tracker": {"drift_with_current": false}})"));
  CHECK(tracker_drifts("{" + water + R"(, "tracker": {"drift_with_current": true}})"));
  check_refused(R"({"tracker": {"drift_with_current": 1}})", "tracker.drift_with_current", "must be true or false");
  check_refused(R"({"tracker": {"drift_with_currents": true}})", "tracker.drift_with_currents", "unknown field");
  check_refused(R"({"tracker": true})", "tracker", "must be a JSON object");
}

TEST(ScenarioCheck, RendezvousPointOnLandOnlyWarns) {
  const LoadResult r = load(R"({"rendezvous": {"point": [500, 500, 30]}})");
  CHECK_TEXT(r.scenario.has_value(), r.error.c_str());
  CHECK_EQUAL(1u, r.warnings.size());
  const std::string& w = r.warnings.front();
  CHECK_TEXT(w.rfind(kPath + ": rendezvous.point: (500, 500) is on land", 0) == 0, w.c_str());
  CHECK_TEXT(w.find("must cancel with point_on_land") != std::string::npos, w.c_str());
}

TEST(ScenarioCheck, CampaignRunSeedsAreCheckedForObstaclePlacement) {
  // Along a 100 m leg with no spread, an obstacle of radius 10 .. 45 m (+ 2 sigma0 + 5 m) fits
  // only for small draws: some run seeds place it and some do not.
  const std::string text = R"({"map": {"open_water": true}, "follower": {"start": [1000, 1000, 30]},
      "rendezvous": {"point": [1100, 1000, 30]},
      "obstacles": [{"count": 1, "radius_min_m": 10, "radius_max_m": 45, "keep_clear_m": 5,
                     "lateral_sigma_m": 0, "depth_sigma_m": 0}]})";
  const LoadResult r = load(text);
  CHECK_TEXT(r.scenario.has_value(), r.error.c_str());
  std::vector<std::uint64_t> seeds;
  for (std::uint64_t k = 1; k <= 40; ++k) seeds.push_back(k);
  std::string error;
  CHECK_FALSE(check_obstacle_seeds(*r.scenario, seeds, error));
  CHECK_TEXT(error.rfind(kPath + ": obstacles[0]: ", 0) == 0, error.c_str());
  CHECK_TEXT(error.find("(run seed ") != std::string::npos, error.c_str());
  CHECK_TRUE(check_obstacle_seeds(*r.scenario, {r.scenario->seed}, error));  // its own seed loaded
}

TEST_GROUP_BASE(ShippedScenarios, rdv::test::SilGroup){};

// The paper's four, every fault profile, and the test and campaign files that are flown pass
// the check without a warning (request_on_land.json warns: it is the firmware's point_on_land
// test).
TEST(ShippedScenarios, EveryShippedScenarioPassesTheCheck) {
  std::vector<std::string> files;
  for (const char* dir : {"scenarios", "scenarios/faults"})
    for (const auto& e : std::filesystem::directory_iterator(src(dir)))
      if (e.path().extension() == ".json") files.push_back(e.path().string());
  for (const char* f : {"tests/sil_campaign/tiny.json", "tests/sil_mission/data/modem_loss_30.json"})
    files.push_back(src(f));
  CHECK(files.size() >= 17);
  for (const std::string& f : files) {
    const LoadResult r = load_scenario(f);
    CHECK_TEXT(r.scenario.has_value(), r.error.c_str());
    CHECK_TEXT(r.warnings.empty(), (f + ": " + (r.warnings.empty() ? "" : r.warnings.front())).c_str());
  }
  const LoadResult land = load_scenario(src("tests/sil_mission/data/request_on_land.json"));
  CHECK_TEXT(land.scenario.has_value(), land.error.c_str());
  CHECK_EQUAL(1u, land.warnings.size());
}

TEST_GROUP_BASE(ScenarioForecastError, rdv::test::SilGroup){};

// currents.forecast_error_rms_mps (docs/scenarios.md): 0.15 m/s by default, 0 without currents,
// bounded [0, 1] m/s, and refused where there is no current to be wrong about.
TEST(ScenarioForecastError, DefaultIsFifteenCentimetresPerSecondAndZeroWithoutCurrents) {
  const LoadResult d = load(R"({"name": "x"})");
  CHECK_TEXT(d.scenario.has_value(), d.error.c_str());
  DOUBLES_EQUAL(0.15, d.scenario->forecast_error_rms_mps, 0.0);
  const LoadResult off = load(R"({"name": "x", "currents": {"enabled": false}})");
  CHECK_TEXT(off.scenario.has_value(), off.error.c_str());
  DOUBLES_EQUAL(0.0, off.scenario->forecast_error_rms_mps, 0.0);
  const LoadResult zero = load(R"({"name": "x", "currents": {"forecast_error_rms_mps": 0}})");
  CHECK_TEXT(zero.scenario.has_value(), zero.error.c_str());
  DOUBLES_EQUAL(0.0, zero.scenario->forecast_error_rms_mps, 0.0);
}

TEST(ScenarioForecastError, OutOfRangeOrWithoutCurrentsIsRefusedNamingTheField) {
  const std::string f = "currents.forecast_error_rms_mps";
  check_refused(R"({"currents": {"forecast_error_rms_mps": -0.01}})", f, "must be in [0, 1]");
  check_refused(R"({"currents": {"forecast_error_rms_mps": 1.5}})", f, "must be in [0, 1]");
  check_refused(R"({"currents": {"forecast_error_rms_mps": "0.1"}})", f, "must be a number");
  check_refused(R"({"currents": {"enabled": false, "forecast_error_rms_mps": 0.1}})", f, "needs a current field");
  check_refused(R"({"currents": {"vortices": 0, "forecast_error_rms_mps": 0.1}})", f, "needs a current field");
}

TEST_GROUP_BASE(ResolvedScenario, rdv::test::SilGroup){};

// What `rdv-sim check` prints: the base chain merged and every default written out; loaded
// again it is the same scenario, and resolving it again changes nothing.
TEST(ResolvedScenario, TheResolvedScenarioLoadsToTheSameScenario) {
  const LoadResult a = load_scenario(src("scenarios/faults/sonar_dropout.json"));
  CHECK_TEXT(a.scenario.has_value(), a.error.c_str());
  CHECK(a.resolved_json.find("\"base\"") == std::string::npos);
  CHECK(a.resolved_json.find("\"sonar_dropout\"") != std::string::npos);
  CHECK(a.resolved_json.find("\"point\"") != std::string::npos);  // the default point, as computed
  const LoadResult b = load_scenario_text(a.resolved_json, a.scenario->file);
  CHECK_TEXT(b.scenario.has_value(), b.error.c_str());
  CHECK_EQUAL(a.resolved_json, b.resolved_json);
  const Scenario &x = *a.scenario, &y = *b.scenario;
  CHECK_EQUAL(x.seed, y.seed);
  CHECK_EQUAL(x.currents.seed, y.currents.seed);
  CHECK_EQUAL(x.obstacles.size(), y.obstacles.size());
  CHECK_EQUAL(x.obstacles[1].seed, y.obstacles[1].seed);
  CHECK_EQUAL(x.firmware.planner.optimizer.seed, y.firmware.planner.optimizer.seed);
  CHECK_EQUAL(x.faults.sonar_dropout.start_s, y.faults.sonar_dropout.start_s);
  CHECK_EQUAL(x.link_key_hex, y.link_key_hex);
  CHECK_EQUAL(x.follower.start[1], y.follower.start[1]);
  CHECK_EQUAL(x.firmware.planner.limits.theta_max_rad, y.firmware.planner.limits.theta_max_rad);
}

TEST_GROUP_BASE(MinimalScenarioFlies, rdv::test::SilGroup){};

// {"name": "x"} is a mission: flown, it meets the leader without touching land.
TEST(MinimalScenarioFlies, TheMinimalScenarioMeetsTheLeader) {
  const LoadResult r = load(R"({"name": "x"})");
  CHECK_TEXT(r.scenario.has_value(), r.error.c_str());
  RunOptions o;
  o.quiet = true;
  std::string err;
  const RunSummary s = run_mission(*r.scenario, o, err);
  CHECK_TEXT(s.outcome == "met", (s.outcome + " " + err + " " + s.cancel_reason).c_str());
  CHECK_EQUAL(0, s.collisions);
  CHECK(s.min_coast_clearance_m > 0.0);
}

// Link keys (docs/security.md, "Keys"): from a key file the scenario names, or inline; a bad one
// is refused saying what is wrong with it.
TEST_GROUP_BASE(ScenarioKeys, rdv::test::SilGroup){};

TEST(ScenarioKeys, TheShippedScenariosTakeTheirKeyFromAKeyFile) {
  const LoadResult r = load_scenario(src("scenarios/scenario4.json"));
  CHECK_TEXT(r.scenario.has_value(), r.error.c_str());
  STRCMP_EQUAL("7f3a9c21e4b05d6890a1b2c3d4e5f607", r.scenario->link_key_hex.c_str());
  const LoadResult f = load_scenario(src("scenarios/faults/nan_sensors.json"));  // through its base
  CHECK_TEXT(f.scenario.has_value(), f.error.c_str());
  STRCMP_EQUAL("7f3a9c21e4b05d6890a1b2c3d4e5f607", f.scenario->link_key_hex.c_str());
}

// Fail closed: no key named is scenario 4's key file; only insecure_no_key flies keyless.
TEST(ScenarioKeys, AScenarioNamingNoKeyGetsScenario4sKeyFile) {
  const LoadResult r = load(R"({"name": "x"})");
  CHECK_TEXT(r.scenario.has_value(), r.error.c_str());
  STRCMP_EQUAL("7f3a9c21e4b05d6890a1b2c3d4e5f607", r.scenario->link_key_hex.c_str());
  CHECK_FALSE(r.scenario->insecure_no_key);
  const LoadResult inl = load(R"({"modem": {"link_key": "0123456789abcdef0123456789abcdef"}})");
  CHECK_TEXT(inl.scenario.has_value(), inl.error.c_str());
  STRCMP_EQUAL("0123456789abcdef0123456789abcdef", inl.scenario->link_key_hex.c_str());
  const LoadResult insecure = load(R"({"modem": {"insecure_no_key": true}})");
  CHECK_TEXT(insecure.scenario.has_value(), insecure.error.c_str());
  CHECK_TRUE(insecure.scenario->link_key_hex.empty());
  CHECK_TRUE(insecure.scenario->insecure_no_key);
}

TEST(ScenarioKeys, InsecureNoKeyWithAKeyIsRefused) {
  check_refused(R"({"modem": {"insecure_no_key": true, "link_key": "7f3a9c21e4b05d6890a1b2c3d4e5f607"}})",
                "modem.insecure_no_key", "flies with no key: give it without link_key and link_key_file");
  check_refused(R"({"modem": {"insecure_no_key": true, "link_key_file": "scenarios/keys/dev-link.key"}})",
                "modem.insecure_no_key", "flies with no key");
}

TEST(ScenarioKeys, AWrongLengthNonHexOrZeroKeyIsRefusedSayingWhy) {
  check_refused(R"({"modem": {"link_key": "7f3a9c21e4b05d6890a1b2c3d4e5f60"}})", "modem.link_key",
                "has 31 characters: a key is exactly 32 hexadecimal digits");
  check_refused(R"({"modem": {"link_key": "7f3a9c21e4b05d6890a1b2c3d4e5fg07"}})", "modem.link_key",
                "character 30 ('g') is not a hexadecimal digit");
  check_refused(R"({"modem": {"link_key": "00000000000000000000000000000000"}})", "modem.link_key",
                "is all zero, the unset key");
}

TEST(ScenarioKeys, ABadOrMissingKeyFileIsRefusedSayingWhy) {
  check_refused(R"({"modem": {"link_key_file": "keys/bad.key"}})", "modem.link_key_file",
                "character 1 ('n') is not a hexadecimal digit");
  check_refused(R"({"modem": {"link_key_file": "keys/short.key"}})", "modem.link_key_file", "has 31 characters");
  check_refused(R"({"modem": {"link_key_file": "keys/none.key"}})", "modem.link_key_file",
                "cannot read the key file 'keys/none.key'");
  check_refused(R"({"modem": {"link_key_file": "keys/short.key", "link_key": "7f3a9c21e4b05d6890a1b2c3d4e5f607"}})",
                "modem.link_key_file", "give link_key or link_key_file, not both");
}
