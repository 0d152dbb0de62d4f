// sil/src/sched_demo.hpp — the scheduler on the SIL clock with a seeded synthetic workload:
// shows the task table, the skip rule and the counters before the full SIL mission exists.
#pragma once
#include <cstdint>

namespace rdv::sil {

struct SchedDemoOptions {
  double seconds = 10.0;
  std::uint64_t seed = 1;
  double load = 1.0;  // scales every task's simulated execution time
};

int run_sched_demo(const SchedDemoOptions& options);

}  // namespace rdv::sil
