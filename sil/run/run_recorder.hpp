// sil/run/run_recorder.hpp — the files a run writes beside its log (run_log.hpp: log.txt,
// events.jsonl): the CSV streams of the follower, its navigation estimate and setpoint, the
// leader, the truth obstacles, the firmware's tracks, the channel's frames and the accepted
// plans (columns declared once in sil/report/run_files.hpp, shared with the report that reads
// them); the report's extra streams (sil/report/run_logs.hpp); and at the end summary.json,
// scheduler.csv, map.svg and mission.geojson.
// Owns: the open files, the accepted plans as sampled (RunSummary::plans), the flown path, the
// channel's frame counts. Never: changes the world or the firmware (it only reads them), or
// judges the run (sil/run/truth_monitor.hpp does); without an output directory it writes nothing
// but still keeps the plans and counts the summary needs.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "firmware/plan/bspline.hpp"
#include "sil/report/run_files.hpp"
#include "sil/report/run_logs.hpp"
#include "sil/run/runner.hpp"
#include "sil/run/world.hpp"
#include "sil/sim/modem_channel.hpp"
#include "sil/sim/truth.hpp"
#include "sil/sim/vehicles.hpp"

namespace rdv::sil::run {

class RunRecorder {
 public:
  RunRecorder(const RunOptions& opt, const Scenario& s, const World& w);
  // A frame the channel settled: its modem.csv row, the frame counts, a "message_lost" event.
  void channel_frame(const sim::FrameRecord& rec, RunSummary& sum);
  // After the firmware's frame at t: a newly accepted plan, sampled with the firmware's own
  // basis (read-only), into plans.csv, the report logs and sum.plans. first_plan_wall_s: the
  // firmware's wall time so far towards its first plan.
  void plans(double t, double first_plan_wall_s, RunSummary& sum);
  // The streams of frame f at t: the report logs every frame, the follower, navigation,
  // setpoint and leader at 2 Hz (every 10th frame), obstacles and tracks at 0.5 Hz.
  void streams(std::uint64_t f, double t, const sim::VehiclePose& pose, const sim::LeaderState& leader,
               double coast_clearance_m);
  // At the end of the run (sim_time_s simulated): report_meta.json and the report logs closed.
  void close_report_logs(double sim_time_s) { report_logs_.close(sim_time_s); }
  // summary.json, scheduler.csv, map.svg (unless opt.write_svg is off) and mission.geojson (for
  // a map with a UTM georeference); `point`: the last rendezvous point the leader asked for.
  void finish(const RunSummary& sum, const std::array<double, 3>& point);

 private:
  const RunOptions& opt_;
  const Scenario& s_;
  const World& w_;
  report::CsvWriter<report::kFollowerCsv> follower_;
  report::CsvWriter<report::kNavigationCsv> nav_;
  report::CsvWriter<report::kSetpointCsv> setpoint_;
  report::CsvWriter<report::kLeaderCsv> leader_;
  report::CsvWriter<report::kObstaclesCsv> obstacles_;
  report::CsvWriter<report::kTracksCsv> tracks_;
  report::CsvWriter<report::kModemCsv> modem_;
  report::CsvWriter<report::kPlansCsv> plans_;
  report::ReportLogs report_logs_;
  plan::BSplineBasis basis_;
  std::uint32_t last_episode_ = 0;
  std::vector<std::array<double, 3>> flown_;  // the follower's truth at 2 Hz
};

}  // namespace rdv::sil::run
