#include "sil/campaign/merge.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "sil/common/exit_codes.hpp"
#include "sil/common/format.hpp"
#include "sil/plot/svg.hpp"

namespace rdv::sil::campaign {
namespace fs = std::filesystem;

namespace {

// The campaign's tables and figures print no "-0.0" (they are compared across shards and machines).
constexpr auto f = &fixed_unsigned_zero;

bool is_temp(const std::string& name) { return name.find(".tmp.") != std::string::npos; }

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// Linear-interpolation quantile (type 7) of sorted values.
double quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0.0;
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (pos - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

const char* algo_colour(const std::string& a, std::size_t i) {
  if (a == "pso") return "#1f77b4";
  if (a == "bbo") return "#ff7f0e";
  if (a == "de") return "#2ca02c";
  if (a == "fa") return "#d62728";
  static const char* const kOther[] = {"#9467bd", "#8c564b", "#e377c2", "#7f7f7f"};
  return kOther[i % 4];
}

std::string outcomes_text(const Cell& c) {
  std::string s;
  auto add = [&s](const char* name, std::uint32_t n) {
    if (n == 0) return;
    if (!s.empty()) s += ", ";
    s += std::string(name) + " " + std::to_string(n);
  };
  add("met", c.met);
  add("late", c.met_late);
  add("missed", c.missed);
  add("cancelled", c.cancelled);
  add("failsafe", c.failsafe);
  add("timeout", c.timeout);
  add("collision", c.collision_runs);
  add("hang", c.hang);
  add("other", c.other);
  return s.empty() ? "-" : s;
}

struct Row {  // one table row's text cells, shared by Markdown and HTML
  std::vector<std::string> cells;
};
const std::vector<std::string> kHeader = {"scenario",
                                          "algorithm",
                                          "runs",
                                          "success",
                                          "firmware claims met / disagrees",
                                          "outcomes",
                                          "Tr (s)",
                                          "tf mean ± sd (s)",
                                          "tf − Tr mean (s)",
                                          "coast clearance min / median (m)",
                                          "obstacle clearance min / median (m)",
                                          "evaluations to first feasible (median)",
                                          "re-plans (mean)",
                                          "along-track current median (m/s)",
                                          "over ground / through water (median)",
                                          "collisions",
                                          "cancels"};
std::vector<Row> table_rows(const CampaignSpec& spec, const std::vector<Cell>& cells) {
  std::vector<Row> rows;
  for (const Cell& c : cells) {
    const ScenarioEntry& sc = spec.scenarios[c.scenario];
    Row r;
    r.cells.push_back(sc.key);
    r.cells.push_back(spec.algos[c.algo]);
    r.cells.push_back(std::to_string(c.runs));
    r.cells.push_back(std::to_string(c.success) + "/" + std::to_string(c.runs) + " (" +
                      f(c.runs ? 100.0 * c.success / c.runs : 0.0, 0) + " %)");
    r.cells.push_back(c.claim_n ? std::to_string(c.firmware_met) + " / " + std::to_string(c.disagreements) : "-");
    r.cells.push_back(outcomes_text(c));
    r.cells.push_back(f(sc.tr_s, 0) + " ± " + f(sc.eps_s, 0));
    r.cells.push_back(c.tf_n ? f(c.tf_mean_s, 1) + " ± " + f(c.tf_std_s, 1) + " (n " + std::to_string(c.tf_n) + ")"
                             : "-");
    r.cells.push_back(c.tf_n ? f(c.arrival_error_mean_s, 1) : "-");
    r.cells.push_back(c.has_coast ? f(c.coast_min_m, 1) + " / " + f(c.coast_median_m, 1) : "-");
    r.cells.push_back(c.has_obstacles ? f(c.obstacle_min_m, 1) + " / " + f(c.obstacle_median_m, 1) : "-");
    r.cells.push_back(c.planned_n ? f(c.first_feasible_eval_median, 0) : "-");
    r.cells.push_back(f(c.replans_mean, 1));
    r.cells.push_back(c.transit_n ? f(c.along_current_median_mps, 3) : "-");
    r.cells.push_back(c.transit_n ? f(c.ground_over_water_median, 3) : "-");
    r.cells.push_back(std::to_string(c.collisions));
    r.cells.push_back(std::to_string(c.cancels));
    rows.push_back(r);
  }
  return rows;
}
const std::vector<std::string> kTimingHeader = {"scenario", "algorithm", "runs timed",
                                                "wall time to first plan median / max (ms)", "run wall time mean (s)"};
std::vector<Row> timing_rows(const CampaignSpec& spec, const std::vector<Cell>& cells) {
  std::vector<Row> rows;
  for (const Cell& c : cells) {
    Row r;
    r.cells = {spec.scenarios[c.scenario].key, spec.algos[c.algo], std::to_string(c.timed_n),
               c.first_plan_timed_n ? f(c.first_plan_wall_ms_median, 1) + " / " + f(c.first_plan_wall_ms_max, 1) : "-",
               c.timed_n ? f(c.run_wall_s_mean, 2) : "-"};
    rows.push_back(r);
  }
  return rows;
}

std::string md_table(const std::vector<std::string>& header, const std::vector<Row>& rows) {
  std::ostringstream o;
  o << '|';
  for (const auto& h : header) o << ' ' << h << " |";
  o << "\n|";
  for (std::size_t i = 0; i < header.size(); ++i) o << (i < 2 ? ":---|" : "---:|");
  o << '\n';
  for (const Row& r : rows) {
    o << '|';
    for (const auto& c : r.cells) o << ' ' << c << " |";
    o << '\n';
  }
  return o.str();
}

std::string html_table(const std::vector<std::string>& header, const std::vector<Row>& rows) {
  std::ostringstream o;
  o << "<table>\n<tr>";
  for (const auto& h : header) o << "<th>" << plot::escape_xml(h) << "</th>";
  o << "</tr>\n";
  for (const Row& r : rows) {
    o << "<tr>";
    for (std::size_t i = 0; i < r.cells.size(); ++i)
      o << (i < 2 ? "<td class=\"l\">" : "<td>") << plot::escape_xml(r.cells[i]) << "</td>";
    o << "</tr>\n";
  }
  o << "</table>\n";
  return o.str();
}

// "Nice" axis ticks covering [lo, hi].
std::vector<double> ticks(double lo, double hi, int target) {
  const double span = std::max(hi - lo, 1e-9);
  const double raw = span / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  std::vector<double> t;
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9; v += step) t.push_back(std::fabs(v) < 1e-9 ? 0.0 : v);
  return t;
}

// The paper's Fig. 16 for one scenario: the final rendezvous time tf of every run, per algorithm,
// as a box (quartiles, median, min-max whiskers) with the runs as points, against Tr and Tr +- eps.
std::string fig16_svg(const CampaignSpec& spec, const std::vector<Cell>& cells, std::size_t scenario) {
  const ScenarioEntry& sc = spec.scenarios[scenario];
  std::vector<const Cell*> cs;
  for (const Cell& c : cells)
    if (c.scenario == scenario) cs.push_back(&c);
  double lo = sc.tr_s - sc.eps_s, hi = sc.tr_s + sc.eps_s;
  for (const Cell* c : cs)
    for (double v : c->tf_values) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  const double pad = 0.08 * (hi - lo);
  lo -= pad;
  hi += pad;
  const double left = 64, right = 16, top = 34, bottom = 58;
  const double col_w = 140;
  const double width = left + right + col_w * static_cast<double>(cs.size());
  const double height = 330;
  const double plot_h = height - top - bottom;
  auto y = [&](double v) { return top + (hi - v) / (hi - lo) * plot_h; };
  std::ostringstream o;
  char b[512];
  std::snprintf(b, sizeof b,
                "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"fig16\" width=\"%.0f\" height=\"%.0f\" viewBox=\"0 "
                "0 %.0f %.0f\" "
                "font-family=\"sans-serif\" font-size=\"12\">\n",
                width, height, width, height);
  o << b;
  o << "<rect x=\"0\" y=\"0\" width=\"" << f(width, 0) << "\" height=\"" << f(height, 0) << "\" fill=\"#ffffff\"/>\n";
  o << "<text x=\"" << f(left, 0) << "\" y=\"18\" font-size=\"13\" font-weight=\"bold\">"
    << plot::escape_xml(sc.key + ": final rendezvous time tf per algorithm (Fig. 16)") << "</text>\n";
  // The eps band and Tr.
  o << "<rect x=\"" << f(left, 1) << "\" y=\"" << f(y(sc.tr_s + sc.eps_s), 1) << "\" width=\""
    << f(width - left - right, 1) << "\" height=\"" << f(y(sc.tr_s - sc.eps_s) - y(sc.tr_s + sc.eps_s), 1)
    << "\" fill=\"#d8f0d8\"/>\n";
  o << "<line x1=\"" << f(left, 1) << "\" x2=\"" << f(width - right, 1) << "\" y1=\"" << f(y(sc.tr_s), 1) << "\" y2=\""
    << f(y(sc.tr_s), 1) << "\" stroke=\"#2e7d32\" stroke-width=\"1.5\" stroke-dasharray=\"6,3\"/>\n";
  o << "<text x=\"" << f(width - right - 4, 1) << "\" y=\"" << f(y(sc.tr_s) - 4, 1)
    << "\" text-anchor=\"end\" fill=\"#2e7d32\">Tr = " << f(sc.tr_s, 0) << " s ± " << f(sc.eps_s, 0) << " s</text>\n";
  // Axes.
  o << "<line x1=\"" << f(left, 1) << "\" x2=\"" << f(left, 1) << "\" y1=\"" << f(top, 1) << "\" y2=\""
    << f(top + plot_h, 1) << "\" stroke=\"#000\"/>\n";
  o << "<line x1=\"" << f(left, 1) << "\" x2=\"" << f(width - right, 1) << "\" y1=\"" << f(top + plot_h, 1)
    << "\" y2=\"" << f(top + plot_h, 1) << "\" stroke=\"#000\"/>\n";
  for (double t : ticks(lo, hi, 6)) {
    o << "<line x1=\"" << f(left - 4, 1) << "\" x2=\"" << f(left, 1) << "\" y1=\"" << f(y(t), 1) << "\" y2=\""
      << f(y(t), 1) << "\" stroke=\"#000\"/><text x=\"" << f(left - 6, 1) << "\" y=\"" << f(y(t) + 4, 1)
      << "\" text-anchor=\"end\">" << f(t, 0) << "</text>\n";
  }
  o << "<text transform=\"translate(14," << f(top + plot_h / 2, 1)
    << ") rotate(-90)\" text-anchor=\"middle\">tf (s)</text>\n";
  for (std::size_t k = 0; k < cs.size(); ++k) {
    const Cell& c = *cs[k];
    const std::string& algo = spec.algos[c.algo];
    const char* col = algo_colour(algo, c.algo);
    const double cx = left + col_w * (static_cast<double>(k) + 0.5);
    std::vector<double> v = c.tf_values;
    std::sort(v.begin(), v.end());
    if (!v.empty()) {
      const double q1 = quantile(v, 0.25), q2 = quantile(v, 0.5), q3 = quantile(v, 0.75);
      const double bw = 46;
      o << "<g class=\"box\" data-algo=\"" << plot::escape_xml(algo) << "\">";
      o << "<line x1=\"" << f(cx, 1) << "\" x2=\"" << f(cx, 1) << "\" y1=\"" << f(y(v.back()), 1) << "\" y2=\""
        << f(y(v.front()), 1) << "\" stroke=\"" << col << "\"/>";
      o << "<rect x=\"" << f(cx - bw / 2, 1) << "\" y=\"" << f(y(q3), 1) << "\" width=\"" << f(bw, 1) << "\" height=\""
        << f(std::max(y(q1) - y(q3), 0.5), 1) << "\" fill=\"" << col << "\" fill-opacity=\"0.18\" stroke=\"" << col
        << "\"/>";
      o << "<line x1=\"" << f(cx - bw / 2, 1) << "\" x2=\"" << f(cx + bw / 2, 1) << "\" y1=\"" << f(y(q2), 1)
        << "\" y2=\"" << f(y(q2), 1) << "\" stroke=\"" << col << "\" stroke-width=\"2.5\"/>";
      for (double e : {v.front(), v.back()})
        o << "<line x1=\"" << f(cx - bw / 4, 1) << "\" x2=\"" << f(cx + bw / 4, 1) << "\" y1=\"" << f(y(e), 1)
          << "\" y2=\"" << f(y(e), 1) << "\" stroke=\"" << col << "\"/>";
      o << "</g>\n";
    }
    // The runs, in run order, spread sideways by a fixed low-discrepancy offset (no randomness).
    for (std::size_t i = 0; i < c.tf_values.size(); ++i) {
      const double jitter = (std::fmod(0.6180339887 * static_cast<double>(i + 1), 1.0) - 0.5) * 36.0;
      o << "<circle class=\"run\" cx=\"" << f(cx + jitter, 1) << "\" cy=\"" << f(y(c.tf_values[i]), 1)
        << "\" r=\"3\" fill=\"" << col << "\" fill-opacity=\"0.75\"/>";
    }
    o << "\n<text x=\"" << f(cx, 1) << "\" y=\"" << f(top + plot_h + 18, 1)
      << "\" text-anchor=\"middle\" font-weight=\"bold\">" << plot::escape_xml(algo) << "</text>";
    o << "<text x=\"" << f(cx, 1) << "\" y=\"" << f(top + plot_h + 34, 1)
      << "\" text-anchor=\"middle\" font-size=\"11\">met " << c.tf_n << "/" << c.runs << ", " << c.success
      << " in window</text>";
    if (c.tf_n)
      o << "<text x=\"" << f(cx, 1) << "\" y=\"" << f(top + plot_h + 48, 1)
        << "\" text-anchor=\"middle\" font-size=\"11\">mean " << f(c.tf_mean_s, 0) << " ± " << f(c.tf_std_s, 0)
        << " s</text>";
    o << '\n';
  }
  o << "</svg>\n";
  return o.str();
}

// Success rate per scenario and algorithm (grouped bars).
std::string success_svg(const CampaignSpec& spec, const std::vector<Cell>& cells) {
  const double left = 48, right = 16, top = 34, bottom = 64;
  const double bar_w = 22, group_gap = 28;
  const std::size_t na = spec.algos.size(), ns = spec.scenarios.size();
  const double group_w = bar_w * static_cast<double>(na) + group_gap;
  const double width = std::max(left + right + group_w * static_cast<double>(ns), 440.0);
  const double height = 260, plot_h = height - top - bottom;
  auto y = [&](double pct) { return top + (100.0 - pct) / 100.0 * plot_h; };
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"success\" width=\"" << f(width, 0) << "\" height=\""
    << f(height, 0) << "\" viewBox=\"0 0 " << f(width, 0) << ' ' << f(height, 0)
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  o << "<rect x=\"0\" y=\"0\" width=\"" << f(width, 0) << "\" height=\"" << f(height, 0) << "\" fill=\"#ffffff\"/>\n";
  o << "<text x=\"" << f(left, 0)
    << "\" y=\"18\" font-size=\"13\" font-weight=\"bold\">Success rate (met within Tr ± eps, no collision)</text>\n";
  for (double t : {0.0, 25.0, 50.0, 75.0, 100.0})
    o << "<line x1=\"" << f(left, 1) << "\" x2=\"" << f(width - right, 1) << "\" y1=\"" << f(y(t), 1) << "\" y2=\""
      << f(y(t), 1) << "\" stroke=\"#ddd\"/><text x=\"" << f(left - 6, 1) << "\" y=\"" << f(y(t) + 4, 1)
      << "\" text-anchor=\"end\">" << f(t, 0) << " %</text>\n";
  for (const Cell& c : cells) {
    const double pct = c.runs ? 100.0 * c.success / c.runs : 0.0;
    const double x =
        left + group_gap / 2 + group_w * static_cast<double>(c.scenario) + bar_w * static_cast<double>(c.algo);
    o << "<rect class=\"bar\" x=\"" << f(x + 1, 1) << "\" y=\"" << f(y(pct), 1) << "\" width=\"" << f(bar_w - 2, 1)
      << "\" height=\"" << f(y(0) - y(pct), 1) << "\" fill=\"" << algo_colour(spec.algos[c.algo], c.algo)
      << "\"><title>"
      << plot::escape_xml(spec.scenarios[c.scenario].key + " " + spec.algos[c.algo] + ": " + f(pct, 0) + " %")
      << "</title></rect>\n";
  }
  for (std::size_t s = 0; s < ns; ++s)
    o << "<text x=\""
      << f(left + group_gap / 2 + group_w * static_cast<double>(s) + bar_w * static_cast<double>(na) / 2, 1)
      << "\" y=\"" << f(top + plot_h + 16, 1) << "\" text-anchor=\"middle\">" << plot::escape_xml(spec.scenarios[s].key)
      << "</text>\n";
  double lx = left;
  for (std::size_t a = 0; a < na; ++a) {
    o << "<rect x=\"" << f(lx, 1) << "\" y=\"" << f(height - 22, 1) << "\" width=\"12\" height=\"12\" fill=\""
      << algo_colour(spec.algos[a], a) << "\"/><text x=\"" << f(lx + 16, 1) << "\" y=\"" << f(height - 12, 1) << "\">"
      << plot::escape_xml(spec.algos[a]) << "</text>\n";
    lx += 70;
  }
  o << "</svg>\n";
  return o.str();
}

bool load_record(const std::string& dir, RunRecord& r, std::string& why) {
  std::string text;
  if (!read_text(dir + "/summary.json", text)) {
    why = "missing (no summary.json)";
    return false;
  }
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    r.seed = j.at("seed").get<std::uint64_t>();
    r.outcome = j.at("outcome").get<std::string>();
    r.success = j.at("success").get<bool>();
    r.tf_s = j.at("tf_s").get<double>();
    r.arrival_error_s = j.at("arrival_error_s").get<double>();
    r.min_coast_clearance_m = j.at("min_coast_clearance_m").get<double>();
    r.min_obstacle_clearance_m = j.at("min_obstacle_clearance_m").get<double>();
    r.collisions = j.at("collisions").get<int>();
    r.replans = j.at("replans").get<std::uint32_t>();
    r.plans_accepted = j.at("plans_accepted").get<std::uint32_t>();
    r.first_feasible_eval = j.at("first_feasible_eval").get<std::uint32_t>();
    r.cancel_reason = j.at("cancel_reason").get<std::string>();
    if (j.contains("transit_s")) {
      r.transit_s = j.at("transit_s").get<double>();
      r.water_distance_m = j.at("water_distance_m").get<double>();
      r.ground_distance_m = j.at("ground_distance_m").get<double>();
      r.along_track_current_mps = j.at("along_track_current_mps").get<double>();
    }
    if (j.contains("link")) {
      const nlohmann::json& l = j.at("link");
      r.link_bad_crc = l.at("bad_crc").get<std::uint64_t>();
      r.link_bad_tag = l.at("bad_tag").get<std::uint64_t>();
      r.link_replays = l.at("duplicates").get<std::uint64_t>() + l.at("stale").get<std::uint64_t>();
    }
    if (j.contains("firmware")) {
      r.has_firmware_claim = true;
      r.firmware_outcome = j.at("firmware").at("outcome").get<std::string>();
      r.verdict_disagrees = j.at("verdict_disagrees").get<bool>();
    }
    if (j.contains("faults")) {
      const nlohmann::json& fj = j.at("faults");
      r.faults = true;
      r.forged_injected = fj.at("forged_injected").get<std::uint64_t>();
      r.forged_accepted = fj.at("forged_accepted").get<std::uint64_t>();
      r.replayed_injected = fj.at("replayed_injected").get<std::uint64_t>();
      r.replayed_accepted = fj.at("replayed_accepted").get<std::uint64_t>();
      r.corrupted = fj.at("corrupted").get<std::uint64_t>();
      r.nan_values = fj.at("nan_values").get<std::uint64_t>();
    }
  } catch (const std::exception& e) {
    why = std::string("summary.json is not a run summary: ") + e.what();
    return false;
  }
  if (read_text(dir + "/timing.json", text)) {
    try {
      const nlohmann::json j = nlohmann::json::parse(text);
      r.first_plan_wall_ms = j.at("first_plan_wall_ms").get<double>();
      r.wall_s = j.at("wall_s").get<double>();
      r.timed = true;
    } catch (const std::exception&) {
      r.timed = false;
    }
  }
  return true;
}

}  // namespace

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double sample_std(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  double mean = 0.0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - mean) * (x - mean);
  return std::sqrt(ss / static_cast<double>(v.size() - 1));
}

