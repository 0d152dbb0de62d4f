#include "sil/ocean/currents_truth.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "firmware/core/fmath.hpp"

namespace rdv::sil {
namespace {

using fm::kPi;

// RNG streams per purpose, so that adding draws to one never shifts another.
constexpr std::uint64_t kStreamPlacement = 1;
constexpr std::uint64_t kStreamLayers = 2;
constexpr std::uint64_t kStreamTime = 3;

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("VortexFieldParams: " + what);
}

void validate(const VortexFieldParams& p) {
  require(p.vortex_count >= 1 && p.vortex_count <= 10000, "vortex_count must be in [1, 10000]");
  require(std::isfinite(p.peak_speed_mps) && p.peak_speed_mps > 0.0, "peak_speed_mps must be > 0");
  require(std::isfinite(p.radius_min_m) && p.radius_min_m > 0.0, "radius_min_m must be > 0");
  require(std::isfinite(p.radius_max_m) && p.radius_max_m >= p.radius_min_m, "radius_max_m must be >= radius_min_m");
  require(std::isfinite(p.layer_noise) && p.layer_noise >= 0.0, "layer_noise must be >= 0");
  require(p.layers >= 0 && p.layers <= 1000, "layers must be in [0, 1000]");
  require(std::isfinite(p.depth_m) && (p.layers == 0 || p.depth_m > 0.0), "depth_m must be > 0");
  require(std::isfinite(p.gamma), "gamma must be finite");
  require(std::isfinite(p.update_period_s) && p.update_period_s > 0.0, "update_period_s must be > 0");
  require(std::isfinite(p.time_noise) && p.time_noise >= 0.0, "time_noise must be >= 0");
  require(std::isfinite(p.update_rate) && p.update_rate >= 0.0, "update_rate must be >= 0");
  require(std::isfinite(p.north_min_m) && std::isfinite(p.east_min_m), "area origin must be finite");
  require(std::isfinite(p.north_size_m) && p.north_size_m > 0.0 && std::isfinite(p.east_size_m) && p.east_size_m > 0.0,
          "area sizes must be > 0");
}

CurrentVelocity add(CurrentVelocity a, const CurrentVelocity& b) {
  a.u_mps += b.u_mps;
  a.v_mps += b.v_mps;
  a.w_mps += b.w_mps;
  return a;
}

double horizontal_speed(const CurrentVelocity& c) { return std::sqrt(c.u_mps * c.u_mps + c.v_mps * c.v_mps); }

}  // namespace

CurrentVelocity lamb_vortex_velocity(const Vortex& vx, double north_m, double east_m, double gamma) {
  const double dn = north_m - vx.north_m, de = east_m - vx.east_m;
  const double r2 = dn * dn + de * de, l2 = vx.radius_m * vx.radius_m;
  const double s = r2 / l2;
  const double e_half = std::exp(-0.5 * s);
  // f = G (1 - exp(-r^2/l^2)) / (2 pi r^2); near the centre the series avoids 0/0 and the
  // cancellation in 1 - exp(-s).
  double f;
  if (s < 1e-4) {
    f = vx.strength_m2ps * (1.0 - s / 2.0 + s * s / 6.0 - s * s * s / 24.0) / (2.0 * kPi * l2);
  } else {
    f = vx.strength_m2ps * (1.0 - e_half * e_half) / (2.0 * kPi * r2);
  }
  CurrentVelocity c;
  c.u_mps = -f * de;  // Eq. 20, x = north, y = east
  c.v_mps = f * dn;
  // Eq. 21 with the covariance read as l^2 I in the exponent (the only reading with units) and
  // the paper's prefactor 1/sqrt(det(2 pi diag(l, l))) = 1/(2 pi l), which makes gamma G/(2 pi l)
  // a velocity.
  c.w_mps = gamma * vx.strength_m2ps / (2.0 * kPi * vx.radius_m) * e_half;
  return c;
}

double lamb_peak_radius_factor() {
  double s = 1.25;  // Newton on exp(s) - 1 - 2 s = 0 (d/dr of (1 - exp(-r^2/l^2)) / r = 0)
  for (int it = 0; it < 50; ++it) s -= (std::exp(s) - 1.0 - 2.0 * s) / (std::exp(s) - 2.0);
  return std::sqrt(s);
}

double lamb_peak_speed_factor() {
  const double a = lamb_peak_radius_factor();
  return (1.0 - std::exp(-a * a)) / a;
}

