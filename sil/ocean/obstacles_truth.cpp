// sil/ocean/obstacles_truth.cpp — obstacle truth generators (paper Eq. 16-18 as fixed by docs/model.md
// and docs/ocean-obstacles.md).
#include "sil/ocean/obstacles_truth.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "firmware/core/fmath.hpp"

namespace rdv::sil {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("ObstacleTruthParams: " + what);
}

void validate(const ObstacleTruthParams& p) {
  require(p.count >= 0, "count must be >= 0");
  require(std::isfinite(p.radius_min_m) && std::isfinite(p.radius_max_m) && p.radius_min_m > 0.0 &&
              p.radius_max_m >= p.radius_min_m,
          "radius range must be finite with 0 < min <= max");
  require(p.north_min_m < p.north_max_m && p.east_min_m < p.east_max_m && p.depth_min_m < p.depth_max_m,
          "volume bounds must have min < max");
  require(p.start_m.allFinite() && p.destination_m.allFinite(), "start and destination must be finite");
  require(p.lateral_sigma_m >= 0.0 && p.depth_sigma_m >= 0.0 && p.keep_clear_m >= 0.0,
          "placement spreads and keep_clear must be >= 0");
  require(p.sigma0_max_m >= 0.0 && p.sigma_rate_mps >= 0.0, "sigma0_max and sigma_rate must be >= 0");
  require(p.step_period_s > 0.0, "step_period_s must be > 0");
  require(p.step_min_m >= 0.0 && p.step_max_m >= p.step_min_m, "need 0 <= step_min <= step_max");
  require(p.vertical_step_scale >= 0.0, "vertical_step_scale must be >= 0");
  require(p.speed_min_mps >= 0.0 && p.speed_max_mps >= p.speed_min_mps, "need 0 <= speed_min <= speed_max");
  require(std::isfinite(p.drift_gain), "drift_gain must be finite");
  require(p.dyn_noise_m2_per_s >= 0.0, "dyn_noise_m2_per_s must be >= 0");
  require(p.max_substep_s > 0.0, "max_substep_s must be > 0");
  require(std::isfinite(p.drift_sigma_per_m) && p.drift_sigma_per_m >= 0.0,
          "drift_sigma_per_m must be finite and >= 0");
  require(p.drift_sigma_per_m == 0.0 || p.kind == ObstacleKind::Dynamic,
          "drift_sigma_per_m applies to the dynamic kind only");
}

double reflect(double x, double lo, double hi) {
  for (int i = 0; i < 4 && (x < lo || x > hi); ++i) {
    if (x < lo) x = 2.0 * lo - x;
    if (x > hi) x = 2.0 * hi - x;
  }
  return std::clamp(x, lo, hi);
}

// +-U(a, b): magnitude uniform in [a, b], random sign (Eq. 17).
double signed_step(Pcg32& rng, double a, double b) {
  const double mag = rng.uniform(a, b);
  return (rng.next_u32() & 1u) ? mag : -mag;
}

}  // namespace

const char* to_string(ObstacleKind k) {
  switch (k) {
    case ObstacleKind::QuasiStatic: return "quasi-static";
    case ObstacleKind::Moving: return "moving";
    case ObstacleKind::Dynamic: return "dynamic";
  }
  return "unknown";
}

double ObstacleTruth::step_variance(double a, double b) { return (a * a + a * b + b * b) / 3.0; }

ObstacleTruth::ObstacleTruth(const ObstacleTruthParams& params) { add(params); }
ObstacleTruth::ObstacleTruth(const std::vector<ObstacleTruthParams>& groups) {
  for (const auto& g : groups) add(g);
}

