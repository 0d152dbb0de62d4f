// sil/sim/sensors.cpp — sonar, HADCP and navigation models (docs/sil.md).
#include "sil/sim/sensors.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "firmware/core/fmath.hpp"

namespace rdv::sil::sim {
namespace {

constexpr double kDegToRad = fm::kPi / 180.0;

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("sil::sim sensor: ") + what);
}
bool finite(double x) { return std::isfinite(x); }
bool finite_nonneg(double x) { return std::isfinite(x) && x >= 0.0; }
bool finite_pos(double x) { return std::isfinite(x) && x > 0.0; }

// Body frame (x forward, y starboard, z down) of an NED vector: the inverse of yaw * pitch, roll
// zero, the convention world::ObstacleTracker uses to turn contacts back into NED.
Eigen::Vector3d ned_to_body(const Eigen::Vector3d& v, double heading, double pitch) {
  const double ch = fm::cos(heading), sh = fm::sin(heading);
  const double cp = fm::cos(pitch), sp = fm::sin(pitch);
  // Undo yaw.
  const double x1 = ch * v.x() + sh * v.y();
  const double y1 = -sh * v.x() + ch * v.y();
  const double z1 = v.z();
  // Undo pitch (forward (1,0,0) maps to (cp, 0, -sp) in the level frame).
  return Eigen::Vector3d(cp * x1 - sp * z1, y1, sp * x1 + cp * z1);
}

double hypot2(double a, double b) { return fm::sqrt(a * a + b * b); }

}  // namespace

int poisson(Pcg32& rng, double mean) {
  if (!(mean > 0.0)) return 0;
  const double limit = fm::exp(-mean);
  int k = 0;
  double p = rng.uniform01();
  while (p > limit) {
    ++k;
    p *= rng.uniform01();
  }
  return k;
}

// ---- Sonar -----------------------------------------------------------------------------------

SonarSim::SonarSim(const SonarParams& p, std::uint64_t seed, std::uint64_t stream_id)
    : params_(p), rng_(derive_rng(seed, stream_id)) {
  require(finite_pos(p.rate_hz), "sonar rate_hz must be > 0");
  require(finite_pos(p.horizontal_fov_deg) && p.horizontal_fov_deg <= 360.0, "sonar horizontal_fov_deg in (0, 360]");
  require(finite_pos(p.vertical_fov_deg) && p.vertical_fov_deg <= 180.0, "sonar vertical_fov_deg in (0, 180]");
  require(finite_nonneg(p.min_range_m) && finite(p.max_range_m) && p.min_range_m < p.max_range_m,
          "sonar needs 0 <= min_range_m < max_range_m");
  require(finite(p.p_detect) && p.p_detect >= 0.0 && p.p_detect <= 1.0, "sonar p_detect in [0, 1]");
  require(finite_nonneg(p.range_sigma_m) && finite_nonneg(p.bearing_sigma_deg) &&
              finite_nonneg(p.elevation_sigma_deg) && finite_nonneg(p.radius_sigma_m),
          "sonar sigmas must be finite and >= 0");
  require(finite_nonneg(p.false_contacts_per_ping) && p.false_contacts_per_ping <= 100.0,
          "sonar false_contacts_per_ping in [0, 100]");
  require(finite_pos(p.min_radius_m) && finite_nonneg(p.false_radius_min_m) && finite(p.false_radius_max_m) &&
              p.false_radius_min_m <= p.false_radius_max_m,
          "sonar radius limits");
  require(finite_pos(p.beam_width_deg) && p.beam_width_deg <= p.horizontal_fov_deg, "sonar beam_width_deg in (0, fov]");
  require(finite_pos(p.r50_m) && finite_pos(p.r50_radius_m) && finite_pos(p.detect_width_m),
          "sonar r50_m, r50_radius_m and detect_width_m must be > 0");
  require(finite(p.coast_p_detect) && p.coast_p_detect >= 0.0 && p.coast_p_detect <= 1.0,
          "sonar coast_p_detect in [0, 1]");
  require(p.coast_group_beams >= 1 && p.coast_group_beams <= 64, "sonar coast_group_beams in 1..64");
}

