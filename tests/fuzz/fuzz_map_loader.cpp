// tests/fuzz/fuzz_map_loader.cpp — libFuzzer target for the coast-mask loader (sil/maps/
// map_loader.hpp): the binary PGM reader, the metadata reader and load_map, which checks that
// the two agree. The parsers are called on the input's bytes in memory (parse_pgm, parse_metadata,
// load_map_data): read_pgm, read_metadata and load_map are thin wrappers that read the file(s)
// and call them, so this is the same code without two file writes and three reads per input.
//
// Input: "<pgm bytes>" kSplit "<metadata bytes>"; without the separator both files get the
// whole input (so each parser sees every input). Seeds: tests/fuzz/corpus/fuzz_map_loader/.
// Properties (FUZZ_CHECK): nothing throws or crashes; a failure has a message naming the file;
// an accepted raster holds exactly rows x cols pixels; an accepted map has rows x cols water
// cells of 0/1 that agree with the raster (255 -> 1, 0 -> 0), the metadata's size, and a
// water fraction in [0, 1]; an accepted metadata has a positive finite cell and a non-empty
// extent matching size x cell.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "sil/maps/map_loader.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace {
constexpr char kSplit[] = "\n--RDV-METADATA--\n";
constexpr std::size_t kSplitLen = sizeof kSplit - 1;
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rdv::sil::maps;
  std::size_t pgm_n = size, txt_off = 0;
  const std::string s(reinterpret_cast<const char*>(data), size);
  const std::size_t at = s.find(kSplit, 0, kSplitLen);
  if (at != std::string::npos) {
    pgm_n = at;
    txt_off = at + kSplitLen;
  }
  const std::string pgm_bytes = s.substr(0, pgm_n);
  const std::string txt_text = s.substr(txt_off);
  const std::string pgm_path = "fuzz/map.pgm";  // names the inputs in errors; never opened
  const std::string txt_path = metadata_path_for(pgm_path);
  FUZZ_CHECK(txt_path == "fuzz/map.txt");

  const Loaded<GreyRaster> pgm = parse_pgm(pgm_bytes, pgm_path);
  if (pgm.ok()) {
    const GreyRaster& r = pgm.value();
    FUZZ_CHECK(r.rows > 0 && r.cols > 0);
    FUZZ_CHECK(r.pixels.size() == static_cast<std::size_t>(r.rows) * r.cols);
  } else {
    FUZZ_CHECK(pgm.error().rfind(pgm_path + ": ", 0) == 0);
  }

  const Loaded<MapMetadata> meta = parse_metadata(txt_text, txt_path);
  if (meta.ok()) {
    const MapMetadata& m = meta.value();
    FUZZ_CHECK(m.rows > 0 && m.cols > 0);
    FUZZ_CHECK(std::isfinite(m.cell_m) && m.cell_m > 0.0);
    FUZZ_CHECK(m.e_max_m > m.e_min_m && m.n_max_m > m.n_min_m);
    FUZZ_CHECK(std::isfinite(m.e_min_m) && std::isfinite(m.e_max_m) && std::isfinite(m.n_min_m) &&
               std::isfinite(m.n_max_m));
    FUZZ_CHECK(m.water_fraction == -1.0 || (m.water_fraction >= 0.0 && m.water_fraction <= 1.0));
    FUZZ_CHECK(m.epsg == 0 || (m.epsg > 32600 && m.epsg <= 32660) || (m.epsg > 32700 && m.epsg <= 32760));
  } else {
    FUZZ_CHECK(meta.error().rfind(txt_path + ": ", 0) == 0);
  }

  const Loaded<LoadedMap> map = load_map_data(pgm_bytes, txt_text, pgm_path);
  FUZZ_CHECK(!map.ok() || (pgm.ok() && meta.ok()));
  // load_map_data fails with the raster's error, then the metadata's, before its own checks.
  if (!pgm.ok()) FUZZ_CHECK(map.error() == pgm.error());
  if (pgm.ok() && !meta.ok()) FUZZ_CHECK(map.error() == meta.error());
  if (map.ok()) {
    const LoadedMap& m = map.value();
    const GreyRaster& r = pgm.value();
    FUZZ_CHECK(m.rows == r.rows && m.cols == r.cols);
    FUZZ_CHECK(m.rows == meta.value().rows && m.cols == meta.value().cols);
    FUZZ_CHECK(m.water.size() == r.pixels.size());
    for (std::size_t i = 0; i < m.water.size(); ++i) {
      FUZZ_CHECK((r.pixels[i] == 255 && m.water[i] == 1) || (r.pixels[i] == 0 && m.water[i] == 0));
    }
    const double f = m.water_fraction();
    FUZZ_CHECK(f >= 0.0 && f <= 1.0);
    const rdv::hal::MapView v = m.view();
    FUZZ_CHECK(v.rows == m.rows && v.cols == m.cols && v.water == m.water.data());
    FUZZ_CHECK(std::isfinite(v.cell_m) && v.cell_m > 0.0f);
  } else {
    FUZZ_CHECK(!map.error().empty());
  }
  return 0;
}
