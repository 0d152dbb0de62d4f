// sil/bench/instances.hpp — the seeded planning instances shared by the planner benchmarks
// (bench_cost, bench_plan, bench_pagmo; docs/performance-planner.md). Host-only.
// Owns: the default map's CoastMap, one CurrentField per instance made from a Lamb-vortex truth,
// the obstacle forecasts and the PlanProblem of each instance. Never: part of the firmware, or
// used by a test (these are figures, not checks).
//
// An instance, from its seed: start and rendezvous point in water (clearance >= 50 m, 2.5-4 km
// apart, depth U(20, 180) m) joined by a water path the planner's own representation can fly
// (the witness below), Tr = (shortest water path on the map grid) / V x U(1.1, 1.3),
// eps = 300 s, V = 2.5 m/s, volume = map extent x [0, 200] m; a LambVortexField (50 vortices,
// peak 1.0 m/s, seed per instance) sampled on the default forecast grid; 20 obstacles from
// ObstacleTruth placed along the leg (10 quasi-static, zero velocity; 10 moving, a small
// constant velocity), each turned into a world::ObstacleForecast.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "firmware/plan/cost.hpp"
#include "firmware/world/coast_map.hpp"
#include "firmware/world/current_field.hpp"
#include "firmware/world/obstacle_forecast.hpp"
#include "sil/maps/map_loader.hpp"
#include "sil/ocean/currents_grid.hpp"
#include "sil/ocean/currents_truth.hpp"

namespace rdv::sil::bench {

struct InstanceSpec {
  int count = 30;
  std::uint64_t base_seed = 2024;
  int obstacles_quasi_static = 10;
  int obstacles_moving = 10;
  float moving_speed_min_mps = 0.05f;  // the moving obstacles' forecast velocity ("small")
  float moving_speed_max_mps = 0.3f;
  float min_clearance_m = 50.0f;   // start and rendezvous point from the coast
  float min_distance_m = 2500.0f;  // start-rendezvous distance
  float max_distance_m = 4000.0f;
  float depth_min_m = 20.0f, depth_max_m = 180.0f;  // start and rendezvous depth
  float volume_depth_m = 200.0f;
  float speed_mps = 2.5f;
  float eps_s = 300.0f;
  float tr_factor_min = 1.1f, tr_factor_max = 1.3f;
  float path_clearance_m = 30.0f;  // the grid path that sets Tr keeps this from the coast
  // Witness that a path exists in the planner's representation: the 7-point cubic B-spline whose
  // interior control points sit on the grid path at equal arc-length steps must clear the coast
  // by the cost's margin along whole segments (RendezvousCost, still water, no obstacles);
  // otherwise the pair is redrawn. false keeps every connected pair.
  bool require_witness = true;
  int vortices = 50;
  double peak_current_mps = 1.0;
};

struct Instance {
  int index = 0;
  std::uint64_t seed = 0;
  plan::PlanProblem problem{};
  std::vector<world::ObstacleForecast> obstacles;
  VortexFieldParams current_params{};
  float straight_m = 0.0f;    // start-rendezvous distance
  float water_path_m = 0.0f;  // shortest 8-connected grid path in water (clearance >= path_clearance_m)
  Vec3f witness_m[7];         // the witness path's control points (see InstanceSpec)
  float tr_factor = 0.0f;
  int draws = 0;  // start/goal pairs drawn before one passed
};

class InstanceSet {
 public:
  // Loads the default map (sil/maps default_map_path()) into a CoastMap; false + message on failure.
  bool init(const InstanceSpec& spec, std::string& error);
  const InstanceSpec& spec() const { return spec_; }
  const world::CoastMap& coast() const { return *coast_; }
  const std::vector<Instance>& instances() const { return instances_; }

  // The instance's current truth at time t_s (Eq. 22 steps applied), sampled on the default
  // forecast grid, loaded into `out`. Returns false if init fails.
  bool load_current(const Instance& inst, double t_s, world::CurrentField& out) const;
  // The truth field itself (for the re-plan perturbation).
  LambVortexField make_field(const Instance& inst) const { return LambVortexField(inst.current_params); }

  // The cost's view of one instance with the given current field.
  plan::WorldView view(const Instance& inst, const world::CurrentField* current) const;

 private:
  // Length of the shortest grid path (+inf if none); its cell centres into `polyline` if given.
  float grid_path_m(const Vec3f& a, const Vec3f& b, std::vector<Vec3f>* polyline = nullptr) const;
  bool witness_clear(const Vec3f& a, const Vec3f& b, const std::vector<Vec3f>& polyline, Vec3f* control) const;
  Instance make(int index);

  InstanceSpec spec_{};
  maps::LoadedMap map_{};
  std::unique_ptr<world::CoastMap> coast_;
  std::vector<Instance> instances_;
};

// Wall and thread CPU time since construction. On the shared, oversubscribed host the CPU time
// (CLOCK_THREAD_CPUTIME_ID) leaves out the time the thread waited for a core, so it is the
// steadier figure; both are printed.
class Stopwatch {
 public:
  Stopwatch();
  double wall_ns() const;
  double cpu_ns() const;

 private:
  double wall0_ = 0.0, cpu0_ = 0.0;
};

double median(std::vector<double> v);
double quantile(std::vector<double> v, double q);  // linear interpolation, q in [0,1]

// A benchmark measures nothing once a call it times has failed: print what failed and why, exit 2.
void require_ok(Status s, const char* what);

}  // namespace rdv::sil::bench
