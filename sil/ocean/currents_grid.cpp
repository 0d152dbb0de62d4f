#include "sil/ocean/currents_grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "firmware/core/capacity.hpp"

namespace rdv::sil {
namespace {

constexpr int kMaxXY = static_cast<int>(cap::kCurrentMaxNodesXY);
constexpr int kMaxZ = static_cast<int>(cap::kCurrentMaxLayers);

std::string check_spec(const ForecastGridSpec& s) {
  if (s.nx < 2 || s.ny < 2 || s.nz < 1) return "grid needs nx, ny >= 2 and nz >= 1";
  if (s.nx > kMaxXY || s.ny > kMaxXY) return "nx, ny exceed cap::kCurrentMaxNodesXY (" + std::to_string(kMaxXY) + ")";
  if (s.nz > kMaxZ) return "nz exceeds cap::kCurrentMaxLayers (" + std::to_string(kMaxZ) + ")";
  if (!std::isfinite(s.spacing_xy_m) || s.spacing_xy_m <= 0.0) return "spacing_xy_m must be finite and > 0";
  if (!std::isfinite(s.spacing_z_m) || (s.nz > 1 && s.spacing_z_m <= 0.0)) return "spacing_z_m must be finite and > 0";
  if (!std::isfinite(s.origin_north_m) || !std::isfinite(s.origin_east_m) || !std::isfinite(s.origin_depth_m))
    return "origin must be finite";
  return "";
}

// Splits a CSV line at commas, trimming blanks.
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream ss(line);
  while (std::getline(ss, cur, ',')) {
    const auto a = cur.find_first_not_of(" \t\r"), b = cur.find_last_not_of(" \t\r");
    out.push_back(a == std::string::npos ? std::string() : cur.substr(a, b - a + 1));
  }
  return out;
}

bool to_double(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end != nullptr && *end == '\0';
}

bool to_int(const std::string& s, int& v) {
  double d;
  if (!to_double(s, d) || d != std::floor(d) || std::fabs(d) > 1e6) return false;
  v = static_cast<int>(d);
  return true;
}

}  // namespace

ForecastGridSpec default_forecast_grid(const VortexFieldParams& p, double spacing_m) {
  constexpr double kLegacyIntervals = 35.0;  // 36 nodes: the grid before the capacity was raised
  constexpr double kFinestM = 100.0;
  ForecastGridSpec s;
  const double side = std::max(p.north_size_m, p.east_size_m);
  const double finest = side / (kMaxXY - 1);
  s.spacing_xy_m = side / kLegacyIntervals;
  if (s.spacing_xy_m > kFinestM) s.spacing_xy_m = std::max(kFinestM, finest);
  if (spacing_m > 0.0) {
    if (spacing_m < finest * (1.0 - 1e-9))
      throw std::invalid_argument("currents.forecast_spacing_m: " + std::to_string(spacing_m) +
                                  " m is finer than the firmware's grid allows over this area (" +
                                  std::to_string(finest) + " m: cap::kCurrentMaxNodesXY = " + std::to_string(kMaxXY) +
                                  " nodes per axis)");
    s.spacing_xy_m = spacing_m;
  }
  s.nx = std::min(kMaxXY, static_cast<int>(std::ceil(p.north_size_m / s.spacing_xy_m - 1e-9)) + 1);
  s.ny = std::min(kMaxXY, static_cast<int>(std::ceil(p.east_size_m / s.spacing_xy_m - 1e-9)) + 1);
  s.nx = std::max(s.nx, 2);
  s.ny = std::max(s.ny, 2);
  if (p.layers == 0) {
    s.nz = 1;
    s.spacing_z_m = 1.0;
  } else {
    s.nz = std::min(kMaxZ, p.layers + 1);
    s.spacing_z_m = p.depth_m / (s.nz - 1);
  }
  s.origin_north_m = p.north_min_m;
  s.origin_east_m = p.east_min_m;
  s.origin_depth_m = 0.0;
  return s;
}

