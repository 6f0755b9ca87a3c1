// What the built-in suites (bench --suite paper, optimizer, safety) take and give: the trials,
// the seed and the plant they fly in, and their results as text (results.{csv,json,md} and the
// figures and pages beside them) for the caller to write.  The suites' missions and plants are in
// suites.hpp; each suite is run by its own file (paper_suite.hpp, optimizer_suite.hpp,
// safety_suite.hpp).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "tetherplan/model/plant_params.hpp"

namespace tetherplan::campaign {

struct SuiteOptions {
  int trials = 3;  // per configuration (the optimizer suite: per selection and per evaluation set)
  std::uint64_t seed = 1;
  model::PlantParams plant;  // the plant flown (the optimizer and safety suites derive their judging plants from it)
  std::string plant_file;    // where it came from, for the reports; empty: the default plant
  bool views = false;        // the paper suite: a 3-D page per run, every trial (views/NAME.html)
  std::function<void(int done, int total)> progress;
  std::function<void(const std::string& message)> log;  // "path1: optimised (uniform:0.5, 31 waypoints)"

  // Throws Error(kUsage) for trials outside [1, 100000].
  void Validate() const;
};

struct SuiteFile {
  std::string name;  // relative to the output directory ("accuracy_path1.svg", "views/path1_position_0.2.html")
  std::string text;
};

struct SuiteReport {
  std::string csv, json, markdown;  // results.{csv,json,md}
  std::vector<SuiteFile> files;     // figures and pages, in a fixed order
  std::string also;                 // what the files are, for the "wrote" line: " and the SVG figures"
};

// "the default plant", or "`FILE` (kinematic|dynamic model)".
std::string PlantLabel(const SuiteOptions& o);

}  // namespace tetherplan::campaign
