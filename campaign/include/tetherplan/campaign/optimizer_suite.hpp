// `bench --suite optimizer`: the optimised plan proven in flight against the fifteen plans a user
// could pick (the paper's five densities with position, velocity or composite control), on the
// suite's eight missions and in four plants (suites.hpp).  The fifteen are chosen in hindsight in
// the judging plant on selection seeds and measured with the optimised plan on evaluation seeds;
// the optimiser itself only ever sees the default plant and its band.
#pragma once

#include "tetherplan/campaign/suite_report.hpp"

namespace tetherplan::campaign {

// `trials` selection and `trials` evaluation flights per plan and plant, on common random numbers;
// the judging plants derive from `plant`.  results.csv: a line per mission, plant and plan;
// results.md: the tables per plant and the tally.  Throws Error(kUsage) for bad options.
SuiteReport RunOptimizerSuite(const SuiteOptions& options);

}  // namespace tetherplan::campaign
