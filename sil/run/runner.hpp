// sil/run/runner.hpp — one SIL mission in lockstep: each step advances simulated time by one
// frame (the firmware's 50 ms), moves the truth (currents, obstacles, both vehicles), feeds the
// simulated sensors and the modem channel, plays the leader's script, then runs one scheduler
// frame of the unchanged firmware. Writes the run's logs and returns its summary. The parts it
// drives: world.hpp (built from the scenario), leader_script.hpp, truth_monitor.hpp (verdict),
// run_recorder.hpp and run_log.hpp (files); runner.cpp holds the loop and the frame's order.
// Owns: the order of the steps of a frame, hence of every random draw and floating-point
// operation (scripts/golden.sh). Never: lets a part but the firmware step change the firmware
// (the others read it), or the wall clock decide anything (wall times go to timing.json only).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "sil/run/fp_traps.hpp"
#include "sil/run/scenario.hpp"
#include "sil/run/vehicle_link.hpp"

namespace rdv::sil::run {

struct RunOptions {
  std::string out_dir;  // where logs go (created); empty: no files
  bool quiet = false;   // no per-event lines on stdout
  bool write_svg = true;
  bool fp_traps = fp_traps_default();
  // bench_app only: the clock also advances by the CPU time used within each frame, so the
  // scheduler's task counters (RunSummary::tasks) are real CPU times (sil/sim/sim_clock.hpp).
  bool cpu_timed_clock = false;  // trap FE_INVALID/DIVBYZERO/OVERFLOW in firmware code (sil/run/fp_traps.hpp)
  // The task-time model (sil/run/cpu_model.hpp; --cpu-profile / --cpu-scale): empty name = off,
  // the lockstep clock (tasks take no time) and output as without it.
  std::string cpu_profile;
  double cpu_scale = 1.0;
  // `--vehicle "<command>"`: the firmware runs in that program, over the vehicle protocol
  // (docs/vehicle.md); the output is byte-identical to the in-process run's.
  VehicleOptions vehicle;
};

struct PathRecord {  // one accepted plan, sampled, for plots and exports
  double accepted_s = 0.0;
  std::uint32_t episode = 0;
  double tf_s = 0.0;
  double cost = 0.0;
  std::uint32_t first_feasible_eval = 0;
  std::vector<std::array<double, 3>> points;
  std::vector<double> times_s;  // mission time at each point (planned)
};

struct RunSummary {
  std::string scenario;
  std::string algorithm;
  std::uint64_t seed = 0;
  // The verdict, from truth (docs/sil.md "The verdict"): met | met_late | missed | cancelled |
  // failsafe | timeout | collision | init_failed (and vehicle_fault, hang from the tools around).
  std::string outcome;
  bool success = false;   // outcome met: truth within the arrive radius in [Tr - eps, Tr + eps], no contact
  double tr_abs_s = 0.0;  // rendezvous mission time (of the request in force at the end)
  double eps_s = 0.0;
  double met_time_s = -1.0;      // truth: the first frame in the window within the radius (or -1)
  double tf_s = -1.0;            // truth: arrival time minus the first request's time (-1: never arrived)
  double arrival_error_s = 0.0;  // truth: arrival time minus Tr (early arrivals wait: below -eps and met)
  // What the truth says happened at the point, beside what the firmware claims.
  struct Contact {
    double t_s = 0.0;
    std::string with;  // "coast" or "obstacle"
    std::uint32_t obstacle = 0;
    double depth_m = 0.0;  // how far inside (obstacle) or 0 (coast: the clearance is signed)
  };
  struct Truth {
    double arrival_time_s = -1.0;            // first frame within the arrive radius of the point (-1: never)
    double distance_at_tr_m = -1.0;          // to the point at the first frame at or after Tr (-1: run ended before)
    double final_distance_m = -1.0;          // to the point at the run's last frame (from the first request on)
    double leader_distance_m = -1.0;         // follower to leader at the met frame, else at the last frame
    double min_distance_in_window_m = -1.0;  // closest to the point in [Tr - eps, Tr + eps] (-1: none)
    std::vector<Contact> contacts;
  } truth;
  struct FirmwareClaim {
    std::string outcome;       // met | met_late | failsafe | cancelled | timeout: the state machine's
    double met_time_s = -1.0;  // when it declared met (its navigation estimate within the radius)
    std::string final_state;
    // When it first heard the leader's request (-1: never): a request the modem delivers late
    // can leave less time than the route needs, and then an honest cancel is the right answer
    // (scripts/tight-window.sh grades such runs apart).
    double request_received_s = -1.0;
  } firmware;
  bool verdict_disagrees = false;  // truth's met and the firmware's met differ
  double min_coast_clearance_m = 1e9;
  double min_obstacle_clearance_m = 1e9;
  std::vector<double> min_clearance_per_obstacle_m;
  int collisions = 0;  // frames in contact with land or an obstacle (truth)
  std::uint32_t replans = 0;
  std::uint32_t plans_accepted = 0;
  std::uint32_t first_feasible_eval = 0;
  double first_plan_wall_ms = 0.0;  // not written to files (not reproducible)
  std::string cancel_reason;
  std::uint64_t frames_sent = 0, frames_lost = 0, retries = 0, given_up = 0;
  std::uint32_t sched_overruns = 0, sched_skips = 0, frame_overruns = 0;
  struct TaskTiming {  // the scheduler's counters of one task (times in us of the run's clock)
    std::string name;
    std::uint32_t budget_us = 0, runs = 0, max_us = 0, mean_us = 0, overruns = 0, skips = 0;
  };
  std::vector<TaskTiming> tasks;  // in table order; not written to files
  // How the path used the current, over the transit (mission state transit, truth): the time,
  // the distance through the water and over ground, and the mean current component along the
  // ground track (positive: the current carried the vehicle along its way; paper Sec. 6 reads
  // "making use of favourable current flows" from the figures, this measures it).
  double transit_s = 0.0, water_distance_m = 0.0, ground_distance_m = 0.0, along_track_current_mps = 0.0;
  // What HADCP earns (docs/sil.md "What HADCP earns"; sil/run/current_grader.hpp): the horizontal
  // RMS error against the truth of the initial forecast alone and of the firmware's estimate
  // (forecast plus HADCP corrections), both along the follower's track, every frame with a valid
  // navigation estimate, at the firmware's navigation position; and the forecast's error over the
  // volume when it was made (-1: no current field).
  struct CurrentError {
    double forecast_error_rms_mps = 0.0;  // asked for (currents.forecast_error_rms_mps)
    double volume_rms_mps = -1.0;         // measured over the volume at t = 0
    double amplitude = 0.0;               // the calibrated perturbation (0: the truth sampled)
    double forecast_track_rms_mps = -1.0;
    double estimate_track_rms_mps = -1.0;
    std::uint64_t samples = 0;
  } current_error;
  // The follower link's refusals by reason (what the sea and any attacker caused).
  std::uint32_t link_bad_crc = 0, link_bad_tag = 0, link_duplicates = 0, link_stale = 0, link_rejected = 0;
  std::uint32_t sensor_rejections = 0;  // NaN navigation estimates the app refused
  bool faults_configured = false;
  sim::FaultCounters faults{};  // what was injected, and what the link accepted of it
  // With the task-time model only (written to summary.json then): the profile, the frames the
  // firmware could not start because the previous one was still running, and the mission time
  // from the first request's arrival to the first accepted plan.
  std::string cpu_profile;
  double cpu_scale = 1.0;
  std::string cpu_calibration;
  std::uint64_t firmware_frames_missed = 0;
  double first_plan_latency_s = -1.0;
  double sim_time_s = 0.0;
  double wall_s = 0.0;  // not written to files (not reproducible)
  std::vector<PathRecord> plans;
};

// Runs the scenario; on a setup error returns a summary with outcome "init_failed" and `error`.
// A vehicle program that dies, hangs, sends a malformed or oversized message or refuses the
// handshake ends the run with outcome "vehicle_fault" and `error` saying what and when (the
// files written so far are closed and flushed).
RunSummary run_mission(const Scenario& scenario, const RunOptions& options, std::string& error);

// Summary as JSON (reproducible fields only).
std::string summary_json(const RunSummary& s);

}  // namespace rdv::sil::run
