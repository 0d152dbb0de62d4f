// sched/scheduler.hpp — the cooperative, single-threaded frame scheduler (after ArduPilot's
// AP_Scheduler, with its bookkeeping sized from the task table at compile time).
// Owns: the order tasks run in within a frame, the skip-if-over-budget rule, per-task counters,
// and the once-per-second summary. Never: allocates, blocks, prints on the hot path, or reads
// any time other than the HAL clock (so the SIL owns time).
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/core/text.hpp"
#include "hal/interfaces.hpp"

namespace rdv::sched {

// One row of the timing contract: `{name, function, rate_hz, budget_us, priority}`.
template <typename Context>
struct Task {
  const char* name;
  void (*run)(Context&);
  std::uint16_t rate_hz;    // must divide the loop rate
  std::uint32_t budget_us;  // worst case allowed per run, set from target measurements
  std::uint8_t priority;    // 0 runs first; the table is listed in priority order
};

struct TaskStats {
  std::uint32_t runs = 0;
  std::uint32_t slips = 0;     // ran a whole period (or more) after it fell due
  std::uint32_t overruns = 0;  // took longer than its budget
  std::uint32_t skips = 0;     // due, but its budget exceeded the time left in the frame
  std::uint32_t max_us = 0;
  std::uint64_t total_us = 0;
  std::uint32_t mean_us() const { return runs == 0 ? 0u : static_cast<std::uint32_t>(total_us / runs); }
};

// --- compile-time checks of a task table (use RDV_CHECK_TASK_TABLE) -------------------------
// (A null function cannot be checked here: GCC's UBSan build refuses to fold a comparison of a
// function address with nullptr. The scheduler refuses such a row at run time instead.)
template <typename C, std::size_t N>
constexpr bool names_present(const std::array<Task<C>, N>& t) {
  for (const auto& task : t)
    if (task.name == nullptr || task.name[0] == '\0') return false;
  return true;
}
template <typename C, std::size_t N>
constexpr bool rates_divide_loop(const std::array<Task<C>, N>& t, std::uint32_t loop_hz) {
  for (const auto& task : t)
    if (task.rate_hz == 0 || task.rate_hz > loop_hz || loop_hz % task.rate_hz != 0) return false;
  return true;
}
template <typename C, std::size_t N>
constexpr bool budgets_fit_frame(const std::array<Task<C>, N>& t, std::uint32_t loop_hz) {
  for (const auto& task : t)
    if (task.budget_us == 0 || task.budget_us > 1000000u / loop_hz) return false;
  return true;
}
template <typename C, std::size_t N>
constexpr bool priorities_in_order(const std::array<Task<C>, N>& t) {
  for (std::size_t i = 1; i < N; ++i)
    if (t[i].priority < t[i - 1].priority) return false;
  return true;
}
// Sum over tasks of rate x budget must not exceed one second per second: otherwise the table
// promises more CPU than exists and skips are guaranteed.
template <typename C, std::size_t N>
constexpr bool utilisation_fits(const std::array<Task<C>, N>& t) {
  std::uint64_t us_per_s = 0;
  for (const auto& task : t) us_per_s += static_cast<std::uint64_t>(task.rate_hz) * task.budget_us;
  return us_per_s <= 1000000u;
}
template <typename C, std::size_t N>
constexpr std::uint64_t utilisation_us_per_s(const std::array<Task<C>, N>& t) {
  std::uint64_t us_per_s = 0;
  for (const auto& task : t) us_per_s += static_cast<std::uint64_t>(task.rate_hz) * task.budget_us;
  return us_per_s;
}

#define RDV_CHECK_TASK_TABLE(table, loop_hz, max_tasks)                                                                \
  static_assert((table).size() > 0 && (table).size() <= (max_tasks), "task table: between 1 and cap::kMaxTasks rows"); \
  static_assert(::rdv::sched::names_present(table), "task table: every row needs a name");                             \
  static_assert(::rdv::sched::rates_divide_loop(table, loop_hz),                                                       \
                "task table: every rate_hz must be positive and divide the loop rate");                                \
  static_assert(::rdv::sched::budgets_fit_frame(table, loop_hz),                                                       \
                "task table: every budget_us must be positive and fit in one frame");                                  \
  static_assert(::rdv::sched::priorities_in_order(table),                                                              \
                "task table: rows must be listed in priority order (0 first)");                                        \
  static_assert(::rdv::sched::utilisation_fits(table),                                                                 \
                "task table: sum of rate_hz * budget_us exceeds one second per second")

template <typename Context, std::size_t N>
class Scheduler {
 public:
  using Table = std::array<Task<Context>, N>;

