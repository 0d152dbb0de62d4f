// plan/bbo.cpp — biogeography-based optimisation (paper Eq. 27-30, Fig. 6; Simon 2008) on the
// unit cube.
// Each generation: rank the habitats by cost; the best `keep` stay unchanged (elitism, not
// re-evaluated); the next `new_from_migration` ranks are rebuilt by migration; the remaining
// ranks by migration followed by mutation. Only the rebuilt habitats are evaluated, so a
// generation costs population - keep evaluations.
#include "firmware/plan/optimizer.hpp"

namespace rdv::plan {

void Optimizer::bbo_start() {
  const std::uint16_t n = settings_.population;
  // Emigration mu linear in rank inside (0,1), best first: mu_r = (n - r) / (n + 1);
  // immigration lambda_r = 1 - mu_r.
  mu_prefix_[0] = 0.0f;
  for (std::uint16_t r = 0; r < n; ++r) {
    mu_[r] = static_cast<float>(n - r) / static_cast<float>(n + 1);
    mu_prefix_[r + 1] = mu_prefix_[r] + mu_[r];
  }
  // Species count of rank r: S = n - 1 - r (the best habitat holds the most species). The
  // steady state of Eq. 29 (set dP_S/dt = 0; a birth-death chain, so detailed balance
  // P_{S+1} mu_{S+1} = P_S lambda_S holds) gives P_S; computed once, in double, normalised.
  double ps[kP] = {};
  ps[0] = 1.0;
  double total = 1.0, pmax = 1.0;
  for (std::uint16_t s = 0; s + 1 < n; ++s) {
    const double lambda_s = 1.0 - static_cast<double>(mu_[n - 1 - s]);
    const double mu_next = static_cast<double>(mu_[n - 2 - s]);
    ps[s + 1] = ps[s] * lambda_s / mu_next;
    total += ps[s + 1];
  }
  for (std::uint16_t s = 0; s < n; ++s) {
    ps[s] /= total;
    if (s == 0 || ps[s] > pmax) pmax = ps[s];
  }
  // Eq. 30 as Simon defines it, m(S) = m_max (1 - P_S / P_max): the improbable species counts
  // (very good and very poor habitats) mutate most. (The paper prints (1 - P_S) / P_max, which
  // exceeds m_max.)
  for (std::uint16_t r = 0; r < n; ++r) {
    const double ratio = ps[n - 1 - r] / pmax;
    mutation_[r] = settings_.bbo.mutation_max * static_cast<float>(1.0 - ratio);
  }
}

void Optimizer::bbo_begin_generation() {
  const std::uint16_t n = settings_.population, d = settings_.dims;
  const BboParams& p = settings_.bbo;
  // Rank by cost; insertion sort is stable, so equal costs keep index order (deterministic).
  for (std::uint16_t r = 0; r < n; ++r) order_[r] = r;
  for (std::uint16_t r = 1; r < n; ++r) {
    const std::uint16_t m = order_[r];
    std::uint16_t q = r;
    while (q > 0 && cost_[m] < cost_[order_[q - 1]]) {
      order_[q] = order_[q - 1];
      --q;
    }
    order_[q] = m;
  }
  const float total_mu = mu_prefix_[n];
  for (std::uint16_t r = p.keep; r < n; ++r) {
    float* h = aux_[r];
    copy(h, pos_[order_[r]]);
    const float lambda = 1.0f - mu_[r];
    for (std::uint16_t j = 0; j < d; ++j) {
      if (!(rng_.uniform01f() < lambda)) continue;
      // Emigrant by roulette on mu over the other habitats (ranks e != r).
      float t = rng_.uniform01f() * (total_mu - mu_[r]);
      if (t >= mu_prefix_[r]) t += mu_[r];
      // Largest e in [0, n) with mu_prefix_[e] <= t: a binary search with a fixed trip count and
      // arithmetic instead of a branch (a data-dependent branch here mispredicts half
      // the time and dominated the run time).
      std::uint16_t e = 0;
      for (std::uint16_t len = n; len > 1;) {
        const auto half = static_cast<std::uint16_t>(len / 2);
        const auto step = static_cast<std::uint16_t>(half * static_cast<std::uint16_t>(mu_prefix_[e + half] <= t));
        e = static_cast<std::uint16_t>(e + step);
        len = static_cast<std::uint16_t>(len - half);
      }
      if (e == r) e = static_cast<std::uint16_t>(r + 1 < n ? r + 1 : r - 1);  // rounding at an edge
      h[j] = pos_[order_[e]][j];                                              // the SIV migrates unchanged
    }
    if (r >= p.keep + p.new_from_migration) {
      for (std::uint16_t j = 0; j < d; ++j)
        if (rng_.uniform01f() < mutation_[r]) h[j] = rng_.uniform01f();  // Eq. 30
    }
  }
  // All new habitats were built from the old population; only now do they replace it.
  for (std::uint16_t r = p.keep; r < n; ++r) copy(pos_[order_[r]], aux_[r]);
}

void Optimizer::bbo_member(std::uint16_t i) {
  const std::uint16_t slot = order_[settings_.bbo.keep + i];
  cost_[slot] = evaluate(pos_[slot], viol_[slot]);
}

}  // namespace rdv::plan
