// plan/planner.hpp — the online planner of the paper's Sec. 3.2 / Fig. 3: plans in bounded
// slices of cost evaluations (anytime), warm-starts re-plans from the path being flown shifted
// to the current state, and accepts a new path only if it is feasible; otherwise the previous
// path stays. Also the re-planning triggers of docs/model.md.
// Owns: the B-spline basis, the cost, the optimizer and the accepted path. Never: allocates,
// reads the clock or sensors, or runs more than `evaluations_per_slice` evaluations per slice.
#pragma once
#include <cstdint>

#include "firmware/core/capacity.hpp"
#include "firmware/core/math.hpp"
#include "firmware/core/rng.hpp"
#include "firmware/core/status.hpp"
#include "firmware/plan/bspline.hpp"
#include "firmware/plan/cost.hpp"
#include "firmware/plan/optimizer.hpp"

namespace rdv::plan {

struct PlannerConfig {
  OptimizerSettings optimizer{};    // algorithm, population, iterations, seed, parameters
  std::uint8_t control_points = 7;  // n (paper Sec. 6)
  std::uint8_t degree = 3;
  std::uint16_t samples = 64;  // S
  VehicleLimits limits{};
  CostWeights weights{};
  std::uint32_t evaluations_per_slice = 250;  // the fixed budget of one scheduler slice
  float warm_fraction = 0.3f;                 // share of the population seeded from the flown path
  float warm_sigma = 0.03f;                   // normalised std-dev of the perturbations around it
};

enum class PlanOutcome : std::uint8_t { None, Planning, Feasible, NoFeasiblePath };
const char* to_string(PlanOutcome o);

// A path: its control points (metres), when it starts, and what the cost said of it.
struct Plan {
  bool valid = false;
  std::uint8_t control_count = 0;
  Vec3f control_m[cap::kMaxControlPoints];
  float t0_s = 0.0f;      // mission time at the first control point
  PlanProblem problem{};  // what it was planned for
  CostBreakdown breakdown{};
  std::uint32_t evaluations = 0;  // spent on the episode that produced it
  std::uint32_t first_feasible_evaluation = 0xffffffffu;
  std::uint32_t episode = 0;
  bool warm_started = false;
};

class Planner {
 public:
  Status configure(const PlannerConfig& config);
  const PlannerConfig& config() const { return config_; }

  // Starts a planning episode for `problem` in `world`. With `warm` and a valid current path,
  // the initial population holds the current path shifted to problem.start_m plus
  // perturbations of it (Fig. 3); otherwise it is uniform in the bounds (Eq. 25).
  // `iterations` (0 = the configured number) sets this episode's budget: population x iterations.
  Status begin(const PlanProblem& problem, const WorldView& world, bool warm, std::uint16_t iterations = 0);
  // One scheduler slice: at most evaluations_per_slice cost evaluations. At the end of the
  // budget the best solution is accepted if feasible; outcome() then says which.
  std::uint32_t slice();
  bool planning() const { return outcome_ == PlanOutcome::Planning; }
  PlanOutcome outcome() const { return outcome_; }

  const Plan& current() const { return current_; }           // the accepted path (being flown)
  const Plan& last_candidate() const { return candidate_; }  // the episode's best, accepted or not
  const Optimizer& optimizer() const { return optimizer_; }
  const BSplineBasis& basis() const { return basis_; }
  RendezvousCost& cost() { return cost_; }
  std::uint32_t episodes() const { return episode_; }
  std::uint32_t rejected_plans() const { return rejected_; }

  // Re-evaluates the path being flown in the latest `world`, from mission time `now_s` on (the
  // part already flown is not checked): a predicted collision or bound violation is a trigger.
  Result<CostBreakdown> check_current(float now_s, const WorldView& world);
  // Samples the accepted path (positions, times and states in `world`) for guidance and plots.
  Result<CostBreakdown> sample_current(const WorldView& world, TrajectoryHistory& out);
  // Adopts the last episode's best path although it is not feasible, when what it breaks is only
  // the time window (Eq. 12): no collision, no state bound, nothing unflyable. The mission's
  // choice when the path being flown is predicted to collide: safety before punctuality.
  // Infeasible when the candidate breaks anything else, NotReady while planning.
  Status accept_candidate_for_safety();
  // Drops the accepted path (e.g. after a cancel).
  void clear_current() { current_.valid = false; }

 private:
  void shift_current_to(const Vec3f& start, Vec3f* control_out) const;
  void finish();

  PlannerConfig config_{};
  BSplineBasis basis_{};
  RendezvousCost cost_{};
  Optimizer optimizer_{};
  Plan current_{};
  Plan candidate_{};
  PlanProblem problem_{};
  Pcg32 rng_{};
  float warm_[cap::kMaxPopulation * cap::kMaxDims] = {};
  PlanOutcome outcome_ = PlanOutcome::None;
  std::uint32_t episode_ = 0;
  std::uint32_t rejected_ = 0;
  bool warm_started_ = false;
  bool configured_ = false;
};

// Re-planning triggers (docs/model.md "Online replanning").
enum class ReplanReason : std::uint8_t {
  None,
  CurrentUpdate,       // the current estimate moved significantly
  ObstacleChange,      // a track left its predicted 2-sigma boundary, or a new one appeared
  NewRendezvous,       // the leader sent a new rendezvous point or time
  PredictedViolation,  // the path being flown now collides or breaks a bound
  CrossTrack,          // the vehicle is too far from the path
};
const char* to_string(ReplanReason r);

struct ReplanInputs {
  std::uint32_t current_version = 0;
  std::uint32_t obstacle_version = 0;
  std::uint32_t rendezvous_version = 0;
  float cross_track_m = 0.0f;
  bool path_feasible = true;  // from Planner::check_current
};

class ReplanMonitor {
 public:
  explicit ReplanMonitor(float cross_track_threshold_m = 40.0f) : cross_track_threshold_m_(cross_track_threshold_m) {}
  // The most urgent reason to re-plan now, given what the last plan was made with.
  ReplanReason check(const ReplanInputs& now) const;
  // Records the inputs a plan was started with.
  void planned_with(const ReplanInputs& inputs) { planned_ = inputs; }
  float cross_track_threshold_m() const { return cross_track_threshold_m_; }

 private:
  float cross_track_threshold_m_;
  ReplanInputs planned_{};
};

}  // namespace rdv::plan
