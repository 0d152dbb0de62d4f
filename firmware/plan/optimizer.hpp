// plan/optimizer.hpp — the four evolutionary optimizers of the paper (PSO, BBO, DE, FA; Sec. 5)
// behind one anytime interface, on a normalised search vector x in [0,1]^dims.
// Owns: populations, per-iteration records and the best solution, in member arrays sized by
// cap::kMaxPopulation x cap::kMaxDims. Never: allocate, read a clock, use a random source other
// than its own Pcg32, or run more cost evaluations per step() than it was given.
#pragma once
#include <cstdint>

#include "firmware/core/capacity.hpp"
#include "firmware/core/rng.hpp"
#include "firmware/core/status.hpp"

namespace rdv::plan {

// The cost the optimizers minimise, evaluated on the normalised vector x in [0,1]^dims.
// Candidates the optimizers hand to CostFunction::evaluate_batch at once (members of one
// generation; never more than the slice's budget has left).
inline constexpr int kCostBatch = 4;

class CostFunction {
 public:
  // Returns the cost J (penalties included); sets violation >= 0 (0 = feasible). A NaN cost or a
  // NaN / negative violation is rejected by the optimizer (counted, treated as +inf).
  virtual float evaluate(const float* x, std::uint16_t dims, float& violation) = 0;
  // True if the optimizers should hand this cost batches: its evaluate_batch pays (runs the
  // candidates side by side) and its evaluate depends on x alone, so that a speculative
  // evaluation the optimizer throws away (DE, PSO) changes nothing but a count, which
  // discard_evaluations corrects. False (the default): one evaluate() per step, in order.
  virtual bool wants_batches() const { return false; }
  // count <= kCostBatch candidates at once: cost[c] and violation[c] of x[c], each with the bits
  // evaluate(x[c], ...) would give, as if called for c = 0, 1, ... in turn (a batch changes how
  // the work is scheduled, never a result). The default makes those calls; a cost may run the
  // candidates side by side (RendezvousCost, docs/performance-planner.md "Issue 12, third round").
  virtual void evaluate_batch(const float* const* x, int count, std::uint16_t dims, float* cost, float* violation) {
    for (int c = 0; c < count; ++c) cost[c] = evaluate(x[c], dims, violation[c]);
  }
  // The optimizer threw away n evaluations of a speculative batch and ran them again (DE, PSO:
  // a candidate built before an earlier member of its batch changed its inputs). A cost that
  // counts its evaluations takes them back, so that its count stays the number the optimizer
  // used, as without batches.
  virtual void discard_evaluations(std::uint32_t n) { (void)n; }

