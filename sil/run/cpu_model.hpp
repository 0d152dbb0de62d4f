// sil/run/cpu_model.hpp — the task-time model of the SIL (rdv-sim run --cpu-profile NAME,
// --cpu-scale K; docs/vehicle.md "Task time the scheduler sees"): each firmware task is charged
// modelled time for the work it did, read from the firmware's own counters (cost evaluations,
// sonar contacts the tracker used, modem frames the link decoded, task runs), so that the
// scheduler's budgets, skips and overruns act on the real firmware in a lockstep run.
// Owns: the profiles (ns per unit of work) with their calibration, and the meter that turns the
// counters into modelled nanoseconds. Never: reads a clock (the model is deterministic: the same
// run gives the same bytes), or changes the firmware.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace rdv::app {
class VehicleApp;
}

namespace rdv::sil::run {

struct CpuProfile {
  std::string name;                 // host, a53, m7 (or "host" with --cpu-scale alone)
  double scale = 1.0;               // --cpu-scale: every cost below times this
  double eval_ns = 0.0;             // one cost evaluation (RendezvousCost, S = 64)
  double contact_ns = 0.0;          // one sonar contact used by the tracker
  double frame_ns = 0.0;            // one modem frame decoded by the link (CRC, MAC, fields)
  std::vector<double> task_run_ns;  // fixed cost of one run of each task, in table order
  std::string calibration;          // where the figures come from (written to summary.json)
};

// The profile of that name (host, a53, m7), times `scale`; false with a message naming the
// known profiles, or a scale that is not finite and positive.
bool cpu_profile(const std::string& name, double scale, CpuProfile& out, std::string& error);

// The meter for SimClock::set_work_meter: modelled nanoseconds of all the app's work so far,
// never decreasing. The app must outlive it.
std::function<std::uint64_t()> work_meter(const app::VehicleApp& app, const CpuProfile& profile);

}  // namespace rdv::sil::run
