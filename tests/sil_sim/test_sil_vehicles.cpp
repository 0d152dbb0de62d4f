// SIL truth vehicles: the follower flies Eq. 3 (straight at the commanded speed, drifting with a
// uniform current exactly as the kinematics say), its autopilot respects the yaw-rate, pitch and
// speed limits of docs/model.md; the leader's pattern is periodic, rectangular and closed-form.
// References are analytic (straight lines, first-order step responses, plain geometry).
#include <cmath>
#include <stdexcept>
#include <vector>

#include <Eigen/Core>

#include "firmware/core/fmath.hpp"
#include "hal/types.hpp"
#include "sil/sim/vehicles.hpp"

#include <CppUTest/TestHarness.h>

using namespace rdv;
using namespace rdv::sil::sim;

namespace {

using rdv::fm::kPi;
constexpr double kDeg = kPi / 180.0;

FollowerState level_state(double north, double east, double depth, double heading, double speed) {
  FollowerState s;
  s.position_m = Eigen::Vector3d(north, east, depth);
  s.heading_rad = heading;
  s.water_speed_mps = speed;
  return s;
}

hal::AutopilotSetpoint setpoint(double heading, double speed, double depth) {
  hal::AutopilotSetpoint sp;
  sp.heading_rad = static_cast<float>(heading);
  sp.speed_mps = static_cast<float>(speed);
  sp.depth_m = static_cast<float>(depth);
  return sp;
}

double wrap(double a) { return std::remainder(a, 2.0 * kPi); }

}  // namespace

TEST_GROUP(FollowerDynamics){};

TEST(FollowerDynamics, ZeroCurrentFliesStraightAtCommandedSpeed) {
  // Heading exactly representable in float so the setpoint equals the state.
  const double psi = static_cast<double>(static_cast<float>(30.0 * kDeg));
  Follower f(FollowerParams{}, level_state(100.0, 200.0, 50.0, psi, 2.5));
  const hal::AutopilotSetpoint sp = setpoint(psi, 2.5, 50.0);
  for (int i = 0; i < 1000; ++i) f.step(0.1, sp, Eigen::Vector3d::Zero());
  const double t = 100.0;
  DOUBLES_EQUAL(100.0 + 2.5 * t * std::cos(psi), f.state().position_m.x(), 1e-6);
  DOUBLES_EQUAL(200.0 + 2.5 * t * std::sin(psi), f.state().position_m.y(), 1e-6);
  DOUBLES_EQUAL(50.0, f.state().position_m.z(), 1e-9);
  DOUBLES_EQUAL(2.5, f.state().ground_velocity_mps.norm(), 1e-9);
  DOUBLES_EQUAL(psi, f.state().heading_rad, 1e-12);
}

TEST(FollowerDynamics, SpeedFollowsFirstOrderResponseAndIsClampedToUmax) {
  FollowerParams p;
  p.speed_time_constant_s = 3.0;
  Follower f(p, level_state(0, 0, 50, 0, 0.0));
  const hal::AutopilotSetpoint sp = setpoint(0.0, 2.0, 50.0);
  for (int i = 0; i < 30; ++i) f.step(0.1, sp, Eigen::Vector3d::Zero());  // t = 3 s = tau
  DOUBLES_EQUAL(2.0 * (1.0 - std::exp(-1.0)), f.state().water_speed_mps, 1e-9);
  for (int i = 0; i < 300; ++i) f.step(0.1, sp, Eigen::Vector3d::Zero());
  DOUBLES_EQUAL(2.0, f.state().water_speed_mps, 1e-4);
  // A command beyond u_max is clamped to 3.5 m/s.
  for (int i = 0; i < 600; ++i) f.step(0.1, setpoint(0.0, 10.0, 50.0), Eigen::Vector3d::Zero());
  DOUBLES_EQUAL(3.5, f.state().water_speed_mps, 1e-6);
  CHECK(f.state().water_speed_mps <= 3.5);
  DOUBLES_EQUAL(3.5, f.active_setpoint().speed_mps, 1e-6);
}