std::vector<Cell> aggregate(const CampaignSpec& spec, const std::vector<RunRecord>& records) {
  std::vector<const RunRecord*> sorted;
  for (const RunRecord& r : records) sorted.push_back(&r);
  std::sort(sorted.begin(), sorted.end(), [&spec](const RunRecord* a, const RunRecord* b) {
    return global_index(spec, a->id) < global_index(spec, b->id);
  });
  std::vector<Cell> cells;
  for (std::size_t s = 0; s < spec.scenarios.size(); ++s)
    for (std::size_t a = 0; a < spec.algos.size(); ++a) {
      Cell c;
      c.scenario = s;
      c.algo = a;
      std::vector<double> coast, obst, ffe, wall_ms, along, water, ratio;
      double replans = 0.0, tf_sum = 0.0, err_sum = 0.0, wall_sum = 0.0;
      for (const RunRecord* r : sorted) {
        if (r->id.scenario != s || r->id.algo != a) continue;
        ++c.runs;
        if (r->success) ++c.success;
        if (r->outcome == "met")
          ++c.met;
        else if (r->outcome == "met_late")
          ++c.met_late;
        else if (r->outcome == "cancelled")
          ++c.cancelled;
        else if (r->outcome == "failsafe")
          ++c.failsafe;
        else if (r->outcome == "timeout")
          ++c.timeout;
        else if (r->outcome == "collision")
          ++c.collision_runs;
        else if (r->outcome == "hang")
          ++c.hang;
        else if (r->outcome == "missed")
          ++c.missed;
        else
          ++c.other;
        if (r->has_firmware_claim) {
          ++c.claim_n;
          if (r->firmware_outcome == "met") ++c.firmware_met;
          if (r->verdict_disagrees) ++c.disagreements;
        }
        if (r->faults) ++c.fault_runs;
        c.forged_injected += r->forged_injected;
        c.forged_accepted += r->forged_accepted;
        c.replayed_injected += r->replayed_injected;
        c.replayed_accepted += r->replayed_accepted;
        c.corrupted += r->corrupted;
        c.nan_values += r->nan_values;
        c.link_bad_crc += r->link_bad_crc;
        c.link_bad_tag += r->link_bad_tag;
        c.link_replays += r->link_replays;
        if (r->tf_s >= 0.0) {
          c.tf_values.push_back(r->tf_s);
          tf_sum += r->tf_s;
          err_sum += r->arrival_error_s;
        }
        if (r->min_coast_clearance_m < kNoClearance) coast.push_back(r->min_coast_clearance_m);
        if (r->min_obstacle_clearance_m < kNoClearance) obst.push_back(r->min_obstacle_clearance_m);
        if (r->plans_accepted > 0) ffe.push_back(static_cast<double>(r->first_feasible_eval));
        replans += r->replans;
        if (r->transit_s > 0.0) {
          along.push_back(r->along_track_current_mps);
          water.push_back(r->water_distance_m);
          if (r->water_distance_m > 0.0) ratio.push_back(r->ground_distance_m / r->water_distance_m);
        }
        c.collisions += r->collisions;
        if (!r->cancel_reason.empty()) ++c.cancels;
        if (r->timed) {
          ++c.timed_n;
          wall_sum += r->wall_s;
          if (r->plans_accepted > 0 && r->first_plan_wall_ms > 0.0)
            wall_ms.push_back(r->first_plan_wall_ms);  // 0: not measured
        }
      }
      c.tf_n = static_cast<std::uint32_t>(c.tf_values.size());
      if (c.tf_n) {
        c.tf_mean_s = tf_sum / c.tf_n;
        c.arrival_error_mean_s = err_sum / c.tf_n;
        c.tf_std_s = sample_std(c.tf_values);
        c.tf_min_s = *std::min_element(c.tf_values.begin(), c.tf_values.end());
        c.tf_max_s = *std::max_element(c.tf_values.begin(), c.tf_values.end());
      }
      c.has_coast = !coast.empty();
      if (c.has_coast) {
        c.coast_min_m = *std::min_element(coast.begin(), coast.end());
        c.coast_median_m = median(coast);
      }
      c.has_obstacles = !obst.empty();
      if (c.has_obstacles) {
        c.obstacle_min_m = *std::min_element(obst.begin(), obst.end());
        c.obstacle_median_m = median(obst);
      }
      c.planned_n = static_cast<std::uint32_t>(ffe.size());
      c.first_feasible_eval_median = median(ffe);
      c.replans_mean = c.runs ? replans / c.runs : 0.0;
      c.transit_n = static_cast<std::uint32_t>(along.size());
      c.along_current_median_mps = median(along);
      c.water_distance_median_m = median(water);
      c.ground_over_water_median = median(ratio);
      if (c.timed_n) c.run_wall_s_mean = wall_sum / c.timed_n;
      c.first_plan_timed_n = static_cast<std::uint32_t>(wall_ms.size());
      if (!wall_ms.empty()) {
        c.first_plan_wall_ms_median = median(wall_ms);
        c.first_plan_wall_ms_max = *std::max_element(wall_ms.begin(), wall_ms.end());
      }
      cells.push_back(std::move(c));
    }
  return cells;
}