SonarGeometry SonarSim::geometry(const VehiclePose& v, const TruthObstacle& o) const {
  SonarGeometry g;
  const Eigen::Vector3d b = ned_to_body(o.position_m - v.position_m, v.heading_rad, v.pitch_rad);
  g.centre_range_m = b.norm();
  g.surface_range_m = g.centre_range_m - o.radius_m;
  g.bearing_rad = fm::atan2(b.y(), b.x());
  g.elevation_rad = fm::atan2(-b.z(), hypot2(b.x(), b.y()));
  // asin(r / d) written with atan2; inside the sphere the whole field of view is filled.
  const double d = g.centre_range_m, r = std::max(0.0, o.radius_m);
  g.half_angle_rad = (d > r) ? fm::atan2(r, fm::sqrt(d * d - r * r)) : fm::kHalfPi;
  const double hh = 0.5 * params_.horizontal_fov_deg * kDegToRad;
  const double hv = 0.5 * params_.vertical_fov_deg * kDegToRad;
  g.in_view = g.surface_range_m >= params_.min_range_m && g.surface_range_m <= params_.max_range_m &&
              std::fabs(g.bearing_rad) - g.half_angle_rad <= hh && std::fabs(g.elevation_rad) - g.half_angle_rad <= hv;
  return g;
}

void SonarSim::add_contact(double range, double bearing, double elevation, double radius) {
  hal::SonarContact c;
  c.range_m = static_cast<float>(std::max(0.0, range));
  c.bearing_rad = static_cast<float>(fm::wrap_pi(bearing));
  c.elevation_rad = static_cast<float>(std::clamp(elevation, -fm::kHalfPi, fm::kHalfPi));
  c.radius_m = static_cast<float>(std::max(params_.min_radius_m, radius));
  found_.push_back(c);
}

double SonarSim::detection_probability(double surface_range_m, double radius_m) const {
  const SonarParams& p = params_;
  if (!p.range_size_detection) return p.p_detect;
  const double r50 = p.r50_m * fm::sqrt(std::max(radius_m, 0.1) / p.r50_radius_m);
  return p.p_detect / (1.0 + fm::exp((surface_range_m - r50) / p.detect_width_m));
}

double SonarSim::land_range_m(const VehiclePose& v, double bearing) const {
  const SonarParams& p = params_;
  if (coast_ == nullptr || !coast_->ready()) return p.max_range_m + 1.0;
  const double cb = fm::cos(bearing), sb = fm::sin(bearing);
  double r = p.min_range_m;
  // Sphere tracing: the clearance is the distance to the nearest land, so a step of that length
  // never jumps over it; 0.5 m at least (a beam grazing the shore), 512 steps at most.
  for (int i = 0; i < 512 && r <= p.max_range_m; ++i) {
    const double c = coast_->clearance_m(static_cast<float>(v.position_m.x() + r * cb),
                                         static_cast<float>(v.position_m.y() + r * sb));
    if (!(c > 0.0)) return r;  // land, or beyond the chart (kNoClearance_m: deep land)
    r += std::max(c, 0.5);
  }
  return p.max_range_m + 1.0;
}

// The idealised sonar: every obstacle in view may be seen, with its true radius (plus noise).
void SonarSim::ping_ideal(const VehiclePose& v, const std::vector<TruthObstacle>& obstacles) {
  const SonarParams& p = params_;
  for (const TruthObstacle& o : obstacles) {
    if (!o.position_m.allFinite() || !finite(o.radius_m)) continue;
    const SonarGeometry g = geometry(v, o);
    if (!g.in_view) continue;
    ++stats_.in_view;
    if (rng_.uniform01() >= detection_probability(g.surface_range_m, o.radius_m)) {
      ++stats_.missed;
      continue;
    }
    ++stats_.detected;
    const double range = p.range_to_surface ? g.surface_range_m : g.centre_range_m;
    const double nr = rng_.normal(0.0, p.range_sigma_m);
    const double nb = rng_.normal(0.0, p.bearing_sigma_deg * kDegToRad);
    const double ne = rng_.normal(0.0, p.elevation_sigma_deg * kDegToRad);
    const double nrad = rng_.normal(0.0, p.radius_sigma_m);
    add_contact(range + nr, g.bearing_rad + nb, g.elevation_rad + ne, o.radius_m + nrad);
  }
}

