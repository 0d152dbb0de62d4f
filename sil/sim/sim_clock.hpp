// sil/sim/sim_clock.hpp — the SIL owns time: a lockstep clock that moves only when the
// simulator steps it (and, for workload models, when a simulated task consumes time).
// Owns: the simulated time of one run. Never: reads the wall clock, or goes backwards.
// One exception, for bench_app only (set_cpu_timed): within a frame the clock also advances by the
// thread CPU time used since the frame started, so that the scheduler's per-task counters measure
// real CPU time; a run in that mode is a measurement, not a lockstep run (scripts/golden.sh never
// uses it).
// The task-time model (set_work_meter; rdv-sim run --cpu-profile / --cpu-scale, sil/run/cpu_model.hpp):
// within a frame the clock also advances by the modelled time of the work the firmware has done
// since the frame started (cost evaluations, tracker updates, frames decoded, task runs), read
// from a meter of the firmware's own counters: deterministic, so a run stays byte-reproducible.
// A frame that ends after the next frame boundary keeps the processor busy (busy_at): the runner
// then leaves the firmware out of the frames it would have started in.
#pragma once
#include <cstdint>
#include <functional>
#include <utility>

#include "hal/interfaces.hpp"

namespace rdv::sil::sim {

class SimClock final : public hal::Clock {
 public:
  hal::TimeUs now_us() const override {
    if (meter_) return modelled_now();
    return cpu_timed_ ? cpu_timed_now() : now_us_;
  }
  // Start of frame k: time jumps to the frame boundary (never backwards).
  void set_frame_start(hal::TimeUs t_us);
  // Simulated CPU time used by a task (workload models in demos and tests).
  void consume(hal::TimeUs us) { now_us_ += us; }
  // bench_app's timing mode (header): off by default.
  void set_cpu_timed(bool on) { cpu_timed_ = on; }
  // The task-time model (header): `work_ns` returns the modelled nanoseconds of all work so far
  // (never decreasing). Empty: off (the lockstep clock).
  void set_work_meter(std::function<std::uint64_t()> work_ns) { meter_ = std::move(work_ns); }
  bool modelled() const { return static_cast<bool>(meter_); }
  // The last frame's work runs past t_us: the processor cannot start a frame at t_us.
  bool busy_at(hal::TimeUs t_us) const { return meter_ && last_us_ > t_us; }

 private:
  hal::TimeUs cpu_timed_now() const;
  hal::TimeUs modelled_now() const;
  std::function<std::uint64_t()> meter_;
  std::uint64_t work_at_frame_ns_ = 0;  // the meter at the last set_frame_start
  hal::TimeUs now_us_ = 0;
  bool cpu_timed_ = false;
  hal::TimeUs cpu_at_frame_us_ = 0;  // thread CPU time at the last set_frame_start
  mutable hal::TimeUs last_us_ = 0;  // the largest time returned (never backwards)
};

}  // namespace rdv::sil::sim
