// sil/maps/site_scenario.hpp — `rdv-maptool scenario`: a scenario file (docs/scenarios.md) for a
// site, from its map and the start and rendezvous positions in WGS84 lon/lat. Host-only.
// Owns: the lon/lat -> local conversion of the two positions (PROJ through sil/geo), the checks
// that they lie in the window and in water, and the placing of the leader's pattern around the
// rendezvous. Never: throws, prints or writes files; every refusal names the position and why.
#pragma once
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "firmware/world/coast_map.hpp"
#include "sil/geo/georef.hpp"
#include "sil/maps/map_loader.hpp"

namespace rdv::sil::maps {

struct SiteScenarioOptions {
  std::string map_file;  // written as "map.file" (relative to the scenario's folder, or absolute)
  geo::LonLat start;     // the follower's start
  geo::LonLat point;     // the rendezvous point
  std::string name;
  std::string description;  // empty: a sentence naming the map and the two positions
  std::uint64_t seed = 1;
  double depth_m = 30.0;          // of the start, the rendezvous and the leader
  double request_time_s = 20.0;   // the leader's first broadcast
  double tr_s = 1800.0;           // Tr, counted from the first broadcast
  double eps_s = 300.0;           // the arrival window (Eq. 12)
  double duration_s = 0.0;        // 0: request + Tr + eps + 480 s (scenario 4's 2600 s)
  double speed_mps = 2.5;         // the follower's speed V (limits.speed_mps)
  double min_clearance_m = 20.0;  // positions and the leader's pattern: at least this far from land
  double leader_length_m = 400.0;
  double leader_width_m = 200.0;
  double leader_speed_mps = 1.5;
  double loiter_radius_m = 120.0;
  bool currents = true;      // scenario 4's Lamb vortex field, else none
  bool obstacles = true;     // scenario 4's quasi-static and moving groups, else none
  std::string link_key_hex;  // 32 hex digits: the link's pre-shared key (the CLI draws a fresh one)
};

struct SiteScenario {
  nlohmann::ordered_json json;  // the scenario, fields in the order of scenarios/scenario4.json
  double start_north_m = 0.0, start_east_m = 0.0;
  double point_north_m = 0.0, point_east_m = 0.0;
  double distance_m = 0.0;  // start to rendezvous, straight
  double leader_course_deg = 0.0, leader_length_m = 0.0, leader_width_m = 0.0;
};

// Converts and checks the positions on `coast` (the firmware's field of `map`, already
// initialised) and builds the scenario. Refused: a map without geo-reference, a position outside
// the window, on land or closer to it than min_clearance_m, a rendezvous too far to reach by Tr
// at speed_mps, no leader pattern (full, half or quarter size, any of four headings) clear of the
// coast, a malformed link key or option.
Loaded<SiteScenario> make_site_scenario(const LoadedMap& map, const world::CoastMap& coast,
                                        const SiteScenarioOptions& options);

}  // namespace rdv::sil::maps
