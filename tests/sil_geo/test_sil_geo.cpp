// Tests of sil/geo: local NED -> UTM -> WGS84 (PROJ) against values published independently in
// the map metadata (GMT mapproject) and against an analytic meridian-arc reference, round trips,
// error reporting, and the GeoJSON documents (RFC 7946 structure, closed counter-clockwise rings).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include <nlohmann/json.hpp>

#include "firmware/core/fmath.hpp"
#include "sil/geo/geojson.hpp"
#include "sil/geo/georef.hpp"
#include "sil/maps/map_loader.hpp"

#include <CppUTest/TestHarness.h>

using nlohmann::json;
using rdv::sil::geo::LonLat;
using rdv::sil::geo::MapGeoref;
using rdv::sil::geo::Utm;

namespace {

const std::string kMaps = std::string(RDV_SOURCE_DIR) + "/sil/data/maps/";

using rdv::fm::kPi;
// Tolerance of a published lon/lat printed with 6 decimals and computed from UTM values that the
// .txt prints with 0.1 m: half a unit of the 6th decimal, plus what a 0.05 m error of the printed
// easting and northing moves the point: up to 0.05 (cos g + sin g) / k ground metres with the grid
// convergence g < 4 deg on these maps and the scale factor k >= 0.9996, over the fewest metres per
// degree of latitude (110 574, at the equator) or of longitude (111 319 cos(lat)); plus 1e-8 deg
// for the conversion itself. About 9.9e-7 deg.
constexpr double kGridRoundM = 0.05 * (0.9976 + 0.0698) / 0.9996;
double tol_lat_deg() { return 0.5e-6 + kGridRoundM / 110574.0 + 1e-8; }
double tol_lon_deg(double lat_deg) {
  return 0.5e-6 + kGridRoundM / (111319.0 * std::cos(lat_deg * kPi / 180.0)) + 1e-8;
}

MapGeoref open_or_fail(std::int16_t zone, double e0, double n0) {
  MapGeoref g;
  std::string error;
  const bool ok = g.open(zone, e0, n0, error);
  if (!ok) FAIL(error.c_str());
  return g;
}

MapGeoref open_map(const std::string& name, rdv::sil::maps::LoadedMap* out = nullptr) {
  auto m = rdv::sil::maps::load_map(kMaps + name + ".pgm");
  if (!m.ok()) FAIL(m.error().c_str());
  MapGeoref g;
  std::string error;
  if (!g.open(m.value().view(), error)) FAIL(error.c_str());
  if (out != nullptr) *out = m.value();
  return g;
}

LonLat to_lonlat(const MapGeoref& g, double north_m, double east_m) {
  LonLat ll;
  std::string error;
  if (!g.ned_to_lonlat(north_m, east_m, ll, error)) FAIL(error.c_str());
  return ll;
}

// Checks one published point; returns the larger of |dlon| and |dlat| in degrees.
double check_published(const MapGeoref& g, double north_m, double east_m, double lon_deg, double lat_deg) {
  const LonLat ll = to_lonlat(g, north_m, east_m);
  DOUBLES_EQUAL(lon_deg, ll.lon_deg, tol_lon_deg(lat_deg));
  DOUBLES_EQUAL(lat_deg, ll.lat_deg, tol_lat_deg());
  return std::max(std::fabs(ll.lon_deg - lon_deg), std::fabs(ll.lat_deg - lat_deg));
}

// WGS84 meridian arc length from the equator to latitude phi: the textbook integral
// M = integral_0^phi a (1 - e^2) / (1 - e^2 sin^2 t)^(3/2) dt, by composite Simpson (exact to
// well under a micrometre with 20000 intervals).
double meridian_arc_m(double phi_rad) {
  const double a = 6378137.0, f = 1.0 / 298.257223563, e2 = f * (2.0 - f);
  const int n = 20000;
  const double h = phi_rad / n;
  auto g = [&](double t) {
    const double s = std::sin(t);
    return a * (1.0 - e2) / std::pow(1.0 - e2 * s * s, 1.5);
  };
  double sum = g(0.0) + g(phi_rad);
  for (int i = 1; i < n; ++i) sum += (i % 2 ? 4.0 : 2.0) * g(i * h);
  return sum * h / 3.0;
}

// PROJ allocates process-wide state on its first use (database and cache handles, freed only
// at exit), which CppUTest's leak detector would pin on whichever test runs first: make that
// first use here, at static initialisation, before any test starts counting.
const bool kProjWarmedUp = [] {
  MapGeoref g;
  std::string error;
  LonLat ll;
  Utm u;
  return g.open(32, 274215.1, 6703361.5, error) && g.ned_to_lonlat(0.0, 0.0, ll, error) &&
         g.lonlat_to_utm(ll, u, error);
}();

}  // namespace

