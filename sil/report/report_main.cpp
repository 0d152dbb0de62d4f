#include "sil/report/report_main.hpp"

#include <cstdio>

#include "sil/report/report.hpp"

namespace rdv::sil::report {

void add_report_command(CLI::App& app, ReportCli& cli, CLI::App*& cmd) {
  cmd = app.add_subcommand("report", "write DIR/report.html (one self-contained page) from a run's logs");
  cmd->add_option("dir", cli.dir, "run directory (the --out of `rdv-sim run`)")->required();
}

int report_command(const ReportCli& cli) {
  std::string error;
  if (!write_report(cli.dir, error)) {
    std::fprintf(stderr, "rdv-sim report: %s\n", error.c_str());
    return 2;
  }
  std::printf("rdv-sim report: wrote %s/report.html\n", cli.dir.c_str());
  return 0;
}

}  // namespace rdv::sil::report
