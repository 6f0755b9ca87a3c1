// Input paths (CSV and JSON), then the whole plan pipeline on what parses: merging, limits,
// uniform spacing, mode assignment (no planning, no prediction: those are not parsers).
#include <string>

#include "fuzz_targets.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/planner/path_io.hpp"
#include "tetherplan/planner/planner.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    tetherplan::planner::PlanRequest request;
    request.path = tetherplan::planner::ParsePath(text, size % 2 ? "fuzz.json" : "fuzz.csv");
    request.spacing = tetherplan::planner::ParseSpacingSpec("uniform:0.5");
    request.planning = tetherplan::planner::PlanningMode::kOff;
    request.prediction_trials = 0;
    request.safety.trials = 0;  // the parsers and the planner's checks are fuzzed, not the flights
    (void)tetherplan::planner::PlanToJson(tetherplan::planner::MakePlan(request).plan);
  } catch (const tetherplan::Error&) {
  }
  return 0;
}
