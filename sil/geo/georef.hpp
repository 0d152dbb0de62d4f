// sil/geo/georef.hpp — geo-reference of a map's local NED frame: local (north, east) -> UTM of
// the map's zone -> WGS84 longitude/latitude, and back, through PROJ (never by hand).
// Host-only. Owns one PROJ context and transform; never throws, every failure is a message.
#pragma once
#include <cstdint>
#include <memory>
#include <string>

#include "hal/types.hpp"

// PROJ's opaque handles (proj.h), declared here so users of this header need not include proj.h.
struct pj_ctx;
struct PJconsts;

namespace rdv::sil::geo {

struct LonLat {
  double lon_deg = 0.0;  // WGS84 longitude, east positive
  double lat_deg = 0.0;  // WGS84 latitude, north positive
};

struct Utm {
  double easting_m = 0.0;
  double northing_m = 0.0;
};

// EPSG code of WGS84 / UTM zone |zone|: 32600 + zone for the north (zone > 0), 32700 + |zone|
// for the south (zone < 0). Returns 0 for zone 0 (a local grid) or |zone| > 60.
int utm_epsg(std::int16_t utm_zone);

// The map's frame: local origin = the raster's south-west corner at UTM (easting0, northing0),
// x north and y east in UTM grid metres, so easting = easting0 + east, northing = northing0 +
// north (the grid is axis-aligned with UTM, sil/data/README.md).
//
// One object per thread: PROJ's transform objects keep per-call state, so a MapGeoref must not
// be shared between threads (a campaign worker makes its own).
class MapGeoref {
 public:
  MapGeoref() = default;  // not open: every conversion fails with a message
  ~MapGeoref();
  MapGeoref(const MapGeoref&) = delete;
  MapGeoref& operator=(const MapGeoref&) = delete;
  MapGeoref(MapGeoref&& other) noexcept;
  MapGeoref& operator=(MapGeoref&& other) noexcept;

  // Creates the transform EPSG:326zz/327zz -> EPSG:4326, normalised to (lon, lat) order.
  // Fails (false, `error` says why) for zone 0 (a local grid has no geo-reference), |zone| > 60,
  // a non-finite origin, or a PROJ failure (e.g. its database proj.db missing).
  bool open(std::int16_t utm_zone, double utm_easting0_m, double utm_northing0_m, std::string& error);
  bool open(const hal::MapView& map, std::string& error) {
    return open(map.utm_zone, map.utm_easting0_m, map.utm_northing0_m, error);
  }

  bool is_open() const { return pj_ != nullptr; }
  std::int16_t utm_zone() const { return zone_; }
  int epsg() const { return utm_epsg(zone_); }
  double utm_easting0_m() const { return e0_m_; }
  double utm_northing0_m() const { return n0_m_; }
  // "EPSG:32632" etc.
  std::string utm_crs() const;

  // Local frame <-> UTM: pure offsets (no PROJ). Non-finite input is rejected by the callers
  // below, these never fail.
  Utm ned_to_utm(double north_m, double east_m) const { return {e0_m_ + east_m, n0_m_ + north_m}; }

  // UTM (this map's zone) -> WGS84 and back through PROJ. False with a message for non-finite
  // input, a closed object, or a PROJ error (point outside the projection's domain).
  bool utm_to_lonlat(const Utm& utm, LonLat& out, std::string& error) const;
  bool lonlat_to_utm(const LonLat& ll, Utm& out, std::string& error) const;

  // Local NED (north, east) -> WGS84 and back.
  bool ned_to_lonlat(double north_m, double east_m, LonLat& out, std::string& error) const;
  bool lonlat_to_ned(const LonLat& ll, double& north_m, double& east_m, std::string& error) const;

 private:
  bool transform(int direction, double a, double b, double& x, double& y, std::string& error) const;
  void release();

  // PROJ's last log message (its reason for a failure), kept at a stable address for the
  // context's logger callback.
  std::unique_ptr<std::string> log_;
  pj_ctx* ctx_ = nullptr;
  PJconsts* pj_ = nullptr;
  std::int16_t zone_ = 0;
  double e0_m_ = 0.0;
  double n0_m_ = 0.0;
};

}  // namespace rdv::sil::geo
