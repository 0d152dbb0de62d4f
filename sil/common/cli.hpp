// sil/common/cli.hpp — what the SIL's command-line programs (rdv-sim, rdv-maptool) share: CLI11's
// parse errors mapped onto the exit codes of sil/common/exit_codes.hpp, and the strict reading
// of seeds.
// Owns: the exit code values, the mapping of CLI11's parse errors onto them, the seed syntax.
// Never: prints anything but CLI11's own help and error text, or exits the process itself.
#pragma once
#include <charconv>
#include <cstdint>
#include <string>
#include <system_error>

#include <CLI/CLI.hpp>

#include "sil/common/exit_codes.hpp"

namespace rdv::sil::cli {

// Parses the command line. Returns -1 when the program goes on, else the code to exit with:
// 0 after --help, kExitInput after CLI11's message for any parse or validation error (CLI11's
// own codes, 105 for a value out of range, 114 for a wrong count of arguments, ..., are not
// part of the convention).
inline int parse(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitInput;  // app.exit prints the help or the error
  }
  return -1;
}

// A seed is decimal digits, 0 .. 2^64-1: no sign (CLI11 would read "-1" into an unsigned as
// 2^64-1), no fraction, no exponent, nothing after the digits.
inline bool parse_seed(const std::string& text, std::uint64_t& out) {
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) return false;
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size()) return false;
  out = v;
  return true;
}

// An option NAME SEED read with parse_seed; a bad value is a validation error (exit
// kExitInput through parse()). `given`, when not null, is set when the option appears.
inline CLI::Option* add_seed_option(CLI::App* app, const std::string& name, std::uint64_t& seed,
                                    const std::string& description, bool* given = nullptr) {
  return app->add_option_function<std::string>(
      name,
      [name, &seed, given](const std::string& v) {
        std::uint64_t k = 0;
        if (!parse_seed(v, k))
          throw CLI::ValidationError(name, "'" + v + "' is not a seed: expected an integer 0 .. 18446744073709551615");
        seed = k;
        if (given != nullptr) *given = true;
      },
      description);
}

}  // namespace rdv::sil::cli
