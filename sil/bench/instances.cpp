// sil/bench/instances.cpp — seeded planning instances on the default map (see instances.hpp).
#include "sil/bench/instances.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <queue>
#include <ctime>
#include <utility>

#include "firmware/core/rng.hpp"
#include "sil/ocean/obstacles_truth.hpp"

namespace rdv::sil::bench {

namespace {
double clock_ns(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<double>(ts.tv_sec) * 1e9 + static_cast<double>(ts.tv_nsec);
}
}  // namespace

Stopwatch::Stopwatch() : wall0_(clock_ns(CLOCK_MONOTONIC)), cpu0_(clock_ns(CLOCK_THREAD_CPUTIME_ID)) {}
double Stopwatch::wall_ns() const { return clock_ns(CLOCK_MONOTONIC) - wall0_; }
double Stopwatch::cpu_ns() const { return clock_ns(CLOCK_THREAD_CPUTIME_ID) - cpu0_; }

double median(std::vector<double> v) { return quantile(std::move(v), 0.5); }

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  if (i + 1 >= v.size()) return v.back();
  const double f = pos - static_cast<double>(i);
  return v[i] + f * (v[i + 1] - v[i]);
}

bool InstanceSet::init(const InstanceSpec& spec, std::string& error) {
  spec_ = spec;
  auto m = maps::load_map(maps::default_map_path());
  if (!m.ok()) {
    error = m.error();
    return false;
  }
  map_ = std::move(m.value());
  coast_ = std::make_unique<world::CoastMap>();  // 600 KB: on the heap of the host, not the stack
  const Status st = coast_->init(map_.view());
  if (st != Status::Ok) {
    error = std::string("CoastMap::init: ") + to_string(st);
    return false;
  }
  instances_.clear();
  for (int i = 0; i < spec_.count; ++i) instances_.push_back(make(i));
  return true;
}

// Shortest 8-connected path between the cells of a and b over cells whose clearance is at least
// path_clearance_m (Dijkstra, cell-centre lengths). +inf when they are not connected.
float InstanceSet::grid_path_m(const Vec3f& a, const Vec3f& b, std::vector<Vec3f>* polyline) const {
  const world::CoastMap& cm = *coast_;
  const int rows = cm.rows(), cols = cm.cols();
  const float cell = cm.cell_m();
  auto cell_of = [&](const Vec3f& p, int& r, int& c) {
    r = static_cast<int>((cm.north_m() - p.x()) / cell);
    c = static_cast<int>((p.y() - cm.west_m()) / cell);
    r = std::clamp(r, 0, rows - 1);
    c = std::clamp(c, 0, cols - 1);
  };
  int ra, ca, rb, cb;
  cell_of(a, ra, ca);
  cell_of(b, rb, cb);
  const std::size_t n = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
  std::vector<float> dist(n, std::numeric_limits<float>::infinity());
  std::vector<int> prev(n, -1);
  using Item = std::pair<float, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> pq;
  const int src = ra * cols + ca, dst = rb * cols + cb;
  dist[static_cast<std::size_t>(src)] = 0.0f;
  pq.push({0.0f, src});
  const float diag = cell * std::sqrt(2.0f);
  while (!pq.empty()) {
    const auto [d, u] = pq.top();
    pq.pop();
    if (d > dist[static_cast<std::size_t>(u)]) continue;
    if (u == dst) break;
    const int r = u / cols, c = u % cols;
    for (int dr = -1; dr <= 1; ++dr) {
      for (int dc = -1; dc <= 1; ++dc) {
        if (dr == 0 && dc == 0) continue;
        const int rr = r + dr, cc = c + dc;
        if (rr < 0 || rr >= rows || cc < 0 || cc >= cols) continue;
        if (cm.cell_clearance_m(static_cast<std::uint16_t>(rr), static_cast<std::uint16_t>(cc)) <
            spec_.path_clearance_m)
          continue;
        const int v = rr * cols + cc;
        const float nd = d + ((dr != 0 && dc != 0) ? diag : cell);
        if (nd < dist[static_cast<std::size_t>(v)]) {
          dist[static_cast<std::size_t>(v)] = nd;
          prev[static_cast<std::size_t>(v)] = u;
          pq.push({nd, v});
        }
      }
    }
  }
  if (polyline != nullptr && std::isfinite(dist[static_cast<std::size_t>(dst)])) {
    polyline->clear();
    for (int v = dst; v >= 0; v = prev[static_cast<std::size_t>(v)]) {
      const int r = v / cols, c = v % cols;
      polyline->push_back(
          Vec3f(cm.cell_north_m(static_cast<std::uint16_t>(r)), cm.cell_east_m(static_cast<std::uint16_t>(c)), 0.0f));
      if (v == src) break;
    }
    std::reverse(polyline->begin(), polyline->end());
  }
  return dist[static_cast<std::size_t>(dst)];
}

