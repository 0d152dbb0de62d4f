// The rendezvous cost against hand-computed cases: straight path in still water (tf = L/V),
// uniform current along and across the path (crab-angle kinematics), a thin islet between two
// samples, and an obstacle that moves into the path (caught only when it gets there).
#include <cmath>
#include <cstdint>

#include "firmware/plan/bspline.hpp"
#include "firmware/plan/cost.hpp"
#include "firmware/world/coast_map.hpp"
#include "firmware/world/current_field.hpp"

#include <CppUTest/TestHarness.h>

using namespace rdv;
using namespace rdv::plan;

namespace {

// A uniform current forecast grid over the volume (fixed arrays: no heap inside a test, which
// CppUTest's leak detector would report).
struct UniformCurrent {
  static constexpr std::size_t kNodes = 8 * 8 * 3;
  float u[kNodes], v[kNodes], w[kNodes];
  hal::CurrentForecastView view{};
  UniformCurrent(float un, float ve, float wd) {
    const std::uint16_t nx = 8, ny = 8, nz = 3;
    for (std::size_t i = 0; i < kNodes; ++i) {
      u[i] = un;
      v[i] = ve;
      w[i] = wd;
    }
    view.u_mps = u;
    view.v_mps = v;
    view.w_mps = w;
    view.nx = nx;
    view.ny = ny;
    view.nz = nz;
    view.spacing_xy_m = 500.0f;
    view.spacing_z_m = 500.0f;
  }
};

// n control points evenly spaced on the segment a-b (a straight path).
void straight_controls(const Vec3f& a, const Vec3f& b, int n, Vec3f* out) {
  for (int i = 0; i < n; ++i) out[i] = a + (b - a) * (static_cast<float>(i) / static_cast<float>(n - 1));
}

struct Fixture {
  BSplineBasis basis;
  RendezvousCost cost;
  PlanProblem problem;
  VehicleLimits limits;
  CostWeights weights;
  Vec3f ctrl[cap::kMaxControlPoints];
  void setup(std::uint16_t samples, const WorldView& world) {
    CHECK(basis.init(7, 3, samples) == Status::Ok);
    problem.start_m = Vec3f(100.0f, 1000.0f, 50.0f);
    problem.goal_m = Vec3f(3100.0f, 1000.0f, 50.0f);
    problem.time_to_go_s = 1200.0f;
    problem.eps_s = 300.0f;
    CHECK(cost.configure(basis, problem, limits, weights, world) == Status::Ok);
    straight_controls(problem.start_m, problem.goal_m, 7, ctrl);
  }
};

world::CurrentField g_current;  // large: static storage, as on the vehicle
world::CoastMap g_coast;

}  // namespace

TEST_GROUP(CostKinematics) { Fixture f; };

TEST(CostKinematics, StraightPathInStillWaterTakesLengthOverSpeed) {
  f.setup(64, WorldView{});
  TrajectoryHistory h;
  const CostBreakdown b = f.cost.evaluate_controls(f.ctrl, &h);
  DOUBLES_EQUAL(3000.0, b.length_m, 1e-2);
  DOUBLES_EQUAL(3000.0 / 2.5, b.tf_s, 1e-2);  // tf = L / V exactly (float rounding only)
  CHECK_TRUE(b.feasible);
  DOUBLES_EQUAL(0.0, b.violation, 0.0);
  DOUBLES_EQUAL((1200.0 - 1200.0) / 1200.0, b.time, 1e-6);
  for (int k = 0; k + 1 < 64; ++k) {
    DOUBLES_EQUAL(2.5, h.u_mps[k], 1e-4);  // all surge, no sway, no yaw
    DOUBLES_EQUAL(0.0, h.v_mps[k], 1e-4);
    DOUBLES_EQUAL(0.0, h.r_radps[k], 1e-5);
  }
  DOUBLES_EQUAL(0.0, h.t_s[0], 0.0);
  DOUBLES_EQUAL(b.tf_s, h.t_s[63], 1e-3);
}

TEST(CostKinematics, TimeTermsFollowEq14) {
  f.setup(64, WorldView{});
  f.problem.time_to_go_s = 600.0f;  // 1200 s needed: 600 s late, eps 300
  CHECK(f.cost.configure(f.basis, f.problem, f.limits, f.weights, WorldView{}) == Status::Ok);
  const CostBreakdown b = f.cost.evaluate_controls(f.ctrl);
  DOUBLES_EQUAL((1200.0 - 600.0) * (1200.0 - 600.0) / (600.0 * 600.0), b.time, 1e-3);
  DOUBLES_EQUAL((600.0 - 300.0) * (600.0 - 300.0) / (300.0 * 300.0), b.time_window, 1e-3);
  CHECK_FALSE(b.feasible);
  DOUBLES_EQUAL(b.time + 1e3 * b.time_window, b.total, 1e-2);
}

