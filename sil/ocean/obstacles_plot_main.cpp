// rdv-obstacleplot: a picture of the three obstacle kinds over time (paper Eq. 16-18) and of the
// firmware tracker following them from simulated noisy sonar contacts. Host tool for docs/.
//   rdv-obstacleplot --seed 1 --out docs/img/obstacles.svg
// Prints a summary (tracker statistics, estimate error, 2-sigma calibration) on stdout.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "firmware/core/fmath.hpp"
#include "firmware/core/rng.hpp"
#include "firmware/world/obstacle_tracker.hpp"
#include "sil/ocean/obstacles_truth.hpp"
#include "sil/plot/svg.hpp"

namespace {

using rdv::Vec3d;
using rdv::sil::ObstacleKind;

// A stand-in current for the picture (the real field is sil/ocean/currents_truth): three Lamb
// vortices (paper Eq. 20) with fixed parameters, so this tool depends on nothing else in work.
Vec3d demo_current(double n, double e, double) {
  struct V {
    double n, e, l, g;
  };
  static const V vs[] = {{1200, 1500, 500, 3000}, {2500, 2400, 700, -4000}, {800, 2900, 400, 2000}};
  Vec3d c = Vec3d::Zero();
  for (const V& v : vs) {
    const double dx = n - v.n, dy = e - v.e, r2 = dx * dx + dy * dy + 1e-9;
    const double f = v.g / (2.0 * rdv::fm::kPi * r2) * (1.0 - rdv::fm::exp(-r2 / (v.l * v.l)));
    c.x() += -f * dy;
    c.y() += f * dx;
  }
  return c;
}

const char* kind_colour(ObstacleKind k) {
  switch (k) {
    case ObstacleKind::QuasiStatic: return "#1f77b4";
    case ObstacleKind::Moving: return "#d62728";
    case ObstacleKind::Dynamic: return "#2ca02c";
  }
  return "#000";
}

struct Panel {
  double ox, oy;  // canvas offset of the panel's (east 0, north 0)
};

// One forward-looking sonar on the vehicle: truth -> hal::SonarScan with seeded noise.
struct DemoSonar {
  double max_range_m = 200.0, half_fov_rad = 1.05, half_vfov_rad = 0.35;
  double range_sigma_m = 1.0, bearing_sigma_rad = 0.01, elevation_sigma_rad = 0.01, radius_sigma_m = 2.0;
  double p_detect = 0.9, p_false = 0.3;
  rdv::Pcg32 rng;

