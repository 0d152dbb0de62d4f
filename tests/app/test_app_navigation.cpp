// The app's navigation sanity check (VehicleApp::task_navigation): an estimate with a NaN or
// infinite position or heading is never stored, the last good one stays, and each refusal is
// counted (sensor_rejections). The real VehicleApp on the HAL fakes of tests/support/app_fakes.hpp
// in open water, a few frames; one of the rules of tests/mutations.txt (scripts/mutation-probe.sh).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "firmware/app/vehicle_app.hpp"
#include "tests/support/app_fakes.hpp"

#include <CppUTest/TestHarness.h>

namespace {

using namespace rdv;

constexpr std::uint16_t kSide = 100;  // 1 km x 1 km of water at 10 m cells

struct Log final : hal::LogSink {
  int no_key_errors = 0;      // Error lines saying the link has no key
  int insecure_warnings = 0;  // Warn lines saying INSECURE
  void write(hal::LogLevel level, const char*, const char* text) override {
    if (level == hal::LogLevel::Error && std::strstr(text, "no key: every frame is refused") != nullptr)
      ++no_key_errors;
    if (level == hal::LogLevel::Warn && std::strstr(text, "INSECURE") != nullptr) ++insecure_warnings;
  }
};

// All water, no current.
using Data = test::GridMissionData<kSide, 4, 2>;

// Static storage, as on the vehicle (the app holds the coast map and the planner).
test::ManualClock g_clock;
test::HeldNavigation g_nav;
test::OneShotSonar g_sonar;
test::OneShotHadcp g_hadcp;
test::StackModem g_modem;
test::LatchAutopilot g_ap;
Log g_log;
Data g_data(10.0f, 300.0f, 200.0f);
app::VehicleApp g_app(app::VehicleHal{g_clock, g_nav, g_sonar, g_hadcp, g_modem, g_ap, g_log, g_data});

void run_frames(int n) {
  for (int f = 0; f < n; ++f) {
    g_clock.t += 1000000u / app::VehicleApp::kLoopHz;
    g_nav.est.time_us = g_clock.t;
    g_app.run_frame();
  }
}

}  // namespace

TEST_GROUP(AppNavigation){};

TEST(AppNavigation, ANonFiniteEstimateIsRefusedAndTheLastGoodOneStays) {
  app::AppConfig c;
  c.planner.limits.depth_max_m = 200.0f;
  c.mission.volume_max_m = Vec3f(1000.0f, 1000.0f, 200.0f);
  c.mission.loiter_centre_m = Vec3f(500.0f, 500.0f, 20.0f);
  c.mission.loiter_radius_m = 50.0f;
  CHECK(g_app.init(c) == Status::Ok);
  g_nav.est.north_m = 400.0;
  g_nav.est.east_m = 300.0;
  g_nav.est.depth_m = 20.0;
  g_nav.est.heading_rad = 0.5f;
  g_nav.est.valid = true;
  run_frames(5);
  DOUBLES_EQUAL(400.0, g_app.nav().north_m, 0.0);
  LONGS_EQUAL(0, g_app.sensor_rejections());
  // Each field in turn goes bad (the navigator still says valid): nothing of it is stored.
  const double inf = std::numeric_limits<double>::infinity();
  std::uint32_t refused = 0;
  for (int field = 0; field < 4; ++field) {
    hal::NavEstimate bad = g_nav.est;
    bad.north_m = 410.0;  // would move the vehicle if it were taken
    if (field == 0) bad.north_m = std::nan("");
    if (field == 1) bad.east_m = inf;
    if (field == 2) bad.depth_m = -inf;
    if (field == 3) bad.heading_rad = std::nanf("");
    const hal::NavEstimate good = g_nav.est;
    g_nav.est = bad;
    const std::uint32_t before = g_app.sensor_rejections();
    run_frames(1);
    CHECK(g_app.sensor_rejections() > before);
    refused += g_app.sensor_rejections() - before;
    DOUBLES_EQUAL(400.0, g_app.nav().north_m, 0.0);
    DOUBLES_EQUAL(300.0, g_app.nav().east_m, 0.0);
    DOUBLES_EQUAL(20.0, g_app.nav().depth_m, 0.0);
    DOUBLES_EQUAL(0.5, g_app.nav().heading_rad, 0.0);
    g_nav.est = good;
  }
  LONGS_EQUAL(refused, g_app.sensor_rejections());
  // A good estimate is taken again.
  g_nav.est.north_m = 420.0;
  run_frames(1);
  DOUBLES_EQUAL(420.0, g_app.nav().north_m, 0.0);
}

// Fail closed (docs/security.md): the app says at init that a keyless link refuses every frame,
// and says INSECURE when the development flag makes it talk unauthenticated.
TEST(AppNavigation, InitSaysTheLinkHasNoKeyOrIsInsecure) {
  app::AppConfig c;
  c.planner.limits.depth_max_m = 200.0f;
  c.mission.volume_max_m = Vec3f(1000.0f, 1000.0f, 200.0f);
  c.mission.loiter_centre_m = Vec3f(500.0f, 500.0f, 20.0f);
  c.mission.loiter_radius_m = 50.0f;
  g_log = Log{};
  CHECK(g_app.init(c) == Status::Ok);
  LONGS_EQUAL(1, g_log.no_key_errors);
  LONGS_EQUAL(0, g_log.insecure_warnings);
  CHECK_TRUE(g_app.link().refuses_all());
  c.link.insecure_no_auth = true;
  g_log = Log{};
  CHECK(g_app.init(c) == Status::Ok);
  LONGS_EQUAL(0, g_log.no_key_errors);
  LONGS_EQUAL(1, g_log.insecure_warnings);
  CHECK_FALSE(g_app.link().refuses_all());
}
