// rdv-maptool scenario (sil/maps/site_scenario): lon/lat positions on a shipped map become a
// scenario the strict reader takes, with the positions where PROJ puts them and the leader's
// pattern starting on the rendezvous; positions on land, outside the window, too close to the
// coast or too far apart are refused with the position named.
#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "firmware/world/coast_map.hpp"
#include "sil/geo/georef.hpp"
#include "sil/maps/map_loader.hpp"
#include "sil/maps/site_scenario.hpp"
#include "sil/run/scenario.hpp"
#include "sil/sim/vehicles.hpp"

#include <CppUTest/TestHarness.h>

namespace maps = rdv::sil::maps;
namespace geo = rdv::sil::geo;

namespace {

rdv::world::CoastMap g_coast;  // ~620 KB: static, never on the stack
const std::string kData = std::string(RDV_SOURCE_DIR) + "/sil/data";
const std::string kKey = "00112233445566778899aabbccddeeff";

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

struct Site {
  maps::LoadedMap map;
  geo::MapGeoref georef;
};

// The Reevesby map, its coast field and geo-reference.
void open_site(Site& s) {
  auto m = maps::load_map(kData + "/maps/sa_sjb_reevesby.pgm");
  if (!m.ok()) FAIL(m.error().c_str());
  s.map = std::move(m.value());
  CHECK(g_coast.init(s.map.view()) == rdv::Status::Ok);
  std::string err;
  if (!s.georef.open(s.map.view(), err)) FAIL(err.c_str());
}

geo::LonLat lonlat_of(const Site& s, double north_m, double east_m) {
  geo::LonLat ll;
  std::string err;
  if (!s.georef.ned_to_lonlat(north_m, east_m, ll, err)) FAIL(err.c_str());
  return ll;
}

// The first cell centre, scanning from (row0, col0) in steps, whose clearance is in [lo, hi].
bool find_cell(double lo, double hi, int row0, int col0, double& north_m, double& east_m) {
  for (int r = row0; r < g_coast.rows(); r += 7)
    for (int c = col0; c < g_coast.cols(); c += 7) {
      const float d = g_coast.cell_clearance_m(static_cast<std::uint16_t>(r), static_cast<std::uint16_t>(c));
      if (d >= lo && d <= hi) {
        north_m = g_coast.cell_north_m(static_cast<std::uint16_t>(r));
        east_m = g_coast.cell_east_m(static_cast<std::uint16_t>(c));
        return true;
      }
    }
  return false;
}

maps::SiteScenarioOptions options(const geo::LonLat& start, const geo::LonLat& point) {
  maps::SiteScenarioOptions o;
  o.map_file = "sil/data/maps/sa_sjb_reevesby.pgm";
  o.start = start;
  o.point = point;
  o.name = "reevesby_site";
  o.link_key_hex = kKey;
  return o;
}

void expect_refused(const Site& s, const maps::SiteScenarioOptions& o, const std::vector<std::string>& parts) {
  auto r = maps::make_site_scenario(s.map, g_coast, o);
  if (r.ok()) FAIL("scenario accepted, expected a refusal");
  for (const std::string& p : parts)
    if (!contains(r.error(), p)) FAIL(("message '" + r.error() + "' lacks '" + p + "'").c_str());
}

// PROJ keeps its database connection and CRS cache for the process, and the scenario reader a
// few static tables: made once here, before CppUTest starts counting, so that every test's leak
// check sees only what the test itself allocates.
const bool kWarm = [] {
  geo::MapGeoref g;
  std::string err;
  geo::LonLat ll;
  double n = 0, e = 0;
  if (g.open(-53, 614978.4, 6176037.1, err) && g.ned_to_lonlat(100.0, 100.0, ll, err)) g.lonlat_to_ned(ll, n, e, err);
  (void)rdv::sil::run::load_scenario_text("{\"name\": \"warm\"}", "warm.json");
  return true;
}();

}  // namespace

