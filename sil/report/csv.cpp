#include "sil/report/csv.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>

namespace rdv::sil::report {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

}  // namespace

int CsvTable::col(std::string_view name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

double CsvTable::num(std::size_t r, int c) const {
  if (c < 0 || r >= rows.size() || static_cast<std::size_t>(c) >= rows[r].size()) return std::nan("");
  const std::string& s = rows[r][static_cast<std::size_t>(c)];
  if (s.empty()) return std::nan("");
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  return end != nullptr && *end == '\0' ? v : std::nan("");
}

const std::string& CsvTable::str(std::size_t r, int c) const {
  static const std::string empty;
  if (c < 0 || r >= rows.size() || static_cast<std::size_t>(c) >= rows[r].size()) return empty;
  return rows[r][static_cast<std::size_t>(c)];
}

bool read_csv(const std::string& path, CsvTable& out, std::string& error) {
  out = CsvTable{};
  std::ifstream f(path);
  if (!f) {
    error = path + ": cannot open";
    return false;
  }
  std::string line;
  if (!std::getline(f, line) || line.empty()) {
    error = path + ": no header";
    return false;
  }
  out.header = split(line);
  while (std::getline(f, line)) {
    if (line.empty() || line == "\r") continue;
    out.rows.push_back(split(line));
  }
  return true;
}

}  // namespace rdv::sil::report
