// sil/sim/sim_clock.hpp — the SIL owns time: a lockstep clock that moves only when the
// simulator steps it (and, for workload models, when a simulated task consumes time).
// Owns: the simulated time of one run. Never: reads the wall clock, or goes backwards.
#pragma once
#include <cstdint>

#include "hal/interfaces.hpp"

namespace rdv::sil::sim {

class SimClock final : public hal::Clock {
 public:
  hal::TimeUs now_us() const override { return now_us_; }
  // Start of frame k: time jumps to the frame boundary (never backwards).
  void set_frame_start(hal::TimeUs t_us);
  // Simulated CPU time used by a task (workload models in demos and tests).
  void consume(hal::TimeUs us) { now_us_ += us; }

 private:
  hal::TimeUs now_us_ = 0;
};

}  // namespace rdv::sil::sim
