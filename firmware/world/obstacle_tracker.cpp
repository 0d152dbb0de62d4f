// world/obstacle_tracker.cpp — sonar contacts to obstacle forecasts. The design (association,
// filter, confirmation, staleness, change signal) is written up in docs/ocean-obstacles.md.
#include "firmware/world/obstacle_tracker.hpp"

#include <cmath>

#include <Eigen/LU>  // fixed-size 3x3 inverse and determinant (closed form, no allocation)

#include "firmware/core/fmath.hpp"

namespace rdv::world {
namespace {

using Mat3 = Matf<3, 3>;
using Mat6 = ObstacleTrack::Cov;

bool finite(float v) { return std::isfinite(v); }
bool finite(double v) { return std::isfinite(v); }

constexpr float kNoPair = -1.0f;  // d2_ of a (contact, track) pair outside the gate

float seconds_between(hal::TimeUs from_us, hal::TimeUs to_us) {
  if (to_us <= from_us) return 0.0f;
  return static_cast<float>(static_cast<double>(to_us - from_us) * 1.0e-6);
}

// Largest eigenvalue bound of a symmetric PSD 3x3 block (Gershgorin): cheap, exact arithmetic,
// and never below the true value, which keeps the exported sigma conservative.
float max_eig_bound(const Mat3& A) {
  float best = 0.0f;
  for (int i = 0; i < 3; ++i) {
    float row = A(i, i);
    for (int j = 0; j < 3; ++j)
      if (j != i) row += std::fabs(A(i, j));
    if (row > best) best = row;
  }
  return best;
}

// Body-frame axes of a contact: unit direction and the two unit derivatives (bearing, elevation),
// rotated to NED. Body x forward, y starboard, z down; elevation positive up.
struct ContactAxes {
  Vec3f along, across, up;
};
ContactAxes contact_axes(const hal::SonarContact& c, const hal::NavEstimate& nav) {
  const float cb = fm::cosf(c.bearing_rad), sb = fm::sinf(c.bearing_rad);
  const float ce = fm::cosf(c.elevation_rad), se = fm::sinf(c.elevation_rad);
  const float cp = fm::cosf(nav.pitch_rad), sp = fm::sinf(nav.pitch_rad);
  const float ch = fm::cosf(nav.heading_rad), sh = fm::sinf(nav.heading_rad);
  Mat3 pitch;  // nose up positive: body forward -> (cos p, 0, -sin p) in a level frame
  pitch << cp, 0.0f, sp, 0.0f, 1.0f, 0.0f, -sp, 0.0f, cp;
  Mat3 yaw;  // 0 = north, positive towards east
  yaw << ch, -sh, 0.0f, sh, ch, 0.0f, 0.0f, 0.0f, 1.0f;
  const Mat3 body_to_ned = yaw * pitch;
  ContactAxes a;
  a.along = body_to_ned * Vec3f(ce * cb, ce * sb, -se);
  a.across = body_to_ned * Vec3f(-sb, cb, 0.0f);
  a.up = body_to_ned * Vec3f(-se * cb, -se * sb, -ce);
  return a;
}

}  // namespace

Status ObstacleTracker::init(const ObstacleTrackerConfig& c, const OperatingVolume& v) {
  ready_ = false;
  const float positives[] = {c.max_range_m,       c.range_sigma_m, c.bearing_sigma_rad,          c.elevation_sigma_rad,
                             c.max_radius_m,      c.gate_chi2,     c.initial_velocity_sigma_mps, c.radius_smoothing,
                             c.tentative_stale_s, c.stale_s};
  for (float p : positives) {
    if (!finite(p)) return Status::NotFinite;
    if (!(p > 0.0f)) return Status::InvalidArgument;
  }
  if (!finite(c.pos_random_walk_m2_per_s) || !finite(c.accel_psd_m2_per_s3)) return Status::NotFinite;
  if (c.pos_random_walk_m2_per_s < 0.0f || c.accel_psd_m2_per_s3 < 0.0f) return Status::InvalidArgument;
  if (!finite(c.forecast_horizon_s)) return Status::NotFinite;
  if (!(c.forecast_horizon_s > 0.0f)) return Status::InvalidArgument;
  if (!finite(c.coast_echo_margin_m)) return Status::NotFinite;
  if (c.coast_echo_margin_m < 0.0f) return Status::InvalidArgument;
  if (!finite(c.drift_sigma_per_m)) return Status::NotFinite;
  if (c.drift_sigma_per_m < 0.0f || c.drift_sigma_per_m > 1.0f) return Status::InvalidArgument;
  if (c.radius_smoothing > 1.0f || c.confirm_hits < 1) return Status::InvalidArgument;
  const float bounds[] = {v.north_min_m, v.north_max_m, v.east_min_m, v.east_max_m, v.depth_min_m, v.depth_max_m};
  for (float b : bounds)
    if (!finite(b)) return Status::NotFinite;
  if (!(v.north_min_m < v.north_max_m) || !(v.east_min_m < v.east_max_m) || !(v.depth_min_m < v.depth_max_m))
    return Status::InvalidArgument;
  config_ = c;
  volume_ = v;
  count_ = 0;
  last_scan_us_ = 0;
  version_ = 0;
  next_id_ = 1;
  stats_ = ObstacleTrackerStats{};
  ready_ = true;
  return Status::Ok;
}

Vec3f ObstacleTracker::contact_to_ned(const hal::SonarContact& c, const hal::NavEstimate& nav, bool to_surface) {
  const float r = c.range_m + (to_surface ? c.radius_m : 0.0f);
  const ContactAxes a = contact_axes(c, nav);
  const Vec3f origin(static_cast<float>(nav.north_m), static_cast<float>(nav.east_m), static_cast<float>(nav.depth_m));
  return origin + r * a.along;
}

Matf<3, 3> ObstacleTracker::measurement_cov(const hal::SonarContact& c, const hal::NavEstimate& nav) const {
  const ContactAxes a = contact_axes(c, nav);
  const float r = c.range_m + (config_.range_to_surface ? c.radius_m : 0.0f);
  const float s_r = config_.range_sigma_m;
  const float s_b = r * fm::cosf(c.elevation_rad) * config_.bearing_sigma_rad;  // arc length across
  const float s_e = r * config_.elevation_sigma_rad;
  Mat3 R = (s_r * s_r) * (a.along * a.along.transpose()) + (s_b * s_b) * (a.across * a.across.transpose()) +
           (s_e * s_e) * (a.up * a.up.transpose());
  // The navigator's horizontal uncertainty moves every contact with the vehicle.
  const float s_nav = finite(nav.position_sigma_m) && nav.position_sigma_m > 0.0f ? nav.position_sigma_m : 0.0f;
  R(0, 0) += s_nav * s_nav;
  R(1, 1) += s_nav * s_nav;
  // Floor keeps S invertible when a sigma is tiny (a contact at a few metres range).
  constexpr float kFloor_m2 = 1.0e-4f;
  for (int i = 0; i < 3; ++i) R(i, i) += kFloor_m2;
  return 0.5f * (R + R.transpose());
}

void ObstacleTracker::predict(ObstacleTrack& t, float dt_s) const {
  if (!(dt_s > 0.0f)) return;
  // F = [I dt*I; 0 I]: constant velocity.
  t.x.head<3>() += dt_s * t.x.tail<3>();
  const Mat3 Ppp = t.P.topLeftCorner<3, 3>();
  const Mat3 Ppv = t.P.topRightCorner<3, 3>();
  const Mat3 Pvp = t.P.bottomLeftCorner<3, 3>();
  const Mat3 Pvv = t.P.bottomRightCorner<3, 3>();
  const float q = config_.pos_random_walk_m2_per_s;
  const float a = config_.accel_psd_m2_per_s3;
  const Mat3 I = Mat3::Identity();
  // Q: position random walk q*dt on the position block plus the white-acceleration terms
  // a*[dt^3/3, dt^2/2; dt^2/2, dt] (continuous white-noise acceleration model).
  t.P.topLeftCorner<3, 3>() =
      Ppp + dt_s * (Ppv + Pvp) + (dt_s * dt_s) * Pvv + (q * dt_s + a * dt_s * dt_s * dt_s / 3.0f) * I;
  t.P.topRightCorner<3, 3>() = Ppv + dt_s * Pvv + (a * dt_s * dt_s / 2.0f) * I;
  t.P.bottomLeftCorner<3, 3>() = Pvp + dt_s * Pvv + (a * dt_s * dt_s / 2.0f) * I;
  t.P.bottomRightCorner<3, 3>() = Pvv + (a * dt_s) * I;
  t.P = 0.5f * (t.P + t.P.transpose());
}

// The velocity a track is believed to have when nothing is known of it: the water's, for
// obstacles that drift with it (Eq. 18), else none.
Vec3f ObstacleTracker::velocity_prior(const Vec3f& at) const {
  if (!config_.drift_with_current || current_ == nullptr || !current_->ready()) return Vec3f::Zero();
  const Vec3f c = current_->sample(at.x(), at.y(), at.z());
  return c.allFinite() ? c : Vec3f::Zero();
}

ObstacleForecast ObstacleTracker::forecast_of(const ObstacleTrack& t) const {
  ObstacleForecast f;
  f.track_id = t.id;
  f.position_m = t.x.head<3>();
  f.velocity_mps = t.x.tail<3>();
  f.t0_s = static_cast<float>(static_cast<double>(t.time_us) * 1.0e-6);
  f.radius_m = t.radius_m;
  f.sigma0_m = fm::sqrtf(max_eig_bound(t.P.topLeftCorner<3, 3>()));
  f.sigma_v_mps = fm::sqrtf(max_eig_bound(t.P.bottomRightCorner<3, 3>()));
  f.sigma_growth_m2_per_s = config_.pos_random_walk_m2_per_s;
  f.accel_psd_m2_per_s3 = config_.accel_psd_m2_per_s3;
  f.horizon_s = config_.forecast_horizon_s;
  if (config_.drift_with_current && current_ != nullptr && current_->ready()) drift_forecast(f);
  return f;
}

// Eq. 18 with what the firmware has (docs/ocean-obstacles.md "Forecast with the current"): the
// sonar gives the track's ground velocity, the current belief the water's; their difference is
// the obstacle's own propulsion, taken as constant. The centre is integrated over the horizon
// (midpoint rule, kDriftSteps steps) with the believed current along the way, and the forecast
// keeps the constant-velocity form the cost reads: the chord from t0 to the horizon's end. The
// radius update (B1-B3, U_R^C = the drift speed): 1-sigma + drift_sigma_per_m per metre drifted,
// spread evenly over the horizon as a rate added to the linear growth sigma_v_mps (so the
// boundary stays non-decreasing in time).
void ObstacleTracker::drift_forecast(ObstacleForecast& f) const {
  const float horizon = f.horizon_s;
  const Vec3f c0 = current_->sample(f.position_m.x(), f.position_m.y(), f.position_m.z());
  const Vec3f own = f.velocity_mps - c0;  // water-relative: the obstacle's propulsion
  const float h = horizon / static_cast<float>(kDriftSteps);
  Vec3f p = f.position_m;
  float drifted_m = 0.0f;
  for (int k = 0; k < kDriftSteps; ++k) {
    const Vec3f mid = p + (0.5f * h) * (own + current_->sample(p.x(), p.y(), p.z()));
    const Vec3f c_mid = current_->sample(mid.x(), mid.y(), mid.z());
    p += h * (own + c_mid);
    drifted_m += h * fm::sqrtf(c_mid.squaredNorm());
  }
  if (!finite(p.x()) || !finite(p.y()) || !finite(p.z()) || !finite(drifted_m)) return;  // keep the plain forecast
  f.velocity_mps = (p - f.position_m) / horizon;
  f.sigma_v_mps += config_.drift_sigma_per_m * drifted_m / horizon;
}

ObstacleTracker::ContactVerdict ObstacleTracker::check_contact(const hal::SonarContact& c, const hal::NavEstimate& nav,
                                                               Vec3f& ned) const {
  if (!finite(c.range_m) || !finite(c.bearing_rad) || !finite(c.elevation_rad) || !finite(c.radius_m) ||
      std::fabs(c.bearing_rad) > kMaxAngleRad || std::fabs(c.elevation_rad) > kMaxAngleRad)
    return ContactVerdict::NotFinite;
  if (!(c.range_m > 0.0f) || c.range_m > config_.max_range_m) return ContactVerdict::Range;
  if (c.radius_m < 0.0f || c.radius_m > config_.max_radius_m) return ContactVerdict::Radius;
  ned = contact_to_ned(c, nav, config_.range_to_surface);
  if (!finite(ned.x()) || !finite(ned.y()) || !finite(ned.z())) return ContactVerdict::NotFinite;
  if (ned.x() < volume_.north_min_m || ned.x() > volume_.north_max_m || ned.y() < volume_.east_min_m ||
      ned.y() > volume_.east_max_m || ned.z() < volume_.depth_min_m || ned.z() > volume_.depth_max_m)
    return ContactVerdict::Volume;
  if (chart_ != nullptr && chart_->ready() && !(chart_->clearance_m(ned.x(), ned.y()) >= config_.coast_echo_margin_m))
    return ContactVerdict::Coast;
  return ContactVerdict::Ok;
}

void ObstacleTracker::predict_all(hal::TimeUs to_us) {
  for (std::size_t i = 0; i < count_; ++i) {
    predict(tracks_[i], seconds_between(tracks_[i].time_us, to_us));
    if (to_us > tracks_[i].time_us) tracks_[i].time_us = to_us;
  }
}

void ObstacleTracker::drop_stale(hal::TimeUs now_us) {
  std::size_t kept = 0;
  for (std::size_t i = 0; i < count_; ++i) {
    const ObstacleTrack& t = tracks_[i];
    const float unseen_s = seconds_between(t.last_hit_us, now_us);
    const bool stale = t.confirmed ? unseen_s > config_.stale_s : unseen_s > config_.tentative_stale_s;
    if (stale) {
      if (t.confirmed)
        ++stats_.stale_dropped;
      else
        ++stats_.tentative_dropped;
      continue;
    }
    if (kept != i) tracks_[kept] = t;  // ordered removal keeps creation order (determinism)
    ++kept;
  }
  count_ = kept;
}

bool ObstacleTracker::correct(ObstacleTrack& t, const Vec3f& z, const Mat3& R, float radius_m) {
  const Mat3 S = t.P.topLeftCorner<3, 3>() + R;
  const float det = S.determinant();
  if (!finite(det) || !(det > 0.0f)) {
    ++stats_.rejected_numeric;
    return false;
  }
  const Mat3 S_inv = S.inverse();
  const Matf<6, 3> K = t.P.leftCols<3>() * S_inv;  // P H^T S^-1 with H = [I 0]
  const Vec3f innovation = z - t.x.head<3>();
  const ObstacleTrack::State x_new = t.x + K * innovation;
  Matf<6, 6> I_KH = Mat6::Identity();
  I_KH.leftCols<3>() -= K;
  // Joseph form: stays symmetric positive definite in float.
  Mat6 P_new = I_KH * t.P * I_KH.transpose() + K * R * K.transpose();
  P_new = 0.5f * (P_new + P_new.transpose());
  if (!x_new.allFinite() || !P_new.allFinite()) {
    ++stats_.rejected_numeric;
    return false;
  }
  t.x = x_new;
  t.P = P_new;
  // Radius: running mean for the first hits, then an exponential average (the echo size jitters).
  constexpr std::uint16_t kMeanHits = 5;
  if (t.hits < kMeanHits)
    t.radius_m += (radius_m - t.radius_m) / static_cast<float>(t.hits + 1);
  else
    t.radius_m += config_.radius_smoothing * (radius_m - t.radius_m);
  return true;
}

void ObstacleTracker::start_track(const Vec3f& z, const Mat3& R, float radius_m, hal::TimeUs t_us) {
  ObstacleTrack& t = tracks_[count_++];
  t = ObstacleTrack{};
  t.x.head<3>() = z;
  t.x.tail<3>() = velocity_prior(z);
  t.P.topLeftCorner<3, 3>() = R;
  const float sv = config_.initial_velocity_sigma_mps;
  t.P.bottomRightCorner<3, 3>() = (sv * sv) * Mat3::Identity();
  t.time_us = t.first_hit_us = t.last_hit_us = t_us;
  t.radius_m = radius_m;
  t.hits = 1;
  t.id = next_id_;
  next_id_ = static_cast<std::uint16_t>(next_id_ == 0xFFFFu ? 1u : next_id_ + 1u);
  ++stats_.tracks_started;
}

void ObstacleTracker::announce_all() {
  for (std::size_t i = 0; i < count_; ++i)
    if (tracks_[i].confirmed) tracks_[i].announced = forecast_of(tracks_[i]);
}

// Whole-scan checks: Ok, or why the scan is refused (the nav pose places every contact).
Status ObstacleTracker::check_scan(const hal::SonarScan& scan, const hal::NavEstimate& nav) const {
  if (!finite(nav.north_m) || !finite(nav.east_m) || !finite(nav.depth_m) || !finite(nav.heading_rad) ||
      !finite(nav.pitch_rad) || !finite(nav.position_sigma_m))
    return Status::NotFinite;
  if (!nav.valid || scan.count > cap::kMaxContactsPerScan || std::fabs(nav.heading_rad) > kMaxAngleRad ||
      std::fabs(nav.pitch_rad) > kMaxAngleRad || nav.position_sigma_m > kMaxNavSigmaM)
    return Status::InvalidArgument;
  if (scan.time_us < last_scan_us_) return Status::Stale;
  return Status::Ok;
}

// Step 1: validate and convert each contact to NED with its covariance; a bad contact is counted
// and goes no further.
void ObstacleTracker::convert_contacts(const hal::SonarScan& scan, const hal::NavEstimate& nav) {
  for (std::size_t c = 0; c < scan.count; ++c) {
    contact_ok_[c] = false;
    switch (check_contact(scan.contacts[c], nav, z_[c])) {
      case ContactVerdict::Ok:
        contact_ok_[c] = true;
        R_[c] = measurement_cov(scan.contacts[c], nav);
        break;
      case ContactVerdict::NotFinite: ++stats_.rejected_not_finite; break;
      case ContactVerdict::Range: ++stats_.rejected_range; break;
      case ContactVerdict::Radius: ++stats_.rejected_radius; break;
      case ContactVerdict::Volume: ++stats_.rejected_volume; break;
      case ContactVerdict::Coast: ++stats_.rejected_coast; break;
    }
  }
}

// Step 2, gate: squared Mahalanobis distance of each contact to each of the first `existing`
// (predicted) track centres, kNoPair outside the gate.
void ObstacleTracker::gate_contacts(std::size_t n, std::size_t existing) {
  for (std::size_t c = 0; c < n; ++c) {
    for (std::size_t k = 0; k < existing; ++k) {
      d2_[c][k] = kNoPair;
      if (!contact_ok_[c]) continue;
      const Mat3 S = tracks_[k].P.topLeftCorner<3, 3>() + R_[c];
      const float det = S.determinant();
      if (!finite(det) || !(det > 0.0f)) continue;
      const Vec3f nu = z_[c] - tracks_[k].x.head<3>();
      const float d2 = nu.dot(S.inverse() * nu);
      if (finite(d2) && d2 <= config_.gate_chi2) d2_[c][k] = d2;
    }
  }
}

// A track that took a contact: the hit counts towards confirmation; a confirmed track whose
// updated sphere no longer fits inside the announced 2-sigma boundary is a change. Returns
// whether the planner's picture changed.
bool ObstacleTracker::register_hit(ObstacleTrack& t, hal::TimeUs time_us, float rel_t_s) {
  t.last_hit_us = time_us;
  if (t.hits < 0xFFFFu) ++t.hits;
  if (!t.confirmed) {
    if (t.hits < config_.confirm_hits) return false;
    t.confirmed = true;
    ++stats_.tracks_confirmed;
    return true;
  }
  const float off = (t.x.head<3>() - t.announced.centre_at(rel_t_s)).norm();
  if (!(off + t.radius_m > t.announced.boundary_at(rel_t_s))) return false;
  ++stats_.boundary_breaches;
  return true;
}

// Step 3, greedy global nearest neighbour: repeatedly take the closest gated (contact, track)
// pair; ties break by the lower contact then track index, so the result is deterministic.
// Marks the contacts taken; returns whether a track was confirmed or left its boundary.
bool ObstacleTracker::associate(const hal::SonarScan& scan, std::size_t existing, bool* contact_taken) {
  const float rel_t_s = static_cast<float>(static_cast<double>(scan.time_us) * 1.0e-6);
  bool track_taken[cap::kMaxTracks] = {};
  bool changed = false;
  for (;;) {
    float best = kNoPair;
    std::size_t bc = 0, bk = 0;
    for (std::size_t c = 0; c < scan.count; ++c) {
      if (contact_taken[c]) continue;
      for (std::size_t k = 0; k < existing; ++k) {
        if (track_taken[k] || d2_[c][k] < 0.0f) continue;
        if (best < 0.0f || d2_[c][k] < best) {
          best = d2_[c][k];
          bc = c;
          bk = k;
        }
      }
    }
    if (best < 0.0f) break;
    contact_taken[bc] = true;
    track_taken[bk] = true;
    ObstacleTrack& t = tracks_[bk];
    if (!correct(t, z_[bc], R_[bc], scan.contacts[bc].radius_m)) continue;
    ++stats_.contacts_used;
    if (register_hit(t, scan.time_us, rel_t_s)) changed = true;
  }
  return changed;
}

// Step 4: unassociated contacts start tentative tracks; a second echo of an object that started
// a track in this same ping refines that track instead of starting a duplicate. Returns whether
// a track was confirmed at once (confirm_hits <= 1).
bool ObstacleTracker::start_tracks(const hal::SonarScan& scan, std::size_t existing, const bool* contact_taken) {
  bool changed = false;
  for (std::size_t c = 0; c < scan.count; ++c) {
    if (!contact_ok_[c] || contact_taken[c]) continue;
    bool merged = false;
    for (std::size_t k = existing; k < count_ && !merged; ++k) {
      const Mat3 S = tracks_[k].P.topLeftCorner<3, 3>() + R_[c];
      const float det = S.determinant();
      if (!finite(det) || !(det > 0.0f)) continue;
      const Vec3f nu = z_[c] - tracks_[k].x.head<3>();
      if (nu.dot(S.inverse() * nu) <= config_.gate_chi2) {
        merged = correct(tracks_[k], z_[c], R_[c], scan.contacts[c].radius_m);
        if (merged) ++stats_.contacts_used;
      }
    }
    if (merged) continue;
    if (count_ >= cap::kMaxTracks) {
      ++stats_.rejected_full;
      continue;
    }
    start_track(z_[c], R_[c], scan.contacts[c].radius_m, scan.time_us);
    ++stats_.contacts_used;
    if (config_.confirm_hits <= 1) {
      tracks_[count_ - 1].confirmed = true;
      ++stats_.tracks_confirmed;
      changed = true;
    }
  }
  return changed;
}

Status ObstacleTracker::update(const hal::SonarScan& scan, const hal::NavEstimate& nav) {
  if (!ready_) return Status::NotReady;
  const Status refused = check_scan(scan, nav);
  if (refused != Status::Ok) {
    ++stats_.scans_rejected;
    return refused;
  }
  predict_all(scan.time_us);
  last_scan_us_ = scan.time_us;
  convert_contacts(scan, nav);
  const std::size_t existing = count_;  // tracks before this ping: the only ones gated
  gate_contacts(scan.count, existing);
  bool contact_taken[cap::kMaxContactsPerScan] = {};
  bool changed = associate(scan, existing, contact_taken);
  if (start_tracks(scan, existing, contact_taken)) changed = true;
  drop_stale(scan.time_us);
  if (changed) {
    ++version_;
    announce_all();
  }
  ++stats_.scans_used;
  return Status::Ok;
}

Status ObstacleTracker::advance_to(hal::TimeUs now_us) {
  if (!ready_) return Status::NotReady;
  if (now_us < last_scan_us_) return Status::Stale;
  predict_all(now_us);
  last_scan_us_ = now_us;
  drop_stale(now_us);
  return Status::Ok;
}

std::size_t ObstacleTracker::confirmed_count() const {
  std::size_t n = 0;
  for (std::size_t i = 0; i < count_; ++i) n += tracks_[i].confirmed ? 1u : 0u;
  return n;
}

std::size_t ObstacleTracker::forecasts(ObstacleForecast* out, std::size_t capacity) const {
  if (out == nullptr) return 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < count_ && n < capacity; ++i)
    if (tracks_[i].confirmed) out[n++] = forecast_of(tracks_[i]);
  return n;
}

}  // namespace rdv::world
