// port/plan_check/main_linux.cpp — rdv-plan-check, the plan check (plan_check.hpp) as a Linux
// program for the host and aarch64 presets. Prints the lines; with --expect, also compares its
// "plan_check" lines with a file and fails naming the first line that differs.
//   rdv-plan-check [--full] [--expect FILE]
#include <cstdio>
#include <cstring>

#include "firmware/port/plan_check/plan_check.hpp"

namespace {

constexpr int kMaxLines = 16;
constexpr int kLineBytes = 192;
char g_lines[kMaxLines][kLineBytes];
int g_count = 0;

void print_line(const char* text) {
  std::printf("%s\n", text);
  if (std::strncmp(text, "plan_check ", 11) == 0 && g_count < kMaxLines)
    std::snprintf(g_lines[g_count++], kLineBytes, "%s", text);
}

// 0 when the file's lines equal the printed plan_check lines, in order.
int compare(const char* path) {
  std::FILE* f = std::fopen(path, "r");
  if (f == nullptr) {
    std::fprintf(stderr, "rdv-plan-check: cannot read %s\n", path);
    return 2;
  }
  char want[kLineBytes];
  int i = 0, rc = 0;
  while (std::fgets(want, sizeof want, f) != nullptr) {
    want[std::strcspn(want, "\n")] = '\0';
    if (want[0] == '\0' || want[0] == '#') continue;
    if (i >= g_count || std::strcmp(want, g_lines[i]) != 0) {
      std::fprintf(stderr, "rdv-plan-check: %s line %d differs\n  expected: %s\n  got:      %s\n", path, i + 1, want,
                   i < g_count ? g_lines[i] : "(nothing)");
      rc = 1;
      break;
    }
    ++i;
  }
  std::fclose(f);
  if (rc == 0 && i != g_count) {
    std::fprintf(stderr, "rdv-plan-check: %s has %d lines, the run printed %d\n", path, i, g_count);
    rc = 1;
  }
  if (rc == 0) std::printf("rdv-plan-check: the %d plan_check lines equal %s\n", i, path);
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  rdv::plan_check::Budget budget = rdv::plan_check::Budget::Short;
  const char* expect = nullptr;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--full")) {
      budget = rdv::plan_check::Budget::Full;
    } else if (!std::strcmp(argv[i], "--expect") && i + 1 < argc) {
      expect = argv[++i];
    } else {
      std::fprintf(stderr, "usage: rdv-plan-check [--full] [--expect FILE]\n");
      return 2;
    }
  }
  rdv::plan_check::Output out;
  out.line = print_line;
  if (!rdv::plan_check::run(budget, out)) return 1;
  return expect != nullptr ? compare(expect) : 0;
}
