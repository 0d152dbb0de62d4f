// sil/sim/truth.hpp — how the simulated vehicles and sensors see the truth ocean: two small
// callbacks/values the SIL fills from whatever truth model it runs (sil/ocean/), so sil/sim/
// depends on no truth implementation. Also the documented random stream ids of every sensor.
// Host-only. Never: hold truth state of its own, or draw a random number outside rdv::Pcg32.
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>

namespace rdv::sil::sim {

// Frame: local NED of the map, metres (north, east, depth positive down), seconds.

// True water velocity (north, east, down) in m/s at a position and time.
using CurrentFn = std::function<Eigen::Vector3d(double north_m, double east_m, double depth_m, double t_s)>;

// One true obstacle as the sonar sees it on a ping: a sphere. `id` is for logs and tests only
// (a real sonar does not know it). Named apart from rdv::sil::TruthObstacle (sil/ocean/), which
// the SIL converts into this.
struct TruthObstacle {
  int id = 0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // centre, NED
  double radius_m = 0.0;
};

// The true kinematic state of a vehicle at one instant, as sensors need it.
struct VehiclePose {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();           // north, east, depth (down)
  double heading_rad = 0.0;                                       // yaw, 0 = north, positive towards east
  double pitch_rad = 0.0;                                         // positive nose up
  double water_speed_mps = 0.0;                                   // surge through the water
  Eigen::Vector3d ground_velocity_mps = Eigen::Vector3d::Zero();  // NED, over ground
};

// Random streams: every generator is rdv::derive_rng(scenario_seed, stream id). One stream per
// sensor instance (add the instance index for a second sensor of a kind) and one per modem
// direction, so adding draws to one sensor never shifts the numbers another one sees.
namespace stream {
inline constexpr std::uint64_t kSonar = 0x534F4E4152000000ULL;                // "SONAR"
inline constexpr std::uint64_t kHadcp = 0x4841444350000000ULL;                // "HADCP"
inline constexpr std::uint64_t kNavigation = 0x4E41560000000000ULL;           // "NAV"
inline constexpr std::uint64_t kModemLeaderToFollower = 0x4D4F44454D4C46ULL;  // "MODEMLF"
inline constexpr std::uint64_t kModemFollowerToLeader = 0x4D4F44454D464CULL;  // "MODEMFL"
}  // namespace stream

}  // namespace rdv::sil::sim
