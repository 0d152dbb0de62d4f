// SIL integration: scenarios 1-4 with each of the four optimizers at a fixed seed reach the
// rendezvous within eps with zero collisions against truth; the same seed writes byte-identical
// logs; 30 % modem loss still meets or cancels cleanly; requests on land or in the past are
// cancelled with the right reason; bad scenario files are refused naming file, field, reason;
// a whole SIL mission allocates nothing inside the firmware after init. Assertions are on
// simulated time and truth only, never on wall-clock time.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "sil/run/firmware_scope.hpp"
#include "sil/run/runner.hpp"
#include "sil/run/scenario.hpp"
#include "tests/heap/alloc_counter.hpp"

#include "tests/support/sil_group.hpp"

using namespace rdv::sil::run;
using rdv::test::SilGroup;

namespace {

std::string src(const std::string& rel) { return std::string(RDV_SOURCE_DIR) + "/" + rel; }
std::string tmp(const std::string& name) { return std::string(RDV_TEST_TMP_DIR) + "/" + name; }

Scenario must_load(const std::string& path) {
  LoadResult r = load_scenario(path);
  if (!r.scenario) FAIL(r.error.c_str());
  return *r.scenario;
}

RunSummary run_sil(Scenario s, const std::string& out, const std::string& algo = "") {
  if (!algo.empty()) CHECK_TRUE(set_algorithm(s, algo));
  RunOptions o;
  o.out_dir = out;
  o.quiet = true;
  std::string err;
  RunSummary r = run_mission(s, o, err);
  if (r.outcome == "init_failed") FAIL(err.c_str());
  return r;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream o;
  o << f.rdbuf();
  return o.str();
}

void check_met(const RunSummary& r, const std::string& what) {
  const std::string msg =
      what + ": outcome " + r.outcome + ", arrival error " + std::to_string(r.arrival_error_s) + " s";
  CHECK_TEXT(r.outcome == "met", msg.c_str());
  CHECK_TEXT(r.collisions == 0, msg.c_str());
  CHECK_TEXT(std::fabs(r.arrival_error_s) <= r.eps_s, msg.c_str());
  CHECK_TEXT(r.min_coast_clearance_m > 0.0, msg.c_str());
  CHECK_TEXT(r.min_obstacle_clearance_m > 0.0, msg.c_str());
}

void scenario_with_every_algorithm(int k) {
  const Scenario s = must_load(src("scenarios/scenario" + std::to_string(k) + ".json"));
  for (const char* a : {"pso", "bbo", "de", "fa"}) {
    const RunSummary r = run_sil(s, "", a);
    std::printf(
        "\n  scenario%d/%s: %s, tf %.1f s (Tr %.0f), arrival %+.1f s, clearance coast %.1f m obstacles %.1f m, "
        "%u re-plans",
        k, a, r.outcome.c_str(), r.tf_s, s.rendezvous.tr_s, r.arrival_error_s, r.min_coast_clearance_m,
        r.min_obstacle_clearance_m, r.replans);
    check_met(r, "scenario" + std::to_string(k) + "/" + a);
  }
}

}  // namespace

TEST_GROUP_BASE(MissionScenario4Smoke, SilGroup){};

TEST(MissionScenario4Smoke, DefaultMissionMeetsTheLeader) {
  const RunSummary r = run_sil(must_load(src("scenarios/scenario4.json")), tmp("smoke4"));
  check_met(r, "scenario4");
  CHECK(r.plans_accepted >= 1);
  CHECK(std::filesystem::exists(tmp("smoke4/summary.json")));
  CHECK(std::filesystem::exists(tmp("smoke4/events.jsonl")));
  CHECK(std::filesystem::exists(tmp("smoke4/map.svg")));
  CHECK(slurp(tmp("smoke4/follower.csv")).rfind("t_s,", 0) == 0);  // time is the first column
}

TEST_GROUP_BASE(MissionScenarios, SilGroup){};

TEST(MissionScenarios, Scenario1EveryAlgorithm) { scenario_with_every_algorithm(1); }
TEST(MissionScenarios, Scenario2EveryAlgorithm) { scenario_with_every_algorithm(2); }
TEST(MissionScenarios, Scenario3EveryAlgorithm) { scenario_with_every_algorithm(3); }
TEST(MissionScenarios, Scenario4EveryAlgorithm) { scenario_with_every_algorithm(4); }

TEST_GROUP_BASE(MissionDeterminism, SilGroup){};

