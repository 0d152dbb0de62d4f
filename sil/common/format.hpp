// sil/common/format.hpp — how the SIL prints a number in its files and messages (CSV logs, the
// campaign's tables, map metadata, SVG coordinates): one formatter, so that the same value is
// printed the same way everywhere and the golden outputs (scripts/golden.sh) depend on one rule.
// Owns: printf's fixed and general conversions of a double, and the unsigned-zero variant.
// Never: reads the locale's decimal point (snprintf in the "C" locale the SIL runs in), rounds
// by itself, or changes what snprintf prints ("nan", "inf" and "-0.0" included, unless asked).
#pragma once
#include <string>

namespace rdv::sil {

// "%.*f": `decimals` digits after the point.
std::string fixed(double v, int decimals);
// fixed(), but a value that prints as zero has no sign: "0.00", never "-0.00" (tables that are
// compared by eye and by diff across machines and shards).
std::string fixed_unsigned_zero(double v, int decimals);
// "%.*g": `digits` significant digits (costs and violations span many decades).
std::string general(double v, int digits);

}  // namespace rdv::sil
