// sil/run/firmware_scope.hpp — hooks around the firmware's frames in the SIL loop. The
// whole-mission heap test installs them to count allocations inside firmware frames only; the
// SIL's own work done inside a frame (its log sink, which keeps lines) steps outside the scope.
// That SIL work also runs with floating-point traps suspended (sil/run/fp_traps.hpp).
#pragma once
#include "sil/run/fp_traps.hpp"

namespace rdv::sil::run {

struct FirmwareFrameHooks {
  void (*enter)() = nullptr;  // before each firmware frame
  void (*leave)() = nullptr;  // after it
};
FirmwareFrameHooks& firmware_frame_hooks();
bool inside_firmware_frame();
void set_inside_firmware_frame(bool inside);

// Suspends the firmware scope for SIL-side work called from inside a firmware frame.
class SilWorkInsideFirmwareFrame {
 public:
  SilWorkInsideFirmwareFrame() : was_inside_(inside_firmware_frame()) {
    if (was_inside_ && firmware_frame_hooks().leave != nullptr) firmware_frame_hooks().leave();
  }
  ~SilWorkInsideFirmwareFrame() {
    if (was_inside_ && firmware_frame_hooks().enter != nullptr) firmware_frame_hooks().enter();
  }
  SilWorkInsideFirmwareFrame(const SilWorkInsideFirmwareFrame&) = delete;
  SilWorkInsideFirmwareFrame& operator=(const SilWorkInsideFirmwareFrame&) = delete;

 private:
  bool was_inside_;
  FpTrapPause fp_traps_paused_;  // no-op unless the frame runs with traps on
};

}  // namespace rdv::sil::run
