// world/obstacle_tracker.hpp — the vehicle's belief of the uncertain obstacles (paper Sec. 4.2,
// Eq. 16-18 give the truth, which lives in sil/): sonar contacts -> gated nearest-neighbour
// association -> one constant-velocity Kalman filter per track -> ObstacleForecast for the planner.
// Owns: at most cap::kMaxTracks tracks in member storage, their confirmation and staleness, the
// rejection counters and the re-planning "changed beyond its 2-sigma boundary" version.
// Never: allocates, reads a clock (mission time is the scan's time_us), or stores a bad contact.
#pragma once
#include <cstddef>
#include <cstdint>

#include "firmware/core/capacity.hpp"
#include "firmware/core/math.hpp"
#include "firmware/core/status.hpp"
#include "firmware/world/coast_map.hpp"
#include "firmware/world/current_field.hpp"
#include "firmware/world/obstacle_forecast.hpp"
#include "hal/types.hpp"

namespace rdv::world {

// The box contacts must fall in (local NED, metres): the operating volume of the mission.
// A contact outside it is a false echo (surface, sea floor, beyond the map) and is rejected.
struct OperatingVolume {
  float north_min_m = 0.0f, north_max_m = 3500.0f;  // docs/model.md: 3500 m x 3500 m x 1000 m
  float east_min_m = 0.0f, east_max_m = 3500.0f;
  float depth_min_m = 0.0f, depth_max_m = 1000.0f;
};

// Tuning, every default documented in docs/ocean-obstacles.md.
struct ObstacleTrackerConfig {
  // Sonar contact limits and noise (1-sigma, in the sonar's own polar frame).
  float max_range_m = 200.0f;  // forward-looking sonar reach; farther echoes are rejected
  float range_sigma_m = 1.0f;
  float bearing_sigma_rad = 0.01f;  // ~0.6 deg
  float elevation_sigma_rad = 0.01f;
  float max_radius_m = 250.0f;    // a larger echo is not an obstacle the planner can use
  bool range_to_surface = false;  // true: range_m is to the near surface, add radius_m
  // Association: squared Mahalanobis distance of the contact to the predicted centre, with the
  // innovation covariance S = P_pos + R. 16.27 = chi-square 3 dof at 99.9 %.
  float gate_chi2 = 16.27f;
  // Process noise. Position random walk (the moving obstacles of Eq. 17) in m^2/s, and white
  // acceleration (a self-propelled body whose drift current changes, Eq. 18) in m^2/s^3.
  float pos_random_walk_m2_per_s = 0.05f;
  float accel_psd_m2_per_s3 = 1.0e-4f;
  // The velocity prior of a new track (docs/ocean-obstacles.md "Velocity prior"): mean
  // zero, or the believed current where obstacles drift with the water (drift_with_current), and
  // this 1-sigma per axis. A sonar that sizes a body from the beams it fills sees its centre move
  // as more of it comes into view; with a loose prior (1 m/s) the filter reads that as a speed and
  // carries a body that does not move 100-300 m while it is unseen.
  float initial_velocity_sigma_mps = 0.3f;
  float radius_smoothing = 0.2f;  // EMA weight of a new radius once the mean has 5 hits
  // Track life. A new track is tentative until confirm_hits contacts (M-of-any within the
  // tentative window): one false echo never reaches the planner. 4, not 3 (issue 15): the
  // navigator's 3 m in every contact's noise opens the gate to ~17 m, in which three clutter
  // echoes a few seconds apart confirmed phantom tracks, one of which drifted onto a rendezvous
  // point (docs/ocean-obstacles.md "Clutter and confirmation"); a body in view at 2 pings a
  // second is confirmed half a second later.
  std::uint8_t confirm_hits = 4;
  float tentative_stale_s = 5.0f;  // a tentative track unseen this long is dropped
  float stale_s = 120.0f;          // a confirmed track unseen this long is dropped
  // Forecasts hold their centre and uncertainty beyond this look-ahead (ObstacleForecast::
  // horizon_s). 120 s is 300 m of path at 2.5 m/s, beyond the sonar's reach, and six path checks.
  float forecast_horizon_s = 120.0f;
  // Coast echoes: with a chart (set_chart), a contact whose centre lies on land or closer to it
  // than this is the coast answering the sonar, not an obstacle (docs/ocean-obstacles.md). The
  // planner keeps its coast margin (20 m by default) from land anyway, so an obstacle this close
  // to the coast changes no feasible path.
  float coast_echo_margin_m = 10.0f;
  // Obstacles that drift with the water (Eq. 18, docs/ocean-obstacles.md "Forecast with the
  // current"); off by default. On (and a current belief given by set_current), a forecast moves
  // with the track's water-relative velocity (its filtered ground velocity minus the believed
  // current at its centre) plus the believed current along the way, integrated over the forecast
  // horizon, and its 1-sigma grows by drift_sigma_per_m per metre of believed drift (B1-B3).
  bool drift_with_current = false;
  float drift_sigma_per_m = 0.0f;  // in [0, 1]
};

// Everything rejected or dropped is counted here, never silently lost.
struct ObstacleTrackerStats {
  std::uint32_t scans_used = 0;
  std::uint32_t scans_rejected = 0;       // nav invalid/not finite/out of bounds, count too big, time backwards
  std::uint32_t contacts_used = 0;        // associated to a track or started a new one
  std::uint32_t rejected_not_finite = 0;  // NaN/inf range, bearing, elevation or radius (or |angle| > kMaxAngleRad)
  std::uint32_t rejected_range = 0;       // range <= 0 or beyond max_range_m
  std::uint32_t rejected_radius = 0;      // radius < 0 or beyond max_radius_m
  std::uint32_t rejected_volume = 0;      // NED position outside the operating volume
  std::uint32_t rejected_coast = 0;       // centre on land or within coast_echo_margin_m of it (chart)
  std::uint32_t rejected_full = 0;        // no free track slot for a new contact
  std::uint32_t rejected_numeric = 0;     // singular or non-finite filter update (skipped)
  std::uint32_t tracks_started = 0;
  std::uint32_t tracks_confirmed = 0;
  std::uint32_t tentative_dropped = 0;  // false contacts that never confirmed
  std::uint32_t stale_dropped = 0;      // confirmed tracks unseen for stale_s
  std::uint32_t boundary_breaches = 0;  // updates that left the announced 2-sigma boundary
};

// One track: 6-state constant-velocity filter [north east down, v_n v_e v_d] in float.
struct ObstacleTrack {
  using State = Vecf<6>;
  using Cov = Matf<6, 6>;
  State x = State::Zero();
  Cov P = Cov::Zero();
  hal::TimeUs time_us = 0;      // time x and P refer to (last prediction)
  hal::TimeUs last_hit_us = 0;  // last associated contact
  hal::TimeUs first_hit_us = 0;
  float radius_m = 0.0f;
  std::uint16_t id = 0;
  std::uint16_t hits = 0;
  bool confirmed = false;
  // The forecast last announced through version(): an update outside its boundary is a change.
  ObstacleForecast announced{};
};

class ObstacleTracker {
 public:
  // Sanity bounds (found by fuzzing, docs/reliability.md): beyond them the sonar geometry is
  // garbage (fm::sinf/cosf are accurate for |x| < 1e5 only) or the covariance overflows float.
  // A scan whose nav heading/pitch exceeds kMaxAngleRad, or whose nav claims more position sigma
  // than kMaxNavSigmaM (a lost navigator), is refused (InvalidArgument); a contact whose bearing
  // or elevation exceeds kMaxAngleRad is rejected as not finite.
  static constexpr float kMaxAngleRad = 4.0f * 3.14159265f;  // two turns either way
  static constexpr float kMaxNavSigmaM = 1000.0f;

