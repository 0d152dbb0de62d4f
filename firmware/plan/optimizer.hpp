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
class CostFunction {
 public:
  // Returns the cost J (penalties included); sets violation >= 0 (0 = feasible). A NaN cost or a
  // NaN / negative violation is rejected by the optimizer (counted, treated as +inf).
  virtual float evaluate(const float* x, std::uint16_t dims, float& violation) = 0;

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
  float evaluate(const float* x, float& violation);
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
  float start_cost_[kP] = {};  // FA: costs at generation start (the brightness of Eq. 31)
  float trial_[kD] = {};       // DE: the trial vector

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
