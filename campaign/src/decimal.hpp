// Fixed-point text for rows and summaries: locale-independent, never "-0", and `missing` for a
// value that does not exist (NaN, an infinite clearance without obstacles).
#pragma once

#include <charconv>
#include <cmath>
#include <string>

namespace tetherplan::campaign::internal {

inline std::string Decimal(double v, int decimals, const char* missing) {
  if (!std::isfinite(v)) return missing;
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::fixed, decimals);
  std::string s(buf, r.ptr);
  if (s.front() == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);  // "-0.00" -> "0.00"
  return s;
}

}  // namespace tetherplan::campaign::internal
