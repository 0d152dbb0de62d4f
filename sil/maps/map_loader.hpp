// sil/maps/map_loader.hpp — reading and writing the coastline masks (binary PGM + metadata .txt).
// Host-only. Owns: the file formats of sil/data/maps/ (see sil/data/README.md) and the conversion
// of a loaded mask into the hal::MapView the firmware's CoastMap takes. Never: throws or aborts
// on a bad file; every failure is a value whose message names the file and what is wrong.
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "hal/types.hpp"

namespace rdv::sil::maps {

// A value, or the message saying why there is none ("<file>: <what is wrong>").
template <typename T>
class Loaded {
 public:
  static Loaded success(T value) { return Loaded(std::move(value), {}); }
  static Loaded failure(std::string error) { return Loaded(T{}, std::move(error)); }
  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  const T& value() const { return value_; }
  T& value() { return value_; }

 private:
  Loaded(T v, std::string e) : value_(std::move(v)), error_(std::move(e)) {}
  T value_;
  std::string error_;
};

// An 8-bit grey raster (binary PGM, P5, maxval 255): row 0 at the top, row-major.
struct GreyRaster {
  std::uint16_t rows = 0;
  std::uint16_t cols = 0;
  std::vector<std::uint8_t> pixels;
};

// Reads a binary PGM: magic "P5", then width, height, maxval (must be 255), with '#' comments
// allowed between header tokens, one whitespace byte, and exactly width*height raster bytes.
Loaded<GreyRaster> read_pgm(const std::string& path);
// The same from the file's bytes (read_pgm reads the file and calls this); `path` names it in errors.
Loaded<GreyRaster> parse_pgm(const std::string& bytes, const std::string& path);
// Writes a P5 PGM with an optional one-line comment. Returns "" or the error message.
std::string write_pgm(const std::string& path, const GreyRaster& raster, const std::string& comment = "");

// Geo-reference of a mask. UTM extent of the outer pixel edges; zone positive for the northern
// hemisphere (EPSG 326zz), negative for the southern (EPSG 327zz), 0 for a local grid
// ("projection: local": the extent is then in local metres).
struct MapMetadata {
  std::string name;
  std::uint16_t rows = 0;
  std::uint16_t cols = 0;
  double cell_m = 0.0;
  int epsg = 0;  // 0 for a local grid
  std::int16_t utm_zone = 0;
  double e_min_m = 0.0, e_max_m = 0.0, n_min_m = 0.0, n_max_m = 0.0;
  double water_fraction = -1.0;                            // from the file if it states one, else -1
  std::vector<std::pair<std::string, std::string>> extra;  // other "key: value" lines, in order
};

// Reads the metadata .txt ("key: value" per line; a line without a colon is a free-text note).
// Required keys and forms:
//   size: <cols> x <rows> pixels, <cell> m/pixel[, ...]          (width x height, as in PGM)
//   projection: WGS84 UTM, <EPSG 326zz|327zz>[; ...]   or   projection: local
//   UTM extent (outer pixel edges): E <a> .. <b>, N <c> .. <d>
// Optional: name, water fraction. The extent must match size x cell within 1 % of a cell.
Loaded<MapMetadata> read_metadata(const std::string& path);
// The same from the file's text (read_metadata reads the file and calls this).
Loaded<MapMetadata> parse_metadata(const std::string& text, const std::string& path);
std::string write_metadata(const std::string& path, const MapMetadata& meta);

// A loaded mask: the owning storage behind a hal::MapView.
struct LoadedMap {
  std::string pgm_path;
  std::string txt_path;
  MapMetadata meta;
  std::vector<std::uint8_t> water;  // rows*cols, row 0 north, 1 = water, 0 = land
  std::uint16_t rows = 0;
  std::uint16_t cols = 0;
  double cell_m = 0.0;

  double water_fraction() const;
  // Local frame: south-west corner of the raster = (0, 0), x north, y east; the UTM of that
  // corner goes into utm_easting0_m/utm_northing0_m. Points into `water`: keep *this alive.
  hal::MapView view() const;
};

// Reads <stem>.pgm and the metadata <stem>.txt beside it, and checks they agree (raster size)
// and that the mask holds only 0 (land) and 255 (water).
Loaded<LoadedMap> load_map(const std::string& pgm_path);
// The same from the two files' contents (load_map reads the files and calls this): `pgm_path`
// names the raster in errors, and the metadata is named metadata_path_for(pgm_path). The
// metadata text is parsed only when the raster is valid, as load_map reads it only then.
Loaded<LoadedMap> load_map_data(const std::string& pgm_bytes, const std::string& txt_text, const std::string& pgm_path);

// The metadata path beside a PGM: "dir/x.pgm" -> "dir/x.txt".
std::string metadata_path_for(const std::string& pgm_path);

// Where the shipped data lives: $RDV_DATA_DIR if set, else the compiled-in source tree path.
std::string default_data_dir();
// The default map of the project (scenario 4): sil/data/maps/no_oygarden_skerries.pgm.
std::string default_map_path();

}  // namespace rdv::sil::maps
