// tests/fuzz/fuzz_scenario_parser.cpp — libFuzzer target for the SIL scenario file parser
// (sil/run/scenario.hpp). Each input is parsed in memory by load_scenario_text, the parser that
// load_scenario calls once it has read the file (so no temporary file per input).
// Properties (FUZZ_CHECK): load_scenario_text never throws or crashes; it returns exactly one of a
// scenario or an error, and the error names the file ("<file>: ..."); warnings name it too; an
// accepted scenario (strict reader and world check, sil/run/scenario_check.hpp) has a resolved
// form that loads again to the same resolved form, and survives reseed and set_algorithm with
// its own algorithm.
#include <cstddef>
#include <cstdint>
#include <string>

#include "sil/run/scenario.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rdv::sil::run;
  // A path with a directory, as a real one has: relative map files resolve against it.
  static const std::string path = "fuzz/scenario.json";
  LoadResult r = load_scenario_text(std::string(reinterpret_cast<const char*>(data), size), path);
  FUZZ_CHECK(r.scenario.has_value() != !r.error.empty());
  if (!r.scenario) {
    FUZZ_CHECK(r.error.rfind(path + ": ", 0) == 0);
    return 0;
  }
  for (const std::string& w : r.warnings) FUZZ_CHECK(w.rfind(path + ": ", 0) == 0);
  const LoadResult again = load_scenario_text(r.resolved_json, path);
  FUZZ_CHECK(again.scenario.has_value() && again.resolved_json == r.resolved_json);
  Scenario& s = *r.scenario;
  FUZZ_CHECK(s.file == path);
  const std::string algorithm = s.algorithm;
  FUZZ_CHECK(set_algorithm(s, algorithm));
  const std::uint64_t seed = s.seed + 1;
  reseed(s, seed);
  FUZZ_CHECK(s.seed == seed);
  return 0;
}
