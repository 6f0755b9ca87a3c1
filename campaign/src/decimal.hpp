// Fixed-point text for rows and summaries: locale-independent, never "-0", and `missing` for a
// value that does not exist (NaN, an infinite clearance without obstacles).
#pragma once

#include <string>

#include "tetherplan/model/number_text.hpp"

namespace tetherplan::campaign::internal {

// (A value too large for 64 characters was the buffer's bytes; model::Fixed says "nan".)
inline std::string Decimal(double v, int decimals, const char* missing) { return model::FixedOr(v, decimals, missing); }

}  // namespace tetherplan::campaign::internal
