// sil/ocean/currents_forecast.hpp — a current forecast that is wrong (issue 14, item 2): the
// model the firmware's initial forecast comes from when the scenario asks for a forecast error
// (currents.forecast_error_rms_mps, docs/ocean-currents.md "A forecast with error"). It is the
// truth's vortices at the forecast's valid time (t = 0) with perturbed centres, radii and
// strengths, sampled on the forecast grid: the errors a real ocean model makes on eddies (where
// they are, how large, how strong), smoothed by its grid. One relative amplitude scales every
// perturbation; it is calibrated so that the measured horizontal RMS of forecast minus truth
// over the mission's volume equals the asked-for error.
// Owns: the perturbation draws (their own stream of the field's seed, so the truth's draws do not
// change), the calibration and the measurement. Never: changes the truth field it is given, or
// lets the firmware see anything but the sampled grid.
#pragma once
#include <cstdint>

#include "sil/ocean/currents_grid.hpp"
#include "sil/ocean/currents_truth.hpp"

namespace rdv::sil {

// The RNG stream of the field's seed that draws the forecast's perturbations (the truth uses
// streams 1-3, docs/ocean-currents.md "Determinism and seeds").
inline constexpr std::uint64_t kStreamForecastError = 4;

// The volume the error is measured over: the field's area x [0, depth_max_m], on a lattice of
// cell centres (never the grid's nodes, so the grid's interpolation error is part of it).
struct ForecastErrorVolume {
  double depth_max_m = 200.0;  // the scenario's depth_max_m
  int points_xy = 40;          // per horizontal axis
  int points_z = 8;            // depth levels
};

struct ErrorForecast {
  ForecastGrid grid;                 // what the firmware gets
  double amplitude = 0.0;            // the calibrated relative perturbation (0: the truth sampled)
  double measured_rms_mps = 0.0;     // horizontal RMS of grid (trilinear) - truth over the volume
  double truth_rms_speed_mps = 0.0;  // RMS of the truth's horizontal speed over the same points
};

// Horizontal vector RMS of |forecast(p) - truth(p)| over the volume's lattice, the forecast read
// with the firmware's own trilinear (world::CurrentField), the truth at its present time.
// rms_speed (optional): the truth's RMS horizontal speed over the same points.
double forecast_rms_error(const ForecastGrid& grid, const LambVortexField& truth, const ForecastErrorVolume& volume,
                          double* rms_speed = nullptr);

// The forecast on `spec` for a truth at its valid time. target_rms_mps = 0: the truth sampled,
// bit for bit sample_forecast(truth, spec). Otherwise the perturbation amplitude is found by
// bisection until the measured RMS is within 1 % (or 0.001 m/s) of the target. Throws
// std::invalid_argument naming currents.forecast_error_rms_mps when the target is below the
// grid's own interpolation error on this field, or cannot be reached.
ErrorForecast make_error_forecast(const LambVortexField& truth, const ForecastGridSpec& spec, double target_rms_mps,
                                  const ForecastErrorVolume& volume);

}  // namespace rdv::sil
