// rdv-maptool import (sil/maps/map_import): the shipped GSHHG extract against the shipped mask
// of its window, the UTM zone rule, GSHHG's levels on nested polygons, raster masks, and every
// refusal (unknown CRS, window outside the data, empty intersection, raster not georeferenced,
// window larger than the map capacity, ...) with the message naming what is wrong.
#include <gdal_priv.h>
#include <ogrsf_frmts.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "firmware/core/capacity.hpp"
#include "sil/maps/map_import.hpp"
#include "sil/maps/map_loader.hpp"

#include <CppUTest/TestHarness.h>

namespace maps = rdv::sil::maps;

namespace {

const std::string kData = std::string(RDV_SOURCE_DIR) + "/sil/data";
const std::string kExtract = kData + "/coast/sa_sjb_reevesby_gshhg_f.gpkg";
const std::string kTmp = RDV_TEST_TMP_DIR;

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

void write_file(const std::string& path, const std::string& text) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The value of `key: ...` (or a line starting with `key`) in a sidecar text.
std::string line_of(const std::string& text, const std::string& key) {
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    if (l.rfind(key, 0) == 0) return l;
  return "";
}

// The Reevesby window of sil/data/maps/sa_sjb_reevesby.txt: centre, 3.5 km, 10 m.
maps::ImportOptions reevesby() {
  maps::ImportOptions o;
  o.inputs = {kExtract};
  o.name = "sa_sjb_reevesby";
  o.window.has_centre = true;
  o.window.centre_lon_deg = 136.272;
  o.window.centre_lat_deg = -34.535;
  o.window.width_m = 3500.0;
  o.window.height_m = 3500.0;
  o.window.cell_m = 10.0;
  return o;
}

maps::ImportOptions window_at(const std::string& input, double lon, double lat, double size_m, double cell_m) {
  maps::ImportOptions o;
  o.inputs = {input};
  o.window.has_centre = true;
  o.window.centre_lon_deg = lon;
  o.window.centre_lat_deg = lat;
  o.window.width_m = o.window.height_m = size_m;
  o.window.cell_m = cell_m;
  return o;
}

// Expects the import to fail with a message holding every part.
void expect_refused(const maps::ImportOptions& o, const std::vector<std::string>& parts) {
  auto r = maps::import_map(o);
  if (r.ok()) FAIL("import succeeded, expected a refusal");
  for (const std::string& p : parts)
    if (!contains(r.error(), p)) FAIL(("message '" + r.error() + "' lacks '" + p + "'").c_str());
}

// A square ring around (lon, lat), half-sides in metres (local degrees at that latitude).
std::string square(double lon, double lat, double half_m) {
  const double dlon = half_m / (111320.0 * std::cos(lat * 3.14159265358979323846 / 180.0)), dlat = half_m / 110900.0;
  char b[512];
  std::snprintf(b, sizeof b, "[[%.9f,%.9f],[%.9f,%.9f],[%.9f,%.9f],[%.9f,%.9f],[%.9f,%.9f]]", lon - dlon, lat - dlat,
                lon + dlon, lat - dlat, lon + dlon, lat + dlat, lon - dlon, lat + dlat, lon - dlon, lat - dlat);
  return b;
}

std::string feature(const std::string& geometry, const std::string& properties = "{}") {
  return "{\"type\":\"Feature\",\"properties\":" + properties + ",\"geometry\":" + geometry + "}";
}

std::string collection(const std::vector<std::string>& features) {
  std::string s = "{\"type\":\"FeatureCollection\",\"features\":[";
  for (std::size_t i = 0; i < features.size(); ++i) s += (i ? "," : "") + features[i];
  return s + "]}";
}

constexpr double kLon = 136.272, kLat = -34.535;

std::string nested_levels_geojson() {
  std::vector<std::string> f;
  const double half[4] = {400.0, 300.0, 200.0, 100.0};
  for (int l = 1; l <= 4; ++l)
    f.push_back(feature("{\"type\":\"Polygon\",\"coordinates\":[" + square(kLon, kLat, half[l - 1]) + "]}",
                        "{\"level\":" + std::to_string(l) + "}"));
  return collection(f);
}

// Cell (row 50, col c) of a 100 x 100 grid of 10 m centred on (kLon, kLat): its centre lies
// (c + 0.5) * 10 - 500 m east of the centre.
std::uint8_t centre_row_pixel(const maps::ImportedMap& m, int c) { return m.mask.pixels[50 * 100 + c]; }

// A GeoTIFF of `pixels` (cols x rows) with an optional geotransform and CRS.
std::string write_tiff(const std::string& name, const std::vector<std::uint8_t>& pixels, int cols, int rows,
                       const double* gt, const char* crs) {
  GDALAllRegister();
  const std::string path = kTmp + "/" + name;
  std::filesystem::create_directories(kTmp);
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GTiff");
  GDALDataset* ds = drv->Create(path.c_str(), cols, rows, 1, GDT_Byte, nullptr);
  if (gt != nullptr) ds->SetGeoTransform(const_cast<double*>(gt));
  if (crs != nullptr) {
    OGRSpatialReference srs;
    srs.SetFromUserInput(crs);
    ds->SetSpatialRef(&srs);
  }
  CHECK(ds->GetRasterBand(1)->RasterIO(GF_Write, 0, 0, cols, rows, const_cast<std::uint8_t*>(pixels.data()), cols, rows,
                                       GDT_Byte, 0, 0, nullptr) == CE_None);
  GDALClose(ds);
  return path;
}

// GDAL and PROJ keep process-wide state (drivers, the EPSG database connection, CRS caches,
// per-thread error state) that outlives a test. One pass over the paths the tests take, before
// CppUTest starts counting, makes most of it.
const bool kWarm = [] {
  const double gt[6] = {616228.4, 10.0, 0.0, 6178287.1, 0.0, -10.0};
  const std::string tif = write_tiff("warm.tif", std::vector<std::uint8_t>(100 * 100, 0), 100, 100, gt, "EPSG:32753");
  const double gt_ll[6] = {136.26, 0.001, 0.0, -34.52, 0.0, -0.001};
  const std::string tif_ll =
      write_tiff("warm_ll.tif", std::vector<std::uint8_t>(30 * 30, 0), 30, 30, gt_ll, "EPSG:4326");
  (void)write_tiff("warm_plain.tif", std::vector<std::uint8_t>(4, 0), 2, 2, nullptr, nullptr);
  (void)maps::import_map(reevesby());
  (void)maps::import_map(window_at(kExtract, 10.0, 50.0, 3500.0, 10.0));
  (void)maps::import_map(window_at(tif, kLon, kLat, 500.0, 10.0));
  (void)maps::import_map(window_at(tif_ll, kLon, kLat, 500.0, 10.0));
  maps::ImportOptions o = reevesby();
  for (const char* crs : {"EPSG:999999", "not a crs", "EPSG:4326"}) {
    o.source_crs = crs;
    (void)maps::import_map(o);
  }
  return true;
}();

}  // namespace

