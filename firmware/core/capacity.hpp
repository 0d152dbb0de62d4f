// core/capacity.hpp — every compile-time capacity of the firmware, each with its reason.
// Owns: the numbers that size static storage. Never: run-time configuration (that comes from
// MissionData); a value here is the largest the firmware can hold, the mission may use less.
#pragma once
#include <cstddef>

#include "hal/limits.hpp"

namespace rdv::cap {

// --- scheduler -------------------------------------------------------------------------------
// The vehicle app has ~10 periodic tasks (navigation ... telemetry); 16 leaves room to grow.
inline constexpr std::size_t kMaxTasks = 16;

// --- world: map ------------------------------------------------------------------------------
// The paper's raster: 350 x 350 cells (3.5 km at 10 m, or 35 km at 100 m per cell).
inline constexpr std::size_t kMapMaxCells = std::size_t{350} * 350;
// Longest raster side accepted (a narrow corridor map may be long and thin).
inline constexpr std::size_t kMapMaxSide = 1024;
// Distance-field nodes: the raster plus a one-cell land ring around it (outside is land), so
// (rows+2)*(cols+2) = rows*cols + 2*(rows+cols) + 4 <= kMapMaxCells + 4*kMapMaxSide + 4.
inline constexpr std::size_t kMapMaxFieldNodes = kMapMaxCells + 4 * kMapMaxSide + 4;

// --- world: currents -------------------------------------------------------------------------
// Horizontal nodes per axis of the current estimate: 100 m spacing over the paper's 3.5 km takes
// 36; 71 gives 500 m over a 35 km chart (the receding horizon's long missions, issue 15; 1 km at
// 36 is coarser than the vortices: docs/planner.md "Receding horizon", the spacing measured).
// 71 x 71 x 11 nodes x 12 bytes = 665 KB of RAM.
inline constexpr std::size_t kCurrentMaxNodesXY = 71;
// Depth nodes: the paper's 10 layers over 1000 m, i.e. 11 node planes.
inline constexpr std::size_t kCurrentMaxLayers = 11;

// --- world: obstacles ------------------------------------------------------------------------
// Tracks held at once: scenario 4 has ~20 obstacles; false contacts need spare tracks.
inline constexpr std::size_t kMaxTracks = 32;
// Sonar contacts per ping, as the driver contract allows.
inline constexpr std::size_t kMaxContactsPerScan = hal::kSonarMaxContacts;

// --- planner ---------------------------------------------------------------------------------
// B-spline control points: the paper uses 7 (start, 5 free, rendezvous); the planner adds one per
// turn of the route front-end's route (PlannerConfig::max_control_points, default 12), and 16
// leaves room for winding water and experiments (docs/planner.md "Using the route": memory).
inline constexpr std::size_t kMaxControlPoints = 16;
// Decision variables: three coordinates of each free (interior) control point.
inline constexpr std::size_t kMaxDims = 3 * (kMaxControlPoints - 2);
// Path samples: default 64; the benchmark also runs 128.
inline constexpr std::size_t kMaxSamples = 128;
// Population: the paper's 100 particles / habitats / fireflies / vectors.
inline constexpr std::size_t kMaxPopulation = 100;
// Per-iteration convergence records kept per plan (paper: 100 iterations; Fig. 10/12/14/17).
inline constexpr std::size_t kMaxIterationRecords = 256;

// --- mission ---------------------------------------------------------------------------------
// Messages the mission queues for the leader, drained by the modem task: a tick queues at most
// two (a proceed for an accepted new rendezvous, then a failsafe cancel), and with both tasks at
// 5 Hz at most two ticks fall between modem task runs. Full: the oldest is dropped.
inline constexpr std::size_t kMissionOutbox = 4;
// Mission events waiting for the log, drained by the app right after each tick: a tick emits at
// most 8 (request received, rejected and its cancel; modem silence; a re-plan's outcome, proceed,
// failsafe and its cancel), so 32 is four ticks' worth. Full: the oldest is dropped and counted
// (Mission::events_dropped).
inline constexpr std::size_t kMissionEvents = 32;

// --- comms -----------------------------------------------------------------------------------
inline constexpr std::size_t kModemFrameBytes = hal::kModemFrameBytes;
// Frames waiting in the link layer: one request in flight plus replies and acknowledgements.
inline constexpr std::size_t kModemRxQueue = 8;
inline constexpr std::size_t kModemTxQueue = 4;
// Acknowledgements wait apart from data, so a data queue full of unacknowledged frames can never
// block the ack that would let the peer drain its own queue (two-sided deadlock).
inline constexpr std::size_t kModemAckQueue = 4;
// Peers whose counters the link tracks (leader, follower, a spare vehicle, a topside gateway).
inline constexpr std::size_t kMaxLinkPeers = 4;

// --- planner: route front-end (plan/route.hpp) -----------------------------------------------
// Route grid nodes, one per block of b x b map cells. 32768 gives b = 2 on every raster within
// kMapMaxCells (350 x 350 -> 175 x 175 = 30625 nodes; the longest corridor, 1024 x 119, ->
// 512 x 60 = 30720), so the route resolves passages to two cells; a node index fits 16 bits
// (heap and heap positions). At 12 bytes per node the search holds 384 KB of RAM; b = 1 on the
// paper's raster (122500 nodes, 32-bit indices, 16 bytes each) would need 1.9 MB of the 2 MiB.
inline constexpr std::size_t kRouteMaxNodes = 32768;
// Largest block side: a representative cell's offset in its block is packed in 4 + 4 bits with
// 0xff meaning "no node". A node budget below ceil(rows/15) * ceil(cols/15) (576 on a 350 x 350
// raster) is refused for that map.
inline constexpr std::size_t kRouteMaxBlock = 15;
// Vertices of a traced route after line-of-sight shortcutting (about one per turn, plus the ends,
// and one per 128 grid edges of a straight run): 7 to 13 for the shipped maps' far-apart pairs
// (docs/planner.md); 256 leaves a wide margin for winding water.
inline constexpr std::size_t kRouteMaxVertices = 256;

}  // namespace rdv::cap
