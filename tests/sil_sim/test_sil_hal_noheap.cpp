// The hal/ calls the firmware makes into the SIL backends (latest, poll, receive, transmit,
// command, map, forecast, load, store) allocate nothing once the backends are built, so the
// whole-mission allocation test can count firmware allocations with the backends in the loop.
// The SIL side (update(), pinging, settling the channel) may allocate; it runs disarmed here.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "hal/interfaces.hpp"
#include "sil/sim/sil_hal.hpp"
#include "sil/sim/sim_clock.hpp"
#include "tests/heap/alloc_counter.hpp"

#include <CppUTest/TestHarness.h>

using namespace rdv;
using namespace rdv::sil::sim;

TEST_GROUP(SilHalNoHeap){};

TEST(SilHalNoHeap, CounterSeesAnAllocation) {
  rdv::test::alloc_counter_arm();
  std::vector<int>* volatile v = new std::vector<int>(3);
  rdv::test::alloc_counter_disarm();
  delete v;
  CHECK(rdv::test::alloc_count() >= 1);
}

TEST(SilHalNoHeap, FirmwareFacingCallsDoNotAllocate) {
  SilNavigation nav(NavigationParams{}, 1);
  SilSonar sonar(SonarParams{}, 2);
  SilHadcp hadcp(HadcpParams{}, 3);
  ModemChannelParams mp;
  mp.extra_loss_probability = 0.2;  // some losses, some deliveries
  ModemChannel channel(mp, 4);
  sil::sim::SimClock clock;
  SilModem follower(channel, Endpoint::Follower, clock);
  SilModem leader(channel, Endpoint::Leader, clock);
  SilAutopilot autopilot;
  SilMissionData md;
  const std::uint8_t rec[16] = {1, 2, 3};
  md.store(1, rec, sizeof rec);
  VehiclePose v;
  v.position_m = Eigen::Vector3d(100, 100, 50);
  const std::vector<TruthObstacle> obstacles = {TruthObstacle{1, Eigen::Vector3d(150, 100, 50), 5.0}};
  const CurrentFn current = [](double, double, double, double) { return Eigen::Vector3d(0.2, 0.1, 0.0); };
  channel.set_position(Endpoint::Leader, Eigen::Vector3d(0, 0, 50));
  channel.set_position(Endpoint::Follower, Eigen::Vector3d(1200, 0, 50));

  std::size_t allocations = 0, received = 0, sent = 0, scans = 0, profiles = 0;
  hal::ModemFrame frame;
  frame.length = 32;
  for (int k = 0; k < 20000; ++k) {  // 2000 s of 100 ms frames
    const hal::TimeUs t = static_cast<hal::TimeUs>(k) * 100000u;
    // SIL side, disarmed: truth into the backends, the leader talks. The channel settles inside
    // the follower's armed receive() (the SIL need not call advance() first).
    clock.set_frame_start(t);
    nav.update(t, v);
    sonar.update(t, v, obstacles);
    hadcp.update(t, v, current);
    if (k % 70 == 0) leader.transmit(frame);
    // Firmware side, armed: only hal/ calls.
    rdv::test::alloc_counter_arm();
    hal::Navigation& n = nav;
    hal::Sonar& s = sonar;
    hal::Hadcp& h = hadcp;
    hal::Modem& m = follower;
    hal::Autopilot& a = autopilot;
    hal::MissionData& d = md;
    hal::NavEstimate e;
    n.latest(e);
    hal::SonarScan scan;
    while (s.poll(scan)) ++scans;
    hal::HadcpProfile prof;
    while (h.poll(prof)) ++profiles;
    hal::ModemFrame in;
    while (m.receive(in)) ++received;
    if (k % 100 == 25 && m.transmit(frame)) ++sent;
    a.command(hal::AutopilotSetpoint{t, 0.5f, 2.5f, 50.0f});
    std::uint8_t buf[16];
    d.load(1, buf, sizeof buf);
    d.store(1, buf, sizeof buf);
    d.store(static_cast<std::uint16_t>(2 + k % 8), buf, 4);  // new keys too, up to 9
    (void)d.map();
    (void)d.current_forecast();
    rdv::test::alloc_counter_disarm();
    allocations = rdv::test::alloc_count();
    if (allocations != 0) break;
  }
  LONGS_EQUAL(0, allocations);
  CHECK(received > 50);
  CHECK(sent > 50);
  CHECK(scans == 4000);
  CHECK(profiles == 500);
}
