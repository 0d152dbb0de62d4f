// The mission report of a real run (scenario 4): the extra logs checked against independent
// references (the positions against plans.csv, speeds against segment lengths over times, the
// current snapshots against a separately built truth field, the land mask against the map
// file), the page checked for balanced markup and no external reference, and rendered in
// headless Chromium without network: every figure present, no console error, a screenshot.
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "sil/maps/map_loader.hpp"
#include "sil/ocean/currents_truth.hpp"
#include "sil/report/csv.hpp"
#include "sil/report/report.hpp"
#include "sil/report/run_files.hpp"
#include "sil/run/runner.hpp"
#include "sil/run/scenario.hpp"

#include "tests/support/sil_group.hpp"

using rdv::test::SilGroup;

namespace fs = std::filesystem;
using rdv::sil::report::CsvTable;
using namespace rdv::sil::report;  // the run files (run_files.hpp)

namespace {

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream o;
  o << f.rdbuf();
  return o.str();
}

CsvTable csv(const std::string& path) {
  CsvTable t;
  std::string err;
  if (!rdv::sil::report::read_csv(path, t, err)) FAIL(err.c_str());
  return t;
}

std::string shared_dir() { return std::string(RDV_TEST_TMP_DIR) + "/run_scenario4"; }

// Runs scenario 4 into `dir` and writes its report.
void run_into(const std::string& dir) {
  fs::remove_all(dir);
  rdv::sil::run::LoadResult loaded =
      rdv::sil::run::load_scenario(std::string(RDV_SOURCE_DIR) + "/scenarios/scenario4.json");
  if (!loaded.scenario) FAIL(loaded.error.c_str());
  rdv::sil::run::RunOptions opt;
  opt.out_dir = dir;
  opt.quiet = true;
  std::string error;
  const rdv::sil::run::RunSummary s = rdv::sil::run::run_mission(*loaded.scenario, opt, error);
  if (s.outcome == "init_failed") FAIL(error.c_str());
  if (!rdv::sil::report::write_report(dir, error)) FAIL(error.c_str());
}

// The run the groups share: made by the ReportRun group (the CTest fixture that runs first);
// made here when a group runs alone outside CTest.
std::string run_dir() {
  static bool checked = false;
  const std::string dir = shared_dir();
  if (!checked && (!fs::exists(dir + "/report.html") || !fs::exists(dir + "/summary.json"))) run_into(dir);
  checked = true;
  return dir;
}

// A minimal markup balance check (HTML void elements, self-closing SVG tags, raw text in
// <script> and <style>): every opened element is closed, in order.
std::string unbalanced(const std::string& html) {
  static const std::set<std::string> kVoid = {"meta", "br", "hr", "img", "input", "link"};
  std::vector<std::string> stack;
  std::size_t i = 0;
  while ((i = html.find('<', i)) != std::string::npos) {
    if (html.compare(i, 4, "<!--") == 0) {
      i = html.find("-->", i);
      if (i == std::string::npos) return "unterminated comment";
      continue;
    }
    if (html.compare(i, 2, "<!") == 0) {
      i = html.find('>', i);
      continue;
    }
    const std::size_t end = html.find('>', i);
    if (end == std::string::npos) return "unterminated tag";
    const bool closing = html[i + 1] == '/';
    std::size_t n0 = i + (closing ? 2 : 1), n1 = n0;
    while (n1 < end && (std::isalnum(static_cast<unsigned char>(html[n1])) || html[n1] == '-')) ++n1;
    const std::string name = html.substr(n0, n1 - n0);
    const bool self_closing = html[end - 1] == '/';
    if (closing) {
      if (stack.empty() || stack.back() != name)
        return "</" + name + "> at " + std::to_string(i) + " closes <" + (stack.empty() ? "" : stack.back()) + ">";
      stack.pop_back();
      i = end + 1;
    } else if (self_closing || kVoid.count(name) != 0) {
      i = end + 1;
    } else if (name == "script" || name == "style") {
      const std::size_t close = html.find("</" + name + ">", end);
      if (close == std::string::npos) return "unclosed <" + name + ">";
      i = close + name.size() + 3;
    } else {
      stack.push_back(name);
      i = end + 1;
    }
  }
  return stack.empty() ? "" : "unclosed <" + stack.back() + ">";
}

