// SIL hal/ backends: poll/receive pop one item (FIFO, bounded driver queues), the navigation
// backend keeps the latest estimate, sensors run at their rates on the lockstep clock, the modem
// backend is one endpoint of the channel, the autopilot stores the latest setpoint, and the
// mission data copies its inputs and keeps non-volatile records across a simulated restart.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hal/interfaces.hpp"
#include "sil/sim/sil_hal.hpp"
#include "sil/sim/sim_clock.hpp"

#include <CppUTest/TestHarness.h>

using namespace rdv;
using namespace rdv::sil::sim;

namespace {

VehiclePose pose_at(double n, double e, double d) {
  VehiclePose v;
  v.position_m = Eigen::Vector3d(n, e, d);
  return v;
}

std::string tmp_path(const char* name) { return std::string(RDV_TEST_TMP_DIR) + "/" + name; }

}  // namespace

TEST_GROUP(SilHal){};

TEST(SilHal, PeriodicTriggerFiresOnPeriodAndSkipsMissedInstants) {
  PeriodicTrigger t(0.5, 0);
  CHECK(t.fire(0));
  CHECK_FALSE(t.fire(499999));
  CHECK(t.fire(500000));
  CHECK(t.fire(2300000));                       // late: fires once ...
  UNSIGNED_LONGS_EQUAL(2500000u, t.next_us());  // ... and the next instant stays on the grid
  CHECK_FALSE(t.fire(2400000));
}

TEST(SilHal, NavigationLatestIsNotConsumed) {
  SilNavigation nav(NavigationParams{}, 1);
  hal::Navigation& drv = nav;
  hal::NavEstimate e;
  CHECK_FALSE(drv.latest(e));
  nav.update(0, pose_at(10, 20, 30));
  CHECK(drv.latest(e));
  CHECK(drv.latest(e));  // still there
  UNSIGNED_LONGS_EQUAL(0u, e.time_us);
  nav.update(50000, pose_at(11, 20, 30));  // 10 Hz: not due yet
  CHECK(drv.latest(e));
  UNSIGNED_LONGS_EQUAL(0u, e.time_us);
  nav.update(100000, pose_at(11, 20, 30));
  CHECK(drv.latest(e));
  UNSIGNED_LONGS_EQUAL(100000u, e.time_us);
}

TEST(SilHal, SonarPollPopsScansInOrderAtTheSonarRate) {
  SonarParams p;
  p.rate_hz = 2.0;
  SilSonar sonar(p, 2);
  hal::Sonar& drv = sonar;
  hal::SonarScan scan;
  CHECK_FALSE(drv.poll(scan));
  int pings = 0;
  std::vector<hal::TimeUs> times;
  for (hal::TimeUs t = 0; t < 10000000u; t += 10000u) {  // 10 s of 100 Hz frames
    if (sonar.due(t))
      CHECK(sonar.update(t, pose_at(0, 0, 50), {}));
    else
      CHECK_FALSE(sonar.update(t, pose_at(0, 0, 50), {}));
    while (drv.poll(scan)) {
      times.push_back(scan.time_us);
      ++pings;
    }
  }
  LONGS_EQUAL(20, pings);
  for (int i = 0; i < 20; ++i) UNSIGNED_LONGS_EQUAL(static_cast<hal::TimeUs>(i) * 500000u, times[i]);
}

TEST(SilHal, SonarQueueIsBoundedDroppingTheOldest) {
  SilSonar sonar(SonarParams{}, 3);
  for (int i = 0; i < 12; ++i) sonar.update(static_cast<hal::TimeUs>(i) * 500000u, pose_at(0, 0, 50), {});
  LONGS_EQUAL(4, sonar.dropped_scans());
  hal::SonarScan scan;
  CHECK(sonar.poll(scan));
  UNSIGNED_LONGS_EQUAL(4u * 500000u, scan.time_us);  // scans 0..3 were dropped
  int left = 1;
  while (sonar.poll(scan)) ++left;
  LONGS_EQUAL(SilSonar::kQueueCapacity, left);
}

TEST(SilHal, ModemBackendIsOneEndpointOfTheChannel) {
  ModemChannel ch(ModemChannelParams::ideal(), 4);
  ch.set_position(Endpoint::Leader, Eigen::Vector3d(0, 0, 50));
  ch.set_position(Endpoint::Follower, Eigen::Vector3d(750, 0, 50));  // 0.5 s
  sil::sim::SimClock clock;
  SilModem follower(ch, Endpoint::Follower, clock);
  SilModem leader(ch, Endpoint::Leader, clock);
  hal::Modem& drv = follower;
  hal::ModemFrame f;
  f.length = 10;
  f.bytes[0] = 0xAB;
  clock.set_frame_start(1000000);
  CHECK(drv.transmit(f));
  CHECK_FALSE(drv.transmit(f));  // half duplex: still on the air
  hal::ModemFrame got;
  clock.set_frame_start(2500000);  // 1 + 0.5 + 1.0 s airtime
  CHECK(leader.receive(got));
  LONGS_EQUAL(10, got.length);
  LONGS_EQUAL(0xAB, got.bytes[0]);
  UNSIGNED_LONGS_EQUAL(2500000u, got.time_us);
  CHECK_FALSE(leader.receive(got));  // one frame, popped once
  CHECK_FALSE(drv.receive(got));
}

