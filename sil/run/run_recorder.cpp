#include "sil/run/run_recorder.hpp"

#include <cmath>
#include <fstream>
#include <string>

#include "sil/common/format.hpp"
#include "sil/geo/geojson.hpp"
#include "sil/plot/svg.hpp"

namespace rdv::sil::run {
namespace {

using report::path_in;

// map.svg: land, the truth current at the start, the obstacles, every plan, the flown path.
void write_svg(const World& w, const Scenario& s, const RunSummary& sum,
               const std::vector<std::array<double, 3>>& flown, const std::array<double, 3>& point,
               const std::string& path) {
  plot::Viewport vp;
  vp.x0 = 0.0;
  vp.x1 = w.map.cols * w.map.cell_m;
  vp.y0 = 0.0;
  vp.y1 = w.map.rows * w.map.cell_m;
  vp.width_px = 700;
  vp.height_px = 700 * (vp.y1 - vp.y0) / (vp.x1 - vp.x0);
  plot::Svg svg(vp);
  svg.rect_px(0, 0, vp.width_px, vp.height_px, "fill:#dbe9f6");
  const double cell = w.map.cell_m;
  for (int r = 0; r < w.map.rows; ++r) {  // land as row runs
    int c = 0;
    while (c < w.map.cols) {
      if (w.map.water[static_cast<std::size_t>(r) * w.map.cols + c] != 0) {
        ++c;
        continue;
      }
      int c1 = c;
      while (c1 < w.map.cols && w.map.water[static_cast<std::size_t>(r) * w.map.cols + c1] == 0) ++c1;
      svg.rect(c * cell, (w.map.rows - 1 - r) * cell, (c1 - c) * cell, cell, "fill:#c8a36a;stroke:none");
      c = c1;
    }
  }
  if (w.currents) {  // the truth current at the start, at the follower's depth
    LambVortexField field = *w.currents;
    field.advance_to(0.0);
    const double step = (vp.x1 - vp.x0) / 18.0;
    for (double n = step / 2; n < vp.y1; n += step)
      for (double e = step / 2; e < vp.x1; e += step) {
        const CurrentVelocity c = field.velocity(n, e, s.follower.start[2]);
        svg.arrow(e, n, c.v_mps * step * 0.6, c.u_mps * step * 0.6, "stroke:#3a6ea5;stroke-width:1;fill:none");
      }
  }
  for (const TruthObstacle& o : w.obstacles->obstacles()) {
    svg.circle(o.initial_position_m.y(), o.initial_position_m.x(), o.nominal_radius_m + 2 * o.sigma0_m,
               "fill:none;stroke:#2e8b57;stroke-dasharray:3,2");
    svg.circle(o.position_m.y(), o.position_m.x(), o.boundary_m(), "fill:#2e8b57;fill-opacity:0.25;stroke:#2e8b57");
  }
  for (std::size_t i = 0; i < sum.plans.size(); ++i) {
    std::vector<double> xs, ys;
    for (const auto& p : sum.plans[i].points) {
      xs.push_back(p[1]);
      ys.push_back(p[0]);
    }
    svg.polyline(xs, ys,
                 i == 0 ? "stroke:#e07b00;stroke-width:2;stroke-dasharray:6,3" : "stroke:#f0b060;stroke-width:1");
  }
  std::vector<double> fx, fy;
  for (const auto& p : flown) {
    fx.push_back(p[1]);
    fy.push_back(p[0]);
  }
  svg.polyline(fx, fy, "stroke:#b0171f;stroke-width:2.5");
  svg.circle(s.follower.start[1], s.follower.start[0], 30, "fill:#b0171f");
  svg.rect(point[1] - 30, point[0] - 30, 60, 60, "fill:#ffd700;stroke:#000");
  svg.text_px(8, vp.height_px + 16,
              s.name + " / " + sum.algorithm + " / seed " + std::to_string(sum.seed) + ": " + sum.outcome,
              "font-size:13px");
  svg.text_px(8, vp.height_px + 34,
              "red: flown; orange dashed: first plan; light orange: re-plans; green: obstacles (2-sigma); "
              "blue: current at start; yellow: rendezvous",
              "font-size:11px");
  svg.write(path, 44);
}

// mission.geojson in WGS84 (PROJ, from the map's UTM metadata) for QGIS; a map without a UTM
// georeference (open water) has nothing to export to.
void write_geojson(const World& w, const Scenario& s, const RunSummary& sum,
                   const std::vector<std::array<double, 3>>& flown, const std::array<double, 3>& point,
                   const std::string& path) {
  const hal::MapView view = w.map.view();
  if (view.utm_zone == 0) return;
  geo::MapGeoref georef;
  std::string gerr;
  if (georef.open(view, gerr)) {
    std::vector<geo::GeoPath> paths;
    for (std::size_t i = 0; i < sum.plans.size(); ++i)
      paths.push_back(geo::planned_path(static_cast<int>(i), sum.plans[i].accepted_s, sum.plans[i].tf_s,
                                        sum.plans[i].cost, sum.plans[i].points));
    paths.push_back(geo::flown_path(flown));
    std::vector<geo::GeoCircle> circles;
    for (const TruthObstacle& o : w.obstacles->obstacles()) {
      geo::GeoCircle c;
      c.id = o.id;
      c.kind = to_string(o.kind);
      c.north_m = o.position_m.x();
      c.east_m = o.position_m.y();
      c.radius_m = o.nominal_radius_m;
      c.sigma_m = o.sigma_m;
      c.t_s = sum.sim_time_s;
      circles.push_back(c);
    }
    std::vector<geo::GeoPoint> points{geo::start_point(s.follower.start[0], s.follower.start[1]),
                                      geo::rendezvous_point(point[0], point[1], w.tr_abs_s)};
    const nlohmann::json fc = geo::make_feature_collection(georef, paths, circles, points, gerr);
    if (!fc.is_null()) (void)geo::write_geojson(path, fc, gerr);
  }
  if (!gerr.empty()) w.log->event("sil", {{"type", "geojson_failed"}, {"error", gerr}});
}

void write_scheduler(const VehicleView& v, const std::string& dir) {
  report::CsvWriter<report::kSchedulerCsv> sc;
  sc.open(dir);
  for (std::size_t i = 0; i < app::VehicleApp::task_count(); ++i) {
    const auto& t = app::VehicleApp::task(i);
    const auto& st = v.task_stats(i);
    sc.row(t.name, t.rate_hz, t.budget_us, st.runs, st.slips, st.overruns, st.skips, st.max_us, st.mean_us());
  }
}

}  // namespace

RunRecorder::RunRecorder(const RunOptions& opt, const Scenario& s, const World& w) : opt_(opt), s_(s), w_(w) {
  const std::string& dir = opt.out_dir;
  follower_.open(dir);
  nav_.open(dir);
  setpoint_.open(dir);
  leader_.open(dir);
  obstacles_.open(dir);
  tracks_.open(dir);
  modem_.open(dir);
  plans_.open(dir);
  // The report's logs (convergence, planned and flown states, current snapshots, land mask,
  // limits): read-only hooks, no-ops without an output directory.
  report_logs_.open(dir, s, w.map, w.config.planner, w.rendezvous_point, w.tr_abs_s);
  (void)basis_.init(w.config.planner.control_points, w.config.planner.degree, w.config.planner.samples);
}

void RunRecorder::channel_frame(const sim::FrameRecord& rec, RunSummary& sum) {
  modem_.row(fixed(rec.send_us * 1e-6, 3), rec.id, sim::to_string(rec.from), sim::to_string(rec.to),
             static_cast<int>(rec.length), fixed(rec.range_m, 1), fixed(rec.p_delivery, 4),
             rec.fate == sim::FrameFate::Delivered ? "delivered" : "lost", static_cast<int>(rec.reason),
             fixed(rec.arrival_us * 1e-6, 3), rec.bit_flips);
  ++sum.frames_sent;
  if (rec.fate == sim::FrameFate::Lost) {
    ++sum.frames_lost;
    w_.log->event("channel", {{"type", "message_lost"},
                              {"frame", rec.id},
                              {"from", sim::to_string(rec.from)},
                              {"range_m", std::round(rec.range_m)}});
  }
}

void RunRecorder::plans(double t, double first_plan_wall_s, RunSummary& sum) {
  const VehicleView& v = *w_.vehicle;
  const plan::Plan& cur = v.current_plan();
  if (!cur.valid || cur.episode == last_episode_) return;
  last_episode_ = cur.episode;
  PathRecord pr;
  pr.accepted_s = t;
  pr.episode = cur.episode;
  pr.tf_s = cur.breakdown.tf_s;
  pr.cost = cur.breakdown.total;
  pr.first_feasible_eval = cur.first_feasible_evaluation;
  // The route front-end chooses the number of control points per cold episode: the plan's own.
  if (cur.control_count != basis_.control_points())
    (void)basis_.init(cur.control_count, w_.config.planner.degree, w_.config.planner.samples);
  Vec3f pts[cap::kMaxSamples];
  basis_.evaluate(cur.control_m, pts);
  for (std::uint16_t k = 0; k < basis_.samples(); ++k) {
    pr.points.push_back({pts[k].x(), pts[k].y(), pts[k].z()});
    plans_.row(fixed(t, 3), sum.plans.size(), cur.episode, k, "", fixed(pts[k].x(), 2), fixed(pts[k].y(), 2),
               fixed(pts[k].z(), 2));
  }
  if (sum.plans.empty()) {
    sum.first_feasible_eval = cur.first_feasible_evaluation;
    sum.first_plan_wall_ms = first_plan_wall_s * 1e3;
  }
  report_logs_.plan_accepted(t, sum.plans.size(), cur, w_.config.planner,
                             v.plan_details());  // before push_back: the plan's number
  sum.plans.push_back(std::move(pr));
}

void RunRecorder::streams(std::uint64_t f, double t, const sim::VehiclePose& pose, const sim::LeaderState& leader,
                          double coast_clearance_m) {
  const VehicleView& v = *w_.vehicle;
  report_logs_.frame(t, f, pose, w_.currents.get());
  const Eigen::Vector3d& p = pose.position_m;
  if (f % 10 == 0) {
    const Eigen::Vector3d c = w_.current_at(p.x(), p.y(), p.z());
    follower_.row(fixed(t, 2), fixed(p.x(), 2), fixed(p.y(), 2), fixed(p.z(), 2), fixed(pose.heading_rad, 4),
                  fixed(pose.pitch_rad, 4), fixed(pose.water_speed_mps, 3),
                  fixed(pose.ground_velocity_mps.head<2>().norm(), 3), fixed(c.x(), 3), fixed(c.y(), 3),
                  fixed(c.z(), 4), fixed(coast_clearance_m, 1), mission::to_string(v.state()));
    const hal::NavEstimate& n = v.nav();
    nav_.row(fixed(t, 2), fixed(n.north_m, 2), fixed(n.east_m, 2), fixed(n.depth_m, 2), fixed(n.heading_rad, 4),
             fixed(std::hypot(n.north_m - p.x(), n.east_m - p.y()), 2));
    const hal::AutopilotSetpoint& sp = v.setpoint();
    setpoint_.row(fixed(t, 2), fixed(sp.heading_rad, 4), fixed(sp.speed_mps, 3), fixed(sp.depth_m, 2),
                  fixed(v.cross_track_m(), 2));
    leader_.row(fixed(t, 2), fixed(leader.position_m.x(), 2), fixed(leader.position_m.y(), 2),
                fixed(leader.position_m.z(), 2), fixed(leader.course_rad, 4));
    flown_.push_back({p.x(), p.y(), p.z()});
  }
  if (f % 40 == 0) {
    for (std::size_t i = 0; i < w_.obstacles->size(); ++i) {
      const TruthObstacle& o = (*w_.obstacles)[i];
      obstacles_.row(fixed(t, 2), o.id, to_string(o.kind), fixed(o.position_m.x(), 2), fixed(o.position_m.y(), 2),
                     fixed(o.position_m.z(), 2), fixed(o.nominal_radius_m, 2), fixed(o.sigma_m, 2),
                     fixed(o.boundary_m(), 2), fixed((p - o.position_m).norm() - o.nominal_radius_m, 1));
    }
    world::ObstacleForecast fc[cap::kMaxTracks];
    const std::size_t nf = v.forecasts(fc, cap::kMaxTracks);
    for (std::size_t i = 0; i < nf; ++i)
      tracks_.row(fixed(t, 2), fc[i].track_id, fixed(fc[i].position_m.x(), 2), fixed(fc[i].position_m.y(), 2),
                  fixed(fc[i].position_m.z(), 2), fixed(fc[i].boundary_at(static_cast<float>(t)), 2));
  }
}

void RunRecorder::finish(const RunSummary& sum, const std::array<double, 3>& point) {
  const std::string& dir = opt_.out_dir;
  if (dir.empty()) return;
  std::ofstream sj(path_in(dir, report::kSummaryJson));
  sj << summary_json(sum) << '\n';
  write_scheduler(*w_.vehicle, dir);
  if (opt_.write_svg) write_svg(w_, s_, sum, flown_, point, path_in(dir, report::kMapSvg));
  write_geojson(w_, s_, sum, flown_, point, path_in(dir, report::kMissionGeojson));
}

}  // namespace rdv::sil::run
