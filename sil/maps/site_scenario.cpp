// sil/maps/site_scenario.cpp — a site's scenario from its map and two lon/lat positions.
#include "sil/maps/site_scenario.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace rdv::sil::maps {
namespace {

using R = Loaded<SiteScenario>;
using Json = nlohmann::ordered_json;
constexpr double kPi = 3.14159265358979323846;

std::string fmt(const char* f, double a) {
  char b[64];
  std::snprintf(b, sizeof b, f, a);
  return b;
}

std::string lonlat(const geo::LonLat& ll) {
  return "lon " + fmt("%.6f", ll.lon_deg) + " lat " + fmt("%.6f", ll.lat_deg);
}

// Centimetres are plenty for a scenario and keep the file readable.
double cm(double v) { return std::round(v * 100.0) / 100.0; }

// The window's lon/lat bounding box, for the "outside the window" message.
std::string window_lonlat(const geo::MapGeoref& georef, double north_m, double east_m) {
  double lo_lon = 1e9, hi_lon = -1e9, lo_lat = 1e9, hi_lat = -1e9;
  const double n[4] = {0.0, 0.0, north_m, north_m}, e[4] = {0.0, east_m, east_m, 0.0};
  for (int i = 0; i < 4; ++i) {
    geo::LonLat ll;
    std::string ignored;
    if (!georef.ned_to_lonlat(n[i], e[i], ll, ignored)) return "";
    lo_lon = std::min(lo_lon, ll.lon_deg);
    hi_lon = std::max(hi_lon, ll.lon_deg);
    lo_lat = std::min(lo_lat, ll.lat_deg);
    hi_lat = std::max(hi_lat, ll.lat_deg);
  }
  return "lon " + fmt("%.6f", lo_lon) + " .. " + fmt("%.6f", hi_lon) + ", lat " + fmt("%.6f", lo_lat) + " .. " +
         fmt("%.6f", hi_lat);
}

// One position: lon/lat -> local (north, east), inside the window, in water, clear of the coast.
bool place(const char* what, const geo::LonLat& ll, const geo::MapGeoref& georef, const LoadedMap& map,
           const world::CoastMap& coast, double min_clearance_m, double& north_m, double& east_m, std::string& err) {
  const std::string where = std::string(what) + " " + lonlat(ll);
  if (!std::isfinite(ll.lon_deg) || !std::isfinite(ll.lat_deg) || std::fabs(ll.lon_deg) > 180.0 ||
      std::fabs(ll.lat_deg) > 90.0) {
    err = std::string(what) + ": not a longitude, latitude pair (lon -180..180, lat -90..90)";
    return false;
  }
  std::string why;
  if (!georef.lonlat_to_ned(ll, north_m, east_m, why)) {
    err = where + ": cannot convert it to the map's grid: " + why;
    return false;
  }
  const double size_n = map.rows * map.cell_m, size_e = map.cols * map.cell_m;
  if (!(north_m > 0.0 && north_m < size_n && east_m > 0.0 && east_m < size_e)) {
    err = where + " is outside the map window (local north " + fmt("%.1f", north_m) + " m, east " +
          fmt("%.1f", east_m) + " m; the window is 0 .. " + fmt("%g", size_n) + " m north, 0 .. " + fmt("%g", size_e) +
          " m east: " + window_lonlat(georef, size_n, size_e) + ")";
    return false;
  }
  const double clear = coast.clearance_m(static_cast<float>(north_m), static_cast<float>(east_m));
  if (clear <= 0.0) {
    err = where + " is on land (local north " + fmt("%.1f", north_m) + " m, east " + fmt("%.1f", east_m) + " m, " +
          fmt("%.0f", -clear) + " m inside the coast of " + map.pgm_path + ")";
    return false;
  }
  if (clear < min_clearance_m) {
    err = where + " is " + fmt("%.1f", clear) + " m from the coast, closer than the minimum clearance " +
          fmt("%g", min_clearance_m) + " m (--min-clearance-m; the planner's coast margin is 20 m)";
    return false;
  }
  return true;
}

// Smallest clearance along a closed polygon, sampled every half cell.
double min_clearance_along(const world::CoastMap& coast, const double n[4], const double e[4]) {
  double lo = 1e30;
  const double step = 0.5 * coast.cell_m();
  for (int s = 0; s < 4; ++s) {
    const double dn = n[(s + 1) % 4] - n[s], de = e[(s + 1) % 4] - e[s];
    const int k = std::max(1, static_cast<int>(std::ceil(std::hypot(dn, de) / step)));
    for (int i = 0; i < k; ++i) {
      const double t = static_cast<double>(i) / k;
      lo = std::min(lo, static_cast<double>(
                            coast.clearance_m(static_cast<float>(n[s] + t * dn), static_cast<float>(e[s] + t * de))));
    }
  }
  return lo;
}

// The leader's rectangle with its first corner on the rendezvous (the runner phases the pattern
// so that the leader is there at Tr): the first of four headings, at full, half or quarter size,
// that stays min_clearance_m off the coast. Same corners as sim::LeaderParams::rectangle_corners.
bool fit_leader(const SiteScenarioOptions& o, const world::CoastMap& coast, double pn, double pe, SiteScenario& s,
                std::string& err) {
  for (double scale : {1.0, 0.5, 0.25}) {
    const double len = o.leader_length_m * scale, wid = o.leader_width_m * scale;
    for (double course : {0.0, 90.0, 180.0, 270.0}) {
      const double an = std::cos(course * kPi / 180.0), ae = std::sin(course * kPi / 180.0);
      const double bn = -ae, be = an;  // to starboard of the first leg
      const double n[4] = {pn, pn + len * an, pn + len * an + wid * bn, pn + wid * bn};
      const double e[4] = {pe, pe + len * ae, pe + len * ae + wid * be, pe + wid * be};
      if (min_clearance_along(coast, n, e) >= o.min_clearance_m) {
        s.leader_course_deg = course;
        s.leader_length_m = len;
        s.leader_width_m = wid;
        return true;
      }
    }
  }
  err = "no leader pattern fits in water with its first corner on the rendezvous: " + fmt("%g", o.leader_length_m) +
        " x " + fmt("%g", o.leader_width_m) +
        " m (and half and quarter size), headings 0/90/180/270, all come closer than " + fmt("%g", o.min_clearance_m) +
        " m to the coast; give a smaller --leader-length-m / --leader-width-m or move --point";
  return false;
}

bool check_options(const SiteScenarioOptions& o, std::string& err) {
  const double v[] = {o.depth_m,
                      o.request_time_s,
                      o.tr_s,
                      o.eps_s,
                      o.duration_s,
                      o.speed_mps,
                      o.min_clearance_m,
                      o.leader_length_m,
                      o.leader_width_m,
                      o.leader_speed_mps,
                      o.loiter_radius_m};
  if (!std::all_of(std::begin(v), std::end(v), [](double x) { return std::isfinite(x); })) {
    err = "options: every number must be finite";
  } else if (!(o.depth_m >= 0.0 && o.depth_m <= 200.0)) {
    err = "--depth-m " + fmt("%g", o.depth_m) + ": expected 0 .. 200 m (the scenario's depth_max_m)";
  } else if (!(o.tr_s > 0.0) || !(o.eps_s >= 1.0 && o.eps_s <= 2047.0) || o.request_time_s < 0.0) {
    err = "--tr-s must be > 0, --eps-s 1 .. 2047 and --request-time-s >= 0";
  } else if (!(o.speed_mps >= 0.1 && o.speed_mps <= 10.0) ||
             !(o.leader_speed_mps >= 0.1 && o.leader_speed_mps <= 10.0)) {
    err = "--speed-mps and --leader-speed-mps must be 0.1 .. 10 m/s";
  } else if (!(o.leader_length_m >= 1.0) || !(o.leader_width_m >= 1.0) || !(o.loiter_radius_m >= 5.0) ||
             o.min_clearance_m < 0.0) {
    err = "the leader's pattern must be >= 1 m a side, the loiter radius >= 5 m, the clearance >= 0";
  } else if (o.link_key_hex.size() != 32 ||
             o.link_key_hex.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos) {
    err = "--link-key: must be 32 hexadecimal digits (a 128-bit key)";
  } else if (o.link_key_hex.find_first_not_of('0') == std::string::npos) {
    err = "--link-key: an all-zero key is refused by the link";
  } else if (o.duration_s != 0.0 && o.duration_s < o.request_time_s + o.tr_s) {
    err = "--duration-s " + fmt("%g", o.duration_s) + " ends before the rendezvous time " +
          fmt("%g s", o.request_time_s + o.tr_s);
  } else {
    return true;
  }
  return false;
}

// Scenario 4's ocean (scenarios/scenario4.json): the current field and the obstacle groups.
void ocean(const SiteScenarioOptions& o, Json& j) {
  j["currents"] = o.currents ? Json{{"vortices", 50}, {"peak_speed_mps", 1.0}, {"layers", 10},
                                    {"gamma", 0.01},  {"update_period_s", 4},  {"time_noise", 0.3}}
                             : Json{{"enabled", false}};
  j["obstacles"] = Json::array();
  if (!o.obstacles) return;
  j["obstacles"].push_back({{"kind", "quasi_static"},
                            {"count", 6},
                            {"radius_min_m", 15},
                            {"radius_max_m", 40},
                            {"lateral_sigma_m", 300},
                            {"depth_sigma_m", 10},
                            {"sigma0_max_m", 5},
                            {"sigma_rate_mps", 0.01}});
  j["obstacles"].push_back({{"kind", "moving"},
                            {"count", 4},
                            {"radius_min_m", 10},
                            {"radius_max_m", 25},
                            {"lateral_sigma_m", 300},
                            {"depth_sigma_m", 10},
                            {"step_min_m", 0.5},
                            {"step_max_m", 2.0}});
}

Json scenario_json(const SiteScenarioOptions& o, const LoadedMap& map, const SiteScenario& s) {
  Json j;
  j["name"] = o.name.empty() ? map.meta.name + "_site" : o.name;
  j["description"] = !o.description.empty()
                         ? o.description
                         : "Site scenario on the map " + map.meta.name + ": start " + lonlat(o.start) +
                               ", rendezvous " + lonlat(o.point) + " (made by rdv-maptool scenario).";
  j["seed"] = o.seed;
  j["duration_s"] = o.duration_s != 0.0 ? o.duration_s : o.request_time_s + o.tr_s + o.eps_s + 480.0;
  j["depth_max_m"] = 200;
  j["map"] = {{"file", o.map_file}};
  ocean(o, j);
  const double heading = std::fmod(
      std::atan2(s.point_east_m - s.start_east_m, s.point_north_m - s.start_north_m) * 180.0 / kPi + 360.0, 360.0);
  j["follower"] = {{"start", {cm(s.start_north_m), cm(s.start_east_m), o.depth_m}},
                   {"heading_deg", std::round(heading * 10.0) / 10.0},
                   {"loiter_radius_m", o.loiter_radius_m}};
  const double an = std::cos(s.leader_course_deg * kPi / 180.0), ae = std::sin(s.leader_course_deg * kPi / 180.0);
  j["leader"] = {{"centre_north_m", cm(s.point_north_m + 0.5 * s.leader_length_m * an - 0.5 * s.leader_width_m * ae)},
                 {"centre_east_m", cm(s.point_east_m + 0.5 * s.leader_length_m * ae + 0.5 * s.leader_width_m * an)},
                 {"length_m", s.leader_length_m},
                 {"width_m", s.leader_width_m},
                 {"course_deg", s.leader_course_deg},
                 {"speed_mps", o.leader_speed_mps},
                 {"depth_m", o.depth_m}};
  j["rendezvous"] = {{"request_time_s", o.request_time_s},
                     {"tr_s", o.tr_s},
                     {"eps_s", o.eps_s},
                     {"point", {cm(s.point_north_m), cm(s.point_east_m), o.depth_m}},
                     {"status_period_s", 120}};
  j["planner"] = {{"algorithm", "de"},
                  {"population", 100},
                  {"iterations", 100},
                  {"replan_iterations", 30},
                  {"control_points", 7},
                  {"samples", 64},
                  {"evaluations_per_slice", 1000}};
  j["limits"] = {{"speed_mps", o.speed_mps}};
  j["modem"] = {{"link_key", o.link_key_hex}};
  return j;
}

}  // namespace