std::string chromium() {
  const char* env = std::getenv("RDV_CHROMIUM");
  return env != nullptr ? env : "/usr/bin/chromium";
}

// Headless Chromium with every network-using feature off; a fresh profile; bounded in time.
int run_chromium(const std::string& args, const std::string& out, const std::string& err) {
  const std::string profile = std::string(RDV_TEST_TMP_DIR) + "/chromium_profile_" + std::to_string(std::rand());
  fs::remove_all(profile);
  fs::create_directories(profile);
  const std::string cmd = "timeout 120 " + chromium() +
                          " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
                          " --disable-background-networking --disable-component-update --disable-sync"
                          " --disable-default-apps --disable-extensions --no-pings --no-proxy-server"
                          " --host-resolver-rules='MAP * ~NOTFOUND' --user-data-dir=" +
                          profile + " --enable-logging=stderr --v=0 " + args + " > " + out + " 2> " + err;
  const int rc = std::system(cmd.c_str());
  fs::remove_all(profile);
  return rc;
}

}  // namespace

TEST_GROUP_BASE(ReportRun, SilGroup){};

// The fixture: one real mission (scenario 4, its seed) and its report, for the other groups.
TEST(ReportRun, MissionAndReport) {
  run_into(shared_dir());
  for (const char* f : {"summary.json", "report.html", "report_meta.json", "convergence.csv", "states.csv",
                        "plan_summary.csv", "currents.csv", "flown_states.csv", "land.csv"})
    if (!fs::exists(shared_dir() + "/" + f)) FAIL((std::string("missing ") + f).c_str());
}

TEST_GROUP_BASE(ReportLogs, SilGroup){};

// Every accepted plan has its optimizer records; they end where the plan was accepted: the same
// evaluation count, the plan's cost and a zero violation (only feasible plans are accepted).
TEST(ReportLogs, ConvergenceRecordsEndAtTheAcceptedPlan) {
  const std::string dir = run_dir();
  const CsvTable conv = csv(path_in(dir, kConvergenceCsv.file)), ps = csv(path_in(dir, kPlanSummaryCsv.file)),
                 plans = csv(path_in(dir, kPlansCsv.file));
  std::set<int> plan_ids;
  for (std::size_t r = 0; r < plans.size(); ++r)
    plan_ids.insert(static_cast<int>(plans.num(r, plans.col(kPlansCsv["plan"]))));
  CHECK(plan_ids.size() >= 2);
  LONGS_EQUAL(plan_ids.size(), ps.size());
  std::map<int, std::vector<std::size_t>> rows;
  for (std::size_t r = 0; r < conv.size(); ++r)
    rows[static_cast<int>(conv.num(r, conv.col(kConvergenceCsv["plan"])))].push_back(r);
  LONGS_EQUAL(plan_ids.size(), rows.size());
  for (std::size_t r = 0; r < ps.size(); ++r) {
    const int p = static_cast<int>(ps.num(r, ps.col(kPlanSummaryCsv["plan"])));
    CHECK(plan_ids.count(p) == 1);
    const std::vector<std::size_t>& rr = rows[p];
    CHECK(rr.size() >= 2);
    double prev_eval = 0.0;
    for (std::size_t k : rr) {
      const double e = conv.num(k, conv.col(kConvergenceCsv["evaluations"]));
      CHECK(e > prev_eval);  // evaluations strictly grow from record to record
      prev_eval = e;
    }
    const std::size_t last = rr.back();
    DOUBLES_EQUAL(ps.num(r, ps.col(kPlanSummaryCsv["evaluations"])),
                  conv.num(last, conv.col(kConvergenceCsv["evaluations"])), 0.0);
    DOUBLES_EQUAL(0.0, conv.num(last, conv.col(kConvergenceCsv["best_violation"])), 0.0);
    const double cost = ps.num(r, ps.col(kPlanSummaryCsv["cost"]));
    DOUBLES_EQUAL(cost, conv.num(last, conv.col(kConvergenceCsv["best_cost"])), 1e-5 * std::fabs(cost) + 1e-9);
    // The budget: the first plan a full one (population x iterations), re-plans their own.
    CHECK(ps.num(r, ps.col(kPlanSummaryCsv["evaluations"])) >= 100.0);
  }
}

