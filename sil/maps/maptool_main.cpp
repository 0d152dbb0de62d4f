// sil/maps/maptool_main.cpp — rdv-maptool: make, inspect and draw coast masks.
//   rdv-maptool kmeans --image X.png --k 3 --seed 1 --out mask.pgm [--rule blue-over-red]
//   rdv-maptool render --map X.pgm --out X.svg|X.png [--field] [--scale 2] [--band-m 25]
//   rdv-maptool compare --a mask.pgm --b reference.pgm [--min-agreement 0.95]
//   rdv-maptool info --map X.pgm
//   rdv-maptool import --input coast.gpkg --centre LON,LAT --size-m 3500 --cell-m 10 --out X.pgm
//   rdv-maptool scenario --map X.pgm --start LON,LAT --point LON,LAT --out site.json [--tr-route-factor 1.05]
// Exit codes (README.md, "Exit codes"; sil/common/exit_codes.hpp): 0 done, 1 compare below
// --min-agreement, 2 a usage or input error (a refused import, position or file: nothing
// written), 3 an internal error (a file that cannot be written).
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "firmware/plan/planner.hpp"
#include "firmware/plan/route.hpp"
#include "firmware/world/coast_map.hpp"
#include "sil/common/cli.hpp"
#include "sil/maps/kmeans.hpp"
#include "sil/maps/map_import.hpp"
#include "sil/maps/map_loader.hpp"
#include "sil/maps/map_render.hpp"
#include "sil/maps/png_io.hpp"
#include "sil/maps/site_scenario.hpp"

namespace maps = rdv::sil::maps;
namespace cli = rdv::sil::cli;