void SonarSim::add_false_contacts() {
  const SonarParams& p = params_;
  const int n_false = poisson(rng_, p.false_contacts_per_ping);
  const double hh = 0.5 * p.horizontal_fov_deg * kDegToRad;
  const double hv = 0.5 * p.vertical_fov_deg * kDegToRad;
  for (int k = 0; k < n_false; ++k) {
    // Uniform over the sector's area: range with density proportional to r.
    const double r2 = rng_.uniform(p.min_range_m * p.min_range_m, p.max_range_m * p.max_range_m);
    const double bearing = rng_.uniform(-hh, hh);
    const double elevation = rng_.uniform(-hv, hv);
    const double radius = rng_.uniform(p.false_radius_min_m, p.false_radius_max_m);
    add_contact(fm::sqrt(r2), bearing, elevation, radius);
    ++stats_.false_contacts;
  }
}

namespace {
constexpr int kLand = -1, kNone = -2;  // beam owners that are not an obstacle

// Range along a beam at angle delta off the centre direction of a sphere (centre range d, radius
// r) to its surface, or a negative value when the beam's centre ray misses it.
double sphere_hit_m(double d, double r, double delta) {
  const double s = d * fm::sin(delta);
  const double under = r * r - s * s;
  if (!(under >= 0.0) || fm::cos(delta) <= 0.0) return -1.0;
  return d * fm::cos(delta) - fm::sqrt(under);
}

}  // namespace

// The beam model (docs/sil.md "The beam model"): each beam's first return is the nearest of the
// land and the obstacles it crosses; an obstacle is seen through the beams it owns (all the
// beams it crosses, without occlusion), detected with the range-and-size probability, its
// bearing the mean of those beams and its radius from their angular extent; runs of land beams
// are the coast's echoes. Draws: per obstacle in the given order as the ideal sonar, then one per
// coast echo.
void SonarSim::ping_beams(const VehiclePose& v, const std::vector<TruthObstacle>& obstacles) {
  const SonarParams& p = params_;
  const double hh = 0.5 * p.horizontal_fov_deg * kDegToRad;
  const int n = std::max(1, static_cast<int>(std::ceil(2.0 * hh / (p.beam_width_deg * kDegToRad))));
  const double bw = 2.0 * hh / n;
  auto beam_bearing = [&](int k) { return -hh + (k + 0.5) * bw; };
  beam_range_.assign(static_cast<std::size_t>(n), p.max_range_m + 1.0);
  beam_owner_.assign(static_cast<std::size_t>(n), kNone);
  if (p.occlusion || p.coast_returns)
    for (int k = 0; k < n; ++k) {
      const double lr = land_range_m(v, v.heading_rad + beam_bearing(k));
      if (lr <= p.max_range_m) beam_range_[k] = lr, beam_owner_[k] = kLand;
    }
  std::vector<SonarGeometry> geo(obstacles.size());
  auto span = [&](const SonarGeometry& g, int& k0, int& k1) {  // beams whose cone meets the sphere's
    k0 = std::max(0, static_cast<int>(std::floor((g.bearing_rad - g.half_angle_rad + hh) / bw - 0.5)));
    k1 = std::min(n - 1, static_cast<int>(std::ceil((g.bearing_rad + g.half_angle_rad + hh) / bw - 0.5)));
  };
  // A beam's return from a sphere: where its centre ray meets it; a sphere narrower than a beam
  // answers in the beam nearest its centre, at its near surface.
  auto beam_hit = [&](const SonarGeometry& g, double r, int k) {
    const double hit = sphere_hit_m(g.centre_range_m, r, beam_bearing(k) - g.bearing_rad);
    if (hit >= 0.0) return hit;
    const int nearest = static_cast<int>(std::floor((g.bearing_rad + hh) / bw));
    return k == nearest ? g.surface_range_m : -1.0;
  };
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const TruthObstacle& o = obstacles[i];
    if (!o.position_m.allFinite() || !finite(o.radius_m)) continue;
    geo[i] = geometry(v, o);
    if (!geo[i].in_view || !p.occlusion) continue;
    int k0 = 0, k1 = -1;
    span(geo[i], k0, k1);
    for (int k = k0; k <= k1; ++k) {
      const double hit = beam_hit(geo[i], o.radius_m, k);
      if (hit >= 0.0 && hit < beam_range_[k]) beam_range_[k] = hit, beam_owner_[k] = static_cast<int>(i);
    }
  }
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const SonarGeometry& g = geo[i];
    if (!g.in_view) continue;
    ++stats_.in_view;
    const TruthObstacle& o = obstacles[i];
    int k0 = 0, k1 = -1;
    double near = p.max_range_m + 1.0;
    span(g, k0, k1);
    beam_set_.clear();
    for (int k = k0; k <= k1; ++k) {
      const double hit = beam_hit(g, o.radius_m, k);
      if (hit < 0.0 || (p.occlusion ? beam_owner_[k] != static_cast<int>(i) : hit > p.max_range_m)) continue;
      beam_set_.push_back(k);
      near = std::min(near, hit);
    }
    if (beam_set_.empty()) {
      ++stats_.occluded;
      continue;
    }
    if (rng_.uniform01() >= detection_probability(near, o.radius_m)) {
      ++stats_.missed;
      continue;
    }
    ++stats_.detected;
    double radius = o.radius_m, bearing = g.bearing_rad, range = p.range_to_surface ? near : g.centre_range_m;
    double nr = 0.0;
    if (p.radius_from_extent)
      estimate_from_returns(g, o.radius_m, bw, hh, range, bearing, radius);
    else
      nr = rng_.normal(0.0, p.range_sigma_m);
    const double nb = rng_.normal(0.0, p.bearing_sigma_deg * kDegToRad);
    const double ne = rng_.normal(0.0, p.elevation_sigma_deg * kDegToRad);
    const double nrad = p.radius_from_extent ? 0.0 : rng_.normal(0.0, p.radius_sigma_m);
    add_contact(range + nr, bearing + nb, g.elevation_rad + ne, radius + nrad);
  }
  if (p.coast_returns) add_coast_echoes(v, n, bw, hh);
}

