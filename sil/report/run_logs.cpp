#include "sil/report/run_logs.hpp"

#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "firmware/core/fmath.hpp"
#include "firmware/plan/planner.hpp"
#include "sil/common/format.hpp"
#include "sil/report/run_files.hpp"

namespace rdv::sil::report {
namespace {

constexpr int kCostDigits = 7;  // significant digits of costs and violations: they span many decades

}  // namespace

struct ReportLogs::Files {
  CsvWriter<kConvergenceCsv> convergence;
  CsvWriter<kStatesCsv> states;
  CsvWriter<kPlanSummaryCsv> plan_summary;
  CsvWriter<kCurrentsCsv> currents;
  CsvWriter<kFlownStatesCsv> flown;
  nlohmann::json meta;
  std::uint16_t rows = 0, cols = 0;
  double cell_m = 0.0;
};

ReportLogs::ReportLogs() = default;
ReportLogs::~ReportLogs() = default;

void ReportLogs::open(const std::string& dir, const run::Scenario& s, const maps::LoadedMap& map,
                      const plan::PlannerConfig& pc, const std::array<double, 3>& rendezvous_point, double tr_abs_s) {
  dir_ = dir;
  if (dir.empty()) return;
  f_ = std::make_unique<Files>();
  cost_ = std::make_unique<plan::RendezvousCost>();
  history_ = std::make_unique<plan::TrajectoryHistory>();
  f_->rows = map.rows;
  f_->cols = map.cols;
  f_->cell_m = map.meta.cell_m > 0.0 ? map.meta.cell_m : map.cell_m;
  f_->convergence.open(dir);
  f_->states.open(dir);
  f_->plan_summary.open(dir);
  f_->currents.open(dir);
  f_->flown.open(dir);

  // The land mask as row runs (row 0 is north; its lower edge is at (rows - 1) * cell).
  CsvWriter<kLandCsv> land;
  land.open(dir);
  for (int r = 0; r < map.rows; ++r) {
    int c = 0;
    while (c < map.cols) {
      if (map.water[static_cast<std::size_t>(r) * map.cols + c] != 0) {
        ++c;
        continue;
      }
      int c1 = c;
      while (c1 < map.cols && map.water[static_cast<std::size_t>(r) * map.cols + c1] == 0) ++c1;
      land.row(fixed((map.rows - 1 - r) * f_->cell_m, 1), fixed(c * f_->cell_m, 1), fixed(c1 * f_->cell_m, 1));
      c = c1;
    }
  }

  nlohmann::json& m = f_->meta;
  m["scenario"] = s.name;
  m["description"] = s.description;
  m["algorithm"] = s.algorithm;
  m["seed"] = s.seed;
  m["map"] = {{"rows", map.rows},
              {"cols", map.cols},
              {"cell_m", f_->cell_m},
              {"north_extent_m", map.rows * f_->cell_m},
              {"east_extent_m", map.cols * f_->cell_m},
              {"name", map.meta.name}};
  m["limits"] = {{"speed_mps", pc.limits.speed_mps},     {"u_max_mps", pc.limits.u_max_mps},
                 {"v_max_mps", pc.limits.v_max_mps},     {"theta_max_rad", pc.limits.theta_max_rad},
                 {"r_max_radps", pc.limits.r_max_radps}, {"depth_min_m", pc.limits.depth_min_m},
                 {"depth_max_m", pc.limits.depth_max_m}};
  m["planner"] = {{"population", pc.optimizer.population},
                  {"iterations", pc.optimizer.iterations},
                  {"control_points", pc.control_points},
                  {"route", pc.route},
                  {"route_obstacles", pc.route_obstacles},
                  {"route_fit", pc.route_fit},
                  {"max_control_points", pc.max_control_points},
                  {"samples", pc.samples},
                  {"evaluations_per_slice", pc.evaluations_per_slice}};
  m["start"] = {s.follower.start[0], s.follower.start[1], s.follower.start[2]};
  m["rendezvous_point"] = {rendezvous_point[0], rendezvous_point[1], rendezvous_point[2]};
  m["request_time_s"] = s.rendezvous.request_time_s;
  m["tr_s"] = s.rendezvous.tr_s;
  m["tr_abs_s"] = tr_abs_s;
  m["eps_s"] = s.rendezvous.eps_s;
  if (s.rendezvous.new_request_time_s >= 0.0) {
    m["new_request_time_s"] = s.rendezvous.new_request_time_s;
    m["new_point"] = {s.rendezvous.new_point[0], s.rendezvous.new_point[1], s.rendezvous.new_point[2]};
    m["new_tr_abs_s"] = s.rendezvous.new_request_time_s + s.rendezvous.new_tr_s;
  }
  m["current_snapshot_period_s"] = kCurrentSnapshotPeriodS;
  m["current_update_period_s"] = s.currents_enabled ? s.currents.update_period_s : 0.0;
  m["states_source"] =
      "planned states: each accepted plan's control points evaluated with a SIL-side plan::RendezvousCost configured "
      "like the planner's (same basis, problem, limits, weights) over the firmware's world model at acceptance";
}

void ReportLogs::plan_accepted(double t_s, std::size_t plan_index, const plan::Plan& cur, const plan::PlannerConfig& pc,
                               const PlanDetails& d) {
  if (!f_) return;
  // The optimizer still holds this episode's records when the planner has not begun another
  // one (the mission task starts episodes before the planner task runs, never after it in a
  // frame); otherwise the records would belong to a later episode and are not written. The
  // plan's evaluations also count the route seed fit's, which come before the optimizer's
  // (Plan::evaluations): the records are shifted by them, so that they end at the plan's count.
  const std::uint32_t last_eval = d.record_count > 0 ? d.records[d.record_count - 1].evaluations : 0;
  const bool records_ok = d.episodes == cur.episode && d.record_count > 0 && last_eval <= cur.evaluations;
  const std::uint32_t fit_evals = records_ok ? cur.evaluations - last_eval : 0;
  if (records_ok) {
    for (std::uint16_t i = 0; i < d.record_count; ++i) {
      const plan::IterationRecord& r = d.records[i];
      f_->convergence.row(fixed(t_s, 3), plan_index, cur.episode, i * d.record_stride, r.evaluations + fit_evals,
                          general(static_cast<double>(r.best_cost), kCostDigits),
                          general(static_cast<double>(r.best_violation), kCostDigits));
    }
  } else {
    ++convergence_mismatch_;
  }

  // Planned states (Fig. 18): the cost is deterministic and read-only on the world, so a second
  // instance configured like the planner's reproduces the histories the guidance follows.
  plan::WorldView wv;
  wv.coast = d.coast;
  wv.current = d.current;
  wv.obstacle_count = d.forecast_count;
  wv.obstacles = d.forecasts;
  float sil_violation = -1.0f;
  if (cost_->configure(*d.basis, cur.problem, pc.limits, pc.weights, wv) == Status::Ok) {
    const plan::CostBreakdown b = cost_->evaluate_controls(cur.control_m, history_.get());
    sil_violation = b.violation;
    const plan::TrajectoryHistory& h = *history_;
    for (std::uint16_t k = 0; k < h.samples; ++k) {
      f_->states.row(fixed(t_s, 3), plan_index, cur.episode, k, fixed(static_cast<double>(cur.t0_s + h.t_s[k]), 2),
                     fixed(static_cast<double>(h.position_m[k].x()), 2),
                     fixed(static_cast<double>(h.position_m[k].y()), 2),
                     fixed(static_cast<double>(h.position_m[k].z()), 2), fixed(static_cast<double>(h.u_mps[k]), 4),
                     fixed(static_cast<double>(h.v_mps[k]), 4), fixed(static_cast<double>(h.w_mps[k]), 4),
                     fixed(static_cast<double>(h.theta_rad[k]), 5), fixed(static_cast<double>(h.psi_rad[k]), 5),
                     fixed(static_cast<double>(h.r_radps[k]), 6), fixed(static_cast<double>(h.ground_speed_mps[k]), 4));
    }
  }
  const plan::CostBreakdown& b = cur.breakdown;
  f_->plan_summary.row(
      fixed(t_s, 3), plan_index, cur.episode, fixed(static_cast<double>(cur.t0_s), 2),
      fixed(static_cast<double>(b.tf_s), 2), general(static_cast<double>(b.total), kCostDigits),
      general(static_cast<double>(b.violation), kCostDigits), cur.evaluations,
      cur.first_feasible_evaluation == 0xffffffffu ? -1 : static_cast<long long>(cur.first_feasible_evaluation),
      cur.warm_started ? 1 : 0, records_ok ? d.record_count : 0, d.record_stride,
      fixed(static_cast<double>(b.min_coast_clearance_m), 1),
      b.min_obstacle_clearance_m < 1e29f ? fixed(static_cast<double>(b.min_obstacle_clearance_m), 1) : "",
      general(static_cast<double>(sil_violation), kCostDigits));
}

void ReportLogs::frame(double t_s, std::uint64_t frame, const sim::VehiclePose& pose, const LambVortexField* currents) {
  if (!f_) return;
  if (currents != nullptr && t_s + 1e-9 >= next_snapshot_s_) {
    // The truth field at the follower's depth: the field moves in time (Eq. 22), not the grid.
    const double dn = f_->rows * f_->cell_m / kCurrentGrid, de = f_->cols * f_->cell_m / kCurrentGrid;
    for (int i = 0; i < kCurrentGrid; ++i)
      for (int j = 0; j < kCurrentGrid; ++j) {
        const double n = (i + 0.5) * dn, e = (j + 0.5) * de;
        const CurrentVelocity c = currents->velocity(n, e, pose.position_m.z());
        // Position and depth to 1 mm: near a vortex core the field changes by ~1e-4 m/s over a few
        // centimetres, and a reader re-sampling it (test_sil_report) needs the point used.
        f_->currents.row(fixed(next_snapshot_s_, 1), fixed(n, 3), fixed(e, 3), fixed(pose.position_m.z(), 3),
                         fixed(c.u_mps, 4), fixed(c.v_mps, 4));
      }
    next_snapshot_s_ += kCurrentSnapshotPeriodS;
  }
  const double r =
      prev_t_ >= 0.0 && t_s > prev_t_ ? fm::wrap_pi(pose.heading_rad - prev_heading_) / (t_s - prev_t_) : 0.0;
  prev_heading_ = pose.heading_rad;
  prev_t_ = t_s;
  if (frame % 10 != 0) return;
  // Body-frame components of the ground velocity, as the cost defines u, v, w (docs/model.md).
  const Eigen::Vector3d& g = pose.ground_velocity_mps;
  const double cp = std::cos(pose.heading_rad), sp = std::sin(pose.heading_rad);
  const double ct = std::cos(pose.pitch_rad), st = std::sin(pose.pitch_rad);
  const double u = g.x() * cp * ct + g.y() * sp * ct - g.z() * st;
  const double v = -g.x() * sp + g.y() * cp;
  const double w = g.x() * cp * st + g.y() * sp * st + g.z() * ct;
  f_->flown.row(fixed(t_s, 2), fixed(pose.position_m.z(), 2), fixed(u, 4), fixed(v, 4), fixed(w, 4),
                fixed(pose.pitch_rad, 5), fixed(pose.heading_rad, 5), fixed(r, 6), fixed(pose.water_speed_mps, 3));
}

void ReportLogs::close(double end_s) {
  if (!f_) return;
  f_->meta["end_s"] = end_s;
  f_->meta["convergence_unreadable_plans"] = convergence_mismatch_;
  std::ofstream m(path_in(dir_, kReportMetaJson));
  m << f_->meta.dump(2) << '\n';
  f_.reset();
}

}  // namespace rdv::sil::report