TEST(FollowerDynamics, TurnsNoFasterThanTheYawRateLimit) {
  Follower f(FollowerParams{}, level_state(0, 0, 50, 0.0, 2.5));
  const double target = 170.0 * kDeg;
  const hal::AutopilotSetpoint sp = setpoint(target, 2.5, 50.0);
  const double dt = 0.1, r_max = 15.0 * kDeg;
  double prev = f.state().heading_rad, max_rate = 0.0, t_reach = -1.0;
  for (int i = 1; i <= 600; ++i) {
    f.step(dt, sp, Eigen::Vector3d::Zero());
    const double rate = std::fabs(wrap(f.state().heading_rad - prev)) / dt;
    max_rate = std::max(max_rate, rate);
    prev = f.state().heading_rad;
    if (t_reach < 0.0 && std::fabs(wrap(f.state().heading_rad - target)) < 1.0 * kDeg) t_reach = i * dt;
  }
  CHECK(max_rate <= r_max * (1.0 + 1e-9));
  DOUBLES_EQUAL(r_max, max_rate, 1e-6);  // a large error saturates the limit
  // 169 deg at no more than 15 deg/s takes at least 11.27 s.
  CHECK(t_reach >= 169.0 / 15.0 - 1e-9);
  DOUBLES_EQUAL(target, f.state().heading_rad, 1e-6);
}

TEST(FollowerDynamics, TurnsTheShorterWayAcrossPlusMinusPi) {
  Follower f(FollowerParams{}, level_state(0, 0, 50, 170.0 * kDeg, 2.5));
  f.step(0.5, setpoint(-170.0 * kDeg, 2.5, 50.0), Eigen::Vector3d::Zero());
  // Through 180 (increasing heading), not back through 0.
  const double moved = wrap(f.state().heading_rad - 170.0 * kDeg);
  CHECK(moved > 0.0);
  for (int i = 0; i < 600; ++i) f.step(0.1, setpoint(-170.0 * kDeg, 2.5, 50.0), Eigen::Vector3d::Zero());
  DOUBLES_EQUAL(0.0, wrap(f.state().heading_rad + 170.0 * kDeg), 1e-6);
}

TEST(FollowerDynamics, UniformCurrentDriftsTheGroundTrackAsEq3) {
  const double psi = static_cast<double>(static_cast<float>(20.0 * kDeg));
  const Eigen::Vector3d c(0.5, -0.3, 0.0);
  Follower a(FollowerParams{}, level_state(0, 0, 80, psi, 2.0));
  Follower b(FollowerParams{}, level_state(0, 0, 80, psi, 2.0));
  const hal::AutopilotSetpoint sp = setpoint(psi, 2.0, 80.0);
  const CurrentFn uniform = [&](double, double, double, double) { return c; };
  for (int i = 0; i < 2000; ++i) {
    a.step(0.1, sp, c);
    b.step(0.1, i * 0.1, sp, uniform);
  }
  const double t = 200.0;
  // Eq. 3 with v = w = 0 through the water, theta = 0: x' = u cos(psi) + c_n, y' = u sin(psi) + c_e.
  const Eigen::Vector3d expected(t * (2.0 * std::cos(psi) + c.x()), t * (2.0 * std::sin(psi) + c.y()), 80.0);
  CHECK((a.state().position_m - expected).norm() < 1e-6);
  CHECK((b.state().position_m - expected).norm() < 1e-6);
  // The heading did not change: the autopilot holds heading, the current makes the crab.
  DOUBLES_EQUAL(psi, a.state().heading_rad, 1e-12);
  const double course = std::atan2(a.state().ground_velocity_mps.y(), a.state().ground_velocity_mps.x());
  DOUBLES_EQUAL(std::atan2(2.0 * std::sin(psi) - 0.3, 2.0 * std::cos(psi) + 0.5), course, 1e-9);
}