void ObstacleTruth::add(const ObstacleTruthParams& p) {
  validate(p);
  if (time_s_ != 0.0) throw std::invalid_argument("ObstacleTruth::add: only at t = 0");
  const int group = groups_++;
  // Streams: (kind, group, obstacle index) -> one generation and one motion stream each.
  const std::uint64_t base = (static_cast<std::uint64_t>(p.kind) + 1u) << 40 | static_cast<std::uint64_t>(group) << 20;
  const Vec3d leg = p.destination_m - p.start_m;
  const double leg_len = leg.norm();
  for (int i = 0; i < p.count; ++i) {
    Pcg32 gen = derive_rng(p.seed, base + 2u * static_cast<std::uint64_t>(i));
    TruthObstacle o;
    o.id = static_cast<int>(obstacles_.size());
    o.kind = p.kind;
    o.nominal_radius_m = gen.uniform(p.radius_min_m, p.radius_max_m);
    o.radius_m = o.nominal_radius_m;
    o.sigma0_m = gen.uniform(0.0, p.sigma0_max_m);  // Eq. 16: Theta_Ur ~ U(0, sigma2)
    o.sigma_m = o.sigma0_m;
    const double clear = o.nominal_radius_m + 2.0 * o.sigma0_m + p.keep_clear_m;
    bool placed = false;
    for (int attempt = 0; attempt < 10000 && !placed; ++attempt) {
      Vec3d c;
      if (p.placement == ObstaclePlacement::AlongLeg) {
        // Eq. 16: a point of the leg shortened by r0 at both ends, plus the N(0, sigma1) offset.
        const double usable = std::max(0.0, leg_len - 2.0 * o.nominal_radius_m);
        const double s = leg_len > 0.0 ? (o.nominal_radius_m + gen.uniform01() * usable) / leg_len : 0.0;
        c = p.start_m + s * leg;
        c.x() += gen.normal(0.0, p.lateral_sigma_m);
        c.y() += gen.normal(0.0, p.lateral_sigma_m);
        c.z() += gen.normal(0.0, p.depth_sigma_m);
      } else {
        c = Vec3d(gen.uniform(p.north_min_m, p.north_max_m), gen.uniform(p.east_min_m, p.east_max_m),
                  gen.uniform(p.depth_min_m, p.depth_max_m));
      }
      const bool inside = c.x() >= p.north_min_m && c.x() <= p.north_max_m && c.y() >= p.east_min_m &&
                          c.y() <= p.east_max_m && c.z() >= p.depth_min_m && c.z() <= p.depth_max_m;
      if (inside && (c - p.start_m).norm() >= clear && (c - p.destination_m).norm() >= clear) {
        o.position_m = c;
        placed = true;
      }
    }
    require(placed, "could not place obstacle " + std::to_string(i) + " inside the volume clear of start/destination");
    o.initial_position_m = o.position_m;
    if (p.kind == ObstacleKind::Dynamic) {
      const double speed = gen.uniform(p.speed_min_mps, p.speed_max_mps);
      const double course = gen.uniform(0.0, fm::kTwoPi);
      o.self_velocity_mps = Vec3d(speed * fm::cos(course), speed * fm::sin(course), 0.0);
      o.velocity_mps = o.self_velocity_mps;
    }
    obstacles_.push_back(o);
    entries_.push_back(Entry{p, derive_rng(p.seed, base + 2u * static_cast<std::uint64_t>(i) + 1u)});
    group_of_.push_back(group);
  }
}

double ObstacleTruth::sigma_at(std::size_t i, double t_s) const {
  const TruthObstacle& o = obstacles_.at(i);
  const ObstacleTruthParams& p = entries_.at(i).params;
  const double t = std::max(0.0, t_s);
  switch (o.kind) {
    case ObstacleKind::QuasiStatic: return o.sigma0_m + p.sigma_rate_mps * t;
    case ObstacleKind::Moving:
      return std::sqrt(o.sigma0_m * o.sigma0_m + step_variance(p.step_min_m, p.step_max_m) * t / p.step_period_s);
    case ObstacleKind::Dynamic:
      return std::sqrt(o.sigma0_m * o.sigma0_m + p.dyn_noise_m2_per_s * t) + p.drift_sigma_per_m * o.drift_m;
  }
  return o.sigma0_m;
}

void ObstacleTruth::keep_inside(TruthObstacle& o, const ObstacleTruthParams& p) const {
  const Vec3d before = o.position_m;
  o.position_m.x() = reflect(o.position_m.x(), p.north_min_m, p.north_max_m);
  o.position_m.y() = reflect(o.position_m.y(), p.east_min_m, p.east_max_m);
  o.position_m.z() = reflect(o.position_m.z(), p.depth_min_m, p.depth_max_m);
  // A self-propelled obstacle that bounced off a wall turns back instead of pressing on it.
  for (int k = 0; k < 3; ++k)
    if (o.position_m[k] != before[k]) o.self_velocity_mps[k] = -o.self_velocity_mps[k];
}

void ObstacleTruth::step_event(TruthObstacle& o, Entry& e) {
  const ObstacleTruthParams& p = e.params;
  if (o.kind == ObstacleKind::QuasiStatic || o.kind == ObstacleKind::Dynamic) {
    // Eq. 16: Theta_r ~ N(r0, Theta_Ur(t)): the apparent size is uncertain; clamped to the 2-sigma
    // boundary (the paper's 98 % sphere) and to half the nominal radius. A dynamic obstacle's
    // sigma(t) carries the B1-B3 growth (Eq. 18), so its radius changes with its position.
    const double z = e.motion.normal();
    o.radius_m = std::clamp(o.nominal_radius_m + o.sigma_m * z, 0.5 * o.nominal_radius_m, o.boundary_m());
  } else if (o.kind == ObstacleKind::Moving) {
    // Eq. 17: Theta_p(t) = Theta_p(t-1) +- U(a, b) per horizontal axis.
    o.position_m.x() += signed_step(e.motion, p.step_min_m, p.step_max_m);
    o.position_m.y() += signed_step(e.motion, p.step_min_m, p.step_max_m);
    if (p.vertical_step_scale > 0.0)
      o.position_m.z() += p.vertical_step_scale * signed_step(e.motion, p.step_min_m, p.step_max_m);
    keep_inside(o, p);
  }
  ++o.steps;
}

