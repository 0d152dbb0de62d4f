// The scheduler against a fake clock: rates, every counter (runs, slips, overruns, skips, max,
// mean), the skip-if-over-budget rule and the once-per-second summary.
#include <array>
#include <string>

#include "firmware/core/capacity.hpp"
#include "firmware/sched/scheduler.hpp"
#include "tests/support/fakes.hpp"

#include <CppUTest/TestHarness.h>

using rdv::sched::Scheduler;
using rdv::sched::Task;
using rdv::test::FakeClock;
using rdv::test::RecordingLog;

namespace {
// Each task, when run, advances the fake clock by its scripted cost (the "work" it does).
struct Ctx {
  FakeClock* clock = nullptr;
  std::uint32_t cost_us[4] = {0, 0, 0, 0};
  int order[64] = {};
  int n = 0;
};
template <int I>
void work(Ctx& c) {
  c.clock->advance(c.cost_us[I]);
  if (c.n < 64) c.order[c.n++] = I;
}

constexpr std::uint32_t kLoopHz = 100;  // 10 ms frames
constexpr std::array<Task<Ctx>, 3> kTable = {{
    {"fast", &work<0>, 100, 2000, 0},
    {"medium", &work<1>, 50, 3000, 1},
    {"slow", &work<2>, 10, 4000, 2},
}};
RDV_CHECK_TASK_TABLE(kTable, kLoopHz, rdv::cap::kMaxTasks);

// Drives frames the way the SIL does: frame k starts at k * 10 ms, whatever the tasks took.
template <typename S>
void run_frames(S& s, FakeClock& clock, int frames) {
  for (int f = 0; f < frames; ++f) {
    clock.set(s.frames() * 10000u);
    s.run_frame();
  }
}
}  // namespace

TEST_GROUP(SchedulerTable){};

TEST(SchedulerTable, ConstexprChecksCatchBadTables) {
  // Compile-time: a table that breaks a rule cannot pass RDV_CHECK_TASK_TABLE.
  constexpr std::array<Task<Ctx>, 2> bad_rate = {{{"a", &work<0>, 30, 100, 0}, {"b", &work<1>, 50, 100, 1}}};
  static_assert(!rdv::sched::rates_divide_loop(bad_rate, kLoopHz));
  constexpr std::array<Task<Ctx>, 2> bad_order = {{{"a", &work<0>, 10, 100, 2}, {"b", &work<1>, 50, 100, 1}}};
  static_assert(!rdv::sched::priorities_in_order(bad_order));
  constexpr std::array<Task<Ctx>, 1> too_long = {{{"a", &work<0>, 10, 20000, 0}}};
  static_assert(!rdv::sched::budgets_fit_frame(too_long, kLoopHz));
  constexpr std::array<Task<Ctx>, 2> too_busy = {{{"a", &work<0>, 100, 9000, 0}, {"b", &work<1>, 100, 9000, 1}}};
  static_assert(!rdv::sched::utilisation_fits(too_busy));
  constexpr std::array<Task<Ctx>, 1> unnamed = {{{"", &work<0>, 10, 10, 0}}};
  static_assert(!rdv::sched::names_present(unnamed));
  static_assert(rdv::sched::utilisation_us_per_s(kTable) == 100u * 2000 + 50u * 3000 + 10u * 4000);
}

TEST_GROUP(Scheduler) {
  FakeClock clock;
  RecordingLog log;
  Ctx ctx;
  void setup() override { ctx.clock = &clock; }
};

TEST(Scheduler, RunsEachTaskAtItsRateInPriorityOrder) {
  Scheduler<Ctx, 3> s(kTable, kLoopHz, clock, log, ctx);
  run_frames(s, clock, 100);  // one second
  LONGS_EQUAL(100, s.stats(0).runs);
  LONGS_EQUAL(50, s.stats(1).runs);
  LONGS_EQUAL(10, s.stats(2).runs);
  LONGS_EQUAL(0, s.stats(0).skips + s.stats(1).skips + s.stats(2).skips);
  LONGS_EQUAL(0, ctx.order[0]);  // first frame: fast, medium, slow
  LONGS_EQUAL(1, ctx.order[1]);
  LONGS_EQUAL(2, ctx.order[2]);
  LONGS_EQUAL(0, ctx.order[3]);  // second frame: fast only
  LONGS_EQUAL(0, ctx.order[4]);  // third frame: fast, medium
  LONGS_EQUAL(1, ctx.order[5]);
}

TEST(Scheduler, OverrunIsCountedAndMaxMeanAreMeasured) {
  ctx.cost_us[0] = 1500;  // within budget 2000
  Scheduler<Ctx, 3> s(kTable, kLoopHz, clock, log, ctx);
  run_frames(s, clock, 4);
  ctx.cost_us[0] = 2500;  // over budget
  run_frames(s, clock, 1);
  const auto& st = s.stats(0);
  LONGS_EQUAL(5, st.runs);
  LONGS_EQUAL(1, st.overruns);
  LONGS_EQUAL(2500, st.max_us);
  LONGS_EQUAL((4 * 1500 + 2500) / 5, st.mean_us());
  LONGS_EQUAL(0, s.stats(1).overruns);
}

