// port/plan_check/plan_check.cpp — see plan_check.hpp.
#include "firmware/port/plan_check/plan_check.hpp"

#include <cstring>

#include "firmware/core/rng.hpp"
#include "firmware/core/text.hpp"
#include "firmware/plan/planner.hpp"
#include "firmware/world/coast_map.hpp"
#include "firmware/world/current_field.hpp"
#include "firmware/world/obstacle_forecast.hpp"

namespace rdv::plan_check {

namespace {

using Line = LineBuilder<160>;

// Static storage: the map alone is ~600 KB, more than any stack.
std::uint8_t g_raster[cap::kMapMaxCells];
float g_u[cap::kCurrentMaxNodesXY * cap::kCurrentMaxNodesXY * cap::kCurrentMaxLayers];
float g_v[sizeof g_u / sizeof g_u[0]];
float g_w[sizeof g_u / sizeof g_u[0]];
world::ObstacleForecast g_obstacles[cap::kMaxTracks];
world::CoastMap g_coast;
world::CurrentField g_current;
plan::Planner g_planner;

float f32(std::uint32_t bits) {
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}
double f64(std::uint64_t bits) {
  double d;
  std::memcpy(&d, &bits, sizeof d);
  return d;
}
std::uint32_t bits_of(float f) {
  std::uint32_t b;
  std::memcpy(&b, &f, sizeof b);
  return b;
}

void put_hex(Line& l, std::uint64_t v, int digits) {
  static constexpr char kHex[] = "0123456789abcdef";
  for (int i = digits - 1; i >= 0; --i) l.put(kHex[(v >> (4 * i)) & 0xfu]);
}

// v as d.dddddde+XX (7 significant digits): the costs span 1e-9 (a feasible path) to 1e5.
void put_sci(Line& l, double v) {
  if (v != v || v > 1e300 || v < -1e300) {
    l.put_fixed(v, 0);  // nan, inf, -inf
    return;
  }
  if (v < 0) {
    l.put('-');
    v = -v;
  }
  int e = 0;
  while (v != 0.0 && v < 1.0) {
    v *= 10.0;
    --e;
  }
  while (v >= 10.0) {
    v /= 10.0;
    ++e;
  }
  l.put_fixed(v, 6).put(e < 0 ? "e-" : "e+");
  const int a = e < 0 ? -e : e;
  if (a < 10) l.put('0');
  l.put_u64(static_cast<std::uint64_t>(a));
}

void say(const Output& out, const char* a, const char* b = "") {
  Line l;
  l.put("plan_check error: ").put(a).put(b);
  out.line(l.c_str());
}

std::uint64_t count(const Output& out) { return out.instructions != nullptr ? out.instructions() : 0; }

// The raster from its runs: false when the runs do not add up to rows x cols.
bool decode_map(const ProblemData& d) {
  const std::size_t cells = static_cast<std::size_t>(d.map_rows) * d.map_cols;
  if (cells == 0 || cells > cap::kMapMaxCells) return false;
  std::size_t at = 0;
  for (std::uint32_t r = 0; r < d.map_run_count; ++r) {
    const std::uint8_t value = (r % 2u) == 0u ? 0u : 255u;
    if (at + d.map_runs[r] > cells) return false;
    for (std::uint16_t k = 0; k < d.map_runs[r]; ++k) g_raster[at++] = value;
  }
  return at == cells;
}

bool decode_current(const ProblemData& d, hal::CurrentForecastView& f) {
  const std::size_t nodes = static_cast<std::size_t>(d.nx) * d.ny * d.nz;
  if (nodes == 0 || nodes > sizeof g_u / sizeof g_u[0]) return false;
  for (std::size_t i = 0; i < nodes; ++i) {
    g_u[i] = f32(d.u_bits[i]);
    g_v[i] = f32(d.v_bits[i]);
    g_w[i] = f32(d.w_bits[i]);
  }
  f.u_mps = g_u;
  f.v_mps = g_v;
  f.w_mps = g_w;
  f.nx = d.nx;
  f.ny = d.ny;
  f.nz = d.nz;
  f.spacing_xy_m = f32(d.spacing_xy_bits);
  f.spacing_z_m = f32(d.spacing_z_bits);
  f.origin_north_m = f32(d.origin_north_bits);
  f.origin_east_m = f32(d.origin_east_bits);
  f.origin_depth_m = f32(d.origin_depth_bits);
  return true;
}

Vec3f vec(const std::uint32_t* w) { return Vec3f(f32(w[0]), f32(w[1]), f32(w[2])); }

bool decode_obstacles(const ProblemData& d) {
  if (d.obstacle_count > cap::kMaxTracks) return false;
  for (std::uint32_t i = 0; i < d.obstacle_count; ++i) {
    const std::uint32_t* w = d.obstacle_words + i * kObstacleWords;
    world::ObstacleForecast& o = g_obstacles[i];
    o.track_id = static_cast<std::uint16_t>(w[0]);
    o.position_m = vec(w + 1);
    o.velocity_mps = vec(w + 4);
    o.t0_s = f32(w[7]);
    o.radius_m = f32(w[8]);
    o.sigma0_m = f32(w[9]);
    o.sigma_growth_m2_per_s = f32(w[10]);
    o.sigma_v_mps = f32(w[11]);
    o.accel_psd_m2_per_s3 = f32(w[12]);
    o.horizon_s = f32(w[13]);
  }
  return true;
}

plan::PlanProblem decode_problem(const ProblemData& d) {
  const std::uint32_t* w = d.problem_bits;
  plan::PlanProblem p;
  p.start_m = vec(w);
  p.goal_m = vec(w + 3);
  p.t0_s = f32(w[6]);
  p.time_to_go_s = f32(w[7]);
  p.eps_s = f32(w[8]);
  p.volume_min_m = vec(w + 9);
  p.volume_max_m = vec(w + 12);
  return p;
}

// The hash of everything decoded: the three targets plan the same problem.
std::uint64_t problem_hash(const ProblemData& d, const hal::CurrentForecastView& f) {
  const std::size_t nodes = static_cast<std::size_t>(f.nx) * f.ny * f.nz;
  std::uint64_t h = fnv1a(kFnvOffset, g_raster, static_cast<std::size_t>(d.map_rows) * d.map_cols);
  h = fnv1a(h, f.u_mps, nodes * sizeof(float));
  h = fnv1a(h, f.v_mps, nodes * sizeof(float));
  h = fnv1a(h, f.w_mps, nodes * sizeof(float));
  h = fnv1a(h, d.obstacle_words, d.obstacle_count * kObstacleWords * sizeof(std::uint32_t));
  return fnv1a(h, d.problem_bits, sizeof d.problem_bits);
}

// The plan's bits: outcome, control points, cost terms the mission uses, evaluation counts.
std::uint64_t plan_hash(const plan::Planner& p) {
  const plan::Plan& c = p.last_candidate();
  const auto outcome = static_cast<std::uint8_t>(p.outcome());
  std::uint64_t h = fnv1a(kFnvOffset, &outcome, 1);
  h = fnv1a(h, &c.control_count, 1);
  for (std::uint8_t i = 0; i < c.control_count; ++i) {
    const std::uint32_t xyz[3] = {bits_of(c.control_m[i].x()), bits_of(c.control_m[i].y()),
                                  bits_of(c.control_m[i].z())};
    h = fnv1a(h, xyz, sizeof xyz);
  }
  const std::uint32_t tail[5] = {bits_of(c.breakdown.total), bits_of(c.breakdown.violation), bits_of(c.breakdown.tf_s),
                                 c.evaluations, c.first_feasible_evaluation};
  return fnv1a(h, tail, sizeof tail);
}

// Instructions per cost evaluation alone: 64 evaluations of uniform random vectors (Eq. 25's
// initial population) with the episode's cost, after the plan (its hash is already taken).
void cost_eval_count(plan::Planner& p, const Output& out, const char* name) {
  if (out.instructions == nullptr) return;
  plan::RendezvousCost& cost = p.cost();
  Pcg32 rng(12345u, 7u);
  float x[cap::kMaxDims];
  constexpr int kEvals = 64;
  std::uint64_t spent = 0;
  float sink = 0.0f;
  for (int e = 0; e < kEvals; ++e) {
    for (std::uint16_t i = 0; i < cost.dims(); ++i) x[i] = rng.uniform01f();
    float violation = 0.0f;
    const std::uint64_t t0 = count(out);
    sink += cost.evaluate(x, cost.dims(), violation);
    spent += count(out) - t0;
  }
  Line l;
  l.put("icount ").put(name).put(" cost_eval_random ").put_u64(spent / kEvals).put(" per evaluation (64 runs");
  l.put(sink == sink ? ")" : ", nan)");
  out.line(l.c_str());
}

bool plan_one(plan::Algorithm a, Budget budget, const plan::PlanProblem& problem, const plan::WorldView& world,
              const Output& out) {
  plan::PlannerConfig cfg;
  cfg.optimizer.algorithm = a;
  cfg.optimizer.population = 100;
  cfg.optimizer.iterations = budget == Budget::Full ? 100 : 10;
  Status s = g_planner.configure(cfg);
  if (s != Status::Ok) {
    say(out, "Planner::configure: ", to_string(s));
    return false;
  }
  const std::uint64_t t0 = count(out);
  s = g_planner.begin(problem, world, false);
  if (s != Status::Ok) {
    say(out, "Planner::begin: ", to_string(s));
    return false;
  }
  while (g_planner.planning()) (void)g_planner.slice();
  const std::uint64_t spent = count(out) - t0;
  const plan::Plan& c = g_planner.last_candidate();
  Line l;
  l.put("plan_check ").put(to_string(a)).put(" budget ").put_u64(cfg.optimizer.population).put('x');
  l.put_u64(cfg.optimizer.iterations).put(" outcome ").put(plan::to_string(g_planner.outcome()));
  l.put(" cost ");
  put_sci(l, c.breakdown.total);
  l.put(" (0x");
  put_hex(l, bits_of(c.breakdown.total), 8);
  l.put(") evaluations ").put_u64(c.evaluations).put(" hash ");
  put_hex(l, plan_hash(g_planner), 16);
  out.line(l.c_str());
  if (out.instructions != nullptr) {
    Line n;
    n.put("icount ").put(to_string(a)).put(" plan ").put_u64(spent).put(" instructions, ").put_u64(c.evaluations);
    n.put(" evaluations, ").put_u64(c.evaluations != 0 ? spent / c.evaluations : 0).put(" per evaluation");
    out.line(n.c_str());
    cost_eval_count(g_planner, out, to_string(a));
  }
  return true;
}

}  // namespace

std::uint64_t fnv1a(std::uint64_t h, const void* bytes, std::size_t n) {
  const auto* p = static_cast<const std::uint8_t*>(bytes);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 0x100000001b3ull;
  }
  return h;
}