TEST_GROUP(SiteScenario) {
  Site site;
  geo::LonLat start, point;
  double sn = 0, se = 0, pn = 0, pe = 0;
  void setup() override {
    open_site(site);
    // Open water in the south-west and in the north of the window.
    CHECK(find_cell(150.0, 1e9, 250, 20, sn, se));
    CHECK(find_cell(150.0, 1e9, 20, 20, pn, pe));
    start = lonlat_of(site, sn, se);
    point = lonlat_of(site, pn, pe);
  }
};

TEST(SiteScenario, WritesAScenarioTheStrictReaderTakes) {
  auto r = maps::make_site_scenario(site.map, g_coast, options(start, point));
  if (!r.ok()) FAIL(r.error().c_str());
  const maps::SiteScenario& s = r.value();
  // Positions: lon/lat -> local through PROJ and back lands on the cell centres we chose.
  DOUBLES_EQUAL(sn, s.start_north_m, 1e-3);
  DOUBLES_EQUAL(se, s.start_east_m, 1e-3);
  DOUBLES_EQUAL(pn, s.point_north_m, 1e-3);
  DOUBLES_EQUAL(pe, s.point_east_m, 1e-3);
  const auto loaded = rdv::sil::run::load_scenario_text(s.json.dump(2), "/tmp/reevesby_site.json");
  if (!loaded.scenario) FAIL(loaded.error.c_str());
  const rdv::sil::run::Scenario& sc = *loaded.scenario;
  STRCMP_EQUAL("reevesby_site", sc.name.c_str());
  STRCMP_EQUAL("sil/data/maps/sa_sjb_reevesby.pgm", sc.map.file.c_str());
  CHECK_FALSE(sc.map.open_water);
  DOUBLES_EQUAL(sn, sc.follower.start[0], 0.006);
  DOUBLES_EQUAL(se, sc.follower.start[1], 0.006);
  DOUBLES_EQUAL(30.0, sc.follower.start[2], 0.0);
  CHECK(sc.rendezvous.point.has_value());
  DOUBLES_EQUAL(pn, (*sc.rendezvous.point)[0], 0.006);
  DOUBLES_EQUAL(pe, (*sc.rendezvous.point)[1], 0.006);
  DOUBLES_EQUAL(1800.0, sc.rendezvous.tr_s, 0.0);
  DOUBLES_EQUAL(2600.0, sc.duration_s, 0.0);
  STRCMP_EQUAL(kKey.c_str(), sc.link_key_hex.c_str());
  LONGS_EQUAL(2, sc.obstacles.size());
  CHECK(sc.currents_enabled);
  // The leader's pattern, as the runner builds it, starts on the rendezvous and stays in water.
  const auto corners = rdv::sil::sim::LeaderParams::rectangle_corners(
      Eigen::Vector2d(sc.leader.centre_north_m, sc.leader.centre_east_m), sc.leader.length_m, sc.leader.width_m,
      sc.leader.course_deg * 3.14159265358979323846 / 180.0);
  DOUBLES_EQUAL(pn, corners[0].x(), 0.02);
  DOUBLES_EQUAL(pe, corners[0].y(), 0.02);
  for (const Eigen::Vector2d& c : corners)
    CHECK(g_coast.clearance_m(static_cast<float>(c.x()), static_cast<float>(c.y())) >= 20.0f);
  // Heading from the start towards the rendezvous.
  const double heading = std::atan2(pe - se, pn - sn) * 180.0 / 3.14159265358979323846;
  DOUBLES_EQUAL(std::fmod(heading + 360.0, 360.0), sc.follower.heading_deg, 0.06);
}