// ---- published values ------------------------------------------------------------------------

TEST_GROUP(GeoPublishedPoints){};

// sil/data/maps/no_oygarden_skerries.txt (zone 32N, EPSG:32632), values copied here so that the
// test pins them even if the data file changes: extent E 274215.1 .. 277715.1, N 6703361.5 ..
// 6706861.5; centre lon 4.930000 lat 60.420000 (UTM E 275965.1 N 6705111.5); corners NW
// 4.896325 60.434699; NE 4.959752 60.436640; SE 4.963644 60.405292; SW 4.900279 60.403354.
TEST(GeoPublishedPoints, OygardenCentreAndCornersZone32North) {
  const MapGeoref g = open_or_fail(32, 274215.1, 6703361.5);
  LONGS_EQUAL(32632, g.epsg());
  STRCMP_EQUAL("EPSG:32632", g.utm_crs().c_str());
  // The UTM point given with the centre, converted directly.
  LonLat ll;
  std::string error;
  CHECK_TEXT(g.utm_to_lonlat({275965.1, 6705111.5}, ll, error), error.c_str());
  DOUBLES_EQUAL(4.930000, ll.lon_deg, tol_lon_deg(60.42));
  DOUBLES_EQUAL(60.420000, ll.lat_deg, tol_lat_deg());
  check_published(g, 1750.0, 1750.0, 4.930000, 60.420000);
  check_published(g, 3500.0, 0.0, 4.896325, 60.434699);     // NW
  check_published(g, 3500.0, 3500.0, 4.959752, 60.436640);  // NE
  check_published(g, 0.0, 3500.0, 4.963644, 60.405292);     // SE
  check_published(g, 0.0, 0.0, 4.900279, 60.403354);        // SW
}

// sil/data/maps/sa_portlincoln_35km.txt (zone 53S, EPSG:32753): extent E 567612.4 .. 602612.4,
// N 6135677.6 .. 6170677.6; centre lon 135.930000 lat -34.760000 (UTM E 585112.4 N 6153177.6);
// corners NW 135.737398 -34.603510; NE 136.119063 -34.600606; SE 136.123330 -34.916169;
// SW 135.740209 -34.919106.
TEST(GeoPublishedPoints, PortLincolnCentreAndCornersZone53South) {
  const MapGeoref g = open_or_fail(-53, 567612.4, 6135677.6);
  LONGS_EQUAL(32753, g.epsg());
  LonLat ll;
  std::string error;
  CHECK_TEXT(g.utm_to_lonlat({585112.4, 6153177.6}, ll, error), error.c_str());
  DOUBLES_EQUAL(135.930000, ll.lon_deg, tol_lon_deg(-34.76));
  DOUBLES_EQUAL(-34.760000, ll.lat_deg, tol_lat_deg());
  check_published(g, 17500.0, 17500.0, 135.930000, -34.760000);
  check_published(g, 35000.0, 0.0, 135.737398, -34.603510);      // NW
  check_published(g, 35000.0, 35000.0, 136.119063, -34.600606);  // NE
  check_published(g, 0.0, 35000.0, 136.123330, -34.916169);      // SE
  check_published(g, 0.0, 0.0, 135.740209, -34.919106);          // SW
}