std::string aggregate_csv(const CampaignSpec& spec, const std::vector<Cell>& cells) {
  std::ostringstream o;
  o << "scenario,algorithm,runs,success,success_rate,met,met_late,cancelled,failsafe,timeout,collision_runs,tr_s,eps_s,"
       "tf_n,tf_mean_s,tf_std_s,tf_min_s,tf_max_s,arrival_error_mean_s,coast_clearance_min_m,coast_clearance_median_m,"
       "obstacle_clearance_min_m,obstacle_clearance_median_m,first_feasible_eval_median,replans_mean,collisions,"
       "cancels,"
       "transit_n,along_track_current_median_mps,water_distance_median_m,ground_over_water_median,missed,claims,"
       "firmware_met,verdict_disagreements\n";
  for (const Cell& c : cells) {
    const ScenarioEntry& sc = spec.scenarios[c.scenario];
    o << csv_field(sc.key) << ',' << csv_field(spec.algos[c.algo]) << ',' << c.runs << ',' << c.success << ','
      << f(c.runs ? static_cast<double>(c.success) / c.runs : 0.0, 4) << ',' << c.met << ',' << c.met_late << ','
      << c.cancelled << ',' << c.failsafe << ',' << c.timeout << ',' << c.collision_runs << ',' << f(sc.tr_s, 3) << ','
      << f(sc.eps_s, 3) << ',' << c.tf_n << ',' << (c.tf_n ? f(c.tf_mean_s, 3) : "") << ','
      << (c.tf_n ? f(c.tf_std_s, 3) : "") << ',' << (c.tf_n ? f(c.tf_min_s, 3) : "") << ','
      << (c.tf_n ? f(c.tf_max_s, 3) : "") << ',' << (c.tf_n ? f(c.arrival_error_mean_s, 3) : "") << ','
      << (c.has_coast ? f(c.coast_min_m, 3) : "") << ',' << (c.has_coast ? f(c.coast_median_m, 3) : "") << ','
      << (c.has_obstacles ? f(c.obstacle_min_m, 3) : "") << ',' << (c.has_obstacles ? f(c.obstacle_median_m, 3) : "")
      << ',' << (c.planned_n ? f(c.first_feasible_eval_median, 1) : "") << ',' << f(c.replans_mean, 3) << ','
      << c.collisions << ',' << c.cancels << ',' << c.transit_n << ','
      << (c.transit_n ? f(c.along_current_median_mps, 4) : "") << ','
      << (c.transit_n ? f(c.water_distance_median_m, 1) : "") << ','
      << (c.transit_n ? f(c.ground_over_water_median, 4) : "") << ',' << c.missed << ',' << c.claim_n << ','
      << c.firmware_met << ',' << c.disagreements << '\n';
  }
  return o.str();
}

