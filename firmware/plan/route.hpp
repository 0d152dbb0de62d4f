// plan/route.hpp — the route front-end (issue 15; docs/planner.md "Route front-end"): a
// time-optimal search over the coast distance field, in the current estimate and with a margin
// to the coast, that gives every point of the rendezvous point's water its earliest arrival time
// and the route from there, for seeding the optimizers and for an honest "impossible".
// With avoid(), the search also keeps clear of the tracked obstacles (capsules over the mission's
// window; docs/planner.md "Obstacles in the route").
// Owns: a block grid of the coast map (one node per block of b x b cells, at the block's clearest
// water cell), its static edge mask (built once per map), and a backward Dijkstra from the
// rendezvous point (time to go and parent of every node), all in member arrays sized by
// cap::kRouteMaxNodes, and the obstacle capsules (cap::kMaxTracks). Never: allocates, reads the
// clock, changes the world, or does more than the given number of node operations per step().
//
// Use: configure() once; begin(goal, ...) per rendezvous point or current update; optionally
// avoid(obstacles, ...) right after begin(); step() in scheduler slices until finished(); then
// arrival() and trace() from any position, as often as wanted (they read the finished search and
// do not change it); RouteTracer is trace() in scheduler slices.
#pragma once
#include <cstdint>

#include "firmware/core/capacity.hpp"
#include "firmware/core/math.hpp"
#include "firmware/core/status.hpp"
#include "firmware/world/coast_map.hpp"
#include "firmware/world/current_field.hpp"
#include "firmware/world/obstacle_forecast.hpp"

