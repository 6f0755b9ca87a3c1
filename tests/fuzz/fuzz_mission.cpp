#include <string>

#include "fuzz_targets.hpp"
#include "tetherplan/mission/export.hpp"
#include "tetherplan/model/error.hpp"

// The mission read-back: the same bytes as a QGroundControl .plan and as QGC WPL 110.
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)tetherplan::mission::ReadQgcPlan(text, "fuzz.plan");
  } catch (const tetherplan::Error&) {
  }
  try {
    (void)tetherplan::mission::ReadMavlinkCsv(text, "fuzz.waypoints");
  } catch (const tetherplan::Error&) {
  }
  return 0;
}