hal::CurrentForecastView ForecastGrid::view() const {
  hal::CurrentForecastView v;
  v.u_mps = u_mps.data();
  v.v_mps = v_mps.data();
  v.w_mps = w_mps.data();
  v.nx = static_cast<std::uint16_t>(spec.nx);
  v.ny = static_cast<std::uint16_t>(spec.ny);
  v.nz = static_cast<std::uint16_t>(spec.nz);
  v.spacing_xy_m = static_cast<float>(spec.spacing_xy_m);
  v.spacing_z_m = static_cast<float>(spec.spacing_z_m);
  v.origin_north_m = static_cast<float>(spec.origin_north_m);
  v.origin_east_m = static_cast<float>(spec.origin_east_m);
  v.origin_depth_m = static_cast<float>(spec.origin_depth_m);
  v.valid_at_us = valid_at_us;
  return v;
}

ForecastGrid sample_forecast(const LambVortexField& field, const ForecastGridSpec& spec) {
  const std::string bad = check_spec(spec);
  if (!bad.empty()) throw std::invalid_argument("sample_forecast: " + bad);
  ForecastGrid g;
  g.spec = spec;
  const std::size_t n = static_cast<std::size_t>(spec.nx) * spec.ny * spec.nz;
  g.u_mps.assign(n, 0.0f);
  g.v_mps.assign(n, 0.0f);
  g.w_mps.assign(n, 0.0f);
  g.valid_at_us = static_cast<hal::TimeUs>(std::llround(field.time_s() * 1e6));
  for (int k = 0; k < spec.nz; ++k) {
    for (int j = 0; j < spec.ny; ++j) {
      for (int i = 0; i < spec.nx; ++i) {
        const CurrentVelocity c =
            field.velocity(spec.origin_north_m + i * spec.spacing_xy_m, spec.origin_east_m + j * spec.spacing_xy_m,
                           spec.origin_depth_m + k * spec.spacing_z_m);
        const std::size_t q = g.index(i, j, k);
        g.u_mps[q] = static_cast<float>(c.u_mps);
        g.v_mps[q] = static_cast<float>(c.v_mps);
        g.w_mps[q] = static_cast<float>(c.w_mps);
      }
    }
  }
  return g;
}

