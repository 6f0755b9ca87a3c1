#include <string>

#include "fuzz_targets.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/planner/motion_validity.hpp"
#include "tetherplan/planner/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto scene =
        tetherplan::planner::ParseSceneJson(std::string(reinterpret_cast<const char*>(data), size), "fuzz.json");
    // A parsed scene must be usable: check a fixed motion in it.
    (void)tetherplan::planner::CheckMotion(scene, {1.5, 1.0, -1.5}, {1.5, 1.0, 1.5});
  } catch (const tetherplan::Error&) {
  }
  return 0;
}