  rdv::hal::SonarScan ping(const rdv::sil::ObstacleTruth& truth, const rdv::hal::NavEstimate& nav, double t_s) {
    rdv::hal::SonarScan scan;
    scan.time_us = static_cast<rdv::hal::TimeUs>(std::llround(t_s * 1e6));
    const Vec3d veh(nav.north_m, nav.east_m, nav.depth_m);
    auto add = [&](double range, double bearing, double elev, double radius) {
      if (scan.count >= rdv::hal::kSonarMaxContacts) return;
      auto& c = scan.contacts[scan.count++];
      c.range_m = static_cast<float>(range);
      c.bearing_rad = static_cast<float>(bearing);
      c.elevation_rad = static_cast<float>(elev);
      c.radius_m = static_cast<float>(std::max(0.5, radius));
    };
    for (const auto& o : truth.obstacles()) {
      const Vec3d rel = o.position_m - veh;
      const double range = rel.norm();
      const double bearing = rdv::fm::wrap_pi(rdv::fm::atan2(rel.y(), rel.x()) - nav.heading_rad);
      const double elev = rdv::fm::atan2(-rel.z(), std::hypot(rel.x(), rel.y()));
      if (range > max_range_m || std::fabs(bearing) > half_fov_rad || std::fabs(elev) > half_vfov_rad) continue;
      if (rng.uniform01() > p_detect) continue;
      add(range + rng.normal(0.0, range_sigma_m), bearing + rng.normal(0.0, bearing_sigma_rad),
          elev + rng.normal(0.0, elevation_sigma_rad), o.radius_m + rng.normal(0.0, radius_sigma_m));
    }
    if (rng.uniform01() < p_false)  // one clutter echo anywhere in the beam
      add(rng.uniform(5.0, max_range_m), rng.uniform(-half_fov_rad, half_fov_rad),
          rng.uniform(-half_vfov_rad, half_vfov_rad), rng.uniform(1.0, 10.0));
    return scan;
  }
};

rdv::world::ObstacleTracker g_tracker;  // static storage, as on the vehicle

struct PlotOptions {
  std::uint64_t seed = 1;
  std::string out = "docs/img/obstacles.svg";
  double duration_s = 1700.0;
  int per_kind = 6;
  double zoom_m = 900.0, zoom_at = 0.3;
};

// Scenario: vehicle leg from the south-west to the north-east of the 3.5 km volume (docs/model.md).
const Vec3d kStart(300.0, 300.0, 100.0), kDest(3200.0, 3200.0, 100.0);
constexpr int kSnapshots = 4;

rdv::sil::ObstacleTruth make_truth(const PlotOptions& opt) {
  std::vector<rdv::sil::ObstacleTruthParams> groups;
  for (ObstacleKind k : {ObstacleKind::QuasiStatic, ObstacleKind::Moving, ObstacleKind::Dynamic}) {
    rdv::sil::ObstacleTruthParams p;
    p.kind = k;
    p.count = opt.per_kind;
    p.start_m = kStart;
    p.destination_m = kDest;
    p.lateral_sigma_m = 120.0;
    p.depth_sigma_m = 5.0;
    p.seed = opt.seed;
    groups.push_back(p);
  }
  return rdv::sil::ObstacleTruth(groups);
}

// What the run leaves for the picture and the summary.
struct Trace {
  std::vector<std::vector<Vec3d>> truth_path;  // every 10th step
  std::vector<Vec3d> veh_path;
  std::map<int, std::vector<Vec3d>> est_path;  // track id -> estimated centres
  std::map<int, rdv::world::ObstacleForecast> last_forecast;
  std::vector<std::vector<std::pair<Vec3d, double>>> snap =
      std::vector<std::vector<std::pair<Vec3d, double>>>(kSnapshots);  // (centre, boundary)
  double err_sum = 0.0, err_n = 0.0, inside = 0.0, sig_sum = 0.0;
  double seen_err = 0.0, seen_n = 0.0, seen_inside = 0.0;  // tracks with a contact in this ping
  std::map<int, double> birth_miss;  // track id -> distance to the nearest truth boundary at confirmation
};

// Each forecast of this step against the truth: error to the nearest truth centre, and whether
// that centre is inside 2 sigma.
void score_forecasts(const rdv::sil::ObstacleTruth& truth, const rdv::hal::SonarScan& scan, Trace& tr) {
  rdv::world::ObstacleForecast fc[rdv::cap::kMaxTracks];
  const std::size_t n = g_tracker.forecasts(fc, rdv::cap::kMaxTracks);
  for (std::size_t j = 0; j < n; ++j) {
    const Vec3d c = fc[j].position_m.cast<double>();
    tr.est_path[fc[j].track_id].push_back(c);
    tr.last_forecast[fc[j].track_id] = fc[j];
    double best = 1e18;
    double surface = 1e18;
    for (const auto& o : truth.obstacles()) {
      best = std::min(best, (o.position_m - c).norm());
      surface = std::min(surface, (o.position_m - c).norm() - o.boundary_m());
    }
    tr.birth_miss.emplace(fc[j].track_id, surface);  // first forecast only
    tr.err_sum += best;
    tr.err_n += 1.0;
    tr.sig_sum += fc[j].sigma0_m;
    tr.inside += best <= 2.0 * fc[j].sigma0_m ? 1.0 : 0.0;
    for (std::size_t k = 0; k < g_tracker.track_count(); ++k) {
      const auto& t = g_tracker.track(k);
      if (t.id == fc[j].track_id && t.last_hit_us == scan.time_us) {
        tr.seen_err += best;
        tr.seen_n += 1.0;
        tr.seen_inside += best <= 2.0 * fc[j].sigma0_m ? 1.0 : 0.0;
      }
    }
  }
}

// Vehicle at 2.5 m/s along the leg, level, pinging at 1 Hz; the tracker sees only the sonar.
Trace simulate(rdv::sil::ObstacleTruth& truth, const PlotOptions& opt) {
  DemoSonar sonar{};
  sonar.rng = rdv::derive_rng(opt.seed, 0x50AA);
  const Vec3d leg = (kDest - kStart).normalized();
  const double speed = 2.5, dt = 1.0;
  const double heading = rdv::fm::atan2(leg.y(), leg.x());
  Trace tr;
  tr.truth_path.resize(truth.size());
  const long steps = static_cast<long>(opt.duration_s / dt);
  for (long s = 0; s <= steps; ++s) {
    const double t = static_cast<double>(s) * dt;
    for (int k = 0; k < kSnapshots; ++k)
      if (s == static_cast<long>(std::llround(k * opt.duration_s / (kSnapshots - 1) / dt)))
        for (std::size_t i = 0; i < truth.size(); ++i)
          tr.snap[k].push_back({truth[i].position_m, truth[i].boundary_m()});
    if (s % 10 == 0)
      for (std::size_t i = 0; i < truth.size(); ++i) tr.truth_path[i].push_back(truth[i].position_m);

    const double along = std::min(speed * t, (kDest - kStart).norm());
    const Vec3d veh = kStart + along * leg;
    tr.veh_path.push_back(veh);
    rdv::hal::NavEstimate nav;
    nav.time_us = static_cast<rdv::hal::TimeUs>(std::llround(t * 1e6));
    nav.north_m = veh.x();
    nav.east_m = veh.y();
    nav.depth_m = veh.z();
    nav.heading_rad = static_cast<float>(heading);
    nav.position_sigma_m = 0.5f;
    nav.valid = true;
    const auto scan = sonar.ping(truth, nav, t);
    (void)g_tracker.update(scan, nav);
    score_forecasts(truth, scan, tr);
    truth.advance(dt, demo_current);
  }
  return tr;
}

// The picture: 2 x 2 panels of the 3.5 km volume (east right, north up).
constexpr double kW = 3500.0, kGap = 250.0, kLabel = 250.0;
const Panel kPanels[4] = {{0, kW + kLabel}, {kW + kGap, kW + kLabel}, {0, 0}, {kW + kGap, 0}};

// Panels 1-3: each kind, trajectories and 2-sigma boundaries at four times (darker = later).
void draw_kind_panels(rdv::plot::Svg& svg, const rdv::sil::ObstacleTruth& truth, const Trace& tr) {
  const char* titles[4] = {"quasi-static (Eq. 16): fixed centre, growing 2-sigma", "moving (Eq. 17): random walk",
                           "dynamic (Eq. 18): self-propelled + current drift",
                           "tracker (zoom, dashed box): estimates (colour) vs truth (grey)"};
  for (int p = 0; p < 4; ++p) {
    const Panel& P = kPanels[p];
    svg.rect(P.ox, P.oy, kW, kW, "fill:#f4f8fb;stroke:#555;stroke-width:1");
    svg.text(P.ox, P.oy + kW + 70, titles[p], "font-size:13px");
    if (p == 3) continue;
    svg.line(P.ox + kStart.y(), P.oy + kStart.x(), P.ox + kDest.y(), P.oy + kDest.x(),
             "stroke:#999;stroke-dasharray:4,3;stroke-width:1");
    svg.circle(P.ox + kStart.y(), P.oy + kStart.x(), 40, "fill:#d33;stroke:none");
    svg.rect(P.ox + kDest.y() - 40, P.oy + kDest.x() - 40, 80, 80, "fill:#fc0;stroke:#333");
  }
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const int p = static_cast<int>(truth[i].kind);
    const Panel& P = kPanels[p];
    std::vector<double> xs, ys;
    for (const auto& q : tr.truth_path[i]) {
      xs.push_back(P.ox + q.y());
      ys.push_back(P.oy + q.x());
    }
    const std::string col = kind_colour(truth[i].kind);
    svg.polyline(xs, ys, "stroke:" + col + ";stroke-width:1.2");
    for (int k = 0; k < kSnapshots; ++k) {
      const auto& [c, b] = tr.snap[k][i];
      const double op = 0.25 + 0.75 * k / (kSnapshots - 1);
      char style[160];
      std::snprintf(style, sizeof style, "fill:none;stroke:%s;stroke-opacity:%.2f;stroke-width:1", col.c_str(), op);
      svg.circle(P.ox + c.y(), P.oy + c.x(), b, style);
    }
  }
}

