// sil/report/run_logs.hpp — the extra run logs the mission report needs, written by a few hooks
// in the mission runner: every accepted plan's convergence records and planned state histories,
// the truth current field at a few times, the flown (truth) states, the land mask and the run's
// limits. Strictly read-only on the firmware and the truth: it must never change what a run does.
#pragma once
#include <array>
#include <cstdint>
#include <fstream>
#include <memory>
#include <string>

#include "firmware/plan/planner.hpp"
#include "firmware/plan/cost.hpp"
#include "sil/maps/map_loader.hpp"
#include "sil/ocean/currents_truth.hpp"
#include "sil/run/scenario.hpp"
#include "sil/sim/truth.hpp"

namespace rdv::sil::report {

// Times of the truth current snapshots (currents.csv): t = 0, then every kCurrentSnapshotPeriodS.
inline constexpr double kCurrentSnapshotPeriodS = 300.0;
inline constexpr int kCurrentGrid = 15;  // 15 x 15 arrows over the map

// What the report re-evaluates an accepted plan over: the planner's records and basis and the
// firmware's world model at acceptance (from the app in this process, or from a vehicle
// program's plan report: sil/run/vehicle_link.hpp).
struct PlanDetails {
  std::uint32_t episodes = 0;
  const plan::IterationRecord* records = nullptr;
  std::uint16_t record_count = 0;
  std::uint32_t record_stride = 1;
  const plan::BSplineBasis* basis = nullptr;
  const world::CoastMap* coast = nullptr;        // null: not ready
  const world::CurrentField* current = nullptr;  // null: not ready
  const world::ObstacleForecast* forecasts = nullptr;
  std::size_t forecast_count = 0;  // 0 when the tracker is not ready
};

class ReportLogs {
 public:
  ReportLogs();
  ~ReportLogs();
  ReportLogs(const ReportLogs&) = delete;
  ReportLogs& operator=(const ReportLogs&) = delete;

  // Opens DIR/convergence.csv, states.csv, plan_summary.csv, currents.csv, flown_states.csv and
  // writes DIR/land.csv. An empty dir turns every hook into a no-op.
  void open(const std::string& dir, const run::Scenario& s, const maps::LoadedMap& map,
            const plan::PlannerConfig& planner, const std::array<double, 3>& rendezvous_point, double tr_abs_s);
  // A newly accepted plan: call in the frame the runner sees planner().current().episode change.
  // `plan_index` is the runner's plan number (the `plan` column of plans.csv).
  void plan_accepted(double t_s, std::size_t plan_index, const plan::Plan& cur, const plan::PlannerConfig& planner,
                     const PlanDetails& details);
  // Every frame after the truth has moved: the current snapshot when due, the flown states at 2 Hz
  // (every 10th frame, as follower.csv).
  void frame(double t_s, std::uint64_t frame, const sim::VehiclePose& pose, const LambVortexField* currents);
  // Writes DIR/report_meta.json (limits, map extent, rendezvous) and closes the files.
  void close(double end_s);

 private:
  struct Files;
  std::unique_ptr<Files> f_;
  std::unique_ptr<plan::RendezvousCost> cost_;  // the SIL-side copy of the cost (Fig. 18)
  std::unique_ptr<plan::TrajectoryHistory> history_;
  std::string dir_;
  double next_snapshot_s_ = 0.0;
  double prev_heading_ = 0.0;
  double prev_t_ = -1.0;
  std::uint32_t convergence_mismatch_ = 0;  // plans whose optimizer records were not readable
};

}  // namespace rdv::sil::report