TEST(SilHal, AutopilotStoresTheLatestSetpoint) {
  SilAutopilot ap;
  hal::Autopilot& drv = ap;
  CHECK_FALSE(ap.has_setpoint());
  hal::AutopilotSetpoint sp;
  sp.heading_rad = 1.0f;
  sp.speed_mps = 2.5f;
  sp.depth_m = 40.0f;
  drv.command(sp);
  sp.heading_rad = 1.5f;
  drv.command(sp);
  CHECK(ap.has_setpoint());
  DOUBLES_EQUAL(1.5, ap.setpoint().heading_rad, 1e-6);
  DOUBLES_EQUAL(40.0, ap.setpoint().depth_m, 1e-6);
  LONGS_EQUAL(2, ap.commands());
}

TEST(SilHal, MissionDataCopiesMapAndForecast) {
  SilMissionData md;
  std::vector<std::uint8_t> water = {1, 0, 1, 1, 0, 1};
  hal::MapView m;
  m.water = water.data();
  m.rows = 2;
  m.cols = 3;
  m.cell_m = 10.0f;
  m.origin_north_m = 20.0;
  md.set_map(m);
  std::vector<float> u(8, 0.5f), v(8, -0.25f), w(8, 0.0f);
  hal::CurrentForecastView fc;
  fc.u_mps = u.data();
  fc.v_mps = v.data();
  fc.w_mps = w.data();
  fc.nx = 2;
  fc.ny = 2;
  fc.nz = 2;
  fc.spacing_xy_m = 100.0f;
  fc.spacing_z_m = 50.0f;
  md.set_forecast(fc);
  water.assign(6, 9);  // the caller's buffers change or die: the views must not
  u.assign(8, 7.0f);
  const hal::MissionData& drv = md;
  const hal::MapView got = drv.map();
  CHECK(got.water != water.data());
  LONGS_EQUAL(2, got.rows);
  LONGS_EQUAL(3, got.cols);
  LONGS_EQUAL(0, got.water[1]);
  LONGS_EQUAL(1, got.water[5]);
  DOUBLES_EQUAL(20.0, got.origin_north_m, 0.0);
  const hal::CurrentForecastView f = drv.current_forecast();
  DOUBLES_EQUAL(0.5, f.u_mps[7], 0.0);
  DOUBLES_EQUAL(-0.25, f.v_mps[0], 0.0);
  DOUBLES_EQUAL(100.0, f.spacing_xy_m, 0.0);
}

TEST(SilHal, RecordStoreSurvivesASimulatedRestart) {
  const std::string path = tmp_path("nv_records.bin");
  std::remove(path.c_str());
  {
    SilMissionData md;
    hal::MissionData& drv = md;
    const std::uint8_t a[] = {1, 2, 3, 4, 5};
    const std::uint8_t b[] = {9};
    CHECK(drv.store(7, a, sizeof a));
    CHECK(drv.store(65535, b, sizeof b));
    CHECK(drv.store(7, a, 3));  // replaces
    std::uint8_t buf[8] = {};
    LONGS_EQUAL(3, drv.load(7, buf, sizeof buf));
    LONGS_EQUAL(0, drv.load(8, buf, sizeof buf));  // absent
    LONGS_EQUAL(2, drv.load(7, buf, 2));           // truncated to the caller's capacity
    std::vector<std::uint8_t> huge(SilMissionData::kMaxRecordBytes + 1, 0);
    CHECK_FALSE(drv.store(1, huge.data(), huge.size()));
    CHECK_FALSE(drv.store(1, nullptr, 4));
    CHECK(md.save_file(path));
  }
  // The vehicle restarts: a new backend loads the file.
  SilMissionData md2;
  CHECK(md2.load_file(path));
  LONGS_EQUAL(2, md2.record_count());
  std::uint8_t buf[8] = {};
  LONGS_EQUAL(3, md2.load(7, buf, sizeof buf));
  LONGS_EQUAL(1, buf[0]);
  LONGS_EQUAL(3, buf[2]);
  LONGS_EQUAL(1, md2.load(65535, buf, sizeof buf));
  LONGS_EQUAL(9, buf[0]);
  // A corrupted or missing file is refused and leaves the records alone.
  std::FILE* f = std::fopen(path.c_str(), "r+b");
  CHECK(f != nullptr);
  std::fseek(f, 12, SEEK_SET);
  std::fputc(0x5A, f);
  std::fclose(f);
  CHECK_FALSE(md2.load_file(path));
  CHECK_FALSE(md2.load_file(tmp_path("does_not_exist.bin")));
  LONGS_EQUAL(2, md2.record_count());
  std::remove(path.c_str());
}

TEST(SilHal, RecordStoreHasABoundedNumberOfKeys) {
  SilMissionData md;
  const std::uint8_t x = 1;
  for (std::size_t k = 0; k < SilMissionData::kMaxRecords; ++k) CHECK(md.store(static_cast<std::uint16_t>(k), &x, 1));
  CHECK_FALSE(md.store(static_cast<std::uint16_t>(SilMissionData::kMaxRecords), &x, 1));
  CHECK(md.store(0, &x, 1));  // replacing an existing key is fine
}
