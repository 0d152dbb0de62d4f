// plan/optimizer.cpp — the shared machinery of the four optimizers: settings checks, the budget,
// the one-evaluation state machine that makes step() resumable anywhere, best tracking, records.
#include "firmware/plan/optimizer.hpp"

#include <cmath>
#include <limits>

namespace rdv::plan {

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();
bool finite(float v) { return std::isfinite(v); }
// Stream ids keep the four algorithms on different random streams for the same seed.
constexpr std::uint64_t kStreamBase = 0x706c616e6f707400ULL;  // "planopt"
}  // namespace

Status Optimizer::check(const OptimizerSettings& s, const float* warm, std::uint16_t warm_count) const {
  if (s.population < 4 || s.population > kP) return Status::OutOfRange;
  if (s.dims < 1 || s.dims > kD) return Status::OutOfRange;
  if (s.iterations < 1) return Status::InvalidArgument;
  switch (s.algorithm) {
    case Algorithm::Pso: {
      const PsoParams& p = s.pso;
      if (!finite(p.c1) || !finite(p.c2) || !finite(p.w_start) || !finite(p.w_end) || !finite(p.vmax_fraction))
        return Status::NotFinite;
      if (p.c1 < 0.0f || p.c2 < 0.0f || !(p.vmax_fraction > 0.0f) || p.vmax_fraction > 1.0f)
        return Status::InvalidArgument;
      break;
    }
    case Algorithm::Bbo: {
      const BboParams& p = s.bbo;
      if (!finite(p.mutation_max)) return Status::NotFinite;
      if (p.keep >= s.population || p.keep + p.new_from_migration > s.population) return Status::InvalidArgument;
      if (p.mutation_max < 0.0f || p.mutation_max > 1.0f) return Status::InvalidArgument;
      break;
    }
    case Algorithm::De: {
      const DeParams& p = s.de;
      if (!finite(p.f_min) || !finite(p.f_max) || !finite(p.crossover)) return Status::NotFinite;
      if (p.f_min < 0.0f || p.f_max < p.f_min || p.f_max > 2.0f || p.crossover < 0.0f || p.crossover > 1.0f)
        return Status::InvalidArgument;
      break;
    }
    case Algorithm::Fa: {
      const FaParams& p = s.fa;
      if (!finite(p.beta0) || !finite(p.gamma) || !finite(p.alpha0) || !finite(p.delta)) return Status::NotFinite;
      if (p.beta0 < 0.0f || p.gamma < 0.0f || p.alpha0 < 0.0f || !(p.delta > 0.0f) || p.delta > 1.0f)
        return Status::InvalidArgument;
      break;
    }
    default: return Status::InvalidArgument;
  }
  if (warm_count > s.population) return Status::OutOfRange;
  if (warm_count > 0 && warm == nullptr) return Status::InvalidArgument;
  for (std::uint32_t k = 0; k < static_cast<std::uint32_t>(warm_count) * s.dims; ++k) {
    if (!finite(warm[k])) return Status::NotFinite;
    if (warm[k] < 0.0f || warm[k] > 1.0f) return Status::OutOfRange;
  }
  return Status::Ok;
}

