// world/coast_map.cpp — occupancy raster, exact signed EDT (Felzenszwalb-Huttenlocher), bilinear lookup.
#include "firmware/world/coast_map.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "firmware/core/fmath.hpp"

namespace rdv::world {
namespace {

constexpr std::size_t kLine = cap::kMapMaxSide + 2;  // longest padded row or column
constexpr std::int32_t kNone = -1;                   // "no site on this line"

// Scratch for the separable EDT, shared by every CoastMap (init is not re-entrant; the firmware
// builds its one map at start-up). Static so that the object stays the size of its field.
struct EdtScratch {
  std::int32_t g_land[kLine];     // column-pass squared distance to land, per node of a row
  std::int32_t g_water[kLine];    // ... to water
  std::int32_t d2[kLine];         // row-pass result
  std::int32_t v[kLine];          // parabola apexes of the lower envelope
  std::int64_t z_num[kLine + 1];  // envelope boundaries z = num / den (den > 0), exact
  std::int64_t z_den[kLine + 1];
  std::int32_t last_land[kLine];
  std::int32_t last_water[kLine];
};
EdtScratch g_edt;

// Felzenszwalb & Huttenlocher (2012), "Distance transforms of sampled functions", 1-D pass:
// d2[q] = min_p (q - p)^2 + f[p] over sites with f[p] != kNone; kNone where there is none.
// Exact integer arithmetic: boundaries are compared by cross-multiplication, so the result is
// the same bits on every target (values stay below 2^22, products below 2^43).
void edt_1d(const std::int32_t* f, std::int32_t n, std::int32_t* d2) {
  std::int32_t k = -1;
  for (std::int32_t q = 0; q < n; ++q) {
    if (f[q] == kNone) continue;
    const std::int64_t fq = static_cast<std::int64_t>(f[q]) + static_cast<std::int64_t>(q) * q;
    if (k < 0) {
      k = 0;
      g_edt.v[0] = q;
      continue;
    }
    for (;;) {
      const std::int32_t p = g_edt.v[k];
      // Intersection of the parabolas from p and q: s = (fq - fp) / (2 (q - p)).
      const std::int64_t num = fq - (static_cast<std::int64_t>(f[p]) + static_cast<std::int64_t>(p) * p);
      const std::int64_t den = 2 * static_cast<std::int64_t>(q - p);
      // Pop p while s <= z[k] (p is hidden); z[0] = -infinity never pops.
      if (k > 0 && num * g_edt.z_den[k] <= g_edt.z_num[k] * den) {
        --k;
        continue;
      }
      ++k;
      g_edt.v[k] = q;
      g_edt.z_num[k] = num;
      g_edt.z_den[k] = den;
      break;
    }
  }
  if (k < 0) {
    for (std::int32_t q = 0; q < n; ++q) d2[q] = kNone;
    return;
  }
  std::int32_t j = 0;
  for (std::int32_t q = 0; q < n; ++q) {
    // Advance while z[j+1] < q (z[k+1] = +infinity).
    while (j < k && g_edt.z_num[j + 1] < static_cast<std::int64_t>(q) * g_edt.z_den[j + 1]) ++j;
    const std::int32_t p = g_edt.v[j];
    d2[q] = (q - p) * (q - p) + f[p];
  }
}

bool finite(double x) { return x == x && x - x == 0.0; }

}  // namespace

Status CoastMap::init(const hal::MapView& view) {
  ready_ = false;
  if (view.water == nullptr || view.rows == 0 || view.cols == 0) return Status::InvalidArgument;
  if (view.rows > cap::kMapMaxSide || view.cols > cap::kMapMaxSide) return Status::OutOfRange;
  const std::uint32_t cells = static_cast<std::uint32_t>(view.rows) * view.cols;
  if (cells > cap::kMapMaxCells) return Status::OutOfRange;
  const double cell = static_cast<double>(view.cell_m);
  if (!finite(cell) || !finite(view.origin_north_m) || !finite(view.origin_east_m)) return Status::NotFinite;
  if (!(cell > 0.0)) return Status::InvalidArgument;
  // Float local coordinates resolve ~1 mm at 10 km; beyond these bounds geometry degrades.
  if (cell > 1.0e5 || std::fabs(view.origin_north_m) > 1.0e7 || std::fabs(view.origin_east_m) > 1.0e7) {
    return Status::OutOfRange;
  }

  rows_ = view.rows;
  cols_ = view.cols;
  cell_m_ = view.cell_m;
  south_m_ = static_cast<float>(view.origin_north_m - static_cast<double>(rows_) * cell);
  west_m_ = static_cast<float>(view.origin_east_m);
  inv_cell_ = 1.0f / cell_m_;
  top_m_ = south_m_ + static_cast<float>(rows_) * cell_m_;
  umax_ = static_cast<float>(cols_) + 1.0f;
  vmax_ = static_cast<float>(rows_) + 1.0f;
  utm_easting0_m_ = view.utm_easting0_m;
  utm_northing0_m_ = view.utm_northing0_m;
  utm_zone_ = view.utm_zone;
  stride_ = static_cast<std::uint32_t>(cols_) + 2u;
  water_cells_ = 0;
  for (std::uint32_t i = 0; i < cells; ++i) {
    water_[i] = view.water[i] != 0 ? 1u : 0u;
    water_cells_ += water_[i];
  }
  compute_edt();
  ready_ = true;
  return Status::Ok;
}

void CoastMap::compute_edt() {
  const std::int32_t nr = static_cast<std::int32_t>(rows_) + 2;
  const std::int32_t nc = static_cast<std::int32_t>(cols_) + 2;
  auto is_water_node = [this, nr, nc](std::int32_t R, std::int32_t C) {
    if (R == 0 || C == 0 || R == nr - 1 || C == nc - 1) return false;  // the land ring
    return water_[static_cast<std::uint32_t>(R - 1) * cols_ + static_cast<std::uint32_t>(C - 1)] != 0;
  };
  // Column pass, all columns at once, row by row (cache-friendly): for each node the squared
  // distance along its column to the nearest node of the other class, stored in field_ as an
  // exact integer (< 2^24); -1 = none. Forward sweep first, then backward.
  for (std::int32_t C = 0; C < nc; ++C) {
    g_edt.last_land[C] = kNone;
    g_edt.last_water[C] = kNone;
  }
  for (std::int32_t R = 0; R < nr; ++R) {
    for (std::int32_t C = 0; C < nc; ++C) {
      const bool w = is_water_node(R, C);
      (w ? g_edt.last_water : g_edt.last_land)[C] = R;
      const std::int32_t other = w ? g_edt.last_land[C] : g_edt.last_water[C];
      field_[static_cast<std::uint32_t>(R) * stride_ + static_cast<std::uint32_t>(C)] =
          other == kNone ? -1.0f : static_cast<float>((R - other) * (R - other));
    }
  }
  for (std::int32_t C = 0; C < nc; ++C) {
    g_edt.last_land[C] = kNone;
    g_edt.last_water[C] = kNone;
  }
  for (std::int32_t R = nr - 1; R >= 0; --R) {
    for (std::int32_t C = 0; C < nc; ++C) {
      const bool w = is_water_node(R, C);
      (w ? g_edt.last_water : g_edt.last_land)[C] = R;
      const std::int32_t other = w ? g_edt.last_land[C] : g_edt.last_water[C];
      if (other == kNone) continue;
      float& f = field_[static_cast<std::uint32_t>(R) * stride_ + static_cast<std::uint32_t>(C)];
      const float d2 = static_cast<float>((other - R) * (other - R));
      if (f < 0.0f || d2 < f) f = d2;
    }
  }
  // Row pass: 2-D squared distance to the nearest land node (for water nodes) and to the
  // nearest water node (for land nodes); then the signed value in metres.
  const float h = cell_m_;
  // A land node with no water anywhere (an all-land raster): deeper than any real distance.
  const float far_m = static_cast<float>(nr + nc) * h;
  for (std::int32_t R = 0; R < nr; ++R) {
    float* row = &field_[static_cast<std::size_t>(R) * stride_];
    for (std::int32_t C = 0; C < nc; ++C) {
      const bool w = is_water_node(R, C);
      const std::int32_t g = row[C] < 0.0f ? kNone : static_cast<std::int32_t>(row[C]);
      g_edt.g_land[C] = w ? g : 0;
      g_edt.g_water[C] = w ? 0 : g;
    }
    // Distance to land for every node of the row; keep it for the water nodes.
    edt_1d(g_edt.g_land, nc, g_edt.d2);
    for (std::int32_t C = 0; C < nc; ++C) {
      if (is_water_node(R, C)) row[C] = fm::sqrtf(static_cast<float>(g_edt.d2[C])) * h - 0.5f * h;
    }
    edt_1d(g_edt.g_water, nc, g_edt.d2);
    for (std::int32_t C = 0; C < nc; ++C) {
      if (is_water_node(R, C)) continue;
      row[C] = g_edt.d2[C] == kNone ? -far_m : -(fm::sqrtf(static_cast<float>(g_edt.d2[C])) * h - 0.5f * h);
    }
  }
}

// clearance_m beyond the ring: min(ring value at the nearest ring point, -distance to the
// raster). Both terms are 1-Lipschitz and they meet the interior continuously on the ring, whose
// values are already <= -distance to the raster (the ring is land).
float CoastMap::outside(float u, float v) const {
  const float umax = umax_, vmax = vmax_;
  const float pu = u < 0.0f ? 0.0f : (u > umax ? umax : u);
  const float pv = v < 0.0f ? 0.0f : (v > vmax ? vmax : v);
  const float ring = bilinear(pu, pv);
  const float du = u < 0.5f ? 0.5f - u : (u > umax - 0.5f ? u - (umax - 0.5f) : 0.0f);
  const float dv = v < 0.5f ? 0.5f - v : (v > vmax - 0.5f ? v - (vmax - 0.5f) : 0.0f);
  const float out = -fm::sqrtf(du * du + dv * dv) * cell_m_;
  const float d = ring < out ? ring : out;
  return d > kNoClearance_m ? d : kNoClearance_m;  // finite even for absurd (1e30 m) queries
}

bool CoastMap::is_water(float north_m, float east_m) const { return clearance_m(north_m, east_m) > 0.0f; }

float CoastMap::cell_clearance_m(std::uint16_t r, std::uint16_t c) const {
  if (!ready_ || r >= rows_ || c >= cols_) return kNoClearance_m;
  return node(static_cast<std::uint32_t>(r) + 1u, static_cast<std::uint32_t>(c) + 1u);
}

bool CoastMap::cell_is_water(std::uint16_t r, std::uint16_t c) const {
  if (!ready_ || r >= rows_ || c >= cols_) return false;
  return water_[static_cast<std::uint32_t>(r) * cols_ + c] != 0;
}

}  // namespace rdv::world