// The published centre lon/lat (exact: it was chosen) goes back to its UTM within the 0.05 m
// rounding of the printed UTM values.
TEST(GeoPublishedPoints, InverseOfPublishedCentres) {
  const MapGeoref north = open_or_fail(32, 274215.1, 6703361.5);
  const MapGeoref south = open_or_fail(-53, 567612.4, 6135677.6);
  Utm u;
  std::string error;
  CHECK_TEXT(north.lonlat_to_utm({4.93, 60.42}, u, error), error.c_str());
  DOUBLES_EQUAL(275965.1, u.easting_m, 0.05 + 1e-6);
  DOUBLES_EQUAL(6705111.5, u.northing_m, 0.05 + 1e-6);
  CHECK_TEXT(south.lonlat_to_utm({135.93, -34.76}, u, error), error.c_str());
  DOUBLES_EQUAL(585112.4, u.easting_m, 0.05 + 1e-6);
  DOUBLES_EQUAL(6153177.6, u.northing_m, 0.05 + 1e-6);
}

// Every shipped map, through the loader (hal::MapView origin and zone) and its own .txt lines
// "centre: lon X lat Y (...)" and "corner lon/lat NW x y; NE x y; SE x y; SW x y", parsed here.
TEST(GeoPublishedPoints, EveryShippedMapThroughItsMetadata) {
  int maps_checked = 0;
  for (const char* name : {"no_oygarden_skerries", "sa_portlincoln_35km", "sa_sjb_reevesby"}) {
    rdv::sil::maps::LoadedMap map;
    const MapGeoref g = open_map(name, &map);
    const double h = map.rows * map.cell_m, w = map.cols * map.cell_m;
    std::ifstream txt(kMaps + std::string(name) + ".txt");
    std::string line;
    int corners = 0, centres = 0;
    double worst = 0.0;
    while (std::getline(txt, line)) {
      double lon = 0, lat = 0;
      if (std::sscanf(line.c_str(), "centre: lon %lf lat %lf", &lon, &lat) == 2) {
        worst = std::max(worst, check_published(g, h / 2, w / 2, lon, lat));
        ++centres;
      }
      double c[8];
      if (std::sscanf(line.c_str(), "corner lon/lat NW %lf %lf; NE %lf %lf; SE %lf %lf; SW %lf %lf", &c[0], &c[1],
                      &c[2], &c[3], &c[4], &c[5], &c[6], &c[7]) == 8) {
        worst = std::max(worst, check_published(g, h, 0, c[0], c[1]));
        worst = std::max(worst, check_published(g, h, w, c[2], c[3]));
        worst = std::max(worst, check_published(g, 0, w, c[4], c[5]));
        worst = std::max(worst, check_published(g, 0, 0, c[6], c[7]));
        corners += 4;
      }
    }
    LONGS_EQUAL(1, centres);
    LONGS_EQUAL(4, corners);
    std::printf("\n  %s (%s): largest |d lon| or |d lat| vs published = %.2e deg", name, g.utm_crs().c_str(), worst);
    ++maps_checked;
  }
  LONGS_EQUAL(3, maps_checked);
}

// ---- analytic references ---------------------------------------------------------------------

TEST_GROUP(GeoAnalytic){};

// On the central meridian (easting 500000, false easting) the longitude is the zone's central
// meridian 6 Z - 183 deg, and the northing is k0 = 0.9996 times the meridian arc (plus the false
// northing 10 000 km in the south).
TEST(GeoAnalytic, CentralMeridianAndMeridianArc) {
  const double m60 = 0.9996 * meridian_arc_m(60.0 * kPi / 180.0);
  const MapGeoref n32 = open_or_fail(32, 500000.0, 0.0);
  LonLat ll = to_lonlat(n32, m60, 0.0);
  DOUBLES_EQUAL(9.0, ll.lon_deg, 1e-12);
  DOUBLES_EQUAL(60.0, ll.lat_deg, 1e-9);  // 1e-9 deg = 0.1 mm
  ll = to_lonlat(n32, 0.0, 0.0);
  DOUBLES_EQUAL(9.0, ll.lon_deg, 1e-12);
  DOUBLES_EQUAL(0.0, ll.lat_deg, 1e-12);

  const double m35 = 0.9996 * meridian_arc_m(35.0 * kPi / 180.0);
  const MapGeoref s53 = open_or_fail(-53, 500000.0, 10000000.0);
  ll = to_lonlat(s53, -m35, 0.0);
  DOUBLES_EQUAL(135.0, ll.lon_deg, 1e-12);
  DOUBLES_EQUAL(-35.0, ll.lat_deg, 1e-9);
  ll = to_lonlat(s53, 0.0, 0.0);
  DOUBLES_EQUAL(135.0, ll.lon_deg, 1e-12);
  DOUBLES_EQUAL(0.0, ll.lat_deg, 1e-12);
}

