// plan/de.cpp — differential evolution DE/rand/1/bin with the donor of Eq. 34 as base vector
// (paper Eq. 33-36, Fig. 8), on the unit cube.
// Members are replaced as soon as their trial is evaluated (asynchronous one-to-one selection):
// a trial of member i is built from the population as it stands when i's turn comes. Batches
// of trials are speculative and re-run where that rule would see another population (de_batch).
#include "firmware/plan/optimizer.hpp"

namespace rdv::plan {

// One member's draws, in the order de_member takes them: they depend on indices only, never on
// a value, so a batch can take them before any of its evaluations.
struct Optimizer::DeDraw {
  std::uint16_t r[3];
  float lam[3];
  std::uint64_t mutant;  // bit j: dimension j comes from the mutant (Eq. 35)
};
static_assert(cap::kMaxDims <= 64, "DeDraw::mutant holds one bit per dimension");

void Optimizer::de_draw(std::uint16_t i, DeDraw& dr) {
  const DeParams& p = settings_.de;
  const std::uint16_t n = settings_.population, d = settings_.dims;
  if (i == 0) de_scale_ = rng_.uniformf(p.f_min, p.f_max);  // F, once per generation

  // Eq. 33: r1, r2, r3 distinct and different from i (population >= 4 is checked at start).
  for (int k = 0; k < 3; ++k) {
    for (;;) {
      const auto c = static_cast<std::uint16_t>(rng_.bounded(n));
      bool clash = c == i;
      for (int q = 0; q < k; ++q) clash = clash || c == dr.r[q];
      if (!clash) {
        dr.r[k] = c;
        break;
      }
    }
  }
  // Eq. 34: the donor, a random convex combination of the three picked vectors.
  float* lam = dr.lam;
  lam[0] = rng_.uniform01f();
  lam[1] = rng_.uniform01f();
  lam[2] = rng_.uniform01f();
  float sum = lam[0] + lam[1] + lam[2];
  if (!(sum > 0.0f)) {
    lam[0] = lam[1] = lam[2] = 1.0f;
    sum = 3.0f;
  }
  for (int q = 0; q < 3; ++q) lam[q] /= sum;

  // Eq. 35: binomial crossover with one guaranteed mutant dimension k.
  const auto k = static_cast<std::uint16_t>(rng_.bounded(d));
  dr.mutant = 0;
  for (std::uint16_t j = 0; j < d; ++j) {
    const float u = rng_.uniform01f();
    if (u < p.crossover || j == k) dr.mutant |= std::uint64_t{1} << j;
  }
}

// The trial vector of member i from the population as it stands now.
void Optimizer::de_build(std::uint16_t i, const DeDraw& dr, float* trial) const {
  const std::uint16_t d = settings_.dims;
  const float* x = pos_[i];
  const float* a = pos_[dr.r[0]];
  const float* b = pos_[dr.r[1]];
  const float* c = pos_[dr.r[2]];
  const float* lam = dr.lam;
  for (std::uint16_t j = 0; j < d; ++j) {
    if ((dr.mutant >> j) & 1u) {
      const float donor = lam[0] * a[j] + lam[1] * b[j] + lam[2] * c[j];
      float m = donor + de_scale_ * (a[j] - b[j]);  // Eq. 33 with the donor as base
      // Out of bounds: half way between the parent and the bound it crossed (keeps diversity
      // that clamping would pile onto the walls).
      if (m < 0.0f) m = 0.5f * x[j];
      if (m > 1.0f) m = 0.5f * (x[j] + 1.0f);
      trial[j] = m;
    } else {
      trial[j] = x[j];
    }
  }
}

// Eq. 36: greedy one-to-one selection; a tie keeps the parent.
void Optimizer::de_select(std::uint16_t i, const float* trial, float cost, float violation) {
  if (cost < cost_[i]) {
    copy(pos_[i], trial);
    cost_[i] = cost;
    viol_[i] = violation;
  }
}

void Optimizer::de_member(std::uint16_t i) {
  DeDraw dr;
  de_draw(i, dr);
  de_build(i, dr, trial_[0]);
  float violation = 0.0f;
  const float cost = evaluate(trial_[0], violation);
  de_select(i, trial_[0], cost, violation);
}

// Speculative batch: every trial is built from the population before the batch; then, in member
// order, a trial whose three picked members include one that an earlier member of the batch has
// just replaced is rebuilt from the population as de_member would see it and evaluated again
// (the first evaluation is discarded: it costs time, not budget, and changes no result).
void Optimizer::de_batch(std::uint16_t k) {
  DeDraw dr[kCostBatch] = {};
  const float* xs[kCostBatch] = {};
  float c[kCostBatch] = {}, v[kCostBatch] = {};  // v = 0 before each call, as in evaluate()
  for (std::uint16_t b = 0; b < k; ++b) {
    de_draw(static_cast<std::uint16_t>(cursor_ + b), dr[b]);
    de_build(static_cast<std::uint16_t>(cursor_ + b), dr[b], trial_[b]);
    xs[b] = trial_[b];
  }
  cost_fn_->evaluate_batch(xs, k, settings_.dims, c, v);
  unsigned replaced = 0;  // bit b: member cursor_ + b took its trial
  for (std::uint16_t b = 0; b < k; ++b) {
    const auto i = static_cast<std::uint16_t>(cursor_ + b);
    bool stale = false;
    for (int q = 0; q < 3; ++q) {
      const int rel = dr[b].r[q] - cursor_;
      stale = stale || (rel >= 0 && rel < b && ((replaced >> rel) & 1u) != 0);
    }
    if (stale) {
      de_build(i, dr[b], trial_[b]);
      cost_fn_->discard_evaluations(1);
      v[b] = 0.0f;
      c[b] = cost_fn_->evaluate(trial_[b], settings_.dims, v[b]);
    }
    const float cost = accept(trial_[b], c[b], v[b]);
    if (cost < cost_[i]) replaced |= 1u << b;
    de_select(i, trial_[b], cost, v[b]);
  }
}

}  // namespace rdv::plan
