// port/cortex_m7/link_check_main.cpp — the bare-metal image that proves the firmware links for
// the vehicle's MCU without the heap. It references the scheduler and every firmware component
// that exists (extend it as components arrive); the build then fails if any heap symbol is in
// the final image (see CheckNoHeap.cmake).
#include <array>
#include <cstdint>

#include "firmware/core/capacity.hpp"
#include "firmware/core/fmath.hpp"
#include "firmware/core/ring_buffer.hpp"
#include "firmware/core/rng.hpp"
#include "firmware/core/static_vector.hpp"
#include "firmware/core/text.hpp"
#include "firmware/port/cortex_m7/board_hal.hpp"
#include "firmware/sched/scheduler.hpp"

namespace {

struct Vehicle {
  rdv::Pcg32 rng{7u, 1u};
  rdv::StaticVector<float, rdv::cap::kMaxSamples> samples;
  rdv::RingBuffer<std::uint32_t, 16> events;
  volatile double sink = 0.0;
};

void core_task(Vehicle& v) {
  const double x = static_cast<double>(v.rng.uniform01f());
  if (v.samples.push_back(static_cast<float>(x)) != rdv::Status::Ok) v.samples.clear();
  v.events.push_overwrite(v.rng.next_u32());
  v.sink = v.sink + rdv::fm::atan2(v.rng.normal(), 1.0) + rdv::fm::exp(-1.0 * x) +
           rdv::fm::sin(1.0 * x) + rdv::fm::cos(1.0 * x) + rdv::fm::sqrt(1.0 * x);
}

constexpr std::uint32_t kLoopHz = 50;
constexpr std::array<rdv::sched::Task<Vehicle>, 1> kTable = {{
    {"core", &core_task, 50, 2000, 0},
}};
RDV_CHECK_TASK_TABLE(kTable, kLoopHz, rdv::cap::kMaxTasks);

rdv::port::DwtClock g_clock(480000000u);
rdv::port::RamLog g_log;
Vehicle g_vehicle;

}  // namespace

#if defined(RDV_HEAP_CANARY)
void heap_canary_allocate();  // heap_canary.cpp: the canary image must fail the heap check
#endif

extern "C" int rdv_vehicle_main() {
#if defined(RDV_HEAP_CANARY)
  heap_canary_allocate();
#endif
  g_clock.start();
  static rdv::sched::Scheduler<Vehicle, kTable.size()> scheduler(kTable, kLoopHz, g_clock, g_log, g_vehicle);
  const std::uint32_t frame_us = scheduler.frame_us();
  rdv::hal::TimeUs next = g_clock.now_us();
  for (;;) {
    while (g_clock.now_us() < next) {
    }
    scheduler.run_frame();
    next += frame_us;
  }
}