// Planned states: positions agree with plans.csv (sampled independently by the runner), and
// the ground speed of each segment is its length over its time; |(u, v, w)| is the ground speed
// (the body frame is a rotation), the SIL re-evaluation finds every accepted plan feasible.
TEST(ReportLogs, PlannedStatesAgreeWithThePathGeometry) {
  const std::string dir = run_dir();
  const CsvTable st = csv(path_in(dir, kStatesCsv.file)), plans = csv(path_in(dir, kPlansCsv.file)),
                 ps = csv(path_in(dir, kPlanSummaryCsv.file));
  LONGS_EQUAL(plans.size(), st.size());
  const int sn = st.col(kStatesCsv["north_m"]), se = st.col(kStatesCsv["east_m"]), sd = st.col(kStatesCsv["depth_m"]),
            stt = st.col(kStatesCsv["time_s"]);
  const int su = st.col(kStatesCsv["u_mps"]), sv = st.col(kStatesCsv["v_mps"]), sw = st.col(kStatesCsv["w_mps"]),
            sg = st.col(kStatesCsv["ground_speed_mps"]);
  const int sp = st.col(kStatesCsv["plan"]);
  std::size_t segments = 0;
  for (std::size_t r = 0; r < st.size(); ++r) {
    DOUBLES_EQUAL(plans.num(r, plans.col(kPlansCsv["north_m"])), st.num(r, sn), 0.011);
    DOUBLES_EQUAL(plans.num(r, plans.col(kPlansCsv["east_m"])), st.num(r, se), 0.011);
    DOUBLES_EQUAL(plans.num(r, plans.col(kPlansCsv["depth_m"])), st.num(r, sd), 0.011);
    const double u = st.num(r, su), v = st.num(r, sv), w = st.num(r, sw), g = st.num(r, sg);
    DOUBLES_EQUAL(g, std::sqrt(u * u + v * v + w * w), 2e-3 + 1e-3 * g);
    if (r + 1 < st.size() && st.num(r + 1, sp) == st.num(r, sp)) {
      const double len =
          std::sqrt(std::pow(st.num(r + 1, sn) - st.num(r, sn), 2) + std::pow(st.num(r + 1, se) - st.num(r, se), 2) +
                    std::pow(st.num(r + 1, sd) - st.num(r, sd), 2));
      const double dt = st.num(r + 1, stt) - st.num(r, stt);
      CHECK(dt > 0.0);
      if (len > 5.0 && dt > 1.0) {  // printed to 0.01 s and 0.01 m
        DOUBLES_EQUAL(g, len / dt, 0.02 * g + 0.02);
        ++segments;
      }
    }
  }
  CHECK(segments > st.size() / 2);
  // The SIL copy of the cost reproduces the planner's own evaluation: the last sample arrives at
  // the plan's tf, and the path is feasible (the tracker may have moved in between, rarely).
  std::map<int, double> last_time;
  for (std::size_t r = 0; r < st.size(); ++r) last_time[static_cast<int>(st.num(r, sp))] = st.num(r, stt);
  std::size_t feasible = 0;
  for (std::size_t r = 0; r < ps.size(); ++r) {
    const int p = static_cast<int>(ps.num(r, ps.col(kPlanSummaryCsv["plan"])));
    DOUBLES_EQUAL(ps.num(r, ps.col(kPlanSummaryCsv["tf_s"])), last_time[p] - ps.num(r, ps.col(kPlanSummaryCsv["t0_s"])),
                  0.03);
    CHECK(ps.num(r, ps.col(kPlanSummaryCsv["sil_violation"])) >= 0.0);
    feasible += ps.num(r, ps.col(kPlanSummaryCsv["sil_violation"])) == 0.0 ? 1 : 0;
  }
  CHECK(feasible * 10 >= ps.size() * 9);
}

