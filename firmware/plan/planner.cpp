#include "firmware/plan/planner.hpp"

#include <cmath>

#include "firmware/core/fmath.hpp"

namespace rdv::plan {

const char* to_string(PlanOutcome o) {
  switch (o) {
    case PlanOutcome::None: return "none";
    case PlanOutcome::Planning: return "planning";
    case PlanOutcome::Feasible: return "feasible";
    case PlanOutcome::NoFeasiblePath: return "no_feasible_path";
  }
  return "?";
}

const char* to_string(ReplanReason r) {
  switch (r) {
    case ReplanReason::None: return "none";
    case ReplanReason::CurrentUpdate: return "current_update";
    case ReplanReason::ObstacleChange: return "obstacle_change";
    case ReplanReason::NewRendezvous: return "new_rendezvous";
    case ReplanReason::PredictedViolation: return "predicted_violation";
    case ReplanReason::CrossTrack: return "cross_track";
  }
  return "?";
}

Status Planner::configure(const PlannerConfig& config) {
  if (config.evaluations_per_slice == 0 || !(config.warm_fraction >= 0.0f && config.warm_fraction <= 1.0f) ||
      !(config.warm_sigma >= 0.0f))
    return Status::InvalidArgument;
  const Status s = basis_.init(config.control_points, config.degree, config.samples);
  if (s != Status::Ok) return s;
  if (config.control_points < 3) return Status::InvalidArgument;
  config_ = config;
  config_.optimizer.dims = static_cast<std::uint16_t>(3 * (config.control_points - 2));
  if (config_.optimizer.population > cap::kMaxPopulation || config_.optimizer.population < 4) return Status::OutOfRange;
  configured_ = true;
  current_ = Plan{};
  candidate_ = Plan{};
  outcome_ = PlanOutcome::None;
  episode_ = 0;  // episode seeds restart: a reconfigured planner repeats itself exactly
  rejected_ = 0;
  return Status::Ok;
}

// The flown path shifted to the new start (Fig. 3: "use the solution at hand as the initial
// guess"): the part of the current path still ahead of the point nearest to `start`, resampled
// by arc length at the interior control points' fractions i/(n-1).
void Planner::shift_current_to(const Vec3f& start, Vec3f* control_out) const {
  const std::uint8_t n = basis_.control_points();
  const std::uint16_t s = basis_.samples();
  Vec3f p[cap::kMaxSamples];
  basis_.evaluate(current_.control_m, p);
  std::uint16_t nearest = 0;
  float best = 1e30f;
  for (std::uint16_t k = 0; k < s; ++k) {
    const float d = (p[k] - start).squaredNorm();
    if (d < best) {
      best = d;
      nearest = k;
    }
  }
  // Polyline start -> p[nearest+1] -> ... -> p[s-1]; cumulative arc length.
  Vec3f poly[cap::kMaxSamples + 1];
  float arc[cap::kMaxSamples + 1];
  std::uint16_t m = 0;
  poly[m] = start;
  arc[m++] = 0.0f;
  for (std::uint16_t k = static_cast<std::uint16_t>(nearest + 1); k < s; ++k) {
    poly[m] = p[k];
    arc[m] = arc[m - 1] + (poly[m] - poly[m - 1]).norm();
    ++m;
  }
  const float total = arc[m - 1];
  control_out[0] = start;
  control_out[n - 1] = p[s - 1];
  std::uint16_t seg = 0;
  for (std::uint8_t i = 1; i + 1 < n; ++i) {
    const float want = total * static_cast<float>(i) / static_cast<float>(n - 1);
    while (seg + 2 < m && arc[seg + 1] < want) ++seg;
    if (m < 2) {
      control_out[i] = start;
      continue;
    }
    const float l = arc[seg + 1] - arc[seg];
    const float f = l > 0.0f ? (want - arc[seg]) / l : 0.0f;
    control_out[i] = poly[seg] + (f < 0.0f ? 0.0f : (f > 1.0f ? 1.0f : f)) * (poly[seg + 1] - poly[seg]);
  }
}

Status Planner::begin(const PlanProblem& problem, const WorldView& world, bool warm, std::uint16_t iterations) {
  if (!configured_) return Status::NotReady;
  Status s = cost_.configure(basis_, problem, config_.limits, config_.weights, world);
  if (s != Status::Ok) return s;
  problem_ = problem;
  ++episode_;
  OptimizerSettings settings = config_.optimizer;
  settings.dims = cost_.dims();
  settings.seed = splitmix64(config_.optimizer.seed ^ splitmix64(episode_));
  if (iterations != 0) settings.iterations = iterations;
  rng_ = derive_rng(config_.optimizer.seed, 0x9000u + episode_);
  std::uint16_t warm_count = 0;
  warm_started_ = false;
  if (warm && current_.valid) {
    Vec3f shifted[cap::kMaxControlPoints];
    shift_current_to(problem.start_m, shifted);
    const std::uint16_t dims = settings.dims;
    cost_.normalise(shifted, warm_);
    warm_count = static_cast<std::uint16_t>(config_.warm_fraction * static_cast<float>(settings.population));
    if (warm_count < 1) warm_count = 1;
    for (std::uint16_t j = 1; j < warm_count; ++j) {
      for (std::uint16_t d = 0; d < dims; ++d) {
        float v = warm_[d] + config_.warm_sigma * static_cast<float>(rng_.normal());
        v = v < 0.0f ? 0.0f : (v > 1.0f ? 1.0f : v);
        warm_[j * dims + d] = v;
      }
    }
    warm_started_ = true;
  }
  s = optimizer_.start(settings, cost_, warm_count > 0 ? warm_ : nullptr, warm_count);
  if (s != Status::Ok) return s;
  outcome_ = PlanOutcome::Planning;
  return Status::Ok;
}

std::uint32_t Planner::slice() {
  if (outcome_ != PlanOutcome::Planning) return 0;
  const std::uint32_t done = optimizer_.step(config_.evaluations_per_slice);
  if (optimizer_.finished()) finish();
  return done;
}

void Planner::finish() {
  candidate_ = Plan{};
  candidate_.control_count = basis_.control_points();
  cost_.control_points(optimizer_.best(), candidate_.control_m);
  candidate_.t0_s = problem_.t0_s;
  candidate_.problem = problem_;
  candidate_.breakdown = cost_.evaluate_detailed(optimizer_.best(), nullptr);
  candidate_.evaluations = optimizer_.evaluations();
  candidate_.first_feasible_evaluation = optimizer_.first_feasible_evaluation();
  candidate_.episode = episode_;
  candidate_.warm_started = warm_started_;
  candidate_.valid = candidate_.breakdown.feasible;
  // Fig. 3: follow the new path only if it satisfies the optimality conditions; otherwise keep
  // following the previous one.
  if (candidate_.valid) {
    current_ = candidate_;
    outcome_ = PlanOutcome::Feasible;
  } else {
    ++rejected_;
    outcome_ = PlanOutcome::NoFeasiblePath;
  }
}

Status Planner::accept_candidate_for_safety() {
  if (!configured_ || planning()) return Status::NotReady;
  const CostBreakdown& b = candidate_.breakdown;
  if (candidate_.control_count == 0 || candidate_.episode != episode_) return Status::Empty;
  if (!std::isfinite(b.total) || b.collision > 0.0f || b.surge > 0.0f || b.sway > 0.0f || b.pitch > 0.0f ||
      b.yaw_rate > 0.0f || b.unflyable_segments > 0)
    return Status::Infeasible;
  current_ = candidate_;
  current_.valid = true;
  return Status::Ok;
}

Result<CostBreakdown> Planner::check_current(float now_s, const WorldView& world) {
  if (!configured_) return Status::NotReady;
  if (!current_.valid) return Status::Empty;
  if (planning()) return Status::NotReady;  // the cost object belongs to the running episode
  if (!std::isfinite(now_s)) return Status::NotFinite;
  PlanProblem p = current_.problem;
  p.check_from_s = now_s - current_.t0_s;
  const Status s = cost_.configure(basis_, p, config_.limits, config_.weights, world);
  if (s != Status::Ok) return s;
  return cost_.evaluate_controls(current_.control_m, nullptr);
}

Result<CostBreakdown> Planner::sample_current(const WorldView& world, TrajectoryHistory& out) {
  if (!current_.valid) return Status::Empty;
  if (planning()) return Status::NotReady;  // the cost object belongs to the running episode
  const Status s = cost_.configure(basis_, current_.problem, config_.limits, config_.weights, world);
  if (s != Status::Ok) return s;
  return cost_.evaluate_controls(current_.control_m, &out);
}

ReplanReason ReplanMonitor::check(const ReplanInputs& now) const {
  if (now.rendezvous_version != planned_.rendezvous_version) return ReplanReason::NewRendezvous;
  if (!now.path_feasible) return ReplanReason::PredictedViolation;
  if (now.obstacle_version != planned_.obstacle_version) return ReplanReason::ObstacleChange;
  if (now.cross_track_m > cross_track_threshold_m_) return ReplanReason::CrossTrack;
  if (now.current_version != planned_.current_version) return ReplanReason::CurrentUpdate;
  return ReplanReason::None;
}

}  // namespace rdv::plan
