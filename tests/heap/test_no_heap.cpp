// Zero heap allocations after firmware init. Init happens first (it may touch the C library
// once); then the counter is armed and many scheduler frames run every firmware component that
// exists. No CppUTest macro runs while the counter is armed (CppUTest itself allocates).
// Extend `FirmwareUnderTest` as components arrive: every new component must be exercised here.
#include <array>
#include <cstdint>

#include "firmware/core/capacity.hpp"
#include "firmware/core/fmath.hpp"
#include "firmware/core/ring_buffer.hpp"
#include "firmware/core/rng.hpp"
#include "firmware/core/static_vector.hpp"
#include "firmware/core/text.hpp"
#include "firmware/sched/scheduler.hpp"
#include "tests/heap/alloc_counter.hpp"
#include "tests/support/fakes.hpp"

#include <CppUTest/TestHarness.h>

namespace {

struct FirmwareUnderTest {
  rdv::test::FakeClock* clock = nullptr;
  rdv::Pcg32 rng{1u, 2u};
  rdv::StaticVector<float, 64> samples;
  rdv::RingBuffer<std::uint32_t, 16> queue;
  double acc = 0.0;
  std::uint32_t rejected = 0;
};

void core_work(FirmwareUnderTest& f) {
  const float x = f.rng.uniform01f();
  if (f.samples.push_back(x) != rdv::Status::Ok) f.samples.clear();
  f.queue.push_overwrite(f.rng.next_u32());
  f.acc += rdv::fm::atan2(f.rng.normal(), 1.0) + rdv::fm::exp(-x) + rdv::fm::sin(x) * rdv::fm::cos(x);
  f.clock->advance(50);
}
void text_work(FirmwareUnderTest& f) {
  rdv::LineBuilder<rdv::hal::kLogLineBytes> line;
  line.put("acc=").put_fixed(f.acc, 3).put(" n=").put_u64(f.samples.size());
  f.rejected += line.truncated() ? 1u : 0u;
  f.clock->advance(20);
}

constexpr std::uint32_t kLoopHz = 50;
constexpr std::array<rdv::sched::Task<FirmwareUnderTest>, 2> kTable = {{
    {"core", &core_work, 50, 1000, 0},
    {"text", &text_work, 10, 1000, 1},
}};
RDV_CHECK_TASK_TABLE(kTable, kLoopHz, rdv::cap::kMaxTasks);

class NullLog final : public rdv::hal::LogSink {
 public:
  void write(rdv::hal::LogLevel, const char*, const char*) override { ++lines; }
  int lines = 0;
};

}  // namespace

TEST_GROUP(NoHeap){};

TEST(NoHeap, CounterSeesAnOperatorNew) {
  // The counter must be able to fail: one `new` while armed is seen.
  rdv::test::alloc_counter_arm();
  int* volatile p = new int(3);
  rdv::test::alloc_counter_disarm();
  delete p;
  CHECK(rdv::test::alloc_count() >= 1);
}

TEST(NoHeap, ZeroAllocationsAcrossTenThousandFramesAfterInit) {
  static rdv::test::FakeClock clock;  // static: firmware storage is static on the vehicle
  static NullLog log;
  static FirmwareUnderTest fw;
  fw.clock = &clock;
  static rdv::sched::Scheduler<FirmwareUnderTest, kTable.size()> sched(kTable, kLoopHz, clock, log, fw);

  rdv::test::alloc_counter_arm();
  for (int frame = 0; frame < 10000; ++frame) {
    clock.set(static_cast<rdv::hal::TimeUs>(frame) * (1000000u / kLoopHz));
    sched.run_frame();
  }
  rdv::test::alloc_counter_disarm();

  LONGS_EQUAL(0, rdv::test::alloc_count());
  LONGS_EQUAL(10000, sched.stats(0).runs);
  CHECK(log.lines > 0);  // the per-second summaries went through the log, heap-free
}