// Outcome classes of the fault campaign (docs/reliability.md): met (in the window, or late),
// cancelled cleanly (a cancel sent and the follower loitering), aborted safely (failsafe, or the
// mission ran out without meeting and without touching anything), collision, hang.
const std::vector<std::string> kSafetyHeader = {"scenario",
                                                "algorithm",
                                                "runs",
                                                "met",
                                                "met late",
                                                "cancelled cleanly",
                                                "aborted safely",
                                                "collision",
                                                "hang",
                                                "forged accepted / injected",
                                                "replayed accepted / injected",
                                                "link refused: CRC / tag / replay"};
std::vector<Row> safety_rows(const CampaignSpec& spec, const std::vector<Cell>& cells) {
  std::vector<Row> rows;
  for (const Cell& c : cells) {
    Row r;
    r.cells = {spec.scenarios[c.scenario].key,
               spec.algos[c.algo],
               std::to_string(c.runs),
               std::to_string(c.met),
               std::to_string(c.met_late),
               std::to_string(c.cancelled),
               std::to_string(c.failsafe + c.timeout),
               std::to_string(c.collision_runs),
               std::to_string(c.hang),
               std::to_string(c.forged_accepted) + " / " + std::to_string(c.forged_injected),
               std::to_string(c.replayed_accepted) + " / " + std::to_string(c.replayed_injected),
               std::to_string(c.link_bad_crc) + " / " + std::to_string(c.link_bad_tag) + " / " +
                   std::to_string(c.link_replays)};
    rows.push_back(r);
  }
  return rows;
}

