// sil/sim/sensors.hpp — simulated forward-looking sonar, HADCP and navigation: truth in, exactly
// the hal/ types a real driver would publish out (hal::SonarScan, hal::HadcpProfile,
// hal::NavEstimate), each with its own seeded noise. Parameters and sources: docs/sil.md.
// Host-only. Never: share a random generator between sensors, use <random> or a clock, or read
// the firmware's state.
#pragma once
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "firmware/core/rng.hpp"
#include "firmware/world/coast_map.hpp"
#include "hal/types.hpp"
#include "sil/sim/truth.hpp"

namespace rdv::sil::sim {

// Knuth's product-of-uniforms Poisson draw (exact; mean <= ~700). Public for the tests.
int poisson(Pcg32& rng, double mean);

// ---- Forward-looking sonar -------------------------------------------------------------------

struct SonarParams {
  double rate_hz = 2.0;               // pings per second (used by the HAL backend)
  double horizontal_fov_deg = 120.0;  // full angle, centred on the heading
  double vertical_fov_deg = 20.0;     // full angle, centred on the vehicle's x axis
  double min_range_m = 1.0;           // blanking
  double max_range_m = 120.0;         // to the obstacle's near surface
  double p_detect = 0.9;              // per obstacle in view per ping
  double range_sigma_m = 0.5;         // 1-sigma, Gaussian
  double bearing_sigma_deg = 0.5;
  double elevation_sigma_deg = 0.5;
  double radius_sigma_m = 1.0;
  double min_radius_m = 0.5;  // reported radii are floored here
  // Clutter: a Poisson number of false contacts per ping with this mean, uniform over the area
  // of the horizontal sector [min_range, max_range] x FOV and uniform in elevation.
  double false_contacts_per_ping = 0.2;
  double false_radius_min_m = 0.5;
  double false_radius_max_m = 5.0;
  // Reported range: to the centre (false, what world::ObstacleTracker expects by default) or to
  // the near surface (true, set ObstacleTrackerConfig::range_to_surface to match).
  bool range_to_surface = false;
  // --- A real sensor (issue 14, docs/sil.md "The beam model"). Each effect is switched on by the
  // scenario (`sonar` fields) and on by default (a real sensor); with all four off
  // (`idealised()`, for an ablation) the sonar is the idealised one above, draw for draw.
  // The beam model: the sector is cut into beams of beam_width_deg; each beam reports only its
  // first return, from the coast (the truth coast, sphere-traced) or the nearest obstacle.
  bool occlusion = true;           // the coast and nearer obstacles hide what lies behind them
  bool coast_returns = true;       // land inside the beam echoes: clutter the tracker rejects by its chart
  bool radius_from_extent = true;  // radius (and bearing) estimated from the beams an obstacle fills
  // Detection probability falls with range: p = p_detect / (1 + exp((r - r50) / detect_width_m)),
  // r the near-surface range, r50 = r50_m * sqrt(radius / r50_radius_m) (the sonar equation: a
  // sphere's target strength grows as 20 log a, the two-way spreading loss as 40 log R).
  bool range_size_detection = true;
  double beam_width_deg = 1.5;
  double r50_m = 110.0;
  double r50_radius_m = 5.0;
  double detect_width_m = 8.0;
  double coast_p_detect = 0.8;  // per group of beams that see land
  int coast_group_beams = 4;    // adjacent land beams merged into one echo (a blob of the image)
  // The idealised sonar of issue 5 (all four effects off): ranges to the centre, the true radius
  // plus noise, sees through everything. For ablations and for the tests of that model.
  static SonarParams idealised() {
    SonarParams p;
    p.occlusion = p.coast_returns = p.radius_from_extent = p.range_size_detection = false;
    return p;
  }
};

struct SonarStats {
  std::uint64_t pings = 0;
  std::uint64_t in_view = 0;  // obstacle-pings inside the FOV and range
  std::uint64_t detected = 0;
  std::uint64_t missed = 0;
  std::uint64_t false_contacts = 0;
  std::uint64_t dropped_cap = 0;   // contacts beyond hal::kSonarMaxContacts (farthest dropped)
  std::uint64_t occluded = 0;      // obstacle-pings in view whose every beam was taken by a nearer return
  std::uint64_t coast_echoes = 0;  // coast contacts reported (clutter)
};

// Geometry of one obstacle seen from the vehicle (no noise): body-frame bearing and elevation of
// the centre, centre distance, near-surface distance and angular half-size asin(r / d).
struct SonarGeometry {
  double centre_range_m = 0.0;
  double surface_range_m = 0.0;
  double bearing_rad = 0.0;    // relative to heading, positive to starboard
  double elevation_rad = 0.0;  // positive up, relative to the body x axis (pitch removed)
  double half_angle_rad = 0.0;
  bool in_view = false;
};

class SonarSim {
 public:
  // Throws std::invalid_argument on non-finite or inconsistent parameters.
  SonarSim(const SonarParams& params, std::uint64_t seed, std::uint64_t stream_id = stream::kSonar);

