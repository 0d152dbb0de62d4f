// What the path ahead breaks besides collisions (plan/path_check.hpp; issue 14 item 5): one test
// per kind of violation -- each state bound of Eq. 11, an unflyable segment, a late arrival --
// on hand-made samples, plus the rules of "ahead": flown segments are not looked at, time is
// counted from where the vehicle is, and arriving early is not a violation (the vehicle waits).
#include "firmware/plan/path_check.hpp"

#include <CppUTest/TestHarness.h>

using namespace rdv;
using namespace rdv::plan;

namespace {

// Five samples 100 m apart due north, 40 s each (2.5 m/s), every state well inside the limits.
TrajectoryHistory straight() {
  TrajectoryHistory h;
  h.samples = 5;
  for (std::uint16_t k = 0; k < h.samples; ++k) {
    h.t_s[k] = 40.0f * k;
    h.position_m[k] = Vec3f(100.0f * k, 0.0f, 50.0f);
    h.u_mps[k] = 2.5f;
    h.ground_speed_mps[k] = 2.5f;
  }
  return h;
}

constexpr float kWindowEnd = 1000.0f;

PathAhead check(const TrajectoryHistory& h, float from_m = 0.0f, float now_s = 0.0f, float end_s = kWindowEnd) {
  return check_path_ahead(h, VehicleLimits{}, from_m, now_s, end_s);
}

}  // namespace

TEST_GROUP(PathAhead){};

TEST(PathAhead, APathInsideEveryBoundAndOnTimeBreaksNothing) {
  const PathAhead a = check(straight(), 0.0f, 100.0f);
  CHECK(a.bound == PathBound::None);
  DOUBLES_EQUAL(260.0, a.arrival_s, 1e-3);  // 100 s + the path's 160 s
}

TEST(PathAhead, SurgeAboveItsLimitIsAViolation) {
  TrajectoryHistory h = straight();
  h.u_mps[2] = VehicleLimits{}.u_max_mps + 0.01f;  // a following current: faster over ground
  const PathAhead a = check(h);
  CHECK(a.bound == PathBound::Surge);
  LONGS_EQUAL(2, a.segment);
  h.u_mps[2] = VehicleLimits{}.u_max_mps;  // at the limit is allowed (Eq. 11: |u| <= u_max)
  CHECK(check(h).bound == PathBound::None);
}

TEST(PathAhead, SwayAboveItsLimitIsAViolation) {
  TrajectoryHistory h = straight();
  h.v_mps[1] = -(VehicleLimits{}.v_max_mps + 0.01f);  // either side
  CHECK(check(h).bound == PathBound::Sway);
}

TEST(PathAhead, PitchAboveItsLimitIsAViolation) {
  TrajectoryHistory h = straight();
  h.theta_rad[3] = VehicleLimits{}.theta_max_rad + 0.01f;
  const PathAhead a = check(h);
  CHECK(a.bound == PathBound::Pitch);
  LONGS_EQUAL(3, a.segment);
}

TEST(PathAhead, YawRateAboveItsLimitIsAViolation) {
  TrajectoryHistory h = straight();
  h.r_radps[2] = -(VehicleLimits{}.r_max_radps + 0.01f);
  CHECK(check(h).bound == PathBound::YawRate);
}

TEST(PathAhead, ASegmentTheCurrentMakesUnflyableIsAViolation) {
  TrajectoryHistory h = straight();
  h.ground_speed_mps[1] = 0.05f;  // the cost's floor: the current beats the vehicle
  CHECK(check(h).bound == PathBound::Unflyable);
}

TEST(PathAhead, ArrivingAfterTheWindowClosesIsAViolationArrivingEarlyIsNot) {
  const TrajectoryHistory h = straight();
  // The vehicle is still at the start at t = 900 s: 160 s to go, the window ends at 1000 s.
  const PathAhead late = check(h, 0.0f, 900.0f);
  CHECK(late.bound == PathBound::Late);
  DOUBLES_EQUAL(1060.0, late.arrival_s, 1e-3);
  CHECK(check(h, 0.0f, 840.0f).bound == PathBound::None);         // arrives at 1000 s exactly: in time
  CHECK(check(h, 0.0f, 0.0f, 1000.0f).bound == PathBound::None);  // 840 s early: it waits there
}

TEST(PathAhead, TimeIsCountedFromWhereTheVehicleIsOnThePath) {
  const TrajectoryHistory h = straight();
  // 250 m along (half-way through the third segment): 100 s flown, 60 s to go.
  const PathAhead a = check(h, 250.0f, 900.0f);
  DOUBLES_EQUAL(960.0, a.arrival_s, 1e-3);
  CHECK(a.bound == PathBound::None);
  DOUBLES_EQUAL(900.0, check(h, 400.0f, 900.0f).arrival_s, 1e-3);  // at the end
}

TEST(PathAhead, SegmentsAlreadyFlownAreNotLookedAt) {
  TrajectoryHistory h = straight();
  h.u_mps[0] = 9.0f;  // the first segment breaks surge ...
  CHECK(check(h, 0.0f).bound == PathBound::Surge);
  CHECK(check(h, 150.0f).bound == PathBound::None);  // ... but the vehicle is past it
  h.u_mps[1] = 9.0f;                                 // the segment the vehicle is on is still ahead
  CHECK(check(h, 150.0f).bound == PathBound::Surge);
}

TEST(PathAhead, TheFirstViolationInPathOrderIsReported) {
  TrajectoryHistory h = straight();
  h.theta_rad[3] = 1.0f;
  h.v_mps[1] = 2.0f;
  const PathAhead a = check(h, 0.0f, 990.0f);  // late as well: the bounds come first
  CHECK(a.bound == PathBound::Sway);
  LONGS_EQUAL(1, a.segment);
  STRCMP_EQUAL("yaw_rate", to_string(PathBound::YawRate));  // one token: logs are key=value
}