// What remains is GDAL's cache of coordinate transformations: creating a transform takes it out
// of the cache, destroying it puts it back in a new node, so every test that projects "leaks" a
// few cache entries (we found no option of GDAL 3.6 that turns the cache off). The tests that go through
// GDAL therefore ignore leaks; our own code's allocations are checked under valgrind instead
// (docs/maps.md, "Tests").
TEST_GROUP(MapImportGshhg){void setup() override{IGNORE_ALL_LEAKS_IN_TEST();
}
}
;

TEST(MapImportGshhg, ExtractAgreesWithTheShippedMaskOfItsWindow) {
  auto r = maps::import_map(reevesby());
  if (!r.ok()) FAIL(r.error().c_str());
  const maps::ImportedMap& m = r.value();
  auto shipped = maps::read_pgm(kData + "/maps/sa_sjb_reevesby.pgm");
  if (!shipped.ok()) FAIL(shipped.error().c_str());
  LONGS_EQUAL(350, m.mask.cols);
  LONGS_EQUAL(350, m.mask.rows);
  const auto& a = m.mask.pixels;
  const auto& b = shipped.value().pixels;
  std::size_t agree = 0;
  for (std::size_t i = 0; i < a.size(); ++i) agree += a[i] == b[i];
  const double f = static_cast<double>(agree) / static_cast<double>(a.size());
  std::printf("\nGSHHG extract vs shipped sa_sjb_reevesby.pgm: agreement %.5f (%zu of %zu cells), %zu polygons\n", f,
              agree, a.size(), m.polygons);
  CHECK(f >= 0.99);
  CHECK(m.polygons >= 3);  // Reevesby Island and its islets
}

