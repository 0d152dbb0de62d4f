// sil/maps/map_loader.cpp — PGM + metadata reader/writer for the coastline masks.
#include "sil/maps/map_loader.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

#include "sil/common/format.hpp"

namespace rdv::sil::maps {
namespace {

std::string fail_msg(const std::string& path, const std::string& what) { return path + ": " + what; }

bool read_file(const std::string& path, std::string& out, std::string& err) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    err = fail_msg(path, std::string("cannot open (") + std::strerror(errno) + ")");
    return false;
  }
  out.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (in.bad()) {
    err = fail_msg(path, "read error");
    return false;
  }
  return true;
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }

// Next PGM header token (skipping whitespace and '#' comments to end of line).
bool next_token(const std::string& s, std::size_t& pos, std::string& tok) {
  for (;;) {
    while (pos < s.size() && is_space(s[pos])) ++pos;
    if (pos < s.size() && s[pos] == '#') {
      while (pos < s.size() && s[pos] != '\n' && s[pos] != '\r') ++pos;
      continue;
    }
    break;
  }
  const std::size_t start = pos;
  while (pos < s.size() && !is_space(s[pos]) && s[pos] != '#') ++pos;
  tok = s.substr(start, pos - start);
  return !tok.empty();
}

// Parses a non-negative decimal integer made only of digits, up to `max`.
bool parse_uint(const std::string& tok, unsigned long max, unsigned long& out) {
  if (tok.empty() || tok.size() > 9) return false;
  for (char c : tok)
    if (c < '0' || c > '9') return false;
  out = std::strtoul(tok.c_str(), nullptr, 10);
  return out <= max;
}

// Parses a finite floating-point number occupying the whole string.
bool parse_double(const std::string& tok, double& out) {
  if (tok.empty()) return false;
  char* end = nullptr;
  errno = 0;
  out = std::strtod(tok.c_str(), &end);
  return errno == 0 && end == tok.c_str() + tok.size() && std::isfinite(out);
}

std::string trim(const std::string& s) {
  std::size_t a = 0, b = s.size();
  while (a < b && is_space(s[a])) ++a;
  while (b > a && is_space(s[b - 1])) --b;
  return s.substr(a, b - a);
}

std::string printable(const std::string& s) {
  std::string o;
  for (unsigned char c : s.substr(0, 16)) {
    if (c >= 32 && c < 127) {
      o += static_cast<char>(c);
    } else {
      char b[8];
      std::snprintf(b, sizeof b, "\\x%02x", c);
      o += b;
    }
  }
  return o;
}

// Whitespace-separated words of s.
std::vector<std::string> words(const std::string& s) {
  std::vector<std::string> w;
  std::istringstream in(s);
  for (std::string t; in >> t;) w.push_back(t);
  return w;
}

// Splits at the first `sep`; false if absent.
bool split_first(const std::string& s, char sep, std::string& a, std::string& b) {
  const std::size_t i = s.find(sep);
  if (i == std::string::npos) return false;
  a = trim(s.substr(0, i));
  b = trim(s.substr(i + 1));
  return true;
}

// "<cols> x <rows> pixels, <cell> m/pixel[, ...]" -> the three tokens.
bool match_size(const std::string& v, std::string& cols, std::string& rows, std::string& cell) {
  std::string a, rest;
  if (!split_first(v, ',', a, rest)) return false;
  const auto w = words(a);
  if (w.size() != 4 || w[1] != "x" || w[3] != "pixels") return false;
  std::string b, ignored;
  if (!split_first(rest, ',', b, ignored)) b = rest;
  const auto u = words(b);
  if (u.size() != 2 || u[1] != "m/pixel") return false;
  cols = w[0];
  rows = w[2];
  cell = u[0];
  return true;
}

// "WGS84 UTM, <digits>[;...]" -> the digits.
bool match_utm(const std::string& v, std::string& epsg) {
  std::string a, rest;
  if (!split_first(v, ',', a, rest)) return false;
  const auto w = words(a);
  if (w.size() != 2 || w[0] != "WGS84" || w[1] != "UTM") return false;
  std::size_t n = 0;
  while (n < rest.size() && rest[n] >= '0' && rest[n] <= '9') ++n;
  if (n == 0 || (n < rest.size() && rest[n] != ';' && !is_space(rest[n]))) return false;
  epsg = rest.substr(0, n);
  return true;
}

// "E <a> .. <b>, N <c> .. <d>" -> the four tokens.
bool match_extent(const std::string& v, std::string out[4]) {
  std::string e, n;
  if (!split_first(v, ',', e, n)) return false;
  const auto we = words(e), wn = words(n);
  if (we.size() != 4 || we[0] != "E" || we[2] != ".." || wn.size() != 4 || wn[0] != "N" || wn[2] != "..") return false;
  out[0] = we[1];
  out[1] = we[3];
  out[2] = wn[1];
  out[3] = wn[3];
  return true;
}

}  // namespace

