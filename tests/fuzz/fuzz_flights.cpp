// The flight files the view page reads back: the trajectory CSV and the metrics JSON.
#include <string>

#include "fuzz_targets.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/viewer/flight_files.hpp"
#include "tetherplan/viewer/view_page.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<tetherplan::viewer::TrialView> trials;
  try {
    trials = tetherplan::viewer::ParseTrajectoryCsv(text, "fuzz.csv");
  } catch (const tetherplan::Error&) {
  }
  try {
    trials = tetherplan::viewer::JoinMetrics(trials, tetherplan::viewer::ParseMetricsJson(text, "fuzz.json"));
  } catch (const tetherplan::Error&) {
  }
  if (!trials.empty()) {
    tetherplan::viewer::ViewInput input;
    input.trials = trials;
    tetherplan::viewer::ComputeMissingFigures(input);
    (void)tetherplan::viewer::ViewPageHtml(input);
  }
  return 0;
}