TEST(MapImportGshhg, SidecarMatchesTheShippedFormatAndLoads) {
  auto r = maps::import_map(reevesby());
  if (!r.ok()) FAIL(r.error().c_str());
  const std::string shipped = read_text(kData + "/maps/sa_sjb_reevesby.txt");
  const std::string& ours = r.value().sidecar;
  for (const char* key : {"name:", "size:", "projection:", "centre:", "UTM extent (outer pixel edges):"})
    STRCMP_EQUAL(line_of(shipped, key).c_str(), line_of(ours, key).c_str());
  CHECK(contains(line_of(ours, "encoding:"), "255/white = water (ocean), 0/black = land (incl. lakes)"));
  // Corners: the same numbers within one unit of the 6th decimal (both round from PROJ).
  for (const char* key : {"corner lon/lat", "bounding box"}) {
    std::istringstream sa(line_of(shipped, key)), sb(line_of(ours, key));
    std::string ta, tb;
    int numbers = 0;
    while (sa >> ta && sb >> tb) {
      char* end = nullptr;
      const double va = std::strtod(ta.c_str(), &end);
      if (end == ta.c_str()) continue;
      DOUBLES_EQUAL(va, std::strtod(tb.c_str(), nullptr), 1.01e-6);
      ++numbers;
    }
    CHECK(numbers >= 4);
  }
  for (const char* key : {"water fraction:", "method:", "source:", "license:", "tools:"})
    CHECK(!line_of(ours, key).empty());
  // The loader reads what was written, and the raster is what was imported.
  const std::string pgm = kTmp + "/reevesby_import.pgm";
  std::filesystem::create_directories(kTmp);
  STRCMP_EQUAL("", maps::write_imported_map(pgm, r.value()).c_str());
  auto loaded = maps::load_map(pgm);
  if (!loaded.ok()) FAIL(loaded.error().c_str());
  LONGS_EQUAL(32753, loaded.value().meta.epsg);
  DOUBLES_EQUAL(614978.4, loaded.value().meta.e_min_m, 1e-9);
  DOUBLES_EQUAL(6179537.1, loaded.value().meta.n_max_m, 1e-9);
  DOUBLES_EQUAL(r.value().meta.water_fraction, loaded.value().water_fraction(), 1e-12);
}

TEST(MapImportGshhg, UtmBoundsGiveTheSameGridAsTheCentre) {
  maps::ImportOptions o = reevesby();
  o.window.has_centre = false;
  o.window.has_bounds = true;
  o.window.epsg = 32753;
  o.window.e_min_m = 614978.4;
  o.window.e_max_m = 618478.4;
  o.window.n_min_m = 6176037.1;
  o.window.n_max_m = 6179537.1;
  auto a = maps::import_map(o), b = maps::import_map(reevesby());
  if (!a.ok() || !b.ok()) FAIL((a.error() + b.error()).c_str());
  CHECK(a.value().mask.pixels == b.value().mask.pixels);
  DOUBLES_EQUAL(136.272, a.value().centre_lon_deg, 1e-6);
  DOUBLES_EQUAL(-34.535, a.value().centre_lat_deg, 1e-6);
}

TEST_GROUP(MapImportUtmZone){};