  // Validates the configuration (finite, positive noises and limits; a non-empty volume) and
  // empties the tracker.
  Status init(const ObstacleTrackerConfig& config, const OperatingVolume& volume);
  bool ready() const { return ready_; }
  // The chart that tells coast echoes from obstacles (nullptr, or a map not ready: no check).
  // The map must outlive the tracker's use of it; it is only read.
  void set_chart(const CoastMap* chart) { chart_ = chart; }
  // The current belief that drifting obstacles are forecast with (config drift_with_current;
  // nullptr, or a field not ready: constant-velocity forecasts). Only read, at forecast time.
  void set_current(const CurrentField* current) { current_ = current; }

  // One sonar ping with the navigation pose at the ping time. Predicts every track to
  // scan.time_us, converts and validates each contact (bad ones counted, never stored),
  // associates, updates, starts tentative tracks, confirms and drops stale ones.
  // Returns Ok, or why the whole scan was refused (NotReady, NotFinite, InvalidArgument, Stale).
  Status update(const hal::SonarScan& scan, const hal::NavEstimate& nav);

  // Drops stale tracks and predicts the others to now_us without a scan (e.g. sonar silent).
  Status advance_to(hal::TimeUs now_us);

  // Writes the confirmed tracks (at most `capacity`) and returns how many were written.
  std::size_t forecasts(ObstacleForecast* out, std::size_t capacity) const;