std::string safety_csv(const CampaignSpec& spec, const std::vector<Cell>& cells) {
  std::ostringstream o;
  o << "scenario,algorithm,runs,fault_runs,met,met_late,cancelled,aborted_safely,collision_runs,hang,other,forged_"
       "injected,"
       "forged_accepted,replayed_injected,replayed_accepted,corrupted,nan_values,link_bad_crc,link_bad_tag,link_"
       "replays\n";
  for (const Cell& c : cells)
    o << csv_field(spec.scenarios[c.scenario].key) << ',' << csv_field(spec.algos[c.algo]) << ',' << c.runs << ','
      << c.fault_runs << ',' << c.met << ',' << c.met_late << ',' << c.cancelled << ',' << (c.failsafe + c.timeout)
      << ',' << c.collision_runs << ',' << c.hang << ',' << (c.other + c.missed) << ',' << c.forged_injected << ','
      << c.forged_accepted << ',' << c.replayed_injected << ',' << c.replayed_accepted << ',' << c.corrupted << ','
      << c.nan_values << ',' << c.link_bad_crc << ',' << c.link_bad_tag << ',' << c.link_replays << '\n';
  return o.str();
}

std::string timing_csv(const CampaignSpec& spec, const std::vector<Cell>& cells) {
  std::ostringstream o;
  o << "scenario,algorithm,runs_timed,first_plan_wall_ms_median,first_plan_wall_ms_max,run_wall_s_mean\n";
  for (const Cell& c : cells)
    o << csv_field(spec.scenarios[c.scenario].key) << ',' << csv_field(spec.algos[c.algo]) << ',' << c.timed_n << ','
      << (c.first_plan_timed_n ? f(c.first_plan_wall_ms_median, 3) : "") << ','
      << (c.first_plan_timed_n ? f(c.first_plan_wall_ms_max, 3) : "") << ','
      << (c.timed_n ? f(c.run_wall_s_mean, 4) : "") << '\n';
  return o.str();
}