namespace {

rdv::world::CoastMap g_map;      // ~620 KB: static, never on the stack
rdv::plan::RouteSearch g_route;  // ~390 KB: static too

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

int run_kmeans(const std::string& image_path, int k, std::uint64_t seed, int max_iter, const std::string& rule_name,
               const std::string& out_path, double cell_m, int epsg, double e0, double n0) {
  maps::KmeansOptions opt;
  opt.k = k;
  opt.seed = seed;
  opt.max_iterations = max_iter;
  if (!maps::parse_water_rule(rule_name, opt.rule)) {
    std::fprintf(stderr, "rdv-maptool: unknown rule '%s' (blue-over-red or bluest)\n", rule_name.c_str());
    return cli::kExitInput;
  }
  auto img = maps::read_png(image_path);
  if (!img.ok()) {
    std::fprintf(stderr, "rdv-maptool: %s\n", img.error().c_str());
    return cli::kExitInput;
  }
  const auto& im = img.value();
  if (im.width > 65535 || im.height > 65535) {
    std::fprintf(stderr, "rdv-maptool: %s: image too large for a mask\n", image_path.c_str());
    return cli::kExitInput;
  }
  maps::KmeansResult res;
  if (std::string e = maps::kmeans_segment(im, opt, res); !e.empty()) {
    std::fprintf(stderr, "rdv-maptool: %s\n", e.c_str());
    return cli::kExitInput;
  }
  maps::GreyRaster mask;
  mask.cols = static_cast<std::uint16_t>(im.width);
  mask.rows = static_cast<std::uint16_t>(im.height);
  mask.pixels.resize(res.water.size());
  std::size_t wet = 0;
  for (std::size_t i = 0; i < res.water.size(); ++i) {
    mask.pixels[i] = res.water[i] ? 255 : 0;
    wet += res.water[i];
  }
  const std::string comment = "k-means mask of " + image_path + " (k=" + std::to_string(k) +
                              ", seed=" + std::to_string(seed) + ", rule=" + maps::to_string(opt.rule) +
                              "), 255=water 0=land";
  if (std::string e = maps::write_pgm(out_path, mask, comment); !e.empty()) {
    std::fprintf(stderr, "rdv-maptool: %s\n", e.c_str());
    return cli::kExitInternal;
  }
  maps::MapMetadata meta;
  const std::string base =
      out_path.substr(out_path.find_last_of('/') == std::string::npos ? 0 : out_path.find_last_of('/') + 1);
  meta.name = base.substr(0, base.find_last_of('.'));
  meta.rows = mask.rows;
  meta.cols = mask.cols;
  meta.cell_m = cell_m;
  meta.epsg = epsg;
  meta.utm_zone = static_cast<std::int16_t>(epsg == 0 ? 0 : (epsg < 32700 ? epsg % 100 : -(epsg % 100)));
  meta.e_min_m = e0;
  meta.e_max_m = e0 + mask.cols * cell_m;
  meta.n_min_m = n0;
  meta.n_max_m = n0 + mask.rows * cell_m;
  meta.water_fraction = static_cast<double>(wet) / static_cast<double>(res.water.size());
  meta.extra.emplace_back("encoding", base + " binary PGM (P5); 255 = water, 0 = land; row 0 = north, col 0 = west");
  meta.extra.emplace_back("method", "k-means (paper Eq. 15) on RGB of " + image_path + ": k = " + std::to_string(k) +
                                        ", seed " + std::to_string(seed) + ", k-means++ init (PCG32), " +
                                        std::to_string(res.iterations) + " Lloyd iterations" +
                                        (res.converged ? " (converged)" : " (iteration cap)") + "; water rule " +
                                        maps::to_string(opt.rule));
  const std::string txt = maps::metadata_path_for(out_path);
  if (std::string e = maps::write_metadata(txt, meta); !e.empty()) {
    std::fprintf(stderr, "rdv-maptool: %s\n", e.c_str());
    return cli::kExitInternal;
  }
  std::printf("k-means: %ux%u pixels, k=%d, seed=%llu, %d iterations%s, objective %.6g\n", im.width, im.height, k,
              static_cast<unsigned long long>(seed), res.iterations, res.converged ? " (converged)" : " (cap)",
              res.objective);
  for (int j = 0; j < k; ++j) {
    std::printf("  cluster %d: %zu px, mean RGB (%.1f, %.1f, %.1f) -> %s\n", j, res.count[j], res.centre_rgb[3 * j],
                res.centre_rgb[3 * j + 1], res.centre_rgb[3 * j + 2], res.cluster_is_water[j] ? "water" : "land");
  }
  std::printf("water fraction %.4f; wrote %s and %s\n", meta.water_fraction, out_path.c_str(), txt.c_str());
  return 0;
}

int run_compare(const std::string& a, const std::string& b, double min_agreement) {
  auto ra = maps::read_pgm(a);
  auto rb = maps::read_pgm(b);
  if (!ra.ok() || !rb.ok()) {
    std::fprintf(stderr, "rdv-maptool: %s\n", (!ra.ok() ? ra.error() : rb.error()).c_str());
    return cli::kExitInput;
  }
  if (ra.value().rows != rb.value().rows || ra.value().cols != rb.value().cols) {
    std::fprintf(stderr, "rdv-maptool: %s is %ux%u but %s is %ux%u\n", a.c_str(), ra.value().cols, ra.value().rows,
                 b.c_str(), rb.value().cols, rb.value().rows);
    return cli::kExitInput;
  }
  const auto& pa = ra.value().pixels;
  const auto& pb = rb.value().pixels;
  std::size_t agree = 0, ww = 0, wl = 0, lw = 0, ll = 0;
  for (std::size_t i = 0; i < pa.size(); ++i) {
    const bool x = pa[i] >= 128, y = pb[i] >= 128;
    agree += x == y;
    (x ? (y ? ww : wl) : (y ? lw : ll))++;
  }
  const double f = static_cast<double>(agree) / static_cast<double>(pa.size());
  std::printf("agreement %.4f (%zu of %zu pixels); water/water %zu, water/land %zu, land/water %zu, land/land %zu\n", f,
              agree, pa.size(), ww, wl, lw, ll);
  if (min_agreement > 0.0 && f < min_agreement) {
    std::fprintf(stderr, "rdv-maptool: agreement %.4f below the required %.4f\n", f, min_agreement);
    return cli::kExitUnmet;
  }
  return 0;
}

bool load_into_map(const std::string& path) {
  auto m = maps::load_map(path);
  if (!m.ok()) {
    std::fprintf(stderr, "rdv-maptool: %s\n", m.error().c_str());
    return false;
  }
  const rdv::Status st = g_map.init(m.value().view());
  if (st != rdv::Status::Ok) {
    std::fprintf(stderr, "rdv-maptool: %s: CoastMap::init failed: %s\n", path.c_str(), rdv::to_string(st));
    return false;
  }
  return true;
}

int run_render(const std::string& map_path, const std::string& out, const maps::RenderOptions& opt) {
  if (!load_into_map(map_path)) return cli::kExitInput;
  if (ends_with(out, ".png")) {
    const maps::RgbImage img = maps::render_image(g_map, opt);
    if (std::string e = maps::write_png(out, img); !e.empty()) {
      std::fprintf(stderr, "rdv-maptool: %s\n", e.c_str());
      return cli::kExitInternal;
    }
  } else if (ends_with(out, ".svg")) {
    std::string svg;
    if (std::string e = maps::render_svg(g_map, opt, svg); !e.empty()) {
      std::fprintf(stderr, "rdv-maptool: %s: %s\n", out.c_str(), e.c_str());
      return cli::kExitInput;
    }
    std::ofstream f(out);
    f << svg;
    if (!f) {
      std::fprintf(stderr, "rdv-maptool: %s: write error\n", out.c_str());
      return cli::kExitInternal;
    }
  } else {
    std::fprintf(stderr, "rdv-maptool: %s: output must end in .svg or .png\n", out.c_str());
    return cli::kExitInput;
  }
  std::printf("wrote %s\n", out.c_str());
  return 0;
}

int run_info(const std::string& map_path) {
  auto m = maps::load_map(map_path);
  if (!m.ok()) {
    std::fprintf(stderr, "rdv-maptool: %s\n", m.error().c_str());
    return cli::kExitInput;
  }
  const auto& lm = m.value();
  std::printf(
      "%s: %u x %u cells (cols x rows) of %g m, EPSG %d (zone %d), E %.1f .. %.1f, N %.1f .. %.1f, water %.4f\n",
      map_path.c_str(), lm.cols, lm.rows, lm.cell_m, lm.meta.epsg, lm.meta.utm_zone, lm.meta.e_min_m, lm.meta.e_max_m,
      lm.meta.n_min_m, lm.meta.n_max_m, lm.water_fraction());
  if (!load_into_map(map_path)) return cli::kExitInput;
  float lo = 0.0f, hi = 0.0f;
  for (std::uint16_t r = 0; r < g_map.rows(); ++r)
    for (std::uint16_t c = 0; c < g_map.cols(); ++c) {
      const float d = g_map.cell_clearance_m(r, c);
      lo = d < lo ? d : lo;
      hi = d > hi ? d : hi;
    }
  std::printf("signed clearance at cell centres: %.1f .. %.1f m\n", lo, hi);
  return 0;
}

// "a,b[,...]" -> `n` finite numbers (n_alt: another accepted count, e.g. a square's one side;
// n = 0: any count but none).
bool parse_numbers(const std::string& text, const char* option, std::size_t n, std::vector<double>& out,
                   std::size_t n_alt = 0) {
  out.clear();
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size() || !std::isfinite(v)) {
      std::fprintf(stderr, "rdv-maptool: %s '%s': '%s' is not a number\n", option, text.c_str(), item.c_str());
      return false;
    }
    out.push_back(v);
  }
  if (n == 0 && !out.empty()) return true;
  if (out.size() != n && (n_alt == 0 || out.size() != n_alt)) {
    std::fprintf(stderr, "rdv-maptool: %s '%s': expected %zu comma-separated numbers%s\n", option, text.c_str(), n,
                 n_alt != 0 ? (" (or " + std::to_string(n_alt) + ")").c_str() : "");
    return false;
  }
  return true;
}