// The contact from the beams an obstacle answered in (beam_set_, in bearing order), each return's
// range with its own noise (range_sigma_m): the half angle the returns span (the centres of the
// outermost beams, plus half a beam each side) and the nearest return q give the sphere that
// fills that angle, r = q sin a / (1 - sin a), centred on the span. A sphere partly hidden, or cut
// by the edge of the field of view, is seen smaller, as a real sonar sees it.
void SonarSim::estimate_from_returns(const SonarGeometry& g, double true_radius, double bw, double hh, double& range,
                                     double& bearing, double& radius) {
  const SonarParams& p = params_;
  double near = 1e300;
  for (int k : beam_set_) {
    double hit = sphere_hit_m(g.centre_range_m, true_radius, -hh + (k + 0.5) * bw - g.bearing_rad);
    if (hit < 0.0) hit = g.surface_range_m;
    near = std::min(near, std::max(p.min_range_m, hit + rng_.normal(0.0, p.range_sigma_m)));
  }
  const int first = beam_set_.front(), last = beam_set_.back();
  const double sa = fm::sin(std::min(0.5 * (last - first + 1) * bw, 1.2));
  radius = near * sa / (1.0 - sa);
  bearing = -hh + 0.5 * (first + last + 1) * bw;
  range = p.range_to_surface ? near : near + radius;
}

// Runs of adjacent land beams, at most coast_group_beams long, each one echo at the run's mean
// range and bearing, its radius the half chord of the run; at the vehicle's depth.
void SonarSim::add_coast_echoes(const VehiclePose& v, int n, double bw, double hh) {
  const SonarParams& p = params_;
  for (int k = 0; k < n;) {
    if (beam_owner_[k] != kLand) {
      ++k;
      continue;
    }
    int m = 0;
    double range_sum = 0.0;
    while (k + m < n && m < p.coast_group_beams && beam_owner_[k + m] == kLand) range_sum += beam_range_[k + m++];
    const double mean_r = range_sum / m;
    const double bearing = -hh + (k + 0.5 * m) * bw;
    k += m;
    if (rng_.uniform01() >= p.coast_p_detect) continue;
    const double radius = mean_r * fm::sin(0.5 * m * bw);
    const double range = p.range_to_surface ? mean_r : mean_r + radius;
    const double nr = rng_.normal(0.0, p.range_sigma_m);
    const double nb = rng_.normal(0.0, p.bearing_sigma_deg * kDegToRad);
    add_contact(range + nr, bearing + nb, -v.pitch_rad, radius);
    ++stats_.coast_echoes;
  }
}

