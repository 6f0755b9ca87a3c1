#include <string>

#include "fuzz_targets.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/planner/plan.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto plan =
        tetherplan::planner::ParsePlanJson(std::string(reinterpret_cast<const char*>(data), size), "fuzz.json");
    (void)tetherplan::planner::PlanToJson(plan);
  } catch (const tetherplan::Error&) {
  }
  return 0;
}
