// port/cortex_m7/plan_check_main.cpp — the plan check (firmware/port/plan_check) as a bare-metal
// image for QEMU's mps2-an500: prints the same "plan_check" lines as the host and aarch64
// programs, plus "icount" lines (instructions under -icount shift=0), through semihosting, and
// exits QEMU with the result. RDV_PLAN_CHECK_FULL selects the paper's full budget.
//   qemu-system-arm -M mps2-an500 -nographic -icount shift=0 -semihosting-config enable=on,target=native
//                   -kernel rdv_plan_check.elf
#include <cstdint>

#include "firmware/core/text.hpp"
#include "firmware/port/cortex_m7/qemu_board.hpp"
#include "firmware/port/plan_check/plan_check.hpp"

namespace {

namespace q = rdv::port::qemu;

std::uint32_t g_per_tick = 40;  // instructions per timer tick, from the calibration

void line(const char* text) {
  q::write0(text);
  q::write0("\n");
}
std::uint64_t instructions() { return static_cast<std::uint64_t>(q::Timer0::ticks()) * g_per_tick; }

}  // namespace

// A fault (or any unexpected exception) ends the run with a failure instead of parking the core
// in a loop QEMU would never leave.
extern "C" [[noreturn]] void Default_Handler() {
  q::write0("plan_check error: processor fault\n");
  q::exit(false);
}

extern "C" int rdv_vehicle_main() {
  q::Timer0::start();
  constexpr std::uint32_t kLoops = 1000000u;  // 4 million instructions
  const std::uint32_t ticks = q::calibrate(kLoops);
  rdv::LineBuilder<120> l;
  l.put("icount calibration ").put_u64(4u * kLoops).put(" instructions = ").put_u64(ticks).put(" timer ticks");
  line(l.c_str());
  if (ticks != 0) g_per_tick = (4u * kLoops + ticks / 2) / ticks;
  rdv::plan_check::Output out;
  out.line = line;
  out.instructions = instructions;
#if defined(RDV_PLAN_CHECK_FULL)
  const bool ok = rdv::plan_check::run(rdv::plan_check::Budget::Full, out);
#else
  const bool ok = rdv::plan_check::run(rdv::plan_check::Budget::Short, out);
#endif
  q::exit(ok);
}
