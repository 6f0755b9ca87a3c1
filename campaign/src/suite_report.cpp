#include "tetherplan/campaign/suite_report.hpp"

#include "tetherplan/model/error.hpp"

namespace tetherplan::campaign {

void SuiteOptions::Validate() const {
  if (trials < 1 || trials > 100000)
    throw Error(ErrorKind::kUsage, "trials " + std::to_string(trials) + " must be within [1, 100000]");
  const std::string bad = plant.Validate();
  if (!bad.empty()) throw Error(ErrorKind::kMalformedInput, (plant_file.empty() ? std::string("plant") : plant_file) + ": " + bad);
}

std::string PlantLabel(const SuiteOptions& o) {
  if (o.plant_file.empty()) return "the default plant";
  return "`" + o.plant_file + "` (" + model::ToString(o.plant.model) + " model)";
}

}  // namespace tetherplan::campaign
