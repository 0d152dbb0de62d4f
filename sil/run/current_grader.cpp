#include "sil/run/current_grader.hpp"

#include <array>
#include <cmath>

namespace rdv::sil::run {

CurrentGrader::CurrentGrader(const World& w, const Scenario& s)
    : w_(w), target_mps_(s.currents_enabled && w.currents ? s.forecast_error_rms_mps : 0.0) {}

void CurrentGrader::observe() {
  const hal::NavEstimate& nav = w_.vehicle->nav();
  if (!w_.currents || !nav.valid || !w_.forecast_only->ready()) return;
  const Eigen::Vector3d truth = w_.current_at(nav.north_m, nav.east_m, nav.depth_m);
  const Vec3f f = w_.forecast_only->sample(static_cast<float>(nav.north_m), static_cast<float>(nav.east_m),
                                           static_cast<float>(nav.depth_m));
  const std::array<float, 2> e = w_.vehicle->current_estimate();
  const double fu = static_cast<double>(f.x()) - truth.x(), fv = static_cast<double>(f.y()) - truth.y();
  const double eu = static_cast<double>(e[0]) - truth.x(), ev = static_cast<double>(e[1]) - truth.y();
  forecast_sq_ += fu * fu + fv * fv;
  estimate_sq_ += eu * eu + ev * ev;
  ++samples_;
}

void CurrentGrader::fill(RunSummary& sum) const {
  RunSummary::CurrentError& c = sum.current_error;
  c.forecast_error_rms_mps = target_mps_;
  c.volume_rms_mps = w_.currents ? w_.forecast_volume_rms_mps : -1.0;
  c.amplitude = w_.forecast_amplitude;
  c.samples = samples_;
  if (samples_ == 0) return;
  c.forecast_track_rms_mps = std::sqrt(forecast_sq_ / static_cast<double>(samples_));
  c.estimate_track_rms_mps = std::sqrt(estimate_sq_ / static_cast<double>(samples_));
}

}  // namespace rdv::sil::run