TEST(GeoAnalytic, EpsgCodes) {
  CHECK(kProjWarmedUp);
  LONGS_EQUAL(32601, rdv::sil::geo::utm_epsg(1));
  LONGS_EQUAL(32632, rdv::sil::geo::utm_epsg(32));
  LONGS_EQUAL(32660, rdv::sil::geo::utm_epsg(60));
  LONGS_EQUAL(32701, rdv::sil::geo::utm_epsg(-1));
  LONGS_EQUAL(32753, rdv::sil::geo::utm_epsg(-53));
  LONGS_EQUAL(0, rdv::sil::geo::utm_epsg(0));
  LONGS_EQUAL(0, rdv::sil::geo::utm_epsg(61));
  LONGS_EQUAL(0, rdv::sil::geo::utm_epsg(-61));
}

// ---- round trips -----------------------------------------------------------------------------

TEST_GROUP(GeoRoundTrip){};

// NED -> lon/lat -> NED within 1 mm (in practice ~1e-8 m) over and around each map.
TEST(GeoRoundTrip, NedLonLatNedWithinOneMillimetre) {
  for (const char* name : {"no_oygarden_skerries", "sa_portlincoln_35km"}) {
    rdv::sil::maps::LoadedMap map;
    const MapGeoref g = open_map(name, &map);
    const double span = map.rows * map.cell_m;
    double worst = 0.0;
    for (int i = -2; i <= 12; ++i) {
      for (int j = -2; j <= 12; ++j) {
        const double n = span * i / 10.0 + 0.123, e = span * j / 10.0 - 0.456;
        const LonLat ll = to_lonlat(g, n, e);
        double n2 = 0, e2 = 0;
        std::string error;
        CHECK_TEXT(g.lonlat_to_ned(ll, n2, e2, error), error.c_str());
        worst = std::max(worst, std::hypot(n2 - n, e2 - e));
      }
    }
    CHECK_TEXT(worst < 1e-3, name);
  }
}

// ---- errors ----------------------------------------------------------------------------------

TEST_GROUP(GeoErrors){};

TEST(GeoErrors, BadZonesAreRefusedWithAMessage) {
  MapGeoref g;
  std::string error;
  CHECK_FALSE(g.open(0, 0.0, 0.0, error));
  CHECK(error.find("local grid") != std::string::npos);
  error.clear();
  CHECK_FALSE(g.open(61, 500000.0, 0.0, error));
  CHECK(error.find("61") != std::string::npos);
  error.clear();
  CHECK_FALSE(g.open(-75, 500000.0, 0.0, error));
  CHECK(!error.empty());
  error.clear();
  CHECK_FALSE(g.open(32, std::nan(""), 0.0, error));
  CHECK(!error.empty());
  CHECK_FALSE(g.is_open());
}

TEST(GeoErrors, ConversionsFailWithAMessage) {
  MapGeoref closed;
  LonLat ll;
  std::string error;
  CHECK_FALSE(closed.ned_to_lonlat(0.0, 0.0, ll, error));
  CHECK(error.find("not open") != std::string::npos);

  const MapGeoref g = open_or_fail(32, 274215.1, 6703361.5);
  error.clear();
  CHECK_FALSE(g.ned_to_lonlat(std::nan(""), 0.0, ll, error));
  CHECK(!error.empty());
  error.clear();
  CHECK_FALSE(g.ned_to_lonlat(0.0, INFINITY, ll, error));
  CHECK(!error.empty());
  // A latitude beyond the pole is outside the projection's domain: PROJ refuses it.
  Utm u;
  error.clear();
  CHECK_FALSE(g.lonlat_to_utm({4.9, 95.0}, u, error));
  CHECK(error.find("EPSG:4326 -> EPSG:32632") != std::string::npos);
  // The object still works after an error.
  check_published(g, 0.0, 0.0, 4.900279, 60.403354);
}