TEST(Scheduler, TaskWhoseBudgetExceedsTimeLeftIsSkippedAndStaysDue) {
  // fast eats 8 ms of the 10 ms frame: medium (budget 3 ms) cannot fit, slow (4 ms) neither.
  ctx.cost_us[0] = 8000;
  Scheduler<Ctx, 3> s(kTable, kLoopHz, clock, log, ctx);
  run_frames(s, clock, 1);
  LONGS_EQUAL(1, s.stats(0).runs);
  LONGS_EQUAL(1, s.stats(0).overruns);
  LONGS_EQUAL(0, s.stats(1).runs);
  LONGS_EQUAL(1, s.stats(1).skips);
  LONGS_EQUAL(1, s.stats(2).skips);
  ctx.cost_us[0] = 100;  // load goes away: the skipped tasks run in the very next frame
  run_frames(s, clock, 1);
  LONGS_EQUAL(1, s.stats(1).runs);
  LONGS_EQUAL(1, s.stats(2).runs);
  LONGS_EQUAL(1, s.stats(1).skips);
}

TEST(Scheduler, TaskWhoseBudgetFitsTheTimeLeftExactlyRuns) {
  // fast takes 7 ms: exactly medium's 3 ms budget is left, so medium runs; slow (4 ms) does not.
  ctx.cost_us[0] = 7000;
  Scheduler<Ctx, 3> s(kTable, kLoopHz, clock, log, ctx);
  run_frames(s, clock, 1);
  LONGS_EQUAL(1, s.stats(1).runs);
  LONGS_EQUAL(0, s.stats(1).skips);
  LONGS_EQUAL(1, s.stats(2).skips);
}

TEST(Scheduler, SlipCountedWhenATaskRunsAWholePeriodLate) {
  // medium (every 2 frames) is starved for 3 frames, so it runs >= one period after falling due.
  ctx.cost_us[0] = 8000;
  Scheduler<Ctx, 3> s(kTable, kLoopHz, clock, log, ctx);
  run_frames(s, clock, 3);
  LONGS_EQUAL(3, s.stats(1).skips);
  LONGS_EQUAL(0, s.stats(1).slips);
  ctx.cost_us[0] = 100;
  run_frames(s, clock, 1);
  LONGS_EQUAL(1, s.stats(1).runs);
  LONGS_EQUAL(1, s.stats(1).slips);
  run_frames(s, clock, 4);  // back on schedule: no further slips
  LONGS_EQUAL(3, s.stats(1).runs);
  LONGS_EQUAL(1, s.stats(1).slips);
}

TEST(Scheduler, OneSummaryPerSecondThroughTheHalLog) {
  ctx.cost_us[1] = 3500;  // medium overruns every run
  Scheduler<Ctx, 3> s(kTable, kLoopHz, clock, log, ctx);
  run_frames(s, clock, 99);
  LONGS_EQUAL(0, log.lines.size());
  run_frames(s, clock, 102);  // frames up to t = 2.00 s
  LONGS_EQUAL(2, s.summaries_written());
  LONGS_EQUAL(6, log.lines.size());  // three tasks x two summaries
  STRCMP_EQUAL("sched", log.lines[1].component.c_str());
  CHECK(log.lines[1].text.find("task=medium") != std::string::npos);
  CHECK(log.lines[1].text.find("overruns=51") != std::string::npos);
  CHECK(log.lines[1].text.find("max_us=3500") != std::string::npos);
}

TEST(Scheduler, RowWithoutFunctionIsNeverRunButCounted) {
  static const std::array<Task<Ctx>, 2> table = {{{"ok", &work<0>, 100, 1000, 0}, {"null", nullptr, 100, 1000, 1}}};
  Scheduler<Ctx, 2> s(table, kLoopHz, clock, log, ctx);
  run_frames(s, clock, 3);
  LONGS_EQUAL(3, s.stats(0).runs);
  LONGS_EQUAL(0, s.stats(1).runs);
  LONGS_EQUAL(3, s.stats(1).skips);
}

TEST(Scheduler, FrameOverrunCountedWhenTasksOverfillTheFrame) {
  ctx.cost_us[0] = 1900;
  ctx.cost_us[1] = 2900;
  ctx.cost_us[2] = 6000;  // slow overruns its 4 ms budget and the frame
  Scheduler<Ctx, 3> s(kTable, kLoopHz, clock, log, ctx);
  run_frames(s, clock, 1);
  LONGS_EQUAL(1, s.frame_overruns());
  LONGS_EQUAL(1, s.stats(2).overruns);
}
