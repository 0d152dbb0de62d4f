#include "sil/ocean/currents_forecast.hpp"

#include <algorithm>
#include <cstdio>
#include <array>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "firmware/core/rng.hpp"
#include "firmware/world/current_field.hpp"

namespace rdv::sil {
namespace {

constexpr const char* kField = "currents.forecast_error_rms_mps";

std::string fixed(double v, int decimals) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

struct Point {
  double north_m, east_m, depth_m;
};

std::vector<Point> lattice(const VortexFieldParams& p, const ForecastErrorVolume& v) {
  std::vector<Point> pts;
  pts.reserve(static_cast<std::size_t>(v.points_xy) * v.points_xy * v.points_z);
  for (int k = 0; k < v.points_z; ++k)
    for (int j = 0; j < v.points_xy; ++j)
      for (int i = 0; i < v.points_xy; ++i)
        pts.push_back(Point{p.north_min_m + (i + 0.5) / v.points_xy * p.north_size_m,
                            p.east_min_m + (j + 0.5) / v.points_xy * p.east_size_m,
                            (k + 0.5) / v.points_z * v.depth_max_m});
  return pts;
}

// The truth at the lattice, computed once for a whole calibration.
struct TruthSamples {
  std::vector<Point> points;
  std::vector<std::array<double, 2>> uv;
  double rms_speed_mps = 0.0;
};

TruthSamples truth_samples(const LambVortexField& truth, const ForecastErrorVolume& volume) {
  if (volume.points_xy < 1 || volume.points_z < 1 || !std::isfinite(volume.depth_max_m) || volume.depth_max_m <= 0.0)
    throw std::invalid_argument("forecast error volume: need points >= 1 and a finite depth > 0");
  TruthSamples t;
  t.points = lattice(truth.params(), volume);
  double sum = 0.0;
  for (const Point& p : t.points) {
    const CurrentVelocity c = truth.velocity(p.north_m, p.east_m, p.depth_m);
    t.uv.push_back({c.u_mps, c.v_mps});
    sum += c.u_mps * c.u_mps + c.v_mps * c.v_mps;
  }
  t.rms_speed_mps = std::sqrt(sum / static_cast<double>(t.points.size()));
  return t;
}

double rms_against(const ForecastGrid& grid, const TruthSamples& t) {
  auto field = std::make_unique<world::CurrentField>();  // 665 KB: never on the stack
  if (field->init(grid.view()) != Status::Ok)
    throw std::invalid_argument("forecast grid refused by CurrentField::init");
  double sum = 0.0;
  for (std::size_t q = 0; q < t.points.size(); ++q) {
    const Point& p = t.points[q];
    const Vec3f f =
        field->sample(static_cast<float>(p.north_m), static_cast<float>(p.east_m), static_cast<float>(p.depth_m));
    const double du = static_cast<double>(f.x()) - t.uv[q][0], dv = static_cast<double>(f.y()) - t.uv[q][1];
    sum += du * du + dv * dv;
  }
  return std::sqrt(sum / static_cast<double>(t.points.size()));
}

// Four standard normals per vortex: north and east offsets and radius (in units of the vortex's
// surface radius), strength (in units of its surface strength). The same vortex is displaced the
// same way in every plane: the model misplaces the eddy, not each layer of it independently.
std::vector<std::array<double, 4>> draws(const LambVortexField& truth) {
  Pcg32 rng = derive_rng(truth.params().seed, kStreamForecastError);
  std::vector<std::array<double, 4>> xi(truth.plane(0).size());
  for (auto& x : xi)
    for (double& v : x) v = rng.normal();
  return xi;
}

// The truth's planes now, each vortex moved by amplitude * its draws; the radius scales by
// exp(amplitude * xi), so it stays positive for any amplitude.
LambVortexField perturbed(const LambVortexField& truth, const std::vector<std::array<double, 4>>& xi, double a) {
  std::vector<std::vector<Vortex>> planes;
  const std::vector<Vortex>& surface = truth.plane(0);
  for (int k = 0; k < truth.plane_count(); ++k) {
    std::vector<Vortex> pl = truth.plane(k);
    for (std::size_t i = 0; i < pl.size(); ++i) {
      const double l0 = surface[i].radius_m, g0 = std::fabs(surface[i].strength_m2ps);
      pl[i].north_m += a * xi[i][0] * l0;
      pl[i].east_m += a * xi[i][1] * l0;
      pl[i].radius_m *= std::exp(a * xi[i][2]);
      pl[i].strength_m2ps += a * xi[i][3] * g0;
    }
    planes.push_back(std::move(pl));
  }
  return LambVortexField(truth.params(), planes);
}

ForecastGrid sample_perturbed(const LambVortexField& truth, const ForecastGridSpec& spec,
                              const std::vector<std::array<double, 4>>& xi, double a) {
  ForecastGrid g = sample_forecast(perturbed(truth, xi, a), spec);
  g.valid_at_us = static_cast<hal::TimeUs>(std::llround(truth.time_s() * 1e6));
  return g;
}

}  // namespace

double forecast_rms_error(const ForecastGrid& grid, const LambVortexField& truth, const ForecastErrorVolume& volume,
                          double* rms_speed) {
  const TruthSamples t = truth_samples(truth, volume);
  if (rms_speed != nullptr) *rms_speed = t.rms_speed_mps;
  return rms_against(grid, t);
}

ErrorForecast make_error_forecast(const LambVortexField& truth, const ForecastGridSpec& spec, double target_rms_mps,
                                  const ForecastErrorVolume& volume) {
  if (!std::isfinite(target_rms_mps) || target_rms_mps < 0.0)
    throw std::invalid_argument(std::string(kField) + ": must be finite and >= 0");
  ErrorForecast out;
  out.grid = sample_forecast(truth, spec);
  const TruthSamples t = truth_samples(truth, volume);
  out.truth_rms_speed_mps = t.rms_speed_mps;
  out.measured_rms_mps = rms_against(out.grid, t);
  if (target_rms_mps == 0.0) return out;  // the truth sampled, bit for bit
  const double tolerance = std::max(0.01 * target_rms_mps, 0.001);
  if (target_rms_mps < out.measured_rms_mps + tolerance)
    throw std::invalid_argument(std::string(kField) + ": " + fixed(target_rms_mps, 4) +
                                " m/s is not above the grid's own interpolation error on this field (" +
                                fixed(out.measured_rms_mps, 4) +
                                " m/s over the volume): give 0 (the truth sampled) or a larger value");
  const std::vector<std::array<double, 4>> xi = draws(truth);
  double lo = 0.0, hi = 0.125;
  for (;;) {  // bracket: the error grows without bound with the strength perturbation
    if (rms_against(sample_perturbed(truth, spec, xi, hi), t) >= target_rms_mps) break;
    lo = hi;
    hi *= 2.0;
    if (hi > 64.0)
      throw std::invalid_argument(std::string(kField) + ": " + fixed(target_rms_mps, 4) +
                                  " m/s cannot be reached by perturbing this field's vortices");
  }
  for (int it = 0; it < 60; ++it) {
    const double a = 0.5 * (lo + hi);
    ForecastGrid g = sample_perturbed(truth, spec, xi, a);
    const double rms = rms_against(g, t);
    if (std::fabs(rms - target_rms_mps) <= tolerance || it == 59) {
      out.grid = std::move(g);
      out.amplitude = a;
      out.measured_rms_mps = rms;
      return out;
    }
    (rms < target_rms_mps ? lo : hi) = a;
  }
  return out;  // not reached
}

}  // namespace rdv::sil