TEST(GeoErrors, MovedFromObjectIsClosedAndTheTargetWorks) {
  MapGeoref a = open_or_fail(32, 274215.1, 6703361.5);
  MapGeoref b = std::move(a);
  CHECK_FALSE(a.is_open());  // NOLINT(bugprone-use-after-move): the moved-from state is specified
  CHECK(b.is_open());
  check_published(b, 0.0, 0.0, 4.900279, 60.403354);
  MapGeoref c = open_or_fail(-53, 567612.4, 6135677.6);
  c = std::move(b);
  check_published(c, 0.0, 0.0, 4.900279, 60.403354);
}

// ---- GeoJSON ---------------------------------------------------------------------------------

namespace {

// Shoelace sum over a ring of [lon, lat] positions (closed or not): > 0 for counter-clockwise.
double ring_signed_area(const json& ring) {
  double s = 0.0;
  const std::size_t n = ring.size();
  for (std::size_t i = 0; i < n; ++i) {
    const json& a = ring[i];
    const json& b = ring[(i + 1) % n];
    s += a[0].get<double>() * b[1].get<double>() - b[0].get<double>() * a[1].get<double>();
  }
  return 0.5 * s;
}

std::vector<std::array<double, 3>> zigzag(double n0, double e0, int count) {
  std::vector<std::array<double, 3>> v;
  for (int i = 0; i < count; ++i) v.push_back({n0 + 37.5 * i, e0 + (i % 2 ? 11.0 : -7.0), 5.0 + i});
  return v;
}

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

const json* find_kind(const json& fc, const std::string& kind, int nth = 0) {
  for (const auto& f : fc["features"])
    if (f["properties"]["kind"] == kind && nth-- == 0) return &f;
  return nullptr;
}

void check_position_is(const MapGeoref& g, const json& pos, double north_m, double east_m) {
  CHECK(pos.is_array());
  LONGS_EQUAL(2, pos.size());
  const LonLat ll = to_lonlat(g, north_m, east_m);
  DOUBLES_EQUAL(ll.lon_deg, pos[0].get<double>(), 0.6e-9);  // rounded to 9 decimals
  DOUBLES_EQUAL(ll.lat_deg, pos[1].get<double>(), 0.6e-9);
}

}  // namespace

TEST_GROUP(GeoJsonDocument){};