  Scheduler(const Table& table, std::uint32_t loop_rate_hz, const hal::Clock& clock, hal::LogSink& log,
            Context& context)
      : table_(table),
        loop_rate_hz_(loop_rate_hz),
        frame_us_(loop_rate_hz == 0 ? 0u : 1000000u / loop_rate_hz),
        clock_(clock),
        log_(log),
        context_(context) {
    for (std::size_t i = 0; i < N; ++i) {
      interval_ticks_[i] = table_[i].rate_hz == 0 ? 1u : loop_rate_hz / table_[i].rate_hz;
      due_tick_[i] = 0;  // every task is due in the first frame
    }
  }

  // Runs one frame: every due task in table order, unless its budget exceeds the time left.
  void run_frame() {
    const hal::TimeUs frame_start = clock_.now_us();
    if (!started_) {
      started_ = true;
      next_summary_us_ = frame_start + 1000000u;
    }
    const hal::TimeUs frame_end = frame_start + frame_us_;
    for (std::size_t i = 0; i < N; ++i) {
      if (tick_ < due_tick_[i]) continue;
      const hal::TimeUs now = clock_.now_us();
      const hal::TimeUs left = now >= frame_end ? 0 : frame_end - now;
      TaskStats& s = stats_[i];
      if (table_[i].run == nullptr) {  // a row without a function is never run, and counted
        ++s.skips;
        due_tick_[i] = tick_ + interval_ticks_[i];
        continue;
      }
      if (table_[i].budget_us > left) {
        ++s.skips;  // stays due: it gets the next frame's chance
        continue;
      }
      if (tick_ >= due_tick_[i] + interval_ticks_[i]) ++s.slips;
      table_[i].run(context_);
      const hal::TimeUs end = clock_.now_us();
      const auto took = static_cast<std::uint32_t>(end - now);
      ++s.runs;
      s.total_us += took;
      if (took > s.max_us) s.max_us = took;
      if (took > table_[i].budget_us) ++s.overruns;
      due_tick_[i] = tick_ + interval_ticks_[i];
    }
    if (clock_.now_us() > frame_end) ++frame_overruns_;
    ++tick_;
    if (clock_.now_us() >= next_summary_us_) {
      write_summary();
      next_summary_us_ += 1000000u;
    }
  }

  const TaskStats& stats(std::size_t i) const { return stats_[i]; }
  const Task<Context>& task(std::size_t i) const { return table_[i]; }
  static constexpr std::size_t size() { return N; }
  std::uint64_t frames() const { return tick_; }
  std::uint32_t frame_overruns() const { return frame_overruns_; }
  std::uint32_t frame_us() const { return frame_us_; }
  std::uint32_t loop_rate_hz() const { return loop_rate_hz_; }
  std::uint32_t summaries_written() const { return summaries_; }

 private:
  void write_summary() {
    ++summaries_;
    const hal::TimeUs now = clock_.now_us();
    for (std::size_t i = 0; i < N; ++i) {
      const TaskStats& s = stats_[i];
      LineBuilder<hal::kLogLineBytes> line;
      line.put("t=").put_fixed(static_cast<double>(now) * 1e-6, 3).put(" task=").put(table_[i].name);
      line.put(" runs=").put_u64(s.runs).put(" slips=").put_u64(s.slips);
      line.put(" overruns=").put_u64(s.overruns).put(" skips=").put_u64(s.skips);
      line.put(" max_us=").put_u64(s.max_us).put(" mean_us=").put_u64(s.mean_us());
      line.put(" budget_us=").put_u64(table_[i].budget_us);
      log_.write(hal::LogLevel::Info, "sched", line.c_str());
    }
  }

  const Table& table_;
  std::uint32_t loop_rate_hz_;
  std::uint32_t frame_us_;
  const hal::Clock& clock_;
  hal::LogSink& log_;
  Context& context_;
  std::array<TaskStats, N> stats_{};
  std::array<std::uint64_t, N> due_tick_{};
  std::array<std::uint32_t, N> interval_ticks_{};
  std::uint64_t tick_ = 0;
  hal::TimeUs next_summary_us_ = 0;
  std::uint32_t frame_overruns_ = 0;
  std::uint32_t summaries_ = 0;
  bool started_ = false;
};

}  // namespace rdv::sched
