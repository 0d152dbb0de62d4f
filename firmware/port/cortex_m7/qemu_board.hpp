// port/cortex_m7/qemu_board.hpp — what the images run under QEMU's mps2-an500 (Cortex-M7) use of
// the board: Arm semihosting (text out, exit with a status) and the CMSDK APB timer 0 as the
// instruction counter under `-icount shift=0`. Never: used by a vehicle image (semihosting's
// BKPT faults without a debugger), allocates, or blocks.
#pragma once
#include <cstdint>

namespace rdv::port::qemu {

// Arm semihosting (the "Semihosting for AArch32 and AArch64" spec): BKPT 0xAB with the operation
// in r0 and its argument block in r1. QEMU serves it with -semihosting-config enable=on.
inline std::uint32_t semihost(std::uint32_t op, const void* arg) {
  register std::uint32_t r0 __asm__("r0") = op;
  register const void* r1 __asm__("r1") = arg;
  __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}
inline void write0(const char* text) { (void)semihost(0x04u, text); }  // SYS_WRITE0
// SYS_EXIT: ADP_Stopped_ApplicationExit makes QEMU exit 0, any other reason exit 1.
[[noreturn]] inline void exit(bool ok) {
  (void)semihost(0x18u, reinterpret_cast<const void*>(ok ? 0x20026u : 0x20023u));
  for (;;) {}
}

// CMSDK APB timer 0 (0x40000000): a 32-bit down-counter at the board clock. Under -icount
// shift=0 QEMU's virtual clock moves 1 ns per instruction and the timer ticks at 25 MHz, so a
// tick is 40 instructions (checked at start by calibrate(): a loop of known length).
class Timer0 {
 public:
  static void start() {
    reg(0x8) = 0xffffffffu;  // RELOAD
    reg(0x4) = 0xffffffffu;  // VALUE
    reg(0x0) = 1u;           // CTRL: enable, clock from PCLK
  }
  // Ticks since start(); valid for 2^32 ticks (~170 s of virtual time).
  static std::uint32_t ticks() { return 0xffffffffu - reg(0x4); }

 private:
  static volatile std::uint32_t& reg(std::uint32_t offset) {
    return *reinterpret_cast<volatile std::uint32_t*>(0x40000000u + offset);
  }
};

// Ticks taken by `iterations` x 4 instructions (a subs/bne loop with two nops): the ratio says
// how many instructions one tick is.
inline std::uint32_t calibrate(std::uint32_t iterations) {
  const std::uint32_t t0 = Timer0::ticks();
  __asm__ volatile(
      "1: nop\n"
      "   nop\n"
      "   subs %0, %0, #1\n"
      "   bne 1b\n"
      : "+r"(iterations)
      :
      : "cc");
  return Timer0::ticks() - t0;
}

}  // namespace rdv::port::qemu
