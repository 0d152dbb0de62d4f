// sil/maps/map_import.cpp — coastline (OGR polygons or a GDAL raster mask) -> coast mask on a
// UTM grid, through GDAL's C++ API; PROJ does every coordinate transform (via OGR).
#include "sil/maps/map_import.hpp"

#include <gdal_alg.h>
#include <gdal_priv.h>
#include <ogr_geometry.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <mutex>

#include "firmware/core/capacity.hpp"

namespace rdv::sil::maps {
namespace {

using R = Loaded<ImportedMap>;

// GDAL reports failures through its error handler (by default to stderr); this keeps the last
// message of one operation so that our error can name GDAL's reason instead.
class GdalErrors {
 public:
  GdalErrors() : pusher_(&GdalErrors::keep, this) {}
  std::string reason() const { return last_.empty() ? std::string() : " (GDAL: " + last_ + ")"; }

 private:
  static void CPL_STDCALL keep(CPLErr level, CPLErrorNum, const char* msg) {
    auto* self = static_cast<GdalErrors*>(CPLGetErrorHandlerUserData());
    if (self != nullptr && msg != nullptr && level >= CE_Failure) self->last_ = msg;
  }
  CPLErrorHandlerPusher pusher_;
  std::string last_;
};

void register_gdal() {
  static std::once_flag once;
  std::call_once(once, [] { GDALAllRegister(); });
}

std::string fmt(const char* f, double a) {
  char b[64];
  std::snprintf(b, sizeof b, f, a);
  return b;
}

std::string base_name(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

struct CtDeleter {
  void operator()(OGRCoordinateTransformation* ct) const { OGRCoordinateTransformation::DestroyCT(ct); }
};
using Ct = std::unique_ptr<OGRCoordinateTransformation, CtDeleter>;

// Data in the GIS formats we read store x = easting / longitude, whatever the CRS's axis order.
bool srs_from(const std::string& text, OGRSpatialReference& srs) {
  srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  return srs.SetFromUserInput(text.c_str()) == OGRERR_NONE;
}

Ct make_ct(const OGRSpatialReference& from, const OGRSpatialReference& to) {
  return Ct(OGRCreateCoordinateTransformation(&from, &to));
}

std::string crs_name(const OGRSpatialReference& srs) {
  const char* auth = srs.GetAuthorityName(nullptr);
  const char* code = srs.GetAuthorityCode(nullptr);
  if (auth != nullptr && code != nullptr) return std::string(auth) + ":" + code;
  const char* name = srs.GetName();
  return name != nullptr ? std::string(name) : std::string("a CRS without a name");
}

// The UTM grid of the window: outer cell edges, cell size, zone; row 0 north.
struct Grid {
  int epsg = 0;
  std::uint16_t cols = 0, rows = 0;
  double cell_m = 0.0;
  double e_min = 0.0, n_min = 0.0;
  double centre_e = 0.0, centre_n = 0.0;
  double centre_lon = 0.0, centre_lat = 0.0;
  OGRSpatialReference utm;
  double e_max() const { return e_min + cols * cell_m; }
  double n_max() const { return n_min + rows * cell_m; }
  double cell_e(int c) const { return e_min + (c + 0.5) * cell_m; }
  double cell_n(int r) const { return n_max() - (r + 0.5) * cell_m; }
};

bool is_utm_epsg(int epsg) { return (epsg > 32600 && epsg <= 32660) || (epsg > 32700 && epsg <= 32760); }

// Cells along one side: the size must be a whole number of cells.
bool cells_along(double size_m, double cell_m, const char* what, long& n, std::string& err) {
  const double k = size_m / cell_m;
  n = std::lround(k);
  if (!(std::fabs(k - static_cast<double>(n)) <= 1e-6 * std::max(1.0, k)) || n < 1) {
    err = std::string("window: the ") + what + " " + fmt("%g m", size_m) + " is not a whole number of " +
          fmt("%g m", cell_m) + " cells";
    return false;
  }
  return true;
}

bool check_capacity(long cols, long rows, double cell_m, std::string& err) {
  const long cells = cols * rows;
  if (cols <= static_cast<long>(cap::kMapMaxSide) && rows <= static_cast<long>(cap::kMapMaxSide) &&
      cells <= static_cast<long>(cap::kMapMaxCells))
    return true;
  const double need = cell_m * std::sqrt(static_cast<double>(cells) / static_cast<double>(cap::kMapMaxCells));
  err =
      "window: " + std::to_string(cols) + " x " + std::to_string(rows) + " = " + std::to_string(cells) + " cells of " +
      fmt("%g m", cell_m) + " is larger than the map capacity (" + std::to_string(cap::kMapMaxCells) +
      " cells, at most " + std::to_string(cap::kMapMaxSide) +
      " a side: firmware/core/capacity.hpp kMapMaxCells, kMapMaxSide); use a smaller window or --cell-m of at least " +
      fmt("%.2f", std::max(need, cell_m * std::max(cols, rows) / static_cast<double>(cap::kMapMaxSide)));
  return false;
}

// Resolves the window into a grid: size, capacity, zone, and the UTM/lon-lat of its centre.
bool resolve_window(const ImportWindow& w, Grid& g, std::string& err) {
  if (!std::isfinite(w.cell_m) || !(w.cell_m > 0.0) || w.cell_m > 1e5) {
    err = "window: bad cell size " + fmt("%g m", w.cell_m) + " (expected 0 < cell <= 100 km)";
    return false;
  }
  if (w.has_centre == w.has_bounds) {
    err = "window: give either a centre (lon, lat) with a size, or UTM bounds with an EPSG code";
    return false;
  }
  double width = w.width_m, height = w.height_m;
  if (w.has_bounds) {
    const double v[4] = {w.e_min_m, w.n_min_m, w.e_max_m, w.n_max_m};
    if (!std::all_of(v, v + 4, [](double x) { return std::isfinite(x); }) || !(w.e_max_m > w.e_min_m) ||
        !(w.n_max_m > w.n_min_m)) {
      err = "window: UTM bounds must be finite with E min < E max and N min < N max";
      return false;
    }
    if (w.epsg == 0) {
      err = "window: UTM bounds need the EPSG code of their zone (--epsg 326zz north, 327zz south)";
      return false;
    }
    width = w.e_max_m - w.e_min_m;
    height = w.n_max_m - w.n_min_m;
  } else {
    if (!std::isfinite(w.centre_lon_deg) || !std::isfinite(w.centre_lat_deg) || std::fabs(w.centre_lon_deg) > 180.0 ||
        w.centre_lat_deg < -80.0 || w.centre_lat_deg > 84.0) {
      err = "window: centre lon " + fmt("%g", w.centre_lon_deg) + " lat " + fmt("%g", w.centre_lat_deg) +
            " is not on the UTM grid (lon -180..180, lat -80..84)" +
            (std::fabs(w.centre_lat_deg) > 90.0 && std::fabs(w.centre_lon_deg) <= 90.0 ? ": lon and lat swapped?" : "");
      return false;
    }
    if (!std::isfinite(width) || !std::isfinite(height) || !(width > 0.0) || !(height > 0.0)) {
      err = "window: the size must be positive (metres east x north)";
      return false;
    }
  }
  long cols = 0, rows = 0;
  if (!cells_along(width, w.cell_m, "width", cols, err) || !cells_along(height, w.cell_m, "height", rows, err) ||
      !check_capacity(cols, rows, w.cell_m, err))
    return false;
  g.cols = static_cast<std::uint16_t>(cols);
  g.rows = static_cast<std::uint16_t>(rows);
  g.cell_m = w.cell_m;
  g.epsg = w.epsg != 0 ? w.epsg : utm_epsg_for(w.centre_lon_deg, w.centre_lat_deg);
  if (!is_utm_epsg(g.epsg)) {
    err = "window: EPSG:" + std::to_string(g.epsg) +
          " is not a WGS84 UTM zone (32601-32660 north, 32701-32760 south): the map loader and the firmware's "
          "MapView take UTM grids only";
    return false;
  }
  g.utm.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  OGRSpatialReference wgs84;
  if (g.utm.importFromEPSG(g.epsg) != OGRERR_NONE || !srs_from("EPSG:4326", wgs84)) {
    err = "window: PROJ does not know EPSG:" + std::to_string(g.epsg) + " or EPSG:4326 (is proj-data installed?)";
    return false;
  }
  GdalErrors gdal;
  const Ct to_utm = make_ct(wgs84, g.utm), to_ll = make_ct(g.utm, wgs84);
  if (!to_utm || !to_ll) {
    err = "window: no transform between EPSG:4326 and EPSG:" + std::to_string(g.epsg) + gdal.reason();
    return false;
  }
  if (w.has_centre) {
    double e = w.centre_lon_deg, n = w.centre_lat_deg;
    if (!to_utm->Transform(1, &e, &n)) {
      err = "window: cannot project the centre to EPSG:" + std::to_string(g.epsg) + gdal.reason();
      return false;
    }
    // Edges at 0.1 m, as the sidecar prints them: the file then states the grid exactly.
    g.e_min = std::round((e - 0.5 * width) * 10.0) / 10.0;
    g.n_min = std::round((n - 0.5 * height) * 10.0) / 10.0;
    g.centre_e = e;
    g.centre_n = n;
    g.centre_lon = w.centre_lon_deg;
    g.centre_lat = w.centre_lat_deg;
  } else {
    g.e_min = w.e_min_m;
    g.n_min = w.n_min_m;
    g.centre_e = 0.5 * (w.e_min_m + w.e_max_m);
    g.centre_n = 0.5 * (w.n_min_m + w.n_max_m);
    double lon = g.centre_e, lat = g.centre_n;
    if (!to_ll->Transform(1, &lon, &lat)) {
      err = "window: the UTM bounds are not on EPSG:" + std::to_string(g.epsg) + gdal.reason();
      return false;
    }
    g.centre_lon = lon;
    g.centre_lat = lat;
  }
  return true;
}

// The window's outline (the outer cell edges, 16 points a side) in a source CRS, its envelope,
// and a clip box a little larger (curvature of the outline between the points, one cell).
struct SourceWindow {
  OGRPolygon outline;
  OGREnvelope env;
  OGRPolygon clip;
  double densify = 0.0;  // max edge length in source units before projecting (a quarter cell)
};

bool window_in(const Grid& g, const OGRSpatialReference& src, const std::string& where, SourceWindow& sw,
               std::string& err) {
  GdalErrors gdal;
  const Ct ct = make_ct(g.utm, src);
  if (!ct) {
    err = where + ": no transform from the window's EPSG:" + std::to_string(g.epsg) + " to its CRS " + crs_name(src) +
          gdal.reason();
    return false;
  }
  constexpr int kPerSide = 16;
  std::vector<double> x, y;
  const double ex[4] = {g.e_min, g.e_max(), g.e_max(), g.e_min}, ny[4] = {g.n_min, g.n_min, g.n_max(), g.n_max()};
  for (int s = 0; s < 4; ++s)
    for (int i = 0; i < kPerSide; ++i) {
      const double t = static_cast<double>(i) / kPerSide;
      x.push_back(ex[s] + t * (ex[(s + 1) % 4] - ex[s]));
      y.push_back(ny[s] + t * (ny[(s + 1) % 4] - ny[s]));
    }
  std::vector<int> ok(x.size(), 0);
  if (!ct->Transform(static_cast<int>(x.size()), x.data(), y.data(), nullptr, ok.data()) ||
      std::count(ok.begin(), ok.end(), 0) > 0) {
    err = where + ": the window cannot be expressed in its CRS " + crs_name(src) + gdal.reason();
    return false;
  }
  auto ring = std::make_unique<OGRLinearRing>();
  for (std::size_t i = 0; i < x.size(); ++i) ring->addPoint(x[i], y[i]);
  ring->closeRings();
  sw.outline.empty();
  sw.outline.addRingDirectly(ring.release());
  sw.outline.getEnvelope(&sw.env);
  if (src.IsGeographic() && sw.env.MaxX - sw.env.MinX > 180.0) {
    err = where + ": the window crosses the antimeridian (lon +-180), which the importer does not handle";
    return false;
  }
  const double mx = 0.05 * (sw.env.MaxX - sw.env.MinX), my = 0.05 * (sw.env.MaxY - sw.env.MinY);
  auto box = std::make_unique<OGRLinearRing>();
  box->addPoint(sw.env.MinX - mx, sw.env.MinY - my);
  box->addPoint(sw.env.MaxX + mx, sw.env.MinY - my);
  box->addPoint(sw.env.MaxX + mx, sw.env.MaxY + my);
  box->addPoint(sw.env.MinX - mx, sw.env.MaxY + my);
  box->closeRings();
  sw.clip.empty();
  sw.clip.addRingDirectly(box.release());
  sw.densify = 0.25 * std::min((sw.env.MaxX - sw.env.MinX) / g.cols, (sw.env.MaxY - sw.env.MinY) / g.rows);
  return true;
}

// The source CRS of a layer or raster: --source-crs if given, else the data's own.
bool source_srs(const OGRSpatialReference* own, const ImportOptions& opt, const std::string& where,
                OGRSpatialReference& out, std::string& err) {
  if (!opt.source_crs.empty()) {
    GdalErrors gdal;
    if (!srs_from(opt.source_crs, out)) {
      err = "--source-crs '" + opt.source_crs + "': unknown CRS" + gdal.reason();
      return false;
    }
    return true;
  }
  if (own == nullptr) {
    err = where +
          ": unknown CRS: the data carries none (a Shapefile without its .prj, or one GDAL cannot read); "
          "give it with --source-crs (for GSHHG: EPSG:4326)";
    return false;
  }
  out = *own;
  out.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  return true;
}

struct LevelGeometry {
  int level = 1;
  std::unique_ptr<OGRGeometry> utm;  // in the window's UTM CRS
};

// Polygons of a feature's geometry: polygons as they are, curves linearised, closed lines as
// rings (GMT's and some coastline files store islands as closed lines). Null with `err` for
// anything else.
std::unique_ptr<OGRGeometry> polygonal(const OGRGeometry& g, std::string& err) {
  const OGRwkbGeometryType t = wkbFlatten(g.getGeometryType());
  if (t == wkbPolygon || t == wkbMultiPolygon) return std::unique_ptr<OGRGeometry>(g.clone());
  if (t == wkbCurvePolygon || t == wkbMultiSurface) return std::unique_ptr<OGRGeometry>(g.getLinearGeometry());
  if (t == wkbLineString || t == wkbLinearRing || t == wkbMultiLineString) {
    auto out = std::make_unique<OGRMultiPolygon>();
    std::vector<const OGRLineString*> lines;
    if (t == wkbMultiLineString) {
      for (const OGRLineString* l : *g.toMultiLineString()) lines.push_back(l);
    } else {
      lines.push_back(g.toLineString());
    }
    for (const OGRLineString* l : lines) {
      if (!l->get_IsClosed() || l->getNumPoints() < 4) {
        err =
            "an open line: the importer needs land polygons or closed rings (a coastline made of open lines, "
            "such as OpenStreetMap's coastline ways, must be made into polygons first)";
        return nullptr;
      }
      auto ring = std::make_unique<OGRLinearRing>();
      ring->addSubLineString(l);
      auto poly = std::make_unique<OGRPolygon>();
      poly->addRingDirectly(ring.release());
      out->addGeometryDirectly(poly.release());
    }
    return out;
  }
  err = std::string("a ") + OGRGeometryTypeToName(t) + ": the importer needs polygons (land areas) or closed rings";
  return nullptr;
}

// What counts as a GEOS failure: a CPLError raised by the call (OGR returns false or null then).
bool geos_failed() { return CPLGetLastErrorType() >= CE_Failure; }

// The polygons of `poly` near the window, or null when it does not meet the window. It is
// clipped to the box around the window first: a continent's polygon shrinks to the few vertices
// that matter, and no vertex far outside the UTM zone goes through the projection. A polygon
// GEOS cannot clip (invalid) is repaired, or else kept whole (GDAL's rasteriser does not need
// valid polygons, only the clip does). Lines and points a clip can leave where a polygon
// touches the box are dropped: the rasteriser would burn them as land.
std::unique_ptr<OGRGeometry> clip_near_window(std::unique_ptr<OGRGeometry> poly, const SourceWindow& sw) {
  OGREnvelope env;
  poly->getEnvelope(&env);
  if (!env.Intersects(sw.env)) return nullptr;
  GdalErrors quiet;
  CPLErrorReset();
  std::unique_ptr<OGRGeometry> clipped(poly->Intersection(&sw.clip));
  if (!clipped) {
    std::unique_ptr<OGRGeometry> valid(poly->MakeValid());
    if (valid) clipped.reset(valid->Intersection(&sw.clip));
  }
  if (!clipped) clipped = std::move(poly);
  if (wkbFlatten(clipped->getGeometryType()) == wkbGeometryCollection) {
    auto polygons = std::make_unique<OGRMultiPolygon>();
    for (const OGRGeometry* part : *clipped->toGeometryCollection()) {
      const OGRwkbGeometryType t = wkbFlatten(part->getGeometryType());
      if (t == wkbPolygon) polygons->addGeometry(part);
      if (t == wkbMultiPolygon)
        for (const OGRPolygon* q : *part->toMultiPolygon()) polygons->addGeometry(q);
    }
    clipped = std::move(polygons);
  }
  if (clipped->IsEmpty()) return nullptr;
  // A GEOS error in the test counts as meeting the window: better a polygon too many (the
  // rasteriser draws only what lies in the grid) than a coast silently missing.
  CPLErrorReset();
  if (!clipped->Intersects(&sw.outline) && !geos_failed()) return nullptr;
  return clipped;
}

// What the vector inputs held, for the errors and the sidecar.
struct VectorStats {
  std::size_t layers = 0, features = 0, intersecting = 0;
  int level_count[5] = {0, 0, 0, 0, 0};
  bool any_extent_overlap = false;
  bool has_level_field = false;
  std::string extents;  // "file (layer): x a .. b, y c .. d" of each layer, in its CRS
  std::string crs;      // the CRS of the layers read
};

// One layer: every polygon intersecting the window, clipped near it, densified and projected.
bool collect_layer(OGRLayer& layer, const std::string& where, const Grid& g, const ImportOptions& opt,
                   std::vector<LevelGeometry>& out, VectorStats& st, std::string& err) {
  OGRSpatialReference src;
  if (!source_srs(layer.GetSpatialRef(), opt, where, src, err)) return false;
  SourceWindow sw;
  if (!window_in(g, src, where, sw, err)) return false;
  GdalErrors gdal;
  const Ct to_utm = make_ct(src, g.utm);
  if (!to_utm) {
    err = where + ": no transform from its CRS " + crs_name(src) + " to EPSG:" + std::to_string(g.epsg) + gdal.reason();
    return false;
  }
  ++st.layers;
  if (st.crs.find(crs_name(src)) == std::string::npos) st.crs += (st.crs.empty() ? "" : ", ") + crs_name(src);
  OGREnvelope extent;
  if (layer.GetExtent(&extent, TRUE) == OGRERR_NONE) {
    st.extents += (st.extents.empty() ? "" : "; ") + where + ": x " + fmt("%.6f", extent.MinX) + " .. " +
                  fmt("%.6f", extent.MaxX) + ", y " + fmt("%.6f", extent.MinY) + " .. " + fmt("%.6f", extent.MaxY);
    if (!extent.Intersects(sw.env)) return true;  // nothing of this layer near the window
  }
  st.any_extent_overlap = true;
  const int level_index = layer.GetLayerDefn()->GetFieldIndex(opt.level_field.c_str());
  st.has_level_field = st.has_level_field || level_index >= 0;
  layer.SetSpatialFilter(&sw.clip);
  layer.ResetReading();
  for (auto& feature : layer) {
    ++st.features;
    const std::string fwhere = where + " feature " + std::to_string(feature->GetFID());
    const OGRGeometry* geom = feature->GetGeometryRef();
    if (geom == nullptr || geom->IsEmpty()) continue;  // an attribute-only row: nothing to draw
    int level = 1;
    if (level_index >= 0) {
      if (!feature->IsFieldSetAndNotNull(level_index)) {
        err = fwhere + ": no value in its '" + opt.level_field + "' field (GSHHG level 1-4)";
        return false;
      }
      level = feature->GetFieldAsInteger(level_index);
      if (level < 1 || level > 4) {
        err = fwhere + ": '" + opt.level_field + "' is " + std::to_string(level) +
              ", not a GSHHG level (1 land, 2 lake, 3 island in lake, 4 pond)";
        return false;
      }
    }
    std::string why;
    std::unique_ptr<OGRGeometry> poly = polygonal(*geom, why);
    if (!poly) {
      err = fwhere + ": " + why;
      return false;
    }
    std::unique_ptr<OGRGeometry> clipped = clip_near_window(std::move(poly), sw);
    if (!clipped) continue;
    clipped->segmentize(sw.densify);  // straight edges in the source CRS stay straight there
    if (clipped->transform(to_utm.get()) != OGRERR_NONE) {
      err = fwhere + ": cannot transform it to EPSG:" + std::to_string(g.epsg) + gdal.reason();
      return false;
    }
    ++st.intersecting;
    ++st.level_count[level];
    out.push_back({level, std::move(clipped)});
  }
  return true;
}

// Burns the polygons into the grid with GDAL's rasteriser (a cell takes a polygon's level when
// the polygon holds its centre), shallow levels first so each cell ends with the deepest level
// holding it: 0 ocean, 1 land, 2 lake, 3 island in a lake, 4 pond.
bool rasterize_levels(const Grid& g, std::vector<LevelGeometry>& geoms, std::vector<std::uint8_t>& level,
                      std::string& err) {
  GdalErrors gdal;
  GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
  if (mem == nullptr) {
    err = "GDAL has no MEM driver" + gdal.reason();
    return false;
  }
  GDALDatasetUniquePtr ds(mem->Create("", g.cols, g.rows, 1, GDT_Byte, nullptr));
  if (!ds) {
    err = "GDAL cannot create the " + std::to_string(g.cols) + " x " + std::to_string(g.rows) + " grid" + gdal.reason();
    return false;
  }
  double gt[6] = {g.e_min, g.cell_m, 0.0, g.n_max(), 0.0, -g.cell_m};
  ds->SetGeoTransform(gt);
  std::stable_sort(geoms.begin(), geoms.end(),
                   [](const LevelGeometry& a, const LevelGeometry& b) { return a.level < b.level; });
  std::vector<OGRGeometryH> handles;
  std::vector<double> burn;
  for (const LevelGeometry& lg : geoms) {
    handles.push_back(OGRGeometry::ToHandle(lg.utm.get()));
    burn.push_back(lg.level);
  }
  int band = 1;
  if (!handles.empty() &&
      GDALRasterizeGeometries(GDALDataset::ToHandle(ds.get()), 1, &band, static_cast<int>(handles.size()),
                              handles.data(), nullptr, nullptr, burn.data(), nullptr, nullptr, nullptr) != CE_None) {
    err = "GDAL cannot rasterise the polygons" + gdal.reason();
    return false;
  }
  level.assign(static_cast<std::size_t>(g.cols) * g.rows, 0);
  if (ds->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, g.cols, g.rows, level.data(), g.cols, g.rows, GDT_Byte, 0, 0,
                                     nullptr) != CE_None) {
    err = "GDAL cannot read back the rasterised grid" + gdal.reason();
    return false;
  }
  return true;
}

std::string level_summary(const VectorStats& st) {
  static const char* names[5] = {"", "land", "lake", "island in lake", "pond"};
  std::string s;
  for (int l = 1; l <= 4; ++l)
    if (st.level_count[l] > 0)
      s += (s.empty() ? "" : ", ") + std::to_string(st.level_count[l]) + " level " + std::to_string(l) + " (" +
           names[l] + ")";
  return s;
}

// The method and source lines of a vector import.
void describe_vector(const Grid& g, const ImportOptions& opt, const VectorStats& st, ImportedMap& m,
                     std::string& method, std::string& source) {
  method =
      "cell centres classified by GDAL's rasteriser (GDALRasterizeGeometries, a cell is inside when its centre "
      "is) against the polygons projected to EPSG:" +
      std::to_string(g.epsg) + " by OGR/PROJ, edges densified to a quarter cell first; ";
  if (st.has_level_field) {
    method += "GSHHG levels from field '" + opt.level_field + "', a cell takes the deepest level holding it: ";
    method += opt.water == GshhgWater::Ocean ? "only level 0 (ocean) is water, lakes and ponds count as land"
                                             : "even levels (0 ocean, 2 lake, 4 pond) are water, odd levels land";
  } else {
    method += "no '" + opt.level_field + "' field: every polygon is land (level 1), holes are water";
  }
  std::string files;
  for (const std::string& in : opt.inputs) files += (files.empty() ? "" : ", ") + base_name(in);
  source = files + (opt.layer.empty() ? "" : " (layer " + opt.layer + ")") + ", CRS " + st.crs + ": " +
           std::to_string(st.intersecting) + " polygons intersect the window (" + level_summary(st) + ")";
  m.polygons = st.intersecting;
}

// The vector path: every input's layers, the checks that need them, the rasterised levels.
bool import_vector(const Grid& g, const ImportOptions& opt, std::vector<std::uint8_t>& water, ImportedMap& m,
                   std::string& method, std::string& source, std::string& err) {
  std::vector<LevelGeometry> geoms;
  VectorStats st;
  for (const std::string& path : opt.inputs) {
    GdalErrors gdal;
    GDALDatasetUniquePtr ds(GDALDataset::Open(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY));
    if (!ds) {
      err = path + ": GDAL cannot open it as vector data" + gdal.reason();
      return false;
    }
    if (!opt.layer.empty()) {
      OGRLayer* layer = ds->GetLayerByName(opt.layer.c_str());
      if (layer == nullptr) {
        std::string names;
        for (OGRLayer* l : ds->GetLayers()) names += std::string(names.empty() ? "" : ", ") + l->GetName();
        err = path + ": no layer '" + opt.layer + "' (it has: " + names + ")";
        return false;
      }
      if (!collect_layer(*layer, path + " (layer " + opt.layer + ")", g, opt, geoms, st, err)) return false;
      continue;
    }
    if (ds->GetLayerCount() == 0) {
      err = path + ": no vector layers";
      return false;
    }
    for (OGRLayer* l : ds->GetLayers())
      if (!collect_layer(*l, path + " (layer " + l->GetName() + ")", g, opt, geoms, st, err)) return false;
  }
  if (!st.any_extent_overlap) {
    err = "window outside the data: the window (centre lon " + fmt("%.6f", g.centre_lon) + " lat " +
          fmt("%.6f", g.centre_lat) + ") does not overlap the extent of any input layer (" + st.extents + ")";
    return false;
  }
  if (geoms.empty()) {
    err = "empty intersection: no polygon of the inputs intersects the window (centre lon " +
          fmt("%.6f", g.centre_lon) + " lat " + fmt("%.6f", g.centre_lat) +
          "), so the map would be all water; for open water a scenario takes \"map\": {\"open_water\": true}";
    return false;
  }
  std::vector<std::uint8_t> level;
  if (!rasterize_levels(g, geoms, level, err)) return false;
  water.resize(level.size());
  for (std::size_t i = 0; i < level.size(); ++i)
    water[i] = opt.water == GshhgWater::Ocean ? level[i] == 0 : level[i] % 2 == 0;
  describe_vector(g, opt, st, m, method, source);
  return true;
}

bool in_list(const std::vector<double>& list, double v) { return std::find(list.begin(), list.end(), v) != list.end(); }

// The raster path: each cell takes the value of the source pixel holding its centre.
bool import_raster(GDALDataset& ds, const std::string& path, const Grid& g, const ImportOptions& opt,
                   std::vector<std::uint8_t>& water, std::string& method, std::string& source, std::string& err) {
  double gt[6], inv[6];
  if (ds.GetGeoTransform(gt) != CE_None) {
    err = path + ": raster not georeferenced: it has no geotransform" +
          std::string(ds.GetGCPCount() > 0 ? ", only ground control points (warp it first: gdalwarp -t_srs ...)"
                                           : " (a plain image: give it one with gdal_translate -a_ullr -a_srs, or "
                                             "cluster a colour image with rdv-maptool kmeans)");
    return false;
  }
  if (!GDALInvGeoTransform(gt, inv)) {
    err = path + ": raster not georeferenced: its geotransform is degenerate (not invertible)";
    return false;
  }
  OGRSpatialReference src;
  if (!source_srs(ds.GetSpatialRef(), opt, path, src, err)) return false;
  if (ds.GetRasterCount() < 1) {
    err = path + ": no raster band";
    return false;
  }
  GDALRasterBand* band = ds.GetRasterBand(1);
  int has_nodata = 0;
  const double nodata = band->GetNoDataValue(&has_nodata);
  GdalErrors gdal;
  const Ct ct = make_ct(g.utm, src);
  if (!ct) {
    err = path + ": no transform from EPSG:" + std::to_string(g.epsg) + " to its CRS " + crs_name(src) + gdal.reason();
    return false;
  }
  const std::size_t n = static_cast<std::size_t>(g.cols) * g.rows;
  std::vector<double> x(n), y(n);
  std::vector<int> ok(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = g.cell_e(static_cast<int>(i % g.cols));
    y[i] = g.cell_n(static_cast<int>(i / g.cols));
  }
  ct->Transform(static_cast<int>(n), x.data(), y.data(), nullptr, ok.data());
  const int w = ds.GetRasterXSize(), h = ds.GetRasterYSize();
  std::size_t outside = 0, on_nodata = 0, land = 0;
  water.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const double px = inv[0] + x[i] * inv[1] + y[i] * inv[2], py = inv[3] + x[i] * inv[4] + y[i] * inv[5];
    if (!ok[i] || !(px >= 0.0) || !(py >= 0.0) || !(px < w) || !(py < h)) {
      ++outside;
      continue;
    }
    double v = 0.0;
    if (band->RasterIO(GF_Read, static_cast<int>(px), static_cast<int>(py), 1, 1, &v, 1, 1, GDT_Float64, 0, 0,
                       nullptr) != CE_None) {
      err = path + ": cannot read pixel (" + std::to_string(static_cast<int>(px)) + ", " +
            std::to_string(static_cast<int>(py)) + ")" + gdal.reason();
      return false;
    }
    if (has_nodata && (v == nodata || (std::isnan(nodata) && std::isnan(v)))) {
      ++on_nodata;
      continue;
    }
    const bool is_land = !opt.raster_water_values.empty()  ? !in_list(opt.raster_water_values, v)
                         : !opt.raster_land_values.empty() ? in_list(opt.raster_land_values, v)
                                                           : v != 0.0;
    water[i] = !is_land;
    land += is_land;
  }
  if (outside == n) {
    err = "window outside the data: no cell centre of the window (centre lon " + fmt("%.6f", g.centre_lon) + " lat " +
          fmt("%.6f", g.centre_lat) + ") falls on " + path + " (" + std::to_string(w) + " x " + std::to_string(h) +
          " pixels, x " + fmt("%.6f", gt[0]) + " .. " + fmt("%.6f", gt[0] + w * gt[1]) + ", y " +
          fmt("%.6f", gt[3] + h * gt[5]) + " .. " + fmt("%.6f", gt[3]) + " in " + crs_name(src) + ")";
    return false;
  }
  if (outside > 0 || on_nodata > 0) {
    err = "window partly outside the data: " + std::to_string(outside) + " of " + std::to_string(n) +
          " cell centres fall outside " + path + " and " + std::to_string(on_nodata) +
          " on its nodata value; every cell needs a value";
    return false;
  }
  method = "each cell takes the value of the pixel of " + base_name(path) +
           " holding its centre (centres transformed from EPSG:" + std::to_string(g.epsg) + " to " + crs_name(src) +
           " by OGR/PROJ); " +
           (!opt.raster_water_values.empty()  ? "the given water values are water, others land"
            : !opt.raster_land_values.empty() ? "the given land values are land, others water"
                                              : "nonzero is land, 0 is water");
  source = base_name(path) + " (" + ds.GetDriverName() + ", " + std::to_string(w) + " x " + std::to_string(h) +
           " pixels, CRS " + crs_name(src) + "): " + std::to_string(land) + " land cells";
  return true;
}

// Corners NW, NE, SE, SW of the outer extent in lon/lat.
bool corners_lonlat(const Grid& g, double lon[4], double lat[4], std::string& err) {
  OGRSpatialReference wgs84;
  srs_from("EPSG:4326", wgs84);
  GdalErrors gdal;
  const Ct ct = make_ct(g.utm, wgs84);
  const double e[4] = {g.e_min, g.e_max(), g.e_max(), g.e_min}, n[4] = {g.n_max(), g.n_max(), g.n_min, g.n_min};
  for (int i = 0; i < 4; ++i) {
    lon[i] = e[i];
    lat[i] = n[i];
  }
  if (!ct || !ct->Transform(4, lon, lat)) {
    err = "window: cannot convert its corners to lon/lat" + gdal.reason();
    return false;
  }
  return true;
}

// The sidecar, line for line in the order and wording of the shipped maps (sil/data/maps/*.txt).
std::string sidecar_text(const Grid& g, const ImportOptions& opt, const ImportedMap& m, const double lon[4],
                         const double lat[4], const std::string& method, const std::string& source) {
  const std::string& name = m.meta.name;
  std::string t = "name: " + name + "\n";
  t += "description: " + (opt.description.empty() ? "coast mask imported with rdv-maptool import" : opt.description) +
       "\n";
  t += "size: " + std::to_string(g.cols) + " x " + std::to_string(g.rows) + " pixels, " + fmt("%g", g.cell_m) +
       " m/pixel, " + fmt("%g", g.cols * g.cell_m / 1000.0) + " km x " + fmt("%g", g.rows * g.cell_m / 1000.0) +
       " km\n";
  t += "encoding: " + name + ".pgm binary PGM (P5); 255/white = water (ocean" +
       (opt.water == GshhgWater::Ocean ? std::string("), 0/black = land (incl. lakes)")
                                       : std::string(", lakes, ponds), 0/black = land (incl. islands in lakes)")) +
       "; row 0 = north, col 0 = west\n";
  t += "projection: WGS84 UTM, " + std::to_string(g.epsg) + "; grid axis-aligned with UTM easting/northing\n";
  t += "centre: lon " + fmt("%.6f", g.centre_lon) + " lat " + fmt("%.6f", g.centre_lat) + "  (UTM E " +
       fmt("%.1f", g.centre_e) + " N " + fmt("%.1f", g.centre_n) + ")\n";
  t += "UTM extent (outer pixel edges): E " + fmt("%.1f", g.e_min) + " .. " + fmt("%.1f", g.e_max()) + ", N " +
       fmt("%.1f", g.n_min) + " .. " + fmt("%.1f", g.n_max()) + "\n";
  static const char* corner[4] = {"NW", "NE", "SE", "SW"};
  t += "corner lon/lat";
  for (int i = 0; i < 4; ++i)
    t += std::string(i == 0 ? " " : "; ") + corner[i] + " " + fmt("%.6f", lon[i]) + " " + fmt("%.6f", lat[i]);
  t += "\nbounding box lon " + fmt("%.6f", std::min({lon[0], lon[1], lon[2], lon[3]})) + " .. " +
       fmt("%.6f", std::max({lon[0], lon[1], lon[2], lon[3]})) + ", lat " +
       fmt("%.6f", std::min({lat[0], lat[1], lat[2], lat[3]})) + " .. " +
       fmt("%.6f", std::max({lat[0], lat[1], lat[2], lat[3]})) + "\n";
  t += "water fraction: " + fmt("%.3f", m.meta.water_fraction) + "\n";
  t += "method: " + method + "\n";
  t += "source: " + source + (opt.source_note.empty() ? "" : "; " + opt.source_note) + "\n";
  t += "license: " +
       (opt.license.empty() ? "not given to rdv-maptool import (--license): state the source data's license here"
                            : opt.license) +
       "\n";
  int pmaj = 0, pmin = 0, ppatch = 0;
  OSRGetPROJVersion(&pmaj, &pmin, &ppatch);
  t += std::string("tools: rdv-maptool import (GDAL ") + GDALVersionInfo("RELEASE_NAME") + ", PROJ " +
       std::to_string(pmaj) + "." + std::to_string(pmin) + "." + std::to_string(ppatch) + ")\n";
  if (!opt.citation.empty()) t += "citation: " + opt.citation + "\n";
  return t;
}

}  // namespace