// Flown states: |(u, v, w)| from the body-frame rotation equals the truth ground speed logged
// in follower.csv at the same instants.
TEST(ReportLogs, FlownStatesMatchTheTruthSpeeds) {
  const std::string dir = run_dir();
  const CsvTable fl = csv(path_in(dir, kFlownStatesCsv.file)), fo = csv(path_in(dir, kFollowerCsv.file));
  LONGS_EQUAL(fo.size(), fl.size());
  for (std::size_t r = 0; r < fl.size(); ++r) {
    DOUBLES_EQUAL(fo.num(r, 0), fl.num(r, 0), 1e-9);
    const double u = fl.num(r, fl.col(kFlownStatesCsv["u_mps"])), v = fl.num(r, fl.col(kFlownStatesCsv["v_mps"])),
                 w = fl.num(r, fl.col(kFlownStatesCsv["w_mps"]));
    const double horiz = fo.num(r, fo.col(kFollowerCsv["ground_speed_mps"]));
    CHECK(std::sqrt(u * u + v * v + w * w) + 2e-3 >= horiz);  // 3-D norm >= horizontal speed
    DOUBLES_EQUAL(fo.num(r, fo.col(kFollowerCsv["heading_rad"])), fl.num(r, fl.col(kFlownStatesCsv["psi_rad"])), 1e-4);
    DOUBLES_EQUAL(fo.num(r, fo.col(kFollowerCsv["depth_m"])), fl.num(r, fl.col(kFlownStatesCsv["depth_m"])), 0.011);
  }
}

// The current snapshots are the truth field: a separately built field with the scenario's
// parameters (sized to the map, as the runner does) gives the same velocities.
TEST(ReportLogs, CurrentSnapshotsAreTheTruthField) {
  const std::string dir = run_dir();
  const CsvTable cur = csv(path_in(dir, kCurrentsCsv.file));
  rdv::sil::run::LoadResult loaded =
      rdv::sil::run::load_scenario(std::string(RDV_SOURCE_DIR) + "/scenarios/scenario4.json");
  if (!loaded.scenario) FAIL(loaded.error.c_str());
  const rdv::sil::run::Scenario& s = *loaded.scenario;
  rdv::sil::maps::Loaded<rdv::sil::maps::LoadedMap> map =
      rdv::sil::maps::load_map(std::string(RDV_SOURCE_DIR) + "/" + s.map.file);
  CHECK(map.ok());
  rdv::sil::VortexFieldParams p = s.currents;
  p.north_size_m = map.value().rows * map.value().meta.cell_m;
  p.east_size_m = map.value().cols * map.value().meta.cell_m;
  rdv::sil::LambVortexField field(p);
  std::set<double> times;
  for (std::size_t r = 0; r < cur.size(); ++r) times.insert(cur.num(r, 0));
  CHECK(times.size() >= 6);  // 0, 300, ... 1800 s in a ~1800 s mission
  double t_expected = 0.0;
  for (double t : times) {
    DOUBLES_EQUAL(t_expected, t, 1e-9);
    t_expected += 300.0;
  }
  LONGS_EQUAL(times.size() * 15 * 15, cur.size());
  for (std::size_t r = 0; r < cur.size(); r += 7) {
    field.advance_to(cur.num(r, 0));
    const rdv::sil::CurrentVelocity c = field.velocity(cur.num(r, 1), cur.num(r, 2), cur.num(r, 3));
    const std::string where = "currents.csv row " + std::to_string(r) + " (t " + std::to_string(cur.num(r, 0)) + " s)";
    DOUBLES_EQUAL_TEXT(c.u_mps, cur.num(r, 4), 1e-4, where.c_str());
    DOUBLES_EQUAL_TEXT(c.v_mps, cur.num(r, 5), 1e-4, where.c_str());
  }
}