std::string stem_of(const std::string& path) { return std::filesystem::path(path).stem().string(); }

struct ImportCli {
  maps::ImportOptions opt;
  std::string centre, size, bounds, water = "ocean", raster_water, raster_land, out;
};

void add_import_command(CLI::App& app, CLI::App*& cmd, ImportCli& c) {
  cmd = app.add_subcommand("import", "make a coast mask (PGM + .txt) from a coastline GDAL/OGR reads (docs/maps.md)");
  cmd->add_option("--input", c.opt.inputs,
                  "vector coastline (Shapefile, GeoPackage, GeoJSON, GSHHG shapefiles; repeatable) or one raster "
                  "land mask (GeoTIFF)")
      ->required();
  cmd->add_option("--layer", c.opt.layer, "vector: read only this layer of each input (default: every layer)");
  cmd->add_option("--source-crs", c.opt.source_crs, "override the inputs' CRS (EPSG:4326, WKT or PROJ string)");
  cmd->add_option("--centre", c.centre, "window centre LON,LAT in WGS84 (negative first: --centre=-70.6,41.5)");
  cmd->add_option("--size-m", c.size, "window size in metres: SIDE or EAST,NORTH");
  cmd->add_option("--utm-bounds", c.bounds, "window as UTM outer edges EMIN,NMIN,EMAX,NMAX (needs --epsg)");
  cmd->add_option("--epsg", c.opt.window.epsg, "WGS84 UTM EPSG code (326zz/327zz); default: the centre's zone");
  cmd->add_option("--cell-m", c.opt.window.cell_m, "cell size in metres")->capture_default_str();
  cmd->add_option("--water", c.water,
                  "ocean: only GSHHG level 0 is water (lakes are land); lakes: even levels (ocean, lake, pond) are "
                  "water")
      ->capture_default_str();
  cmd->add_option("--level-field", c.opt.level_field, "the polygons' GSHHG level attribute")->capture_default_str();
  cmd->add_option("--raster-water", c.raster_water, "raster: comma-separated values that are water (others land)");
  cmd->add_option("--raster-land", c.raster_land,
                  "raster: comma-separated values that are land (others water); default: nonzero is land");
  cmd->add_option("--name", c.opt.name, "map name (default: the output's stem)");
  cmd->add_option("--description", c.opt.description, "what the map shows (sidecar 'description')");
  cmd->add_option("--source-note", c.opt.source_note, "provenance of the input data (appended to 'source')");
  cmd->add_option("--license", c.opt.license, "the input data's license (sidecar 'license')");
  cmd->add_option("--citation", c.opt.citation, "how to cite the input data");
  cmd->add_option("--out", c.out, "output mask .pgm (the sidecar .txt is written beside it)")->required();
}

