// The leader's script (sil/run/leader_script.hpp): built from the scenario as data, and played in
// whole short missions (the campaign test's tiny open-water scenario, ~1 s each): a moved
// rendezvous is a second request with a new id and point, a silent leader sends neither its
// heartbeats nor a moved rendezvous (they are counted as suppressed, the move never happens),
// and a scenario that moves the rendezvous before asking for it is refused.
#include <cmath>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sil/run/leader_script.hpp"
#include "sil/run/runner.hpp"
#include "sil/run/scenario.hpp"

#include "tests/support/scenario_files.hpp"
#include "tests/support/sil_group.hpp"

using namespace rdv::sil::run;

namespace {

using rdv::test::source_path;

Scenario tiny() { return rdv::test::load_or_fail("tests/sil_campaign/tiny.json"); }

void move_rendezvous(Scenario& s) {
  s.rendezvous.new_request_time_s = 150.0;
  s.rendezvous.new_point = {1000.0, 1000.0, 20.0};
  s.rendezvous.new_tr_s = 400.0;
}

// The leader's "request_sent" events of a run (written to out_dir/events.jsonl and kept).
std::vector<nlohmann::json> requests_sent(const Scenario& s, const std::string& name, RunSummary& r) {
  RunOptions o;
  o.out_dir = std::string(RDV_TEST_TMP_DIR) + "/" + name;
  o.quiet = true;
  o.write_svg = false;
  std::string err;
  r = run_mission(s, o, err);
  if (r.outcome == "init_failed") FAIL(err.c_str());
  std::vector<nlohmann::json> out;
  std::ifstream f(o.out_dir + "/events.jsonl");
  std::string line;
  while (std::getline(f, line)) {
    nlohmann::json j = nlohmann::json::parse(line);
    if (j.value("source", "") == "leader" && j.value("type", "") == "request_sent") out.push_back(j);
  }
  return out;
}

}  // namespace

TEST_GROUP_BASE(LeaderScript, rdv::test::SilGroup){};

TEST(LeaderScript, BuiltFromTheScenarioAsRequestsInTimeOrder) {
  Scenario s = tiny();
  LeaderScript a = leader_script(s, {1.0, 2.0, 3.0}, 510.0);
  LONGS_EQUAL(1, a.requests.size());
  DOUBLES_EQUAL(10.0, a.requests[0].at_s, 0.0);
  DOUBLES_EQUAL(2.0, a.requests[0].point[1], 0.0);
  DOUBLES_EQUAL(510.0, a.requests[0].tr_abs_s, 0.0);
  DOUBLES_EQUAL(-1.0, a.silent_from_s, 0.0);
  move_rendezvous(s);
  s.faults.leader_silent_s = 300.0;
  LeaderScript b = leader_script(s, {1.0, 2.0, 3.0}, 510.0);
  LONGS_EQUAL(2, b.requests.size());
  DOUBLES_EQUAL(150.0, b.requests[1].at_s, 0.0);
  DOUBLES_EQUAL(1000.0, b.requests[1].point[0], 0.0);
  DOUBLES_EQUAL(550.0, b.requests[1].tr_abs_s, 0.0);  // Tr counts from the moved request
  DOUBLES_EQUAL(300.0, b.silent_from_s, 0.0);
  DOUBLES_EQUAL(120.0, b.status_period_s, 0.0);
  DOUBLES_EQUAL(150.0, b.eps_s, 0.0);
}

TEST(LeaderScript, AMovedRendezvousIsASecondRequestWithItsOwnIdAndPoint) {
  Scenario s = tiny();
  move_rendezvous(s);
  RunSummary r;
  const std::vector<nlohmann::json> sent = requests_sent(s, "leader_moved", r);
  CHECK(sent.size() >= 2);
  LONGS_EQUAL(1, sent[0].value("request", 0));
  DOUBLES_EQUAL(10.0, sent[0].value("time_s", 0.0), 1e-9);
  const nlohmann::json& moved = sent.back();
  LONGS_EQUAL(2, moved.value("request", 0));
  DOUBLES_EQUAL(1000.0, moved.value("north_m", 0.0), 0.0);
  DOUBLES_EQUAL(550.0, moved.value("tr_s", 0.0), 0.0);
  CHECK(moved.value("time_s", 0.0) >= 150.0);
  DOUBLES_EQUAL(550.0, r.tr_abs_s, 0.0);  // the verdict's window is the rendezvous in force: the moved one
}

TEST(LeaderScript, ASilentLeaderSendsNoHeartbeatAndNeverMovesTheRendezvous) {
  Scenario s = tiny();
  move_rendezvous(s);
  s.faults.leader_silent_s = 100.0;  // after the first request (10 s), before the move (150 s)
  RunSummary r;
  const std::vector<nlohmann::json> sent = requests_sent(s, "leader_silent", r);
  LONGS_EQUAL(1, sent.size());
  LONGS_EQUAL(1, sent[0].value("request", 0));
  // Heartbeats every 120 s from 10 s (the one at 10 s went out): those due at 130, 250, ... up to
  // the last frame, one 50 ms frame before sim_time_s. Nothing else is counted: not the move.
  const double last_frame_s = r.sim_time_s - 0.05;
  const auto expected = static_cast<std::uint64_t>(std::floor((last_frame_s - 10.0) / 120.0 + 1e-9));
  CHECK(expected >= 3);
  LONGS_EQUAL(expected, r.faults.leader_frames_suppressed);
}

TEST(LeaderScript, AScenarioThatMovesTheRendezvousBeforeAskingForItIsRefused) {
  const std::string path = source_path("tests/sil_mission/data/bad_moved_before_request.json");
  const LoadResult r = load_scenario(path);
  CHECK_FALSE(r.scenario.has_value());
  CHECK_TEXT(r.error.find(path + ": rendezvous.new_request_time_s: must not be before request_time_s (20.0 s)") !=
                 std::string::npos,
             r.error.c_str());
}