TEST(CostKinematics, UniformCurrentAlongThePath) {
  static UniformCurrent along(0.5f, 0.0f, 0.0f);  // north, the path's direction
  CHECK(g_current.init(along.view) == Status::Ok);
  WorldView w;
  w.current = &g_current;
  f.setup(64, w);
  CostBreakdown b = f.cost.evaluate_controls(f.ctrl);
  DOUBLES_EQUAL(3000.0 / (2.5 + 0.5), b.tf_s, 0.05);
  static UniformCurrent against(-0.5f, 0.0f, 0.0f);
  CHECK(g_current.init(against.view) == Status::Ok);
  b = f.cost.evaluate_controls(f.ctrl);
  DOUBLES_EQUAL(3000.0 / (2.5 - 0.5), b.tf_s, 0.05);
}

TEST(CostKinematics, UniformCurrentAcrossThePathMakesTheVehicleCrab) {
  static UniformCurrent across(0.0f, 1.0f, 0.0f);  // east, across a north-going path
  CHECK(g_current.init(across.view) == Status::Ok);
  WorldView w;
  w.current = &g_current;
  f.setup(64, w);
  TrajectoryHistory h;
  const CostBreakdown b = f.cost.evaluate_controls(f.ctrl, &h);
  const double s = std::sqrt(2.5 * 2.5 - 1.0 * 1.0);  // ground speed ~ 2.29 m/s
  DOUBLES_EQUAL(3000.0 / s, b.tf_s, 0.05);
  // Heading into the current: sin(crab) = |c| / V; body components of the ground velocity.
  const double crab = std::asin(1.0 / 2.5);
  DOUBLES_EQUAL(-crab, h.psi_rad[10], 1e-4);
  DOUBLES_EQUAL(s * std::cos(crab), h.u_mps[10], 1e-3);
  DOUBLES_EQUAL(s * std::sin(crab), std::fabs(h.v_mps[10]), 1e-3);
  CHECK_TRUE(b.feasible);  // sway 0.92 m/s is within v_max = 1.0 m/s
  // A stronger cross current makes the sway exceed v_max: no longer feasible.
  static UniformCurrent stronger(0.0f, 1.5f, 0.0f);
  CHECK(g_current.init(stronger.view) == Status::Ok);
  const CostBreakdown c = f.cost.evaluate_controls(f.ctrl);
  CHECK(c.sway > 0.0f);
  CHECK_FALSE(c.feasible);
}

TEST(CostKinematics, CurrentStrongerThanTheVehicleCannotBeFlown) {
  static UniformCurrent across(0.0f, 3.0f, 0.0f);  // |c| > V
  CHECK(g_current.init(across.view) == Status::Ok);
  WorldView w;
  w.current = &g_current;
  f.setup(64, w);
  const CostBreakdown b = f.cost.evaluate_controls(f.ctrl);
  LONGS_EQUAL(63, b.unflyable_segments);
  CHECK_FALSE(b.feasible);
  CHECK(b.surge >= 1.0f);
}

TEST(CostKinematics, NonFiniteInputGivesTheLargestCostNotACrash) {
  f.setup(64, WorldView{});
  float x[cap::kMaxDims];
  f.cost.normalise(f.ctrl, x);
  x[4] = std::nanf("");
  float viol = 0;
  const float j = f.cost.evaluate(x, f.cost.dims(), viol);
  CHECK(j >= 1e29f);
  CHECK(viol >= 1e29f);
  CHECK(f.cost.evaluate(x, 3, viol) >= 1e29f);  // wrong dimension
}

TEST(CostKinematics, FiniteControlsThatOverflowGiveTheLargestCostNotANaN) {
  // Finite inputs pass the entry checks, but 3e38 m squared overflows: the sums become inf and
  // NaN, and the assembled cost must still be the largest finite one, never feasible.
  f.setup(64, WorldView{});
  f.ctrl[3] = Vec3f(3e38f, -3e38f, 50.0f);
  const CostBreakdown b = f.cost.evaluate_controls(f.ctrl);
  CHECK(std::isfinite(b.total));
  CHECK(b.total >= 1e29f);
  CHECK(std::isfinite(b.violation));
  CHECK(b.violation >= 1e29f);
  CHECK_FALSE(b.feasible);
}