// land.csv covers exactly the land cells of the map file.
TEST(ReportLogs, LandRunsCoverTheMapsLandCells) {
  const std::string dir = run_dir();
  const CsvTable land = csv(path_in(dir, kLandCsv.file));
  rdv::sil::maps::Loaded<rdv::sil::maps::LoadedMap> map =
      rdv::sil::maps::load_map(std::string(RDV_SOURCE_DIR) + "/sil/data/maps/no_oygarden_skerries.pgm");
  CHECK(map.ok());
  const rdv::sil::maps::LoadedMap& m = map.value();
  std::size_t land_cells = 0;
  for (std::uint8_t w : m.water) land_cells += w == 0 ? 1 : 0;
  double covered = 0.0;
  for (std::size_t r = 0; r < land.size(); ++r) {
    const double len = land.num(r, 2) - land.num(r, 1);
    CHECK(len > 0.0);
    covered += len / m.meta.cell_m;
    // Spot check: the run's first cell is land in the raster (row 0 is north).
    const int row = m.rows - 1 - static_cast<int>(std::lround(land.num(r, 0) / m.meta.cell_m));
    const int col = static_cast<int>(std::lround(land.num(r, 1) / m.meta.cell_m));
    LONGS_EQUAL(0, m.water[static_cast<std::size_t>(row) * m.cols + col]);
  }
  CHECK(land_cells > 0);
  DOUBLES_EQUAL(static_cast<double>(land_cells), covered, 0.5);
}

TEST_GROUP_BASE(ReportHtml, SilGroup){};

// One file, balanced markup, every figure id, and nothing the browser would fetch.
TEST(ReportHtml, SelfContainedPageWithEveryFigure) {
  const std::string dir = run_dir();
  const std::string html = slurp(dir + "/report.html");
  CHECK(html.size() > 10000);
  CHECK(!fs::exists(dir + "/report.html.tmp"));
  const std::string why = unbalanced(html);
  if (!why.empty()) FAIL(why.c_str());
  for (const std::string& id : rdv::sil::report::report_element_ids()) {
    const std::string needle = "id=\"" + id + "\"";
    if (html.find(needle) == std::string::npos) FAIL(("missing " + needle).c_str());
  }
  for (const char* bad : {"http:", "https:", "//cdn", "<link", "@import", "src=", "<iframe", "<img", "fetch("})
    if (html.find(bad) != std::string::npos) FAIL((std::string("external reference: ") + bad).c_str());
  // Figures are static SVG: the only script is the self-check at the end.
  std::size_t scripts = 0;
  for (std::size_t i = 0; (i = html.find("<script", i)) != std::string::npos; ++i) ++scripts;
  LONGS_EQUAL(1, scripts);
  // The map shows one polyline per accepted plan plus the flown path, and the time steps.
  const CsvTable ps = csv(path_in(dir, kPlanSummaryCsv.file));
  const std::size_t map0 = html.find("id=\"fig-map\""), map1 = html.find("</svg>", map0);
  const std::string map = html.substr(map0, map1 - map0);
  std::size_t plan_lines = 0;
  for (std::size_t i = 0; (i = map.find("<title>plan ", i)) != std::string::npos; ++i) ++plan_lines;
  for (std::size_t i = 0; (i = map.find("<title>initial plan", i)) != std::string::npos; ++i) ++plan_lines;
  LONGS_EQUAL(ps.size(), plan_lines);
  CHECK(map.find("flown path (truth)") != std::string::npos);
  CHECK(html.find("time step 6") != std::string::npos);
}