Status Optimizer::start(const OptimizerSettings& s, CostFunction& cost, const float* warm, std::uint16_t warm_count) {
  budget_ = 0;  // finished until the settings pass
  evaluations_ = 0;
  record_count_ = 0;
  const Status st = check(s, warm, warm_count);
  if (st != Status::Ok) return st;

  settings_ = s;
  cost_fn_ = &cost;
  rng_ = derive_rng(s.seed, kStreamBase + static_cast<std::uint64_t>(s.algorithm));
  budget_ = static_cast<std::uint32_t>(s.population) * s.iterations;
  generation_ = 0;
  cursor_ = 0;
  rejected_ = 0;
  first_feasible_ = UINT32_MAX;

  // Eq. 25 on the unit cube; warm rows replace the first members.
  const std::uint16_t n = s.population, d = s.dims;
  for (std::uint16_t i = 0; i < n; ++i) {
    if (i < warm_count) {
      copy(pos_[i], warm + static_cast<std::size_t>(i) * d);
    } else {
      for (std::uint16_t j = 0; j < d; ++j) pos_[i][j] = rng_.uniform01f();
    }
    cost_[i] = kInf;
    viol_[i] = kInf;
  }
  copy(best_, pos_[0]);
  best_cost_ = kInf;
  best_violation_ = kInf;

  switch (s.algorithm) {
    case Algorithm::Pso: pso_start(); break;
    case Algorithm::Bbo: bbo_start(); break;
    case Algorithm::De: break;
    case Algorithm::Fa: fa_alpha_ = s.fa.alpha0; break;
  }

  // Generations after the initial population, the last one possibly partial (BBO).
  const std::uint32_t size = generation_size();
  last_generation_ = (budget_ - n + size - 1) / size;
  const std::uint32_t total = last_generation_ + 1;
  constexpr std::uint32_t kCap = cap::kMaxIterationRecords;
  record_stride_ = total <= kCap ? 1u : (total - 1 + (kCap - 2) - 1) / (kCap - 2);
  return Status::Ok;
}

std::uint32_t Optimizer::step(std::uint32_t max_evaluations) {
  std::uint32_t ran = 0;
  while (ran < max_evaluations && !finished()) {
    advance();
    ++ran;
  }
  return ran;
}

std::uint16_t Optimizer::generation_size() const {
  if (settings_.algorithm == Algorithm::Bbo)
    return static_cast<std::uint16_t>(settings_.population - settings_.bbo.keep);
  return settings_.population;
}

void Optimizer::advance() {
  if (generation_ == 0) {
    const std::uint16_t i = cursor_;
    cost_[i] = evaluate(pos_[i], viol_[i]);
    if (settings_.algorithm == Algorithm::Pso) pso_initial(i);
  } else {
    switch (settings_.algorithm) {
      case Algorithm::Pso: pso_member(cursor_); break;
      case Algorithm::Bbo:
        if (cursor_ == 0) bbo_begin_generation();
        bbo_member(cursor_);
        break;
      case Algorithm::De: de_member(cursor_); break;
      case Algorithm::Fa: fa_member(cursor_); break;
    }
  }
  ++cursor_;
  const std::uint16_t size = generation_ == 0 ? settings_.population : generation_size();
  if (cursor_ >= size || finished()) close_generation();
}

float Optimizer::evaluate(const float* x, float& violation) {
  float v = 0.0f;
  float c = cost_fn_->evaluate(x, settings_.dims, v);
  if (std::isnan(c) || std::isnan(v) || v < 0.0f) {  // a broken cost never wins a comparison
    ++rejected_;
    c = kInf;
    v = kInf;
  }
  ++evaluations_;
  if (v == 0.0f && first_feasible_ == UINT32_MAX) first_feasible_ = evaluations_;
  if (c < best_cost_) {  // lower cost wins; a tie keeps the incumbent
    copy(best_, x);
    best_cost_ = c;
    best_violation_ = v;
  }
  violation = v;
  return c;
}

void Optimizer::close_generation() {
  const bool last = finished();
  if (last || generation_ % record_stride_ == 0) {
    const IterationRecord r{best_cost_, best_violation_, evaluations_};
    if (record_count_ < cap::kMaxIterationRecords) {
      records_[record_count_++] = r;
    } else {
      records_[cap::kMaxIterationRecords - 1] = r;  // unreachable with the stride chosen at start
    }
  }
  ++generation_;
  cursor_ = 0;
}

const IterationRecord& Optimizer::record(std::uint16_t i) const { return records_[i < record_count_ ? i : 0]; }

void Optimizer::copy(float* dst, const float* src) const {
  for (std::uint16_t j = 0; j < settings_.dims; ++j) dst[j] = src[j];
}

}  // namespace rdv::plan