int run_import(ImportCli& c) {
  maps::ImportOptions& o = c.opt;
  std::vector<double> v;
  if (!c.centre.empty()) {
    if (!parse_numbers(c.centre, "--centre", 2, v)) return cli::kExitInput;
    o.window.has_centre = true;
    o.window.centre_lon_deg = v[0];
    o.window.centre_lat_deg = v[1];
    if (c.size.empty()) {
      std::fprintf(stderr, "rdv-maptool: --centre needs --size-m (the window's size in metres)\n");
      return cli::kExitInput;
    }
    if (!parse_numbers(c.size, "--size-m", 2, v, 1)) return cli::kExitInput;
    o.window.width_m = v[0];
    o.window.height_m = v.size() == 2 ? v[1] : v[0];
  }
  if (!c.bounds.empty()) {
    if (!parse_numbers(c.bounds, "--utm-bounds", 4, v)) return cli::kExitInput;
    o.window.has_bounds = true;
    o.window.e_min_m = v[0];
    o.window.n_min_m = v[1];
    o.window.e_max_m = v[2];
    o.window.n_max_m = v[3];
  }
  if (c.water != "ocean" && c.water != "lakes") {
    std::fprintf(stderr, "rdv-maptool: --water '%s': expected ocean or lakes\n", c.water.c_str());
    return cli::kExitInput;
  }
  o.water = c.water == "lakes" ? maps::GshhgWater::OceanAndLakes : maps::GshhgWater::Ocean;
  if (!c.raster_water.empty() && !parse_numbers(c.raster_water, "--raster-water", 0, o.raster_water_values))
    return cli::kExitInput;
  if (!c.raster_land.empty() && !parse_numbers(c.raster_land, "--raster-land", 0, o.raster_land_values))
    return cli::kExitInput;
  if (o.name.empty()) o.name = stem_of(c.out);
  auto m = maps::import_map(o);
  if (!m.ok()) {
    std::fprintf(stderr, "rdv-maptool import: %s\n", m.error().c_str());
    return cli::kExitInput;
  }
  if (std::string e = maps::write_imported_map(c.out, m.value()); !e.empty()) {
    std::fprintf(stderr, "rdv-maptool import: %s\n", e.c_str());
    return cli::kExitInternal;
  }
  // What we wrote must be what the map loader and the firmware's coast map take.
  if (!load_into_map(c.out)) return cli::kExitInput;
  const auto& mm = m.value();
  std::printf("import: %u x %u cells of %g m, EPSG %d, E %.1f .. %.1f, N %.1f .. %.1f, water %.4f; wrote %s and %s\n",
              mm.meta.cols, mm.meta.rows, mm.meta.cell_m, mm.meta.epsg, mm.meta.e_min_m, mm.meta.e_max_m,
              mm.meta.n_min_m, mm.meta.n_max_m, mm.meta.water_fraction, c.out.c_str(),
              maps::metadata_path_for(c.out).c_str());
  return 0;
}

