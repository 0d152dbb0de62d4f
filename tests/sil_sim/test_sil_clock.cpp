// The SIL clock's task-time model (sil/sim/sim_clock.hpp set_work_meter): within a frame the
// clock advances by the modelled work since the frame started, never goes backwards, and a frame
// whose work runs past the next boundary keeps the processor busy until it ends.
#include <cstdint>

#include "sil/sim/sim_clock.hpp"

#include <CppUTest/TestHarness.h>

using rdv::sil::sim::SimClock;

TEST_GROUP(SimClockModel){};

TEST(SimClockModel, WithoutAMeterTheClockIsLockstep) {
  SimClock c;
  c.set_frame_start(50000);
  LONGS_EQUAL(50000, c.now_us());
  CHECK_FALSE(c.busy_at(50000));
  CHECK_FALSE(c.modelled());
}

TEST(SimClockModel, WorkAdvancesTheClockInsideTheFrame) {
  SimClock c;
  std::uint64_t work_ns = 7000000;  // work before the first frame is not charged to it
  c.set_work_meter([&work_ns] { return work_ns; });
  CHECK_TRUE(c.modelled());
  c.set_frame_start(0);
  LONGS_EQUAL(0, c.now_us());
  work_ns += 1500;  // 1.5 us: the clock moves in whole microseconds
  LONGS_EQUAL(1, c.now_us());
  work_ns += 10000000;  // 10 ms of work
  LONGS_EQUAL(10001, c.now_us());
  CHECK_FALSE(c.busy_at(50000));
  c.set_frame_start(50000);  // the next frame starts at its boundary
  LONGS_EQUAL(50000, c.now_us());
  work_ns += 2000;
  LONGS_EQUAL(50002, c.now_us());
}

TEST(SimClockModel, AFrameLongerThanItsPeriodKeepsTheProcessorBusy) {
  SimClock c;
  std::uint64_t work_ns = 0;
  c.set_work_meter([&work_ns] { return work_ns; });
  c.set_frame_start(0);
  work_ns += 120000000;  // 120 ms in a 50 ms frame
  LONGS_EQUAL(120000, c.now_us());
  CHECK_TRUE(c.busy_at(50000));
  CHECK_TRUE(c.busy_at(100000));
  CHECK_FALSE(c.busy_at(150000));
  c.set_frame_start(50000);  // never backwards: the clock stays at the late end
  LONGS_EQUAL(120000, c.now_us());
  c.set_frame_start(150000);
  LONGS_EQUAL(150000, c.now_us());
}
