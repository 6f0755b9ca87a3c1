// `bench --suite paper`: the paper's experiments (suites.hpp: path 1 with both primitives, path 2
// with position control, then the runs the paper did not fly) at its five densities, `trials`
// flights each in `plant`, run r's trial t on DeriveSeed(seed, r * trials + t).
#pragma once

#include "tetherplan/campaign/suite_report.hpp"

namespace tetherplan::campaign {

// results.{csv,json,md}, the top views and the accuracy and smoothness box plots per path, and
// with `views` views/PATH_CONTROLLER_INTERVAL.html.  Throws Error(kUsage) for bad options.
SuiteReport RunPaperSuite(const SuiteOptions& options);

}  // namespace tetherplan::campaign
