// plan/pso.cpp — particle swarm optimisation (paper Eq. 26, Fig. 5) on the unit cube.
// Global best = the best position ever evaluated (equal to the best personal best). Particles
// move one at a time, each with the global best as it stands when it moves (the asynchronous
// update of Fig. 5, where the bests are updated inside the particle loop).
#include "firmware/plan/optimizer.hpp"

namespace rdv::plan {

void Optimizer::pso_start() {
  // Fig. 5: random initial velocities within the velocity clamp.
  const float vmax = settings_.pso.vmax_fraction;
  for (std::uint16_t i = 0; i < settings_.population; ++i)
    for (std::uint16_t j = 0; j < settings_.dims; ++j) aux_[i][j] = rng_.uniformf(-vmax, vmax);
}

void Optimizer::pso_initial(std::uint16_t i) { copy(memory_[i], pos_[i]); }

void Optimizer::pso_member(std::uint16_t i) {
  const PsoParams& p = settings_.pso;
  if (i == 0) {
    // Inertia falls linearly from w_start (generation 1) to w_end (the last generation).
    const float span = static_cast<float>(last_generation_ > 1 ? last_generation_ - 1 : 1);
    const float t = static_cast<float>(generation_ - 1) / span;
    pso_inertia_ = p.w_start + (p.w_end - p.w_start) * t;
  }
  const float vmax = p.vmax_fraction;
  float* x = pos_[i];
  float* v = aux_[i];
  const float* pbest = memory_[i];
  for (std::uint16_t j = 0; j < settings_.dims; ++j) {
    const float r1 = rng_.uniform01f();
    const float r2 = rng_.uniform01f();
    // Eq. 26.
    float vj = pso_inertia_ * v[j] + p.c1 * r1 * (pbest[j] - x[j]) + p.c2 * r2 * (best_[j] - x[j]);
    if (vj > vmax) vj = vmax;
    if (vj < -vmax) vj = -vmax;
    float xj = x[j] + vj;
    // Clamp to the bounds; the velocity component that pushed outward is dropped so that the
    // particle does not stick to the wall for the following generations.
    if (xj < 0.0f) {
      xj = 0.0f;
      vj = 0.0f;
    } else if (xj > 1.0f) {
      xj = 1.0f;
      vj = 0.0f;
    }
    x[j] = xj;
    v[j] = vj;
  }
  float violation = 0.0f;
  const float c = evaluate(x, violation);
  if (c < cost_[i]) {  // personal best; a tie keeps the incumbent
    copy(memory_[i], x);
    cost_[i] = c;
    viol_[i] = violation;
  }
}

}  // namespace rdv::plan