TEST(MapImportUtmZone, StandardZonesAndTheNorwaySvalbardExceptions) {
  LONGS_EQUAL(32753, maps::utm_epsg_for(136.272, -34.535));  // Spencer Gulf: 53S
  LONGS_EQUAL(32631, maps::utm_epsg_for(2.35, 48.85));       // Paris: 31N
  LONGS_EQUAL(32632, maps::utm_epsg_for(4.93, 60.42));       // Oygarden: 32V reaches west to 3 E
  LONGS_EQUAL(32631, maps::utm_epsg_for(2.99, 60.42));       // ... but not further
  LONGS_EQUAL(32631, maps::utm_epsg_for(4.93, 55.99));       // ... and only from 56 N
  LONGS_EQUAL(32633, maps::utm_epsg_for(15.6, 78.2));        // Longyearbyen: 33X
  LONGS_EQUAL(32635, maps::utm_epsg_for(25.0, 80.0));
  LONGS_EQUAL(32601, maps::utm_epsg_for(-180.0, 10.0));
  LONGS_EQUAL(32660, maps::utm_epsg_for(180.0, 10.0));
  LONGS_EQUAL(32719, maps::utm_epsg_for(-70.6, -33.4));  // Santiago: 19S
  LONGS_EQUAL(0, maps::utm_epsg_for(0.0, 85.0));         // UPS, not UTM
  LONGS_EQUAL(0, maps::utm_epsg_for(0.0, -80.5));
  LONGS_EQUAL(0, maps::utm_epsg_for(NAN, 0.0));
}

TEST_GROUP(MapImportLevels){void setup() override{IGNORE_ALL_LEAKS_IN_TEST();
}
}
;

TEST(MapImportLevels, NestedGshhgLevelsLakesAsLandOrAsWater) {
  const std::string path = kTmp + "/levels.geojson";
  write_file(path, nested_levels_geojson());
  maps::ImportOptions o = window_at(path, kLon, kLat, 1000.0, 10.0);
  auto ocean = maps::import_map(o);
  if (!ocean.ok()) FAIL(ocean.error().c_str());
  // Columns at 5 (level 4), 155 (3), 255 (2), 355 (1) and 455 m (ocean) east of the centre.
  const int cols[5] = {50, 65, 75, 85, 95};
  const std::uint8_t as_ocean[5] = {0, 0, 0, 0, 255};      // only the ocean is water
  const std::uint8_t as_lakes[5] = {255, 0, 255, 0, 255};  // pond, island in lake, lake, land, ocean
  for (int i = 0; i < 5; ++i) LONGS_EQUAL(as_ocean[i], centre_row_pixel(ocean.value(), cols[i]));
  CHECK(contains(ocean.value().sidecar, "lakes and ponds count as land"));
  o.water = maps::GshhgWater::OceanAndLakes;
  auto lakes = maps::import_map(o);
  if (!lakes.ok()) FAIL(lakes.error().c_str());
  for (int i = 0; i < 5; ++i) LONGS_EQUAL(as_lakes[i], centre_row_pixel(lakes.value(), cols[i]));
  CHECK(contains(lakes.value().sidecar, "even levels (0 ocean, 2 lake, 4 pond) are water"));
  LONGS_EQUAL(4, lakes.value().polygons);
}

TEST(MapImportLevels, FeatureOrderDoesNotMatter) {
  // GSHHG shapefiles come one level per file: the deepest level wins whatever the order read.
  std::vector<std::string> f;
  const double half[4] = {400.0, 300.0, 200.0, 100.0};
  for (int l = 4; l >= 1; --l)
    f.push_back(feature("{\"type\":\"Polygon\",\"coordinates\":[" + square(kLon, kLat, half[l - 1]) + "]}",
                        "{\"level\":" + std::to_string(l) + "}"));
  const std::string path = kTmp + "/levels_reversed.geojson";
  write_file(path, collection(f));
  maps::ImportOptions o = window_at(path, kLon, kLat, 1000.0, 10.0);
  o.water = maps::GshhgWater::OceanAndLakes;
  auto r = maps::import_map(o);
  if (!r.ok()) FAIL(r.error().c_str());
  LONGS_EQUAL(255, centre_row_pixel(r.value(), 50));
  LONGS_EQUAL(0, centre_row_pixel(r.value(), 65));
}

