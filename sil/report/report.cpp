#include "sil/report/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "firmware/mission/event_names.hpp"
#include "firmware/core/fmath.hpp"
#include "sil/common/format.hpp"
#include "sil/report/chart.hpp"
#include "sil/report/csv.hpp"
#include "sil/report/run_files.hpp"

namespace rdv::sil::report {
namespace {

constexpr double kDeg = 180.0 / fm::kPi;
constexpr double kLogFloor = 1e-6;  // zero costs and violations are drawn at this floor

using nlohmann::json;

// --- the run's data -------------------------------------------------------------------------

struct PlanPath {
  double t_s = 0.0;
  int episode = 0;
  std::vector<double> north, east, depth;
};

struct Snapshot {  // the truth current grid at one time
  double t_s = 0.0;
  std::vector<double> north, east, cn, ce;
};

struct ObstacleRow {
  int id = 0;
  std::string kind;
  double north = 0, east = 0, radius = 0, boundary = 0;
};

struct RunData {
  std::string dir;
  json summary, meta;
  std::vector<json> events;
  std::size_t bad_event_lines = 0;
  CsvTable follower, leader, obstacles, tracks, modem, scheduler, convergence, states, plan_summary, currents, flown,
      land;
  std::vector<std::string> missing;
  // Derived.
  double north_extent = 1.0, east_extent = 1.0, cell = 10.0;
  double end_s = 1.0;
  std::map<int, PlanPath> plans;  // by plan index
  std::vector<Snapshot> snapshots;
  std::vector<std::pair<double, std::vector<ObstacleRow>>> obstacle_frames;  // by time
  std::vector<std::pair<double, std::vector<ObstacleRow>>> track_frames;
};

double jnum(const json& j, const char* key, double fallback = std::nan("")) {
  if (!j.is_object() || !j.contains(key)) return fallback;
  const json& v = j.at(key);
  return v.is_number() ? v.get<double>() : fallback;
}
std::string jstr(const json& j, const char* key) {
  if (!j.is_object() || !j.contains(key)) return "";
  const json& v = j.at(key);
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

void read_optional(RunData& d, std::string_view name, CsvTable& t) {
  std::string err;
  if (!read_csv(path_in(d.dir, name), t, err)) d.missing.emplace_back(name);
}

std::vector<double> column(const CsvTable& t, std::string_view name) {
  std::vector<double> v;
  const int c = t.col(name);
  v.reserve(t.size());
  for (std::size_t r = 0; r < t.size(); ++r) v.push_back(t.num(r, c));
  return v;
}

bool load(const std::string& dir, RunData& d, std::string& error) {
  d.dir = dir;
  {
    std::ifstream f(path_in(dir, kSummaryJson));
    if (!f) {
      error = path_in(dir, kSummaryJson) + ": cannot open (is this a run directory?)";
      return false;
    }
    d.summary = json::parse(f, nullptr, false);
    if (d.summary.is_discarded() || !d.summary.is_object()) {
      error = path_in(dir, kSummaryJson) + ": not a JSON object";
      return false;
    }
  }
  if (!read_csv(path_in(dir, kFollowerCsv.file), d.follower, error)) return false;
  {
    std::ifstream f(path_in(dir, kReportMetaJson));
    if (f) d.meta = json::parse(f, nullptr, false);
    if (!f || d.meta.is_discarded()) {
      d.meta = json::object();
      d.missing.emplace_back(kReportMetaJson);
    }
  }
  {
    std::ifstream f(path_in(dir, kEventsJsonl));
    if (!f) d.missing.emplace_back(kEventsJsonl);
    std::string line;
    while (std::getline(f, line)) {
      if (line.empty()) continue;
      json j = json::parse(line, nullptr, false);
      if (j.is_discarded() || !j.is_object()) {
        ++d.bad_event_lines;
        continue;
      }
      d.events.push_back(std::move(j));
    }
  }
  read_optional(d, kLeaderCsv.file, d.leader);
  read_optional(d, kObstaclesCsv.file, d.obstacles);
  read_optional(d, kTracksCsv.file, d.tracks);
  read_optional(d, kModemCsv.file, d.modem);
  read_optional(d, kSchedulerCsv.file, d.scheduler);
  read_optional(d, kConvergenceCsv.file, d.convergence);
  read_optional(d, kStatesCsv.file, d.states);
  read_optional(d, kPlanSummaryCsv.file, d.plan_summary);
  read_optional(d, kCurrentsCsv.file, d.currents);
  read_optional(d, kFlownStatesCsv.file, d.flown);
  read_optional(d, kLandCsv.file, d.land);
  CsvTable plans;
  read_optional(d, kPlansCsv.file, plans);

  // Extents: the map from the metadata, else what the logs cover.
  const json map = d.meta.value("map", json::object());
  d.north_extent = jnum(map, "north_extent_m", 0.0);
  d.east_extent = jnum(map, "east_extent_m", 0.0);
  d.cell = jnum(map, "cell_m", 10.0);
  if (!(d.north_extent > 0.0) || !(d.east_extent > 0.0)) {
    double n = 1.0, e = 1.0;
    for (double v : column(d.follower, kFollowerCsv["north_m"])) n = std::max(n, v);
    for (double v : column(d.follower, kFollowerCsv["east_m"])) e = std::max(e, v);
    d.north_extent = d.east_extent = std::max(n, e) * 1.1;
  }
  d.end_s = jnum(d.meta, "end_s", jnum(d.summary, "sim_time_s", 0.0));
  if (!(d.end_s > 0.0) && d.follower.size() > 0) d.end_s = d.follower.num(d.follower.size() - 1, 0);
  if (!(d.end_s > 0.0)) d.end_s = 1.0;

  {
    const int ct = plans.col(kPlansCsv["t_s"]), cp = plans.col(kPlansCsv["plan"]), ce = plans.col(kPlansCsv["episode"]),
              cn = plans.col(kPlansCsv["north_m"]), cE = plans.col(kPlansCsv["east_m"]),
              cd = plans.col(kPlansCsv["depth_m"]);
    for (std::size_t r = 0; r < plans.size(); ++r) {
      const int p = static_cast<int>(plans.num(r, cp));
      PlanPath& pp = d.plans[p];
      pp.t_s = plans.num(r, ct);
      pp.episode = static_cast<int>(plans.num(r, ce));
      pp.north.push_back(plans.num(r, cn));
      pp.east.push_back(plans.num(r, cE));
      pp.depth.push_back(plans.num(r, cd));
    }
  }
  {
    const CsvTable& c = d.currents;
    const int ct = c.col(kCurrentsCsv["t_s"]), cn = c.col(kCurrentsCsv["north_m"]), ce = c.col(kCurrentsCsv["east_m"]),
              cu = c.col(kCurrentsCsv["current_north_mps"]), cv = c.col(kCurrentsCsv["current_east_mps"]);
    for (std::size_t r = 0; r < d.currents.size(); ++r) {
      const double t = d.currents.num(r, ct);
      if (d.snapshots.empty() || d.snapshots.back().t_s != t) d.snapshots.push_back(Snapshot{t, {}, {}, {}, {}});
      Snapshot& s = d.snapshots.back();
      s.north.push_back(d.currents.num(r, cn));
      s.east.push_back(d.currents.num(r, ce));
      s.cn.push_back(d.currents.num(r, cu));
      s.ce.push_back(d.currents.num(r, cv));
    }
  }
  {
    const CsvTable& o = d.obstacles;
    const int ct = o.col(kObstaclesCsv["t_s"]), ci = o.col(kObstaclesCsv["id"]), ck = o.col(kObstaclesCsv["kind"]),
              cn = o.col(kObstaclesCsv["north_m"]), ce = o.col(kObstaclesCsv["east_m"]),
              cr = o.col(kObstaclesCsv["radius_m"]), cb = o.col(kObstaclesCsv["boundary_m"]);
    for (std::size_t r = 0; r < o.size(); ++r) {
      const double t = o.num(r, ct);
      if (d.obstacle_frames.empty() || d.obstacle_frames.back().first != t) d.obstacle_frames.push_back({t, {}});
      d.obstacle_frames.back().second.push_back(ObstacleRow{static_cast<int>(o.num(r, ci)), o.str(r, ck), o.num(r, cn),
                                                            o.num(r, ce), o.num(r, cr), o.num(r, cb)});
    }
  }
  {
    const CsvTable& o = d.tracks;
    const int ct = o.col(kTracksCsv["t_s"]), ci = o.col(kTracksCsv["track_id"]), cn = o.col(kTracksCsv["north_m"]),
              ce = o.col(kTracksCsv["east_m"]), cb = o.col(kTracksCsv["boundary_m"]);
    for (std::size_t r = 0; r < o.size(); ++r) {
      const double t = o.num(r, ct);
      if (d.track_frames.empty() || d.track_frames.back().first != t) d.track_frames.push_back({t, {}});
      d.track_frames.back().second.push_back(
          ObstacleRow{static_cast<int>(o.num(r, ci)), "track", o.num(r, cn), o.num(r, ce), 0.0, o.num(r, cb)});
    }
  }
  return true;
}

// The frame of `frames` at or just before t, if it is at most max_age_s older (nullptr if none).
const std::vector<ObstacleRow>* frame_at(const std::vector<std::pair<double, std::vector<ObstacleRow>>>& frames,
                                         double t, double max_age_s) {
  const std::pair<double, std::vector<ObstacleRow>>* best = nullptr;
  for (const auto& f : frames) {
    if (f.first <= t + 1e-6)
      best = &f;
    else
      break;
  }
  if (best == nullptr && !frames.empty() && frames.front().first - t <= max_age_s) best = &frames.front();
  if (best == nullptr || t - best->first > max_age_s) return nullptr;
  return &best->second;
}

// Why a figure has no data: its log is missing, or the run produced none.
std::string no_data(const RunData& d, std::string_view file, const std::string& what) {
  const bool missing = std::find(d.missing.begin(), d.missing.end(), file) != d.missing.end();
  const std::string text = missing ? "no " + what + ": " + std::string(file) + " missing"
                                   : "no " + what + " in this run (outcome: " + jstr(d.summary, "outcome") + ")";
  return "<text x=\"20\" y=\"30\" class=\"nodata\">" + esc(text) + "</text>\n";
}

// --- the map (Fig. 9, 11, 13, 15) -----------------------------------------------------------

struct MapFrame {  // world (north, east) metres -> px in a panel
  double x, y, w, h, N, E;
  double px(double east) const { return x + east / E * w; }
  double py(double north) const { return y + (N - north) / N * h; }
  double len(double metres) const { return metres / E * w; }
};

std::string land_defs(const RunData& d, const std::string& id) {
  std::ostringstream o;
  o << "<defs><path id=\"" << id << "\" d=\"";
  const int c0 = d.land.col(kLandCsv["north0_m"]), c1 = d.land.col(kLandCsv["east0_m"]),
            c2 = d.land.col(kLandCsv["east1_m"]);
  for (std::size_t r = 0; r < d.land.size(); ++r) {
    const double n0 = d.land.num(r, c0), e0 = d.land.num(r, c1), e1 = d.land.num(r, c2);
    o << 'M' << num(e0, 0) << ',' << num(d.north_extent - n0 - d.cell, 0) << 'h' << num(e1 - e0, 0) << 'v'
      << num(d.cell, 0) << 'h' << num(e0 - e1, 0) << 'z';
  }
  o << "\"/></defs>\n";
  return o.str();
}

void polyline_px(std::ostringstream& o, const MapFrame& m, const std::vector<double>& north,
                 const std::vector<double>& east, const std::string& style, const std::string& tooltip,
                 std::size_t limit = SIZE_MAX, const std::string& cls = "data") {
  o << "<polyline class=\"" << cls << "\" fill=\"none\" style=\"" << style << "\" points=\"";
  for (std::size_t i = 0; i < north.size() && i < east.size() && i < limit; ++i)
    if (std::isfinite(north[i]) && std::isfinite(east[i])) o << num(m.px(east[i])) << ',' << num(m.py(north[i])) << ' ';
  o << "\">";
  if (!tooltip.empty()) o << "<title>" << esc(tooltip) << "</title>";
  o << "</polyline>\n";
}

void arrow_px(std::ostringstream& o, double xa, double ya, double xb, double yb, const std::string& style) {
  const double ang = std::atan2(yb - ya, xb - xa), len = std::hypot(xb - xa, yb - ya);
  if (len < 0.3) return;
  const double head = std::min(4.0, 0.45 * len);
  o << "<path class=\"data\" style=\"" << style << "\" d=\"M" << num(xa) << ',' << num(ya) << 'L' << num(xb) << ','
    << num(yb) << 'M' << num(xb - head * std::cos(ang - 0.5)) << ',' << num(yb - head * std::sin(ang - 0.5)) << 'L'
    << num(xb) << ',' << num(yb) << 'L' << num(xb - head * std::cos(ang + 0.5)) << ','
    << num(yb - head * std::sin(ang + 0.5)) << "\"/>\n";
}

double max_current(const RunData& d) {
  double v = 0.0;
  for (const Snapshot& s : d.snapshots)
    for (std::size_t i = 0; i < s.cn.size(); ++i) v = std::max(v, std::hypot(s.cn[i], s.ce[i]));
  return v;
}

struct MapPanelOptions {
  double t_s = -1.0;  // < 0: the overview (whole mission)
  const Snapshot* snapshot = nullptr;
  std::string land_id;
  std::string title;
  bool labels = true;
};

// Column `name` up to time t_max (all when < 0; time in column `time`), every `stride`-th row and
// the last one.
std::vector<double> col_until(const CsvTable& t, std::string_view time, std::string_view name, double t_max,
                              std::size_t stride = 1) {
  std::vector<double> v;
  const int c = t.col(name), ct = t.col(time);
  std::size_t r = 0;
  for (; r < t.size(); ++r) {
    if (t_max >= 0.0 && t.num(r, ct) > t_max) break;
    if (r % stride == 0) v.push_back(t.num(r, c));
  }
  if (r > 0 && (r - 1) % stride != 0) v.push_back(t.num(r - 1, c));
  return v;
}

void draw_map_panel(SvgDoc& doc, const RunData& d, const MapFrame& m, const MapPanelOptions& opt) {
  std::ostringstream& o = doc.out();
  const std::string clip = doc.next_clip_id();
  o << "<clipPath id=\"" << clip << "\"><rect x=\"" << num(m.x) << "\" y=\"" << num(m.y) << "\" width=\"" << num(m.w)
    << "\" height=\"" << num(m.h) << "\"/></clipPath>\n";
  if (!opt.title.empty())
    o << "<text x=\"" << num(m.x) << "\" y=\"" << num(m.y - 6) << "\" class=\"ptitle\">" << esc(opt.title)
      << "</text>\n";
  o << "<g clip-path=\"url(#" << clip << ")\">\n";
  o << "<rect x=\"" << num(m.x) << "\" y=\"" << num(m.y) << "\" width=\"" << num(m.w) << "\" height=\"" << num(m.h)
    << "\" class=\"water\"/>\n";
  if (d.land.size() > 0)
    o << "<use href=\"#" << opt.land_id << "\" class=\"land\" transform=\"translate(" << num(m.x, 2) << ','
      << num(m.y, 2) << ") scale(" << num(m.w / m.E, 5) << ',' << num(m.h / m.N, 5) << ")\"/>\n";

  // Current arrows (truth, at the follower's depth).
  const Snapshot* snap =
      opt.snapshot != nullptr ? opt.snapshot : (d.snapshots.empty() ? nullptr : &d.snapshots.front());
  const double vmax = max_current(d);
  if (snap != nullptr && vmax > 0.0) {
    const double spacing = m.w / std::sqrt(std::max<double>(1.0, static_cast<double>(snap->cn.size())));
    for (std::size_t i = 0; i < snap->cn.size(); ++i) {
      const double xa = m.px(snap->east[i]), ya = m.py(snap->north[i]);
      const double k = 0.9 * spacing / vmax;
      // A centred arrow: east is +x, north is -y on screen.
      const double dx = snap->ce[i] * k, dy = -snap->cn[i] * k;
      arrow_px(o, xa - dx / 2, ya - dy / 2, xa + dx / 2, ya + dy / 2, "stroke:#3a6ea5;stroke-width:1.1;fill:none");
    }
  }

  // Obstacles: the overview shows each obstacle's track, its first (dashed) and last 2-sigma
  // boundary and its physical radius; a time step shows the boundaries at that time.
  const double t = opt.t_s;
  if (!d.obstacle_frames.empty()) {
    if (t < 0.0) {
      std::map<int, std::pair<std::vector<double>, std::vector<double>>> trail;
      for (const auto& f : d.obstacle_frames)
        for (const ObstacleRow& r : f.second) {
          trail[r.id].first.push_back(r.north);
          trail[r.id].second.push_back(r.east);
        }
      for (const auto& [id, tr] : trail)
        polyline_px(o, m, tr.first, tr.second, "stroke:#2e8b57;stroke-width:1;stroke-dasharray:2,2",
                    "obstacle " + std::to_string(id) + " track");
      for (const ObstacleRow& r : d.obstacle_frames.front().second)
        o << "<circle cx=\"" << num(m.px(r.east)) << "\" cy=\"" << num(m.py(r.north)) << "\" r=\""
          << num(m.len(r.boundary)) << "\" class=\"obst0\"/>\n";
    }
    const std::vector<ObstacleRow>* rows =
        t < 0.0 ? &d.obstacle_frames.back().second : frame_at(d.obstacle_frames, t, 1e9);
    if (rows != nullptr)
      for (const ObstacleRow& r : *rows) {
        o << "<circle class=\"data obst\" cx=\"" << num(m.px(r.east)) << "\" cy=\"" << num(m.py(r.north)) << "\" r=\""
          << num(m.len(r.boundary)) << "\"><title>obstacle " << r.id << " (" << esc(r.kind) << "): 2-sigma boundary "
          << num(r.boundary, 1) << " m, radius " << num(r.radius, 1) << " m</title></circle>\n";
        o << "<circle cx=\"" << num(m.px(r.east)) << "\" cy=\"" << num(m.py(r.north)) << "\" r=\""
          << num(std::max(0.8, m.len(r.radius))) << "\" class=\"obstcore\"/>\n";
        if (opt.labels && t < 0.0)
          o << "<text x=\"" << num(m.px(r.east) + m.len(r.boundary) + 2) << "\" y=\"" << num(m.py(r.north) + 3)
            << "\" class=\"maplabel\">" << r.id << "</text>\n";
      }
    if (t >= 0.0) {  // what the firmware tracks at that time (its own 2-sigma forecast)
      const std::vector<ObstacleRow>* tracks = frame_at(d.track_frames, t, 4.0);  // logged every 2 s
      if (tracks != nullptr)
        for (const ObstacleRow& r : *tracks)
          o << "<circle cx=\"" << num(m.px(r.east)) << "\" cy=\"" << num(m.py(r.north)) << "\" r=\""
            << num(m.len(r.boundary)) << "\" class=\"track\"><title>firmware track " << r.id << "</title></circle>\n";
    }
  }

  // The leader's pattern.
  if (d.leader.size() > 0) {
    std::vector<double> ln = col_until(d.leader, kLeaderCsv["t_s"], kLeaderCsv["north_m"], t, 8),
                        le = col_until(d.leader, kLeaderCsv["t_s"], kLeaderCsv["east_m"], t, 8);
    polyline_px(o, m, ln, le, "stroke:#555;stroke-width:1;stroke-dasharray:4,3", "leader", SIZE_MAX, "leader");
  }

  // Plans: the overview draws every accepted plan (the first dashed), a time step the plan being
  // flown at that time in colour and the earlier ones in grey.
  const std::size_t np = d.plans.size();
  std::size_t idx = 0;
  int flown_plan = -1;
  for (const auto& [p, path] : d.plans)
    if (t >= 0.0 && path.t_s <= t + 1e-6) flown_plan = p;
  for (const auto& [p, path] : d.plans) {
    const std::string colour = sequence_colour(idx, np);
    const std::string tip = "plan " + std::to_string(p) + " (episode " + std::to_string(path.episode) +
                            "), accepted at " + num(path.t_s, 1) + " s";
    if (t < 0.0) {
      if (p == d.plans.begin()->first) continue;  // the initial plan goes on top
      polyline_px(o, m, path.north, path.east, "stroke:" + colour + ";stroke-width:1;opacity:0.75", tip);
    } else if (path.t_s <= t + 1e-6) {
      if (p == flown_plan)
        polyline_px(o, m, path.north, path.east, "stroke:" + colour + ";stroke-width:2.2", tip);
      else if (p == d.plans.begin()->first)  // the initial plan, for comparison (Fig. 11 b, c)
        polyline_px(o, m, path.north, path.east, "stroke:#e07b00;stroke-width:1;stroke-dasharray:4,3", tip);
    }
    ++idx;
  }
  if (t < 0.0 && np > 0) {
    const PlanPath& first = d.plans.begin()->second;
    polyline_px(o, m, first.north, first.east, "stroke:#e07b00;stroke-width:2.4;stroke-dasharray:7,4",
                "initial plan, accepted at " + num(first.t_s, 1) + " s");
    bool skip = true;
    for (const auto& [p, path] : d.plans) {  // where each re-plan starts (the paper's triangles)
      if (skip) {
        skip = false;
        continue;
      }
      if (path.north.empty()) continue;
      const double X = m.px(path.east.front()), Y = m.py(path.north.front());
      o << "<path class=\"replanpt\" d=\"M" << num(X) << ',' << num(Y - 4) << 'L' << num(X + 3.5) << ',' << num(Y + 2.5)
        << 'L' << num(X - 3.5) << ',' << num(Y + 2.5) << "Z\"><title>re-plan " << p << " at " << num(path.t_s, 1)
        << " s</title></path>\n";
    }
  }

  // The flown path (truth), the start and the rendezvous point.
  const std::size_t stride = t < 0.0 ? 1 : 4;  // the time steps are small: one point per 2 s
  const std::vector<double> fn = col_until(d.follower, kFollowerCsv["t_s"], kFollowerCsv["north_m"], t, stride),
                            fe = col_until(d.follower, kFollowerCsv["t_s"], kFollowerCsv["east_m"], t, stride);
  polyline_px(o, m, fn, fe, "stroke:#b0171f;stroke-width:2.2", "flown path (truth)");
  if (t >= 0.0 && !fn.empty()) {
    const double X = m.px(fe.back()), Y = m.py(fn.back());
    o << "<path class=\"vehicle\" d=\"M" << num(X) << ',' << num(Y - 6) << 'L' << num(X + 5) << ',' << num(Y + 4) << 'L'
      << num(X - 5) << ',' << num(Y + 4) << "Z\"><title>follower at " << num(t, 0) << " s</title></path>\n";
  }
  if (d.meta.contains("start") && d.meta["start"].is_array() && d.meta["start"].size() >= 2) {
    const double X = m.px(d.meta["start"][1].get<double>()), Y = m.py(d.meta["start"][0].get<double>());
    o << "<circle cx=\"" << num(X) << "\" cy=\"" << num(Y)
      << "\" r=\"5\" class=\"startpt\"><title>start</title></circle>\n";
  } else if (!fn.empty()) {
    o << "<circle cx=\"" << num(m.px(fe.front())) << "\" cy=\"" << num(m.py(fn.front()))
      << "\" r=\"5\" class=\"startpt\"/>\n";
  }
  auto square = [&](const json& p, const std::string& tip, const char* cls) {
    if (!p.is_array() || p.size() < 2) return;
    const double X = m.px(p[1].get<double>()), Y = m.py(p[0].get<double>());
    o << "<rect x=\"" << num(X - 6) << "\" y=\"" << num(Y - 6) << "\" width=\"12\" height=\"12\" class=\"" << cls
      << "\"><title>" << esc(tip) << "</title></rect>\n";
  };
  if (d.meta.contains("rendezvous_point")) square(d.meta["rendezvous_point"], "rendezvous point", "rdvpt");
  if (d.meta.contains("new_point") && (t < 0.0 || t >= jnum(d.meta, "new_request_time_s", 0.0)))
    square(d.meta["new_point"], "moved rendezvous point", "rdvpt2");
  o << "</g>\n<rect x=\"" << num(m.x) << "\" y=\"" << num(m.y) << "\" width=\"" << num(m.w) << "\" height=\""
    << num(m.h) << "\" class=\"frame\"/>\n";
}

std::string figure_map(const RunData& d) {
  const double W = 900.0;
  const double w = 760.0, h = w * d.north_extent / d.east_extent;
  SvgDoc doc("fig-map", W, h + 60, "map: current field, obstacles, plans and the flown path");
  doc.out() << land_defs(d, "land-shape-map");
  const MapFrame m{50.0, 22.0, w, h, d.north_extent, d.east_extent};
  MapPanelOptions opt;
  opt.land_id = "land-shape-map";
  opt.title = d.snapshots.empty() ? "whole mission"
                                  : "whole mission; current (truth) at t = " + num(d.snapshots.front().t_s, 0) + " s";
  draw_map_panel(doc, d, m, opt);
  // Axes in km along the frame.
  std::ostringstream& o = doc.out();
  for (double v : nice_ticks(0.0, d.east_extent, 7))
    o << "<text x=\"" << num(m.px(v)) << "\" y=\"" << num(m.y + h + 14) << "\" class=\"tick\" text-anchor=\"middle\">"
      << num(v / 1000.0, 1) << "</text>\n";
  for (double v : nice_ticks(0.0, d.north_extent, 7))
    o << "<text x=\"" << num(m.x - 4) << "\" y=\"" << num(m.py(v) + 4) << "\" class=\"tick\" text-anchor=\"end\">"
      << num(v / 1000.0, 1) << "</text>\n";
  o << "<text x=\"" << num(m.x + w / 2) << "\" y=\"" << num(m.y + h + 30)
    << "\" class=\"axlabel\" text-anchor=\"middle\">"
    << "east (km)</text>\n<text transform=\"translate(16," << num(m.y + h / 2) << ") rotate(-90)\" class=\"axlabel\" "
    << "text-anchor=\"middle\">north (km)</text>\n";
  // The arrow scale.
  const double vmax = max_current(d);
  if (vmax > 0.0 && !d.snapshots.empty()) {
    const double spacing = w / std::sqrt(static_cast<double>(d.snapshots.front().cn.size()));
    const double L = 0.9 * spacing;
    const double X = m.x + w + 14, Y = m.y + 20;
    arrow_px(o, X, Y, X + L, Y, "stroke:#3a6ea5;stroke-width:1.4;fill:none");
    o << "<text x=\"" << num(X) << "\" y=\"" << num(Y + 16) << "\" class=\"tick\">" << num(vmax, 2) << " m/s</text>\n";
  }
  return doc.str();
}

std::string figure_map_steps(const RunData& d) {
  const int per_row = 4;
  const double pw = 262.0, ph = pw * d.north_extent / d.east_extent, gap = 22.0, top = 24.0;
  std::vector<const Snapshot*> steps;
  for (const Snapshot& s : d.snapshots)
    if (s.t_s <= d.end_s + 1e-6) steps.push_back(&s);
  const int n = static_cast<int>(steps.size());
  const int rows = std::max(1, (n + per_row - 1) / per_row);
  SvgDoc doc("fig-map-steps", per_row * (pw + gap) + gap, rows * (ph + top + 10) + 10,
             "time steps: the current field, obstacles and plan at each current snapshot");
  if (n == 0) {
    doc.out() << no_data(d, kCurrentsCsv.file, "current snapshots");
    return doc.str();
  }
  doc.out() << land_defs(d, "land-shape-steps");
  for (int i = 0; i < n; ++i) {
    const MapFrame m{
        gap + (i % per_row) * (pw + gap), top + (i / per_row) * (ph + top + 10), pw, ph, d.north_extent, d.east_extent};
    MapPanelOptions opt;
    opt.t_s = steps[static_cast<std::size_t>(i)]->t_s;
    opt.snapshot = steps[static_cast<std::size_t>(i)];
    opt.land_id = "land-shape-steps";
    opt.title = "time step " + std::to_string(i + 1) + ": t = " + num(opt.t_s, 0) + " s";
    opt.labels = false;
    draw_map_panel(doc, d, m, opt);
  }
  return doc.str();
}

// --- convergence (Fig. 10, 12, 14, 17) --------------------------------------------------------

struct Series {
  int plan = 0;
  std::vector<double> it, evals, cost, viol;
};

std::string figure_convergence(const RunData& d) {
  std::map<int, Series> s;
  const CsvTable& c = d.convergence;
  const int cp = c.col(kConvergenceCsv["plan"]), ci = c.col(kConvergenceCsv["iteration"]),
            ce = c.col(kConvergenceCsv["evaluations"]), cc = c.col(kConvergenceCsv["best_cost"]),
            cv = c.col(kConvergenceCsv["best_violation"]);
  for (std::size_t r = 0; r < c.size(); ++r) {
    Series& x = s[static_cast<int>(c.num(r, cp))];
    x.plan = static_cast<int>(c.num(r, cp));
    x.it.push_back(c.num(r, ci));
    x.evals.push_back(c.num(r, ce));
    x.cost.push_back(c.num(r, cc));
    x.viol.push_back(c.num(r, cv));
  }
  SvgDoc doc("fig-convergence", 1120, s.empty() ? 50 : 330,
             "cost and constraint violation per iteration for each accepted plan");
  if (s.empty()) {
    doc.out() << no_data(d, kConvergenceCsv.file, "convergence records (no accepted plan)");
    return doc.str();
  }
  double it_max = 1.0, cmin = 1e30, cmax = 0.0, vmax = 0.0;
  for (const auto& [p, x] : s) {
    for (double v : x.it) it_max = std::max(it_max, v);
    for (double v : x.cost)
      if (v > 0.0) {
        cmin = std::min(cmin, v);
        cmax = std::max(cmax, v);
      }
    for (double v : x.viol) vmax = std::max(vmax, v);
  }
  if (!(cmax > 0.0)) cmin = kLogFloor, cmax = 1.0;
  const double c_lo = std::pow(10.0, std::floor(std::log10(std::max(cmin, 1e-12))));
  const double c_hi = std::pow(10.0, std::ceil(std::log10(cmax)));
  const double v_hi = std::pow(10.0, std::ceil(std::log10(std::max(vmax, 10.0 * kLogFloor))));
  Plot pc(doc, 70, 30, 460, 240, 0.0, it_max, c_lo, c_hi, true);
  pc.axes("iteration (generation)", "best cost J (Eq. 14)", "cost of the best solution so far");
  Plot pv(doc, 640, 30, 460, 240, 0.0, it_max, kLogFloor, v_hi, true);
  pv.axes("iteration (generation)", "constraint violation", "violation of that solution (0 drawn at 1e-6)");
  const std::size_t n = s.size();
  std::size_t k = 0;
  for (Plot* p : {&pc, &pv}) {
    p->begin_clip();
    k = 0;
    for (const auto& [plan, x] : s) {
      if (plan == s.begin()->first) {
        ++k;
        continue;
      }
      const std::string tip = "plan " + std::to_string(plan) + ": " + std::to_string(x.it.size()) + " records, " +
                              num(x.evals.empty() ? 0 : x.evals.back(), 0) + " evaluations";
      p->line(x.it, p == &pc ? x.cost : x.viol, "stroke:" + sequence_colour(k, n) + ";stroke-width:1;opacity:0.7", tip);
      ++k;
    }
    const Series& first = s.begin()->second;
    p->line(first.it, p == &pc ? first.cost : first.viol, "stroke:#111;stroke-width:2.4",
            "initial plan (plan " + std::to_string(first.plan) + ")");
    p->end_clip();
  }
  std::ostringstream& o = doc.out();
  o << "<text x=\"70\" y=\"312\" class=\"legend\">black: the initial plan (cold start); colours: the " << (n - 1)
    << " re-plans in order (orange first, purple last), warm-started from the path being flown</text>\n";
  return doc.str();
}

// --- states (Fig. 18) -------------------------------------------------------------------------

struct StateSpec {
  std::string_view planned, flown;  // the column of states.csv and of flown_states.csv
  const char* label;                // y axis
  double scale;                     // display scale (rad -> deg)
  double lim_lo, lim_hi;            // limits (display units), NaN: none
  bool flip;                        // depth: down is down
};

// Breaks a heading line where it wraps through +-180 deg (a NaN between the two samples).
void break_wraps(std::vector<double>& xs, std::vector<double>& ys) {
  for (std::size_t j = 1; j < ys.size(); ++j)
    if (std::isfinite(ys[j]) && std::isfinite(ys[j - 1]) && std::fabs(ys[j] - ys[j - 1]) > 180.0) {
      ys.insert(ys.begin() + static_cast<long>(j), std::nan(""));
      xs.insert(xs.begin() + static_cast<long>(j), std::nan(""));
      ++j;
    }
}

std::string figure_states(const RunData& d) {
  const json lim = d.meta.value("limits", json::object());
  const double umax = jnum(lim, "u_max_mps"), vmax = jnum(lim, "v_max_mps"), thmax = jnum(lim, "theta_max_rad") * kDeg,
               rmax = jnum(lim, "r_max_radps") * kDeg, dmin = jnum(lim, "depth_min_m"), dmax = jnum(lim, "depth_max_m");
  const double nan = std::nan("");
  const std::vector<StateSpec> specs = {
      {kStatesCsv["u_mps"], kFlownStatesCsv["u_mps"], "u surge (m/s)", 1.0, -umax, umax, false},
      {kStatesCsv["v_mps"], kFlownStatesCsv["v_mps"], "v sway (m/s)", 1.0, -vmax, vmax, false},
      {kStatesCsv["w_mps"], kFlownStatesCsv["w_mps"], "w heave (m/s)", 1.0, nan, nan, false},
      {kStatesCsv["theta_rad"], kFlownStatesCsv["theta_rad"], "theta pitch (deg)", kDeg, -thmax, thmax, false},
      {kStatesCsv["psi_rad"], kFlownStatesCsv["psi_rad"], "psi heading (deg)", kDeg, nan, nan, false},
      {kStatesCsv["r_radps"], kFlownStatesCsv["r_radps"], "r yaw rate (deg/s)", kDeg, -rmax, rmax, false},
      {kStatesCsv["depth_m"], kFlownStatesCsv["depth_m"], "depth (m)", 1.0, dmin, dmax, true},
  };
  const double ph = 112.0, gap = 46.0, top = 26.0;
  SvgDoc doc("fig-states", 1120, d.states.size() == 0 ? 50 : top + specs.size() * (ph + gap) + 20,
             "planned and flown state histories against the vehicle limits");
  if (d.states.size() == 0) {
    doc.out() << no_data(d, kStatesCsv.file, "planned states (no accepted plan)");
    return doc.str();
  }
  // Planned samples by plan, and the acceptance times (a plan is flown until the next one).
  const CsvTable& st = d.states;
  const int cp = st.col(kStatesCsv["plan"]), ct = st.col(kStatesCsv["time_s"]), ca = st.col(kStatesCsv["t_s"]);
  std::map<int, std::vector<std::size_t>> rows;
  std::map<int, double> accepted;
  for (std::size_t r = 0; r < st.size(); ++r) {
    const int p = static_cast<int>(st.num(r, cp));
    rows[p].push_back(r);
    accepted[p] = st.num(r, ca);
  }
  std::vector<int> order;
  for (const auto& [p, a] : accepted) order.push_back(p);
  const CsvTable& fl = d.flown;
  const int fct = fl.col(kFlownStatesCsv["t_s"]);
  std::vector<double> ft;
  for (std::size_t r = 0; r < fl.size(); ++r) ft.push_back(fl.num(r, fct));
  const double t0 = 0.0, t1 = d.end_s;

  for (std::size_t k = 0; k < specs.size(); ++k) {
    const StateSpec& sp = specs[k];
    const int c = st.col(sp.planned), fc = fl.col(sp.flown);
    const bool heading = sp.planned == kStatesCsv["psi_rad"];
    double lo = 1e30, hi = -1e30;
    auto take = [&](double v) {
      if (std::isfinite(v)) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    };
    for (std::size_t r = 0; r < st.size(); ++r) take(st.num(r, c) * sp.scale);
    std::vector<double> fv;
    for (std::size_t r = 0; r < fl.size(); ++r) {
      double v = fl.num(r, fc) * sp.scale;
      if (heading && std::isfinite(v)) v = std::remainder(v, 360.0);
      fv.push_back(v);
      take(v);
    }
    take(sp.lim_lo);
    take(sp.lim_hi);
    if (heading) lo = -180.0, hi = 180.0;
    if (!(hi > lo)) lo -= 1.0, hi += 1.0;
    const double pad = 0.08 * (hi - lo);
    Plot p(doc, 70, top + k * (ph + gap), 1000, ph, t0, t1, lo - pad, hi + pad, false, sp.flip);
    p.axes(k + 1 == specs.size() ? "mission time (s)" : "", sp.label, "");
    p.begin_clip();
    if (std::isfinite(sp.lim_lo)) p.hline(sp.lim_lo, "stroke:#d62728;stroke-width:1.3;stroke-dasharray:6,4");
    if (std::isfinite(sp.lim_hi)) p.hline(sp.lim_hi, "stroke:#d62728;stroke-width:1.3;stroke-dasharray:6,4");
    // The initial plan's whole horizon, dashed.
    {
      const std::vector<std::size_t>& rr = rows.begin()->second;
      std::vector<double> xs, ys;
      for (std::size_t r : rr) {
        xs.push_back(st.num(r, ct));
        double v = st.num(r, c) * sp.scale;
        if (heading) v = std::remainder(v, 360.0);
        ys.push_back(v);
      }
      if (heading) break_wraps(xs, ys);
      p.line(xs, ys, "stroke:#e07b00;stroke-width:1.2;stroke-dasharray:5,3", "initial plan (whole horizon)");
    }
    {
      std::vector<double> fx = ft, fy = fv;
      if (heading) break_wraps(fx, fy);
      p.line(fx, fy, "stroke:#444;stroke-width:1", "flown (truth)");
    }
    // Each plan over the time it was the one being flown.
    for (std::size_t i = 0; i < order.size(); ++i) {
      const double a = accepted[order[i]], b = i + 1 < order.size() ? accepted[order[i + 1]] : t1;
      std::vector<double> xs, ys;
      const std::vector<std::size_t>& rr = rows[order[i]];
      for (std::size_t j = 0; j < rr.size(); ++j) {
        const double tt = st.num(rr[j], ct);
        const double tn = j + 1 < rr.size() ? st.num(rr[j + 1], ct) : tt;
        const double tp = j > 0 ? st.num(rr[j - 1], ct) : tt;
        if (tn < a || tp > b) continue;  // keep one sample either side for continuity
        xs.push_back(tt);
        double v = st.num(rr[j], c) * sp.scale;
        if (heading) v = std::remainder(v, 360.0);
        ys.push_back(v);
      }
      if (heading) break_wraps(xs, ys);
      p.line(xs, ys, "stroke:" + sequence_colour(i, order.size()) + ";stroke-width:2",
             "plan " + std::to_string(order[i]) + ", flown from " + num(a, 1) + " s");
    }
    p.end_clip();
    if (std::isfinite(sp.lim_hi))
      doc.out() << "<text x=\"1074\" y=\"" << num(p.py(sp.lim_hi) + 4) << "\" class=\"limlabel\">"
                << (sp.flip ? "max" : "+max") << "</text>\n";
    if (std::isfinite(sp.lim_lo))
      doc.out() << "<text x=\"1074\" y=\"" << num(p.py(sp.lim_lo) + 4) << "\" class=\"limlabel\">"
                << (sp.flip ? "min" : "-max") << "</text>\n";
  }
  return doc.str();
}

// --- messages ---------------------------------------------------------------------------------

struct EventStyle {
  int lane;
  char shape;
  const char* style;
  const char* label;  // short label in the zoomed view; empty: none
};

// Lanes, top to bottom.
const char* const kLanes[] = {"leader", "leader → follower", "follower → leader", "follower", "planner", "mission"};
constexpr int kLaneCount = 6;

bool event_style(const json& e, EventStyle& out) {
  const std::string src = jstr(e, "source"), type = jstr(e, "type");
  if (src == "channel" || src == "sil" || src == "truth") return false;  // frames are drawn from modem.csv
  if (type == "replan_started") return false;
  if (src == "leader") {
    if (type == "request_sent")
      out = {0, 's', "fill:#f2c200;stroke:#000", "request"};
    else if (type == "request_refused")
      out = {0, 'x', "stroke:#b00;stroke-width:2", "refused"};
    else if (type == "proceed_received")
      out = {0, 'o', "fill:#2ca02c;stroke:#000", "proceed rx"};
    else if (type == "cancel_received")
      out = {0, 'o', "fill:#d62728;stroke:#000", "cancel rx"};
    else if (type.find("given_up") != std::string::npos)
      out = {0, 'x', "stroke:#800;stroke-width:2.5", "given up"};
    else
      out = {0, 'o', "fill:#bbb;stroke:#555", ""};
    return true;
  }
  if (type == "plan_accepted" || type == "replan_accepted" || type == "avoidance_accepted") {
    out = {4, '|', "stroke:#2ca02c;stroke-width:2", ""};
    return true;
  }
  if (type == "replan_rejected" || type == "plan_rejected") {
    out = {4, '|', "stroke:#bbb;stroke-width:1", ""};
    return true;
  }
  if (type == "request_received")
    out = {3, 's', "fill:#f2c200;stroke:#000", "request rx"};
  else if (type == "proceed_sent")
    out = {3, '^', "fill:#2ca02c;stroke:#000", "proceed"};
  else if (type == "cancel_sent")
    out = {3, '^', "fill:#d62728;stroke:#000", "cancel"};
  else if (type == "message_queued")
    out = {3, '|', "stroke:#777;stroke-width:1.5", ""};
  else if (type == "message_acked")
    out = {3, 'o', "fill:#1f77b4;stroke:#000", "ack"};
  else if (type.find("retr") != std::string::npos)
    out = {3, '^', "fill:#ff7f0e;stroke:#000", "retry"};
  else if (type.find("given_up") != std::string::npos)
    out = {3, 'x', "stroke:#800;stroke-width:2.5", "given up"};
  else if (type == "evade_hold")
    out = {3, 's', "fill:#ff7f0e;stroke:#000", "evade"};
  else if (type == "evade_end")
    out = {3, 's', "fill:#fff;stroke:#ff7f0e;stroke-width:2", "evade end"};
  else if (type == "arrived" || type == "rendezvous" || type == "met")
    out = {3, 's', "fill:#111;stroke:#111", type == "arrived" ? "arrived" : "met"};
  else
    out = {3, 'o', "fill:#ddd;stroke:#777", ""};
  return true;
}

std::string event_tooltip(const json& e) {
  std::string s = num(jnum(e, "time_s", 0.0), 2) + " s " + jstr(e, "source") + " " + jstr(e, "type");
  for (auto it = e.begin(); it != e.end(); ++it) {
    if (it.key() == "source" || it.key() == "type" || it.key() == "time_s" ||
        it.key() == mission::event_key::kTime.name)
      continue;
    s += " " + it.key() + "=" + (it->is_string() ? it->get<std::string>() : it->dump());
  }
  return s;
}

const char* state_colour(const std::string& s) {
  if (s == "loiter") return "#c7c7c7";
  if (s == "planning") return "#f2c200";
  if (s == "transit") return "#9ecae1";
  if (s == "waiting") return "#c5b0d5";
  if (s == "met") return "#74c476";
  if (s == "failsafe") return "#fb6a4a";
  return "#eeeeee";
}

void message_panel(SvgDoc& doc, const RunData& d, double y, double t0, double t1, bool zoom, const std::string& title) {
  const double h = kLaneCount * 26.0;
  Plot p(doc, 150, y, 940, h, t0, t1, -0.5, kLaneCount - 0.5, false, true);
  p.axes("mission time (s)", "", title, 0.0);
  std::ostringstream& o = doc.out();
  for (int l = 0; l < kLaneCount; ++l)
    o << "<text x=\"145\" y=\"" << num(p.py(l) + 4) << "\" class=\"lane\" text-anchor=\"end\">" << esc(kLanes[l])
      << "</text>\n";
  p.begin_clip();
  // Mission states as bands.
  {
    const int ct = d.follower.col(kFollowerCsv["t_s"]), cs = d.follower.col(kFollowerCsv["mission_state"]);
    std::string cur;
    double since = 0.0;
    const double lane_y = p.py(5);
    auto band = [&](double a, double b, const std::string& s) {
      const double xa = std::max(p.px(a), p.x_px()), xb = std::min(p.px(b), p.x_px() + p.w_px());
      if (!(xb > xa)) return;
      o << "<rect class=\"data\" x=\"" << num(xa) << "\" y=\"" << num(lane_y - 9) << "\" width=\"" << num(xb - xa)
        << "\" height=\"18\" style=\"fill:" << state_colour(s) << "\"><title>" << esc(s) << " from " << num(a, 1)
        << " s to " << num(b, 1) << " s</title></rect>\n";
      if (xb - xa > 7.0 * static_cast<double>(s.size()))
        o << "<text x=\"" << num(xa + 3) << "\" y=\"" << num(lane_y + 4) << "\" class=\"bandlabel\">" << esc(s)
          << "</text>\n";
    };
    for (std::size_t r = 0; r < d.follower.size(); ++r) {
      const std::string& s = d.follower.str(r, cs);
      const double t = d.follower.num(r, ct);
      if (s != cur) {
        if (!cur.empty()) band(since, t, cur);
        cur = s;
        since = t;
      }
    }
    if (!cur.empty()) band(since, d.end_s, cur);
  }
  // Frames on the channel: delivered (dot and flight line) or lost (cross).
  const CsvTable& m = d.modem;
  const int ct = m.col(kModemCsv["t_s"]), cf = m.col(kModemCsv["from"]), cfa = m.col(kModemCsv["fate"]),
            ca = m.col(kModemCsv["arrival_s"]), ci = m.col(kModemCsv["frame_id"]), cr = m.col(kModemCsv["range_m"]),
            cpd = m.col(kModemCsv["p_delivery"]), cl = m.col(kModemCsv["length"]);
  for (std::size_t r = 0; r < m.size(); ++r) {
    const int lane = m.str(r, cf) == "leader" ? 1 : 2;
    const double t = m.num(r, ct), ta = m.num(r, ca);
    const bool lost = m.str(r, cfa) != "delivered";
    const std::string tip = "frame " + m.str(r, ci) + " " + m.str(r, cf) + " at " + num(t, 2) + " s, " + m.str(r, cl) +
                            " B, range " + m.str(r, cr) + " m, p " + m.str(r, cpd) + ": " +
                            (lost ? "lost" : "delivered at " + num(ta, 2) + " s");
    if (lost) {
      p.marker(t, lane, 'x', 8, "stroke:#d62728;stroke-width:2;fill:none", tip);
    } else {
      o << "<line x1=\"" << num(p.px(t)) << "\" y1=\"" << num(p.py(lane)) << "\" x2=\"" << num(p.px(ta)) << "\" y2=\""
        << num(p.py(lane)) << "\" style=\"stroke:#1f77b4;stroke-width:3;opacity:0.5\"/>\n";
      p.marker(t, lane, 'o', 7, "fill:#1f77b4;stroke:#0b3d6b", tip);
    }
  }
  // Events.
  double last_label_x[kLaneCount];
  std::fill(std::begin(last_label_x), std::end(last_label_x), -1e9);
  for (const json& e : d.events) {
    EventStyle es{};
    if (!event_style(e, es)) continue;
    const double t = jnum(e, "time_s", std::nan(""));
    if (!(t >= t0 - 1e-6 && t <= t1 + 1e-6)) continue;
    p.marker(t, es.lane, es.shape, es.shape == '|' ? 14 : 9, es.style, event_tooltip(e));
    if (zoom && es.label[0] != '\0') {
      std::string label = es.label;
      const double tx = jnum(e, "transmissions", 1.0);
      if (jstr(e, "type") == "message_acked" && tx > 1.0) label += " after " + num(tx, 0) + " transmissions";
      const bool crowded = p.px(t) - last_label_x[es.lane] < 60.0;  // then below the marker
      o << "<text x=\"" << num(p.px(t) + 5) << "\" y=\"" << num(p.py(es.lane) + (crowded ? 14 : -7))
        << "\" class=\"evlabel\">" << esc(label) << "</text>\n";
      if (!crowded) last_label_x[es.lane] = p.px(t);
    }
  }
  p.end_clip();
}

std::string figure_messages(const RunData& d) {
  SvgDoc doc("fig-messages", 1120, 470, "message timeline: requests, proceed and cancel, losses, retries, acks");
  message_panel(doc, d, 24, 0.0, d.end_s, false, "whole mission");
  // The zoom: the first two minutes after the first request (where the handshake happens).
  double tq = jnum(d.meta, "request_time_s", 0.0);
  for (const json& e : d.events)
    if (jstr(e, "type") == "request_sent") {
      tq = jnum(e, "time_s", tq);
      break;
    }
  const double z0 = std::max(0.0, tq - 5.0), z1 = std::min(d.end_s, z0 + 120.0);
  message_panel(doc, d, 24 + 6 * 26 + 62, z0, z1, true,
                "zoom: " + num(z0, 0) + " s to " + num(z1, 0) + " s (the handshake after the first request)");
  doc.out()
      << "<text x=\"150\" y=\"446\" class=\"legend\">frames: blue dot = sent and delivered (bar: in flight), red "
         "cross = lost (a lost frame followed by another of the same sender is the link's retry)</text>\n"
         "<text x=\"150\" y=\"461\" class=\"legend\">events: ■ yellow request, ▲ green proceed, ▲ red cancel, "
         "▲ orange retry, ● blue ack, ✕ dark red given up; planner: green = plan accepted, grey = re-plan rejected"
         "</text>\n";
  return doc.str();
}

// --- tables -----------------------------------------------------------------------------------

std::string fmt_value(const json& v) {
  if (v.is_number_float()) {
    const double x = v.get<double>();
    return std::fabs(x) >= 1e8 ? general(x, 3) : fixed(x, 1);
  }
  if (v.is_string()) return v.get<std::string>();
  if (v.is_array()) {
    std::string s;
    for (const json& x : v) s += (s.empty() ? "" : " ") + fmt_value(x);
    return s;
  }
  return v.dump();
}

std::string table_summary(const RunData& d) {
  const json& s = d.summary;
  std::ostringstream o;
  o << "<table id=\"table-summary\" class=\"kv\"><tbody>\n";
  auto row = [&](const std::string& k, const std::string& v) {
    o << "<tr class=\"data\"><th>" << esc(k) << "</th><td>" << esc(v) << "</td></tr>\n";
  };
  auto val = [&](const char* key) { return s.contains(key) ? fmt_value(s.at(key)) : std::string("-"); };
  row("scenario", val("scenario") + (d.meta.contains("description") ? " — " + jstr(d.meta, "description") : ""));
  row("algorithm / seed", val("algorithm") + " / " + val("seed"));
  row("outcome (truth)",
      val("outcome") + (jstr(s, "cancel_reason").size() > 2 ? " (" + jstr(s, "cancel_reason") + ")" : ""));
  if (s.contains("firmware")) {  // summaries before the truth verdict have neither object
    const json& fw = s.at("firmware");
    const json& tr = s.at("truth");
    auto sub = [](const json& o, const char* key) { return o.contains(key) ? fmt_value(o.at(key)) : std::string("-"); };
    row("firmware's claim (its navigation estimate)",
        sub(fw, "outcome") + " (state " + sub(fw, "final_state") + ", declared met at " + sub(fw, "met_time_s") +
            " s)" + (s.value("verdict_disagrees", false) ? " — DISAGREES with truth" : ""));
    row("truth: arrived at / met at / distance at Tr / at the end / to the leader",
        sub(tr, "arrival_time_s") + " s / " + sub(tr, "met_time_s") + " s / " + sub(tr, "distance_at_tr_m") + " m / " +
            sub(tr, "final_distance_m") + " m / " + sub(tr, "leader_distance_m") + " m");
  }
  row("rendezvous time Tr (mission time)", val("tr_abs_s") + " s ± " + val("eps_s") + " s");
  row("met at / tf / arrival from Tr (truth)",
      val("met_time_s") + " s / " + val("tf_s") + " s / " + val("arrival_error_s") + " s");
  row("minimum clearance: coast / obstacles (truth)",
      val("min_coast_clearance_m") + " m / " + val("min_obstacle_clearance_m") + " m");
  row("collisions", val("collisions"));
  if (s.contains("current_error")) {  // summaries before issue 14's forecast error have none
    const json& ce = s.at("current_error");
    auto sub = [&ce](const char* key) {  // m/s to the mm/s: the errors with HADCP are ~0.02 m/s
      return ce.contains(key) && ce.at(key).is_number() ? fixed(ce.at(key).get<double>(), 3) : std::string("-");
    };
    row("current RMS error along the track: forecast alone / with HADCP (forecast error asked / over the volume)",
        sub("forecast_track_rms_mps") + " / " + sub("estimate_track_rms_mps") + " m/s (" +
            sub("forecast_error_rms_mps") + " / " + sub("volume_rms_mps") + " m/s)");
  }
  row("plans accepted / re-plans started", val("plans_accepted") + " / " + val("replans"));
  row("first feasible plan at evaluation", val("first_feasible_eval"));
  row("modem frames sent / lost, retries, given up",
      val("frames_sent") + " / " + val("frames_lost") + ", " + val("retries") + ", " + val("given_up"));
  row("scheduler overruns / skips / frame overruns",
      val("sched_overruns") + " / " + val("sched_skips") + " / " + val("frame_overruns"));
  row("simulated time", val("sim_time_s") + " s");
  o << "</tbody></table>\n";
  return o.str();
}

std::string table_from_csv(const std::string& id, const CsvTable& t, const std::vector<std::string>& extra_head,
                           const std::vector<std::vector<std::string>>& extra) {
  std::ostringstream o;
  o << "<table id=\"" << id << "\" class=\"grid\"><thead><tr>";
  for (const std::string& h : t.header) o << "<th>" << esc(h) << "</th>";
  for (const std::string& h : extra_head) o << "<th>" << esc(h) << "</th>";
  o << "</tr></thead><tbody>\n";
  for (std::size_t r = 0; r < t.size(); ++r) {
    o << "<tr class=\"data\">";
    for (std::size_t c = 0; c < t.header.size(); ++c) o << "<td>" << esc(t.str(r, static_cast<int>(c))) << "</td>";
    if (r < extra.size())
      for (const std::string& v : extra[r]) o << "<td>" << esc(v) << "</td>";
    o << "</tr>\n";
  }
  o << "</tbody></table>\n";
  return o.str();
}

std::string table_scheduler(const RunData& d) {
  const CsvTable& t = d.scheduler;
  std::vector<std::vector<std::string>> extra;
  const int cr = t.col(kSchedulerCsv["runs"]), cm = t.col(kSchedulerCsv["mean_us"]),
            cx = t.col(kSchedulerCsv["max_us"]), cb = t.col(kSchedulerCsv["budget_us"]);
  for (std::size_t r = 0; r < t.size(); ++r) {
    const double cpu = t.num(r, cr) * t.num(r, cm) / (d.end_s * 1e6) * 100.0;
    const double peak = t.num(r, cb) > 0 ? t.num(r, cx) / t.num(r, cb) * 100.0 : 0.0;
    extra.push_back({num(cpu, 2), num(peak, 1)});
  }
  return table_from_csv("table-scheduler", t, {"cpu_%", "max/budget_%"}, extra);
}

std::string table_messages(const RunData& d) {
  struct Row {
    double t;
    std::string what, detail;
  };
  std::vector<Row> rows;
  const CsvTable& m = d.modem;
  const int ct = m.col(kModemCsv["t_s"]), ci = m.col(kModemCsv["frame_id"]), cf = m.col(kModemCsv["from"]),
            cto = m.col(kModemCsv["to"]), cfa = m.col(kModemCsv["fate"]), cl = m.col(kModemCsv["length"]),
            cr = m.col(kModemCsv["range_m"]), cpd = m.col(kModemCsv["p_delivery"]), ca = m.col(kModemCsv["arrival_s"]);
  for (std::size_t r = 0; r < m.size(); ++r)
    rows.push_back({m.num(r, ct), "frame " + m.str(r, ci) + " " + m.str(r, cf) + " → " + m.str(r, cto),
                    m.str(r, cfa) + ", " + m.str(r, cl) + " B, range " + m.str(r, cr) + " m, p_delivery " +
                        m.str(r, cpd) + (m.str(r, cfa) == "delivered" ? ", arrives " + m.str(r, ca) + " s" : "")});
  for (const json& e : d.events) {
    const std::string type = jstr(e, "type"), src = jstr(e, "source");
    if (type.rfind("replan", 0) == 0 || type == "plan_accepted" || type == "summary" || type == "message_lost")
      continue;
    std::string detail;
    for (auto it = e.begin(); it != e.end(); ++it) {
      if (it.key() == "source" || it.key() == "type" || it.key() == "time_s" ||
          it.key() == mission::event_key::kTime.name)
        continue;
      detail += (detail.empty() ? "" : ", ") + it.key() + "=" + (it->is_string() ? it->get<std::string>() : it->dump());
    }
    rows.push_back({jnum(e, "time_s", 0.0), src + " " + type, detail});
  }
  std::stable_sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.t < b.t; });
  std::ostringstream o;
  o << "<table id=\"table-messages\" class=\"grid\"><thead><tr><th>t (s)</th><th>what</th><th>details</th></tr></thead>"
       "<tbody>\n";
  std::size_t shown = 0;
  for (const Row& r : rows) {
    if (++shown > 500) break;
    o << "<tr class=\"data\"><td>" << num(r.t, 2) << "</td><td>" << esc(r.what) << "</td><td>" << esc(r.detail)
      << "</td></tr>\n";
  }
  o << "</tbody></table>\n";
  if (rows.size() > 500) o << "<p class=\"note\">(first 500 of " << rows.size() << " rows)</p>\n";
  return o.str();
}

std::string table_plans(const RunData& d) {
  // Why each plan was made: the mission logs one plan_accepted / replan_accepted event per
  // accepted plan, in order (at its next tick, so not at the same time as the runner sees it).
  using mission::MissionEventType;
  const char* const reason = mission::AcceptedPathKeys::kReason.name;
  std::vector<std::string> reasons;
  for (const json& e : d.events) {
    const std::string type = jstr(e, mission::event_key::kType.name);
    if (type == to_string(MissionEventType::PlanAccepted))
      reasons.push_back("first plan of request " + num(jnum(e, mission::event_key::kRequest.name, 0.0), 0));
    else if (type == to_string(MissionEventType::ReplanAccepted))
      reasons.push_back(jstr(e, reason));
    else if (type == to_string(MissionEventType::AvoidanceAccepted))
      reasons.push_back(jstr(e, reason) + " (late but collision-free)");
  }
  const CsvTable& t = d.plan_summary;
  std::vector<std::vector<std::string>> extra;
  for (std::size_t r = 0; r < t.size(); ++r) extra.push_back({reasons.size() == t.size() ? reasons[r] : std::string()});
  return table_from_csv("table-plans", t, {"reason"}, extra);
}

const char* kCss = R"(
body{font-family:"DejaVu Sans",Arial,Helvetica,sans-serif;margin:0;background:#f4f5f7;color:#222}
main{max-width:1160px;margin:0 auto;padding:14px 20px 40px;background:#fff}
h1{font-size:22px;margin:6px 0 2px}h2{font-size:17px;margin:26px 0 6px;border-bottom:1px solid #ddd;padding-bottom:3px}
p{font-size:13px;line-height:1.45;margin:4px 0 8px}.note{color:#666;font-size:12px}
.badge{display:inline-block;padding:2px 10px;border-radius:10px;color:#fff;font-weight:bold;font-size:13px}
.ok{background:#2e7d32}.bad{background:#c62828}
table{border-collapse:collapse;font-size:12px;margin:6px 0}
table.kv th{text-align:left;font-weight:normal;color:#555;padding:2px 14px 2px 0}table.kv td{padding:2px 0;font-weight:bold}
table.grid th,table.grid td{border:1px solid #ddd;padding:2px 6px;text-align:right}table.grid th{background:#f0f0f0}
table.grid td:nth-child(2),table.grid td:nth-child(3){text-align:left}
details{margin:6px 0}summary{cursor:pointer;font-size:13px;color:#345}
.legend-row{font-size:12px;margin:2px 0 8px}.legend-row span{margin-right:14px;white-space:nowrap}
.sw{display:inline-block;width:22px;height:0;border-top:3px solid;vertical-align:middle;margin-right:4px}
svg.fig{display:block;margin:4px 0;font-family:"DejaVu Sans",Arial,sans-serif}
svg .plotbg{fill:#fff}svg .frame{fill:none;stroke:#333;stroke-width:1}svg .grid{stroke:#e3e3e3;stroke-width:1}
svg .tick{font-size:10px;fill:#444}svg .axlabel{font-size:11px;fill:#222}svg .ptitle{font-size:12px;fill:#111;font-weight:bold}
svg .legend{font-size:11px;fill:#444}svg .limlabel{font-size:10px;fill:#d62728}svg .lane{font-size:11px;fill:#222}
svg .evlabel{font-size:9px;fill:#333}svg .bandlabel{font-size:10px;fill:#333}svg .nodata{font-size:14px;fill:#c62828}
svg .maplabel{font-size:9px;fill:#1b5e20}
svg .water{fill:#dbe9f6}svg .land{fill:#c8a36a}
svg .obst{fill:#2e8b57;fill-opacity:0.22;stroke:#2e8b57;stroke-width:1.2}svg .obstcore{fill:#1b5e20}
svg .obst0{fill:none;stroke:#2e8b57;stroke-width:1;stroke-dasharray:3,2}
svg .track{fill:none;stroke:#000;stroke-width:0.8;stroke-dasharray:1,2}
svg .startpt{fill:#d62728;stroke:#000}svg .rdvpt{fill:#ffd700;stroke:#000}svg .rdvpt2{fill:#ffa500;stroke:#000}
svg .replanpt{fill:#ffd700;stroke:#333;stroke-width:0.7}svg .vehicle{fill:#ffd700;stroke:#000}
)";

}  // namespace

const std::vector<std::string>& report_element_ids() {
  static const std::vector<std::string> ids = {"table-summary", "fig-map",      "fig-map-steps",  "fig-convergence",
                                               "fig-states",    "fig-messages", "table-messages", "table-scheduler"};
  return ids;
}

bool render_report(const std::string& dir, std::string& html, std::string& error) {
  RunData d;
  if (!load(dir, d, error)) return false;
  const std::string outcome = jstr(d.summary, "outcome");
  const bool success = d.summary.value("success", false);
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
    << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
    << "<title>rdv-sim report: " << esc(jstr(d.summary, "scenario")) << " / " << esc(jstr(d.summary, "algorithm"))
    << " / seed " << esc(jstr(d.summary, "seed")) << "</title>\n<style>" << kCss << "</style>\n</head>\n"
    << "<body data-report-check=\"pending\">\n<main>\n";
  o << "<h1>Mission report: " << esc(jstr(d.summary, "scenario")) << " <span class=\"badge " << (success ? "ok" : "bad")
    << "\">" << esc(outcome) << "</span></h1>\n";
  o << "<p class=\"note\">rdv-sim SIL run in <code>" << esc(dir) << "</code>; algorithm "
    << esc(jstr(d.summary, "algorithm")) << ", seed " << esc(jstr(d.summary, "seed"))
    << ". One self-contained page: every figure is static inline SVG "
    << "(hover an element for its values).</p>\n";
  if (!d.missing.empty()) {
    o << "<p class=\"note\">Logs not found (their figures are empty): ";
    for (const std::string& m : d.missing) o << "<code>" << esc(m) << "</code> ";
    o << "</p>\n";
  }
  if (d.bad_event_lines > 0)
    o << "<p class=\"note\">" << d.bad_event_lines << " unreadable lines in events.jsonl skipped.</p>\n";

  o << "<h2>Summary</h2>\n" << table_summary(d);

  o << "<h2>Map: currents, obstacles, plans and the flown path (paper Fig. 9, 11, 13, 15)</h2>\n"
    << "<div class=\"legend-row\"><span><i class=\"sw\" style=\"border-color:#b0171f\"></i>flown (truth)</span>"
    << "<span><i class=\"sw\" style=\"border-color:#e07b00;border-top-style:dashed\"></i>initial plan</span>"
    << "<span><i class=\"sw\" style=\"border-color:" << sequence_colour(1, 3)
    << "\"></i>re-plans (orange first, purple "
    << "last; ▲ where each starts)</span><span><i class=\"sw\" style=\"border-color:#2e8b57\"></i>obstacles: 2-sigma "
    << "boundary (dashed: at start, filled: at end; dots: track)</span><span><i class=\"sw\" "
       "style=\"border-color:#3a6ea5\">"
    << "</i>current (truth, at the follower's depth)</span><span>● start ■ rendezvous</span>"
    << "<span><i class=\"sw\" style=\"border-color:#555;border-top-style:dashed\"></i>leader</span></div>\n"
    << figure_map(d);
  o << "<p>Time steps: the truth current field every " << num(jnum(d.meta, "current_snapshot_period_s", 300.0), 0)
    << " s (it changes every " << num(jnum(d.meta, "current_update_period_s", 0.0), 0)
    << " s, Eq. 22), the obstacles' 2-sigma boundaries then (filled; dotted black: the firmware's own track), the plan "
       "being flown then (colour), the initial plan (thin dashed orange), the path flown so far and the follower "
       "(▲).</p>\n"
    << figure_map_steps(d);

  o << "<h2>Convergence: cost and constraint violation per iteration (paper Fig. 10, 12, 14, 17)</h2>\n"
    << "<p>The optimizer's per-generation record of every accepted plan: the best cost so far and the violation of "
       "that "
       "solution (log scales). The budget is population × iterations evaluations per episode.</p>\n"
    << figure_convergence(d);

  const json lim = d.meta.value("limits", json::object());
  o << "<h2>State histories against the limits (paper Fig. 18)</h2>\n"
    << "<p>Planned states of each accepted plan over the time it was flown (colour, orange first), the initial plan's "
       "whole horizon (orange dashed), and the flown truth (grey); red dashed: the limits u<sub>max</sub> "
    << num(jnum(lim, "u_max_mps"), 1) << " m/s, v<sub>max</sub> " << num(jnum(lim, "v_max_mps"), 1)
    << " m/s, θ<sub>max</sub> " << num(jnum(lim, "theta_max_rad") * kDeg, 0) << "°, r<sub>max</sub> "
    << num(jnum(lim, "r_max_radps") * kDeg, 0) << "°/s, depth " << num(jnum(lim, "depth_min_m"), 0) << "–"
    << num(jnum(lim, "depth_max_m"), 0)
    << " m (Eq. 11). u, v, w are the body-frame components of the ground velocity "
       "(docs/model.md).</p>\n"
    << figure_states(d);

  o << "<h2>Messages</h2>\n<p>Acoustic frames on the channel and the mission's message events; the planner lane marks "
       "each accepted plan and each rejected re-plan; the mission lane its state.</p>\n"
    << figure_messages(d) << "<details><summary>every frame and message event</summary>\n"
    << table_messages(d) << "</details>\n";

  o << "<h2>Scheduler</h2>\n<p>Task statistics of the firmware's scheduler over the run (in lockstep SIL the task time "
       "is simulated, so times are what the SIL clock charged).</p>\n"
    << table_scheduler(d);

  o << "<h2>Accepted plans</h2>\n<details><summary>" << d.plan_summary.size()
    << " plans: time, episode, tf, cost, evaluations, first feasible evaluation</summary>\n"
    << table_plans(d) << "</details>\n";

  o << "<p class=\"note\" id=\"report-check\">self-check: pending</p>\n</main>\n<script>\n(function(){\n  var ids=[";
  for (std::size_t i = 0; i < report_element_ids().size(); ++i)
    o << (i ? "," : "") << '"' << report_element_ids()[i] << '"';
  // Missing or blank figure: "missing:<ids>"; a figure that exists but has no data series
  // (e.g. no plan was ever accepted) is listed in data-report-empty.
  o << "];\n  var bad=[],empty=[];\n  ids.forEach(function(id){var e=document.getElementById(id);\n"
       "    if(!e||e.childElementCount===0)bad.push(id);else "
       "if(e.querySelectorAll('.data').length===0)empty.push(id);});\n"
       "  var ok=bad.length===0;\n  document.body.setAttribute('data-report-check',ok?'ok':'missing:'+bad.join(','));\n"
       "  document.body.setAttribute('data-report-empty',empty.join(','));\n"
       "  document.getElementById('report-check').textContent='self-check: '+(ok?'every figure present':'missing '+"
       "bad.join(', '))+(empty.length?'; without data: '+empty.join(', '):'; every figure has data');\n"
       "})();\n</script>\n</body>\n</html>\n";
  html = o.str();
  return true;
}

bool write_report(const std::string& dir, std::string& error) {
  std::string html;
  if (!render_report(dir, html, error)) return false;
  const std::string path = dir + "/report.html", tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary);
    if (!f) {
      error = tmp + ": cannot write";
      return false;
    }
    f << html;
    f.close();
    if (!f) {
      error = tmp + ": write failed";
      return false;
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    error = path + ": " + ec.message();
    return false;
  }
  return true;
}

}  // namespace rdv::sil::report
