// sil/run/cpu_model.cpp — see cpu_model.hpp. The calibration of every profile is in
// docs/vehicle.md "Task time the scheduler sees".
#include "sil/run/cpu_model.hpp"

#include <cmath>
#include <memory>

#include "firmware/app/vehicle_app.hpp"

namespace rdv::sil::run {

namespace {

// This host (x86-64, SSE2 cost layer): a cost evaluation 4.0 us (a planner slice of 1000
// evaluations took 3.1-4.9 ms in bench_app and bench_cost, docs/app.md and
// docs/performance-planner.md); the fixed cost of a task run from bench_app's mean CPU time per run
// of each task (navigation 1, sonar 3, hadcp 2, modem 4, mission 3, guidance 1, planner 16 (its
// slices included), telemetry 3 us), a sonar contact and a decoded frame 1 us each (within the
// sonar and modem tasks' means).
CpuProfile host_profile() {
  CpuProfile p;
  p.name = "host";
  p.eval_ns = 4000.0;
  p.contact_ns = 1000.0;
  p.frame_ns = 1000.0;
  p.task_run_ns = {1000.0, 2000.0, 2000.0, 3000.0, 3000.0, 1000.0, 2000.0, 3000.0};
  p.calibration = "host: bench_app task means, 4.0 us per cost evaluation";
  return p;
}

CpuProfile scaled(CpuProfile p, double k) {
  p.eval_ns *= k;
  p.contact_ns *= k;
  p.frame_ns *= k;
  for (double& t : p.task_run_ns) t *= k;
  return p;
}

}  // namespace

bool cpu_profile(const std::string& name, double scale, CpuProfile& out, std::string& error) {
  if (!std::isfinite(scale) || scale <= 0.0) {
    error = "--cpu-scale must be a finite number > 0";
    return false;
  }
  CpuProfile p = host_profile();
  if (name == "m7") {
    // Cortex-M7 at 480 MHz: 180,760 instructions per cost evaluation under qemu-system-arm -icount
    // (docs/vehicle.md "The Cortex-M7 image"), taken as 1 cycle each: 376.6 us, 94.1x the host's;
    // the rest of the work scaled by the same ratio.
    p = scaled(p, 180760.0 / 480.0 / 4.0);
    p.name = "m7";
    p.calibration = "m7: 180760 instructions per cost evaluation (qemu -icount), 480 MHz, CPI 1";
  } else if (name == "a53") {
    // A Cortex-A53-class vehicle computer (1.2 GHz, in order): not measured here; taken as 8x
    // slower than this host on all work.
    p = scaled(p, 8.0);
    p.name = "a53";
    p.calibration = "a53: assumed 8x the host (not measured)";
  } else if (name != "host") {
    error = "unknown --cpu-profile '" + name + "' (known: host, a53, m7)";
    return false;
  }
  out = scaled(p, scale);
  out.scale = scale;
  return true;
}

std::function<std::uint64_t()> work_meter(const app::VehicleApp& app, const CpuProfile& profile) {
  struct Meter {
    const app::VehicleApp* app;
    CpuProfile p;
    std::uint64_t evals = 0;       // evaluations counted so far
    std::uint64_t last_count = 0;  // the cost's counter at the last reading
  };
  auto m = std::make_shared<Meter>(Meter{&app, profile});
  return [m]() {
    const app::VehicleApp& a = *m->app;
    // The cost's counter restarts at each episode's configure: a drop means a new episode whose
    // evaluations so far are the counter itself (one done in the same task run before the
    // configure is missed, at most one per episode). The planner only offers a mutable cost():
    // read, never written.
    const std::uint64_t count = const_cast<plan::Planner&>(a.planner()).cost().evaluations();
    m->evals += count >= m->last_count ? count - m->last_count : count;
    m->last_count = count;
    const comms::LinkCounters& lc = a.link().counters();
    std::uint64_t frames = static_cast<std::uint64_t>(lc.received) + lc.duplicates + lc.stale + lc.not_for_us;
    for (std::uint32_t r : lc.rejected) frames += r;
    double ns = static_cast<double>(m->evals) * m->p.eval_ns +
                static_cast<double>(a.tracker().stats().contacts_used) * m->p.contact_ns +
                static_cast<double>(frames) * m->p.frame_ns;
    for (std::size_t i = 0; i < app::VehicleApp::task_count() && i < m->p.task_run_ns.size(); ++i)
      ns += static_cast<double>(a.task_stats(i).runs) * m->p.task_run_ns[i];
    return static_cast<std::uint64_t>(std::llround(ns));
  };
}

}  // namespace rdv::sil::run
