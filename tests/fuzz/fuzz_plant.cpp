#include <string>

#include "fuzz_targets.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/model/plant.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto params =
        tetherplan::model::ParsePlantParamsJson(std::string(reinterpret_cast<const char*>(data), size), "fuzz.json");
    // Accepted parameters must give a plant that steps.
    tetherplan::model::Plant plant(params);
    plant.Reset({2.0, 0.3, 0.0}, 1);
    plant.Command({0.1, 0.1, 0.1});
    for (int i = 0; i < 100; ++i) plant.Step();
    (void)plant.Sense();
  } catch (const tetherplan::Error&) {
  }
  return 0;
}
