// sil/bench/cost_reference.hpp — the scalar reference of the rendezvous cost: a frozen copy of
// firmware/plan/cost.{hpp,cpp}, of the B-spline evaluation and of the world lookups it calls
// (BSplineBasis::evaluate, CurrentField::sample, CoastMap::clearance_m) as they were before issue 12 made them fast (main at 50ae4b4).
// Owns: nothing the vehicle runs. It exists so that benchmarks (bench_cost: the same-run ratio
// fast / reference and --dump-reference) and tests (tests/plan_cost, test_cost_reference) can
// prove that the fast cost gives the same bits as this one on every target the tests run on
// (host, aarch64 under qemu). Firmware-only dependencies, so the cross presets compile it too.
// Never: part of the firmware image, changed to follow the fast cost (it is the fixed point), or
// used by the planner.
#pragma once
#include <cstddef>
#include <cstdint>

#include "firmware/plan/cost.hpp"

namespace rdv::sil::bench {

using plan::BSplineBasis;
using plan::CostBreakdown;
using plan::CostWeights;
using plan::PlanProblem;
using plan::TrajectoryHistory;
using plan::VehicleLimits;
using plan::WorldView;

// BSplineBasis::evaluate as it was.
void reference_bspline(const BSplineBasis& basis, const Vec3f* control, Vec3f* positions);
// The world lookups as they were (the same arithmetic, read through the grids' accessors).
Vec3f reference_current_sample(const world::CurrentField& field, float north_m, float east_m, float depth_m);
float reference_coast_clearance_m(const world::CoastMap& coast, float north_m, float east_m);

class ReferenceCost final : public plan::CostFunction {
 public:
  Status configure(const BSplineBasis& basis, const PlanProblem& problem, const VehicleLimits& limits,
                   const CostWeights& weights, const WorldView& world);
  std::uint16_t dims() const { return dims_; }

  // CostFunction: J of Eq. 14 for x in [0,1]^dims; violation >= 0.
  float evaluate(const float* x, std::uint16_t dims, float& violation) override;
  // The same evaluation, with every term, and optionally the state histories.
  CostBreakdown evaluate_detailed(const float* x, TrajectoryHistory* history = nullptr);
  // The same for a path given by its control points in metres (n = basis().control_points()),
  // e.g. the path being flown: no round trip through the normalised bounds.
  CostBreakdown evaluate_controls(const Vec3f* control_m, TrajectoryHistory* history = nullptr);
  // Control points (metres) of x: first = X0, last = Xf.
  void control_points(const float* x, Vec3f* out) const;
  // The inverse map (clamped to [0,1]): used to warm-start from a previous plan in metres.
  void normalise(const Vec3f* control_points, float* x_out) const;
  const PlanProblem& problem() const { return problem_; }
  const VehicleLimits& limits() const { return limits_; }
  const BSplineBasis& basis() const { return *basis_; }

  std::uint64_t evaluations() const { return evaluations_; }

 private:
  // kDetail = false is evaluate()'s path: only total and violation are used, so work that can
  // only change the other breakdown fields (the minimum obstacle clearance) is skipped. Both
  // paths give the same total and violation bits (docs/performance-planner.md).
  template <bool kDetail>
  CostBreakdown run(const float* x, TrajectoryHistory* history);
  template <bool kDetail>
  CostBreakdown run_controls(const Vec3f* ctrl, TrajectoryHistory* history);
  float coast_segment_violation(const Vec3f& a, const Vec3f& b, float da, float db, int depth) const;

  // run_controls in passes, in this order (defined and inlined in cost.cpp; docs/planner.md
  // "Cost"): kinematics (Eq. 3-8 and the state bounds), coast and depth clearance, obstacles (both
  // the 7th term of Eq. 14), assembly of Eq. 14 and the optional history.
  struct Scratch;       // samples, times and coast clearances of one evaluation
  struct Sums;          // its running sums (the terms before assembly)
  struct SegmentState;  // one segment's u, v, w, theta, psi, r, ground speed and current
  struct PathChunks;    // the path's chunk boxes and time windows for the obstacle culling
  inline float fly_segment(const Scratch& s, Sums& sum, std::uint16_t k, const Vec3f& d, float len2, bool detail,
                           SegmentState& st) const;
  inline void kinematics_pass(Scratch& s, Sums& sum, TrajectoryHistory* history) const;
  inline void coast_depth_pass(Scratch& s, Sums& sum) const;
  inline void build_chunks(const Scratch& s, PathChunks& ch) const;
  template <bool kDetail>
  inline void chunk_segments(const Scratch& s, Sums& sum, const world::ObstacleForecast& ob, std::uint16_t k0,
                             std::uint16_t k1, float boundary_tb, bool monotone) const;
  template <bool kDetail>
  inline void obstacle_terms(const Scratch& s, Sums& sum, const PathChunks& ch,
                             const world::ObstacleForecast& ob) const;
  template <bool kDetail>
  inline void obstacle_pass(const Scratch& s, Sums& sum) const;
  inline CostBreakdown assemble(const Scratch& s, const Sums& sum) const;
  static inline void finish_history(const Scratch& s, TrajectoryHistory& history);

  const BSplineBasis* basis_ = nullptr;
  PlanProblem problem_{};
  VehicleLimits limits_{};
  CostWeights weights_{};
  WorldView world_{};
  std::uint16_t dims_ = 0;
  float lo_[cap::kMaxDims] = {};
  float span_[cap::kMaxDims] = {};
  std::uint64_t evaluations_ = 0;
  // Per-configure constants of the evaluation (hoisted out of the hot loop).
  float speed2_ = 0.0f;  // V^2
  float tan_theta_max_ = 0.0f;
  float inv_margin2_ = 0.0f;
};

}  // namespace rdv::sil::bench
