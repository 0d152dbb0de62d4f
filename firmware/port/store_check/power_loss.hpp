// port/store_check/power_loss.hpp — the power-loss sweep of the record store (firmware/store),
// as plain heap-free code so that the same sweep runs in the host test (tests/store) and in the
// Cortex-M7 image under QEMU over the linker script's STORE region (docs/vehicle.md "The
// persistent store").
// Owns: a medium that loses power after a given number of byte operations, and the sweep. Never:
// allocates, or touches memory outside the region it is given.
#pragma once
#include <cstddef>
#include <cstdint>

#include "firmware/store/record_store.hpp"

namespace rdv::store_check {

// Two slots at `bytes` that lose power after `budget` byte operations (an erased or programmed
// byte each; budget < 0: never). The byte being programmed at the cut keeps only some of its new
// bits (NOR programming clears bits: old & new & pattern); nothing happens after the cut.
class CutMedium final : public store::StoreMedium {
 public:
  CutMedium(std::uint8_t* bytes, std::size_t slot_bytes) : bytes_(bytes), slot_(slot_bytes) {}
  std::size_t slot_bytes() const override { return slot_; }
  void read(std::uint8_t slot, std::size_t offset, std::uint8_t* out, std::size_t n) const override;
  bool erase(std::uint8_t slot) override;
  bool program(std::uint8_t slot, std::size_t offset, const std::uint8_t* data, std::size_t n) override;
  void cut_after(long ops, std::uint8_t pattern) {
    budget_ = ops;
    pattern_ = pattern;
    cut_ = false;
  }
  void power_on() { budget_ = -1; }
  long ops() const { return ops_; }

 private:
  bool tick();
  std::uint8_t* bytes_;
  std::size_t slot_;
  long budget_ = -1;
  long ops_ = 0;
  std::uint8_t pattern_ = 0xff;
  bool cut_ = false;
};

struct SweepResult {
  std::uint32_t cuts = 0;          // interrupted stores tried (every byte x patterns x histories)
  std::uint32_t kept_old = 0;      // restarts that found the last committed value
  std::uint32_t got_new = 0;       // restarts that found the new value
  std::uint32_t failures = 0;      // anything else (garbage, a lost record, a store that broke)
  long first_failure_cut = -1;     // the cut of the first failure
  int first_failure_history = -1;  // and its starting state
};

// From three starting states (no record; one commit; both slots written), a store of a new value
// is cut after every number of byte operations of its erase and program, with three patterns of
// the half-programmed byte. After each cut the region is mounted again (a restart): the value
// must be the last committed one (always, when the cut came before the program's last byte) or
// the new one, the other record intact, and the next store must commit. `region` holds
// 2 x slot_bytes bytes; its content is overwritten.
SweepResult sweep(std::uint8_t* region, std::size_t slot_bytes);

}  // namespace rdv::store_check