 protected:
  ~CostFunction() = default;
};

enum class Algorithm : std::uint8_t { Pso, Bbo, De, Fa };

constexpr const char* to_string(Algorithm a) {
  switch (a) {
    case Algorithm::Pso: return "pso";
    case Algorithm::Bbo: return "bbo";
    case Algorithm::De: return "de";
    case Algorithm::Fa: return "fa";
  }
  return "unknown";
}

// Paper Sec. 6 settings are the defaults.
struct PsoParams {                     // Eq. 26
  float c1 = 2.0f, c2 = 2.0f;          // acceleration coefficients (paper: 2.0 to 2.5)
  float w_start = 1.4f, w_end = 0.5f;  // inertia, linear over the generations
  float vmax_fraction = 0.2f;          // velocity clamp, fraction of the (unit) range
};
struct BboParams {                        // Eq. 27-30, Fig. 6
  std::uint16_t keep = 40;                // elites carried unchanged (paper: "kept habitats")
  std::uint16_t new_from_migration = 40;  // new habitats made by migration alone; the rest of the
                                          // population is made by migration then mutation
  float mutation_max = 0.1f;              // m_max of Eq. 30, per decision variable
};
struct DeParams {                    // Eq. 33-36, Fig. 8
  float f_min = 0.2f, f_max = 0.8f;  // scale factor drawn once per generation in [f_min, f_max]
  float crossover = 0.2f;            // r_C of Eq. 35
};
struct FaParams {       // Eq. 31, Fig. 7
  float beta0 = 2.0f;   // attraction at distance 0
  float gamma = 1.0f;   // light absorption, on normalised coordinates
  float alpha0 = 0.4f;  // randomisation scale of the first generation
  float delta = 0.96f;  // alpha damping per generation (paper: 0.95 to 0.97)
};

struct OptimizerSettings {
  Algorithm algorithm = Algorithm::De;
  std::uint16_t population = 100;  // in [4, cap::kMaxPopulation]
  std::uint16_t iterations = 100;  // budget = population x iterations cost evaluations
  std::uint16_t dims = 0;          // in [1, cap::kMaxDims]
  std::uint64_t seed = 1;
  PsoParams pso;
  BboParams bbo;
  DeParams de;
  FaParams fa;
};

// One per generation (generation 0 = the initial population), taken when its last evaluation
// is done, and a last one when the budget ends inside a generation (BBO).
struct IterationRecord {
  float best_cost;            // best cost so far
  float best_violation;       // violation of that best solution
  std::uint32_t evaluations;  // cost evaluations so far
};

// Budget: exactly population x iterations cost evaluations, the same for all four algorithms,
// counting the initial population. PSO, DE and FA evaluate `population` members per generation
// (the initial population and then iterations-1 generations); BBO evaluates the
// population - keep new habitats per generation, so it runs more, smaller generations within the
// same budget (the last one possibly cut short).
class Optimizer {
 public:
  // warm: warm_count rows of dims values in [0,1]; they replace the first members of the initial
  // population (the rest uniform random, Eq. 25). Checks every setting and warm value; on failure
  // the optimizer is left finished with nothing to do.
  Status start(const OptimizerSettings& s, CostFunction& cost, const float* warm = nullptr,
               std::uint16_t warm_count = 0);
  // Finished with nothing done (no budget, no evaluations, no records): an episode that ends
  // before its optimizer starts (the planner's route verdicts) leaves nothing of the last one.
  void reset() {
    budget_ = evaluations_ = 0;
    record_count_ = 0;
    first_feasible_ = UINT32_MAX;
  }
  // Runs at most max_evaluations cost evaluations; returns how many it ran (0 when finished).
  // Resumable at any evaluation boundary: any sequence of slices gives the same bits as one call.
  std::uint32_t step(std::uint32_t max_evaluations);

  bool finished() const { return evaluations_ >= budget_; }
  std::uint32_t evaluations() const { return evaluations_; }
  std::uint32_t budget() const { return budget_; }
  const float* best() const { return best_; }
  float best_cost() const { return best_cost_; }
  float best_violation() const { return best_violation_; }
  // Evaluation count (1-based) at which a violation == 0 solution first appeared; UINT32_MAX if none.
  std::uint32_t first_feasible_evaluation() const { return first_feasible_; }
  std::uint16_t records() const { return record_count_; }
  const IterationRecord& record(std::uint16_t i) const;
  // Generations between two records (1 unless the run has more generations than
  // cap::kMaxIterationRecords; the last generation is always recorded).
  std::uint32_t record_stride() const { return record_stride_; }
  std::uint32_t generation() const { return generation_; }
  // Evaluations whose cost was NaN or whose violation was NaN or negative.
  std::uint32_t rejected_evaluations() const { return rejected_; }
  const OptimizerSettings& settings() const { return settings_; }
  // Member i of the current population and its cost (for plots and tests).
  const float* member(std::uint16_t i) const { return pos_[i < settings_.population ? i : 0]; }

 private:
  static constexpr std::size_t kP = cap::kMaxPopulation;
  static constexpr std::size_t kD = cap::kMaxDims;

