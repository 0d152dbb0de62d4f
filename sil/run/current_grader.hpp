// sil/run/current_grader.hpp — what HADCP earns (docs/sil.md "What HADCP earns"): each frame,
// the firmware's current estimate (its forecast corrected by HADCP, VehicleApp::current_at_nav)
// and the initial forecast alone (World::forecast_only, never corrected) against the truth, at
// the firmware's navigation position; at the end their horizontal RMS errors along the track.
// Both are read at the same point, so a navigation error is not counted as a current error.
// Owns: the two running sums. Never: changes the world or the firmware (it only reads them).
#pragma once
#include <cstdint>

#include "sil/run/runner.hpp"
#include "sil/run/world.hpp"

namespace rdv::sil::run {

class CurrentGrader {
 public:
  CurrentGrader(const World& w, const Scenario& s);
  // After the frame's firmware step (the truth current at its present time).
  void observe();
  void fill(RunSummary& sum) const;

 private:
  const World& w_;
  double target_mps_;
  double forecast_sq_ = 0.0, estimate_sq_ = 0.0;
  std::uint64_t samples_ = 0;
};

}  // namespace rdv::sil::run
