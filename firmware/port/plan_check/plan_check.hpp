// port/plan_check/plan_check.hpp — one fixed planning problem, planned by each of the four
// algorithms, with a hash of every plan's bits: the same program runs on the host, on aarch64
// (qemu-aarch64) and on the Cortex-M7 image (qemu-system-arm -M mps2-an500), and the three must
// print the same lines (docs/vehicle.md "The Cortex-M7 image").
// Owns: the problem's data (problem_data.cpp, written by sil/bench/make_plan_check_data from
// the benchmark's instance 0: the default map, 20 obstacles, a Lamb-vortex current), its
// decoding into static world objects, the runs and the text lines. Never: allocates, reads a
// file or clock of its own (an instruction counter may be handed in), or changes the planner.
#pragma once
#include <cstddef>
#include <cstdint>

#include "firmware/plan/optimizer.hpp"

namespace rdv::plan_check {

// The problem, stored as bits so that every target decodes exactly the same floats.
struct ProblemData {
  // Map raster: run lengths of alternating land (first) and water cells, row-major.
  std::uint16_t map_rows, map_cols;
  std::uint32_t map_cell_bits;                                // float
  std::uint64_t map_origin_north_bits, map_origin_east_bits;  // double
  const std::uint16_t* map_runs;
  std::uint32_t map_run_count;
  // Current forecast (hal::CurrentForecastView): float bits, index ((k*ny + j)*nx + i).
  std::uint16_t nx, ny, nz;
  std::uint32_t spacing_xy_bits, spacing_z_bits, origin_north_bits, origin_east_bits, origin_depth_bits;
  const std::uint32_t *u_bits, *v_bits, *w_bits;
  // Obstacles: kObstacleWords words each (track id, then the float bits of position xyz,
  // velocity xyz, t0, radius, sigma0, sigma growth, sigma_v, accel psd, horizon).
  std::uint32_t obstacle_count;
  const std::uint32_t* obstacle_words;
  // plan::PlanProblem: float bits of start xyz, goal xyz, t0, Tr, eps, volume min xyz, max xyz.
  std::uint32_t problem_bits[15];
};
inline constexpr std::size_t kObstacleWords = 15;
extern const ProblemData kProblem;  // problem_data.cpp

// Budgets: the short one for the tests (a few seconds under qemu-system-arm -icount), the
// paper's full one (population 100 x 100 iterations) for the figures.
enum class Budget : std::uint8_t { Short, Full };

// Output: one NUL-terminated line per call (no newline). `instructions` returns the instructions
// retired so far (the M7 image under -icount), or is null (no count lines are printed).
struct Output {
  void (*line)(const char* text) = nullptr;
  std::uint64_t (*instructions)() = nullptr;
};

// Decodes the problem, builds the map and the current field, plans with each algorithm in turn
// and prints, per algorithm, a "plan_check" line (outcome, best cost, evaluations, plan hash);
// with a counter also "icount" lines (map init, each plan, cost evaluations). Returns false (after
// a line saying what failed) when the data or a planner call is refused.
bool run(Budget budget, const Output& out);

// FNV-1a 64 (the plan hash): over bytes, continuing from `h`.
constexpr std::uint64_t kFnvOffset = 0xcbf29ce484222325ull;
std::uint64_t fnv1a(std::uint64_t h, const void* bytes, std::size_t n);

}  // namespace rdv::plan_check