namespace {
std::string campaign_line(const CampaignSpec& spec) {
  std::string algos;
  for (const auto& a : spec.algos) algos += (algos.empty() ? "" : ",") + a;
  std::string scen;
  for (const auto& s : spec.scenarios) scen += (scen.empty() ? "" : ",") + s.key;
  return std::to_string(spec.total()) + " runs: scenarios " + scen + " x algorithms " + algos + " x " +
         std::to_string(spec.runs) + " runs, base seed " + std::to_string(spec.base_seed);
}
}  // namespace

std::string aggregate_md(const CampaignSpec& spec, const std::vector<Cell>& cells) {
  std::ostringstream o;
  o << "# Campaign aggregate\n\n" << campaign_line(spec) << ".\n\n";
  o << "tf: final rendezvous time (met time minus the first request), over the runs that met; success: met within Tr ± "
       "eps "
       "with no collision; clearances are truth distances (coast and obstacle surfaces) over the runs that had "
       "any.\n\n";
  o << md_table(kHeader, table_rows(spec, cells));
  o << "\n## Safety\n\nOutcome classes (docs/reliability.md): aborted safely = failsafe or no rendezvous without "
       "contact; "
       "forged and replayed frames are those the fault injector put on the follower's modem, and accepted means the "
       "follower's link took them.\n\n";
  o << md_table(kSafetyHeader, safety_rows(spec, cells));
  o << '\n' << kTimingBegin << "\n\n## Wall time (this machine; not reproducible)\n\n";
  o << md_table(kTimingHeader, timing_rows(spec, cells));
  o << '\n' << kTimingEnd << '\n';
  return o.str();
}