TEST(MapImportLevels, WithoutALevelFieldPolygonsAreLandAndHolesWater) {
  const std::string path = kTmp + "/hole.geojson";
  write_file(path, collection({feature("{\"type\":\"Polygon\",\"coordinates\":[" + square(kLon, kLat, 400.0) + "," +
                                       square(kLon, kLat, 200.0) + "]}")}));
  auto r = maps::import_map(window_at(path, kLon, kLat, 1000.0, 10.0));
  if (!r.ok()) FAIL(r.error().c_str());
  LONGS_EQUAL(255, centre_row_pixel(r.value(), 50));  // in the hole
  LONGS_EQUAL(0, centre_row_pixel(r.value(), 80));    // 305 m east: in the ring
  LONGS_EQUAL(255, centre_row_pixel(r.value(), 95));  // ocean
  CHECK(contains(r.value().sidecar, "every polygon is land (level 1), holes are water"));
}

TEST(MapImportLevels, ClosedLinesAreRingsOpenLinesAreRefused) {
  const std::string ring = square(kLon, kLat, 300.0);
  const std::string closed = kTmp + "/closed_line.geojson";
  write_file(closed, collection({feature("{\"type\":\"LineString\",\"coordinates\":" + ring + "}")}));
  auto r = maps::import_map(window_at(closed, kLon, kLat, 1000.0, 10.0));
  if (!r.ok()) FAIL(r.error().c_str());
  LONGS_EQUAL(0, centre_row_pixel(r.value(), 50));
  LONGS_EQUAL(255, centre_row_pixel(r.value(), 90));
  const std::string open = kTmp + "/open_line.geojson";
  write_file(open,
             collection({feature("{\"type\":\"LineString\",\"coordinates\":[[136.26,-34.54],[136.28,-34.53]]}")}));
  expect_refused(window_at(open, kLon, kLat, 1000.0, 10.0), {open, "feature 0", "an open line"});
}

TEST(MapImportLevels, LevelOutsideOneToFourIsRefused) {
  const std::string path = kTmp + "/level7.geojson";
  write_file(path, collection({feature("{\"type\":\"Polygon\",\"coordinates\":[" + square(kLon, kLat, 300.0) + "]}",
                                       "{\"level\":7}")}));
  expect_refused(window_at(path, kLon, kLat, 1000.0, 10.0), {path, "'level' is 7, not a GSHHG level"});
}

TEST_GROUP(MapImportRaster){void setup() override{IGNORE_ALL_LEAKS_IN_TEST();
}
}
;

TEST(MapImportRaster, GeoTiffOfTheShippedMaskImportsCellForCell) {
  auto shipped = maps::load_map(kData + "/maps/sa_sjb_reevesby.pgm");
  if (!shipped.ok()) FAIL(shipped.error().c_str());
  auto pgm = maps::read_pgm(kData + "/maps/sa_sjb_reevesby.pgm");
  const double gt[6] = {614978.4, 10.0, 0.0, 6179537.1, 0.0, -10.0};
  const std::string tif = write_tiff("reevesby_water.tif", pgm.value().pixels, 350, 350, gt, "EPSG:32753");
  maps::ImportOptions o = reevesby();
  o.inputs = {tif};
  o.raster_water_values = {255};
  auto r = maps::import_map(o);
  if (!r.ok()) FAIL(r.error().c_str());
  CHECK(r.value().mask.pixels == pgm.value().pixels);
  CHECK(contains(r.value().sidecar, "the given water values are water"));
  // The same raster read with the default rule (nonzero = land) is the negative.
  o.raster_water_values.clear();
  auto neg = maps::import_map(o);
  if (!neg.ok()) FAIL(neg.error().c_str());
  for (std::size_t i = 0; i < pgm.value().pixels.size(); i += 997)
    LONGS_EQUAL(255 - pgm.value().pixels[i], neg.value().mask.pixels[i]);
}