LambVortexField::LambVortexField(const VortexFieldParams& params) : params_(params) {
  validate(params_);
  const auto n = static_cast<std::size_t>(params_.vortex_count);
  const double peak_factor = lamb_peak_speed_factor();
  Pcg32 place = derive_rng(params_.seed, kStreamPlacement);
  surface0_.resize(n);
  for (Vortex& vx : surface0_) {
    vx.north_m = params_.north_min_m + params_.north_size_m * place.uniform01();
    vx.east_m = params_.east_min_m + params_.east_size_m * place.uniform01();
    vx.radius_m = place.uniform(params_.radius_min_m, params_.radius_max_m);
    const double sign = place.bounded(2) == 0 ? 1.0 : -1.0;
    // Alone, this vortex would peak at `magnitude` m/s; the whole field is rescaled below.
    const double magnitude = place.uniform(0.5, 1.0);
    vx.strength_m2ps = sign * magnitude * 2.0 * kPi * vx.radius_m / peak_factor;
  }
  // Recursive Gaussian noise with depth: plane k = plane k-1 + N(0, layer_noise * scale).
  Pcg32 layer = derive_rng(params_.seed, kStreamLayers);
  offsets_.assign(static_cast<std::size_t>(params_.layers) + 1, std::vector<Vortex>(n));
  for (std::size_t k = 1; k < offsets_.size(); ++k) {
    for (std::size_t i = 0; i < n; ++i) {
      const Vortex& s0 = surface0_[i];
      Vortex& d = offsets_[k][i];
      d.north_m = params_.layer_noise * s0.radius_m * layer.normal();
      d.east_m = params_.layer_noise * s0.radius_m * layer.normal();
      d.radius_m = params_.layer_noise * s0.radius_m * layer.normal();
      d.strength_m2ps = params_.layer_noise * std::fabs(s0.strength_m2ps) * layer.normal();
    }
  }
  radius_floor_m_ = 0.25 * params_.radius_min_m;
  surface_ = surface0_;
  rebuild_planes();
  strength_scale_ = params_.peak_speed_mps / measure_peak_speed();
  for (Vortex& vx : surface0_) vx.strength_m2ps *= strength_scale_;
  for (auto& plane_offsets : offsets_)
    for (Vortex& d : plane_offsets) d.strength_m2ps *= strength_scale_;
  surface_ = surface0_;
  rebuild_planes();

  const double step = params_.time_noise * params_.update_rate;
  for (const Vortex& vx : surface0_) {
    sigma_pos_m_.push_back(step * vx.radius_m);
    sigma_radius_m_.push_back(step * vx.radius_m);
    sigma_strength_.push_back(step * std::fabs(vx.strength_m2ps));
  }
  time_rng0_ = derive_rng(params_.seed, kStreamTime);
  time_rng_ = time_rng0_;
}

LambVortexField::LambVortexField(const VortexFieldParams& params, const std::vector<std::vector<Vortex>>& planes)
    : params_(params) {
  validate(params_);
  require(planes.size() == static_cast<std::size_t>(params_.layers) + 1, "need layers + 1 planes");
  require(!planes[0].empty(), "planes must hold at least one vortex");
  for (const auto& pl : planes) {
    require(pl.size() == planes[0].size(), "every plane must hold the same vortices");
    for (const Vortex& vx : pl) require(std::isfinite(vx.radius_m) && vx.radius_m > 0.0, "radius must be > 0");
  }
  params_.vortex_count = static_cast<int>(planes[0].size());
  surface0_ = planes[0];
  surface_ = surface0_;
  offsets_.assign(planes.size(), std::vector<Vortex>(planes[0].size()));
  for (std::size_t k = 1; k < planes.size(); ++k) {
    for (std::size_t i = 0; i < planes[0].size(); ++i) {
      offsets_[k][i] =
          Vortex{planes[k][i].north_m - planes[k - 1][i].north_m, planes[k][i].east_m - planes[k - 1][i].east_m,
                 planes[k][i].radius_m - planes[k - 1][i].radius_m,
                 planes[k][i].strength_m2ps - planes[k - 1][i].strength_m2ps};
    }
  }
  double rmin = planes[0][0].radius_m;
  for (const auto& pl : planes)
    for (const Vortex& vx : pl) rmin = std::min(rmin, vx.radius_m);
  radius_floor_m_ = 0.25 * rmin;
  planes_ = planes;  // exactly as given until the first Eq. 22 step
  const double step = params_.time_noise * params_.update_rate;
  for (const Vortex& vx : surface0_) {
    sigma_pos_m_.push_back(step * vx.radius_m);
    sigma_radius_m_.push_back(step * vx.radius_m);
    sigma_strength_.push_back(step * std::fabs(vx.strength_m2ps));
  }
  time_rng0_ = derive_rng(params_.seed, kStreamTime);
  time_rng_ = time_rng0_;
}

void LambVortexField::rebuild_planes() {
  planes_.assign(offsets_.size(), surface_);
  for (std::size_t k = 1; k < planes_.size(); ++k) {
    for (std::size_t i = 0; i < surface_.size(); ++i) {
      const Vortex& up = planes_[k - 1][i];
      const Vortex& d = offsets_[k][i];
      planes_[k][i] = Vortex{up.north_m + d.north_m, up.east_m + d.east_m,
                             std::max(radius_floor_m_, up.radius_m + d.radius_m), up.strength_m2ps + d.strength_m2ps};
    }
  }
}

