// sil/geo/geojson.cpp — RFC 7946 FeatureCollection of the mission geometry.
#include "sil/geo/geojson.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <utility>

namespace rdv::sil::geo {

using nlohmann::json;

GeoPath planned_path(int plan_index, double accepted_t_s, double tf_s, double cost,
                     std::vector<std::array<double, 3>> ned) {
  GeoPath p;
  p.kind = "planned";
  p.ned = std::move(ned);
  p.properties = {{"plan_index", plan_index}, {"accepted_t_s", accepted_t_s}, {"tf_s", tf_s}, {"cost", cost}};
  return p;
}

GeoPath flown_path(std::vector<std::array<double, 3>> ned) {
  GeoPath p;
  p.kind = "flown";
  p.ned = std::move(ned);
  return p;
}

GeoPoint start_point(double north_m, double east_m) {
  GeoPoint p;
  p.kind = "start";
  p.north_m = north_m;
  p.east_m = east_m;
  return p;
}

GeoPoint rendezvous_point(double north_m, double east_m, double tr_s) {
  GeoPoint p;
  p.kind = "rendezvous";
  p.north_m = north_m;
  p.east_m = east_m;
  p.properties = {{"tr_s", tr_s}};
  return p;
}

namespace {

// Builds features; tracks the bounding box and the first error.
class Builder {
 public:
  Builder(const MapGeoref& g, const GeoJsonOptions& o) : g_(g), o_(o), scale_(std::pow(10.0, o.decimals)) {}

  std::string error;
  json features = json::array();
  double lon_min = HUGE_VAL, lon_max = -HUGE_VAL, lat_min = HUGE_VAL, lat_max = -HUGE_VAL;

  // [lon, lat] (or [lon, lat, alt]) of a UTM position of this map.
  bool position(const Utm& utm, const std::string& what, json& out, const double* altitude = nullptr) {
    LonLat ll;
    std::string e;
    if (!g_.utm_to_lonlat(utm, ll, e)) {
      error = what + ": " + e;
      return false;
    }
    lon_min = std::min(lon_min, ll.lon_deg);
    lon_max = std::max(lon_max, ll.lon_deg);
    lat_min = std::min(lat_min, ll.lat_deg);
    lat_max = std::max(lat_max, ll.lat_deg);
    out = json::array({round(ll.lon_deg), round(ll.lat_deg)});
    if (altitude != nullptr) out.push_back(*altitude);
    return true;
  }

  bool ned_position(double north_m, double east_m, const std::string& what, json& out,
                    const double* altitude = nullptr) {
    if (!std::isfinite(north_m) || !std::isfinite(east_m) || (altitude != nullptr && !std::isfinite(*altitude))) {
      error = what + ": non-finite position";
      return false;
    }
    return position(g_.ned_to_utm(north_m, east_m), what, out, altitude);
  }

  // RFC 7946 section 3.1.9: a geometry crossing the antimeridian must be split; our maps are a
  // few km wide, so one that spans more than 180 degrees of longitude is an input error.
  bool within_hemisphere(const json& positions, const std::string& what) {
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (const auto& p : positions) {
      lo = std::min(lo, p[0].get<double>());
      hi = std::max(hi, p[0].get<double>());
    }
    if (hi - lo > 180.0) {
      error = what + ": crosses the antimeridian (not supported)";
      return false;
    }
    return true;
  }

  void add(json geometry, json properties) {
    features.push_back({{"type", "Feature"}, {"geometry", std::move(geometry)}, {"properties", std::move(properties)}});
  }