Loaded<GreyRaster> read_pgm(const std::string& path) {
  std::string data, err;
  if (!read_file(path, data, err)) return Loaded<GreyRaster>::failure(err);
  return parse_pgm(data, path);
}

Loaded<GreyRaster> parse_pgm(const std::string& data, const std::string& path) {
  using R = Loaded<GreyRaster>;
  if (data.size() < 2 || data[0] != 'P' || data[1] != '5') {
    return R::failure(fail_msg(path, "bad magic '" + printable(data.substr(0, 2)) + "' (expected binary PGM 'P5')"));
  }
  std::size_t pos = 2;
  if (pos < data.size() && !is_space(data[pos]) && data[pos] != '#') {
    return R::failure(
        fail_msg(path, "bad magic '" + printable(data.substr(0, 3)) + "' (expected 'P5' then whitespace)"));
  }
  std::string tw, th, tm;
  if (!next_token(data, pos, tw) || !next_token(data, pos, th) || !next_token(data, pos, tm)) {
    return R::failure(fail_msg(path, "truncated header (expected width, height and maxval after 'P5')"));
  }
  unsigned long w = 0, h = 0, maxval = 0;
  if (!parse_uint(tw, 65535, w) || w == 0)
    return R::failure(fail_msg(path, "bad width '" + printable(tw) + "' in header"));
  if (!parse_uint(th, 65535, h) || h == 0)
    return R::failure(fail_msg(path, "bad height '" + printable(th) + "' in header"));
  if (!parse_uint(tm, 65535, maxval) || maxval == 0) {
    return R::failure(fail_msg(path, "bad maxval '" + printable(tm) + "' in header"));
  }
  if (maxval != 255) {
    return R::failure(fail_msg(path, "maxval " + std::to_string(maxval) + " not supported (masks use maxval 255)"));
  }
  if (pos >= data.size() || !is_space(data[pos])) {
    return R::failure(fail_msg(path, "truncated raster: header ends without the whitespace byte before the pixels"));
  }
  ++pos;  // exactly one whitespace byte separates the header from the raster
  const std::size_t need = static_cast<std::size_t>(w) * h;
  const std::size_t have = data.size() - pos;
  if (have < need) {
    return R::failure(fail_msg(path, "truncated raster: " + std::to_string(have) + " bytes, expected " +
                                         std::to_string(w) + " x " + std::to_string(h) + " = " + std::to_string(need)));
  }
  if (have > need) {
    return R::failure(fail_msg(path, std::to_string(have - need) + " unexpected bytes after the " + std::to_string(w) +
                                         " x " + std::to_string(h) + " raster"));
  }
  GreyRaster r;
  r.cols = static_cast<std::uint16_t>(w);
  r.rows = static_cast<std::uint16_t>(h);
  r.pixels.assign(data.begin() + static_cast<std::ptrdiff_t>(pos), data.end());
  return R::success(std::move(r));
}

std::string write_pgm(const std::string& path, const GreyRaster& raster, const std::string& comment) {
  if (raster.pixels.size() != static_cast<std::size_t>(raster.rows) * raster.cols || raster.rows == 0 ||
      raster.cols == 0) {
    return fail_msg(path, "raster size does not match its pixel count");
  }
  std::ofstream out(path, std::ios::binary);
  if (!out) return fail_msg(path, std::string("cannot create (") + std::strerror(errno) + ")");
  out << "P5\n";
  if (!comment.empty()) {
    std::string c = comment;
    for (char& ch : c)
      if (ch == '\n' || ch == '\r') ch = ' ';
    out << "# " << c << '\n';
  }
  out << raster.cols << ' ' << raster.rows << "\n255\n";
  out.write(reinterpret_cast<const char*>(raster.pixels.data()), static_cast<std::streamsize>(raster.pixels.size()));
  out.close();
  if (!out) return fail_msg(path, "write error");
  return {};
}

Loaded<MapMetadata> read_metadata(const std::string& path) {
  std::string data, err;
  if (!read_file(path, data, err)) return Loaded<MapMetadata>::failure(err);
  return parse_metadata(data, path);
}