// The witness (InstanceSpec::require_witness): control points at equal arc-length steps along
// start -> grid path -> goal (depth linear), checked by the cost itself for the coast term.
bool InstanceSet::witness_clear(const Vec3f& a, const Vec3f& b, const std::vector<Vec3f>& polyline,
                                Vec3f* control) const {
  std::vector<Vec3f> poly;
  poly.push_back(Vec3f(a.x(), a.y(), 0.0f));
  poly.insert(poly.end(), polyline.begin(), polyline.end());
  poly.push_back(Vec3f(b.x(), b.y(), 0.0f));
  std::vector<float> arc(poly.size(), 0.0f);
  for (std::size_t i = 1; i < poly.size(); ++i) arc[i] = arc[i - 1] + (poly[i] - poly[i - 1]).norm();
  const float total = arc.back();
  std::size_t seg = 0;
  for (int i = 0; i < 7; ++i) {
    const float want = total * static_cast<float>(i) / 6.0f;
    while (seg + 2 < poly.size() && arc[seg + 1] < want) ++seg;
    const float l = arc[seg + 1] - arc[seg];
    const float f = l > 0.0f ? std::clamp((want - arc[seg]) / l, 0.0f, 1.0f) : 0.0f;
    control[i] = poly[seg] + f * (poly[seg + 1] - poly[seg]);
    control[i].z() = a.z() + (b.z() - a.z()) * static_cast<float>(i) / 6.0f;
  }
  control[0] = a;
  control[6] = b;
  plan::BSplineBasis basis;
  if (basis.init(7, 3, 64) != Status::Ok) return false;
  plan::PlanProblem p;
  p.start_m = a;
  p.goal_m = b;
  p.volume_min_m = Vec3f(coast_->south_m(), coast_->west_m(), 0.0f);
  p.volume_max_m = Vec3f(coast_->north_m(), coast_->east_m(), spec_.volume_depth_m);
  plan::WorldView w;
  w.coast = coast_.get();
  auto cost = std::make_unique<plan::RendezvousCost>();
  if (cost->configure(basis, p, plan::VehicleLimits{}, plan::CostWeights{}, w) != Status::Ok) return false;
  return cost->evaluate_controls(control).collision == 0.0f;
}