TEST(FollowerDynamics, VerticalCurrentAndPitchEnterEq3) {
  // Hold a pitch-free level flight but with a downwelling: depth grows by c_d t.
  Follower f(FollowerParams{}, level_state(0, 0, 100, 0.0, 2.0));
  for (int i = 0; i < 10; ++i) f.step(0.01, setpoint(0.0, 2.0, 100.0), Eigen::Vector3d(0.0, 0.0, 0.05));
  // Over 0.1 s the pitch barely reacts; depth follows c_d and -u sin(theta).
  CHECK(f.state().position_m.z() > 100.0);
  CHECK(f.state().position_m.z() < 100.0 + 0.05 * 0.1 + 1e-9);
}

TEST(FollowerDynamics, DepthByPitchWithinPitchLimit) {
  FollowerParams p;
  Follower f(p, level_state(0, 0, 50, 0.0, 2.5));
  const hal::AutopilotSetpoint sp = setpoint(0.0, 2.5, 150.0);
  double min_pitch = 0.0, max_depth = 0.0, prev_pitch = 0.0, max_pitch_rate = 0.0;
  for (int i = 0; i < 3000; ++i) {
    f.step(0.1, sp, Eigen::Vector3d::Zero());
    min_pitch = std::min(min_pitch, f.state().pitch_rad);
    max_depth = std::max(max_depth, f.state().position_m.z());
    max_pitch_rate = std::max(max_pitch_rate, std::fabs(f.state().pitch_rad - prev_pitch) / 0.1);
    prev_pitch = f.state().pitch_rad;
  }
  CHECK(min_pitch >= -20.0 * kDeg - 1e-12);
  DOUBLES_EQUAL(-20.0 * kDeg, min_pitch, 1e-6);  // 100 m to go: full nose down
  CHECK(max_pitch_rate <= 10.0 * kDeg * (1.0 + 1e-9));
  DOUBLES_EQUAL(150.0, f.state().position_m.z(), 0.05);
  CHECK(max_depth < 151.0);  // no large overshoot
  // Depth setpoints are clamped to the volume: above the surface means the surface.
  for (int i = 0; i < 3000; ++i) f.step(0.1, setpoint(0.0, 2.5, -20.0), Eigen::Vector3d::Zero());
  CHECK(f.state().position_m.z() >= 0.0);
  DOUBLES_EQUAL(0.0, f.active_setpoint().depth_m, 1e-9);
}

TEST(FollowerDynamics, NonFiniteSetpointIsIgnoredAndCounted) {
  Follower f(FollowerParams{}, level_state(0, 0, 50, 0.0, 2.0));
  f.step(0.1, setpoint(0.5, 2.0, 50.0), Eigen::Vector3d::Zero());
  hal::AutopilotSetpoint bad = setpoint(0.5, 2.0, 50.0);
  bad.heading_rad = std::nanf("");
  f.step(0.1, bad, Eigen::Vector3d::Zero());
  LONGS_EQUAL(1, f.rejected_setpoints());
  DOUBLES_EQUAL(0.5, f.active_setpoint().heading_rad, 1e-6);
  CHECK(std::isfinite(f.state().heading_rad));
  CHECK(f.state().position_m.allFinite());
}

TEST(FollowerDynamics, SubstepsDoNotChangeTheAnswerMuch) {
  // The same manoeuvre with 0.5 s and 0.05 s outer steps lands within a few centimetres.
  Follower a(FollowerParams{}, level_state(0, 0, 50, 0.0, 1.0));
  Follower b(FollowerParams{}, level_state(0, 0, 50, 0.0, 1.0));
  const hal::AutopilotSetpoint sp = setpoint(1.0, 2.5, 60.0);
  for (int i = 0; i < 120; ++i) a.step(0.5, sp, Eigen::Vector3d(0.2, 0.1, 0.0));
  for (int i = 0; i < 1200; ++i) b.step(0.05, sp, Eigen::Vector3d(0.2, 0.1, 0.0));
  CHECK((a.state().position_m - b.state().position_m).norm() < 1e-6);  // both substep at 0.05 s
}

TEST_GROUP(LeaderPattern){};