namespace rdv::plan {

// A 16-connected grid route overestimates the any-angle time by at most 1 / cos(13.28 deg) - 1
// = 2.75 % (half the widest gap between edge directions, 0 and 26.57 deg). Measured
// (docs/planner.md "Route front-end"): grid routes up to 2.69 % in open water and 2.76 % round an
// island, traced (shortcut) routes up to 0.72 %. The planner may call a rendezvous unreachable in
// time only when the route's time exceeds (Tr + eps) by more than this fraction.
inline constexpr float kRouteTimeTolerance = 0.03f;
// The planner's test for "unreachable in time": the route's earliest arrival exceeds the latest
// acceptable one (Tr + eps) by more than the grid's bias.
inline bool unreachable_in_time(float earliest_arrival_s, float latest_arrival_s) {
  return earliest_arrival_s > latest_arrival_s * (1.0f + kRouteTimeTolerance);
}

struct RouteConfig {
  float speed_mps = 2.5f;  // V through the water (VehicleLimits::speed_mps)
  // Nodes and grid edges clear the coast by this: the cost's coast margin (20 m) plus 10 m of room
  // for the B-spline, which cuts corners of the route it is seeded from.
  float margin_m = 30.0f;
  // The connectors from a start or rendezvous point to the grid (and shortcuts that touch one)
  // only need the cost's own margin: the mission's points may lie closer to the coast than margin_m.
  float end_margin_m = 20.0f;
  // Node budget in [kRouteMinNodes, cap::kRouteMaxNodes]: fewer nodes give coarser blocks and a
  // faster search. The block factor is the smallest b with ceil(rows/b) * ceil(cols/b) <= this.
  std::uint32_t max_nodes = cap::kRouteMaxNodes;
};
inline constexpr std::uint32_t kRouteMinNodes = 16;

// Why a search or a query has no answer (finer than Status; to_status() maps it).
enum class RouteError : std::uint8_t {
  None,
  NotConfigured,    // configure() not called or failed                   (NotReady)
  MapNotReady,      // the coast map has no raster                         (NotReady)
  NotFinite,        // NaN or infinite coordinate or depth                 (NotFinite)
  OutsideMap,       // the point lies outside the map's extent             (OutOfRange)
  OnLand,           // the point is on land                                (InvalidArgument)
  TooCloseToCoast,  // in water, but nearer the coast than end_margin_m    (InvalidArgument)
  MapTooLarge,      // max_nodes would need blocks above cap::kRouteMaxBlock (OutOfRange)
  NoNodeInReach,    // no grid node is reachable from the point by a clear segment: a pocket
                    // narrower than the route margin (Infeasible)
  NotConnected,     // the point's water does not reach the rendezvous point's: the rendezvous
                    // point cannot be reached by water (Infeasible)
  Unflyable,        // connected, but the current is too strong on every connector (Infeasible)
  NotSearched,      // a query before the search finished                  (NotReady)
  TooManyVertices,  // the route needs more than cap::kRouteMaxVertices vertices (Full)
};
const char* to_string(RouteError e);
Status to_status(RouteError e);

enum class RouteOutcome : std::uint8_t { None, Searching, Ready, Failed };
const char* to_string(RouteOutcome o);

// The tracked obstacles as the route sees them (avoid()): each forecast over the mission's
// window [t0_s, t1_s] is a capsule, the segment its centre sweeps (a forecast holds its centre
// beyond its horizon, so a quasi-static track is a disc and a moving one a short sweep) with
// radius its largest 2-sigma boundary on the window plus margin_m.
struct RouteObstacles {
  const world::ObstacleForecast* forecasts = nullptr;
  std::uint32_t count = 0;        // at most cap::kMaxTracks are used
  float t0_s = 0.0f;              // mission time of the start
  float t1_s = 0.0f;              // latest arrival (t0 + Tr + eps)
  float margin_m = 0.0f;          // added to each boundary
  Vec3f start_m = Vec3f::Zero();  // a capsule is shrunk to leave the start and the goal outside it
  // > 0: each capsule's boundary is taken at the latest time the vehicle can still be near it,
  // t1 less the time from the capsule's edge to the goal at this speed, not at t1: the cost
  // checks each segment against the boundary at its own time, and a quasi-static boundary grows
  // by 2 sigma_v per second (0.04 m/s in bench_plan's instances), so at t1 it closes passages the
  // vehicle passes long before. A following current can make the vehicle faster than this, so
  // the capsule may then be a little small: it only shapes seeds. 0: the boundary at t1.
  float latest_speed_mps = 0.0f;
  // true: a node is closed within a capsule's radius plus half the longest grid edge, so that no
  // grid edge crosses the capsule. false: within the radius only (a grid edge may then cut a
  // capsule's rim by up to half its length, 29 m at b = 2 on 10 m cells; connectors and shortcuts
  // are still tested exactly): the planner's last obstacle pass, where the inflation closed every
  // passage and the alternative is a route through the obstacles.
  bool inflate_nodes = true;
  // 0: the closed nodes are hard (no edge into them is taken). > 0: soft, the planner's last
  // obstacle pass, where the hard capsules left the start without a route: an edge into or out of
  // a closed node is taken, its time counted (1 + crossing_weight x (closed ends) / 2) times, so the
  // search connects wherever the coast does and crosses as few closed nodes as it can (at most a
  // detour of crossing_weight times the crossing's own time is preferred to it). The traced route's
  // times are the real ones; the search's times to go (and arrival()'s) include the weight.
  float crossing_weight = 0.0f;
  // true: each obstacle is taken at the time the vehicle passes (the planner's soft pass), not
  // over the whole window: the plan fills the window at the vehicle's speed, so a point p is
  // passed at about t(p) = t0 + (t1 - t0) |p - start| / (|p - start| + |p - goal|) (its share of
  // the straight-line distances). A node is closed when it lies within the forecast's boundary
  // at t(p) plus margin_m of its centre at t(p); a connector or shortcut a-b, flown from t(a) to
  // t(b) at a constant pace, when its closest approach to the moving centre is within the
  // boundary (at the later time) plus margin_m. The radius is still at most the room the start
  // and the goal leave (as for a capsule), and the inflation of inflate_nodes applies to nodes.
  // It only shapes seeds (the cost checks each segment at its own time).
  bool timed = false;
  // The timed pass's pace: the plan arrives at t0 + pace_s (the planner: Tr, which the window's
  // cost aims at). 0 (the default): at t1.
  float pace_s = 0.0f;
  // How much earlier or later than t(p) the vehicle may pass (the planner: eps): the obstacle is
  // taken at its boundary pace_slack_s later, within its speed x pace_slack_s of its centre at t(p).
  float pace_slack_s = 0.0f;
};

// The earliest arrival at the rendezvous point from one position.
struct RouteArrival {
  RouteError error = RouteError::NotSearched;  // None: the times below hold
  float time_s = 0.0f;                         // best of the grid route and the straight line to the point (if clear)
  float grid_time_s = 0.0f;                    // through the grid nodes only (+inf when only the straight line exists)
  bool direct = false;                         // time_s is the straight line's
  std::uint16_t node = 0xffffu;                // the first grid node of the grid route
};

// A traced route: a polyline from the start to the rendezvous point, simplified by line-of-sight
// shortcuts, with the time and distance from the start at each vertex. Depth runs linearly in
// distance from the start's to the point's (the search itself is horizontal).
struct Route {
  RouteError error = RouteError::NotSearched;
  std::uint16_t count = 0;
  Vec3f vertex_m[cap::kRouteMaxVertices];
  float t_s[cap::kRouteMaxVertices] = {};  // time from the start (current-aware, see leg time)
  float s_m[cap::kRouteMaxVertices] = {};  // horizontal distance from the start
  float grid_time_s = 0.0f;                // the grid route's time before shortcutting