hal::SonarScan SonarSim::ping(hal::TimeUs t_us, const VehiclePose& v, const std::vector<TruthObstacle>& obstacles) {
  ++stats_.pings;
  found_.clear();
  if (beam_model())
    ping_beams(v, obstacles);
  else
    ping_ideal(v, obstacles);
  add_false_contacts();
  // A sonar reports echoes in range order; when the tracker's limit is hit the farthest go.
  std::stable_sort(found_.begin(), found_.end(),
                   [](const hal::SonarContact& a, const hal::SonarContact& b) { return a.range_m < b.range_m; });
  hal::SonarScan scan;
  scan.time_us = t_us;
  const std::size_t n = std::min(found_.size(), hal::kSonarMaxContacts);
  stats_.dropped_cap += found_.size() - n;
  for (std::size_t i = 0; i < n; ++i) scan.contacts[i] = found_[i];
  scan.count = static_cast<std::uint8_t>(n);
  return scan;
}

// ---- HADCP -----------------------------------------------------------------------------------

HadcpSim::HadcpSim(const HadcpParams& p, std::uint64_t seed, std::uint64_t stream_id)
    : params_(p), rng_(derive_rng(seed, stream_id)) {
  require(finite_pos(p.ping_period_s), "hadcp ping_period_s must be > 0");
  require(finite(p.mount_angle_deg), "hadcp mount_angle_deg must be finite");
  require(finite_nonneg(p.blank_m) && finite_pos(p.cell_m), "hadcp blank_m >= 0 and cell_m > 0");
  require(p.cell_count >= 1 && p.cell_count <= static_cast<int>(hal::kHadcpMaxCells),
          "hadcp cell_count in 1..hal::kHadcpMaxCells");
  require(finite_nonneg(p.noise_fraction) && finite_nonneg(p.noise_floor_mps), "hadcp noise must be >= 0");
  require(finite(p.correlation_near) && finite(p.correlation_far) && finite_nonneg(p.correlation_sigma),
          "hadcp correlation parameters");
  require(finite(p.bad_cell_probability) && p.bad_cell_probability >= 0.0 && p.bad_cell_probability <= 1.0,
          "hadcp bad_cell_probability in [0, 1]");
  require(finite_nonneg(p.bad_cell_speed_mps) && finite_nonneg(p.heading_sigma_deg), "hadcp bad cell / heading");
}

double HadcpSim::noise_sigma_mps(const Eigen::Vector2d& c, const Eigen::Vector2d& vehicle_v) const {
  const Eigen::Vector2d measured = params_.noise_relative_to_instrument ? Eigen::Vector2d(c - vehicle_v) : c;
  return params_.noise_fraction * hypot2(measured.x(), measured.y()) + params_.noise_floor_mps;
}

hal::HadcpProfile HadcpSim::ping(hal::TimeUs t_us, const VehiclePose& v, const CurrentFn& current) {
  const HadcpParams& p = params_;
  ++stats_.pings;
  const double t_s = static_cast<double>(t_us) * 1e-6;
  const double beam = fm::wrap_pi(v.heading_rad + p.mount_angle_deg * kDegToRad);
  const double cb = fm::cos(beam), sb = fm::sin(beam);
  const Eigen::Vector2d vv(v.ground_velocity_mps.x(), v.ground_velocity_mps.y());
  hal::HadcpProfile prof;
  prof.time_us = t_us;
  prof.depth_m = static_cast<float>(v.position_m.z());
  // The compass error: the instrument's velocities reach NED through the heading it believes, so
  // the whole profile turns by the error, and the beam heading it reports is off by as much.
  const double heading_error = rng_.normal(0.0, p.heading_sigma_deg * kDegToRad);
  const double ce = fm::cos(heading_error), se = fm::sin(heading_error);
  prof.beam_heading_rad = static_cast<float>(fm::wrap_pi(beam + heading_error));
  const double r_first = cell_range_m(0), r_last = cell_range_m(p.cell_count - 1);
  for (int i = 0; i < p.cell_count; ++i) {
    const double r = cell_range_m(i);
    const double n = v.position_m.x() + r * cb, e = v.position_m.y() + r * sb;
    Eigen::Vector3d c = current ? current(n, e, v.position_m.z(), t_s) : Eigen::Vector3d::Zero();
    if (!c.allFinite()) c.setZero();
    const Eigen::Vector2d ch(c.x(), c.y());
    const double sigma = noise_sigma_mps(ch, vv);
    const bool bad = rng_.uniform01() < p.bad_cell_probability;
    const double du = rng_.normal(0.0, sigma), dv = rng_.normal(0.0, sigma);
    const double frac = (p.cell_count > 1) ? (r - r_first) / (r_last - r_first) : 0.0;
    double corr =
        p.correlation_near + (p.correlation_far - p.correlation_near) * frac + rng_.normal(0.0, p.correlation_sigma);
    hal::HadcpCell& cell = prof.cells[i];
    cell.range_m = static_cast<float>(r);
    if (bad) {
      ++stats_.bad_cells;
      cell.vel_north_mps = static_cast<float>(rng_.uniform(-p.bad_cell_speed_mps, p.bad_cell_speed_mps));
      cell.vel_east_mps = static_cast<float>(rng_.uniform(-p.bad_cell_speed_mps, p.bad_cell_speed_mps));
      corr = rng_.uniform(0.0, 0.4);
    } else {
      const double un = c.x() + du, ue = c.y() + dv;
      const bool turn = p.heading_sigma_deg > 0.0;  // none: the values bit for bit as before the compass error
      cell.vel_north_mps = static_cast<float>(turn ? ce * un - se * ue : un);
      cell.vel_east_mps = static_cast<float>(turn ? se * un + ce * ue : ue);
    }
    cell.correlation = static_cast<float>(std::clamp(corr, 0.0, 1.0));
  }
  prof.count = static_cast<std::uint8_t>(p.cell_count);
  stats_.cells += static_cast<std::uint64_t>(p.cell_count);
  return prof;
}