// A full document, written and parsed back: structure, properties, coordinates, and obstacle
// rings that are closed, counter-clockwise and at radius + 2 sigma, on a northern and a southern
// map.
TEST(GeoJsonDocument, WrittenCollectionParsesBackWithExpectedFeatures) {
  for (const char* name : {"no_oygarden_skerries", "sa_portlincoln_35km"}) {
    const MapGeoref g = open_map(name);
    std::vector<rdv::sil::geo::GeoPath> paths;
    paths.push_back(rdv::sil::geo::planned_path(0, 0.0, 1800.5, 321.25, zigzag(400, 2600, 30)));
    paths.push_back(rdv::sil::geo::planned_path(1, 612.0, 1750.0, 300.0, zigzag(1500, 2700, 20)));
    paths.push_back(rdv::sil::geo::flown_path(zigzag(400, 2600, 50)));
    std::vector<rdv::sil::geo::GeoCircle> circles(2);
    circles[0].id = 7;
    circles[0].kind = "quasi_static";
    circles[0].north_m = 1900;
    circles[0].east_m = 2650;
    circles[0].radius_m = 40;
    circles[0].sigma_m = 8;
    circles[0].t_s = 612;
    circles[1].id = 9;
    circles[1].kind = "moving";
    circles[1].north_m = 2650;
    circles[1].east_m = 2350;
    circles[1].radius_m = 25;
    circles[1].sigma_m = 15;
    circles[1].t_s = 612;
    circles[1].properties = {{"speed_mps", 0.5}};
    const std::vector<rdv::sil::geo::GeoPoint> points = {rdv::sil::geo::start_point(400, 2600),
                                                         rdv::sil::geo::rendezvous_point(3200, 2200, 1800)};
    rdv::sil::geo::GeoJsonOptions opt;
    opt.circle_vertices = 48;
    opt.name = "test";
    std::string error;
    const json built = rdv::sil::geo::make_feature_collection(g, paths, circles, points, error, opt);
    CHECK_TEXT(!built.is_null(), error.c_str());

    const std::string path = std::string(RDV_TEST_TMP_DIR) + "/geo_" + name + ".geojson";
    CHECK_TEXT(rdv::sil::geo::write_geojson(path, built, error), error.c_str());
    const std::string tmp = path + ".tmp." + std::to_string(static_cast<long>(::getpid()));
    CHECK_TEXT(access(tmp.c_str(), F_OK) != 0, "temporary file left behind");
    const json fc = json::parse(read_text(path));  // throws (test error) on invalid JSON
    CHECK(fc == built);

    // No "id" property: GDAL (QGIS's GeoJSON reader) would take it as the feature id, and the
    // polygon and centre of an obstacle share theirs.
    for (const auto& f : fc["features"]) CHECK_FALSE(f["properties"].contains("id"));
    // RFC 7946: a FeatureCollection of Features; no "crs" member (removed from the format).
    STRCMP_EQUAL("FeatureCollection", fc["type"].get<std::string>().c_str());
    CHECK_FALSE(fc.contains("crs"));
    STRCMP_EQUAL("test", fc["name"].get<std::string>().c_str());
    const json& features = fc["features"];
    LONGS_EQUAL(2 * 2 + 3 + 2, features.size());
    for (const auto& f : features) {
      STRCMP_EQUAL("Feature", f["type"].get<std::string>().c_str());
      CHECK(f["geometry"].is_object());
      CHECK(f["properties"].is_object());
      CHECK(f["properties"]["kind"].is_string());
    }

    // Planned paths: properties and every vertex.
    for (int k = 0; k < 2; ++k) {
      const json* f = find_kind(fc, "planned", k);
      CHECK(f != nullptr);
      STRCMP_EQUAL("LineString", (*f)["geometry"]["type"].get<std::string>().c_str());
      const json& p = (*f)["properties"];
      LONGS_EQUAL(k, p["plan_index"].get<int>());
      DOUBLES_EQUAL(k == 0 ? 0.0 : 612.0, p["accepted_t_s"].get<double>(), 0.0);
      DOUBLES_EQUAL(k == 0 ? 1800.5 : 1750.0, p["tf_s"].get<double>(), 0.0);
      DOUBLES_EQUAL(k == 0 ? 321.25 : 300.0, p["cost"].get<double>(), 0.0);
      const json& c = (*f)["geometry"]["coordinates"];
      LONGS_EQUAL(paths[k].ned.size(), c.size());
      for (std::size_t i = 0; i < c.size(); ++i) check_position_is(g, c[i], paths[k].ned[i][0], paths[k].ned[i][1]);
    }
    const json* flown = find_kind(fc, "flown");
    CHECK(flown != nullptr);
    STRCMP_EQUAL("LineString", (*flown)["geometry"]["type"].get<std::string>().c_str());
    LONGS_EQUAL(50, (*flown)["geometry"]["coordinates"].size());
    // Lon/lat written with enough decimals to come back to local metres within 1 mm.
    for (std::size_t i = 0; i < 50; ++i) {
      const json& pos = (*flown)["geometry"]["coordinates"][i];
      double n = 0, e = 0;
      CHECK_TEXT(g.lonlat_to_ned({pos[0].get<double>(), pos[1].get<double>()}, n, e, error), error.c_str());
      CHECK(std::hypot(n - paths[2].ned[i][0], e - paths[2].ned[i][1]) < 1e-3);
    }

    // Obstacles: closed CCW ring of 48 + 1 positions at radius + 2 sigma, and a centre point.
    for (int k = 0; k < 2; ++k) {
      const auto& circ = circles[k];
      const json* f = find_kind(fc, circ.kind);
      CHECK(f != nullptr);
      STRCMP_EQUAL("Polygon", (*f)["geometry"]["type"].get<std::string>().c_str());
      const json& p = (*f)["properties"];
      LONGS_EQUAL(circ.id, p["obstacle_id"].get<int>());
      DOUBLES_EQUAL(circ.radius_m, p["radius_m"].get<double>(), 0.0);
      DOUBLES_EQUAL(circ.sigma_m, p["sigma_m"].get<double>(), 0.0);
      DOUBLES_EQUAL(circ.radius_m + 2 * circ.sigma_m, p["boundary_m"].get<double>(), 0.0);
      DOUBLES_EQUAL(circ.t_s, p["t_s"].get<double>(), 0.0);
      const json& rings = (*f)["geometry"]["coordinates"];
      LONGS_EQUAL(1, rings.size());
      const json& ring = rings[0];
      LONGS_EQUAL(49, ring.size());
      CHECK(ring.front() == ring.back());
      CHECK(ring_signed_area(ring) > 0.0);  // counter-clockwise (right-hand rule)
      for (const auto& pos : ring) {
        double n = 0, e = 0;
        CHECK_TEXT(g.lonlat_to_ned({pos[0].get<double>(), pos[1].get<double>()}, n, e, error), error.c_str());
        DOUBLES_EQUAL(circ.radius_m + 2 * circ.sigma_m, std::hypot(n - circ.north_m, e - circ.east_m), 1e-3);
      }
      const json* centre = find_kind(fc, circ.kind + "_centre");
      CHECK(centre != nullptr);
      STRCMP_EQUAL("Point", (*centre)["geometry"]["type"].get<std::string>().c_str());
      check_position_is(g, (*centre)["geometry"]["coordinates"], circ.north_m, circ.east_m);
      LONGS_EQUAL(circ.id, (*centre)["properties"]["obstacle_id"].get<int>());
    }
    DOUBLES_EQUAL(0.5, (*find_kind(fc, "moving"))["properties"]["speed_mps"].get<double>(), 0.0);

    // Start and rendezvous.
    const json* start = find_kind(fc, "start");
    const json* rdv = find_kind(fc, "rendezvous");
    CHECK(start != nullptr && rdv != nullptr);
    check_position_is(g, (*start)["geometry"]["coordinates"], 400, 2600);
    check_position_is(g, (*rdv)["geometry"]["coordinates"], 3200, 2200);
    DOUBLES_EQUAL(1800.0, (*rdv)["properties"]["tr_s"].get<double>(), 0.0);

    // bbox = [west, south, east, north] encloses every position.
    const json& bbox = fc["bbox"];
    LONGS_EQUAL(4, bbox.size());
    for (const auto& f : features) {
      const json& geom = f["geometry"];
      std::vector<json> positions;
      if (geom["type"] == "Point") positions.push_back(geom["coordinates"]);
      if (geom["type"] == "LineString")
        for (const auto& p : geom["coordinates"]) positions.push_back(p);
      if (geom["type"] == "Polygon")
        for (const auto& p : geom["coordinates"][0]) positions.push_back(p);
      for (const auto& p : positions) {
        CHECK(p[0].get<double>() >= bbox[0].get<double>() - 1e-9 && p[0].get<double>() <= bbox[2].get<double>() + 1e-9);
        CHECK(p[1].get<double>() >= bbox[1].get<double>() - 1e-9 && p[1].get<double>() <= bbox[3].get<double>() + 1e-9);
      }
    }
    // The foreign member leads back to the local frame.
    STRCMP_EQUAL(g.utm_crs().c_str(), fc["rdv_georef"]["utm_crs"].get<std::string>().c_str());
    DOUBLES_EQUAL(g.utm_easting0_m(), fc["rdv_georef"]["utm_easting0_m"].get<double>(), 0.0);
  }
}