  float time_s() const { return count > 0 ? t_s[count - 1] : 0.0f; }
  float length_m() const { return count > 0 ? s_m[count - 1] : 0.0f; }
  // The position at time t (or horizontal distance s) from the start, linear within a segment,
  // clamped to the route's ends. Empty for an empty route, NotFinite for a NaN argument.
  Result<Vec3f> at_time(float t_s) const;
  Result<Vec3f> at_distance(float s_m) const;
  // Time from the start at distance s (the remaining time from there is time_s() minus this).
  Result<float> time_at_distance(float s_m) const;
};

class RouteTracer;

// Connectors reach the nodes of the blocks within this many blocks of a point's own block.
inline constexpr int kRouteReachBlocks = 2;

class RouteSearch {
 public:
  static constexpr std::uint16_t kNoNode = 0xffffu;

  // Checks the configuration (finite positive speed and margins, end_margin_m <= margin_m,
  // max_nodes in range); a change of margin or node budget drops the prepared grid.
  Status configure(const RouteConfig& config);
  RouteConfig config() const;

  // Starts a search towards goal_m: the point is checked (finite, inside the map, at least
  // end_margin_m from the coast) and the per-search arrays reset (O(nodes) plain stores). Currents
  // are sampled at depth_m for the whole search (the planner passes the mean of the start and
  // goal depths); `current` may be null (still water). Both objects must outlive the search and
  // not change during it (a current update is a new begin()). The grid of `coast` is prepared by
  // the first steps, unless it is already prepared for this map and configuration.
  Status begin(const Vec3f& goal_m, float depth_m, const world::CoastMap& coast, const world::CurrentField* current);
  // Makes the search begun last keep clear of the obstacles (docs/planner.md "Obstacles in the
  // route"): nodes within a capsule's radius plus half the longest grid edge are closed (so no
  // grid edge crosses a capsule), and connectors and shortcuts must clear the capsules. A capsule
  // that would hold the start or the goal (or the nodes next to them) is shrunk to leave them out,
  // and dropped when nothing is left. O(count) here; the closing is sliced (one obstacle row of
  // nodes per node operation). InvalidArgument for a null array with a count, NotReady unless a
  // search was just begun; a non-finite forecast is skipped.
  Status avoid(const RouteObstacles& obstacles);
  std::uint32_t obstacles_avoided() const { return capsules_; }
  bool soft_obstacles() const { return capsules_ > 0 && crossing_weight_ > 0.0f; }
  std::uint32_t blocked_nodes() const { return blocked_; }
  // At most max_work node operations: one grid node prepared (representative, then edge mask) or
  // one node expanded (Dijkstra), plus one for connecting the goal. Returns how many it did
  // (0 when finished). Any sequence of slice sizes gives the same bits as one call.
  std::uint32_t step(std::uint32_t max_work);
  bool finished() const { return outcome_ == RouteOutcome::Ready || outcome_ == RouteOutcome::Failed; }
  RouteOutcome outcome() const { return outcome_; }
  // Why begin() or the search failed (NotConfigured before a successful configure()).
  RouteError error() const { return configured_ ? error_ : RouteError::NotConfigured; }

  // The earliest arrival from `from_m` (depth ignored): the grid route through one of the nodes
  // within kRouteReachBlocks blocks that a clear connector reaches, or the straight line if it is
  // clear and faster.
  RouteArrival arrival(const Vec3f& from_m) const;
  // The route from `from_m` into `out` (out.error says why there is none; the Status is
  // to_status(out.error)). Work: O(grid route length) segment tests, in one call: RouteTracer
  // does the same in bounded slices (the same bits).
  Status trace(const Vec3f& from_m, Route& out) const;

  // The segment test of the route (and of the cost): a-b clears the coast by margin_m when
  // (d(a) - m) + (d(b) - m) >= |dn| + |de| (the field's L1 Lipschitz bound), bisected up to
  // `depth` levels; a piece not certified at the deepest level counts as not clear.
  static bool segment_clear(const world::CoastMap& coast, float a_north_m, float a_east_m, float b_north_m,
                            float b_east_m, float margin_m, int depth);