  // One ping at time t_us from the vehicle's true pose. Obstacles are visited in the given
  // order (the draws depend on it). An obstacle is in view when its near surface lies in
  // [min_range, max_range] and its sphere overlaps the FOV (|bearing| - half_angle <= hfov/2,
  // same vertically). Contacts are sorted by range and capped at hal::kSonarMaxContacts.
  hal::SonarScan ping(hal::TimeUs t_us, const VehiclePose& vehicle, const std::vector<TruthObstacle>& obstacles);

  SonarGeometry geometry(const VehiclePose& vehicle, const TruthObstacle& o) const;
  const SonarParams& params() const { return params_; }
  const SonarStats& stats() const { return stats_; }
  // The truth coast the beams hit (nullptr: open water). It must outlive the sonar.
  void set_coast(const world::CoastMap* coast) { coast_ = coast; }
  // Detection probability of a target of this radius whose near surface is at this range.
  double detection_probability(double surface_range_m, double radius_m) const;
  // Range along the horizontal beam at NED bearing `bearing` to the first land (sphere tracing
  // the truth coast's distance field), or a value > max_range_m when there is none.
  double land_range_m(const VehiclePose& v, double bearing) const;

 private:
  bool beam_model() const { return params_.occlusion || params_.coast_returns || params_.radius_from_extent; }
  void ping_ideal(const VehiclePose& v, const std::vector<TruthObstacle>& obstacles);
  void ping_beams(const VehiclePose& v, const std::vector<TruthObstacle>& obstacles);
  void add_contact(double range, double bearing, double elevation, double radius);
  void add_false_contacts();
  void add_coast_echoes(const VehiclePose& v, int beams, double beam_width_rad, double half_fov_rad);
  void estimate_from_returns(const SonarGeometry& g, double true_radius, double beam_width_rad, double half_fov_rad,
                             double& range, double& bearing, double& radius);

