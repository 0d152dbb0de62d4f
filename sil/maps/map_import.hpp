// sil/maps/map_import.hpp — a coast mask for any site: `rdv-maptool import` reads a coastline
// through GDAL/OGR (vector polygons: Shapefile, GeoPackage, GeoJSON, the GSHHG shapefiles; or a
// georeferenced raster land mask such as a GeoTIFF) and makes the PGM and sidecar .txt that the
// map loader reads (docs/maps.md). Host-only: GDAL never reaches the firmware, which still gets
// the plain raster. Owns: the window and its UTM grid, the GSHHG level rule and the sidecar text.
// Never: throws, aborts or prints; every failure is a message naming the input and what is wrong.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "sil/maps/map_loader.hpp"

namespace rdv::sil::maps {

// The WGS84 UTM EPSG code (326zz north, 327zz south) of the zone holding (lon, lat), with the
// two exceptions of the UTM grid: zone 32V is widened west to 3 E (south-west Norway, 56-64 N),
// and 72-84 N has only zones 31X, 33X, 35X, 37X (Svalbard). 0 when lat is outside UTM's
// -80..84 or an input is not finite.
int utm_epsg_for(double lon_deg, double lat_deg);

// The map window: a centre in WGS84 lon/lat with a size, or UTM bounds (then `epsg` is needed).
// The grid is axis-aligned with UTM easting/northing, like the shipped maps.
struct ImportWindow {
  bool has_centre = false;
  double centre_lon_deg = 0.0;
  double centre_lat_deg = 0.0;
  double width_m = 0.0;   // east
  double height_m = 0.0;  // north
  bool has_bounds = false;
  double e_min_m = 0.0, n_min_m = 0.0, e_max_m = 0.0, n_max_m = 0.0;  // outer cell edges
  int epsg = 0;                                                       // 0: the UTM zone of the centre
  double cell_m = 10.0;
};

// What counts as water among GSHHG's levels (1 land, 2 lake, 3 island in a lake, 4 pond on
// such an island). Ocean: only cells inside no polygon (the shipped maps: lakes are land, a
// vehicle in the sea cannot reach them). Lakes: a cell is water when the deepest polygon holding
// it has an even level (0 ocean, 2 lake, 4 pond), so an island in a lake is land again.
enum class GshhgWater { Ocean, OceanAndLakes };

struct ImportOptions {
  std::vector<std::string> inputs;    // vector datasets, or exactly one raster
  std::string layer;                  // vector: this layer of each input; empty = every layer
  std::string source_crs;             // overrides the inputs' CRS (EPSG:4326, WKT, PROJ string)
  std::string level_field = "level";  // GSHHG level attribute; a polygon without the field is level 1
  GshhgWater water = GshhgWater::Ocean;
  std::vector<double> raster_water_values;  // raster: these values are water, all others land
  std::vector<double> raster_land_values;   // raster: these values are land, all others water
  // (neither given: any nonzero value is land, as in GMT grdlandmask's 0 = ocean, 1 = land)
  ImportWindow window;
  // Provenance for the sidecar: the map's name (the file stem), what it shows, where the data
  // came from, its license and citation. Empty fields get a sentence saying they were not given.
  std::string name, description, source_note, license, citation;
};

struct ImportedMap {
  GreyRaster mask;      // 255 water, 0 land; row 0 north, column 0 west
  MapMetadata meta;     // what the sidecar says (size, projection, extent, water fraction)
  std::string sidecar;  // the .txt, in the shipped maps' format (sil/data/maps/*.txt)
  std::string comment;  // the PGM header comment
  double centre_lon_deg = 0.0, centre_lat_deg = 0.0;
  std::size_t polygons = 0;  // vector: polygons intersecting the window
};

// Reads the inputs and rasterises the window. Refused with a message naming the input: an
// unknown or missing CRS, a raster that is not georeferenced, a window outside the data, a
// window no polygon intersects (the map would be all water), a window all land, a window larger
// than the map capacity (cap::kMapMaxCells, cap::kMapMaxSide), a size that is not a whole number
// of cells, a GSHHG level outside 1..4, an open line where a polygon is needed.
Loaded<ImportedMap> import_map(const ImportOptions& options);

// Writes the PGM and the sidecar beside it (metadata_path_for(pgm_path)). "" or the error.
std::string write_imported_map(const std::string& pgm_path, const ImportedMap& map);

}  // namespace rdv::sil::maps