bool load_forecast_csv(const std::string& path, ForecastGrid& out, std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = path + ": cannot open";
    return false;
  }
  auto fail = [&](int line, const std::string& what) {
    error = path + ":" + std::to_string(line) + ": " + what;
    return false;
  };
  // Meaningful lines in order: magic, header names, header values, node names, nodes.
  std::string line;
  int lineno = 0, stage = 0;
  std::vector<char> seen;
  std::size_t seen_count = 0;
  while (std::getline(in, line)) {
    ++lineno;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::vector<std::string> f = split(line);
    if (stage == 0) {
      if (f.size() != 2 || f[0] != "rdv-current-forecast") return fail(lineno, "expected 'rdv-current-forecast,1'");
      if (f[1] != "1") return fail(lineno, "unsupported format version '" + f[1] + "' (this build reads 1)");
      stage = 1;
    } else if (stage == 1) {
      const std::vector<std::string> want = {
          "nx",        "ny", "nz", "spacing_xy_m", "spacing_z_m", "origin_north_m", "origin_east_m", "origin_depth_m",
          "valid_at_s"};
      if (f != want)
        return fail(lineno,
                    "expected header "
                    "'nx,ny,nz,spacing_xy_m,spacing_z_m,origin_north_m,origin_east_m,origin_depth_m,valid_at_s'");
      stage = 2;
    } else if (stage == 2) {
      if (f.size() != 9) return fail(lineno, "expected 9 header values, got " + std::to_string(f.size()));
      ForecastGridSpec s;
      double valid_s;
      if (!to_int(f[0], s.nx) || !to_int(f[1], s.ny) || !to_int(f[2], s.nz))
        return fail(lineno, "nx, ny, nz must be integers");
      if (!to_double(f[3], s.spacing_xy_m) || !to_double(f[4], s.spacing_z_m) || !to_double(f[5], s.origin_north_m) ||
          !to_double(f[6], s.origin_east_m) || !to_double(f[7], s.origin_depth_m) || !to_double(f[8], valid_s))
        return fail(lineno, "header values must be numbers");
      const std::string bad = check_spec(s);
      if (!bad.empty()) return fail(lineno, bad);
      if (!std::isfinite(valid_s) || valid_s < 0.0) return fail(lineno, "valid_at_s must be finite and >= 0");
      out = ForecastGrid{};
      out.spec = s;
      out.valid_at_us = static_cast<hal::TimeUs>(std::llround(valid_s * 1e6));
      const std::size_t n = static_cast<std::size_t>(s.nx) * s.ny * s.nz;
      out.u_mps.assign(n, 0.0f);
      out.v_mps.assign(n, 0.0f);
      out.w_mps.assign(n, 0.0f);
      seen.assign(n, 0);
      stage = 3;
    } else if (stage == 3) {
      if (f != std::vector<std::string>{"i", "j", "k", "u_mps", "v_mps", "w_mps"})
        return fail(lineno, "expected node header 'i,j,k,u_mps,v_mps,w_mps'");
      stage = 4;
    } else {
      if (f.size() != 6)
        return fail(lineno, "expected 6 fields 'i,j,k,u_mps,v_mps,w_mps', got " + std::to_string(f.size()));
      int i, j, k;
      double u, v, w;
      if (!to_int(f[0], i) || !to_int(f[1], j) || !to_int(f[2], k)) return fail(lineno, "i, j, k must be integers");
      if (i < 0 || i >= out.spec.nx || j < 0 || j >= out.spec.ny || k < 0 || k >= out.spec.nz)
        return fail(lineno, "node index outside the grid");
      if (!to_double(f[3], u) || !to_double(f[4], v) || !to_double(f[5], w))
        return fail(lineno, "velocities must be numbers");
      if (!std::isfinite(u) || !std::isfinite(v) || !std::isfinite(w)) return fail(lineno, "velocity not finite");
      const std::size_t q = out.index(i, j, k);
      if (seen[q]) return fail(lineno, "node (" + f[0] + "," + f[1] + "," + f[2] + ") given twice");
      seen[q] = 1;
      ++seen_count;
      out.u_mps[q] = static_cast<float>(u);
      out.v_mps[q] = static_cast<float>(v);
      out.w_mps[q] = static_cast<float>(w);
    }
  }
  if (stage < 4) return fail(lineno, "file ends before the node table");
  if (seen_count != seen.size())
    return fail(lineno,
                std::to_string(seen.size() - seen_count) + " of " + std::to_string(seen.size()) + " nodes missing");
  return true;
}

bool write_forecast_csv(const std::string& path, const ForecastGrid& g, std::string& error) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) {
    error = path + ": cannot open for writing";
    return false;
  }
  const ForecastGridSpec& s = g.spec;
  std::fprintf(f, "# gridded current forecast (docs/ocean-currents.md); u north, v east, w down\n");
  std::fprintf(f, "rdv-current-forecast,1\n");
  std::fprintf(f, "nx,ny,nz,spacing_xy_m,spacing_z_m,origin_north_m,origin_east_m,origin_depth_m,valid_at_s\n");
  std::fprintf(f, "%d,%d,%d,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", s.nx, s.ny, s.nz, s.spacing_xy_m, s.spacing_z_m,
               s.origin_north_m, s.origin_east_m, s.origin_depth_m, static_cast<double>(g.valid_at_us) * 1e-6);
  std::fprintf(f, "i,j,k,u_mps,v_mps,w_mps\n");
  for (int k = 0; k < s.nz; ++k)
    for (int j = 0; j < s.ny; ++j)
      for (int i = 0; i < s.nx; ++i) {
        const std::size_t q = g.index(i, j, k);
        std::fprintf(f, "%d,%d,%d,%.9g,%.9g,%.9g\n", i, j, k, static_cast<double>(g.u_mps[q]),
                     static_cast<double>(g.v_mps[q]), static_cast<double>(g.w_mps[q]));
      }
  const bool ok = std::fflush(f) == 0 && std::ferror(f) == 0;
  std::fclose(f);
  if (!ok) error = path + ": write failed";
  return ok;
}

}  // namespace rdv::sil
