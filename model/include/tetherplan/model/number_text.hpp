// Numbers as text for every file and message the project writes: fixed-point, locale-independent
// (std::to_chars), never "-0".  One definition for the CLI's figures and CSVs, the campaign's rows
// and summaries and the viewer's figures.
#pragma once

#include <charconv>
#include <cmath>
#include <string>

namespace tetherplan::model {

// `decimals` digits after the point; "nan", "inf" or "-inf" for those; "nan" for a value too large
// for 64 characters.
inline std::string Fixed(double value, int decimals) {
  char buffer[64];
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed, decimals);
  if (ec != std::errc()) return "nan";
  std::string s(buffer, ptr);
  // "-0.000" is zero.
  if (s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

// As Fixed, and `missing` for a value that does not exist (NaN, an infinite clearance without
// obstacles).
inline std::string FixedOr(double value, int decimals, const char* missing) {
  return std::isfinite(value) ? Fixed(value, decimals) : std::string(missing);
}

}  // namespace tetherplan::model