// Panel 4: the tracker, zoomed on a window of the leg (`zoom_m` wide) so that the estimates can
// be told from the truth; the window is drawn on the dynamic panel's frame of the whole volume.
void draw_tracker_panel(rdv::plot::Svg& svg, const rdv::plot::Viewport& vp, const rdv::sil::ObstacleTruth& truth,
                        const Trace& tr, const PlotOptions& opt) {
  const Panel& T = kPanels[3];
  const Vec3d zc = kStart + opt.zoom_at * (kDest - kStart);
  const double sc = kW / opt.zoom_m;
  auto zx = [&](const Vec3d& q) { return T.ox + kW / 2 + (q.y() - zc.y()) * sc; };
  auto zy = [&](const Vec3d& q) { return T.oy + kW / 2 + (q.x() - zc.x()) * sc; };
  {
    char clip[256];
    std::snprintf(
        clip, sizeof clip,
        "<defs><clipPath id=\"zoom\"><rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\"/></clipPath></defs>",
        vp.px(T.ox), vp.py(T.oy + kW), vp.px(T.ox + kW) - vp.px(T.ox), vp.py(T.oy) - vp.py(T.oy + kW));
    svg.raw(clip);
    svg.raw("<g clip-path=\"url(#zoom)\">");
  }
  auto path_of = [&](const std::vector<Vec3d>& pts, std::size_t stride, const std::string& style) {
    std::vector<double> xs, ys;
    for (std::size_t s = 0; s < pts.size(); s += stride) {
      xs.push_back(zx(pts[s]));
      ys.push_back(zy(pts[s]));
    }
    svg.polyline(xs, ys, style);
  };
  for (std::size_t i = 0; i < truth.size(); ++i) {
    path_of(tr.truth_path[i], 1, "stroke:#aaa;stroke-width:2.5");
    svg.circle(zx(truth[i].position_m), zy(truth[i].position_m), truth[i].boundary_m() * sc,
               "fill:none;stroke:#aaa;stroke-width:1");
  }
  path_of(tr.veh_path, 10, "stroke:#000;stroke-width:1.5");
  const char* palette[] = {"#e6194b", "#3cb44b", "#4363d8", "#f58231", "#911eb4", "#42d4f4", "#f032e6", "#9a6324"};
  int ci = 0;
  for (const auto& [id, path] : tr.est_path) {
    const std::string col = palette[ci++ % 8];
    path_of(path, 1, "stroke:" + col + ";stroke-width:1.2");
    const auto& f = tr.last_forecast.at(id);
    const Vec3d c = f.position_m.cast<double>();
    svg.circle(zx(c), zy(c), f.boundary_at(f.t0_s) * sc,
               "fill:none;stroke:" + col + ";stroke-dasharray:3,2;stroke-width:1.2");
  }
  svg.raw("</g>");
  svg.rect(T.ox, T.oy, kW, kW, "fill:none;stroke:#555;stroke-width:1");
  svg.line(T.ox + 150, T.oy + 150, T.ox + 150 + 100 * sc, T.oy + 150, "stroke:#000;stroke-width:3");
  svg.text(T.ox + 150, T.oy + 220, "100 m", "font-size:11px");
  svg.rect(kPanels[2].ox + zc.y() - opt.zoom_m / 2, kPanels[2].oy + zc.x() - opt.zoom_m / 2, opt.zoom_m, opt.zoom_m,
           "fill:none;stroke:#000;stroke-dasharray:6,4;stroke-width:0.8");
}