TEST(GeoJsonDocument, DegenerateAndOptionalGeometry) {
  const MapGeoref g = open_map("no_oygarden_skerries");
  std::vector<rdv::sil::geo::GeoPath> paths(2);
  paths[0].kind = "flown";  // empty: skipped
  paths[1].kind = "flown";
  paths[1].ned = {{100.0, 200.0, 3.0}};  // one vertex: a Point
  std::string error;
  rdv::sil::geo::GeoJsonOptions opt;
  opt.depth_as_altitude = true;
  json fc = rdv::sil::geo::make_feature_collection(g, paths, {}, {}, error, opt);
  CHECK_TEXT(!fc.is_null(), error.c_str());
  LONGS_EQUAL(1, fc["features"].size());
  STRCMP_EQUAL("Point", fc["features"][0]["geometry"]["type"].get<std::string>().c_str());
  LONGS_EQUAL(3, fc["features"][0]["geometry"]["coordinates"].size());
  DOUBLES_EQUAL(-3.0, fc["features"][0]["geometry"]["coordinates"][2].get<double>(), 0.0);  // altitude = -depth

  // Without centres: obstacles are polygons only.
  std::vector<rdv::sil::geo::GeoCircle> circles(1);
  circles[0].radius_m = 10;
  opt.obstacle_centres = false;
  fc = rdv::sil::geo::make_feature_collection(g, {}, circles, {}, error, opt);
  CHECK_TEXT(!fc.is_null(), error.c_str());
  LONGS_EQUAL(1, fc["features"].size());
  STRCMP_EQUAL("Polygon", fc["features"][0]["geometry"]["type"].get<std::string>().c_str());
  LONGS_EQUAL(73, fc["features"][0]["geometry"]["coordinates"][0].size());  // default 72 + closing
}