Instance InstanceSet::make(int index) {
  Instance inst;
  inst.index = index;
  inst.seed = splitmix64(spec_.base_seed ^ splitmix64(static_cast<std::uint64_t>(index) + 1u));
  Pcg32 rng = derive_rng(inst.seed, 0xbe7c4u);
  const world::CoastMap& cm = *coast_;
  const float n0 = cm.south_m(), n1 = cm.north_m(), e0 = cm.west_m(), e1 = cm.east_m();

  auto draw_water = [&]() {
    for (;;) {
      const Vec3f p(rng.uniformf(n0, n1), rng.uniformf(e0, e1), rng.uniformf(spec_.depth_min_m, spec_.depth_max_m));
      if (cm.clearance_m(p.x(), p.y()) >= spec_.min_clearance_m) return p;
    }
  };
  Vec3f start, goal;
  float path = std::numeric_limits<float>::infinity();
  for (;;) {
    ++inst.draws;
    start = draw_water();
    goal = draw_water();
    const float dh = std::hypot(goal.x() - start.x(), goal.y() - start.y());
    if (dh < spec_.min_distance_m || dh > spec_.max_distance_m) continue;
    std::vector<Vec3f> polyline;
    const float gp = grid_path_m(start, goal, &polyline);
    if (!std::isfinite(gp)) continue;  // not connected by water
    if (spec_.require_witness && !witness_clear(start, goal, polyline, inst.witness_m)) continue;
    path = std::hypot(gp, goal.z() - start.z());
    break;
  }
  inst.straight_m = (goal - start).norm();
  inst.water_path_m = path;
  inst.tr_factor = rng.uniformf(spec_.tr_factor_min, spec_.tr_factor_max);

  plan::PlanProblem& p = inst.problem;
  p.start_m = start;
  p.goal_m = goal;
  p.t0_s = 0.0f;
  p.time_to_go_s = path / spec_.speed_mps * inst.tr_factor;
  p.eps_s = spec_.eps_s;
  p.volume_min_m = Vec3f(n0, e0, 0.0f);
  p.volume_max_m = Vec3f(n1, e1, spec_.volume_depth_m);

  // Currents: one Lamb-vortex truth per instance.
  VortexFieldParams& cp = inst.current_params;
  cp.vortex_count = spec_.vortices;
  cp.peak_speed_mps = spec_.peak_current_mps;
  cp.seed = splitmix64(inst.seed ^ 0xc0ffeeULL);
  cp.north_min_m = n0;
  cp.east_min_m = e0;
  cp.north_size_m = n1 - n0;
  cp.east_size_m = e1 - e0;

  // Obstacles along the leg (Eq. 16), quasi-static and moving (Eq. 17).
  // keep_clear: the truth keeps each boundary r0 + 2 sigma0 this far from start and Xf at t = 0;
  // the quasi-static boundary then grows by 2 x sigma_rate x t, so the clearance covers the growth
  // until the latest arrival (otherwise an obstacle could swallow Xf and no path would exist).
  const float arrive_s = p.time_to_go_s + p.eps_s;
  std::vector<ObstacleTruthParams> groups;
  for (int g = 0; g < 2; ++g) {
    ObstacleTruthParams op;
    op.kind = g == 0 ? ObstacleKind::QuasiStatic : ObstacleKind::Moving;
    op.count = g == 0 ? spec_.obstacles_quasi_static : spec_.obstacles_moving;
    op.placement = ObstaclePlacement::AlongLeg;
    op.start_m = start.cast<double>();
    op.destination_m = goal.cast<double>();
    op.north_min_m = n0;
    op.north_max_m = n1;
    op.east_min_m = e0;
    op.east_max_m = e1;
    op.depth_min_m = 0.0;
    op.depth_max_m = spec_.volume_depth_m;
    op.keep_clear_m = 2.0 * op.sigma_rate_mps * arrive_s + 50.0;
    op.seed = splitmix64(inst.seed ^ 0x0b57ULL);
    if (op.count > 0) groups.push_back(op);
  }
  const ObstacleTruth truth(groups);
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const TruthObstacle& o = truth[i];
    world::ObstacleForecast f;
    f.track_id = static_cast<std::uint16_t>(i + 1);
    f.position_m = o.position_m.cast<float>();
    f.t0_s = 0.0f;
    f.radius_m = static_cast<float>(o.nominal_radius_m);
    f.sigma0_m = static_cast<float>(o.sigma0_m);
    const ObstacleTruthParams& op = groups[o.kind == ObstacleKind::QuasiStatic ? 0 : groups.size() - 1];
    if (o.kind == ObstacleKind::QuasiStatic) {
      f.sigma_v_mps = static_cast<float>(op.sigma_rate_mps);  // sigma0 + rate t: linear growth
    } else {
      f.sigma_growth_m2_per_s =
          static_cast<float>(ObstacleTruth::step_variance(op.step_min_m, op.step_max_m) / op.step_period_s);
      // A small constant drift, redrawn (up to 20 times, else none) if its 2-sigma boundary would
      // reach within 50 m of the rendezvous point before the latest arrival: an obstacle parked on
      // Xf would make the instance infeasible.
      for (int attempt = 0; attempt < 20; ++attempt) {
        const float speed = rng.uniformf(spec_.moving_speed_min_mps, spec_.moving_speed_max_mps);
        const float course = rng.uniformf(-3.14159265f, 3.14159265f);
        f.velocity_mps = Vec3f(speed * std::cos(course), speed * std::sin(course), 0.0f);
        // Closest approach of the centre to Xf over [0, arrive_s].
        const Vec3f rel = goal - f.position_m;
        const Vec3f vel = f.velocity_mps;
        float s = vel.squaredNorm() > 0.0f ? rel.dot(vel) / vel.squaredNorm() : 0.0f;
        s = std::clamp(s, 0.0f, arrive_s);
        const float closest = (f.position_m + s * vel - goal).norm();
        if (closest >= f.boundary_at(arrive_s) + 50.0f) break;
        f.velocity_mps = Vec3f::Zero();
      }
    }
    inst.obstacles.push_back(f);
  }
  return inst;
}

bool InstanceSet::load_current(const Instance& inst, double t_s, world::CurrentField& out) const {
  LambVortexField field(inst.current_params);
  if (t_s > 0.0) field.advance_to(t_s);
  const ForecastGrid grid = sample_forecast(field, default_forecast_grid(inst.current_params));
  return out.init(grid.view()) == Status::Ok;
}

plan::WorldView InstanceSet::view(const Instance& inst, const world::CurrentField* current) const {
  plan::WorldView w;
  w.coast = coast_.get();
  w.current = current;
  w.obstacles = inst.obstacles.data();
  w.obstacle_count = inst.obstacles.size();
  return w;
}

void require_ok(Status s, const char* what) {
  if (s == Status::Ok) return;
  std::fprintf(stderr, "benchmark: %s failed: %s\n", what, to_string(s));
  std::exit(2);
}

}  // namespace rdv::sil::bench