// A directory that is not a run is an error, not a page.
TEST(ReportHtml, NoRunNoReport) {
  const std::string dir = std::string(RDV_TEST_TMP_DIR) + "/not_a_run";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string html, error;
  CHECK(!rdv::sil::report::render_report(dir, html, error));
  CHECK(error.find("summary.json") != std::string::npos);
  CHECK(!rdv::sil::report::write_report(dir, error));
  CHECK(!fs::exists(dir + "/report.html"));
}

// Only summary.json and follower.csv: the page still renders, names the missing logs, and its
// self-check would report the figures without data.
TEST(ReportHtml, MissingLogsAreNamed) {
  const std::string src = run_dir();
  const std::string dir = std::string(RDV_TEST_TMP_DIR) + "/partial_run";
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(src + "/summary.json", dir + "/summary.json");
  fs::copy_file(src + "/follower.csv", dir + "/follower.csv");
  std::string html, error;
  CHECK(rdv::sil::report::render_report(dir, html, error));
  CHECK(html.find("convergence.csv") != std::string::npos);
  CHECK(html.find("no convergence records (no accepted plan): convergence.csv missing") != std::string::npos);
  const std::string why = unbalanced(html);
  if (!why.empty()) FAIL(why.c_str());
}

TEST_GROUP_BASE(ReportChromium, SilGroup){};

// The browser loads the page from disk with no network: the self-check script found every
// figure with data, and the console logged no error.
TEST(ReportChromium, LoadsWithEveryFigureAndNoConsoleError) {
  const std::string dir = run_dir();
  if (!fs::exists(chromium()))
    FAIL(("no " + chromium() + ": install Debian's chromium (scripts/packages.d/report.list)").c_str());
  const std::string dom = dir + "/dom.html", err = dir + "/chromium.err";
  const int rc = run_chromium("--dump-dom file://" + fs::absolute(dir + "/report.html").string(), dom, err);
  LONGS_EQUAL(0, rc);
  const std::string d = slurp(dom), e = slurp(err);
  if (d.find("data-report-check=\"ok\"") == std::string::npos) FAIL(("self-check not ok: " + d.substr(0, 400)).c_str());
  CHECK(d.find("data-report-empty=\"\"") != std::string::npos);  // every figure has data
  CHECK(d.find("self-check: every figure present; every figure has data") != std::string::npos);
  for (const std::string& id : rdv::sil::report::report_element_ids())
    CHECK(d.find("id=\"" + id + "\"") != std::string::npos);
  // The page writes nothing to the console: any console line (":CONSOLE") is an error or a warning.
  for (const char* bad : {"Uncaught", ":CONSOLE", "SyntaxError", "ReferenceError", "TypeError"})
    if (e.find(bad) != std::string::npos) FAIL((std::string("console error in chromium log: ") + bad).c_str());
}

// A screenshot of the page: a PNG of the requested size (Chromium laid the page out and drew it).
TEST(ReportChromium, Screenshot) {
  const std::string dir = run_dir();
  if (!fs::exists(chromium())) FAIL(("no " + chromium()).c_str());
  const std::string png = dir + "/report.png";
  fs::remove(png);
  const int rc = run_chromium("--hide-scrollbars --window-size=1200,2400 --screenshot=" + png + " file://" +
                                  fs::absolute(dir + "/report.html").string(),
                              dir + "/shot.out", dir + "/shot.err");
  LONGS_EQUAL(0, rc);
  const std::string b = slurp(png);
  CHECK(b.size() > 50000);  // a page full of figures, not a blank one
  CHECK(b.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0);
  auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned>(static_cast<unsigned char>(b[at])) << 24) |
           (static_cast<unsigned>(static_cast<unsigned char>(b[at + 1])) << 16) |
           (static_cast<unsigned>(static_cast<unsigned char>(b[at + 2])) << 8) |
           static_cast<unsigned>(static_cast<unsigned char>(b[at + 3]));
  };
  CHECK(b.compare(12, 4, "IHDR") == 0);
  LONGS_EQUAL(1200u, be32(16));
  LONGS_EQUAL(2400u, be32(20));
}
