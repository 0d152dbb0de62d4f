// sil/geo/geojson_demo_main.cpp — rdv-geojson-demo: writes an example GeoJSON export (an initial
// plan, one re-plan, the flown path, two obstacles, start and rendezvous) on a shipped map, to
// show the format of sil/geo/geojson.hpp. The geometry is made up, not a simulated mission.
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "sil/geo/geojson.hpp"
#include "sil/maps/map_loader.hpp"

namespace {

using rdv::sil::geo::GeoCircle;
using rdv::sil::geo::GeoPath;
using Ned = std::array<double, 3>;

// Straight segments between waypoints, one vertex every `step_m`, at depth `depth_m`.
std::vector<Ned> polyline(const std::vector<std::array<double, 2>>& wps, double step_m, double depth_m) {
  std::vector<Ned> out;
  for (std::size_t i = 0; i + 1 < wps.size(); ++i) {
    const double dn = wps[i + 1][0] - wps[i][0], de = wps[i + 1][1] - wps[i][1];
    const int n = std::max(1, static_cast<int>(std::ceil(std::hypot(dn, de) / step_m)));
    for (int k = 0; k < n; ++k) out.push_back({wps[i][0] + dn * k / n, wps[i][1] + de * k / n, depth_m});
  }
  out.push_back({wps.back()[0], wps.back()[1], depth_m});
  return out;
}

bool in_water(const rdv::sil::maps::LoadedMap& map, double north_m, double east_m) {
  const int col = static_cast<int>(std::floor(east_m / map.cell_m));
  const int row = map.rows - 1 - static_cast<int>(std::floor(north_m / map.cell_m));
  if (col < 0 || row < 0 || col >= map.cols || row >= map.rows) return false;
  return map.water[static_cast<std::size_t>(row) * map.cols + static_cast<std::size_t>(col)] != 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Writes an example GeoJSON export of planned/flown paths and obstacles (docs/geojson.md)"};
  std::string map_path = rdv::sil::maps::default_map_path();
  std::string out_path = "example.geojson";
  std::string name;
  app.add_option("--map", map_path, "coast mask (.pgm with its .txt metadata beside it)");
  app.add_option("--out", out_path, "GeoJSON file to write");
  app.add_option("--name", name, "collection (layer) name; default \"rdv example on <map>\"");
  CLI11_PARSE(app, argc, argv);

  auto loaded = rdv::sil::maps::load_map(map_path);
  if (!loaded.ok()) {
    std::fprintf(stderr, "rdv-geojson-demo: %s\n", loaded.error().c_str());
    return 1;
  }
  const auto& map = loaded.value();
  rdv::sil::geo::MapGeoref georef;
  std::string error;
  if (!georef.open(map.view(), error)) {
    std::fprintf(stderr, "rdv-geojson-demo: %s: %s\n", map_path.c_str(), error.c_str());
    return 1;
  }

  // Waypoints chosen in the water of the default map (no_oygarden_skerries); scaled to the
  // map's extent so that any shipped map gets a path inside its raster.
  const double sx = map.cols * map.cell_m / 3500.0, sy = map.rows * map.cell_m / 3500.0;
  auto at = [&](double n, double e) { return std::array<double, 2>{n * sy, e * sx}; };
  const auto start = at(400, 2800), rdv = at(3200, 2200);
  std::vector<GeoPath> paths;
  paths.push_back(rdv::sil::geo::planned_path(0, 0.0, 1850.0, 412.7,
                                              polyline({start, at(1500, 2700), at(2500, 2500), rdv}, 25.0, 10.0)));
  paths.push_back(rdv::sil::geo::planned_path(
      1, 620.0, 1790.0, 388.1, polyline({at(1450, 2690), at(2100, 2780), at(2800, 2450), rdv}, 25.0, 10.0)));
  auto flown =
      polyline({start, at(1000, 2660), at(1450, 2690), at(2100, 2770), at(2800, 2460), at(3150, 2230)}, 10.0, 10.0);
  for (std::size_t i = 0; i < flown.size(); ++i) flown[i][1] += 6.0 * std::sin(0.05 * static_cast<double>(i));
  paths.push_back(rdv::sil::geo::flown_path(std::move(flown)));

  std::vector<GeoCircle> circles(2);
  circles[0].id = 1;
  circles[0].kind = "quasi_static";
  circles[0].north_m = 1900 * sy;
  circles[0].east_m = 2650 * sx;
  circles[0].radius_m = 40.0;
  circles[0].sigma_m = 8.0;
  circles[0].t_s = 620.0;
  circles[1].id = 2;
  circles[1].kind = "moving";
  circles[1].north_m = 2650 * sy;
  circles[1].east_m = 2350 * sx;
  circles[1].radius_m = 25.0;
  circles[1].sigma_m = 15.0;
  circles[1].t_s = 620.0;
  circles[1].properties = {{"speed_mps", 0.6}, {"heading_deg", 135.0}};

  const std::vector<rdv::sil::geo::GeoPoint> points = {rdv::sil::geo::start_point(start[0], start[1]),
                                                       rdv::sil::geo::rendezvous_point(rdv[0], rdv[1], 1800.0)};
  rdv::sil::geo::GeoJsonOptions options;
  options.name = name.empty() ? "rdv example on " + map.meta.name : name;
  const auto fc = rdv::sil::geo::make_feature_collection(georef, paths, circles, points, error, options);
  if (fc.is_null()) {
    std::fprintf(stderr, "rdv-geojson-demo: %s\n", error.c_str());
    return 1;
  }
  if (!rdv::sil::geo::write_geojson(out_path, fc, error)) {
    std::fprintf(stderr, "rdv-geojson-demo: %s\n", error.c_str());
    return 1;
  }
  int dry = 0;
  for (const auto& p : paths)
    for (const auto& v : p.ned) dry += in_water(map, v[0], v[1]) ? 0 : 1;
  std::printf("wrote %s: %zu features, %s, local origin UTM E %.1f N %.1f%s\n", out_path.c_str(), fc["features"].size(),
              georef.utm_crs().c_str(), georef.utm_easting0_m(), georef.utm_northing0_m(),
              dry ? (" (" + std::to_string(dry) + " path vertices on land on this map)").c_str() : "");
  return 0;
}
