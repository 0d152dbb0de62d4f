// sil/bench/bench_route.cpp — benchmark (not a test) of the route front-end (firmware/plan/route):
// on each shipped map, a far-apart start and rendezvous point in water, in still water and in a
// Lamb-vortex current (50 vortices, peak 1 m/s, radii scaled with the cell size) sampled on the
// default forecast grid: block factor, nodes, CPU times (median of --runs, CLOCK_THREAD_CPUTIME_ID)
// of the cold search (grid preparation included), of the re-search on the prepared grid, of one
// arrival query and one trace, the trace in steps of one operation (RouteTracer: its operations and
// the longest one), expansions per second, route length and vertices, earliest
// arrival, memory. Then the grid bias: open water (straight and every angle) and a round island
// whose any-angle shortest path is known in closed form. Figures in docs/planner.md.
//   bench_route [--runs 15] [--map NAME]... [--bias-only]
//
// The pair: the goal is the deep-water cell nearest a corner of the map (the corner whose search
// labels the most nodes), the start the labelled node farthest from it in time.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "firmware/plan/route.hpp"
#include "sil/bench/instances.hpp"
#include "sil/maps/map_loader.hpp"
#include "sil/ocean/currents_grid.hpp"
#include "sil/ocean/currents_truth.hpp"

using namespace rdv;
namespace bench = rdv::sil::bench;

