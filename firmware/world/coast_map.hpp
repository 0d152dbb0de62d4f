// world/coast_map.hpp — the static no-go zone: the land/water raster and its signed distance
// field (paper Sec. 4.1; docs/model.md "Ocean"; docs/ocean-map.md).
// Owns: a copy of the occupancy raster and the exact Euclidean signed distance field, computed
// once at init into member storage sized by cap::kMapMaxFieldNodes. Never: allocates, reads files
// (the raster arrives through hal::MissionData), or changes after init.
//
// Frame: local NED, metres, north = x, east = y. hal::MapView gives the local north of the
// raster's top edge and the local east of its left edge (a local map has its south-west corner
// at the origin).
//
// The field (docs/ocean-map.md, "Signed distance field"). Nodes sit at cell centres, plus one
// ring of nodes just outside the raster which count as land (leaving the area is a violation).
// For a node p, let D(p) be the Euclidean distance from p's centre to the nearest node centre of
// the other class (exact, Felzenszwalb-Huttenlocher EDT). Then
//     s(p) = +(D(p) - cell/2)  for water,     s(p) = -(D(p) - cell/2)  for land,
// so a water cell next to land along an axis has +cell/2, its land neighbour -cell/2, and the
// zero crossing lies on their shared pixel edge. Axis neighbours differ by at most one cell.
//
// Lipschitz contract (what the planner's segment test may rely on): the lookup is bilinear
// between nodes, so each partial derivative is a convex combination of axis differences and
//     |clearance_m(a) - clearance_m(b)| <= |dn| + |de| = lipschitz_length_m(dn, de)
// (1-Lipschitz in the L1 norm; hence <= sqrt(2) |a - b| in the Euclidean norm). No bilinear
// interpolant exact at cell centres can be Euclidean 1-Lipschitz in general: around a one-cell
// islet the corner gradient is (1, 1). A segment a-b is therefore clear when
//     clearance_m(a) + clearance_m(b) >= lipschitz_length_m(b - a).
#pragma once
#include <cstdint>

#include "firmware/core/capacity.hpp"
#include "firmware/core/simd.hpp"
#include "firmware/core/status.hpp"
#include "hal/types.hpp"

namespace rdv::world {

class CoastMap {
 public:
  // What clearance_m() returns for a query it cannot answer (map not ready, NaN coordinate):
  // deep land, so that a caller which forgets to check counts it as a collision.
  static constexpr float kNoClearance_m = -1.0e9f;

  // Validates the view (non-null data; rows, cols in 1..cap::kMapMaxSide and rows*cols <=
  // cap::kMapMaxCells; finite positive cell size; finite origin) and builds the distance field.
  // On failure the map stays not-ready and the status says why:
  //   InvalidArgument: null data, zero rows/cols, cell size <= 0;
  //   OutOfRange: a side or the cell count above capacity, cell size or origin beyond float
  //   resolution (cell > 1e5 m, |origin| > 1e7 m);  NotFinite: NaN or infinite cell size/origin.
  // Does not allocate; takes O(rows*cols) time (median figure in docs/performance-map.md).
  Status init(const hal::MapView& view);
  bool ready() const { return ready_; }

  // Signed clearance to the coast in metres at a local position: positive in water, negative
  // on land, bilinear between node centres, continuous, exact at cell centres, 1-Lipschitz in
  // the L1 norm (contract above). Outside the ring of land nodes around the raster the value is
  // min(field at the nearest ring point, -distance to the raster): it keeps decreasing away
  // from the area (floored at kNoClearance_m, so it stays finite). NaN input or a map not
  // ready: kNoClearance_m, counted. Defined below, inline: the planner's cost calls it for every
  // sample (docs/performance-planner.md, issue 12); the arithmetic is that of the out-of-line
  // version it replaced, bit for bit (sil/bench/cost_reference.cpp keeps that one).
  inline float clearance_m(float north_m, float east_m) const;
  // clearance_m at four positions at once (one per lane): the same bits, and the same count of
  // rejected queries.
  inline simd::F4 clearance4(simd::F4 north_m, simd::F4 east_m) const;
  // The length the segment test must compare against (see the Lipschitz contract).
  static float lipschitz_length_m(float d_north_m, float d_east_m) {
    return (d_north_m < 0.0f ? -d_north_m : d_north_m) + (d_east_m < 0.0f ? -d_east_m : d_east_m);
  }
  // clearance_m(north, east) > 0: the planner's notion of water (differs from the raw raster
  // only within a fraction of a cell of the coast, where bilinear rounds pixel corners).
  bool is_water(float north_m, float east_m) const;

  std::uint16_t rows() const { return rows_; }
  std::uint16_t cols() const { return cols_; }
  float cell_m() const { return cell_m_; }
  // Local extent: north in [south_m(), north_m()), east in [west_m(), east_m()).
  float south_m() const { return south_m_; }
  float north_m() const { return south_m_ + static_cast<float>(rows_) * cell_m_; }
  float west_m() const { return west_m_; }
  float east_m() const { return west_m_ + static_cast<float>(cols_) * cell_m_; }
  // UTM of the local origin and zone, as handed over (for exports and plots).
  double utm_easting0_m() const { return utm_easting0_m_; }
  double utm_northing0_m() const { return utm_northing0_m_; }
  std::int16_t utm_zone() const { return utm_zone_; }
  std::uint32_t water_cells() const { return water_cells_; }