TEST(CostKinematics, NormaliseInvertsControlPoints) {
  f.setup(64, WorldView{});
  float x[cap::kMaxDims];
  f.cost.normalise(f.ctrl, x);
  Vec3f back[cap::kMaxControlPoints];
  f.cost.control_points(x, back);
  for (int i = 0; i < 7; ++i) CHECK((back[i] - f.ctrl[i]).norm() < 1e-3f);
}

TEST_GROUP(CostClearance) { Fixture f; };

TEST(CostClearance, ThinIsletBetweenTwoSamplesIsCaught) {
  // 16 samples on a 3 km path: ~200 m apart. A 10 m wide islet wall crosses the path midway
  // between two samples; both samples are far from it, only the segment test can see it.
  f.setup(16, WorldView{});
  TrajectoryHistory h;
  (void)f.cost.evaluate_controls(f.ctrl, &h);
  const float islet_north = 0.5f * (h.position_m[7].x() + h.position_m[8].x());
  static std::uint8_t water[350 * 350];
  for (auto& cell : water) cell = 255;
  const int row = 349 - static_cast<int>(islet_north / 10.0f);  // row 0 is north
  for (int c = 0; c < 350; ++c) water[static_cast<std::size_t>(row) * 350 + c] = 0;
  hal::MapView view;
  view.water = water;
  view.rows = 350;
  view.cols = 350;
  view.cell_m = 10.0f;
  view.origin_north_m = 3500.0;
  view.origin_east_m = 0.0;
  CHECK(g_coast.init(view) == Status::Ok);
  WorldView w;
  w.coast = &g_coast;
  f.weights.coast_margin_m = 5.0f;
  CHECK(f.cost.configure(f.basis, f.problem, f.limits, f.weights, w) == Status::Ok);
  const CostBreakdown b = f.cost.evaluate_controls(f.ctrl);
  CHECK(b.min_coast_clearance_m > 50.0f);  // every sample is clear...
  CHECK(b.collision > 0.0f);               // ...but the segment between two of them is not
  CHECK_FALSE(b.feasible);

  // The same map, a path that stays south of the islet: clear.
  f.problem.goal_m = Vec3f(islet_north - 300.0f, 1000.0f, 50.0f);
  f.problem.time_to_go_s = (islet_north - 400.0f) / 2.5f;
  CHECK(f.cost.configure(f.basis, f.problem, f.limits, f.weights, w) == Status::Ok);
  straight_controls(f.problem.start_m, f.problem.goal_m, 7, f.ctrl);
  const CostBreakdown clear = f.cost.evaluate_controls(f.ctrl);
  DOUBLES_EQUAL(0.0, clear.collision, 0.0);
  CHECK_TRUE(clear.feasible);
}

TEST(CostClearance, ObstacleMovingIntoThePathIsCaughtOnlyWhenItGetsThere) {
  // The vehicle flies north at 2.5 m/s and passes north = 1600 at t = 600 s.
  world::ObstacleForecast ob;
  ob.radius_m = 10.0f;
  ob.sigma0_m = 2.0f;
  ob.velocity_mps = Vec3f(0.0f, 1.0f, 0.0f);                // drifting east at 1 m/s
  ob.position_m = Vec3f(1600.0f, 1000.0f - 600.0f, 50.0f);  // reaches the path at t = 600 s
  WorldView w;
  w.obstacles = &ob;
  w.obstacle_count = 1;
  f.setup(64, w);
  const CostBreakdown meet = f.cost.evaluate_controls(f.ctrl);
  CHECK(meet.collision > 0.0f);
  CHECK(meet.min_obstacle_clearance_m < 0.0f);
  CHECK_FALSE(meet.feasible);

  // Same drift, 600 s later: when the vehicle passes, the obstacle is still 600 m west of it.
  // A snapshot check at t0 would treat both cases alike; the spatio-temporal check does not.
  ob.position_m = Vec3f(1600.0f, 1000.0f - 1200.0f, 50.0f);
  const CostBreakdown miss = f.cost.evaluate_controls(f.ctrl);
  DOUBLES_EQUAL(0.0, miss.collision, 0.0);
  CHECK_TRUE(miss.feasible);
}

TEST(CostClearance, DepthOutsideTheVolumeIsAViolation) {
  f.setup(64, WorldView{});
  f.ctrl[3] = Vec3f(1600.0f, 1000.0f, -200.0f);  // above the surface
  const CostBreakdown b = f.cost.evaluate_controls(f.ctrl);
  CHECK(b.collision > 0.0f);
  CHECK_FALSE(b.feasible);
}
