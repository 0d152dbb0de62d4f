// plan/route.cpp — block grid of the coast map, backward Dijkstra from the rendezvous point,
// connectors, line-of-sight shortcuts (see route.hpp and docs/planner.md "Route front-end").
#include "firmware/plan/route.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "firmware/core/fmath.hpp"

namespace rdv::plan {
namespace {

static_assert(cap::kRouteMaxNodes < 0xffffu, "node indices and heap places are 16-bit with 0xffff = none");
// ceil(r/2) ceil(c/2) <= (rc + r + c + 1) / 4 with rc <= kMapMaxCells and r, c <= kMapMaxSide, so
// r + c <= kMapMaxSide + kMapMaxCells / kMapMaxSide: every raster the map accepts gets b <= 2.
static_assert((cap::kMapMaxCells + cap::kMapMaxSide + cap::kMapMaxCells / cap::kMapMaxSide + 2) / 4 <=
                  cap::kRouteMaxNodes,
              "the full node budget must give block factor 2 on every raster");
static_assert(cap::kRouteMaxBlock <= 15, "block offsets are packed in 4 + 4 bits, 0xff = no node");
static_assert(cap::kRouteMaxVertices >= 2 && cap::kRouteMaxVertices < 0xffffu, "vertex count is 16-bit");

constexpr float kInf = __builtin_huge_valf();
constexpr float kGroundSpeedFloorMps = 0.05f;  // the cost's (cost.cpp): slower is unflyable
constexpr float kTinyLegM = 1e-3f;
// Bisection levels of the segment test: a grid edge (at most ~3 blocks) is certified in pieces of
// 1/64 of its L1 length, so an edge along a channel whose centre line clears the margin by a
// few percent of a block still passes.
constexpr int kBisectDepth = 6;
// Leg time: one current sample per piece of at most this many blocks (every grid edge is one
// piece, as the cost samples each segment at its midpoint); at most kMaxPieces per leg.
constexpr float kPieceBlocks = 3.0f;
constexpr int kMaxPieces = 1024;
// Line-of-sight shortcuts look at most this many grid edges ahead of their anchor (it bounds the
// length, hence the cost, of one segment test and leg time).
constexpr std::uint32_t kShortcutWindow = 128;
// A shortcut may not be slower than the grid route it replaces, up to the rounding of the times
// to go it is compared with (a sum of up to thousands of edge times): this fraction of the
// anchor's time to go. Without it a straight run of colinear edges fails the test at random.
constexpr float kShortcutSlack = 1e-5f;

constexpr std::uint8_t kNoRep = 0xffu;
constexpr std::uint8_t kClosed = 0x80u;
constexpr std::uint8_t kParentMask = 0x1fu;
constexpr std::uint8_t kParentGoal = 16u;  // the node's connector leads to the goal itself
constexpr std::uint8_t kParentNone = 0x1fu;
constexpr std::uint8_t kBlocked = 0x40u;  // inside an obstacle's capsule (avoid()): never labelled

// The 16 edge directions in blocks: 8 neighbours and the 8 knight moves. 0..7 point forward in
// row-major order (a later node), k + 8 is the opposite of k (so k ^ 8 reverses a direction).
struct Dir {
  std::int8_t dr, dc;
};
constexpr Dir kDir[16] = {{0, 1},  {1, -2}, {1, -1}, {1, 0},  {1, 1},   {1, 2},   {2, -1}, {2, 1},
                          {0, -1}, {-1, 2}, {-1, 1}, {-1, 0}, {-1, -1}, {-1, -2}, {-2, 1}, {-2, -1}};
constexpr bool directions_pair_up() {
  for (int k = 0; k < 8; ++k)
    if (kDir[k + 8].dr != -kDir[k].dr || kDir[k + 8].dc != -kDir[k].dc) return false;
  return true;
}
static_assert(directions_pair_up(), "direction k + 8 must be the opposite of k");

inline bool finite(float x) { return x == x && x - x == 0.0f; }

bool clear_rec(const world::CoastMap& coast, float an, float ae, float da, float bn, float be, float db, float margin,
               int depth) {
  if (!(da >= 0.0f) || !(db >= 0.0f)) return false;  // also NaN
  if (da + db >= world::CoastMap::lipschitz_length_m(bn - an, be - ae)) return true;
  if (depth <= 0) return false;
  const float mn = 0.5f * (an + bn), me = 0.5f * (ae + be);
  const float dm = coast.clearance_m(mn, me) - margin;
  return clear_rec(coast, an, ae, da, mn, me, dm, margin, depth - 1) &&
         clear_rec(coast, mn, me, dm, bn, be, db, margin, depth - 1);
}

// Squared distance from p to the segment a-b (horizontal).
float dist2_point_segment(float pn, float pe, float an, float ae, float bn, float be) {
  const float dn = bn - an, de = be - ae;
  const float l2 = dn * dn + de * de;
  float f = l2 > 0.0f ? ((pn - an) * dn + (pe - ae) * de) / l2 : 0.0f;
  f = f < 0.0f ? 0.0f : (f > 1.0f ? 1.0f : f);
  const float qn = an + f * dn - pn, qe = ae + f * de - pe;
  return qn * qn + qe * qe;
}

float cross(float an, float ae, float bn, float be, float cn, float ce) {
  return (bn - an) * (ce - ae) - (be - ae) * (cn - an);
}

// Squared distance between the segments p-q and a-b: 0 when they cross, else the nearest of the
// four end-to-segment distances.
float dist2_segments(float pn, float pe, float qn, float qe, float an, float ae, float bn, float be) {
  const float d1 = cross(an, ae, bn, be, pn, pe), d2 = cross(an, ae, bn, be, qn, qe);
  const float d3 = cross(pn, pe, qn, qe, an, ae), d4 = cross(pn, pe, qn, qe, bn, be);
  if (((d1 > 0.0f && d2 < 0.0f) || (d1 < 0.0f && d2 > 0.0f)) && ((d3 > 0.0f && d4 < 0.0f) || (d3 < 0.0f && d4 > 0.0f)))
    return 0.0f;
  float m = dist2_point_segment(pn, pe, an, ae, bn, be);
  const float m2 = dist2_point_segment(qn, qe, an, ae, bn, be);
  const float m3 = dist2_point_segment(an, ae, pn, pe, qn, qe);
  const float m4 = dist2_point_segment(bn, be, pn, pe, qn, qe);
  m = m2 < m ? m2 : m;
  m = m3 < m ? m3 : m;
  return m4 < m ? m4 : m;
}

}  // namespace

const char* to_string(RouteError e) {
  switch (e) {
    case RouteError::None: return "none";
    case RouteError::NotConfigured: return "route search not configured";
    case RouteError::MapNotReady: return "coast map not ready";
    case RouteError::NotFinite: return "coordinate or depth not finite";
    case RouteError::OutsideMap: return "point outside the map";
    case RouteError::OnLand: return "point on land";
    case RouteError::TooCloseToCoast: return "point closer to the coast than the end margin";
    case RouteError::MapTooLarge: return "map needs blocks above the largest for this node budget";
    case RouteError::NoNodeInReach: return "no route node within reach by a clear segment";
    case RouteError::NotConnected: return "not connected by water to the rendezvous point";
    case RouteError::Unflyable: return "no flyable route (current too strong, or not connected)";
    case RouteError::NotSearched: return "route search not finished";
    case RouteError::TooManyVertices: return "route longer than the vertex capacity";
  }
  return "unknown";
}

Status to_status(RouteError e) {
  switch (e) {
    case RouteError::None: return Status::Ok;
    case RouteError::NotConfigured:
    case RouteError::MapNotReady:
    case RouteError::NotSearched: return Status::NotReady;
    case RouteError::NotFinite: return Status::NotFinite;
    case RouteError::OutsideMap:
    case RouteError::MapTooLarge: return Status::OutOfRange;
    case RouteError::OnLand:
    case RouteError::TooCloseToCoast: return Status::InvalidArgument;
    case RouteError::NoNodeInReach:
    case RouteError::NotConnected:
    case RouteError::Unflyable: return Status::Infeasible;
    case RouteError::TooManyVertices: return Status::Full;
  }
  return Status::InvalidArgument;
}

const char* to_string(RouteOutcome o) {
  switch (o) {
    case RouteOutcome::None: return "none";
    case RouteOutcome::Searching: return "searching";
    case RouteOutcome::Ready: return "ready";
    case RouteOutcome::Failed: return "failed";
  }
  return "unknown";
}

// --- Route: positions along the polyline ---------------------------------------------------

namespace {
// Index k of the segment [k, k+1] holding x in the increasing array a[0..n-1] (a[0] <= x < a[n-1]).
std::uint16_t segment_of(const float* a, std::uint16_t n, float x) {
  std::uint16_t lo = 0, hi = static_cast<std::uint16_t>(n - 1);
  while (hi - lo > 1) {
    const std::uint16_t mid = static_cast<std::uint16_t>((lo + hi) / 2);
    if (a[mid] <= x)
      lo = mid;
    else
      hi = mid;
  }
  return lo;
}
}  // namespace

Result<Vec3f> Route::at_time(float t) const {
  if (count == 0) return Status::Empty;
  if (!(t == t)) return Status::NotFinite;
  if (count == 1 || t <= t_s[0]) return vertex_m[0];
  if (t >= t_s[count - 1]) return vertex_m[count - 1];
  const std::uint16_t k = segment_of(t_s, count, t);
  const float span = t_s[k + 1] - t_s[k];
  const float f = span > 0.0f ? (t - t_s[k]) / span : 0.0f;
  return Vec3f(vertex_m[k] + f * (vertex_m[k + 1] - vertex_m[k]));
}

Result<Vec3f> Route::at_distance(float s) const {
  if (count == 0) return Status::Empty;
  if (!(s == s)) return Status::NotFinite;
  if (count == 1 || s <= s_m[0]) return vertex_m[0];
  if (s >= s_m[count - 1]) return vertex_m[count - 1];
  const std::uint16_t k = segment_of(s_m, count, s);
  const float span = s_m[k + 1] - s_m[k];
  const float f = span > 0.0f ? (s - s_m[k]) / span : 0.0f;
  return Vec3f(vertex_m[k] + f * (vertex_m[k + 1] - vertex_m[k]));
}

Result<float> Route::time_at_distance(float s) const {
  if (count == 0) return Status::Empty;
  if (!(s == s)) return Status::NotFinite;
  if (count == 1 || s <= s_m[0]) return t_s[0];
  if (s >= s_m[count - 1]) return t_s[count - 1];
  const std::uint16_t k = segment_of(s_m, count, s);
  const float span = s_m[k + 1] - s_m[k];
  const float f = span > 0.0f ? (s - s_m[k]) / span : 0.0f;
  return t_s[k] + f * (t_s[k + 1] - t_s[k]);
}

// --- configuration and the start of a search -----------------------------------------------

Status RouteSearch::configure(const RouteConfig& c) {
  configured_ = false;
  outcome_ = RouteOutcome::None;
  phase_ = Phase::Idle;
  if (!finite(c.speed_mps) || !finite(c.margin_m) || !finite(c.end_margin_m)) return Status::NotFinite;
  if (!(c.speed_mps > 0.0f) || !(c.margin_m > 0.0f) || !(c.end_margin_m > 0.0f) || c.end_margin_m > c.margin_m)
    return Status::InvalidArgument;
  if (c.max_nodes < kRouteMinNodes || c.max_nodes > cap::kRouteMaxNodes) return Status::OutOfRange;
  speed_mps_ = c.speed_mps;
  margin_m_ = c.margin_m;
  end_margin_m_ = c.end_margin_m;
  max_nodes_ = c.max_nodes;
  error_ = RouteError::None;
  configured_ = true;
  return Status::Ok;
}

RouteConfig RouteSearch::config() const {
  RouteConfig c;
  if (!configured_) return c;
  c.speed_mps = speed_mps_;
  c.margin_m = margin_m_;
  c.end_margin_m = end_margin_m_;
  c.max_nodes = max_nodes_;
  return c;
}

void RouteSearch::fail(RouteError e) {
  error_ = e;
  outcome_ = RouteOutcome::Failed;
  phase_ = Phase::Done;
}

bool RouteSearch::same_grid(const world::CoastMap& coast) const {
  return grid_ready_ && grid_map_ == &coast && map_rows_ == coast.rows() && map_cols_ == coast.cols() &&
         map_cell_m_ == coast.cell_m() && map_south_m_ == coast.south_m() && map_west_m_ == coast.west_m() &&
         map_water_cells_ == coast.water_cells() && grid_margin_m_ == margin_m_ && grid_max_nodes_ == max_nodes_;
}

Status RouteSearch::begin(const Vec3f& goal_m, float depth_m, const world::CoastMap& coast,
                          const world::CurrentField* current) {
  capsules_ = 0;
  blocked_ = 0;
  crossing_weight_ = 0.0f;
  after_grid_ = Phase::Seed;
  heap_size_ = 0;
  labelled_ = 0;
  expansions_ = 0;
  if (!configured_) {
    outcome_ = RouteOutcome::Failed;
    phase_ = Phase::Done;
    return Status::NotReady;  // error() says NotConfigured
  }
  if (!coast.ready()) {
    fail(RouteError::MapNotReady);
    return Status::NotReady;
  }
  if (!same_grid(coast)) {
    // The smallest block factor within the node budget.
    std::uint32_t b = 1;
    const std::uint32_t rows = coast.rows(), cols = coast.cols();
    while (b <= cap::kRouteMaxBlock && ((rows + b - 1) / b) * ((cols + b - 1) / b) > max_nodes_) ++b;
    if (b > cap::kRouteMaxBlock) {
      grid_ready_ = false;
      fail(RouteError::MapTooLarge);
      return Status::OutOfRange;
    }
    grid_ready_ = false;
    grid_map_ = &coast;
    map_rows_ = coast.rows();
    map_cols_ = coast.cols();
    map_cell_m_ = coast.cell_m();
    map_south_m_ = coast.south_m();
    map_west_m_ = coast.west_m();
    map_water_cells_ = coast.water_cells();
    grid_margin_m_ = margin_m_;
    grid_max_nodes_ = max_nodes_;
    block_ = static_cast<std::uint8_t>(b);
    grid_rows_ = static_cast<std::uint16_t>((rows + b - 1) / b);
    grid_cols_ = static_cast<std::uint16_t>((cols + b - 1) / b);
    valid_nodes_ = 0;
    edges_ = 0;
  }
  coast_ = &coast;
  std::uint32_t br = 0, bc = 0;
  const RouteError e = finite(depth_m) ? locate(goal_m, br, bc) : RouteError::NotFinite;
  if (e != RouteError::None) {
    fail(e);
    return to_status(e);
  }
  current_ = current;
  goal_ = Point2{goal_m.x(), goal_m.y()};
  goal_depth_m_ = goal_m.z();
  depth_m_ = depth_m;
  const std::uint32_t n = nodes();
  for (std::uint32_t i = 0; i < n; ++i) {
    time_[i] = kInf;
    parent_[i] = kParentNone;
    heap_pos_[i] = kNoNode;
  }
  cursor_ = 0;
  phase_ = grid_ready_ ? Phase::Seed : Phase::Represent;
  outcome_ = RouteOutcome::Searching;
  error_ = RouteError::None;
  return Status::Ok;
}

RouteError RouteSearch::locate(const Vec3f& p, std::uint32_t& block_row, std::uint32_t& block_col) const {
  if (!finite(p.x()) || !finite(p.y()) || !finite(p.z())) return RouteError::NotFinite;
  const world::CoastMap& m = *coast_;
  if (!(p.x() >= m.south_m() && p.x() < m.north_m() && p.y() >= m.west_m() && p.y() < m.east_m()))
    return RouteError::OutsideMap;
  std::uint32_t r = static_cast<std::uint32_t>((m.north_m() - p.x()) / m.cell_m());
  std::uint32_t c = static_cast<std::uint32_t>((p.y() - m.west_m()) / m.cell_m());
  if (r >= m.rows()) r = m.rows() - 1u;  // float rounding at the southern / eastern edge
  if (c >= m.cols()) c = m.cols() - 1u;
  block_row = r / block_;
  block_col = c / block_;
  const float d = m.clearance_m(p.x(), p.y());
  if (!(d > 0.0f)) return RouteError::OnLand;
  if (d < end_margin_m_) return RouteError::TooCloseToCoast;
  return RouteError::None;
}

// --- the sliced work ------------------------------------------------------------------------

std::uint32_t RouteSearch::step(std::uint32_t max_work) {
  std::uint32_t done = 0;
  while (done < max_work && !finished()) {
    switch (phase_) {
      case Phase::Represent:
        prepare_node(cursor_++);
        if (cursor_ == nodes()) {
          cursor_ = 0;
          phase_ = Phase::Link;
        }
        break;
      case Phase::Link:
        link_node(cursor_++);
        if (cursor_ == nodes()) {
          cursor_ = 0;
          grid_ready_ = true;
          phase_ = after_grid_;
        }
        break;
      case Phase::Block: block_row(); break;
      case Phase::Seed: seed_goal(); break;
      case Phase::Expand: expand(); break;
      case Phase::Idle:
      case Phase::Done: return done;  // not reached: finished() or never begun
    }
    ++done;
  }
  return done;
}

RouteSearch::Point2 RouteSearch::rep_point(std::uint32_t i) const {
  const std::uint32_t r = (i / grid_cols_) * block_ + (rep_[i] >> 4);
  const std::uint32_t c = (i % grid_cols_) * block_ + (rep_[i] & 0x0fu);
  return Point2{coast_->cell_north_m(static_cast<std::uint16_t>(r)),
                coast_->cell_east_m(static_cast<std::uint16_t>(c))};
}

// The block's node: its water cell of largest clearance (so a channel crossing the block keeps a
// node on its centre line), with clearance counted only up to margin + one block, so that in open
// water the node sits at the block's centre (a regular lattice, whose edges have the exact
// directions); ties go to the cell nearest the centre, then the first in row-major order.
void RouteSearch::prepare_node(std::uint32_t i) {
  if (i == 0) {
    valid_nodes_ = 0;
    edges_ = 0;
  }
  const std::uint32_t b = block_;
  const std::uint32_t r0 = (i / grid_cols_) * b, c0 = (i % grid_cols_) * b;
  const std::uint32_t r1 = r0 + b < map_rows_ ? r0 + b : map_rows_;
  const std::uint32_t c1 = c0 + b < map_cols_ ? c0 + b : map_cols_;
  const std::int32_t bh = static_cast<std::int32_t>(r1 - r0), bw = static_cast<std::int32_t>(c1 - c0);
  const float saturate = margin_m_ + static_cast<float>(b) * map_cell_m_;
  float best_score = -kInf;
  std::int32_t best_d2 = 0;
  std::uint8_t best = kNoRep;
  for (std::uint32_t r = r0; r < r1; ++r) {
    for (std::uint32_t c = c0; c < c1; ++c) {
      const float d = coast_->cell_clearance_m(static_cast<std::uint16_t>(r), static_cast<std::uint16_t>(c));
      if (!(d >= margin_m_)) continue;
      const float score = d < saturate ? d : saturate;
      const std::int32_t ur = 2 * static_cast<std::int32_t>(r - r0) - (bh - 1);
      const std::int32_t uc = 2 * static_cast<std::int32_t>(c - c0) - (bw - 1);
      const std::int32_t d2 = ur * ur + uc * uc;
      if (score > best_score || (score == best_score && d2 < best_d2)) {
        best_score = score;
        best_d2 = d2;
        best = static_cast<std::uint8_t>(((r - r0) << 4) | (c - c0));
      }
    }
  }
  rep_[i] = best;
  mask_[i] = 0;
  if (best != kNoRep) ++valid_nodes_;
}

// Tests the node's 8 forward edges (to later nodes) once each and marks both ends.
void RouteSearch::link_node(std::uint32_t i) {
  if (rep_[i] == kNoRep) return;
  const std::int32_t br = static_cast<std::int32_t>(i / grid_cols_), bc = static_cast<std::int32_t>(i % grid_cols_);
  const Point2 a = rep_point(i);
  for (int k = 0; k < 8; ++k) {
    const std::int32_t rr = br + kDir[k].dr, cc = bc + kDir[k].dc;
    if (rr < 0 || cc < 0 || rr >= grid_rows_ || cc >= grid_cols_) continue;
    const std::uint32_t j = static_cast<std::uint32_t>(rr) * grid_cols_ + static_cast<std::uint32_t>(cc);
    if (rep_[j] == kNoRep) continue;
    if (!clear(a, rep_point(j), margin_m_)) continue;
    mask_[i] = static_cast<std::uint16_t>(mask_[i] | (1u << k));
    mask_[j] = static_cast<std::uint16_t>(mask_[j] | (1u << (k + 8)));
    ++edges_;
  }
}

// Connects the goal to every node within reach whose connector is clear and flyable: the
// sources of the backward search, with the connector's time.
void RouteSearch::seed_goal() {
  std::uint32_t gbr = 0, gbc = 0;
  (void)locate(Vec3f(goal_.n, goal_.e, goal_depth_m_), gbr, gbc);  // checked by begin()
  bool clear_seen = false;
  for (std::int32_t dr = -kRouteReachBlocks; dr <= kRouteReachBlocks; ++dr) {
    for (std::int32_t dc = -kRouteReachBlocks; dc <= kRouteReachBlocks; ++dc) {
      const std::int32_t rr = static_cast<std::int32_t>(gbr) + dr, cc = static_cast<std::int32_t>(gbc) + dc;
      if (rr < 0 || cc < 0 || rr >= grid_rows_ || cc >= grid_cols_) continue;
      const std::uint32_t j = static_cast<std::uint32_t>(rr) * grid_cols_ + static_cast<std::uint32_t>(cc);
      if (rep_[j] == kNoRep || (parent_[j] & kBlocked) != 0) continue;
      const Point2 p = rep_point(j);
      if (!clear(p, goal_, end_margin_m_) || hits_obstacle(p, goal_)) continue;
      clear_seen = true;
      const float t = leg_time_s(p, goal_);
      if (!(t < time_[j])) continue;  // unflyable (+inf) never enters
      if (!(time_[j] < kInf)) ++labelled_;
      time_[j] = t;
      parent_[j] = kParentGoal;
      heap_push_or_decrease(static_cast<std::uint16_t>(j));
    }
  }
  if (heap_size_ == 0) {
    fail(clear_seen ? RouteError::Unflyable : RouteError::NoNodeInReach);
    return;
  }
  phase_ = Phase::Expand;
}

// One Dijkstra expansion, backwards: the settled node v offers each open neighbour u the time
// of the edge u -> v (flown towards the goal, so the current is taken in that direction) plus
// its own time to go.
void RouteSearch::expand() {
  const std::uint16_t v = heap_pop();
  parent_[v] = static_cast<std::uint8_t>(parent_[v] | kClosed);
  ++expansions_;
  const Point2 pv = rep_point(v);
  const float tv = time_[v];
  const std::uint16_t m = mask_[v];
  // Soft obstacles: an edge's time counts (1 + w x (closed ends) / 2) times; hard: closed nodes
  // are never entered (only the soft search settles one).
  const bool soft = crossing_weight_ > 0.0f;
  const std::uint8_t skip = soft ? kClosed : static_cast<std::uint8_t>(kClosed | kBlocked);
  const float half_w = 0.5f * crossing_weight_;
  const int v_ends = (parent_[v] & kBlocked) != 0 ? 1 : 0;
  for (int k = 0; k < 16; ++k) {
    if ((m & (1u << k)) == 0) continue;
    const std::int32_t off = static_cast<std::int32_t>(kDir[k].dr) * grid_cols_ + kDir[k].dc;
    const std::uint32_t u = static_cast<std::uint32_t>(static_cast<std::int32_t>(v) + off);
    if ((parent_[u] & skip) != 0) continue;
    float t = leg_time_s(rep_point(u), pv);
    if (!(t < kInf)) continue;
    const int ends = v_ends + ((parent_[u] & kBlocked) != 0 ? 1 : 0);
    if (soft && ends > 0) t += t * (half_w * static_cast<float>(ends));
    const float cand = tv + t;
    if (!(cand < time_[u])) continue;
    if (!(time_[u] < kInf)) ++labelled_;
    time_[u] = cand;
    // From u, direction k ^ 8 leads to v; the closed-by-an-obstacle flag stays (soft search).
    parent_[u] = static_cast<std::uint8_t>((k ^ 8) | (parent_[u] & kBlocked));
    heap_push_or_decrease(static_cast<std::uint16_t>(u));
  }
  if (heap_size_ == 0) {
    phase_ = Phase::Done;
    outcome_ = RouteOutcome::Ready;
  }
}

// --- obstacles ----------------------------------------------------------------------------

namespace {
// Half the longest grid edge between two nodes' points (a knight move between the far corners of
// its blocks): a grid edge that passes within r of a capsule's axis has an end within r + this.
float half_longest_edge_m(std::uint32_t b, float cell_m) {
  const float dr = static_cast<float>(3 * b - 1), dc = static_cast<float>(2 * b - 1);
  return 0.5f * cell_m * fm::sqrtf(dr * dr + dc * dc);
}
}  // namespace

Status RouteSearch::avoid(const RouteObstacles& ob) {
  if (ob.count > 0 && ob.forecasts == nullptr) return Status::InvalidArgument;
  const bool fresh =
      outcome_ == RouteOutcome::Searching && ((phase_ == Phase::Represent && cursor_ == 0) || phase_ == Phase::Seed);
  if (!fresh || capsules_ != 0) return Status::NotReady;
  if (!finite(ob.t0_s) || !finite(ob.t1_s) || !finite(ob.margin_m) || !finite(ob.start_m.x()) ||
      !finite(ob.start_m.y()) || !finite(ob.latest_speed_mps) || !finite(ob.crossing_weight) || !finite(ob.pace_s) ||
      !finite(ob.pace_slack_s))
    return Status::NotFinite;
  if (ob.crossing_weight < 0.0f) return Status::InvalidArgument;
  const float spacing = static_cast<float>(block_) * map_cell_m_;
  const float inflate = half_longest_edge_m(block_, map_cell_m_);
  const std::uint32_t n = ob.count < cap::kMaxTracks ? ob.count : static_cast<std::uint32_t>(cap::kMaxTracks);
  for (std::uint32_t i = 0; i < n; ++i) {
    const world::ObstacleForecast& f = ob.forecasts[i];
    const Vec3f a = f.centre_at(ob.t0_s), b = f.centre_at(ob.t1_s);
    float r = f.boundary_at(ob.t1_s) + ob.margin_m;  // the boundary grows with time
    if (!finite(a.x()) || !finite(a.y()) || !finite(b.x()) || !finite(b.y()) || !finite(r)) continue;
    // Leave the start, the goal and their next nodes outside the closed nodes.
    const float ds = fm::sqrtf(dist2_point_segment(ob.start_m.x(), ob.start_m.y(), a.x(), a.y(), b.x(), b.y()));
    const float dg = fm::sqrtf(dist2_point_segment(goal_.n, goal_.e, a.x(), a.y(), b.x(), b.y()));
    const float room_s = ds - inflate - spacing, room_g = dg - inflate - spacing;
    if (ob.latest_speed_mps > 0.0f && !ob.timed) {  // the boundary at the last time the vehicle can be near it
      const float t_late = ob.t1_s - (dg > r ? dg - r : 0.0f) / ob.latest_speed_mps;
      if (t_late < ob.t1_s) r = f.boundary_at(t_late > ob.t0_s ? t_late : ob.t0_s) + ob.margin_m;
    }
    const float room = room_s < room_g ? room_s : room_g;
    r = room < r ? room : r;
    if (!(r > 0.0f)) continue;
    capsule_[capsules_++] = Capsule{a.x(), a.y(), b.x(), b.y(), r, room, f};
  }
  inflate_nodes_ = ob.inflate_nodes;
  timed_ = ob.timed;
  timed_t0_s_ = ob.t0_s;
  timed_slack_s_ = ob.pace_slack_s > 0.0f ? ob.pace_slack_s : 0.0f;
  timed_pace_s_ = ob.pace_s > 0.0f ? ob.pace_s : ob.t1_s - ob.t0_s;
  timed_margin_m_ = ob.margin_m;
  timed_start_ = Point2{ob.start_m.x(), ob.start_m.y()};
  crossing_weight_ = capsules_ > 0 ? ob.crossing_weight : 0.0f;
  if (capsules_ > 0) {
    block_capsule_ = 0;
    block_row_ = 0xffffffffu;  // the first block_row() finds the capsule's first row
    after_grid_ = Phase::Block;
    if (phase_ == Phase::Seed) phase_ = Phase::Block;
  }
  return Status::Ok;
}

// One grid row of one capsule's bounding box: its nodes within the capsule's radius plus half the
// longest edge are closed (no edge into them is taken, no connector reaches them).
void RouteSearch::block_row() {
  const Capsule& c = capsule_[block_capsule_];
  const float reach = c.r + (inflate_nodes_ ? half_longest_edge_m(block_, map_cell_m_) : 0.0f);
  const float bm = static_cast<float>(block_) * map_cell_m_;
  const float north = coast_->north_m(), west = coast_->west_m();
  const float n_hi = (c.an > c.bn ? c.an : c.bn) + reach, n_lo = (c.an < c.bn ? c.an : c.bn) - reach;
  const float e_lo = (c.ae < c.be ? c.ae : c.be) - reach, e_hi = (c.ae > c.be ? c.ae : c.be) + reach;
  const float fr0 = (north - n_hi) / bm, fr1 = (north - n_lo) / bm;
  const float fc0 = (e_lo - west) / bm, fc1 = (e_hi - west) / bm;
  const std::int32_t last_row = grid_rows_ - 1, last_col = grid_cols_ - 1;
  auto to_index = [](float f, std::int32_t hi) {
    if (!(f > 0.0f)) return std::int32_t{0};
    if (f >= static_cast<float>(hi)) return hi;
    return static_cast<std::int32_t>(f);
  };
  const std::int32_t r0 = to_index(fr0, last_row), r1 = to_index(fr1, last_row);
  const std::int32_t c0 = to_index(fc0, last_col), c1 = to_index(fc1, last_col);
  if (block_row_ == 0xffffffffu) block_row_ = static_cast<std::uint32_t>(r0);
  const bool inside_map =
      fr1 >= 0.0f && fr0 <= static_cast<float>(grid_rows_) && fc1 >= 0.0f && fc0 <= static_cast<float>(grid_cols_);
  if (inside_map) {
    const float reach2 = reach * reach;
    for (std::int32_t col = c0; col <= c1; ++col) {
      const std::uint32_t j = block_row_ * grid_cols_ + static_cast<std::uint32_t>(col);
      if (rep_[j] == kNoRep || (parent_[j] & kBlocked) != 0) continue;
      const Point2 p = rep_point(j);
      if (timed_ ? !timed_hit(c, p, p, reach - c.r) : dist2_point_segment(p.n, p.e, c.an, c.ae, c.bn, c.be) >= reach2)
        continue;
      parent_[j] = static_cast<std::uint8_t>(parent_[j] | kBlocked);
      ++blocked_;
    }
  }
  if (!inside_map || static_cast<std::int32_t>(++block_row_) > r1) {
    block_row_ = 0xffffffffu;
    if (++block_capsule_ == capsules_) phase_ = Phase::Seed;
  }
}

// A segment (connector or shortcut) that comes within a capsule's radius of its axis.
bool RouteSearch::hits_obstacle(Point2 a, Point2 b) const {
  for (std::uint32_t i = 0; i < capsules_; ++i) {
    const Capsule& c = capsule_[i];
    if (timed_) {
      if (timed_hit(c, a, b, 0.0f)) return true;
      continue;
    }
    if (dist2_segments(a.n, a.e, b.n, b.e, c.an, c.ae, c.bn, c.be) < c.r * c.r) return true;
  }
  return false;
}

// When the vehicle passes p, the plan filling the window at its speed: the share of the
// straight-line distances from the start and to the goal (RouteObstacles::timed).
float RouteSearch::pass_time(Point2 p) const {
  const float dsn = p.n - timed_start_.n, dse = p.e - timed_start_.e;
  const float dgn = p.n - goal_.n, dge = p.e - goal_.e;
  const float ds = fm::sqrtf(dsn * dsn + dse * dse), dg = fm::sqrtf(dgn * dgn + dge * dge);
  const float share = ds + dg > 0.0f ? ds / (ds + dg) : 0.0f;
  return timed_t0_s_ + timed_pace_s_ * share;
}

// The segment a-b (a point when a == b) against the obstacle while the vehicle flies it, from
// t(a) to t(b) at a constant pace: the closest approach of the vehicle to the forecast's centre
// (their relative motion is linear, in two pieces where the forecast's horizon holds the centre)
// within the boundary at the piece's later time (it only grows) plus the margin, at most the
// capsule's room at the start and the goal; plus `extra` (a node: the inflation of
// RouteObstacles::inflate_nodes, as in the untimed passes).
bool RouteSearch::timed_hit(const Capsule& c, Point2 a, Point2 b, float extra) const {
  const world::ObstacleForecast& f = c.forecast;
  const bool point = b.n == a.n && b.e == a.e;
  const float ta = pass_time(a), tb = point ? ta : pass_time(b);
  const float t_hold = f.t0_s + f.horizon_s;  // the centre is held from here on
  float cuts[3] = {ta, tb, tb};
  std::uint32_t pieces = 1;
  if (!point && ta < t_hold && t_hold < tb) {
    cuts[1] = t_hold;
    pieces = 2;
  }
  const float span = tb - ta;
  for (std::uint32_t k = 0; k < pieces; ++k) {
    const float t_s = cuts[k], t_e = cuts[k + 1];
    const float u_s = span > 0.0f ? (t_s - ta) / span : 0.0f, u_e = span > 0.0f ? (t_e - ta) / span : 0.0f;
    const Vec3f cs = f.centre_at(t_s), ce = f.centre_at(t_e);
    const float sn = a.n + u_s * (b.n - a.n) - cs.x(), se = a.e + u_s * (b.e - a.e) - cs.y();
    const float en = a.n + u_e * (b.n - a.n) - ce.x(), ee = a.e + u_e * (b.e - a.e) - ce.y();
    // The vehicle may pass up to slack_s later or earlier: the centre moves |v| slack_s at most.
    const float speed = fm::sqrtf(f.velocity_mps.x() * f.velocity_mps.x() + f.velocity_mps.y() * f.velocity_mps.y());
    float r = f.boundary_at(t_e + timed_slack_s_) + speed * timed_slack_s_ + timed_margin_m_;
    r = (c.room < r ? c.room : r) + extra;
    if (r > 0.0f && dist2_point_segment(0.0f, 0.0f, sn, se, en, ee) < r * r) return true;
  }
  return false;
}

// --- geometry and time of one leg ------------------------------------------------------------

bool RouteSearch::segment_clear(const world::CoastMap& coast, float a_north_m, float a_east_m, float b_north_m,
                                float b_east_m, float margin_m, int depth) {
  if (!coast.ready()) return false;
  const float da = coast.clearance_m(a_north_m, a_east_m) - margin_m;
  const float db = coast.clearance_m(b_north_m, b_east_m) - margin_m;
  return clear_rec(coast, a_north_m, a_east_m, da, b_north_m, b_east_m, db, margin_m, depth);
}

bool RouteSearch::clear(Point2 a, Point2 b, float margin_m) const {
  return segment_clear(*coast_, a.n, a.e, b.n, b.e, margin_m, kBisectDepth);
}

// Time to fly a -> b at the search depth: on each piece the vehicle crabs so that V h + c points
// along the leg, ground speed s = c.t + sqrt(V^2 - |c - (c.t) t|^2) (docs/model.md, as the cost); a
// piece with no real root or s <= the floor makes the leg unflyable (+inf).
float RouteSearch::leg_time_s(Point2 a, Point2 b) const {
  const float dn = b.n - a.n, de = b.e - a.e;
  const float len = fm::sqrtf(dn * dn + de * de);
  if (!(len > kTinyLegM)) return 0.0f;
  const float v2 = speed_mps_ * speed_mps_;
  if (current_ == nullptr) return len / speed_mps_;
  const float tn = dn / len, te = de / len;
  const float piece_m = kPieceBlocks * static_cast<float>(block_) * map_cell_m_;
  int pieces = len <= piece_m ? 1 : static_cast<int>(len / piece_m) + 1;
  if (pieces > kMaxPieces) pieces = kMaxPieces;
  const float inv = 1.0f / static_cast<float>(pieces);
  const float piece_len = len * inv;
  float t = 0.0f;
  for (int i = 0; i < pieces; ++i) {
    const float f = (static_cast<float>(i) + 0.5f) * inv;
    const Vec3f c = current_->sample(a.n + f * dn, a.e + f * de, depth_m_);
    const float cpar = c.x() * tn + c.y() * te;
    const float pn = c.x() - cpar * tn, pe = c.y() - cpar * te;
    const float disc = v2 - (pn * pn + pe * pe + c.z() * c.z());
    const float s = disc >= 0.0f ? cpar + fm::sqrtf(disc) : -1.0f;
    if (!(s > kGroundSpeedFloorMps)) return kInf;
    t += piece_len / s;
  }
  return t;
}

// --- the binary heap, ordered by (time to go, node index): a total order, so the expansion
// sequence (and every bit of the result) does not depend on how the work is sliced -------------

bool RouteSearch::less(std::uint16_t a, std::uint16_t b) const {
  return time_[a] < time_[b] || (time_[a] == time_[b] && a < b);
}

void RouteSearch::sift_up(std::uint32_t i) {
  const std::uint16_t id = heap_[i];
  while (i > 0) {
    const std::uint32_t p = (i - 1) / 2;
    if (!less(id, heap_[p])) break;
    heap_[i] = heap_[p];
    heap_pos_[heap_[i]] = static_cast<std::uint16_t>(i);
    i = p;
  }
  heap_[i] = id;
  heap_pos_[id] = static_cast<std::uint16_t>(i);
}

void RouteSearch::sift_down(std::uint32_t i) {
  const std::uint16_t id = heap_[i];
  for (;;) {
    const std::uint32_t l = 2 * i + 1;
    if (l >= heap_size_) break;
    std::uint32_t c = l;
    if (l + 1 < heap_size_ && less(heap_[l + 1], heap_[l])) c = l + 1;
    if (!less(heap_[c], id)) break;
    heap_[i] = heap_[c];
    heap_pos_[heap_[i]] = static_cast<std::uint16_t>(i);
    i = c;
  }
  heap_[i] = id;
  heap_pos_[id] = static_cast<std::uint16_t>(i);
}

void RouteSearch::heap_push_or_decrease(std::uint16_t id) {
  if (heap_pos_[id] == kNoNode) {
    heap_[heap_size_] = id;
    sift_up(heap_size_++);
  } else {
    sift_up(heap_pos_[id]);
  }
}

std::uint16_t RouteSearch::heap_pop() {
  const std::uint16_t top = heap_[0];
  --heap_size_;
  if (heap_size_ > 0) {
    heap_[0] = heap_[heap_size_];
    sift_down(0);
  }
  heap_pos_[top] = kNoNode;
  return top;
}

// --- queries ----------------------------------------------------------------------------------

// The best way from a position to the goal: a connector to a labelled node within reach plus its
// time to go (ties: the lower node index), or the straight line when it is clear and not slower.
// In steps (RouteTracer): scan_begin(), scan_block() for each of the kScanBlocks blocks within
// reach in row-major order, scan_end().
RouteError RouteSearch::scan_begin(const Vec3f& from_m, Scan& s) const {
  s = Scan{};
  if (!configured_ || outcome_ != RouteOutcome::Ready) {
    s.best.error = !configured_ ? RouteError::NotConfigured
                                : (outcome_ == RouteOutcome::Failed ? error_ : RouteError::NotSearched);
    return s.best.error;
  }
  s.best.error = locate(from_m, s.br, s.bc);
  s.p = Point2{from_m.x(), from_m.y()};
  return s.best.error;
}

void RouteSearch::scan_block(int k, Scan& s) const {
  const std::int32_t dr = k / (2 * kRouteReachBlocks + 1) - kRouteReachBlocks;
  const std::int32_t dc = k % (2 * kRouteReachBlocks + 1) - kRouteReachBlocks;
  const std::int32_t rr = static_cast<std::int32_t>(s.br) + dr, cc = static_cast<std::int32_t>(s.bc) + dc;
  if (rr < 0 || cc < 0 || rr >= grid_rows_ || cc >= grid_cols_) return;
  const std::uint32_t j = static_cast<std::uint32_t>(rr) * grid_cols_ + static_cast<std::uint32_t>(cc);
  if (rep_[j] == kNoRep || (parent_[j] & kBlocked) != 0) return;
  const Point2 q = rep_point(j);
  if (!clear(s.p, q, end_margin_m_) || hits_obstacle(s.p, q)) return;
  s.node_seen = true;
  if (!(time_[j] < kInf)) return;
  s.labelled_seen = true;
  const float total = leg_time_s(s.p, q) + time_[j];
  if (total < s.best.grid_time_s) {  // j runs in increasing order: a tie keeps the lower index
    s.best.grid_time_s = total;
    s.best.node = static_cast<std::uint16_t>(j);
  }
}

void RouteSearch::scan_end(Scan& s) const {
  Best& best = s.best;
  const bool line_clear = clear(s.p, goal_, end_margin_m_) && !hits_obstacle(s.p, goal_);
  const float line_s = line_clear ? leg_time_s(s.p, goal_) : kInf;
  best.direct = line_s <= best.grid_time_s && line_s < kInf;
  best.time_s = best.direct ? line_s : best.grid_time_s;
  if (!(best.time_s < kInf)) {
    if (line_clear || s.labelled_seen)
      best.error = RouteError::Unflyable;
    else
      best.error = s.node_seen ? RouteError::NotConnected : RouteError::NoNodeInReach;
  }
}

RouteSearch::Best RouteSearch::connect(const Vec3f& from_m) const {
  Scan s;
  if (scan_begin(from_m, s) != RouteError::None) return s.best;
  for (int k = 0; k < kScanBlocks; ++k) scan_block(k, s);
  scan_end(s);
  return s.best;
}

RouteArrival RouteSearch::arrival(const Vec3f& from_m) const {
  const Best b = connect(from_m);
  RouteArrival a;
  a.error = b.error;
  if (b.error != RouteError::None) return a;
  a.time_s = b.time_s;
  a.grid_time_s = b.grid_time_s;
  a.direct = b.direct;
  a.node = b.node;
  return a;
}

namespace {
// Appends a vertex with its distance and time from the previous one; false when full. A vertex
// within kTinyLegM of the previous one (a start or goal on a node's point) is merged into it,
// keeping the start's and the goal's exact positions.
bool append(Route& out, float n, float e, float leg_s) {
  const std::uint16_t i = out.count;
  if (i > 0 && std::fabs(n - out.vertex_m[i - 1].x()) + std::fabs(e - out.vertex_m[i - 1].y()) <= kTinyLegM) {
    if (i > 1) out.vertex_m[i - 1] = Vec3f(n, e, 0.0f);
    return true;
  }
  if (i >= cap::kRouteMaxVertices) return false;
  out.vertex_m[i] = Vec3f(n, e, 0.0f);
  if (i == 0) {
    out.s_m[0] = 0.0f;
    out.t_s[0] = 0.0f;
  } else {
    const float dn = n - out.vertex_m[i - 1].x(), de = e - out.vertex_m[i - 1].y();
    out.s_m[i] = out.s_m[i - 1] + fm::sqrtf(dn * dn + de * de);
    out.t_s[i] = out.t_s[i - 1] + leg_s;
  }
  ++out.count;
  return true;
}
}  // namespace

Status RouteSearch::trace(const Vec3f& from_m, Route& out) const {
  RouteTracer t;
  if (t.begin(*this, from_m, out) != Status::Ok) return t.status();
  while (!t.finished()) (void)t.step(0xffffffffu);
  return t.status();
}

// --- the trace in steps ----------------------------------------------------------------------

Status RouteTracer::begin(const RouteSearch& search, const Vec3f& from_m, Route& out) {
  search_ = &search;
  out_ = &out;
  out.count = 0;
  out.grid_time_s = 0.0f;
  from_n_ = from_m.x();
  from_e_ = from_m.y();
  from_z_ = from_m.z();
  block_k_ = 0;
  ops_ = 0;
  phase_ = Phase::Connect;
  const RouteError e = search.scan_begin(from_m, scan_);
  out.error = e;
  if (e != RouteError::None) done(e);
  return finished() ? status_ : Status::Ok;
}

void RouteTracer::done(RouteError e) {
  out_->error = e;
  if (e != RouteError::None) out_->count = 0;
  status_ = to_status(e);
  phase_ = Phase::Done;
}

std::uint32_t RouteTracer::step(std::uint32_t max_ops) {
  std::uint32_t n = 0;
  while (n < max_ops && active()) {
    switch (phase_) {
      case Phase::Connect: connect_op(); break;
      case Phase::Shortcut: shortcut_op(); break;
      case Phase::Finish: finish_op(); break;
      case Phase::Idle:
      case Phase::Done: break;  // not reached: active()
    }
    ++n;
  }
  ops_ += n;
  return n;
}

// One block of the connector scan, or (after the last) the straight line and the start of the
// route: the start's vertex, and the first grid node the shortcuts look along from.
void RouteTracer::connect_op() {
  const RouteSearch& rs = *search_;
  if (block_k_ < RouteSearch::kScanBlocks) {
    rs.scan_block(block_k_++, scan_);
    return;
  }
  rs.scan_end(scan_);
  const RouteSearch::Best& best = scan_.best;
  if (best.error != RouteError::None) {
    done(best.error);
    return;
  }
  out_->grid_time_s = best.grid_time_s;
  (void)append(*out_, from_n_, from_e_, 0.0f);
  if (best.direct) {
    phase_ = Phase::Finish;
    return;
  }
  anchor_ = RouteSearch::Point2{from_n_, from_e_};
  anchor_togo_ = best.grid_time_s;
  anchor_is_start_ = true;
  prev_ = best.node;  // kNoNode stands for the goal
  steps_ = 1;
  guard_ = rs.nodes() + 1;  // a parent chain never revisits a node
  phase_ = prev_ != RouteSearch::kNoNode ? Phase::Shortcut : Phase::Finish;
}

// Line-of-sight shortcutting of the grid route start -> nodes -> goal (string pulling), one grid
// point per operation: from each anchor, the route goes straight to the farthest of the next grid
// points (at most kShortcutWindow edges on) that it sees by a clear segment without losing time
// against the grid route between them; the first point that fails becomes the next anchor's
// successor. Each grid point is tested at most twice. Shortcuts that touch the start or the goal
// need end_margin_m, the others margin_m.
void RouteTracer::shortcut_op() {
  const RouteSearch& rs = *search_;
  --guard_;
  const std::uint8_t code = rs.parent_[prev_] & kParentMask;
  const std::uint32_t cand =
      code == kParentGoal
          ? RouteSearch::kNoNode
          : static_cast<std::uint32_t>(static_cast<std::int32_t>(prev_) +
                                       static_cast<std::int32_t>(kDir[code].dr) * rs.grid_cols_ + kDir[code].dc);
  const RouteSearch::Point2 q = cand == RouteSearch::kNoNode ? rs.goal_ : rs.rep_point(cand);
  const float q_togo = cand == RouteSearch::kNoNode ? 0.0f : rs.time_[cand];
  const float m = (anchor_is_start_ || cand == RouteSearch::kNoNode) ? rs.end_margin_m_ : rs.margin_m_;
  if (steps_ < kShortcutWindow && rs.clear(anchor_, q, m) && !rs.hits_obstacle(anchor_, q) &&
      rs.leg_time_s(anchor_, q) <= anchor_togo_ - q_togo + kShortcutSlack * anchor_togo_) {
    prev_ = cand;
    ++steps_;
  } else {
    const RouteSearch::Point2 pp = rs.rep_point(prev_);
    if (!append(*out_, pp.n, pp.e, rs.leg_time_s(anchor_, pp))) {
      done(RouteError::TooManyVertices);
      return;
    }
    anchor_ = pp;
    anchor_togo_ = rs.time_[prev_];
    anchor_is_start_ = false;
    prev_ = cand;
    steps_ = 1;
  }
  if (prev_ == RouteSearch::kNoNode || guard_ == 0) phase_ = Phase::Finish;
}

// The goal's vertex, then the depths: linear in distance from the start's to the rendezvous
// point's.
void RouteTracer::finish_op() {
  const RouteSearch& rs = *search_;
  Route& out = *out_;
  const float leg_s = scan_.best.direct ? scan_.best.time_s : rs.leg_time_s(anchor_, rs.goal_);
  if (!append(out, rs.goal_.n, rs.goal_.e, leg_s)) {
    done(RouteError::TooManyVertices);
    return;
  }
  const float total = out.s_m[out.count - 1];
  for (std::uint16_t i = 0; i < out.count; ++i) {
    const float f = total > 0.0f ? out.s_m[i] / total : 1.0f;
    out.vertex_m[i].z() = from_z_ + f * (rs.goal_depth_m_ - from_z_);
  }
  done(RouteError::None);
}

float RouteSearch::node_time_s(std::uint32_t i) const {
  if (outcome_ == RouteOutcome::None || i >= nodes()) return kInf;
  return time_[i];
}

Result<Vec3f> RouteSearch::node_point(std::uint32_t i) const {
  if (!grid_ready_ || coast_ == nullptr || i >= nodes()) return Status::OutOfRange;
  if (rep_[i] == kNoRep) return Status::Empty;
  const Point2 p = rep_point(i);
  return Vec3f(p.n, p.e, depth_m_);
}

}  // namespace rdv::plan