  // Field s(p) at the centre of cell (r from the north, c from the west); out-of-range indices
  // or not ready: kNoClearance_m.
  float cell_clearance_m(std::uint16_t r, std::uint16_t c) const;
  bool cell_is_water(std::uint16_t r, std::uint16_t c) const;
  // Centre of cell (r, c) in the local frame.
  float cell_north_m(std::uint16_t r) const { return north_m() - (static_cast<float>(r) + 0.5f) * cell_m_; }
  float cell_east_m(std::uint16_t c) const { return west_m_ + (static_cast<float>(c) + 0.5f) * cell_m_; }

  // Node (R, C) of the padded field (ring included: R in [0, rows+1], C in [0, cols+1]), as the
  // lookup reads it; out of range or not ready: kNoClearance_m. For tools and the cost's reference.
  float padded_node_m(std::uint32_t R, std::uint32_t C) const {
    return (ready_ && R <= rows_ + 1u && C <= cols_ + 1u) ? node(R, C) : kNoClearance_m;
  }

  // Queries answered with kNoClearance_m (NaN coordinate or not ready).
  std::uint32_t rejected_queries() const { return rejected_queries_; }

 private:
  float node(std::uint32_t R, std::uint32_t C) const { return field_[R * stride_ + C]; }
  inline float bilinear(float u, float v) const;
  float outside(float u, float v) const;  // beyond the ring (rare: out of line)
  void compute_edt();

  // Padded node grid: (rows+2) x (cols+2), row-major, ring = land. Node (R, C) is cell
  // (R-1, C-1).
  float field_[cap::kMapMaxFieldNodes] = {};
  std::uint8_t water_[cap::kMapMaxCells] = {};
  std::uint32_t stride_ = 0;
  std::uint32_t water_cells_ = 0;
  mutable std::uint32_t rejected_queries_ = 0;
  std::uint16_t rows_ = 0;
  std::uint16_t cols_ = 0;
  float cell_m_ = 0.0f;
  float south_m_ = 0.0f;
  float west_m_ = 0.0f;
  // Set by init from the members above with the expressions clearance_m used to evaluate per
  // call (the same bits): 1 / cell, the north edge, and the padded coordinates' upper limits.
  float inv_cell_ = 0.0f;
  float top_m_ = 0.0f;
  float umax_ = 0.0f, vmax_ = 0.0f;
  double utm_easting0_m_ = 0.0;
  double utm_northing0_m_ = 0.0;
  std::int16_t utm_zone_ = 0;
  bool ready_ = false;
};

inline float CoastMap::bilinear(float u, float v) const {
  // u: padded column coordinate in [0, cols+1], v: padded row coordinate in [0, rows+1].
  std::uint32_t c0 = static_cast<std::uint32_t>(u);
  std::uint32_t r0 = static_cast<std::uint32_t>(v);
  if (c0 > cols_) c0 = cols_;
  if (r0 > rows_) r0 = rows_;
  const float fu = u - static_cast<float>(c0);
  const float fv = v - static_cast<float>(r0);
  const float* top = &field_[r0 * stride_ + c0];
  const float* bot = top + stride_;
  const float a = top[0] + fu * (top[1] - top[0]);
  const float b = bot[0] + fu * (bot[1] - bot[0]);
  return a + fv * (b - a);
}

inline float CoastMap::clearance_m(float north_m, float east_m) const {
  if (!ready_ || !(north_m == north_m) || !(east_m == east_m)) {
    ++rejected_queries_;
    return kNoClearance_m;
  }
  // Padded coordinates: node (R, C) sits at u = C, v = R; the raster spans [0.5, n + 0.5].
  const float u = (east_m - west_m_) * inv_cell_ + 0.5f;
  const float v = (top_m_ - north_m) * inv_cell_ + 0.5f;
  if (u >= 0.0f && u <= umax_ && v >= 0.0f && v <= vmax_) return bilinear(u, v);
  return outside(u, v);
}

inline simd::F4 CoastMap::clearance4(simd::F4 north_m, simd::F4 east_m) const {
  simd::F4 out;
  // A NaN lane, a map not ready or a lane beyond the ring: every lane through clearance_m (rare).
  bool scalar = !ready_ || simd::any(!((north_m == north_m) & (east_m == east_m)));
  simd::F4 u{}, v{};
  if (!scalar) {
    u = (east_m - west_m_) * inv_cell_ + 0.5f;
    v = (top_m_ - north_m) * inv_cell_ + 0.5f;
    scalar = simd::any(!((u >= 0.0f) & (u <= umax_) & (v >= 0.0f) & (v <= vmax_)));
  }
  if (scalar) {
    for (int l = 0; l < simd::kLanes; ++l) out[l] = clearance_m(north_m[l], east_m[l]);
    return out;
  }
  // bilinear() per lane: u, v >= 0, so the truncation is the unsigned conversion it makes.
  simd::I4 c0 = simd::trunc_i(u), r0 = simd::trunc_i(v);
  const simd::I4 cmax = simd::splat_i(cols_), rmax = simd::splat_i(rows_);
  c0 = c0 > cmax ? cmax : c0;
  r0 = r0 > rmax ? rmax : r0;
  const simd::F4 fu = u - simd::to_f(c0), fv = v - simd::to_f(r0);
  simd::F4 t0, t1, b0, b1;
  for (int l = 0; l < simd::kLanes; ++l) {
    const float* top = &field_[static_cast<std::uint32_t>(r0[l]) * stride_ + static_cast<std::uint32_t>(c0[l])];
    t0[l] = top[0];
    t1[l] = top[1];
    b0[l] = top[stride_];
    b1[l] = top[stride_ + 1];
  }
  const simd::F4 a = t0 + fu * (t1 - t0);
  const simd::F4 b = b0 + fu * (b1 - b0);
  return a + fv * (b - a);
}

}  // namespace rdv::world