struct ScenarioCli {
  maps::SiteScenarioOptions opt;
  std::string map, start, point, out;
  bool no_currents = false, no_obstacles = false;
  double tr_route_factor = 0.0;  // > 0: Tr = this x the route front-end's earliest arrival
};

void add_scenario_command(CLI::App& app, CLI::App*& cmd, ScenarioCli& c) {
  cmd = app.add_subcommand("scenario", "write a scenario file for a site from its map and two lon/lat positions");
  maps::SiteScenarioOptions& o = c.opt;
  cmd->add_option("--map", c.map, "mask .pgm with its .txt (georeferenced: UTM)")->required();
  cmd->add_option("--start", c.start, "the follower's start LON,LAT (WGS84)")->required();
  cmd->add_option("--point", c.point, "the rendezvous point LON,LAT (WGS84)")->required();
  cmd->add_option("--out", c.out, "output scenario .json")->required();
  cmd->add_option("--map-file", o.map_file, "what to write as map.file (default: relative to --out's folder)");
  cmd->add_option("--name", o.name, "scenario name (default: the output's stem)");
  cmd->add_option("--description", o.description, "scenario description");
  cli::add_seed_option(cmd, "--seed", o.seed, "base seed, 0..2^64-1 (default 1)");
  cmd->add_option("--depth-m", o.depth_m, "depth of the start, the rendezvous and the leader")->capture_default_str();
  cmd->add_option("--request-time-s", o.request_time_s, "the leader's first broadcast")->capture_default_str();
  cmd->add_option("--tr-s", o.tr_s, "rendezvous time Tr after the first broadcast")->capture_default_str();
  cmd->add_option("--eps-s", o.eps_s, "arrival window eps (Eq. 12)")->capture_default_str();
  cmd->add_option("--duration-s", o.duration_s, "simulated duration (0: request + Tr + eps + 480 s)");
  cmd->add_option("--speed-mps", o.speed_mps, "the follower's speed V")->capture_default_str();
  cmd->add_option("--min-clearance-m", o.min_clearance_m, "refuse positions (and leader patterns) closer to land")
      ->capture_default_str();
  cmd->add_option("--leader-length-m", o.leader_length_m, "the leader's rectangle, first leg")->capture_default_str();
  cmd->add_option("--leader-width-m", o.leader_width_m, "the leader's rectangle, second leg")->capture_default_str();
  cmd->add_option("--leader-speed-mps", o.leader_speed_mps, "the leader's speed")->capture_default_str();
  cmd->add_option("--loiter-radius-m", o.loiter_radius_m, "the follower's loiter circle")->capture_default_str();
  cmd->add_option("--tr-route-factor", c.tr_route_factor,
                  "Tr = this x the earliest arrival of the planner's route search in still water, from the "
                  "start to the point at the planner's default margins (e.g. 1.05: a tight window; overrides --tr-s)");
  cmd->add_flag("--no-currents", c.no_currents, "no current field (default: scenario 4's Lamb vortices)");
  cmd->add_flag("--no-obstacles", c.no_obstacles, "no obstacles (default: scenario 4's groups)");
  cmd->add_option("--link-key", o.link_key_hex,
                  "32 hex digits, the link's pre-shared key (default: a fresh random one)");
}

std::string random_key_hex() {
  std::random_device rd;  // the OS's entropy: a key is configuration, never a constant in source
  std::string hex;
  for (int i = 0; i < 4; ++i) {
    char b[9];
    std::snprintf(b, sizeof b, "%08x", static_cast<unsigned>(rd()));
    hex += b;
  }
  return hex;
}