std::string aggregate_html(const CampaignSpec& spec, const std::vector<Cell>& cells) {
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>Campaign "
       "aggregate</title>\n<style>\n"
       "body{font-family:sans-serif;margin:24px;color:#222}h1{font-size:22px}h2{font-size:17px;margin-top:28px}"
       "table{border-collapse:collapse;font-size:13px}th,td{border:1px solid #bbb;padding:3px 7px;text-align:right}"
       "th{background:#eee}td{white-space:nowrap}td.l{text-align:left}.figs{display:flex;flex-wrap:wrap;gap:18px}"
       "svg{border:1px solid #ddd}\n</style>\n</head>\n<body>\n";
  o << "<h1>Campaign aggregate</h1>\n<p>" << plot::escape_xml(campaign_line(spec)) << ".</p>\n";
  o << "<h2>Success rate</h2>\n" << success_svg(spec, cells);
  o << "<h2>Final rendezvous time per scenario (the paper's Fig. 16)</h2>\n"
       "<p>Each point is one run that met the leader; boxes span the quartiles with the median, whiskers the extremes; "
       "the "
       "green band is Tr ± eps, the dashed line Tr.</p>\n<div class=\"figs\">\n";
  for (std::size_t s = 0; s < spec.scenarios.size(); ++s) o << fig16_svg(spec, cells, s);
  o << "</div>\n<h2>Table</h2>\n" << html_table(kHeader, table_rows(spec, cells));
  o << "<h2>Safety</h2>\n" << html_table(kSafetyHeader, safety_rows(spec, cells));
  o << kTimingBegin << "\n<h2>Wall time (this machine; not reproducible)</h2>\n"
    << html_table(kTimingHeader, timing_rows(spec, cells)) << kTimingEnd << "\n</body>\n</html>\n";
  return o.str();
}