// ---- Navigation ------------------------------------------------------------------------------

NavigationSim::NavigationSim(const NavigationParams& p, std::uint64_t seed, std::uint64_t stream_id)
    : params_(p), rng_(derive_rng(seed, stream_id)) {
  require(finite_pos(p.rate_hz), "nav rate_hz must be > 0");
  require(finite_nonneg(p.position_sigma_m) && finite_pos(p.correlation_time_s) && finite_pos(p.position_bound_m),
          "nav position_sigma_m >= 0, correlation_time_s > 0, position_bound_m > 0");
  require(finite_nonneg(p.depth_sigma_m) && finite_nonneg(p.heading_sigma_deg) && finite_nonneg(p.pitch_sigma_deg) &&
              finite_nonneg(p.velocity_sigma_mps) && finite(p.claimed_sigma_m),
          "nav sigmas must be finite and >= 0");
}

hal::NavEstimate NavigationSim::sample(hal::TimeUs t_us, const VehiclePose& truth) {
  const NavigationParams& p = params_;
  const double dt = (started_ && t_us > last_us_) ? static_cast<double>(t_us - last_us_) * 1e-6 : 0.0;
  if (!started_ || t_us > last_us_) last_us_ = t_us;
  // First-order Gauss-Markov step, exact for any dt: e <- a e + sigma sqrt(1 - a^2) w.
  const double a = started_ ? fm::exp(-dt / p.correlation_time_s) : 0.0;
  const double q = started_ ? p.position_sigma_m * fm::sqrt(std::max(0.0, 1.0 - a * a)) : 0.0;
  const double wn = rng_.normal(), we = rng_.normal();
  if (started_) error_ = Eigen::Vector2d(a * error_.x() + q * wn, a * error_.y() + q * we);
  started_ = true;
  const double norm = error_.norm();
  if (norm > p.position_bound_m) error_ *= p.position_bound_m / norm;

  hal::NavEstimate nav;
  nav.time_us = t_us;
  nav.north_m = truth.position_m.x() + error_.x();
  nav.east_m = truth.position_m.y() + error_.y();
  nav.depth_m = std::max(0.0, truth.position_m.z() + rng_.normal(0.0, p.depth_sigma_m));
  nav.heading_rad =
      static_cast<float>(fm::wrap_pi(truth.heading_rad + rng_.normal(0.0, p.heading_sigma_deg * kDegToRad)));
  nav.pitch_rad = static_cast<float>(truth.pitch_rad + rng_.normal(0.0, p.pitch_sigma_deg * kDegToRad));
  nav.vel_north_mps = static_cast<float>(truth.ground_velocity_mps.x() + rng_.normal(0.0, p.velocity_sigma_mps));
  nav.vel_east_mps = static_cast<float>(truth.ground_velocity_mps.y() + rng_.normal(0.0, p.velocity_sigma_mps));
  nav.vel_down_mps = static_cast<float>(truth.ground_velocity_mps.z() + rng_.normal(0.0, p.velocity_sigma_mps));
  nav.position_sigma_m = static_cast<float>(p.claimed_sigma_m >= 0.0 ? p.claimed_sigma_m : p.position_sigma_m);
  nav.valid = true;
  return nav;
}

}  // namespace rdv::sil::sim
