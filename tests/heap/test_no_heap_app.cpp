// Zero heap allocations in the whole vehicle firmware, init included: the real VehicleApp (map and
// distance field, current estimate with HADCP updates, obstacle tracking, comms link, mission,
// guidance and full plans and re-plans with each of the four optimizers) runs thousands of
// scheduler frames against allocation-free HAL fakes (tests/support/app_fakes.hpp) while the process-wide counter is armed.
// No CppUTest macro runs while it is armed (CppUTest itself allocates).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "firmware/app/vehicle_app.hpp"
#include "firmware/comms/frame_codec.hpp"
#include "firmware/core/fmath.hpp"
#include "tests/heap/alloc_counter.hpp"
#include "tests/support/app_fakes.hpp"

#include <CppUTest/TestHarness.h>

namespace {

using namespace rdv;

constexpr std::uint16_t kSide = 100;  // 1 km x 1 km at 10 m cells
constexpr float kCell = 10.0f;

// The vehicle: flies the commanded heading at the commanded speed (no dynamics: this test is
// about memory, not control), seen by a perfect navigator (g_nav, moved by fly_frame).
struct Log final : hal::LogSink {
  int lines = 0;
  void write(hal::LogLevel, const char*, const char*) override { ++lines; }
};

// An 80 m islet mid-map and a uniform current of (0.15, -0.1) m/s on a 6 x 6 x 2 grid.
struct Data final : test::GridMissionData<kSide, 6, 2> {
  Data() : GridMissionData(kCell, 200.0f, 200.0f) {
    for (int r = 0; r < kSide; ++r)
      for (int c = 0; c < kSide; ++c) {
        const float dn = static_cast<float>(r - 45), de = static_cast<float>(c - 55);
        if (dn * dn + de * de < 64.0f) water[r * kSide + c] = 0;
      }
    for (std::size_t i = 0; i < kNodes; ++i) {
      u[i] = 0.15f;
      v[i] = -0.1f;
    }
  }
};

test::ManualClock g_clock;
test::HeldNavigation g_nav;
test::OneShotSonar g_sonar;
test::OneShotHadcp g_hadcp;
test::StackModem g_modem;
test::LatchAutopilot g_ap;
Log g_log;
Data g_data;
app::VehicleApp g_app(app::VehicleHal{g_clock, g_nav, g_sonar, g_hadcp, g_modem, g_ap, g_log, g_data});

app::AppConfig config_for(plan::Algorithm a) {
  app::AppConfig c;
  c.link.insecure_no_auth = true;  // the test's leader sends untagged frames
  c.planner.optimizer.algorithm = a;
  c.planner.optimizer.seed = 11;
  c.planner.evaluations_per_slice = 1000;
  c.planner.limits.depth_max_m = 200.0f;
  c.mission.volume_min_m = Vec3f(0.0f, 0.0f, 0.0f);
  c.mission.volume_max_m = Vec3f(1000.0f, 1000.0f, 200.0f);
  c.mission.loiter_centre_m = Vec3f(150.0f, 150.0f, 20.0f);
  c.mission.loiter_radius_m = 50.0f;
  c.tracker.max_range_m = 200.0f;
  return c;
}

// One frame of the test's world: move the vehicle, feed the sensors, step the clock.
void world_step(int frame, const Vec3f& obstacle) {
  constexpr double dt = 1.0 / app::VehicleApp::kLoopHz;
  g_clock.t = static_cast<hal::TimeUs>(frame) * (1000000u / app::VehicleApp::kLoopHz);
  hal::NavEstimate& n = g_nav.est;
  n.time_us = g_clock.t;
  n.valid = true;
  n.heading_rad = g_ap.sp.heading_rad;
  const double speed = 2.5;
  n.north_m += speed * dt * static_cast<double>(fm::cosf(n.heading_rad));
  n.east_m += speed * dt * static_cast<double>(fm::sinf(n.heading_rad));
  n.depth_m = 20.0;
  if (frame % 4 == 0) {  // sonar at 5 Hz: the obstacle, when ahead and in range
    const float dn = obstacle.x() - static_cast<float>(n.north_m), de = obstacle.y() - static_cast<float>(n.east_m);
    const float range = fm::sqrtf(dn * dn + de * de);
    g_sonar.scan = hal::SonarScan{};
    g_sonar.scan.time_us = g_clock.t;
    if (range < 150.0f) {
      g_sonar.scan.count = 1;
      g_sonar.scan.contacts[0].range_m = range;
      g_sonar.scan.contacts[0].bearing_rad = fm::wrap_pif(fm::atan2f(de, dn) - n.heading_rad);
      g_sonar.scan.contacts[0].radius_m = 10.0f;
    }
    g_sonar.pending = true;
  }
  if (frame % 80 == 0) {  // HADCP every 4 s: a current a little off the forecast
    hal::HadcpProfile& p = g_hadcp.profile;
    p = hal::HadcpProfile{};
    p.time_us = g_clock.t;
    p.beam_heading_rad = n.heading_rad;
    p.depth_m = 20.0f;
    p.count = 12;
    for (int i = 0; i < 12; ++i) {
      p.cells[i].range_m = 6.0f + 7.0f * static_cast<float>(i);
      p.cells[i].vel_north_mps = 0.3f + 0.01f * static_cast<float>(frame % 7);
      p.cells[i].vel_east_mps = -0.2f;
      p.cells[i].correlation = 0.9f;
    }
    g_hadcp.pending = true;
  }
}

struct RunResult {
  std::size_t allocations;
  mission::MissionState state;
  std::uint32_t replans;
  std::uint64_t evaluations;
};

RunResult run_mission(plan::Algorithm a) {
  g_clock.t = 0;
  g_nav.est = hal::NavEstimate{};
  g_nav.est.north_m = 150.0;
  g_nav.est.east_m = 100.0;
  g_nav.est.valid = true;
  g_ap.sp = hal::AutopilotSetpoint{};
  // Init is counted too: the map's distance field, the forecast copy, the planner's basis and
  // every table are built in static storage.
  test::alloc_counter_arm();
  const Status init = g_app.init(config_for(a));
  test::alloc_counter_pause();
  const std::size_t init_allocations = test::alloc_count();
  CHECK(init == Status::Ok);
  LONGS_EQUAL(0, init_allocations);
  comms::RendezvousRequest req;
  req.request_id = 7;
  req.north_m = 850.0;
  req.east_m = 800.0;
  req.depth_m = 20.0;
  req.rendezvous_time_s = 2.0 + 480.0;
  req.tolerance_s = 150.0;
  hal::ModemFrame frame;
  // The follower's link keeps its replay windows in g_data across these restarts, so each
  // mission's request carries a new leader counter (the same counter again is a replay).
  static std::uint32_t leader_counter = 0;
  CHECK(comms::encode_frame(comms::Message::of(req), app::AppConfig{}.leader_id, 1, ++leader_counter, frame) ==
        Status::Ok);
  const Vec3f obstacle(500.0f, 420.0f, 20.0f);

  test::alloc_counter_arm();
  const int frames = 560 * static_cast<int>(app::VehicleApp::kLoopHz);
  for (int f = 0; f < frames; ++f) {
    if (f == 40) {
      g_modem.rx[0] = frame;
      g_modem.rx_count = 1;
    }
    world_step(f, obstacle);
    g_app.run_frame();
  }
  test::alloc_counter_disarm();
  return RunResult{test::alloc_count(), g_app.mission().state(), g_app.mission().replans(),
                   static_cast<std::uint64_t>(g_app.planner().episodes())};
}

}  // namespace

TEST_GROUP(NoHeapVehicleApp){};

TEST(NoHeapVehicleApp, WholeMissionWithEveryOptimizerAllocatesNothing) {
  const plan::Algorithm algos[4] = {plan::Algorithm::Pso, plan::Algorithm::Bbo, plan::Algorithm::De,
                                    plan::Algorithm::Fa};
  for (plan::Algorithm a : algos) {
    const RunResult r = run_mission(a);
    std::printf("\n  %s: state %s, %u re-plans, %llu planning episodes, 0 == %zu allocations", rdv::plan::to_string(a),
                mission::to_string(r.state), r.replans, static_cast<unsigned long long>(r.evaluations), r.allocations);
    LONGS_EQUAL(0, r.allocations);
    CHECK_TEXT(r.evaluations >= 1, rdv::plan::to_string(a));  // at least the first full plan ran
    CHECK_TEXT(r.state == mission::MissionState::Met || r.state == mission::MissionState::Transit ||
                   r.state == mission::MissionState::Waiting,
               mission::to_string(r.state));
  }
  CHECK(g_log.lines > 0);
  CHECK(g_modem.transmitted > 0);
}