  // Moves when a new track is confirmed or an update lands outside the boundary announced for
  // its track; the re-planner compares it with the version it planned on (docs/model.md triggers).
  std::uint32_t version() const { return version_; }
  // The re-planner calls this right after reading forecasts() for a plan: later breaches are
  // measured against what it planned on. (Each version increment also re-announces all tracks.)
  void acknowledge_forecasts() { announce_all(); }

  std::size_t track_count() const { return count_; }
  std::size_t confirmed_count() const;
  const ObstacleTrack& track(std::size_t i) const { return tracks_[i]; }  // i < track_count()
  const ObstacleTrackerStats& stats() const { return stats_; }
  const ObstacleTrackerConfig& config() const { return config_; }

  // Textbook pieces, public so tests can check them against an independent reference.
  // Sonar contact -> NED centre, body frame = yaw(heading) * pitch, roll taken as zero.
  static Vec3f contact_to_ned(const hal::SonarContact& c, const hal::NavEstimate& nav, bool to_surface);
  // Measurement covariance of that centre: the polar noise rotated to NED plus the navigator's
  // claimed position sigma.
  Matf<3, 3> measurement_cov(const hal::SonarContact& c, const hal::NavEstimate& nav) const;
  // Constant-velocity prediction of one track by dt_s (F P F^T + Q).
  void predict(ObstacleTrack& t, float dt_s) const;
  ObstacleForecast forecast_of(const ObstacleTrack& t) const;
  // Steps of the drift integration over the horizon (midpoint rule; fixed, no allocation).
  static constexpr int kDriftSteps = 8;

 private:
  enum class ContactVerdict : std::uint8_t { Ok, NotFinite, Range, Radius, Volume, Coast };
  ContactVerdict check_contact(const hal::SonarContact& c, const hal::NavEstimate& nav, Vec3f& ned) const;
  void predict_all(hal::TimeUs to_us);
  Vec3f velocity_prior(const Vec3f& at) const;
  void drop_stale(hal::TimeUs now_us);
  bool correct(ObstacleTrack& t, const Vec3f& z, const Matf<3, 3>& R, float radius_m);
  void start_track(const Vec3f& z, const Matf<3, 3>& R, float radius_m, hal::TimeUs t_us);
  void announce_all();
  void drift_forecast(ObstacleForecast& f) const;
  // The steps of update(), in order (docs/ocean-obstacles.md "One ping").
  Status check_scan(const hal::SonarScan& scan, const hal::NavEstimate& nav) const;
  void convert_contacts(const hal::SonarScan& scan, const hal::NavEstimate& nav);
  void gate_contacts(std::size_t n, std::size_t existing);
  bool associate(const hal::SonarScan& scan, std::size_t existing, bool* contact_taken);
  bool register_hit(ObstacleTrack& t, hal::TimeUs time_us, float rel_t_s);
  bool start_tracks(const hal::SonarScan& scan, std::size_t existing, const bool* contact_taken);

  ObstacleTrackerConfig config_{};
  OperatingVolume volume_{};
  ObstacleTrack tracks_[cap::kMaxTracks] = {};
  std::size_t count_ = 0;
  // Per-scan scratch kept as members (no large stack frames on the vehicle computer).
  float d2_[cap::kMaxContactsPerScan][cap::kMaxTracks] = {};
  Vec3f z_[cap::kMaxContactsPerScan] = {};
  Matf<3, 3> R_[cap::kMaxContactsPerScan] = {};
  bool contact_ok_[cap::kMaxContactsPerScan] = {};
  hal::TimeUs last_scan_us_ = 0;
  std::uint32_t version_ = 0;
  std::uint16_t next_id_ = 1;
  ObstacleTrackerStats stats_{};
  bool ready_ = false;
  const CoastMap* chart_ = nullptr;
  const CurrentField* current_ = nullptr;
};

}  // namespace rdv::world