// Eq. 18 as docs/model.md fixes it: dp/dt = v_self + drift_gain * c(p), midpoint rule, plus the
// white position noise X ~ N(0, sigma3) as N(0, q h) per horizontal axis per sub-step. The drift
// distance D (B1-B3's U_R^C integrated: |drift_gain * c| at the midpoint, the same rule) feeds
// the radius update through sigma_at.
template <typename Drift>
void ObstacleTruth::advance_dynamic(TruthObstacle& o, Entry& e, double dt_s, const Drift& drift) const {
  const ObstacleTruthParams& p = e.params;
  const int n = std::max(1, static_cast<int>(std::ceil(dt_s / p.max_substep_s - 1e-9)));
  const double h = dt_s / n;
  for (int s = 0; s < n && h > 0.0; ++s) {
    const Vec3d v1 = o.self_velocity_mps + p.drift_gain * drift(o.position_m);
    const Vec3d mid = o.position_m + 0.5 * h * v1;
    const Vec3d c_mid = p.drift_gain * drift(mid);
    const Vec3d v2 = o.self_velocity_mps + c_mid;
    o.position_m += h * v2;
    o.velocity_mps = v2;
    o.drift_m += h * c_mid.norm();
    if (p.dyn_noise_m2_per_s > 0.0) {
      const double sd = std::sqrt(p.dyn_noise_m2_per_s * h);
      o.position_m.x() += e.motion.normal(0.0, sd);
      o.position_m.y() += e.motion.normal(0.0, sd);
    }
    keep_inside(o, p);
  }
}

// Radius draws and random-walk steps at k * T for k = steps + 1 ... while k * T <= t1 (independent
// of how time is chunked, except a dynamic sigma, whose drift part is the one integrated so far).
void ObstacleTruth::radius_events(std::size_t i, double t1) {
  TruthObstacle& o = obstacles_[i];
  Entry& e = entries_[i];
  for (;;) {
    const double t_event = static_cast<double>(o.steps + 1) * e.params.step_period_s;
    if (t_event > t1 + 1e-9) break;
    o.sigma_m = sigma_at(i, t_event);
    step_event(o, e);
  }
}

void ObstacleTruth::advance(double dt_s, const CurrentFn& current) {
  if (!(dt_s >= 0.0) || !std::isfinite(dt_s)) throw std::invalid_argument("ObstacleTruth::advance: dt_s must be >= 0");
  const double t1 = time_s_ + dt_s;
  auto drift = [&](const Vec3d& x) -> Vec3d { return current ? current(x.x(), x.y(), x.z()) : Vec3d::Zero(); };
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    TruthObstacle& o = obstacles_[i];
    Entry& e = entries_[i];
    const ObstacleTruthParams& p = e.params;
    if (o.kind == ObstacleKind::Dynamic) {
      advance_dynamic(o, e, dt_s, drift);
      if (p.drift_sigma_per_m > 0.0) radius_events(i, t1);  // Eq. 18's radius update (B1-B3)
    } else {
      radius_events(i, t1);
    }
  }
  time_s_ = t1;
  for (std::size_t i = 0; i < obstacles_.size(); ++i) obstacles_[i].sigma_m = sigma_at(i, time_s_);
}

std::vector<Vec3d> ObstacleTruth::positions() const {
  std::vector<Vec3d> out;
  out.reserve(obstacles_.size());
  for (const auto& o : obstacles_) out.push_back(o.position_m);
  return out;
}
std::vector<double> ObstacleTruth::radii() const {
  std::vector<double> out;
  for (const auto& o : obstacles_) out.push_back(o.radius_m);
  return out;
}
std::vector<double> ObstacleTruth::sigmas() const {
  std::vector<double> out;
  for (const auto& o : obstacles_) out.push_back(o.sigma_m);
  return out;
}
std::vector<double> ObstacleTruth::boundaries() const {
  std::vector<double> out;
  for (const auto& o : obstacles_) out.push_back(o.boundary_m());
  return out;
}

}  // namespace rdv::sil
