#include "sil/sim/sim_clock.hpp"

#include <ctime>

namespace rdv::sil::sim {

namespace {
hal::TimeUs thread_cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<hal::TimeUs>(ts.tv_sec) * 1000000u + static_cast<hal::TimeUs>(ts.tv_nsec / 1000);
}
}  // namespace

void SimClock::set_frame_start(hal::TimeUs t_us) {
  if (meter_) {
    work_at_frame_ns_ = meter_();
    if (last_us_ > now_us_) now_us_ = last_us_;  // a frame longer than its period ends late
  }
  if (cpu_timed_) {
    cpu_at_frame_us_ = thread_cpu_us();
    if (last_us_ > now_us_) now_us_ = last_us_;  // a frame longer than its period ends late
  }
  if (t_us > now_us_) now_us_ = t_us;
}

hal::TimeUs SimClock::cpu_timed_now() const {
  const hal::TimeUs t = now_us_ + (thread_cpu_us() - cpu_at_frame_us_);
  if (t > last_us_) last_us_ = t;
  return last_us_;
}

hal::TimeUs SimClock::modelled_now() const {
  const hal::TimeUs t = now_us_ + (meter_() - work_at_frame_ns_) / 1000u;
  if (t > last_us_) last_us_ = t;
  return last_us_;
}

}  // namespace rdv::sil::sim
