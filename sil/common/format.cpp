#include "sil/common/format.hpp"

#include <cstdio>

namespace rdv::sil {

std::string fixed(double v, int decimals) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

std::string fixed_unsigned_zero(double v, int decimals) {
  std::string s = fixed(v, decimals);
  if (s.find_first_not_of("-0.") == std::string::npos) s = fixed(0.0, decimals);
  return s;
}

std::string general(double v, int digits) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

}  // namespace rdv::sil
