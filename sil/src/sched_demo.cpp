#include "sil/src/sched_demo.hpp"

#include <array>
#include <cstdio>

#include "firmware/core/capacity.hpp"
#include "firmware/core/rng.hpp"
#include "firmware/sched/scheduler.hpp"
#include "sil/sim/console_log.hpp"
#include "sil/sim/sim_clock.hpp"

namespace rdv::sil {
namespace {

using sim::ConsoleLog;
using sim::SimClock;

struct DemoContext {
  SimClock* clock = nullptr;
  Pcg32 rng;
  double load = 1.0;
};

// Each demo task consumes a seeded, jittered amount of simulated CPU time around a nominal
// cost; the planner slice occasionally spikes past its budget, as a real anytime slice can.
void consume(DemoContext& c, double nominal_us, double jitter_us) {
  double us = (nominal_us + jitter_us * c.rng.normal()) * c.load;
  if (us < 1.0) us = 1.0;
  c.clock->consume(static_cast<hal::TimeUs>(us));
}
void nav(DemoContext& c) { consume(c, 120, 20); }
void sonar(DemoContext& c) { consume(c, 300, 60); }
void hadcp(DemoContext& c) { consume(c, 250, 40); }
void modem(DemoContext& c) { consume(c, 80, 10); }
void planner(DemoContext& c) { consume(c, 9000, c.rng.uniform01() < 0.05 ? 6000 : 800); }
void mission(DemoContext& c) { consume(c, 150, 30); }
void guidance(DemoContext& c) { consume(c, 200, 30); }
void telemetry(DemoContext& c) { consume(c, 400, 100); }

constexpr std::uint32_t kLoopHz = 50;  // 20 ms frames
constexpr std::array<sched::Task<DemoContext>, 8> kDemoTable = {{
    {"navigation", &nav, 50, 300, 0},
    {"sonar", &sonar, 10, 800, 1},
    {"hadcp", &hadcp, 1, 600, 2},
    {"modem", &modem, 10, 200, 3},
    {"mission", &mission, 10, 400, 4},
    {"guidance", &guidance, 10, 500, 5},
    {"planner", &planner, 25, 12000, 6},
    {"telemetry", &telemetry, 1, 1000, 7},
}};
RDV_CHECK_TASK_TABLE(kDemoTable, kLoopHz, cap::kMaxTasks);

}  // namespace

int run_sched_demo(const SchedDemoOptions& o) {
  SimClock clock;
  ConsoleLog log(clock);
  DemoContext ctx;
  ctx.clock = &clock;
  ctx.rng = derive_rng(o.seed, 0xdeu);
  ctx.load = o.load;
  sched::Scheduler<DemoContext, kDemoTable.size()> s(kDemoTable, kLoopHz, clock, log, ctx);
  const auto frames = static_cast<std::uint64_t>(o.seconds * kLoopHz);
  std::printf("scheduler demo: %zu tasks, loop %u Hz, %.1f s simulated, seed %llu, load x%.2f\n", kDemoTable.size(),
              kLoopHz, o.seconds, static_cast<unsigned long long>(o.seed), o.load);
  for (std::uint64_t f = 0; f < frames; ++f) {
    clock.set_frame_start(f * s.frame_us());
    s.run_frame();
  }
  std::printf("\n%-11s %6s %8s %6s %6s %6s %8s %8s %9s\n", "task", "rate", "budget", "runs", "slips", "overr", "skips",
              "max_us", "mean_us");
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto& t = s.task(i);
    const auto& st = s.stats(i);
    std::printf("%-11s %4uHz %6uus %6u %6u %6u %8u %8u %9u\n", t.name, t.rate_hz, t.budget_us, st.runs, st.slips,
                st.overruns, st.skips, st.max_us, st.mean_us());
  }
  std::printf("frames %llu, frame overruns %u\n", static_cast<unsigned long long>(s.frames()), s.frame_overruns());
  return 0;
}

}  // namespace rdv::sil