TEST(MapImportRaster, GeographicRasterIsSampledAtCellCentres) {
  // A lon/lat raster, west half land (1), east half water (0), 0.0001 deg pixels.
  const int cols = 600, rows = 500;
  std::vector<std::uint8_t> px(static_cast<std::size_t>(cols) * rows, 0);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols / 2; ++c) px[static_cast<std::size_t>(r) * cols + c] = 1;
  const double gt[6] = {kLon - 0.03, 0.0001, 0.0, kLat + 0.025, 0.0, -0.0001};
  const std::string tif = write_tiff("halves_4326.tif", px, cols, rows, gt, "EPSG:4326");
  auto r = maps::import_map(window_at(tif, kLon, kLat, 1000.0, 10.0));
  if (!r.ok()) FAIL(r.error().c_str());
  LONGS_EQUAL(0, centre_row_pixel(r.value(), 40));    // 95 m west of the centre: land
  LONGS_EQUAL(255, centre_row_pixel(r.value(), 60));  // 105 m east: water
  DOUBLES_EQUAL(0.5, r.value().meta.water_fraction, 0.02);
}

TEST_GROUP(MapImportErrors){void setup() override{IGNORE_ALL_LEAKS_IN_TEST();
}
}
;

TEST(MapImportErrors, UnknownCrsOfTheData) {
  // A Shapefile without its .prj: GDAL reads the polygons but no CRS.
  GDALAllRegister();
  const std::string shp = kTmp + "/no_prj/islands.shp";
  std::filesystem::remove_all(kTmp + "/no_prj");
  std::filesystem::create_directories(kTmp + "/no_prj");
  {
    GDALDataset* ds =
        GetGDALDriverManager()->GetDriverByName("ESRI Shapefile")->Create(shp.c_str(), 0, 0, 0, GDT_Unknown, nullptr);
    OGRLayer* layer = ds->CreateLayer("islands", nullptr, wkbPolygon, nullptr);
    OGRFeature f(layer->GetLayerDefn());
    OGRGeometry* g = nullptr;
    const std::string wkt = "POLYGON((136.27 -34.54,136.28 -34.54,136.28 -34.53,136.27 -34.54))";
    OGRGeometryFactory::createFromWkt(wkt.c_str(), nullptr, &g);
    f.SetGeometryDirectly(g);
    CHECK(layer->CreateFeature(&f) == OGRERR_NONE);
    GDALClose(ds);
  }
  CHECK_FALSE(std::filesystem::exists(kTmp + "/no_prj/islands.prj"));
  expect_refused(window_at(shp, kLon, kLat, 1000.0, 10.0), {shp, "unknown CRS", "--source-crs"});
  // Given the CRS, the same file imports.
  maps::ImportOptions o = window_at(shp, kLon, kLat, 1000.0, 10.0);
  o.source_crs = "EPSG:4326";
  auto r = maps::import_map(o);
  if (!r.ok()) FAIL(r.error().c_str());
}

TEST(MapImportErrors, UnknownCrsGivenOnTheCommandLine) {
  maps::ImportOptions o = reevesby();
  o.source_crs = "EPSG:999999";
  expect_refused(o, {"--source-crs 'EPSG:999999': unknown CRS"});
  o.source_crs = "not a crs";
  expect_refused(o, {"--source-crs 'not a crs': unknown CRS"});
}

TEST(MapImportErrors, OutputProjectionMustBeAUtmZone) {
  maps::ImportOptions o = reevesby();
  o.window.epsg = 3857;
  expect_refused(o, {"EPSG:3857 is not a WGS84 UTM zone"});
  o.window.epsg = 32761;
  expect_refused(o, {"EPSG:32761 is not a WGS84 UTM zone"});
}

TEST(MapImportErrors, WindowOutsideTheData) {
  expect_refused(window_at(kExtract, 10.0, 50.0, 3500.0, 10.0),
                 {"window outside the data", "does not overlap the extent", "sa_sjb_reevesby_gshhg_f.gpkg"});
}

TEST(MapImportErrors, EmptyIntersection) {
  // Inside the extract's extent (lon 136.214 .. 136.330, lat -34.603 .. -34.489) but between
  // the islands: no polygon meets this 500 m window.
  expect_refused(window_at(kExtract, 136.32, -34.51, 500.0, 10.0), {"empty intersection", "would be all water"});
}