// The planner's own route search (firmware/plan/route.hpp, its default margins: the cost's coast
// margin at the ends, 30 m more between them) from the start to the point in still water; where it
// says no, the same search at the cost's margin alone (as the planner confirms a verdict).
maps::Loaded<double> route_time_s(const maps::SiteScenario& sc, const maps::SiteScenarioOptions& o) {
  const rdv::plan::PlannerConfig pc;
  rdv::plan::RouteConfig rc;
  rc.speed_mps = static_cast<float>(o.speed_mps);
  rc.end_margin_m = pc.weights.coast_margin_m;
  const float margins[2] = {pc.weights.coast_margin_m + pc.route_extra_margin_m, pc.weights.coast_margin_m};
  const rdv::Vec3f start(static_cast<float>(sc.start_north_m), static_cast<float>(sc.start_east_m),
                         static_cast<float>(o.depth_m));
  const rdv::Vec3f point(static_cast<float>(sc.point_north_m), static_cast<float>(sc.point_east_m),
                         static_cast<float>(o.depth_m));
  std::string why;
  for (const float m : margins) {
    rc.margin_m = m;
    if (g_route.configure(rc) != rdv::Status::Ok)
      return maps::Loaded<double>::failure("--tr-route-factor: bad route configuration");
    if (g_route.begin(point, point.z(), g_map, nullptr) != rdv::Status::Ok)
      return maps::Loaded<double>::failure(std::string("--tr-route-factor: the point: ") +
                                           rdv::plan::to_string(g_route.error()));
    while (!g_route.finished()) g_route.step(1u << 20);
    const rdv::plan::RouteArrival a = g_route.arrival(start);
    if (a.error == rdv::plan::RouteError::None) return maps::Loaded<double>::success(static_cast<double>(a.time_s));
    why = rdv::plan::to_string(a.error);
  }
  return maps::Loaded<double>::failure("--tr-route-factor: no route from the start: " + why);
}

