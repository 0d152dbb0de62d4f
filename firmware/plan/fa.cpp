// plan/fa.cpp — the firefly algorithm (paper Eq. 31, Fig. 7) on the unit cube.
// Each generation: every firefly i moves toward every firefly j that was brighter (lower cost)
// at the start of the generation, using j's start-of-generation position (O(N^2) moves, no
// evaluation), and is then evaluated ONCE. The brightest firefly, which has nobody to move
// toward, takes a random step. Fig. 7 re-evaluates inside the double loop; that would cost
// O(N^2) evaluations per generation and break the common budget of population x iterations.
#include "firmware/plan/optimizer.hpp"

#include "firmware/core/fmath.hpp"

namespace rdv::plan {

void Optimizer::fa_member(std::uint16_t i) {
  const FaParams& p = settings_.fa;
  const std::uint16_t n = settings_.population, d = settings_.dims;
  if (i == 0) {
    for (std::uint16_t q = 0; q < n; ++q) {
      copy(aux_[q], pos_[q]);
      start_cost_[q] = cost_[q];
    }
    if (generation_ > 1) fa_alpha_ *= p.delta;  // alpha_t = alpha0 delta^(t-1), t = generation
  }
  float* x = pos_[i];
  bool moved = false;
  for (std::uint16_t j = 0; j < n; ++j) {
    if (!(start_cost_[j] < start_cost_[i])) continue;  // only toward strictly brighter fireflies
    const float* y = aux_[j];
    float l2 = 0.0f;
    for (std::uint16_t q = 0; q < d; ++q) {
      const float diff = y[q] - x[q];
      l2 += diff * diff;
    }
    const float beta = p.beta0 * fm::expf_fast(-p.gamma * l2);  // Eq. 31 (fast float exp: ~N^2 D calls)
    for (std::uint16_t q = 0; q < d; ++q) x[q] += beta * (y[q] - x[q]) + fa_alpha_ * (rng_.uniform01f() - 0.5f);
    moved = true;
  }
  if (!moved) {
    for (std::uint16_t q = 0; q < d; ++q) x[q] += fa_alpha_ * (rng_.uniform01f() - 0.5f);
  }
  for (std::uint16_t q = 0; q < d; ++q) {
    if (x[q] < 0.0f) x[q] = 0.0f;
    if (x[q] > 1.0f) x[q] = 1.0f;
  }
  cost_[i] = evaluate(x, viol_[i]);
}

}  // namespace rdv::plan