  Status check(const OptimizerSettings& s, const float* warm, std::uint16_t warm_count) const;
  void advance();  // exactly one cost evaluation, with the work that belongs before/after it
  // Up to kCostBatch evaluations of the current generation (at most room), with the same bits,
  // draws and records as that many advance() calls; returns how many (0: use advance()).
  std::uint32_t advance_batch(std::uint32_t room);
  float evaluate(const float* x, float& violation);
  // The bookkeeping of one evaluation whose cost c and violation v the cost function returned
  // (rejection, counts, best): evaluate() and the batches share it, in evaluation order.
  float accept(const float* x, float c, float& violation);
  void close_generation();
  std::uint16_t generation_size() const;
  void copy(float* dst, const float* src) const;

  // One set per algorithm (pso.cpp, bbo.cpp, de.cpp, fa.cpp).
  void pso_start();
  void pso_initial(std::uint16_t i);
  void pso_member(std::uint16_t i);
  void bbo_start();
  void bbo_begin_generation();
  void bbo_member(std::uint16_t i);
  void de_member(std::uint16_t i);
  void fa_member(std::uint16_t i);
  // The batches (same files): members cursor_ .. cursor_ + k - 1 of the current generation.
  void initial_batch(std::uint16_t k);
  void bbo_batch(std::uint16_t k);
  void fa_move(std::uint16_t i);  // fa_member before its evaluation
  void fa_batch(std::uint16_t k);
  struct DeDraw;  // one DE member's random draws (value-independent, de.cpp)
  void de_draw(std::uint16_t i, DeDraw& dr);
  void de_build(std::uint16_t i, const DeDraw& dr, float* trial) const;
  void de_select(std::uint16_t i, const float* trial, float cost, float violation);
  void de_batch(std::uint16_t k);
  void pso_build(std::uint16_t i, const float* r);  // Eq. 26 with draws r (r1, r2 per dimension)
  void pso_select(std::uint16_t i, float cost, float violation);
  void pso_batch(std::uint16_t k);

  OptimizerSettings settings_{};
  CostFunction* cost_fn_ = nullptr;
  Pcg32 rng_{};
  std::uint32_t budget_ = 0;
  std::uint32_t evaluations_ = 0;
  std::uint32_t generation_ = 0;  // 0 = initial population
  std::uint32_t last_generation_ = 0;
  std::uint16_t cursor_ = 0;  // next member of the current generation to evaluate
  std::uint32_t rejected_ = 0;
  std::uint32_t first_feasible_ = UINT32_MAX;

  // Population: positions, cost and violation of each member (PSO: of its personal best).
  float pos_[kP][kD] = {};
  float cost_[kP] = {};
  float viol_[kP] = {};
  // PSO: velocities. BBO: the new habitats of a generation. FA: positions at generation start.
  float aux_[kP][kD] = {};
  // PSO: personal best positions.
  float memory_[kP][kD] = {};
  float start_cost_[kP] = {};         // FA: costs at generation start (the brightness of Eq. 31)
  float trial_[kCostBatch][kD] = {};  // DE: the trial vectors of a batch
  // Times best_ changed: a speculative PSO candidate built under another value is rebuilt.
  std::uint32_t best_updates_ = 0;

  // Per-generation scalars.
  float pso_inertia_ = 0.0f;
  float de_scale_ = 0.0f;
  float fa_alpha_ = 0.0f;
  // BBO: members in rank order, emigration rates and their prefix sums, mutation rate by rank.
  std::uint16_t order_[kP] = {};
  float mu_[kP] = {};
  float mu_prefix_[kP + 1] = {};
  float mutation_[kP] = {};

  float best_[kD] = {};
  float best_cost_ = 0.0f;
  float best_violation_ = 0.0f;

  IterationRecord records_[cap::kMaxIterationRecords] = {};
  std::uint16_t record_count_ = 0;
  std::uint32_t record_stride_ = 1;
};

}  // namespace rdv::plan
