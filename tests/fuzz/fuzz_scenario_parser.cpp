// tests/fuzz/fuzz_scenario_parser.cpp — libFuzzer target for the SIL scenario file parser
// (sil/run/scenario.hpp, load_scenario). The loader takes a path, so each input is written to a
// private temporary file (tmpfs when there is one) and loaded from there.
// Properties (FUZZ_CHECK): load_scenario never throws or crashes; it returns exactly one of a
// scenario or an error, and the error names the file ("<file>: ..."); an accepted scenario
// survives reseed and set_algorithm with its own algorithm.
#include <cstddef>
#include <cstdint>
#include <string>

#include "sil/run/scenario.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rdv::sil::run;
  const std::string path = rdv::fuzz::write_temp("scenario", ".json", data, size);
  LoadResult r = load_scenario(path);
  FUZZ_CHECK(r.scenario.has_value() != !r.error.empty());
  if (!r.scenario) {
    FUZZ_CHECK(r.error.rfind(path + ": ", 0) == 0);
    return 0;
  }
  Scenario& s = *r.scenario;
  FUZZ_CHECK(s.file == path);
  const std::string algorithm = s.algorithm;
  FUZZ_CHECK(set_algorithm(s, algorithm));
  const std::uint64_t seed = s.seed + 1;
  reseed(s, seed);
  FUZZ_CHECK(s.seed == seed);
  return 0;
}
