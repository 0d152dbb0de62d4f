// sil/run/scenario_check.hpp — the load-time check of a scenario against the world it describes
// (docs/scenarios.md, "What a scenario must be to fly"): a scenario that cannot be flown is
// refused when it is read, naming the field, instead of running into a collision or a cancel
// that only says the file was wrong. load_scenario calls it after the strict reader.
// Rules (each a ScenarioError "<field>: <reason>"):
// - times: Tr (tr_s, and new_tr_s of a moved rendezvous) after its request; duration_s lasts
//   until the last arrival window closes (request + Tr + eps); eps > 0 is the reader's range;
// - the follower's start inside the map and the volume (depth 0 .. depth_max_m), in water and
//   at least the planner's coast margin (planner.weights.coast_margin_m, the firmware's
//   plan::CostWeights default) from the coast and the map's edge: no path from it is feasible;
// - the leader's rectangle inside the map and in water all along (CoastMap's Lipschitz test);
// - a moved rendezvous point inside the volume and at least the firmware's point_clearance_m
//   from land; the first point is a firmware test (point_on_land, point_outside_volume): it is
//   only warned about;
// - every obstacle group placeable clear of the start and the point (the run's own placement,
//   at the scenario's seed; campaigns check every run's seed with check_obstacle_seeds).
// Distances come from the map's own signed distance field (world::CoastMap), so the rules hold
// for any coastline, cell size and map size.
// Owns: these rules and their messages. Never: runs a mission, changes the scenario, prints, or
// builds the world another way than sil/run/world.hpp does (it calls the same functions).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "sil/run/scenario.hpp"

namespace rdv::sil::run {

// Throws ScenarioError for the first rule `s` breaks; appends "<file>: <field>: <warning>" for
// what runs but the firmware must refuse. Returns the first request's rendezvous point (given,
// or where the leader is at Tr).
std::array<double, 3> check_world(const Scenario& s, std::vector<std::string>& warnings);

// The obstacle placement of `s` re-seeded with each of `seeds` (a campaign's run seeds). Returns
// false with "<file>: obstacles[i]: <reason> (run seed N)" at the first seed that fails.
bool check_obstacle_seeds(const Scenario& s, const std::vector<std::uint64_t>& seeds, std::string& error);

}  // namespace rdv::sil::run
