// sil/report/csv.hpp — a plain reader for the run's CSV logs (header line, comma separated, no
// quoting: the runner never writes commas inside a field). Host-only. The files and their
// columns are declared in sil/report/run_files.hpp: readers name a column through its stream.
#pragma once
#include <string>
#include <string_view>
#include <vector>

namespace rdv::sil::report {

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  // Column index by name, -1 when absent.
  int col(std::string_view name) const;
  bool has(std::string_view name) const { return col(name) >= 0; }
  // Numeric value of row r, column c; NaN when missing or not a number.
  double num(std::size_t r, int c) const;
  const std::string& str(std::size_t r, int c) const;
  std::size_t size() const { return rows.size(); }
};

// Reads `path`; false (and `error`) when the file cannot be opened or has no header.
bool read_csv(const std::string& path, CsvTable& out, std::string& error);

}  // namespace rdv::sil::report
