// The verdict from truth (sil/run/truth_monitor.hpp, docs/sil.md "The verdict"): a run is met
// when, at some frame in [Tr - eps, Tr + eps], the TRUE follower position is within the arrive
// radius of the point, with no contact -- never because the firmware says so. The firmware's own
// claim (judged on its navigation estimate) is kept beside it, and a disagreement is flagged.
// Whole short missions (the campaign test's tiny open-water scenario, ~1 s each).
#include <array>
#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "sil/run/runner.hpp"
#include "sil/run/scenario.hpp"

#include "tests/support/scenario_files.hpp"
#include "tests/support/sil_group.hpp"

using namespace rdv::sil::run;

namespace {

Scenario tiny() { return rdv::test::load_or_fail("tests/sil_campaign/tiny.json"); }

RunSummary fly(const Scenario& s) {
  RunOptions o;  // no files: the summary is what is graded
  o.quiet = true;
  o.write_svg = false;
  std::string err;
  RunSummary r = run_mission(s, o, err);
  if (r.outcome == "init_failed") FAIL(err.c_str());
  return r;
}

}  // namespace

TEST_GROUP_BASE(TruthVerdict, rdv::test::SilGroup){};

TEST(TruthVerdict, AnHonestMissionIsMetByBothAndTheyAgree) {
  const RunSummary r = fly(tiny());
  STRCMP_EQUAL("met", r.outcome.c_str());
  STRCMP_EQUAL("met", r.firmware.outcome.c_str());
  CHECK_FALSE(r.verdict_disagrees);
  CHECK(r.truth.arrival_time_s > 0.0);
  CHECK(r.met_time_s >= r.tr_abs_s - r.eps_s && r.met_time_s <= r.tr_abs_s + r.eps_s);
  CHECK(r.met_time_s >= r.truth.arrival_time_s);
  // arrival_error_s is the true arrival against Tr, not the time "met" was declared.
  DOUBLES_EQUAL(r.truth.arrival_time_s - r.tr_abs_s, r.arrival_error_s, 1e-9);
  // The firmware judges arrival on its navigation estimate, a few metres off the truth: it may
  // declare a little before the true vehicle is inside the radius (1.0 s here), never long before.
  CHECK(r.firmware.met_time_s >= r.truth.arrival_time_s - 5.0);
  CHECK(r.truth.min_distance_in_window_m < 30.0);
  CHECK(r.truth.contacts.empty());
}

// A follower that starts 14 m from the point is there at once (true arrival at the request,
// 500 s before Tr); it waits, and the rendezvous is met only when the window opens, at Tr - eps.
// Its loiter circle is small, so that it is still inside the 30 m arrive radius when the first
// plan is accepted (with the default 150 m circle it spirals out of it while planning).
TEST(TruthVerdict, AnEarlyArrivalWaitsAndIsMetWhenTheWindowOpens) {
  Scenario s = tiny();
  s.rendezvous.point = std::array<double, 3>{700.0, 700.0, 20.0};
  s.follower.start = {690.0, 690.0, 20.0};
  s.follower.loiter_radius_m = 5.0;
  const RunSummary r = fly(s);
  STRCMP_EQUAL("met", r.outcome.c_str());
  DOUBLES_EQUAL(s.rendezvous.request_time_s, r.truth.arrival_time_s, 1e-9);
  // Met when the window opens: at its first frame, or within a second of it, since the vehicle
  // circles the point on its 25 m hold circle and the current can carry it just past 30 m.
  CHECK(r.met_time_s >= r.tr_abs_s - r.eps_s && r.met_time_s <= r.tr_abs_s - r.eps_s + 1.0);
  CHECK(r.arrival_error_s < -r.eps_s);  // the true arrival, not the time met was declared
  CHECK_FALSE(r.verdict_disagrees);
}

// The navigation estimate is off by 72 m (60 m north, 40 m east) from t = 60 s on and never corrected: the firmware flies
// its estimate onto the point and believes it met; the true vehicle is 72 m away. Truth's verdict
// stands: missed, and the disagreement is flagged.
TEST(TruthVerdict, ANavigationOffsetTheFirmwareBelievesIsMissedByTruth) {
  Scenario s = tiny();
  s.faults.nav_jump_time_s = 60.0;
  s.faults.nav_jump_m = {60.0, 40.0};
  s.faults.nav_jump_duration_s = -1.0;
  const RunSummary r = fly(s);
  STRCMP_EQUAL("met", r.firmware.outcome.c_str());
  STRCMP_EQUAL("missed", r.outcome.c_str());
  CHECK_FALSE(r.success);
  CHECK(r.verdict_disagrees);
  DOUBLES_EQUAL(-1.0, r.met_time_s, 0.0);
  CHECK(r.truth.final_distance_m > 40.0);
  CHECK(r.truth.min_distance_in_window_m > 30.0);
}

// The summary file carries both verdicts (the report and the campaign tables read them).
TEST(TruthVerdict, TheSummaryHoldsTruthAndTheFirmwaresClaim) {
  Scenario s = tiny();
  s.faults.nav_jump_time_s = 60.0;
  s.faults.nav_jump_m = {60.0, 40.0};
  s.faults.nav_jump_duration_s = -1.0;
  const nlohmann::json j = nlohmann::json::parse(summary_json(fly(s)));
  STRCMP_EQUAL("missed", j.at("outcome").get<std::string>().c_str());
  CHECK_FALSE(j.at("truth").at("met").get<bool>());
  CHECK(j.at("truth").contains("arrival_time_s"));
  CHECK(j.at("truth").contains("distance_at_tr_m"));
  CHECK(j.at("truth").contains("leader_distance_m"));
  CHECK(j.at("truth").at("contacts").is_array());
  STRCMP_EQUAL("met", j.at("firmware").at("outcome").get<std::string>().c_str());
  CHECK(j.at("verdict_disagrees").get<bool>());
}
