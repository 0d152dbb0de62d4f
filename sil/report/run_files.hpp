// sil/report/run_files.hpp — the files of a run directory (`rdv-sim run --out DIR`), declared
// once for the writers (sil/run/run_recorder, sil/report/run_logs) and the readers
// (sil/report/report, the tests): each CSV stream's file name and column list, and the
// writer that puts rows under that header. They cannot disagree: a row with more or fewer fields
// than its stream declares does not compile, and a reader names a column through its stream
// (kFollowerCsv["north_m"]), which does not compile for a column the stream does not declare.
// Owns: file names, column names and their order. Never: formats a value (callers print with
// sil/common/format.hpp, so the bytes of every field are theirs), quotes, or reorders.
#pragma once
#include <array>
#include <cstddef>
#include <fstream>
#include <string>
#include <string_view>

namespace rdv::sil::report {

template <std::size_t N>
struct CsvStream {
  std::string_view file;
  std::array<std::string_view, N> columns;

  // The column `name`, checked when compiled: a name this stream does not declare is not a
  // constant expression (the throw), so the reader that asks for it does not build.
  consteval std::string_view operator[](std::string_view name) const {
    for (std::string_view c : columns)
      if (c == name) return c;
    throw "not a column of this CSV stream";
  }
};

template <std::size_t N>
consteval CsvStream<N> csv_stream(std::string_view file, const char* const (&columns)[N]) {
  CsvStream<N> s{file, {}};
  for (std::size_t i = 0; i < N; ++i) s.columns[i] = columns[i];
  return s;
}

// --- the runner's streams (sil/run/run_recorder.cpp) -------------------------------------------
// The follower's truth at 2 Hz (every 10th frame); coast_clearance_m from the truth map.
inline constexpr auto kFollowerCsv =
    csv_stream("follower.csv", {"t_s", "north_m", "east_m", "depth_m", "heading_rad", "pitch_rad", "water_speed_mps",
                                "ground_speed_mps", "current_north_mps", "current_east_mps", "current_down_mps",
                                "coast_clearance_m", "mission_state"});
// The firmware's navigation estimate at 2 Hz; error_m: horizontal distance to the truth.
inline constexpr auto kNavigationCsv =
    csv_stream("navigation.csv", {"t_s", "north_m", "east_m", "depth_m", "heading_rad", "error_m"});
inline constexpr auto kSetpointCsv =
    csv_stream("setpoint.csv", {"t_s", "heading_rad", "speed_mps", "depth_m", "cross_track_m"});
inline constexpr auto kLeaderCsv = csv_stream("leader.csv", {"t_s", "north_m", "east_m", "depth_m", "course_rad"});
// Every truth obstacle at 0.5 Hz; clearance_m: the follower's distance to its physical sphere.
inline constexpr auto kObstaclesCsv = csv_stream("obstacles.csv", {"t_s", "id", "kind", "north_m", "east_m", "depth_m",
                                                                   "radius_m", "sigma_m", "boundary_m", "clearance_m"});
// The firmware tracker's forecasts at 0.5 Hz.
inline constexpr auto kTracksCsv =
    csv_stream("tracks.csv", {"t_s", "track_id", "north_m", "east_m", "depth_m", "boundary_m"});
// Every frame the channel decided, at its send time.
inline constexpr auto kModemCsv = csv_stream("modem.csv", {"t_s", "frame_id", "from", "to", "length", "range_m",
                                                           "p_delivery", "fate", "reason", "arrival_s", "bit_flips"});
// Every accepted plan's samples; `plan` numbers the plans of the run (0 = the first).
inline constexpr auto kPlansCsv =
    csv_stream("plans.csv", {"t_s", "plan", "episode", "point", "planned_t_s", "north_m", "east_m", "depth_m"});
// The scheduler's counters per task at the end of the run.
inline constexpr auto kSchedulerCsv = csv_stream(
    "scheduler.csv", {"task", "rate_hz", "budget_us", "runs", "slips", "overruns", "skips", "max_us", "mean_us"});

// --- the report's extra streams (sil/report/run_logs.cpp) ---------------------------------------
inline constexpr auto kConvergenceCsv = csv_stream(
    "convergence.csv", {"t_s", "plan", "episode", "iteration", "evaluations", "best_cost", "best_violation"});
inline constexpr auto kStatesCsv =
    csv_stream("states.csv", {"t_s", "plan", "episode", "sample", "time_s", "north_m", "east_m", "depth_m", "u_mps",
                              "v_mps", "w_mps", "theta_rad", "psi_rad", "r_radps", "ground_speed_mps"});
// min_obstacle_clearance_m is empty when no obstacle was tracked.
inline constexpr auto kPlanSummaryCsv =
    csv_stream("plan_summary.csv", {"t_s", "plan", "episode", "t0_s", "tf_s", "cost", "violation", "evaluations",
                                    "first_feasible_eval", "warm_started", "records", "record_stride",
                                    "min_coast_clearance_m", "min_obstacle_clearance_m", "sil_violation"});
inline constexpr auto kCurrentsCsv =
    csv_stream("currents.csv", {"t_s", "north_m", "east_m", "depth_m", "current_north_mps", "current_east_mps"});
inline constexpr auto kFlownStatesCsv =
    csv_stream("flown_states.csv",
               {"t_s", "depth_m", "u_mps", "v_mps", "w_mps", "theta_rad", "psi_rad", "r_radps", "water_speed_mps"});
// The land mask as row runs: north0_m is a row's lower edge, [east0_m, east1_m) its land.
inline constexpr auto kLandCsv = csv_stream("land.csv", {"north0_m", "east0_m", "east1_m"});

// --- the other files ----------------------------------------------------------------------------
inline constexpr std::string_view kSummaryJson = "summary.json";         // sil/run/runner.hpp summary_json
inline constexpr std::string_view kReportMetaJson = "report_meta.json";  // limits, map, rendezvous
inline constexpr std::string_view kEventsJsonl = "events.jsonl";         // sil/run/run_log.hpp
inline constexpr std::string_view kMapSvg = "map.svg";
inline constexpr std::string_view kMissionGeojson = "mission.geojson";

inline std::string path_in(const std::string& dir, std::string_view file) { return dir + "/" + std::string(file); }

// One CSV stream of a run (Stream: one of the k...Csv above): the header when opened, then rows
// of exactly as many fields as the stream has columns, each written with operator<< (callers
// pass strings printed by sil/common/format.hpp, integers or names).
template <const auto& Stream>
class CsvWriter {
 public:
  static constexpr std::size_t kColumns = Stream.columns.size();

  // Opens DIR/<file> and writes the header; with an empty dir nothing is opened and every row
  // is dropped (a run without an output directory).
  void open(const std::string& dir) {
    if (dir.empty()) return;
    f_.open(path_in(dir, Stream.file));
    for (std::size_t i = 0; i < kColumns; ++i) f_ << (i == 0 ? "" : ",") << Stream.columns[i];
    f_ << '\n';
  }
  template <typename... T>
  void row(const T&... v) {
    static_assert(sizeof...(T) == kColumns, "a row has one field per column of its stream (run_files.hpp)");
    if (!f_.is_open() || !f_) return;
    bool first = true;
    ((f_ << (first ? "" : ",") << v, first = false), ...);
    f_ << '\n';
  }

 private:
  std::ofstream f_;
};

}  // namespace rdv::sil::report
