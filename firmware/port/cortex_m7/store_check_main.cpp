// port/cortex_m7/store_check_main.cpp — the record store's power-loss sweep
// (firmware/port/store_check) on the Cortex-M7 under QEMU's mps2-an500, over the linker
// script's STORE region (slots of 256 bytes for the sweep's speed; the code is the one the host
// test runs). Prints one line through semihosting and exits QEMU with the result.
#include <cstdint>

#include "firmware/core/text.hpp"
#include "firmware/port/cortex_m7/qemu_board.hpp"
#include "firmware/port/store_check/power_loss.hpp"

extern "C" std::uint8_t _sstore[];  // cortex_m7_sections.ld: 8 KiB

namespace q = rdv::port::qemu;

extern "C" [[noreturn]] void Default_Handler() {
  q::write0("store_check error: processor fault\n");
  q::exit(false);
}

extern "C" int rdv_vehicle_main() {
  const rdv::store_check::SweepResult r = rdv::store_check::sweep(_sstore, 256);
  rdv::LineBuilder<160> l;
  l.put(r.failures == 0 ? "store_check ok: " : "store_check error: ").put_u64(r.cuts).put(" cut writes, ");
  l.put_u64(r.kept_old).put(" kept the old value, ").put_u64(r.got_new).put(" had the new one, ");
  l.put_u64(r.failures).put(" failures");
  if (r.failures != 0)
    l.put(" (first: cut ").put_i64(r.first_failure_cut).put(", history ").put_i64(r.first_failure_history).put(')');
  q::write0(l.c_str());
  q::write0("\n");
  q::exit(r.failures == 0);
}