TEST(MissionDeterminism, SameSeedWritesByteIdenticalLogs) {
  const Scenario s = must_load(src("scenarios/scenario3.json"));
  (void)run_sil(s, tmp("det_a"));
  (void)run_sil(s, tmp("det_b"));
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(tmp("det_a"))) {
    const std::string name = e.path().filename().string();
    const std::string a = slurp(e.path().string()), b = slurp(tmp("det_b/" + name));
    CHECK_TEXT(!a.empty(), name.c_str());
    CHECK_TEXT(a == b, ("differs between two runs with the same seed: " + name).c_str());
    ++files;
  }
  CHECK(files >= 10);
  Scenario other = s;
  reseed(other, 777);
  (void)run_sil(other, tmp("det_c"));
  CHECK(slurp(tmp("det_a/follower.csv")) != slurp(tmp("det_c/follower.csv")));
}

TEST_GROUP_BASE(MissionFaults, SilGroup){};

TEST(MissionFaults, ThirtyPercentModemLossMeetsOrCancelsCleanly) {
  for (std::uint64_t seed : {41u, 42u, 43u}) {
    Scenario s = must_load(src("tests/sil_mission/data/modem_loss_30.json"));
    reseed(s, seed);
    const RunSummary r = run_sil(s, "");
    std::printf("\n  30 %% loss, seed %llu: %s, frames lost %llu of %llu, retries %llu, sim %.0f s",
                static_cast<unsigned long long>(seed), r.outcome.c_str(),
                static_cast<unsigned long long>(r.frames_lost), static_cast<unsigned long long>(r.frames_sent),
                static_cast<unsigned long long>(r.retries), r.sim_time_s);
    CHECK_TEXT(r.outcome == "met" || r.outcome == "cancelled", r.outcome.c_str());  // never timeout (a hang)
    CHECK_EQUAL(0, r.collisions);
    CHECK(r.sim_time_s < s.duration_s);  // it ended by itself, before the scenario's limit
  }
}

TEST(MissionFaults, RequestOnLandIsCancelledWithTheReason) {
  const RunSummary r = run_sil(must_load(src("tests/sil_mission/data/request_on_land.json")), tmp("land"));
  CHECK_EQUAL(std::string("cancelled"), r.outcome);
  CHECK_EQUAL(std::string("point_on_land"), r.cancel_reason);
  CHECK_EQUAL(0, r.collisions);
  CHECK(slurp(tmp("land/events.jsonl")).find("\"reason\":\"point_on_land\",\"request\":1,\"source\":\"leader\"") !=
        std::string::npos);  // the leader received the cancel with its reason
}

// The reader refuses a scenario whose Tr is at or before its request (request_in_past.json is
// among the refused files below), but the firmware must still cancel such a request: the
// scenario is made in code, past the reader (scenario 4, the request at 200 s for Tr = -150 s).
TEST(MissionFaults, RequestInThePastIsCancelledWithTheReason) {
  Scenario s = must_load(src("scenarios/scenario4.json"));
  s.duration_s = 600.0;
  s.rendezvous.request_time_s = 200.0;
  s.rendezvous.tr_s = -150.0;
  const RunSummary r = run_sil(s, "");
  CHECK_EQUAL(std::string("cancelled"), r.outcome);
  CHECK_EQUAL(std::string("rendezvous_time_past"), r.cancel_reason);
  CHECK_EQUAL(0, r.collisions);
}

TEST_GROUP_BASE(ScenarioFiles, SilGroup){};

TEST(ScenarioFiles, BadFilesAreRefusedNamingFileFieldAndReason) {
  struct Case {
    const char* file;
    const char* expect;
  };
  const Case cases[] = {
      {"bad_algorithm.json", "planner.algorithm: must be one of pso, bbo, de, fa"},
      {"bad_typo.json", "rendezvous.epsilon_s: unknown field"},
      {"bad_range.json", "currents.peak_speed_mps: must be in [0, 5], got -1"},
      {"bad_syntax.json", "not valid JSON"},
      {"request_in_past.json", "rendezvous.tr_s: must be > 0 s"},  // flown past the reader above
      {"does_not_exist.json", "cannot open the file"},
  };
  for (const Case& c : cases) {
    const std::string path = src(std::string("tests/sil_mission/data/") + c.file);
    const LoadResult r = load_scenario(path);
    CHECK_FALSE(r.scenario.has_value());
    CHECK_TEXT(r.error.rfind(path + ": ", 0) == 0, r.error.c_str());
    CHECK_TEXT(r.error.find(c.expect) != std::string::npos, r.error.c_str());
  }
}