  // The grid, for tests, the benchmark and plots.
  bool grid_ready() const { return grid_ready_; }
  void invalidate_grid() { grid_ready_ = false; }
  std::uint8_t block() const { return block_; }
  std::uint16_t grid_rows() const { return grid_rows_; }
  std::uint16_t grid_cols() const { return grid_cols_; }
  std::uint32_t nodes() const { return static_cast<std::uint32_t>(grid_rows_) * grid_cols_; }
  std::uint32_t valid_nodes() const { return valid_nodes_; }
  std::uint32_t edges() const { return edges_; }  // undirected, valid
  std::uint32_t labelled_nodes() const { return labelled_; }
  std::uint32_t expansions() const { return expansions_; }
  // Time to go from node i's representative point (+inf when not labelled or out of range).
  float node_time_s(std::uint32_t i) const;
  // Representative point of node i; OutOfRange for an index beyond the grid, Empty for no node.
  Result<Vec3f> node_point(std::uint32_t i) const;

 private:
  friend class RouteTracer;
  enum class Phase : std::uint8_t { Idle, Represent, Link, Block, Seed, Expand, Done };
  struct Point2 {
    float n, e;
  };
  // A connection from a position to the goal: a labelled node within reach, or the line.
  struct Best {
    RouteError error = RouteError::None;
    float time_s = __builtin_huge_valf();
    float grid_time_s = __builtin_huge_valf();
    std::uint16_t node = kNoNode;
    bool direct = false;
  };
  // connect() in steps (RouteTracer): the blocks within reach one by one, then the line.
  struct Scan {
    Best best;
    Point2 p{0.0f, 0.0f};
    std::uint32_t br = 0, bc = 0;
    bool node_seen = false, labelled_seen = false;
  };
  static constexpr int kScanBlocks = (2 * kRouteReachBlocks + 1) * (2 * kRouteReachBlocks + 1);

  static constexpr std::size_t kN = cap::kRouteMaxNodes;

  void prepare_node(std::uint32_t i);
  void link_node(std::uint32_t i);
  void block_row();
  bool hits_obstacle(Point2 a, Point2 b) const;
  void seed_goal();
  void expand();
  void fail(RouteError e);
  Point2 rep_point(std::uint32_t i) const;
  float leg_time_s(Point2 a, Point2 b) const;
  bool clear(Point2 a, Point2 b, float margin_m) const;
  RouteError locate(const Vec3f& p, std::uint32_t& block_row, std::uint32_t& block_col) const;
  Best connect(const Vec3f& from_m) const;
  RouteError scan_begin(const Vec3f& from_m, Scan& s) const;
  void scan_block(int k, Scan& s) const;
  void scan_end(Scan& s) const;
  bool less(std::uint16_t a, std::uint16_t b) const;
  void heap_push_or_decrease(std::uint16_t id);
  std::uint16_t heap_pop();
  void sift_up(std::uint32_t i);
  void sift_down(std::uint32_t i);
  bool same_grid(const world::CoastMap& coast) const;

  // Every member starts at zero, so that a static RouteSearch lands in .bss (not in .data, which
  // would also cost its size in flash): the configuration is kept field by field.
  float speed_mps_ = 0.0f;
  float margin_m_ = 0.0f;
  float end_margin_m_ = 0.0f;
  std::uint32_t max_nodes_ = 0;
  bool configured_ = false;
  // The world of the current search.
  const world::CoastMap* coast_ = nullptr;
  const world::CurrentField* current_ = nullptr;
  Point2 goal_{0.0f, 0.0f};
  float goal_depth_m_ = 0.0f;
  float depth_m_ = 0.0f;

  // The grid and what it was prepared for (map geometry and configuration).
  bool grid_ready_ = false;
  const world::CoastMap* grid_map_ = nullptr;
  std::uint16_t map_rows_ = 0, map_cols_ = 0;
  float map_cell_m_ = 0.0f, map_south_m_ = 0.0f, map_west_m_ = 0.0f;
  std::uint32_t map_water_cells_ = 0;
  float grid_margin_m_ = 0.0f;
  std::uint32_t grid_max_nodes_ = 0;
  std::uint8_t block_ = 0;
  std::uint16_t grid_rows_ = 0, grid_cols_ = 0;
  std::uint32_t valid_nodes_ = 0;
  std::uint32_t edges_ = 0;

  // Search state.
  Phase phase_ = Phase::Idle;
  RouteOutcome outcome_ = RouteOutcome::None;
  RouteError error_ = RouteError::None;
  std::uint32_t cursor_ = 0;  // next node of the Represent / Link phase
  std::uint32_t heap_size_ = 0;
  std::uint32_t labelled_ = 0;
  std::uint32_t expansions_ = 0;

