// sil/sim/sim_clock.hpp — the SIL owns time: a lockstep clock that moves only when the
// simulator steps it (and, for workload models, when a simulated task consumes time).
// Owns: the simulated time of one run. Never: reads the wall clock, or goes backwards.
// One exception, for bench_app only (set_cpu_timed): within a frame the clock also advances by the
// thread CPU time used since the frame started, so that the scheduler's per-task counters measure
// real CPU time; a run in that mode is a measurement, not a lockstep run (scripts/golden.sh never
// uses it).
#pragma once
#include <cstdint>

#include "hal/interfaces.hpp"

namespace rdv::sil::sim {

class SimClock final : public hal::Clock {
 public:
  hal::TimeUs now_us() const override { return cpu_timed_ ? cpu_timed_now() : now_us_; }
  // Start of frame k: time jumps to the frame boundary (never backwards).
  void set_frame_start(hal::TimeUs t_us);
  // Simulated CPU time used by a task (workload models in demos and tests).
  void consume(hal::TimeUs us) { now_us_ += us; }
  // bench_app's timing mode (header): off by default.
  void set_cpu_timed(bool on) { cpu_timed_ = on; }

 private:
  hal::TimeUs cpu_timed_now() const;
  hal::TimeUs now_us_ = 0;
  bool cpu_timed_ = false;
  hal::TimeUs cpu_at_frame_us_ = 0;  // thread CPU time at the last set_frame_start
  mutable hal::TimeUs last_us_ = 0;  // the largest time returned (never backwards)
};

}  // namespace rdv::sil::sim
