// sil/run/fp_traps.hpp — floating-point traps around the firmware's code in SIL runs (issue 7,
// item 4): inside an FpTrapScope an invalid operation, a division by zero or an overflow raises
// SIGFPE, and the handler names the exception, the code address and the simulated time, then ends
// the process with kFpTrapExitCode, so a NaN or inf the firmware makes cannot travel silently.
// Never: traps SIL code (truth, sensors, logs may make inf sentinels), hangs, or fails a run on
// hardware that cannot trap (one warning line, then the run continues without traps).
#pragma once
#include <cstdint>

namespace rdv::sil::run {

inline constexpr int kFpTrapExitCode = 70;  // EX_SOFTWARE: distinct from the runner's 0/1/2

// The build's default for RunOptions::fp_traps: on in Debug builds (RDV_SIL_FP_TRAPS_DEFAULT=1,
// set by sil/run/sil.cmake), off otherwise.
bool fp_traps_default();

// Whether this thread's hardware accepts trap enables (probed once; aarch64 may refuse, and
// qemu-user never traps). False after the one-line warning was printed.
bool fp_traps_supported();

// Installs the SIGFPE handler (once per process; an FpTrapScope does it on first use).
void install_fp_trap_handler();

// What the handler reports as the trapped code's context: `where` (a string literal, e.g. "a
// firmware frame") at simulated time t_us. The runner sets it before the firmware's init and
// before each frame; a plain store, cheap enough for every frame.
void set_fp_trap_context(const char* where, std::uint64_t t_us);

// How many FpTrapScopes armed the traps in this process (tests check that a mission's frames ran
// with traps on, not merely that nothing trapped).
std::uint64_t fp_trap_scopes_armed();

// Traps on for the scope's lifetime when `enabled` (and the hardware can): on entry clears the
// exception flags (a pending x87 flag would otherwise fire at the next x87 instruction) and
// enables FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW; on exit restores the previous enables and
// clears the flags. Per thread, like the floating-point environment. Nests with FpTrapPause.
class FpTrapScope {
 public:
  explicit FpTrapScope(bool enabled);
  ~FpTrapScope();
  FpTrapScope(const FpTrapScope&) = delete;
  FpTrapScope& operator=(const FpTrapScope&) = delete;

 private:
  int previous_ = -1;  // < 0: the scope did nothing
};

// Suspends whatever traps are on for SIL-side work called from inside a firmware frame (the log
// sink, through SilWorkInsideFirmwareFrame). No-op when no trap is enabled.
class FpTrapPause {
 public:
  FpTrapPause();
  ~FpTrapPause();
  FpTrapPause(const FpTrapPause&) = delete;
  FpTrapPause& operator=(const FpTrapPause&) = delete;

 private:
  int paused_ = 0;
};

}  // namespace rdv::sil::run
