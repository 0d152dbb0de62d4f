// sil/report/report_main.hpp — `rdv-sim report DIR`: writes DIR/report.html from a run's logs.
#pragma once
#include <string>

#include <CLI/CLI.hpp>

namespace rdv::sil::report {

struct ReportCli {
  std::string dir;
};

void add_report_command(CLI::App& app, ReportCli& cli, CLI::App*& cmd);
// 0 on success, 2 when the directory holds no readable run.
int report_command(const ReportCli& cli);

}  // namespace rdv::sil::report