TEST(MapImportErrors, WindowAllLand) {
  const std::string path = kTmp + "/big_island.geojson";
  write_file(path,
             collection({feature("{\"type\":\"Polygon\",\"coordinates\":[" + square(kLon, kLat, 5000.0) + "]}")}));
  expect_refused(window_at(path, kLon, kLat, 1000.0, 10.0), {"every cell is land"});
}

TEST(MapImportErrors, RasterNotGeoreferenced) {
  const std::vector<std::uint8_t> px(20 * 10, 0);
  const std::string tif = write_tiff("plain.tif", px, 20, 10, nullptr, nullptr);
  expect_refused(window_at(tif, kLon, kLat, 1000.0, 10.0), {tif, "raster not georeferenced", "no geotransform"});
}

TEST(MapImportErrors, RasterPartlyOutsideOrOutside) {
  const std::vector<std::uint8_t> px(100 * 100, 0);
  const double gt[6] = {616728.4 - 500.0, 10.0, 0.0, 6177787.1 + 500.0, 0.0, -10.0};  // 1 km around the centre
  const std::string tif = write_tiff("small.tif", px, 100, 100, gt, "EPSG:32753");
  expect_refused(window_at(tif, kLon, kLat, 2000.0, 10.0), {"window partly outside the data", "30000 of 40000"});
  expect_refused(window_at(tif, 137.5, -34.5, 1000.0, 10.0), {"window outside the data", "small.tif"});
}

TEST(MapImportErrors, WindowLargerThanTheMapCapacity) {
  // 351 x 351 cells: one row and one column more than kMapMaxCells = 350 x 350 allows.
  expect_refused(window_at(kExtract, kLon, kLat, 3510.0, 10.0),
                 {"351 x 351 = 123201 cells", "larger than the map capacity", "122500", "kMapMaxCells"});
  // A long thin window: 1100 cells along one side, more than kMapMaxSide = 1024.
  maps::ImportOptions o = window_at(kExtract, kLon, kLat, 0.0, 10.0);
  o.window.width_m = 11000.0;
  o.window.height_m = 100.0;
  expect_refused(o, {"1100 x 10", "larger than the map capacity", "1024"});
  LONGS_EQUAL(350 * 350, rdv::cap::kMapMaxCells);
}

TEST(MapImportErrors, SizeNotAWholeNumberOfCells) {
  expect_refused(window_at(kExtract, kLon, kLat, 3505.0, 10.0), {"width 3505 m is not a whole number of 10 m cells"});
}

TEST(MapImportErrors, WindowAndInputMistakes) {
  maps::ImportOptions o = reevesby();
  o.window.has_bounds = true;  // both a centre and bounds
  expect_refused(o, {"give either a centre"});
  o = reevesby();
  o.window.has_centre = false;
  o.window.has_bounds = true;
  o.window.e_min_m = 614978.4;
  o.window.e_max_m = 618478.4;
  o.window.n_min_m = 6176037.1;
  o.window.n_max_m = 6179537.1;
  expect_refused(o, {"UTM bounds need the EPSG code"});
  expect_refused(window_at(kExtract, kLon, 86.0, 1000.0, 10.0), {"not on the UTM grid"});
  expect_refused(window_at(kTmp + "/missing.gpkg", kLon, kLat, 1000.0, 10.0), {"missing.gpkg", "GDAL cannot open"});
  const std::string junk = kTmp + "/junk.geojson";
  write_file(junk, "{\"type\": \"FeatureCollection\", \"features\": [ {\"type\"");
  expect_refused(window_at(junk, kLon, kLat, 1000.0, 10.0), {"junk.geojson", "GDAL cannot open"});
  o = reevesby();
  o.layer = "nope";
  expect_refused(o, {"no layer 'nope'", "it has: gshhg"});
  o = reevesby();
  o.raster_land_values = {1};
  o.raster_water_values = {0};
  expect_refused(o, {"either the raster's water values or its land values"});
}