  SonarParams params_;
  const world::CoastMap* coast_ = nullptr;
  Pcg32 rng_;
  SonarStats stats_{};
  std::vector<hal::SonarContact> found_;  // per-ping scratch, kept to avoid reallocating
  // Beam model scratch: per beam, the first return's range and its owner (obstacle index, or
  // kLand / kNone).
  std::vector<double> beam_range_;
  std::vector<int> beam_owner_;
  std::vector<int> beam_set_;            // the beams one obstacle answered in
  std::vector<Eigen::Vector2d> points_;  // their returns (x forward, y starboard)
};

// ---- Horizontal ADCP -------------------------------------------------------------------------

struct HadcpParams {
  double ping_period_s = 4.0;    // paper Sec. 4.3 / 6: current update every 4 s
  double mount_angle_deg = 0.0;  // beam direction relative to the heading (0 = ahead)
  double blank_m = 2.0;          // distance to the first cell's near edge
  double cell_m = 4.0;           // cell length along the beam
  int cell_count = 22;           // 2 + 22 * 4 = 90 m (a 600 kHz ChannelMaster's reach)
  // Per-component 1-sigma velocity noise = noise_fraction * speed + noise_floor_mps, after the
  // ChannelMaster accuracy figure (+-0.5 % of the measured velocity, +-2 mm/s). "speed" is the
  // horizontal water speed relative to the instrument (what a Doppler profiler measures) when
  // noise_relative_to_instrument, else the current speed over ground.
  double noise_fraction = 0.005;
  double noise_floor_mps = 0.002;
  bool noise_relative_to_instrument = true;
  // Correlation (signal quality, 0..1) falls linearly with range, plus Gaussian jitter.
  double correlation_near = 0.95;
  double correlation_far = 0.75;
  double correlation_sigma = 0.02;
  // Occasional bad cell (fish, side lobe off the surface): velocity uniform in +-bad_cell_speed,
  // correlation uniform in [0, 0.4] (below the firmware's acceptance threshold of 0.5).
  double bad_cell_probability = 0.0;
  double bad_cell_speed_mps = 2.0;
  // Compass error on the reported beam heading; the profile is rotated into NED with it, so the
  // velocities turn by it too. A vehicle AHRS's class is ~1 deg (scenario `hadcp.heading_sigma_deg`;
  // 0 for an ablation).
  double heading_sigma_deg = 1.0;
};

struct HadcpStats {
  std::uint64_t pings = 0;
  std::uint64_t cells = 0;
  std::uint64_t bad_cells = 0;
};

class HadcpSim {
 public:
  // Throws std::invalid_argument on bad parameters (cell_count outside 1..kHadcpMaxCells, ...).
  HadcpSim(const HadcpParams& params, std::uint64_t seed, std::uint64_t stream_id = stream::kHadcp);

  // One profile at t_us: cell i at range blank + (i + 1/2) cell along the horizontal beam
  // (vehicle heading + mount angle) from the vehicle's true position, at its depth; the truth
  // current sampled there at t plus noise.
  hal::HadcpProfile ping(hal::TimeUs t_us, const VehiclePose& vehicle, const CurrentFn& current);

  double cell_range_m(int i) const { return params_.blank_m + (i + 0.5) * params_.cell_m; }
  // The 1-sigma the model applies for a given true current at the cell and vehicle velocity.
  double noise_sigma_mps(const Eigen::Vector2d& current_mps, const Eigen::Vector2d& vehicle_velocity_mps) const;
  const HadcpParams& params() const { return params_; }
  const HadcpStats& stats() const { return stats_; }

 private:
  HadcpParams params_;
  Pcg32 rng_;
  HadcpStats stats_{};
};

// ---- Navigation ------------------------------------------------------------------------------

// The follower's own position estimate (an INS/DVL navigator): truth plus a horizontal error
// that is a first-order Gauss-Markov process per axis (stationary sigma, correlation time),
// starting at zero (a fresh surface fix) and clamped radially to position_bound_m, so the drift
// is bounded; white noise on depth (pressure), heading (compass/AHRS), pitch and velocity.
struct NavigationParams {
  double rate_hz = 10.0;          // estimates per second (used by the HAL backend)
  double position_sigma_m = 3.0;  // stationary 1-sigma of the error per horizontal axis
  double correlation_time_s = 300.0;
  double position_bound_m = 10.0;  // the horizontal error never exceeds this radius
  double depth_sigma_m = 0.1;
  double heading_sigma_deg = 0.5;
  double pitch_sigma_deg = 0.2;
  double velocity_sigma_mps = 0.02;  // per axis, white
  // Reported NavEstimate::position_sigma_m; negative = report position_sigma_m.
  double claimed_sigma_m = -1.0;
};

class NavigationSim {
 public:
  NavigationSim(const NavigationParams& params, std::uint64_t seed, std::uint64_t stream_id = stream::kNavigation);

  // The estimate at t_us (>= the previous call's; the error process advances by the gap).
  hal::NavEstimate sample(hal::TimeUs t_us, const VehiclePose& truth);

  const Eigen::Vector2d& horizontal_error_m() const { return error_; }
  const NavigationParams& params() const { return params_; }

 private:
  NavigationParams params_;
  Pcg32 rng_;
  Eigen::Vector2d error_ = Eigen::Vector2d::Zero();
  hal::TimeUs last_us_ = 0;
  bool started_ = false;
};

}  // namespace rdv::sil::sim