TEST(LeaderPattern, RectangleCornersHaveTheRequestedSides) {
  const Eigen::Vector2d c(1000.0, 2000.0);
  const auto k = LeaderParams::rectangle_corners(c, 800.0, 300.0, 30.0 * kDeg);
  LONGS_EQUAL(4, k.size());
  DOUBLES_EQUAL(800.0, (k[1] - k[0]).norm(), 1e-9);
  DOUBLES_EQUAL(300.0, (k[2] - k[1]).norm(), 1e-9);
  DOUBLES_EQUAL(800.0, (k[3] - k[2]).norm(), 1e-9);
  DOUBLES_EQUAL(300.0, (k[0] - k[3]).norm(), 1e-9);
  DOUBLES_EQUAL(0.0, (k[1] - k[0]).dot(k[2] - k[1]), 1e-6);  // right angles
  DOUBLES_EQUAL(0.0, (k[2] - k[1]).dot(k[3] - k[2]), 1e-6);
  CHECK(((k[0] + k[1] + k[2] + k[3]) / 4.0 - c).norm() < 1e-9);
  // First leg along the course, the turn to starboard (course + 90 deg).
  const Eigen::Vector2d d0 = k[1] - k[0], d1 = k[2] - k[1];
  DOUBLES_EQUAL(30.0 * kDeg, std::atan2(d0.y(), d0.x()), 1e-12);
  DOUBLES_EQUAL(120.0 * kDeg, std::atan2(d1.y(), d1.x()), 1e-12);
}

TEST(LeaderPattern, PeriodicRectangularConstantSpeedAndDepth) {
  LeaderParams p;
  p.corners = LeaderParams::rectangle_corners(Eigen::Vector2d(2500, 2500), 800.0, 400.0, 0.0);
  p.speed_mps = 2.0;
  p.depth_m = 60.0;
  p.start_offset_m = 100.0;
  const Leader l(p);
  DOUBLES_EQUAL(2400.0, l.perimeter_m(), 1e-9);
  DOUBLES_EQUAL(1200.0, l.period_s(), 1e-9);
  // Independent reference: the point on the rectangle at arc length s, walked edge by edge.
  auto reference = [&](double s) {
    s = std::fmod(s, 2400.0);
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector2d a = p.corners[i], b = p.corners[(i + 1) % 4];
      const double len = (b - a).norm();
      if (s <= len) return Eigen::Vector2d(a + (b - a) * (s / len));
      s -= len;
    }
    return Eigen::Vector2d(p.corners[0]);
  };
  for (double t = 0.0; t < 3000.0; t += 7.3) {
    const LeaderState st = l.state_at(t);
    const Eigen::Vector2d ref = reference(100.0 + 2.0 * t);
    CHECK((st.position_m.head<2>() - ref).norm() < 1e-6);
    DOUBLES_EQUAL(60.0, st.position_m.z(), 0.0);
    DOUBLES_EQUAL(2.0, st.velocity_mps.norm(), 1e-9);
    // Periodic.
    const LeaderState later = l.state_at(t + l.period_s());
    CHECK((later.position_m - st.position_m).norm() < 1e-6);
    DOUBLES_EQUAL(st.course_rad, later.course_rad, 1e-9);
    // Course is one of the four leg directions: 0, 90, 180, -90 deg.
    const double q = st.course_rad / (kPi / 2.0);
    DOUBLES_EQUAL(std::round(q), q, 1e-9);
  }
  // At t = 0 the leader is 100 m along the first (northward) leg; 350 s later (700 m) it is
  // on the second leg heading east.
  DOUBLES_EQUAL(0.0, l.state_at(0.0).course_rad, 1e-12);
  LONGS_EQUAL(1, l.state_at(350.0).leg);
  DOUBLES_EQUAL(kPi / 2.0, l.state_at(350.0).course_rad, 1e-12);
}

TEST(LeaderPattern, RejectsBadPatterns) {
  LeaderParams p;
  p.corners = {Eigen::Vector2d(0, 0)};
  bool threw = false;
  try {
    Leader l(p);
  } catch (const std::invalid_argument&) {
    threw = true;
  }
  CHECK(threw);
  p.corners = {Eigen::Vector2d(0, 0), Eigen::Vector2d(0, 0)};
  threw = false;
  try {
    Leader l(p);
  } catch (const std::invalid_argument&) {
    threw = true;
  }
  CHECK(threw);
}