bool write_picture(const rdv::sil::ObstacleTruth& truth, const Trace& tr, const PlotOptions& opt) {
  rdv::plot::Viewport vp;
  vp.x0 = -50;
  vp.x1 = 2 * kW + kGap + 50;
  vp.y0 = -kLabel - 80;
  vp.y1 = 2 * kW + 2 * kLabel;
  vp.width_px = 1000;
  vp.height_px = vp.width_px * (vp.y1 - vp.y0) / (vp.x1 - vp.x0);
  rdv::plot::Svg svg(vp);
  svg.rect_px(0, 0, vp.width_px, vp.height_px, "fill:white");
  draw_kind_panels(svg, truth, tr);
  draw_tracker_panel(svg, vp, truth, tr, opt);
  char legend[320];
  std::snprintf(legend, sizeof legend,
                "seed %llu, %d per kind, %.0f s. Panels 1-3: r0 + 2 sigma at t = 0, 1/3, 2/3, 1 of the run "
                "(faint to dark); red dot start, yellow square destination.",
                static_cast<unsigned long long>(opt.seed), opt.per_kind, opt.duration_s);
  svg.text(-40, -kLabel + 90, legend, "font-size:11px");
  svg.text(-40, -kLabel - 40,
           "Panel 4: grey = truth path and its r0 + 2 sigma at the end; colour = confirmed track centres and the "
           "last forecast's boundary (dashed); black = vehicle (2.5 m/s, sonar 200 m, 1 Hz)",
           "font-size:11px");
  return svg.write(opt.out);
}