bool run(Budget budget, const Output& out) {
  const ProblemData& d = kProblem;
  hal::CurrentForecastView forecast{};
  if (!decode_map(d) || !decode_current(d, forecast) || !decode_obstacles(d)) {
    say(out, "problem data do not decode (sizes or run lengths)");
    return false;
  }
  hal::MapView map;
  map.water = g_raster;
  map.rows = d.map_rows;
  map.cols = d.map_cols;
  map.cell_m = f32(d.map_cell_bits);
  map.origin_north_m = f64(d.map_origin_north_bits);
  map.origin_east_m = f64(d.map_origin_east_bits);
  const std::uint64_t t0 = count(out);
  Status s = g_coast.init(map);
  const std::uint64_t map_spent = count(out) - t0;
  if (s == Status::Ok) s = g_current.init(forecast);
  if (s != Status::Ok) {
    say(out, "world init: ", to_string(s));
    return false;
  }
  Line l;
  l.put("plan_check problem map ").put_u64(d.map_rows).put('x').put_u64(d.map_cols).put(" obstacles ");
  l.put_u64(d.obstacle_count).put(" current ").put_u64(d.nx).put('x').put_u64(d.ny).put('x').put_u64(d.nz);
  l.put(" hash ");
  put_hex(l, problem_hash(d, forecast), 16);
  out.line(l.c_str());
  if (out.instructions != nullptr) {
    Line n;
    n.put("icount map_init ").put_u64(map_spent).put(" instructions (CoastMap::init, signed distance field)");
    out.line(n.c_str());
  }
  plan::WorldView world;
  world.coast = &g_coast;
  world.current = &g_current;
  world.obstacles = g_obstacles;
  world.obstacle_count = d.obstacle_count;
  const plan::PlanProblem problem = decode_problem(d);
  const plan::Algorithm all[] = {plan::Algorithm::Pso, plan::Algorithm::Bbo, plan::Algorithm::De, plan::Algorithm::Fa};
  for (plan::Algorithm a : all)
    if (!plan_one(a, budget, problem, world, out)) return false;
  return true;
}

}  // namespace rdv::plan_check