TEST(ScenarioFiles, ShippedScenariosLoad) {
  for (int k = 1; k <= 4; ++k) {
    const Scenario s = must_load(src("scenarios/scenario" + std::to_string(k) + ".json"));
    CHECK_EQUAL(1800.0, s.rendezvous.tr_s);
    CHECK_EQUAL(300.0, s.rendezvous.eps_s);
    DOUBLES_EQUAL(2.5, s.firmware.planner.limits.speed_mps, 1e-6);
  }
  CHECK_FALSE(must_load(src("scenarios/scenario4.json")).map.open_water);
}

TEST_GROUP_BASE(MissionEvadeHold, SilGroup){};

// The paper campaign's scenario 2, FA, run 18 (seed from out/campaign), with the paper's planner
// alone (the route front-end off): every re-plan from t = 1880 s on was refused and none avoided
// the tracked static obstacle, and the follower flew its colliding path into it. With the evade
// hold (docs/mission.md) it holds clear and gives the rendezvous up safely; with the rule off (-1)
// the same seed still collides, so this run does exercise the rule. With the front-end on (the
// default) the route keeps the seeds clear of the obstacles and this run meets without the hold;
// no run of scenario 2 found with it on both reaches the hold and collides without it (docs/
// planner.md "On by default"), so the test keeps the situation the rule exists for.
TEST(MissionEvadeHold, RefusedReplansNearAnObstacleHoldClearInsteadOfColliding) {
  Scenario s = must_load(src("scenarios/scenario2.json"));
  reseed(s, 9742345789206738137ull);
  s.firmware.planner.route = false;
  // The situation was found with the truth as the forecast (before issue 14's forecast error):
  // with the default 0.15 m/s error this instance plans other paths and never reaches the hold.
  s.forecast_error_rms_mps = 0.0;
  // And with the idealised sonar, a compass-true HADCP and the tracker's old 1 m/s velocity prior
  // (before issue 14's real sensors, docs/sil.md "The beam model"): with the defaults this
  // instance plans other paths too.
  s.sonar = rdv::sil::sim::SonarParams::idealised();
  s.hadcp.heading_sigma_deg = 0.0;
  s.firmware.tracker.initial_velocity_sigma_mps = 1.0f;
  // And confirming at three hits (before issue 15's four, docs/ocean-obstacles.md "Clutter and
  // confirmation"): with four the obstacle is announced half a second later and the paths differ.
  s.firmware.tracker.confirm_hits = 3;
  const RunSummary on = run_sil(s, tmp("evade_on"), "fa");
  const std::string events = slurp(tmp("evade_on") + "/events.jsonl");
  CHECK_TEXT(events.find("\"type\":\"evade_hold\"") != std::string::npos,
             "no evade_hold event: the run no longer reaches the rule");
  CHECK_EQUAL(0, on.collisions);
  CHECK_TEXT(on.min_obstacle_clearance_m > 0.0, std::to_string(on.min_obstacle_clearance_m).c_str());
  CHECK_TEXT(on.outcome == "failsafe" || on.outcome == "met", on.outcome.c_str());
  s.follower.evade_distance_m = -1.0;
  const RunSummary off = run_sil(s, "", "fa");
  CHECK_TEXT(off.collisions > 0, "with the rule off the run did not collide: pick a run that does");
}

TEST_GROUP_BASE(MissionNoHeap, SilGroup){};

// The whole SIL mission: zero allocations inside the firmware's frames after init (the SIL's own
// log sink steps outside the counted scope).
TEST(MissionNoHeap, WholeMissionAllocatesNothingInTheFirmware) {
  const Scenario s = must_load(src("scenarios/scenario4.json"));
  rdv::test::alloc_counter_arm();
  rdv::test::alloc_counter_disarm();  // count = 0, not armed
  firmware_frame_hooks().enter = &rdv::test::alloc_counter_resume;
  firmware_frame_hooks().leave = &rdv::test::alloc_counter_pause;
  RunOptions o;
  o.quiet = true;
  std::string err;
  const RunSummary r = run_mission(s, o, err);
  firmware_frame_hooks() = FirmwareFrameHooks{};
  rdv::test::alloc_counter_pause();
  LONGS_EQUAL(0, rdv::test::alloc_count());
  CHECK_EQUAL(std::string("met"), r.outcome);
}
