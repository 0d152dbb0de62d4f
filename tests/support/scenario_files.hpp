// tests/support/scenario_files.hpp — the repository's scenario files in SIL tests: a path from the
// source tree's root, and a scenario loaded or the test failed with the loader's message. Needs
// RDV_SOURCE_DIR (the test target's compile definition). Include after the CppUTest headers' place
// (tests/support/sil_group.hpp brings them).
#pragma once
#include <string>

#include "sil/run/scenario.hpp"

#include <CppUTest/TestHarness.h>

namespace rdv::test {

inline std::string source_path(const std::string& rel) { return std::string(RDV_SOURCE_DIR) + "/" + rel; }

inline sil::run::Scenario load_or_fail(const std::string& rel) {
  sil::run::LoadResult r = sil::run::load_scenario(source_path(rel));
  if (!r.scenario) FAIL(r.error.c_str());
  return *r.scenario;
}

}  // namespace rdv::test
