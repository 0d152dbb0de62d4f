// sil/report/report.hpp — the mission report: reads one run directory (the runner's logs) and
// writes DIR/report.html, a single self-contained page (inline CSS and static inline SVG, no
// network, no external file) with the paper's figures for that run. Never changes the logs.
#pragma once
#include <string>
#include <vector>

namespace rdv::sil::report {

// The figure and table ids the page always contains. Its inline self-check sets
// <body data-report-check="ok"> when each exists and is not blank, and lists in
// data-report-empty those without a data series (e.g. convergence when no plan was accepted).
const std::vector<std::string>& report_element_ids();

// Renders the page for the run in `dir`. False (and `error`) when summary.json or follower.csv
// cannot be read; other missing logs leave their figure without data (and are listed on the page).
bool render_report(const std::string& dir, std::string& html, std::string& error);

// render_report, then writes dir/report.html (to a temporary name, then renamed).
bool write_report(const std::string& dir, std::string& error);

}  // namespace rdv::sil::report
