// plan/pso.cpp — particle swarm optimisation (paper Eq. 26, Fig. 5) on the unit cube.
// Global best = the best position ever evaluated (equal to the best personal best). Particles
// move one at a time, each with the global best as it stands when it moves (the asynchronous
// update of Fig. 5, where the bests are updated inside the particle loop). Batches of moves are
// speculative and re-run where that rule would see another global best (pso_batch).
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
  float r[2 * kD];
  for (std::uint16_t j = 0; j < settings_.dims; ++j) {
    r[2 * j] = rng_.uniform01f();
    r[2 * j + 1] = rng_.uniform01f();
  }
  pso_build(i, r);
  float violation = 0.0f;
  const float c = evaluate(pos_[i], violation);
  pso_select(i, c, violation);
}

// Eq. 26 for particle i with the global best as it stands now; r holds r1, r2 per dimension
// (drawn in that order; they depend on nothing, so a batch draws them first).
void Optimizer::pso_build(std::uint16_t i, const float* r) {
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
    const float r1 = r[2 * j];
    const float r2 = r[2 * j + 1];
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
}

void Optimizer::pso_select(std::uint16_t i, float cost, float violation) {
  if (cost < cost_[i]) {  // personal best; a tie keeps the incumbent
    copy(memory_[i], pos_[i]);
    cost_[i] = cost;
    viol_[i] = violation;
  }
}

// Speculative batch: k particles move with the global best as it stands before the batch and are
// evaluated together; then, in particle order, a particle whose move saw another global best
// than pso_member would (an earlier particle of the batch improved it) moves again from its
// saved position and velocity and is evaluated again (the first evaluation is discarded).
void Optimizer::pso_batch(std::uint16_t k) {
  const std::uint16_t d = settings_.dims;
  float r[kCostBatch][2 * kD];
  float x0[kCostBatch][kD], v0[kCostBatch][kD];
  const float* xs[kCostBatch] = {};
  float c[kCostBatch] = {}, v[kCostBatch] = {};  // v = 0 before each call, as in evaluate()
  for (std::uint16_t b = 0; b < k; ++b) {
    const auto i = static_cast<std::uint16_t>(cursor_ + b);
    for (std::uint16_t j = 0; j < d; ++j) {
      r[b][2 * j] = rng_.uniform01f();
      r[b][2 * j + 1] = rng_.uniform01f();
    }
    copy(x0[b], pos_[i]);
    copy(v0[b], aux_[i]);
    pso_build(i, r[b]);
    xs[b] = pos_[i];
  }
  const std::uint32_t built_under = best_updates_;
  cost_fn_->evaluate_batch(xs, k, d, c, v);
  for (std::uint16_t b = 0; b < k; ++b) {
    const auto i = static_cast<std::uint16_t>(cursor_ + b);
    if (best_updates_ != built_under) {
      copy(pos_[i], x0[b]);
      copy(aux_[i], v0[b]);
      pso_build(i, r[b]);
      cost_fn_->discard_evaluations(1);
      v[b] = 0.0f;
      c[b] = cost_fn_->evaluate(pos_[i], d, v[b]);
    }
    const float cost = accept(pos_[i], c[b], v[b]);
    pso_select(i, cost, v[b]);
  }
}

}  // namespace rdv::plan