TEST(SiteScenario, WithoutOceanAndWithItsOwnTimes) {
  maps::SiteScenarioOptions o = options(start, point);
  o.currents = false;
  o.obstacles = false;
  o.tr_s = 1500.0;
  o.duration_s = 2000.0;
  auto r = maps::make_site_scenario(site.map, g_coast, o);
  if (!r.ok()) FAIL(r.error().c_str());
  const auto loaded = rdv::sil::run::load_scenario_text(r.value().json.dump(2), "/tmp/x.json");
  if (!loaded.scenario) FAIL(loaded.error.c_str());
  CHECK_FALSE(loaded.scenario->currents_enabled);
  LONGS_EQUAL(0, loaded.scenario->obstacles.size());
  DOUBLES_EQUAL(1500.0, loaded.scenario->rendezvous.tr_s, 0.0);
  DOUBLES_EQUAL(2000.0, loaded.scenario->duration_s, 0.0);
}

TEST(SiteScenario, RefusesPositionsOnLand) {
  double n = 0, e = 0;
  CHECK(find_cell(-1e9, -50.0, 0, 0, n, e));
  const geo::LonLat land = lonlat_of(site, n, e);
  expect_refused(site, options(land, point), {"--start lon", "is on land", "sa_sjb_reevesby.pgm"});
  expect_refused(site, options(start, land), {"--point lon", "is on land"});
}

TEST(SiteScenario, RefusesPositionsOutsideTheWindow) {
  const geo::LonLat west = lonlat_of(site, 1750.0, -100.0);
  expect_refused(site, options(west, point), {"--start lon", "is outside the map window", "east -100.0 m"});
  const geo::LonLat north = lonlat_of(site, 3600.0, 1750.0);
  expect_refused(site, options(start, north), {"--point lon", "is outside the map window"});
  expect_refused(site, options({136.272, 95.0}, point), {"--start: not a longitude, latitude pair"});
}

TEST(SiteScenario, RefusesPositionsTooCloseToTheCoast) {
  double n = 0, e = 0;
  CHECK(find_cell(5.0, 15.0, 0, 0, n, e));
  expect_refused(site, options(lonlat_of(site, n, e), point),
                 {"--start lon", "m from the coast, closer than the minimum clearance 20 m"});
  maps::SiteScenarioOptions o = options(lonlat_of(site, n, e), point);
  o.min_clearance_m = 1.0;
  auto r = maps::make_site_scenario(site.map, g_coast, o);
  if (!r.ok()) FAIL(r.error().c_str());
}

TEST(SiteScenario, RefusesARendezvousTooFarForTr) {
  maps::SiteScenarioOptions o = options(start, point);
  o.tr_s = 100.0;
  expect_refused(site, o, {"--point is", "m from --start: at 2.5 m/s", "more than Tr = 100 s"});
}

TEST(SiteScenario, RefusesALeaderPatternThatFitsNowhere) {
  maps::SiteScenarioOptions o = options(start, point);
  o.leader_length_m = 20000.0;
  o.leader_width_m = 20000.0;
  expect_refused(site, o, {"no leader pattern fits in water"});
}

TEST(SiteScenario, RefusesBadKeysAndOptions) {
  maps::SiteScenarioOptions o = options(start, point);
  o.link_key_hex = "xyz";
  expect_refused(site, o, {"--link-key: must be 32 hexadecimal digits"});
  o.link_key_hex = std::string(32, '0');
  expect_refused(site, o, {"all-zero key"});
  o = options(start, point);
  o.depth_m = 500.0;
  expect_refused(site, o, {"--depth-m 500"});
  o = options(start, point);
  o.duration_s = 100.0;
  expect_refused(site, o, {"--duration-s 100 ends before the rendezvous time"});
}

TEST(SiteScenario, RefusesAMapWithoutGeoReference) {
  maps::LoadedMap local = site.map;
  local.meta.utm_zone = 0;
  local.meta.epsg = 0;
  auto r = maps::make_site_scenario(local, g_coast, options(start, point));
  CHECK_FALSE(r.ok());
  CHECK(contains(r.error(), "local grid"));
}