  bool add_path(const GeoPath& p, std::size_t index) {
    const std::string what = "path " + std::to_string(index) + " (" + p.kind + ")";
    if (p.ned.empty()) return true;  // nothing flown or planned yet: nothing to draw
    json props = p.properties.is_object() ? p.properties : json::object();
    props["kind"] = p.kind;
    json coords = json::array();
    for (std::size_t i = 0; i < p.ned.size(); ++i) {
      const double alt = -p.ned[i][2];
      json pos;
      if (!ned_position(p.ned[i][0], p.ned[i][1], what + " vertex " + std::to_string(i), pos,
                        o_.depth_as_altitude ? &alt : nullptr))
        return false;
      coords.push_back(std::move(pos));
    }
    if (!within_hemisphere(coords, what)) return false;
    if (coords.size() == 1) {
      add({{"type", "Point"}, {"coordinates", coords[0]}}, std::move(props));
    } else {
      add({{"type", "LineString"}, {"coordinates", std::move(coords)}}, std::move(props));
    }
    return true;
  }

  bool add_circle(const GeoCircle& c, std::size_t index) {
    const std::string what = "obstacle " + std::to_string(index) + " (id " + std::to_string(c.id) + ")";
    const double boundary_m = c.radius_m + 2.0 * c.sigma_m;  // docs/model.md: radius + 2 sigma
    if (!std::isfinite(c.radius_m) || !std::isfinite(c.sigma_m) || !std::isfinite(c.t_s) || c.radius_m < 0.0 ||
        c.sigma_m < 0.0 || !(boundary_m > 0.0)) {
      error = what + ": radius/sigma/time must be finite, non-negative, with a positive boundary";
      return false;
    }
    if (!std::isfinite(c.north_m) || !std::isfinite(c.east_m)) {
      error = what + ": non-finite centre";
      return false;
    }
    // Vertices on the circle in UTM metres (easting = x, northing = y), angle increasing: counter-
    // clockwise seen from above. UTM is conformal and keeps orientation, so the ring stays counter-
    // clockwise in lon/lat (RFC 7946 section 3.1.6, right-hand rule); checked below anyway.
    const Utm centre = g_.ned_to_utm(c.north_m, c.east_m);
    json ring = json::array();
    for (int k = 0; k < o_.circle_vertices; ++k) {
      const double a = 2.0 * std::numbers::pi * k / o_.circle_vertices;
      json pos;
      if (!position({centre.easting_m + boundary_m * std::cos(a), centre.northing_m + boundary_m * std::sin(a)},
                    what + " boundary vertex " + std::to_string(k), pos))
        return false;
      ring.push_back(std::move(pos));
    }
    if (!within_hemisphere(ring, what)) return false;
    if (signed_area(ring) < 0.0) std::reverse(ring.begin(), ring.end());
    ring.push_back(ring[0]);  // a linear ring is closed: last position = first
    json props = c.properties.is_object() ? c.properties : json::object();
    props["kind"] = c.kind;
    props["obstacle_id"] = c.id;
    props["radius_m"] = c.radius_m;
    props["sigma_m"] = c.sigma_m;
    props["boundary_m"] = boundary_m;
    props["t_s"] = c.t_s;
    json centre_props = props;
    add({{"type", "Polygon"}, {"coordinates", json::array({std::move(ring)})}}, std::move(props));
    if (o_.obstacle_centres) {
      json pos;
      if (!position(centre, what + " centre", pos)) return false;
      centre_props["kind"] = c.kind + "_centre";
      add({{"type", "Point"}, {"coordinates", std::move(pos)}}, std::move(centre_props));
    }
    return true;
  }

  bool add_point(const GeoPoint& p, std::size_t index) {
    const std::string what = "point " + std::to_string(index) + " (" + p.kind + ")";
    json pos;
    if (!ned_position(p.north_m, p.east_m, what, pos)) return false;
    json props = p.properties.is_object() ? p.properties : json::object();
    props["kind"] = p.kind;
    add({{"type", "Point"}, {"coordinates", std::move(pos)}}, std::move(props));
    return true;
  }

 private:
  // Shoelace sum over an open ring of [lon, lat]: > 0 for counter-clockwise.
  static double signed_area(const json& ring) {
    double s = 0.0;
    const std::size_t n = ring.size();
    for (std::size_t i = 0; i < n; ++i) {
      const json& a = ring[i];
      const json& b = ring[(i + 1) % n];
      s += a[0].get<double>() * b[1].get<double>() - b[0].get<double>() * a[1].get<double>();
    }
    return 0.5 * s;
  }

