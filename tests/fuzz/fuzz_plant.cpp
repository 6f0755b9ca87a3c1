#include <string>

#include "fuzz_targets.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/model/plant.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto params =
        tetherplan::model::ParsePlantParamsJson(std::string(reinterpret_cast<const char*>(data), size), "fuzz.json");
    // Accepted parameters must give a plant that steps.
    const auto plant_ptr = tetherplan::model::MakePlant(params);
    tetherplan::model::Plant& plant = *plant_ptr;
    plant.Reset({2.0, 0.3, 0.0}, 1);
    plant.Command({0.1, 0.1, 0.1});
    for (int i = 0; i < 300; ++i) plant.Step();
    (void)plant.Sense();
    // Either model: the physics stays finite for every accepted configuration.
    if (!plant.Position().allFinite()) __builtin_trap();
  } catch (const tetherplan::Error&) {
  }
  return 0;
}