Loaded<SiteScenario> make_site_scenario(const LoadedMap& map, const world::CoastMap& coast,
                                        const SiteScenarioOptions& o) {
  std::string err;
  if (!check_options(o, err)) return R::failure(err);
  if (!coast.ready()) return R::failure(map.pgm_path + ": the coast map is not initialised");
  geo::MapGeoref georef;
  const hal::MapView view = map.view();
  if (!georef.open(view, err)) return R::failure(map.pgm_path + ": " + err);
  SiteScenario s;
  if (!place("--start", o.start, georef, map, coast, o.min_clearance_m, s.start_north_m, s.start_east_m, err) ||
      !place("--point", o.point, georef, map, coast, o.min_clearance_m, s.point_north_m, s.point_east_m, err))
    return R::failure(err);
  s.distance_m = std::hypot(s.point_north_m - s.start_north_m, s.point_east_m - s.start_east_m);
  if (s.distance_m / o.speed_mps > o.tr_s) {
    return R::failure("--point is " + fmt("%.0f", s.distance_m) + " m from --start: at " + fmt("%g", o.speed_mps) +
                      " m/s that takes " + fmt("%.0f", s.distance_m / o.speed_mps) +
                      " s in a straight line, more than Tr = " + fmt("%g", o.tr_s) + " s (--tr-s)");
  }
  if (!fit_leader(o, coast, s.point_north_m, s.point_east_m, s, err)) return R::failure(err);
  s.json = scenario_json(o, map, s);
  return R::success(std::move(s));
}

}  // namespace rdv::sil::maps
