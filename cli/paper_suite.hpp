// The paper's experiments (Sec. IV), embedded so that `tetherplan bench` and `./run.sh` need no
// data files.  data/paths/ holds the same paths as CSV, with their provenance in data/README.md.
#pragma once

#include <string>
#include <vector>

#include "tetherplan/control/waypoint.hpp"
#include "tetherplan/model/polyline.hpp"

namespace tetherplan::cli {

struct PaperPath {
  std::string name;  // "path1", "path2"
  std::string description;
  model::Polyline corners;                 // reel frame
  std::vector<int> paper_waypoint_counts;  // at the paper's five intervals
};

// The paper's five waypoint intervals, dense to sparse (m, horizontal projection).
const std::vector<double>& PaperIntervals();
const std::vector<PaperPath>& PaperPaths();

struct Experiment {
  int path = 0;  // index into PaperPaths()
  control::ControllerKind controller = control::ControllerKind::kPosition;
  double interval_m = 0.0;
  bool in_paper = true;  // false for the runs the paper did not fly (velocity on path 2, composite)
};

// Path 1 with both primitives, path 2 with position control (the paper's two sets), then velocity
// control on path 2 (the singular case the paper describes) and the composite on both paths.
std::vector<Experiment> PaperExperiments();

}  // namespace tetherplan::cli