namespace {

world::CoastMap g_map;  // ~620 KB, 400 KB, 171 KB: static
plan::RouteSearch g_route;
world::CurrentField g_current;
plan::Route g_path;

constexpr float kV = 2.5f;

void run_search(const Vec3f& goal, const world::CurrentField* current) {
  if (g_route.begin(goal, goal.z(), g_map, current) != Status::Ok) {
    std::fprintf(stderr, "bench_route: begin: %s\n", plan::to_string(g_route.error()));
    std::exit(1);
  }
  while (!g_route.finished()) g_route.step(0xffffffffu);
}

// The goal: the cell nearest a corner of the map that clears the coast by three route margins,
// for the corner whose search labels the most nodes.
Vec3f pick_goal() {
  const float clear_m = 3.0f * g_route.config().margin_m;
  Vec3f best(0.0f, 0.0f, 50.0f);
  std::uint32_t best_labelled = 0;
  const int corners[4][2] = {
      {0, 0}, {0, g_map.cols() - 1}, {g_map.rows() - 1, 0}, {g_map.rows() - 1, g_map.cols() - 1}};
  for (const auto& cn : corners) {
    long best_d2 = -1;
    Vec3f cand;
    for (int r = 0; r < g_map.rows(); ++r) {
      for (int c = 0; c < g_map.cols(); ++c) {
        if (g_map.cell_clearance_m(static_cast<std::uint16_t>(r), static_cast<std::uint16_t>(c)) < clear_m) continue;
        const long d2 = static_cast<long>(r - cn[0]) * (r - cn[0]) + static_cast<long>(c - cn[1]) * (c - cn[1]);
        if (best_d2 < 0 || d2 < best_d2) {
          best_d2 = d2;
          cand = Vec3f(g_map.cell_north_m(static_cast<std::uint16_t>(r)),
                       g_map.cell_east_m(static_cast<std::uint16_t>(c)), 50.0f);
        }
      }
    }
    if (best_d2 < 0) continue;
    run_search(cand, nullptr);
    if (g_route.labelled_nodes() > best_labelled) {
      best_labelled = g_route.labelled_nodes();
      best = cand;
    }
  }
  return best;
}

Vec3f pick_start(const Vec3f& goal) {
  run_search(goal, nullptr);
  float worst = -1.0f;
  Vec3f start = goal;
  for (std::uint32_t i = 0; i < g_route.nodes(); ++i) {
    const float t = g_route.node_time_s(i);
    if (std::isfinite(t) && t > worst) {
      worst = t;
      start = g_route.node_point(i).value();
    }
  }
  start.z() = 80.0f;
  return start;
}

template <typename F>
double median_cpu_ns(int runs, F&& f) {
  std::vector<double> ns;
  for (int r = 0; r < runs; ++r) {
    bench::Stopwatch sw;
    f();
    ns.push_back(sw.cpu_ns());
  }
  return bench::median(ns);
}

bool load_current_for_map(const std::string& name) {
  sil::VortexFieldParams p;
  p.seed = 20240615u ^ std::hash<std::string>{}(name);
  p.north_min_m = g_map.south_m();
  p.east_min_m = g_map.west_m();
  p.north_size_m = g_map.north_m() - g_map.south_m();
  p.east_size_m = g_map.east_m() - g_map.west_m();
  const double scale = g_map.cell_m() / 10.0;  // the paper's radii are for 10 m cells
  p.radius_min_m *= scale;
  p.radius_max_m *= scale;
  const sil::LambVortexField field(p);
  const sil::ForecastGrid grid = sil::sample_forecast(field, sil::default_forecast_grid(p));
  return g_current.init(grid.view()) == Status::Ok;
}

void bench_map(const std::string& name, int runs) {
  auto m = sil::maps::load_map(sil::maps::default_data_dir() + "/maps/" + name + ".pgm");
  if (!m.ok() || g_map.init(m.value().view()) != Status::Ok) {
    std::fprintf(stderr, "bench_route: %s: %s\n", name.c_str(), m.ok() ? "CoastMap::init failed" : m.error().c_str());
    std::exit(1);
  }
  plan::RouteConfig cfg;
  cfg.speed_mps = kV;
  if (g_route.configure(cfg) != Status::Ok) std::exit(1);
  g_route.invalidate_grid();
  const Vec3f goal = pick_goal();
  const Vec3f start = pick_start(goal);
  if (!load_current_for_map(name)) std::exit(1);
  std::printf("\n%s: %u x %u cells of %.0f m; start (%.0f, %.0f) goal (%.0f, %.0f), straight %.0f m\n", name.c_str(),
              g_map.rows(), g_map.cols(), g_map.cell_m(), start.x(), start.y(), goal.x(), goal.y(),
              std::hypot(goal.x() - start.x(), goal.y() - start.y()));
  const world::CurrentField* const currents[] = {nullptr, &g_current};
  for (const world::CurrentField* current : currents) {
    const double cold_ns = median_cpu_ns(runs, [&] {
      g_route.invalidate_grid();
      run_search(goal, current);
    });
    const double warm_ns = median_cpu_ns(runs, [&] { run_search(goal, current); });
    plan::RouteArrival arr;
    const double arrival_ns = median_cpu_ns(runs, [&] { arr = g_route.arrival(start); });
    Status st = Status::Ok;
    const double trace_ns = median_cpu_ns(runs, [&] { st = g_route.trace(start, g_path); });
    // The same trace one operation per step (RouteTracer): its operations and the longest one.
    std::uint32_t trace_ops = 0;
    std::vector<double> longest_ns;
    for (int r = 0; r < runs; ++r) {
      plan::RouteTracer t;
      double longest = 0.0;
      if (t.begin(g_route, start, g_path) == Status::Ok)
        while (!t.finished()) {
          const bench::Stopwatch sw;
          (void)t.step(1);
          longest = std::max(longest, sw.cpu_ns());
        }
      trace_ops = t.ops();
      longest_ns.push_back(longest);
    }
    const double longest_op_ns = bench::median(longest_ns);
    if (arr.error != plan::RouteError::None || st != Status::Ok) {
      std::printf("  %s: no route: %s\n", current ? "vortices" : "still", plan::to_string(arr.error));
      continue;
    }
    std::printf("  %-8s b=%u grid %ux%u nodes %u valid %u edges %u labelled %u expansions %u\n",
                current ? "vortices" : "still", g_route.block(), g_route.grid_rows(), g_route.grid_cols(),
                g_route.nodes(), g_route.valid_nodes(), g_route.edges(), g_route.labelled_nodes(),
                g_route.expansions());
    std::printf(
        "           cold search %.1f ms, re-search %.1f ms (%.2f M expansions/s), arrival %.1f us, trace %.1f us\n",
        cold_ns * 1e-6, warm_ns * 1e-6, g_route.expansions() / (warm_ns * 1e-9) * 1e-6, arrival_ns * 1e-3,
        trace_ns * 1e-3);
    std::printf("           trace in steps of one operation: %u operations, the longest %.1f us\n", trace_ops,
                longest_op_ns * 1e-3);
    std::printf(
        "           route %.0f m, %u vertices; earliest arrival %.0f s (grid %.0f s, traced %.0f s, %+.2f %%)\n",
        g_path.length_m(), g_path.count, arr.time_s, arr.grid_time_s, g_path.time_s(),
        100.0 * (g_path.time_s() / arr.grid_time_s - 1.0));
  }
}

// Open water, b = 2 (350 x 350 cells of 10 m) and b = 1 (180 x 180): the grid time against the
// straight line at every whole degree, from 1.2 km (b = 2) or 0.6 km (b = 1) away.
void open_water_bias() {
  static std::vector<std::uint8_t> raster;
  std::printf("\nopen water (no shortcut, no straight line): grid time / exact\n");
  for (int side : {350, 180}) {
    raster.assign(static_cast<std::size_t>(side) * side, 1);
    hal::MapView v;
    v.water = raster.data();
    v.rows = v.cols = static_cast<std::uint16_t>(side);
    v.cell_m = 10.0f;
    v.origin_north_m = side * 10.0;
    if (g_map.init(v) != Status::Ok) std::exit(1);
    plan::RouteConfig cfg;
    cfg.speed_mps = kV;
    if (g_route.configure(cfg) != Status::Ok) std::exit(1);
    const float c = side * 5.0f, r = side == 350 ? 1200.0f : 600.0f;
    const Vec3f goal(c, c, 50.0f);
    run_search(goal, nullptr);
    double worst = 0.0, sum = 0.0;
    int worst_deg = 0, count = 0;
    double at[4] = {0, 0, 0, 0};
    for (int deg = 0; deg <= 90; ++deg) {
      const float a = static_cast<float>(deg) * 3.14159265f / 180.0f;
      const Vec3f s(c + r * std::cos(a), c + r * std::sin(a), 50.0f);
      const plan::RouteArrival arr = g_route.arrival(s);
      const double ratio = arr.grid_time_s / (std::hypot(s.x() - c, s.y() - c) / kV) - 1.0;
      if (ratio > worst) {
        worst = ratio;
        worst_deg = deg;
      }
      sum += ratio;
      ++count;
      if (deg == 0) at[0] = ratio;
      if (deg == 13) at[1] = ratio;
      if (deg == 27) at[2] = ratio;
      if (deg == 45) at[3] = ratio;
    }
    std::printf(
        "  b=%u: worst %+.2f %% at %d deg, mean %+.2f %%; 0 deg %+.2f %%, 13 deg %+.2f %%, 27 deg %+.2f %%, "
        "45 deg %+.2f %%\n",
        g_route.block(), 100.0 * worst, worst_deg, 100.0 * sum / count, 100.0 * at[0], 100.0 * at[1], 100.0 * at[2],
        100.0 * at[3]);
  }
}

// A round island (radius 300 m, 10 m cells) between start and goal, 1.2 km each side of its
// centre: the shortest path clear by the margin is two tangents and an arc of radius
// R = 300 m + margin: 2 sqrt(D^2 - R^2) + R (pi - 2 acos(R / D)), whatever the axis's angle.
// At the full node budget (b = 2) and at 4900 nodes (b = 5).
void island_bias() {
  static std::vector<std::uint8_t> raster;
  const int side = 350;
  const double cell = 10.0, c = side * cell / 2.0, radius = 300.0;
  raster.assign(static_cast<std::size_t>(side) * side, 1);
  for (int r = 0; r < side; ++r)
    for (int k = 0; k < side; ++k)
      if (std::hypot((r + 0.5) * cell - c, (k + 0.5) * cell - c) < radius)
        raster[static_cast<std::size_t>(r) * side + k] = 0;
  hal::MapView v;
  v.water = raster.data();
  v.rows = v.cols = side;
  v.cell_m = static_cast<float>(cell);
  v.origin_north_m = side * cell;
  if (g_map.init(v) != Status::Ok) std::exit(1);
  for (std::uint32_t budget : {static_cast<std::uint32_t>(cap::kRouteMaxNodes), 4900u}) {
    plan::RouteConfig cfg;
    cfg.speed_mps = kV;
    cfg.max_nodes = budget;
    if (g_route.configure(cfg) != Status::Ok) std::exit(1);
    const double d = 1200.0, rr = radius + cfg.margin_m;
    const double exact = (2.0 * std::sqrt(d * d - rr * rr) + rr * (3.14159265358979 - 2.0 * std::acos(rr / d))) / kV;
    double worst_grid = 0.0, worst_traced = 0.0;
    int most_vertices = 0;
    for (int deg = 0; deg < 45; deg += 3) {
      const double a = deg * 3.14159265358979 / 180.0;
      const Vec3f goal(static_cast<float>(c + d * std::cos(a)), static_cast<float>(c + d * std::sin(a)), 50.0f);
      const Vec3f start(static_cast<float>(c - d * std::cos(a)), static_cast<float>(c - d * std::sin(a)), 50.0f);
      run_search(goal, nullptr);
      const plan::RouteArrival arr = g_route.arrival(start);
      if (arr.error != plan::RouteError::None || g_route.trace(start, g_path) != Status::Ok) std::exit(1);
      worst_grid = std::max(worst_grid, arr.grid_time_s / exact - 1.0);
      worst_traced = std::max(worst_traced, g_path.time_s() / exact - 1.0);
      most_vertices = std::max(most_vertices, static_cast<int>(g_path.count));
    }
    std::printf(
        "\nround island r = 300 m, margin 30 m, start and goal 1.2 km from its centre, axis at 0..42 deg,\n"
        "b = %u: worst grid %+.2f %%, worst traced %+.2f %% (at most %d vertices) against the exact %.1f s\n",
        g_route.block(), 100.0 * worst_grid, 100.0 * worst_traced, most_vertices, exact);
  }
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 15;
  std::vector<std::string> maps;
  bool shipped = true;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--bias-only")) shipped = false;
    if (!std::strcmp(argv[i], "--runs") && i + 1 < argc)
      runs = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--map") && i + 1 < argc)
      maps.emplace_back(argv[++i]);
  }
  if (maps.empty() && shipped) maps = {"no_oygarden_skerries", "sa_sjb_reevesby", "sa_portlincoln_35km"};
  std::printf("sizeof(RouteSearch) = %zu bytes (%.1f KB; cap::kRouteMaxNodes = %zu), sizeof(Route) = %zu bytes\n",
              sizeof(plan::RouteSearch), sizeof(plan::RouteSearch) / 1024.0, cap::kRouteMaxNodes, sizeof(plan::Route));
  std::printf("median of %d runs, CPU time of this thread\n", runs);
  for (const std::string& m : maps) bench_map(m, runs);
  open_water_bias();
  island_bias();
  return 0;
}