TEST(GeoJsonDocument, BadInputIsRefusedWithAMessageNamingTheFeature) {
  const MapGeoref g = open_map("no_oygarden_skerries");
  std::string error;
  auto bad = rdv::sil::geo::flown_path({{0.0, 0.0, 0.0}, {std::nan(""), 1.0, 0.0}});
  json fc = rdv::sil::geo::make_feature_collection(g, {bad}, {}, {}, error);
  CHECK(fc.is_null());
  CHECK_TEXT(error.find("path 0 (flown) vertex 1") != std::string::npos, error.c_str());

  std::vector<rdv::sil::geo::GeoCircle> circles(1);
  circles[0].id = 4;
  circles[0].radius_m = -1.0;
  fc = rdv::sil::geo::make_feature_collection(g, {}, circles, {}, error);
  CHECK(fc.is_null());
  CHECK_TEXT(error.find("id 4") != std::string::npos, error.c_str());

  circles[0].radius_m = 0.0;  // radius 0 and sigma 0: no boundary
  fc = rdv::sil::geo::make_feature_collection(g, {}, circles, {}, error);
  CHECK(fc.is_null());

  rdv::sil::geo::GeoJsonOptions opt;
  opt.circle_vertices = 3;
  fc = rdv::sil::geo::make_feature_collection(g, {}, {}, {}, error, opt);
  CHECK(fc.is_null());
  CHECK(error.find("circle_vertices") != std::string::npos);

  const MapGeoref closed;
  fc = rdv::sil::geo::make_feature_collection(closed, {}, {}, {}, error);
  CHECK(fc.is_null());
  CHECK(error.find("not open") != std::string::npos);
}

TEST_GROUP(GeoJsonWrite){};

TEST(GeoJsonWrite, UnwritableDirectoryFailsWithAMessageAndNoFile) {
  const MapGeoref g = open_map("no_oygarden_skerries");
  std::string error;
  const json fc = rdv::sil::geo::make_feature_collection(g, {}, {}, {rdv::sil::geo::start_point(1, 2)}, error);
  CHECK_TEXT(!fc.is_null(), error.c_str());
  const std::string path = std::string(RDV_TEST_TMP_DIR) + "/no_such_dir/x.geojson";
  CHECK_FALSE(rdv::sil::geo::write_geojson(path, fc, error));
  CHECK(error.find("no_such_dir") != std::string::npos);
  CHECK(access(path.c_str(), F_OK) != 0);
}

TEST(GeoJsonWrite, RewriteReplacesTheOldFileWhole) {
  const MapGeoref g = open_map("no_oygarden_skerries");
  std::string error;
  const std::string path = std::string(RDV_TEST_TMP_DIR) + "/geo_rewrite.geojson";
  const json big =
      rdv::sil::geo::make_feature_collection(g, {rdv::sil::geo::flown_path(zigzag(0, 100, 200))}, {}, {}, error);
  CHECK_TEXT(rdv::sil::geo::write_geojson(path, big, error), error.c_str());
  const json small = rdv::sil::geo::make_feature_collection(g, {}, {}, {rdv::sil::geo::start_point(1, 2)}, error);
  CHECK_TEXT(rdv::sil::geo::write_geojson(path, small, error), error.c_str());
  const json back = json::parse(read_text(path));
  CHECK(back == small);
  // One feature per line: the document text has a line per feature plus the header lines.
  const std::string text = rdv::sil::geo::geojson_text(big);
  LONGS_EQUAL(1, std::count(text.begin(), text.end(), '\n') - 5);
}
