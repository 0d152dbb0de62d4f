// sil/geo/geojson.hpp — mission geometry (planned and flown paths, obstacles with their 2-sigma
// boundaries, start and rendezvous) as an RFC 7946 GeoJSON FeatureCollection in WGS84 lon/lat.
// Host-only. Converts only through MapGeoref (PROJ); never throws, never leaves a half-written file.
#pragma once
#include <array>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sil/geo/georef.hpp"

namespace rdv::sil::geo {

// A path in the map's local frame: vertices (north_m, east_m, depth_m). Written as a LineString
// (a one-vertex path as a Point, an empty one not at all). The writer sets properties["kind"].
struct GeoPath {
  std::string kind;                        // "planned", "flown", or the caller's own
  std::vector<std::array<double, 3>> ned;  // (north_m, east_m, depth_m)
  nlohmann::json properties = nlohmann::json::object();
};

// The plan accepted at `accepted_t_s` (plan_index 0 = the initial plan, then each re-plan),
// with its arrival time tf_s and cost (paper Eq. 14).
GeoPath planned_path(int plan_index, double accepted_t_s, double tf_s, double cost,
                     std::vector<std::array<double, 3>> ned);
GeoPath flown_path(std::vector<std::array<double, 3>> ned);

// An obstacle at time t_s: centre, radius and 1-sigma position uncertainty. Its collision
// boundary (docs/model.md) is the circle of radius radius_m + 2 sigma_m, written as a Polygon of
// GeoJsonOptions::circle_vertices vertices placed in UTM metres around the centre, counter-
// clockwise, then converted; and (GeoJsonOptions::obstacle_centres) a Point at the centre with
// kind "<kind>_centre".
struct GeoCircle {
  int id = 0;                     // written as property "obstacle_id" ("id" would become the GIS feature id)
  std::string kind = "obstacle";  // e.g. "quasi_static", "moving", "dynamic"
  double north_m = 0.0;
  double east_m = 0.0;
  double radius_m = 0.0;
  double sigma_m = 0.0;
  double t_s = 0.0;
  nlohmann::json properties = nlohmann::json::object();
};

// A single position (start, rendezvous, a waypoint, ...).
struct GeoPoint {
  std::string kind;
  double north_m = 0.0;
  double east_m = 0.0;
  nlohmann::json properties = nlohmann::json::object();
};

GeoPoint start_point(double north_m, double east_m);
// The rendezvous point, with the requested arrival time Tr (the leader's schedule).
GeoPoint rendezvous_point(double north_m, double east_m, double tr_s);

struct GeoJsonOptions {
  int circle_vertices = 72;        // polygon vertices of a 2-sigma circle (>= 8)
  int decimals = 9;                // of lon/lat; 1e-9 deg is 0.1 mm (RFC 7946 6 decimals = 10 cm)
  bool obstacle_centres = true;    // also a Point feature at each obstacle's centre
  bool depth_as_altitude = false;  // path positions [lon, lat, -depth_m] instead of [lon, lat]
  std::string name;                // collection "name" (GDAL/QGIS use it as the layer name)
};

// The FeatureCollection: obstacle polygons (and centres), then the paths in the given order,
// then the points. Carries a "bbox" and a foreign member "rdv_georef" (UTM CRS and local
// origin) so that a reader can go back to local metres. On failure (geo-reference not open,
// non-finite or degenerate input, a PROJ error, a geometry across the antimeridian) returns a
// null json and `error` names the offending feature.
nlohmann::json make_feature_collection(const MapGeoref& georef, const std::vector<GeoPath>& paths,
                                       const std::vector<GeoCircle>& circles, const std::vector<GeoPoint>& points,
                                       std::string& error, const GeoJsonOptions& options = {});

// The document as text: the collection's members, then one feature per line (readable and
// diff-friendly, still plain JSON).
std::string geojson_text(const nlohmann::json& collection);

// Writes geojson_text(collection) to "<path>.tmp.<pid>" and renames it onto `path`, so a killed
// run leaves either the old file or the new one. False with a message on any I/O error.
bool write_geojson(const std::string& path, const nlohmann::json& collection, std::string& error);

}  // namespace rdv::sil::geo