bool collect_runs(const std::string& dir, const CampaignSpec& spec, std::vector<RunRecord>& records,
                  std::vector<std::string>& errors) {
  records.clear();
  const std::uint64_t total = spec.total();
  // Who recorded each run: one shard record per finished shard.
  std::map<std::uint64_t, std::vector<std::string>> writers;
  std::error_code ec;
  std::vector<fs::path> shard_files;
  if (fs::is_directory(dir + "/shards", ec))
    for (const auto& e : fs::directory_iterator(dir + "/shards", ec))
      if (e.path().extension() == ".json" && !is_temp(e.path().filename().string())) shard_files.push_back(e.path());
  std::sort(shard_files.begin(), shard_files.end());
  for (const fs::path& p : shard_files) {
    std::string text;
    try {
      read_text(p.string(), text);
      const nlohmann::json j = nlohmann::json::parse(text);
      (void)j.at("shard").get<std::uint32_t>();
      const std::string label = p.stem().string();  // "shard-2-of-8": the file that claims the run
      for (const auto& g : j.at("runs")) {
        const std::uint64_t gi = g.get<std::uint64_t>();
        if (gi >= total)
          errors.push_back(p.filename().string() + ": run index " + std::to_string(gi) + " is beyond the campaign's " +
                           std::to_string(total) + " runs");
        else
          writers[gi].push_back(label);
      }
    } catch (const std::exception& e) {
      errors.push_back(p.string() + ": not a shard record: " + e.what());
    }
  }
  for (std::uint64_t g = 0; g < total; ++g) {
    const RunId id = run_at(spec, g);
    const std::string name = run_name(spec, id) + " (global index " + std::to_string(g) + ")";
    const auto w = writers.find(g);
    if (w != writers.end() && w->second.size() > 1) {
      std::string by;
      for (const auto& l : w->second) by += (by.empty() ? "" : " and ") + l;
      errors.push_back(name + ": written twice, by " + by);
      continue;
    }
    RunRecord r;
    r.id = id;
    std::string why;
    if (!load_record(run_dir(dir, spec, id), r, why)) {
      errors.push_back(name + ": " + why);
      continue;
    }
    if (w == writers.end()) {
      errors.push_back(name + ": summary.json is there but no shard recorded the run (its shard did not finish)");
      continue;
    }
    const std::uint64_t expect = run_seed(spec.base_seed, seed_identity(spec.scenarios[id.scenario]), id.index);
    if (r.seed != expect) {
      errors.push_back(name + ": seed " + std::to_string(r.seed) + " but the manifest gives " + std::to_string(expect) +
                       " (written by another campaign)");
      continue;
    }
    records.push_back(std::move(r));
  }
  // Nothing else under runs/: a stray run would be silently ignored otherwise.
  const fs::path runs = fs::path(dir) / "runs";
  if (fs::is_directory(runs, ec)) {
    std::set<std::string> keys, algos(spec.algos.begin(), spec.algos.end());
    for (const auto& s : spec.scenarios) keys.insert(s.key);
    for (const auto& se : fs::directory_iterator(runs, ec)) {
      const std::string sn = se.path().filename().string();
      if (is_temp(sn)) continue;
      if (!keys.count(sn)) {
        errors.push_back("runs/" + sn + ": not a scenario of this campaign");
        continue;
      }
      for (const auto& ae : fs::directory_iterator(se.path(), ec)) {
        const std::string an = ae.path().filename().string();
        if (is_temp(an)) continue;
        if (!algos.count(an)) {
          errors.push_back("runs/" + sn + "/" + an + ": not an algorithm of this campaign");
          continue;
        }
        for (const auto& ie : fs::directory_iterator(ae.path(), ec)) {
          const std::string in = ie.path().filename().string();
          if (is_temp(in)) continue;
          const bool digits = !in.empty() && in.size() <= 9 && in.find_first_not_of("0123456789") == std::string::npos;
          char canonical[16] = "";
          if (digits) std::snprintf(canonical, sizeof canonical, "%03lu", std::stoul(in));
          if (!digits || std::stoul(in) >= spec.runs || in != canonical) {
            errors.push_back("runs/" + sn + "/" + an + "/" + in + ": not a run index of this campaign (0.." +
                             std::to_string(spec.runs - 1) + ")");
          }
        }
      }
    }
  }
  return errors.empty();
}

int run_merge(const MergeOptions& o) {
  CampaignSpec spec;
  std::string err;
  const std::string manifest = o.manifest.empty() ? o.dir + "/manifest.json" : o.manifest;
  if (!read_manifest(manifest, spec, err)) {
    std::fprintf(stderr, "rdv-sim merge: %s\n", err.c_str());
    return cli::kExitInput;
  }
  std::vector<RunRecord> records;
  std::vector<std::string> errors;
  if (!collect_runs(o.dir, spec, records, errors)) {
    const std::size_t shown = std::min<std::size_t>(errors.size(), 25);
    for (std::size_t i = 0; i < shown; ++i) std::fprintf(stderr, "rdv-sim merge: %s\n", errors[i].c_str());
    if (errors.size() > shown) std::fprintf(stderr, "rdv-sim merge: ... and %zu more\n", errors.size() - shown);
    std::fprintf(stderr, "rdv-sim merge: %s: %zu problem(s); %zu of %llu runs usable: no aggregate written\n",
                 o.dir.c_str(), errors.size(), records.size(), static_cast<unsigned long long>(spec.total()));
    return cli::kExitInput;  // the directory given is not a complete campaign
  }
  const std::vector<Cell> cells = aggregate(spec, records);
  const std::string md = aggregate_md(spec, cells);
  for (const auto& [name, content] :
       std::vector<std::pair<std::string, std::string>>{{"aggregate.csv", aggregate_csv(spec, cells)},
                                                        {"timing.csv", timing_csv(spec, cells)},
                                                        {"safety.csv", safety_csv(spec, cells)},
                                                        {"aggregate.md", md},
                                                        {"aggregate.html", aggregate_html(spec, cells)}}) {
    if (!write_file_atomic(o.dir + "/" + name, content, err)) {
      std::fprintf(stderr, "rdv-sim merge: %s\n", err.c_str());
      return cli::kExitInternal;
    }
  }
  if (!o.quiet) std::printf("%s", md.c_str());
  std::printf(
      "rdv-sim merge: %llu runs checked (each exactly once); wrote %s/aggregate.{csv,md,html}, safety.csv and "
      "timing.csv\n",
      static_cast<unsigned long long>(spec.total()), o.dir.c_str());
  return cli::kExitOk;
}

}  // namespace rdv::sil::campaign