int run_scenario(ScenarioCli& c) {
  maps::SiteScenarioOptions& o = c.opt;
  std::vector<double> v;
  if (!parse_numbers(c.start, "--start", 2, v)) return cli::kExitInput;
  o.start = {v[0], v[1]};
  if (!parse_numbers(c.point, "--point", 2, v)) return cli::kExitInput;
  o.point = {v[0], v[1]};
  o.currents = !c.no_currents;
  o.obstacles = !c.no_obstacles;
  if (o.name.empty()) o.name = stem_of(c.out);
  if (o.link_key_hex.empty()) o.link_key_hex = random_key_hex();
  if (o.map_file.empty()) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::path dir = fs::absolute(fs::path(c.out), ec).parent_path();
    const fs::path rel = fs::absolute(fs::path(c.map), ec).lexically_relative(dir);
    o.map_file = !rel.empty() && *rel.begin() != ".." ? rel.string() : fs::absolute(fs::path(c.map), ec).string();
  }
  auto m = maps::load_map(c.map);
  if (!m.ok()) {
    std::fprintf(stderr, "rdv-maptool scenario: %s\n", m.error().c_str());
    return cli::kExitInput;
  }
  if (g_map.init(m.value().view()) != rdv::Status::Ok) {
    std::fprintf(stderr, "rdv-maptool scenario: %s: CoastMap::init refused the map\n", c.map.c_str());
    return cli::kExitInput;
  }
  // With --tr-route-factor, the first pass only places the positions (Tr comes from the route).
  if (c.tr_route_factor > 0.0) o.tr_s = 1e7;
  auto s = maps::make_site_scenario(m.value(), g_map, o);
  if (!s.ok()) {
    std::fprintf(stderr, "rdv-maptool scenario: %s\n", s.error().c_str());
    return cli::kExitInput;
  }
  if (c.tr_route_factor > 0.0) {
    const auto t = route_time_s(s.value(), o);
    if (!t.ok()) {
      std::fprintf(stderr, "rdv-maptool scenario: %s\n", t.error().c_str());
      return cli::kExitInput;
    }
    o.tr_s = std::ceil(c.tr_route_factor * t.value());
    std::printf("scenario: route search's earliest arrival %.1f s (still water), Tr = %.3f x = %.0f s\n", t.value(),
                c.tr_route_factor, o.tr_s);
    s = maps::make_site_scenario(m.value(), g_map, o);
    if (!s.ok()) {
      std::fprintf(stderr, "rdv-maptool scenario: %s\n", s.error().c_str());
      return cli::kExitInput;
    }
  }
  std::ofstream f(c.out);
  f << s.value().json.dump(2) << '\n';
  f.close();
  if (!f) {
    std::fprintf(stderr, "rdv-maptool scenario: %s: write error\n", c.out.c_str());
    return cli::kExitInternal;
  }
  const auto& sc = s.value();
  std::printf(
      "scenario: start local N %.1f E %.1f, rendezvous N %.1f E %.1f (%.0f m apart), leader %g x %g m course %g; "
      "wrote %s\n",
      sc.start_north_m, sc.start_east_m, sc.point_north_m, sc.point_east_m, sc.distance_m, sc.leader_length_m,
      sc.leader_width_m, sc.leader_course_deg, c.out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "rdv-maptool: coast masks for the rendezvous planner (import a coastline, k-means from an image, render, "
      "compare, site scenarios)"};
  app.require_subcommand(1);

  auto* km = app.add_subcommand("kmeans", "cluster a colour image with k-means (paper Eq. 15) into a water mask");
  std::string image, out, rule = "blue-over-red";
  int k = 3, max_iter = 100, epsg = 0;
  std::uint64_t seed = 1;
  double cell_m = 10.0, e0 = 0.0, n0 = 0.0;
  km->add_option("--image", image, "input PNG")->required();
  km->add_option("--k", k, "number of clusters")->capture_default_str();
  cli::add_seed_option(km, "--seed", seed, "PCG32 seed of the k-means++ initialisation, 0..2^64-1 (default 1)");
  km->add_option("--max-iterations", max_iter, "Lloyd iteration cap")->capture_default_str();
  km->add_option("--rule", rule, "water rule: blue-over-red (clusters with mean B > mean R) or bluest")
      ->capture_default_str();
  km->add_option("--out", out, "output mask .pgm (a metadata .txt is written beside it)")->required();
  km->add_option("--cell-m", cell_m, "cell size written to the metadata")->capture_default_str();
  km->add_option("--epsg", epsg, "UTM EPSG code for the metadata (0 = local grid)")->capture_default_str();
  km->add_option("--easting0", e0, "UTM easting of the west edge")->capture_default_str();
  km->add_option("--northing0", n0, "UTM northing of the south edge")->capture_default_str();

  auto* rd = app.add_subcommand("render", "draw a map (and optionally its signed distance field) as SVG or PNG");
  std::string map_path, render_out;
  maps::RenderOptions ropt;
  rd->add_option("--map", map_path, "mask .pgm with its .txt")->required();
  rd->add_option("--out", render_out, "output .svg or .png")->required();
  rd->add_flag("--field", ropt.field, "shade the signed distance field");
  rd->add_option("--scale", ropt.scale, "output pixels per cell")->capture_default_str();
  rd->add_option("--band-m", ropt.band_m, "field band width in metres (0 = automatic)")->capture_default_str();
  rd->add_option("--title", ropt.title, "SVG title");

  auto* cmp = app.add_subcommand("compare", "pixel agreement of two masks (>= 128 = water)");
  std::string a, b;
  double min_agreement = 0.0;
  cmp->add_option("--a", a, "first mask .pgm")->required();
  cmp->add_option("--b", b, "second (reference) mask .pgm")->required();
  cmp->add_option("--min-agreement", min_agreement, "exit 1 if the agreement is below this fraction");

  auto* info = app.add_subcommand("info", "load a map, print its metadata and field range");
  std::string info_map;
  info->add_option("--map", info_map, "mask .pgm with its .txt")->required();

  ImportCli import_cli;
  CLI::App* im = nullptr;
  add_import_command(app, im, import_cli);
  ScenarioCli scenario_cli;
  CLI::App* sc = nullptr;
  add_scenario_command(app, sc, scenario_cli);

  if (const int code = cli::parse(app, argc, argv); code >= 0) return code;
  if (im->parsed()) return run_import(import_cli);
  if (sc->parsed()) return run_scenario(scenario_cli);
  if (km->parsed()) return run_kmeans(image, k, seed, max_iter, rule, out, cell_m, epsg, e0, n0);
  if (rd->parsed()) return run_render(map_path, render_out, ropt);
  if (cmp->parsed()) return run_compare(a, b, min_agreement);
  if (info->parsed()) return run_info(info_map);
  return cli::kExitInput;
}
