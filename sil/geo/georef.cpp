// sil/geo/georef.cpp — local NED <-> UTM <-> WGS84 through PROJ's C API.
#include "sil/geo/georef.hpp"

#include <proj.h>

#include <cmath>
#include <cstdio>
#include <utility>

namespace rdv::sil::geo {

namespace {

// PROJ reports why an operation failed through its logger; keep the last message so that the
// error we return names the cause (e.g. "cannot find proj.db") instead of printing to stderr.
void keep_last_log(void* app_data, int level, const char* msg) {
  if (app_data == nullptr || msg == nullptr || level > PJ_LOG_ERROR) return;
  *static_cast<std::string*>(app_data) = msg;
}

std::string fmt(const char* f, double a, double b) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}

}  // namespace

int utm_epsg(std::int16_t utm_zone) {
  if (utm_zone >= 1 && utm_zone <= 60) return 32600 + utm_zone;
  if (utm_zone <= -1 && utm_zone >= -60) return 32700 - utm_zone;
  return 0;
}

MapGeoref::~MapGeoref() { release(); }

MapGeoref::MapGeoref(MapGeoref&& other) noexcept { *this = std::move(other); }

MapGeoref& MapGeoref::operator=(MapGeoref&& other) noexcept {
  if (this != &other) {
    release();
    log_ = std::move(other.log_);
    ctx_ = std::exchange(other.ctx_, nullptr);
    pj_ = std::exchange(other.pj_, nullptr);
    zone_ = std::exchange(other.zone_, 0);
    e0_m_ = std::exchange(other.e0_m_, 0.0);
    n0_m_ = std::exchange(other.n0_m_, 0.0);
  }
  return *this;
}

void MapGeoref::release() {
  if (pj_ != nullptr) proj_destroy(pj_);
  if (ctx_ != nullptr) proj_context_destroy(ctx_);
  pj_ = nullptr;
  ctx_ = nullptr;
}

std::string MapGeoref::utm_crs() const {
  const int code = epsg();
  return code == 0 ? std::string() : "EPSG:" + std::to_string(code);
}

bool MapGeoref::open(std::int16_t utm_zone, double utm_easting0_m, double utm_northing0_m, std::string& error) {
  release();
  zone_ = 0;
  const int code = utm_epsg(utm_zone);
  if (code == 0) {
    error = utm_zone == 0 ? "map has a local grid (utm_zone 0): no geo-reference to export with"
                          : "UTM zone " + std::to_string(utm_zone) + " out of range (1..60, negative = south)";
    return false;
  }
  if (!std::isfinite(utm_easting0_m) || !std::isfinite(utm_northing0_m)) {
    error = "map origin not finite: " + fmt("E %g N %g", utm_easting0_m, utm_northing0_m);
    return false;
  }
  if (!log_) log_ = std::make_unique<std::string>();
  log_->clear();
  ctx_ = proj_context_create();
  if (ctx_ == nullptr) {
    error = "proj_context_create failed";
    return false;
  }
  proj_log_func(ctx_, log_.get(), keep_last_log);
  const std::string src = "EPSG:" + std::to_string(code);
  PJ* raw = proj_create_crs_to_crs(ctx_, src.c_str(), "EPSG:4326", nullptr);
  if (raw == nullptr) {
    error = "PROJ cannot create " + src +
            " -> EPSG:4326: " + (log_->empty() ? proj_context_errno_string(ctx_, proj_context_errno(ctx_)) : *log_);
    release();
    return false;
  }
  // EPSG:4326 is (lat, lon) by its definition; GeoJSON wants (lon, lat).
  PJ* norm = proj_normalize_for_visualization(ctx_, raw);
  proj_destroy(raw);
  if (norm == nullptr) {
    error = "PROJ cannot normalise " + src + " -> EPSG:4326 to lon/lat order: " + *log_;
    release();
    return false;
  }
  pj_ = norm;
  zone_ = utm_zone;
  e0_m_ = utm_easting0_m;
  n0_m_ = utm_northing0_m;
  return true;
}

bool MapGeoref::transform(int direction, double a, double b, double& x, double& y, std::string& error) const {
  if (pj_ == nullptr) {
    error = "geo-reference not open";
    return false;
  }
  if (!std::isfinite(a) || !std::isfinite(b)) {
    error = "non-finite coordinate " + fmt("(%g, %g)", a, b);
    return false;
  }
  log_->clear();
  proj_errno_reset(pj_);
  const PJ_COORD in = proj_coord(a, b, 0.0, 0.0);
  const PJ_COORD out = proj_trans(pj_, direction == 1 ? PJ_FWD : PJ_INV, in);
  const int err = proj_errno(pj_);
  if (err != 0 || !std::isfinite(out.xy.x) || !std::isfinite(out.xy.y)) {
    error = std::string(direction == 1 ? utm_crs() + " -> EPSG:4326" : "EPSG:4326 -> " + utm_crs()) + " failed at " +
            fmt("(%.3f, %.3f): ", a, b) + (err != 0 ? proj_context_errno_string(ctx_, err) : "no result") +
            (log_->empty() ? "" : " (" + *log_ + ")");
    proj_errno_reset(pj_);
    return false;
  }
  x = out.xy.x;
  y = out.xy.y;
  return true;
}

bool MapGeoref::utm_to_lonlat(const Utm& utm, LonLat& out, std::string& error) const {
  return transform(1, utm.easting_m, utm.northing_m, out.lon_deg, out.lat_deg, error);
}

bool MapGeoref::lonlat_to_utm(const LonLat& ll, Utm& out, std::string& error) const {
  return transform(-1, ll.lon_deg, ll.lat_deg, out.easting_m, out.northing_m, error);
}

bool MapGeoref::ned_to_lonlat(double north_m, double east_m, LonLat& out, std::string& error) const {
  if (!std::isfinite(north_m) || !std::isfinite(east_m)) {
    error = "non-finite local position " + fmt("(north %g, east %g)", north_m, east_m);
    return false;
  }
  return utm_to_lonlat(ned_to_utm(north_m, east_m), out, error);
}

bool MapGeoref::lonlat_to_ned(const LonLat& ll, double& north_m, double& east_m, std::string& error) const {
  Utm utm;
  if (!lonlat_to_utm(ll, utm, error)) return false;
  north_m = utm.northing_m - n0_m_;
  east_m = utm.easting_m - e0_m_;
  return true;
}

}  // namespace rdv::sil::geo