void print_summary(const Trace& tr, const PlotOptions& opt) {
  const auto& st = g_tracker.stats();
  std::printf("wrote %s\n", opt.out.c_str());
  std::printf(
      "tracker: scans %u, contacts used %u, tracks started %u, confirmed %u, tentative dropped %u, "
      "stale dropped %u, rejected full %u, volume %u, range %u, version %u\n",
      st.scans_used, st.contacts_used, st.tracks_started, st.tracks_confirmed, st.tentative_dropped, st.stale_dropped,
      st.rejected_full, st.rejected_volume, st.rejected_range, g_tracker.version());
  if (tr.err_n > 0)
    std::printf(
        "confirmed-track centre error vs nearest truth: mean %.2f m over %.0f track-scans; "
        "truth centre within 2 sigma0 in %.1f %%\n",
        tr.err_sum / tr.err_n, tr.err_n, 100.0 * tr.inside / tr.err_n);
  int ghosts = 0;
  for (const auto& [id, miss] : tr.birth_miss) ghosts += miss > 0.0 ? 1 : 0;
  std::printf("confirmed tracks outside every truth boundary when confirmed (ghosts): %d of %zu\n", ghosts,
              tr.birth_miss.size());
  if (tr.err_n > 0) std::printf("mean exported sigma0 %.2f m\n", tr.sig_sum / tr.err_n);
  if (tr.seen_n > 0)
    std::printf("tracks updated in that ping: mean error %.2f m over %.0f, within 2 sigma0 %.1f %%\n",
                tr.seen_err / tr.seen_n, tr.seen_n, 100.0 * tr.seen_inside / tr.seen_n);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Pictures of the obstacle truth (paper Eq. 16-18) and the firmware tracker"};
  PlotOptions opt;
  app.add_option("--seed", opt.seed, "scenario seed (obstacles and sonar noise)");
  app.add_option("--out", opt.out, "SVG file to write");
  app.add_option("--duration", opt.duration_s, "simulated time, s")->check(CLI::Range(10.0, 1e5));
  app.add_option("--count", opt.per_kind, "obstacles of each kind")->check(CLI::Range(1, 30));
  app.add_option("--zoom", opt.zoom_m, "width of the tracker panel's window, m")->check(CLI::Range(50.0, 3500.0));
  app.add_option("--zoom-at", opt.zoom_at, "window centre as a fraction of the leg")->check(CLI::Range(0.0, 1.0));
  CLI11_PARSE(app, argc, argv);

  rdv::sil::ObstacleTruth truth = make_truth(opt);
  rdv::world::ObstacleTrackerConfig cfg;
  rdv::world::OperatingVolume vol;
  if (g_tracker.init(cfg, vol) != rdv::Status::Ok) {
    std::fprintf(stderr, "tracker init failed\n");
    return 1;
  }
  const Trace tr = simulate(truth, opt);
  if (!write_picture(truth, tr, opt)) {
    std::fprintf(stderr, "cannot write %s\n", opt.out.c_str());
    return 1;
  }
  print_summary(tr, opt);
  return 0;
}
