// plan/de.cpp — differential evolution DE/rand/1/bin with the donor of Eq. 34 as base vector
// (paper Eq. 33-36, Fig. 8), on the unit cube.
// Members are replaced as soon as their trial is evaluated (asynchronous one-to-one selection):
// a trial of member i is built from the population as it stands when i's turn comes.
#include "firmware/plan/optimizer.hpp"

namespace rdv::plan {

void Optimizer::de_member(std::uint16_t i) {
  const DeParams& p = settings_.de;
  const std::uint16_t n = settings_.population, d = settings_.dims;
  if (i == 0) de_scale_ = rng_.uniformf(p.f_min, p.f_max);  // F, once per generation

  // Eq. 33: r1, r2, r3 distinct and different from i (population >= 4 is checked at start).
  std::uint16_t r[3] = {};
  for (int k = 0; k < 3; ++k) {
    for (;;) {
      const auto c = static_cast<std::uint16_t>(rng_.bounded(n));
      bool clash = c == i;
      for (int q = 0; q < k; ++q) clash = clash || c == r[q];
      if (!clash) {
        r[k] = c;
        break;
      }
    }
  }
  // Eq. 34: the donor, a random convex combination of the three picked vectors.
  float lam[3] = {rng_.uniform01f(), rng_.uniform01f(), rng_.uniform01f()};
  float sum = lam[0] + lam[1] + lam[2];
  if (!(sum > 0.0f)) {
    lam[0] = lam[1] = lam[2] = 1.0f;
    sum = 3.0f;
  }
  for (float& l : lam) l /= sum;

  // Eq. 35: binomial crossover with one guaranteed mutant dimension k.
  const auto k = static_cast<std::uint16_t>(rng_.bounded(d));
  const float* x = pos_[i];
  const float* a = pos_[r[0]];
  const float* b = pos_[r[1]];
  const float* c = pos_[r[2]];
  for (std::uint16_t j = 0; j < d; ++j) {
    const float u = rng_.uniform01f();
    if (u < p.crossover || j == k) {
      const float donor = lam[0] * a[j] + lam[1] * b[j] + lam[2] * c[j];
      float m = donor + de_scale_ * (a[j] - b[j]);  // Eq. 33 with the donor as base
      // Out of bounds: half way between the parent and the bound it crossed (keeps diversity
      // that clamping would pile onto the walls).
      if (m < 0.0f) m = 0.5f * x[j];
      if (m > 1.0f) m = 0.5f * (x[j] + 1.0f);
      trial_[j] = m;
    } else {
      trial_[j] = x[j];
    }
  }
  // Eq. 36: greedy one-to-one selection; a tie keeps the parent.
  float violation = 0.0f;
  const float cost = evaluate(trial_, violation);
  if (cost < cost_[i]) {
    copy(pos_[i], trial_);
    cost_[i] = cost;
    viol_[i] = violation;
  }
}

}  // namespace rdv::plan
