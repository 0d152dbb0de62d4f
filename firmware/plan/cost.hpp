// plan/cost.hpp — the rendezvous cost of one candidate path (paper Eq. 3-14 as docs/model.md fixes
// them): B-spline samples -> crab-angle kinematics in the current -> segment times, tf and the
// states u, v, w, theta, psi, r -> every term of Eq. 14 with its weight, clearance to the coast
// along whole segments and to each obstacle where it will be when the vehicle gets there.
// Owns: the mapping from the optimizer's normalised vector to control points, and the cost.
// Never: allocates, reads the clock or sensors (the world is read-only here), or changes the
// world model.
#pragma once
#include <cstddef>
#include <cstdint>

#include "firmware/core/capacity.hpp"
#include "firmware/core/math.hpp"
#include "firmware/core/simd.hpp"
#include "firmware/core/status.hpp"
#include "firmware/plan/bspline.hpp"
#include "firmware/plan/optimizer.hpp"
#include "firmware/world/coast_map.hpp"
#include "firmware/world/current_field.hpp"
#include "firmware/world/obstacle_forecast.hpp"

namespace rdv::plan {

// Vehicle limits (Eq. 11) and speed (paper Sec. 2: constant water-referenced speed).
struct VehicleLimits {
  float speed_mps = 2.5f;           // V, through the water
  float u_max_mps = 3.5f;           // surge
  float v_max_mps = 1.0f;           // sway
  float theta_max_rad = 0.349066f;  // 20 deg pitch
  float r_max_radps = 0.261799f;    // 15 deg/s yaw rate
  float depth_min_m = 0.0f;         // operating volume, z down
  float depth_max_m = 1000.0f;
};

// Eq. 14 weights b1..b7 and the clearance scale.
struct CostWeights {
  float b_surge = 1e3f, b_sway = 1e3f, b_pitch = 1e3f, b_yaw_rate = 1e3f;
  float b_time_window = 1e3f, b_collision = 1e4f, b_terminal = 1e3f;
  float coast_margin_m = 20.0f;     // safety margin to the coast (the Eq. 14 threshold)
  float obstacle_margin_m = 5.0f;   // added to each obstacle's 2-sigma boundary
  float terminal_scale_m = 100.0f;  // normaliser of the terminal term
};

enum class SearchBounds : std::uint8_t {
  Volume,    // default: every interior control point anywhere in the operating volume
  Corridor,  // paper Eq. 24: point i between the i-th and (i+1)-th points of the start-goal split
};

// One planning problem: from X0 at mission time t0 to Xf, arriving after Tr (+- eps) seconds.
struct PlanProblem {
  Vec3f start_m = Vec3f::Zero();  // X0 (NED)
  Vec3f goal_m = Vec3f::Zero();   // Xf (NED)
  float t0_s = 0.0f;              // mission time at X0 (obstacles are predicted from it)
  float time_to_go_s = 1800.0f;   // Tr: the wanted tf
  float eps_s = 300.0f;           // Eq. 12 threshold
  SearchBounds bounds = SearchBounds::Volume;
  Vec3f volume_min_m = Vec3f::Zero();  // search volume (Volume bounds)
  Vec3f volume_max_m = Vec3f(3500.0f, 3500.0f, 1000.0f);
  // Clearance (coast, obstacles, depth) is not checked on segments that end before this time
  // since X0: re-checking a path being flown looks only at the part still ahead.
  float check_from_s = 0.0f;
};

// The terms of Eq. 14 before weighting, and what the optimizer and the mission need.
struct CostBreakdown {
  float total = 0.0f;
  float time = 0.0f;   // (tf - Tr)^2 / Tr^2
  float surge = 0.0f;  // mean over segments of max(0, |u| - u_max)^2 / u_max^2
  float sway = 0.0f;
  float pitch = 0.0f;
  float yaw_rate = 0.0f;     // normalised by r_max (docs/model.md: the paper's theta_max is a typo)
  float time_window = 0.0f;  // max(0, |tf - Tr| - eps)^2 / eps^2
  float collision = 0.0f;    // sum of min(0, d)^2 / margin^2 (coast, obstacles, depth limits)
  float terminal = 0.0f;     // |X(end) - Xf|^2 / scale^2
  float violation = 0.0f;    // sum of the unweighted constraint terms (0 = all constraints met)
  float tf_s = 0.0f;
  float length_m = 0.0f;
  float min_coast_clearance_m = 0.0f;     // minimum over samples (before the margin)
  float min_obstacle_clearance_m = 0.0f;  // to the 2-sigma boundary, minimum over segments
  std::uint16_t unflyable_segments = 0;   // current too strong to make good the course
  bool feasible = false;                  // violation == 0 and |tf - Tr| < eps (Eq. 12)
};

// State histories at every sample, for plots and guidance (Fig. 18).
struct TrajectoryHistory {
  std::uint16_t samples = 0;
  float t_s[cap::kMaxSamples] = {};  // time since X0 at each sample
  Vec3f position_m[cap::kMaxSamples];
  float u_mps[cap::kMaxSamples] = {};  // body-frame ground velocity, per segment (last repeated)
  float v_mps[cap::kMaxSamples] = {};
  float w_mps[cap::kMaxSamples] = {};
  float theta_rad[cap::kMaxSamples] = {};
  float psi_rad[cap::kMaxSamples] = {};  // heading (crab angle included)
  float r_radps[cap::kMaxSamples] = {};
  float ground_speed_mps[cap::kMaxSamples] = {};
  Vec3f current_mps[cap::kMaxSamples];
};

// The world as the cost sees it. Any pointer may be null: no coast (open water), still water,
// no obstacles.
struct WorldView {
  const world::CoastMap* coast = nullptr;
  const world::CurrentField* current = nullptr;
  const world::ObstacleForecast* obstacles = nullptr;
  std::size_t obstacle_count = 0;
};

class RendezvousCost final : public CostFunction {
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
  inline float fly_segment(Sums& sum, const Vec3f& d, float len2, bool detail, SegmentState& st) const;
  inline void yaw_rate(Sums& sum, float cos_psi, float sin_psi, float dt, bool detail, SegmentState& st) const;
  inline void kinematics_pass(Scratch& s, Sums& sum, TrajectoryHistory* history) const;
  inline void kinematics_lanes(Scratch& s, Sums& sum) const;  // the same, four segments per step
  struct SegmentLanes;
  inline void segment_lanes(const Scratch& s, std::uint16_t k0, SegmentLanes& g) const;
  inline void group_in_order(Scratch& s, Sums& sum, std::uint16_t k0, const SegmentLanes& g) const;
  inline void group_sums(Scratch& s, Sums& sum, std::uint16_t k0, int lanes, const SegmentLanes& g) const;
  template <bool kDetail>
  inline void coast_depth_pass(Scratch& s, Sums& sum) const;
  static inline void pad_samples(Scratch& s);
  struct ObstacleLanes;  // one obstacle's forecast parameters, each in all four lanes
  static inline void centre4(const ObstacleLanes& ob, simd::F4 t, simd::F4* c);
  inline void build_chunks(Scratch& s, PathChunks& ch) const;
  template <bool kDetail>
  inline void chunk_segments(const Scratch& s, Sums& sum, const world::ObstacleForecast& ob, const ObstacleLanes& ol,
                             std::uint16_t k0, std::uint16_t k1, float boundary_tb, bool monotone) const;
  template <bool kDetail>
  inline void obstacle_terms(const Scratch& s, Sums& sum, const PathChunks& ch,
                             const world::ObstacleForecast& ob) const;
  template <bool kDetail>
  inline void obstacle_pass(Scratch& s, Sums& sum) const;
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

}  // namespace rdv::plan