// Eq. 22 with A1 = I and U_R^C folded into the sigmas: S0 += U_R N(0, sigma_S) per axis,
// l += U_R N(0, sigma_l), G += U_R N(0, sigma_G). The surface plane walks; the deeper planes
// keep their recursive-noise offsets from it, so the vertical structure persists.
void LambVortexField::step_once() {
  for (std::size_t i = 0; i < surface_.size(); ++i) {
    Vortex& vx = surface_[i];
    vx.north_m += sigma_pos_m_[i] * time_rng_.normal();
    vx.east_m += sigma_pos_m_[i] * time_rng_.normal();
    vx.radius_m = std::max(radius_floor_m_, vx.radius_m + sigma_radius_m_[i] * time_rng_.normal());
    vx.strength_m2ps += sigma_strength_[i] * time_rng_.normal();
  }
  ++steps_;
}

void LambVortexField::advance_to(double t_s) {
  if (!std::isfinite(t_s) || t_s < 0.0) throw std::invalid_argument("advance_to: time must be finite and >= 0");
  const long target = static_cast<long>(std::floor(t_s / params_.update_period_s + 1e-9));
  if (target < steps_) {
    surface_ = surface0_;
    time_rng_ = time_rng0_;
    steps_ = 0;
    rebuild_planes();
  }
  const long before = steps_;
  while (steps_ < target) step_once();
  if (steps_ != before) rebuild_planes();
  time_s_ = t_s;
}

double LambVortexField::plane_depth_m(int k) const {
  return params_.layers == 0 ? 0.0 : params_.depth_m * static_cast<double>(k) / static_cast<double>(params_.layers);
}

CurrentVelocity LambVortexField::plane_velocity(int k, double north_m, double east_m) const {
  CurrentVelocity c;
  for (const Vortex& vx : planes_[static_cast<std::size_t>(k)])
    c = add(c, lamb_vortex_velocity(vx, north_m, east_m, params_.gamma));
  return c;
}

CurrentVelocity LambVortexField::velocity(double north_m, double east_m, double depth_m) const {
  if (params_.layers == 0) return plane_velocity(0, north_m, east_m);
  const double dz = params_.depth_m / params_.layers;
  const double f = std::clamp(depth_m, 0.0, params_.depth_m) / dz;
  int k0 = static_cast<int>(std::floor(f));
  k0 = std::min(k0, params_.layers - 1);
  const double t = f - k0;
  const CurrentVelocity a = plane_velocity(k0, north_m, east_m);
  if (t == 0.0) return a;
  const CurrentVelocity b = plane_velocity(k0 + 1, north_m, east_m);
  return CurrentVelocity{a.u_mps + t * (b.u_mps - a.u_mps), a.v_mps + t * (b.v_mps - a.v_mps),
                         a.w_mps + t * (b.w_mps - a.w_mps)};
}

double LambVortexField::measure_peak_speed() const {
  double best = 0.0;
  for (int k = 0; k < plane_count(); ++k) {
    double rmin = planes_[static_cast<std::size_t>(k)][0].radius_m;
    for (const Vortex& vx : planes_[static_cast<std::size_t>(k)]) rmin = std::min(rmin, vx.radius_m);
    const double size = std::max(params_.north_size_m, params_.east_size_m);
    const double h = std::max(rmin / 3.0, size / 400.0);
    const int nn = static_cast<int>(std::ceil(params_.north_size_m / h)) + 1;
    const int ne = static_cast<int>(std::ceil(params_.east_size_m / h)) + 1;
    const double hn = params_.north_size_m / (nn - 1), he = params_.east_size_m / (ne - 1);
    // Coarse search; keep the few best nodes (the global maximum may sit next to a runner-up).
    struct Cand {
      double speed, n, e;
    };
    std::vector<Cand> top;
    constexpr std::size_t kKeep = 6;
    for (int a = 0; a < nn; ++a) {
      for (int b = 0; b < ne; ++b) {
        const double n = params_.north_min_m + a * hn, e = params_.east_min_m + b * he;
        const double s = horizontal_speed(plane_velocity(k, n, e));
        if (top.size() < kKeep || s > top.back().speed) {
          top.push_back({s, n, e});
          std::sort(top.begin(), top.end(), [](const Cand& x, const Cand& y) { return x.speed > y.speed; });
          if (top.size() > kKeep) top.pop_back();
        }
      }
    }
    // Three refinements of each candidate: 11 x 11 points over +-1 step, then +-0.2, +-0.04.
    for (Cand c : top) {
      double span = std::max(hn, he);
      for (int pass = 0; pass < 3; ++pass, span /= 5.0) {
        Cand b = c;
        for (int a = -5; a <= 5; ++a) {
          for (int d = -5; d <= 5; ++d) {
            const double n =
                std::clamp(c.n + span * a / 5.0, params_.north_min_m, params_.north_min_m + params_.north_size_m);
            const double e =
                std::clamp(c.e + span * d / 5.0, params_.east_min_m, params_.east_min_m + params_.east_size_m);
            const double s = horizontal_speed(plane_velocity(k, n, e));
            if (s > b.speed) b = {s, n, e};
          }
        }
        c = b;
      }
      best = std::max(best, c.speed);
    }
  }
  return best;
}

}  // namespace rdv::sil