Loaded<MapMetadata> parse_metadata(const std::string& data, const std::string& path) {
  using R = Loaded<MapMetadata>;
  MapMetadata m;
  bool have_size = false, have_proj = false, have_extent = false;
  std::istringstream in(data);
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (trim(line).empty()) continue;
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos) {  // a free-text note (e.g. "corner lon/lat NW ..."): kept
      m.extra.emplace_back(trim(line), std::string());
      continue;
    }
    const std::string key = trim(line.substr(0, colon));
    const std::string value = trim(line.substr(colon + 1));
    const std::string where = "line " + std::to_string(lineno) + " (" + key + "): ";
    std::string g[4];
    if (key == "name") {
      m.name = value;
    } else if (key == "size") {
      if (!match_size(value, g[0], g[1], g[2])) {
        return R::failure(
            fail_msg(path, where + "expected '<cols> x <rows> pixels, <cell> m/pixel', got '" + value + "'"));
      }
      unsigned long c = 0, r = 0;
      if (!parse_uint(g[0], 65535, c) || !parse_uint(g[1], 65535, r) || c == 0 || r == 0) {
        return R::failure(fail_msg(path, where + "bad pixel count in '" + value + "'"));
      }
      if (!parse_double(g[2], m.cell_m) || !(m.cell_m > 0.0)) {
        return R::failure(fail_msg(path, where + "bad number '" + g[2] + "' for the cell size (m/pixel)"));
      }
      m.cols = static_cast<std::uint16_t>(c);
      m.rows = static_cast<std::uint16_t>(r);
      have_size = true;
    } else if (key == "projection") {
      if (value == "local" || value.rfind("local ", 0) == 0 || value.rfind("local;", 0) == 0) {
        m.epsg = 0;
        m.utm_zone = 0;
      } else {
        if (!match_utm(value, g[0])) {
          return R::failure(fail_msg(path, where + "expected 'WGS84 UTM, <EPSG>' or 'local', got '" + value + "'"));
        }
        unsigned long epsg = 0;
        if (!parse_uint(g[0], 99999, epsg) || !((epsg > 32600 && epsg <= 32660) || (epsg > 32700 && epsg <= 32760))) {
          return R::failure(
              fail_msg(path, where + "EPSG '" + g[0] + "' is not a WGS84 UTM zone (32601-32660, 32701-32760)"));
        }
        m.epsg = static_cast<int>(epsg);
        const int zone = static_cast<int>(epsg % 100);
        m.utm_zone = static_cast<std::int16_t>(epsg < 32700 ? zone : -zone);
      }
      have_proj = true;
    } else if (key == "UTM extent (outer pixel edges)") {
      if (!match_extent(value, g)) {
        return R::failure(fail_msg(path, where + "expected 'E <min> .. <max>, N <min> .. <max>', got '" + value + "'"));
      }
      double* dst[4] = {&m.e_min_m, &m.e_max_m, &m.n_min_m, &m.n_max_m};
      for (int i = 0; i < 4; ++i) {
        if (!parse_double(g[i], *dst[i])) {
          return R::failure(fail_msg(path, where + "bad number '" + g[i] + "'"));
        }
      }
      if (!(m.e_max_m > m.e_min_m) || !(m.n_max_m > m.n_min_m)) {
        return R::failure(fail_msg(path, where + "empty or reversed extent '" + value + "'"));
      }
      have_extent = true;
    } else if (key == "water fraction") {
      double f = 0.0;
      if (!parse_double(value, f) || f < 0.0 || f > 1.0) {
        return R::failure(fail_msg(path, where + "bad number '" + value + "' (expected 0..1)"));
      }
      m.water_fraction = f;
    } else {
      m.extra.emplace_back(key, value);
    }
  }
  if (!have_size) return R::failure(fail_msg(path, "missing field 'size'"));
  if (!have_proj) return R::failure(fail_msg(path, "missing field 'projection'"));
  if (!have_extent) return R::failure(fail_msg(path, "missing field 'UTM extent (outer pixel edges)'"));
  const double tol = 0.01 * m.cell_m;
  const double we = m.cols * m.cell_m, wn = m.rows * m.cell_m;
  if (std::fabs((m.e_max_m - m.e_min_m) - we) > tol || std::fabs((m.n_max_m - m.n_min_m) - wn) > tol) {
    return R::failure(fail_msg(path, "extent " + fixed(m.e_max_m - m.e_min_m, 1) + " m x " +
                                         fixed(m.n_max_m - m.n_min_m, 1) + " m (E x N) does not match size " +
                                         std::to_string(m.cols) + " x " + std::to_string(m.rows) + " pixels at " +
                                         fixed(m.cell_m, 3) + " m/pixel"));
  }
  return R::success(std::move(m));
}