int utm_epsg_for(double lon_deg, double lat_deg) {
  if (!std::isfinite(lon_deg) || !std::isfinite(lat_deg) || lat_deg < -80.0 || lat_deg > 84.0 ||
      std::fabs(lon_deg) > 180.0)
    return 0;
  int zone = static_cast<int>(std::floor((lon_deg + 180.0) / 6.0)) + 1;
  if (zone > 60) zone = 60;                                                              // lon 180 itself
  if (lat_deg >= 56.0 && lat_deg < 64.0 && lon_deg >= 3.0 && lon_deg < 12.0) zone = 32;  // 32V, south-west Norway
  if (lat_deg >= 72.0) {                                                                 // band X, Svalbard
    if (lon_deg >= 0.0 && lon_deg < 9.0) zone = 31;
    if (lon_deg >= 9.0 && lon_deg < 21.0) zone = 33;
    if (lon_deg >= 21.0 && lon_deg < 33.0) zone = 35;
    if (lon_deg >= 33.0 && lon_deg < 42.0) zone = 37;
  }
  return (lat_deg >= 0.0 ? 32600 : 32700) + zone;
}

Loaded<ImportedMap> import_map(const ImportOptions& opt) {
  register_gdal();
  Grid g;
  std::string err;
  if (!resolve_window(opt.window, g, err)) return R::failure(err);
  if (opt.inputs.empty()) return R::failure("no input: give a coastline (vector polygons or a raster land mask)");
  if (!opt.raster_water_values.empty() && !opt.raster_land_values.empty())
    return R::failure("give either the raster's water values or its land values, not both");
  ImportedMap m;
  m.meta.name = opt.name.empty() ? "imported" : opt.name;
  std::vector<std::uint8_t> water;
  std::string method, source;
  {
    GdalErrors gdal;
    GDALDatasetUniquePtr ds(
        GDALDataset::Open(opt.inputs[0].c_str(), GDAL_OF_VECTOR | GDAL_OF_RASTER | GDAL_OF_READONLY));
    if (!ds) return R::failure(opt.inputs[0] + ": GDAL cannot open it" + gdal.reason());
    if (ds->GetLayerCount() == 0 && ds->GetRasterCount() > 0) {
      if (opt.inputs.size() > 1) return R::failure(opt.inputs[0] + ": a raster mask is imported alone (one input)");
      if (!import_raster(*ds, opt.inputs[0], g, opt, water, method, source, err)) return R::failure(err);
    } else if (!import_vector(g, opt, water, m, method, source, err)) {
      return R::failure(err);
    }
  }
  const std::size_t wet = static_cast<std::size_t>(std::count(water.begin(), water.end(), 1));
  if (wet == 0) {
    return R::failure("every cell is land: the window (centre lon " + fmt("%.6f", g.centre_lon) + " lat " +
                      fmt("%.6f", g.centre_lat) + ") lies inside a land polygon");
  }
  m.mask.cols = g.cols;
  m.mask.rows = g.rows;
  m.mask.pixels.resize(water.size());
  for (std::size_t i = 0; i < water.size(); ++i) m.mask.pixels[i] = water[i] ? 255 : 0;
  m.meta.cols = g.cols;
  m.meta.rows = g.rows;
  m.meta.cell_m = g.cell_m;
  m.meta.epsg = g.epsg;
  m.meta.utm_zone = static_cast<std::int16_t>(g.epsg < 32700 ? g.epsg % 100 : -(g.epsg % 100));
  m.meta.e_min_m = g.e_min;
  m.meta.e_max_m = g.e_max();
  m.meta.n_min_m = g.n_min;
  m.meta.n_max_m = g.n_max();
  m.meta.water_fraction = static_cast<double>(wet) / static_cast<double>(water.size());
  m.centre_lon_deg = g.centre_lon;
  m.centre_lat_deg = g.centre_lat;
  double lon[4], lat[4];
  if (!corners_lonlat(g, lon, lat, err)) return R::failure(err);
  m.sidecar = sidecar_text(g, opt, m, lon, lat, method, source);
  m.comment = m.meta.name + ": coast mask imported by rdv-maptool import, 255=water 0=land, " + fmt("%g", g.cell_m) +
              " m/pixel, " + std::to_string(g.epsg) + ", row0=north";
  return R::success(std::move(m));
}

std::string write_imported_map(const std::string& pgm_path, const ImportedMap& map) {
  if (std::string e = write_pgm(pgm_path, map.mask, map.comment); !e.empty()) return e;
  const std::string txt = metadata_path_for(pgm_path);
  std::ofstream out(txt, std::ios::binary);
  if (!out) return txt + ": cannot create";
  out << map.sidecar;
  out.close();
  if (!out) return txt + ": write error";
  return {};
}

}  // namespace rdv::sil::maps
