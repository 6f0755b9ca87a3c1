#include "paper_suite.hpp"

namespace tetherplan::cli {

const std::vector<double>& PaperIntervals() {
  static const std::vector<double> intervals{0.2, 0.5, 1.0, 1.5, 3.0};
  return intervals;
}

const std::vector<PaperPath>& PaperPaths() {
  // Reconstructions consistent with Sec. IV's words in the 4 x 4 x 2.5 m studio, reel at the
  // centre (data/README.md).
  static const std::vector<PaperPath> paths{
      {"path1",
       "a 3 m horizontal leg, a 90 deg turn, an ascending leg with a 3 m horizontal projection",
       {{1.5, 1.0, -1.5}, {1.5, 1.0, 1.5}, {-1.5, 2.0, 1.5}},
       {31, 13, 7, 5, 3}},
      {"path2",
       "a 3 m horizontal line passing directly above the reel, first to third quadrant of x-z",
       {{1.06, 1.5, 1.06}, {-1.06, 1.5, -1.06}},
       {16, 7, 4, 3, 2}},
  };
  return paths;
}

std::vector<Experiment> PaperExperiments() {
  using control::ControllerKind;
  std::vector<Experiment> out;
  auto add = [&](int path, ControllerKind c, bool in_paper) {
    for (double h : PaperIntervals()) out.push_back({path, c, h, in_paper});
  };
  add(0, ControllerKind::kPosition, true);
  add(0, ControllerKind::kVelocity, true);
  add(1, ControllerKind::kPosition, true);
  add(1, ControllerKind::kVelocity, false);
  add(0, ControllerKind::kComposite, false);
  add(1, ControllerKind::kComposite, false);
  return out;
}

}  // namespace tetherplan::cli