std::string write_metadata(const std::string& path, const MapMetadata& m) {
  std::ofstream out(path);
  if (!out) return fail_msg(path, std::string("cannot create (") + std::strerror(errno) + ")");
  if (!m.name.empty()) out << "name: " << m.name << '\n';
  out << "size: " << m.cols << " x " << m.rows << " pixels, " << fixed(m.cell_m, 3) << " m/pixel\n";
  if (m.epsg == 0) {
    out << "projection: local\n";
  } else {
    out << "projection: WGS84 UTM, " << m.epsg << '\n';
  }
  out << "UTM extent (outer pixel edges): E " << fixed(m.e_min_m, 1) << " .. " << fixed(m.e_max_m, 1) << ", N "
      << fixed(m.n_min_m, 1) << " .. " << fixed(m.n_max_m, 1) << '\n';
  if (m.water_fraction >= 0.0) out << "water fraction: " << fixed(m.water_fraction, 3) << '\n';
  for (const auto& [k, v] : m.extra) out << k << (v.empty() ? "" : ": " + v) << '\n';
  out.close();
  if (!out) return fail_msg(path, "write error");
  return {};
}

double LoadedMap::water_fraction() const {
  if (water.empty()) return 0.0;
  std::size_t n = 0;
  for (auto w : water) n += w != 0;
  return static_cast<double>(n) / static_cast<double>(water.size());
}

hal::MapView LoadedMap::view() const {
  hal::MapView v;
  v.water = water.data();
  v.rows = rows;
  v.cols = cols;
  v.cell_m = static_cast<float>(cell_m);
  v.origin_north_m = rows * cell_m;  // top edge; the south-west corner is the local origin
  v.origin_east_m = 0.0;
  v.utm_easting0_m = meta.e_min_m;
  v.utm_northing0_m = meta.n_min_m;
  v.utm_zone = meta.utm_zone;
  return v;
}

std::string metadata_path_for(const std::string& pgm_path) {
  const std::size_t slash = pgm_path.find_last_of('/');
  const std::size_t dot = pgm_path.find_last_of('.');
  if (dot != std::string::npos && (slash == std::string::npos || dot > slash)) return pgm_path.substr(0, dot) + ".txt";
  return pgm_path + ".txt";
}

namespace {

// The checks and conversion shared by load_map and load_map_data, once both files are parsed.
Loaded<LoadedMap> assemble_map(const Loaded<GreyRaster>& pgm, const Loaded<MapMetadata>& meta,
                               const std::string& pgm_path, const std::string& txt) {
  using R = Loaded<LoadedMap>;
  const GreyRaster& r = pgm.value();
  const MapMetadata& m = meta.value();
  if (r.cols != m.cols || r.rows != m.rows) {
    return R::failure(fail_msg(pgm_path, "size mismatch: raster is " + std::to_string(r.cols) + " x " +
                                             std::to_string(r.rows) + " pixels but " + txt + " says " +
                                             std::to_string(m.cols) + " x " + std::to_string(m.rows)));
  }
  LoadedMap out;
  out.pgm_path = pgm_path;
  out.txt_path = txt;
  out.meta = m;
  out.rows = r.rows;
  out.cols = r.cols;
  out.cell_m = m.cell_m;
  out.water.resize(r.pixels.size());
  for (std::size_t i = 0; i < r.pixels.size(); ++i) {
    const std::uint8_t p = r.pixels[i];
    if (p != 0 && p != 255) {
      return R::failure(fail_msg(pgm_path, "pixel value " + std::to_string(p) + " at row " +
                                               std::to_string(i / r.cols) + ", column " + std::to_string(i % r.cols) +
                                               " (a mask holds only 0 = land and 255 = water)"));
    }
    out.water[i] = p == 255 ? 1u : 0u;
  }
  return R::success(std::move(out));
}

}  // namespace

Loaded<LoadedMap> load_map(const std::string& pgm_path) {
  using R = Loaded<LoadedMap>;
  auto pgm = read_pgm(pgm_path);
  if (!pgm.ok()) return R::failure(pgm.error());
  const std::string txt = metadata_path_for(pgm_path);
  auto meta = read_metadata(txt);
  if (!meta.ok()) return R::failure(meta.error());
  return assemble_map(pgm, meta, pgm_path, txt);
}

Loaded<LoadedMap> load_map_data(const std::string& pgm_bytes, const std::string& txt_text,
                                const std::string& pgm_path) {
  using R = Loaded<LoadedMap>;
  auto pgm = parse_pgm(pgm_bytes, pgm_path);
  if (!pgm.ok()) return R::failure(pgm.error());
  const std::string txt = metadata_path_for(pgm_path);
  auto meta = parse_metadata(txt_text, txt);
  if (!meta.ok()) return R::failure(meta.error());
  return assemble_map(pgm, meta, pgm_path, txt);
}

std::string default_data_dir() {
  if (const char* env = std::getenv("RDV_DATA_DIR"); env != nullptr && *env != '\0') return env;
#ifdef RDV_SOURCE_DIR
  return std::string(RDV_SOURCE_DIR) + "/sil/data";
#else
  return "sil/data";
#endif
}

std::string default_map_path() { return default_data_dir() + "/maps/no_oygarden_skerries.pgm"; }

}  // namespace rdv::sil::maps