  // The capsules of avoid() (a -> b, radius r) and the sliced closing of nodes: capsule
  // block_capsule_, grid row block_row_ of its bounding box.
  // room: the radius allowed by the start and the goal; forecast: the obstacle (timed passes).
  struct Capsule {
    float an, ae, bn, be, r, room;
    world::ObstacleForecast forecast;
  };
  // The timed pass (RouteObstacles::timed): when the vehicle passes p, and the obstacle there.
  float pass_time(Point2 p) const;
  bool timed_hit(const Capsule& c, Point2 a, Point2 b, float extra) const;
  Capsule capsule_[cap::kMaxTracks] = {};
  std::uint32_t capsules_ = 0;
  bool timed_ = false;  // RouteObstacles::timed of the last avoid()
  float timed_t0_s_ = 0.0f, timed_pace_s_ = 0.0f, timed_slack_s_ = 0.0f, timed_margin_m_ = 0.0f;
  Point2 timed_start_{0.0f, 0.0f};
  bool inflate_nodes_ = true;     // RouteObstacles::inflate_nodes of the last avoid()
  float crossing_weight_ = 0.0f;  // RouteObstacles::crossing_weight of the last avoid()
  std::uint32_t blocked_ = 0;
  std::uint32_t block_capsule_ = 0;
  std::uint32_t block_row_ = 0;
  Phase after_grid_ = Phase::Seed;  // Block when there are capsules

  // Per node: representative cell offset in its block (row << 4 | col; 0xff = no node), edge mask
  // (bit k: the edge in direction k is clear), time to go, parent (direction code | closed flag |
  // blocked-by-an-obstacle flag),
  // and the binary heap with each node's place in it. 12 bytes per node.
  std::uint8_t rep_[kN] = {};
  std::uint16_t mask_[kN] = {};
  float time_[kN] = {};
  std::uint8_t parent_[kN] = {};
  std::uint16_t heap_[kN] = {};
  std::uint16_t heap_pos_[kN] = {};
};

// RouteSearch::trace() as a resumable operation (issue 15 item 1: the front-end sliced like the
// optimizers; docs/planner.md "Search, slices, determinism"): begin(), then step(max_ops) in
// scheduler slices until finished(). One operation is one connector tested (25, the blocks within
// reach), the straight line (1), one shortcut candidate (at most one segment test of up to
// kShortcutWindow grid edges, the capsule tests and a leg time; the grid route's length of them)
// or the end (the goal's vertex and the depths, 1). Any sequence of slice sizes gives the bits
// of trace(), which is this in one call.
// Owns: the trace's cursor (104 bytes on the host). Never: allocates, changes the search, or does more
// than max_ops operations per step. The search and `out` must outlive the trace and the search
// must not be begun again during it.
class RouteTracer {
 public:
  // Starts tracing the route from from_m into out (cleared). Not Ok: finished at once with that
  // status (out.error says why; a search not finished is NotReady).
  Status begin(const RouteSearch& search, const Vec3f& from_m, Route& out);
  // At most max_ops operations; returns how many it did (0 when finished or never begun).
  std::uint32_t step(std::uint32_t max_ops);
  bool finished() const { return phase_ == Phase::Done; }
  bool active() const { return phase_ != Phase::Idle && phase_ != Phase::Done; }
  // Ok when the route is in `out`; to_status(out.error) otherwise; NotReady before finished().
  Status status() const { return finished() ? status_ : Status::NotReady; }
  std::uint32_t ops() const { return ops_; }  // operations since begin()

 private:
  enum class Phase : std::uint8_t { Idle, Connect, Shortcut, Finish, Done };
  void connect_op();
  void shortcut_op();
  void finish_op();
  void done(RouteError e);

  const RouteSearch* search_ = nullptr;
  Route* out_ = nullptr;
  float from_n_ = 0.0f, from_e_ = 0.0f, from_z_ = 0.0f;
  RouteSearch::Scan scan_{};
  int block_k_ = 0;  // next block of the connector scan
  // The shortcut's state: the anchor and its time to go, the grid point last seen from it.
  RouteSearch::Point2 anchor_{0.0f, 0.0f};
  float anchor_togo_ = 0.0f;
  bool anchor_is_start_ = false;
  std::uint32_t prev_ = 0, steps_ = 0, guard_ = 0;
  Phase phase_ = Phase::Idle;
  Status status_ = Status::NotReady;
  std::uint32_t ops_ = 0;
};

}  // namespace rdv::plan
