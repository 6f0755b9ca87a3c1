// `bench --suite safety`: every plan judged the way a user meets it — made as `plan` makes it (for
// the default plant, verified by its own flights), then flown `trials` times in the default plant
// and in eleven plants off it by up to 30 % per field (suites.hpp), on seeds the planner never saw,
// and judged on the ground truth: collisions over the obstacle scenes, completion over the paper's
// paths and ours.
#pragma once

#include "tetherplan/campaign/suite_report.hpp"

namespace tetherplan::campaign {

// results.csv: a line per plan and plant; results.md: a row per plan and the summary.  Throws
// Error(kUsage) for bad options.
SuiteReport RunSafetySuite(const SuiteOptions& options);

}  // namespace tetherplan::campaign