  double round(double deg) const { return std::round(deg * scale_) / scale_; }

  const MapGeoref& g_;
  const GeoJsonOptions& o_;
  double scale_;
};

}  // namespace

json make_feature_collection(const MapGeoref& georef, const std::vector<GeoPath>& paths,
                             const std::vector<GeoCircle>& circles, const std::vector<GeoPoint>& points,
                             std::string& error, const GeoJsonOptions& options) {
  if (!georef.is_open()) {
    error = "geo-reference not open";
    return nullptr;
  }
  if (options.circle_vertices < 8 || options.circle_vertices > 100000) {
    error = "circle_vertices " + std::to_string(options.circle_vertices) + " out of range 8..100000";
    return nullptr;
  }
  if (options.decimals < 7 || options.decimals > 12) {
    error = "decimals " + std::to_string(options.decimals) + " out of range 7..12";
    return nullptr;
  }
  Builder b(georef, options);
  bool ok = true;
  for (std::size_t i = 0; ok && i < circles.size(); ++i) ok = b.add_circle(circles[i], i);
  for (std::size_t i = 0; ok && i < paths.size(); ++i) ok = b.add_path(paths[i], i);
  for (std::size_t i = 0; ok && i < points.size(); ++i) ok = b.add_point(points[i], i);
  if (!ok) {
    error = b.error;
    return nullptr;
  }

  json fc = {{"type", "FeatureCollection"}};
  if (!options.name.empty()) fc["name"] = options.name;
  if (b.lon_min <= b.lon_max) {
    // Rounded outwards to the coordinates' decimals, so that it still encloses every position.
    const double s = std::pow(10.0, options.decimals);
    fc["bbox"] = json::array({std::floor(b.lon_min * s) / s, std::floor(b.lat_min * s) / s,
                              std::ceil(b.lon_max * s) / s, std::ceil(b.lat_max * s) / s});
  }
  // Foreign member (RFC 7946 section 6.1): how to go back to the map's local frame.
  fc["rdv_georef"] = {{"utm_crs", georef.utm_crs()},
                      {"utm_easting0_m", georef.utm_easting0_m()},
                      {"utm_northing0_m", georef.utm_northing0_m()},
                      {"local_frame",
                       "x north, y east, metres from the map's south-west corner; "
                       "easting = utm_easting0_m + y, northing = utm_northing0_m + x"}};
  fc["features"] = std::move(b.features);
  error.clear();
  return fc;
}

std::string geojson_text(const json& collection) {
  if (!collection.is_object()) return collection.dump() + "\n";
  std::string out = "{\"type\": ";
  out += collection.contains("type") ? collection["type"].dump() : "\"FeatureCollection\"";
  for (const auto& [key, value] : collection.items()) {
    if (key == "type" || key == "features") continue;
    out += ",\n" + json(key).dump() + ": " + value.dump();
  }
  out += ",\n\"features\": [";
  if (collection.contains("features") && collection["features"].is_array()) {
    bool first = true;
    for (const auto& f : collection["features"]) {
      out += first ? "\n" : ",\n";
      out += f.dump();
      first = false;
    }
  }
  out += "\n]}\n";
  return out;
}

bool write_geojson(const std::string& path, const json& collection, std::string& error) {
  const std::string text = geojson_text(collection);
  const std::string tmp = path + ".tmp." + std::to_string(static_cast<long>(::getpid()));
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) {
    error = tmp + ": cannot open for writing";
    return false;
  }
  const bool wrote = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  const bool closed = std::fclose(f) == 0;
  if (!wrote || !closed) {
    std::remove(tmp.c_str());
    error = tmp + ": write failed";
    return false;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    error = path + ": cannot rename " + tmp + " onto it";
    return false;
  }
  return true;
}

}  // namespace rdv::sil::geo
