// `tetherplan view PLAN.json [--trajectory CSV] [--scene FILE] [--metrics FILE] -o view.html`:
// the plan, its scene and its flights as one self-contained 3-D page (docs/viewer.md).
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "output.hpp"
#include "view_command.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/planner/path_io.hpp"
#include "tetherplan/planner/planner.hpp"
#include "tetherplan/viewer/flight_files.hpp"
#include "tetherplan/viewer/view_page.hpp"

namespace tetherplan::cli {

namespace {
// A trajectory of 100 trials of a minute at 120 Hz is about 110 MB.
constexpr std::size_t kMaxTrajectoryBytes = std::size_t{1} << 30;

std::string FileName(const std::string& path) { return std::filesystem::path(path).filename().string(); }
}  // namespace

void WriteViewPage(const std::string& path, viewer::ViewInput input, const std::vector<std::string>& inputs) {
  viewer::ComputeMissingFigures(input);
  viewer::ViewSummary summary;
  const std::string page = viewer::ViewPageHtml(input, {}, &summary);
  WriteFileAtomically(path, page, inputs);
  std::cerr << "tetherplan: wrote " << path << " (" << input.plan.waypoints.size() << " waypoints, "
            << input.scene.obstacles.size() << " obstacles, " << summary.trials << " trials";
  if (summary.stride > 1)
    std::cerr << ", 1 in " << summary.stride << " of " << summary.samples << " samples drawn";
  std::cerr << ", " << Fixed(static_cast<double>(summary.bytes) / 1e6, 1) << " MB)\n";
}

int RunView(const ViewArgs& args) {
  const std::vector<std::string> inputs{args.plan, args.trajectory, args.scene, args.metrics};
  CheckWritable(args.output, inputs);
  viewer::ViewInput input;
  input.plan = planner::ParsePlanJson(planner::ReadTextFile(args.plan), args.plan);
  input.scene = input.plan.scene;
  if (!args.scene.empty()) input.scene = planner::ParseSceneJson(planner::ReadTextFile(args.scene), args.scene);
  input.title = FileName(args.plan);
  input.subtitle = std::string(control::ToString(input.plan.controller)) + " control, " +
                   std::to_string(input.plan.waypoints.size()) + " waypoints";
  std::vector<viewer::TrialView> trials;
  if (!args.trajectory.empty()) {
    trials = viewer::ParseTrajectoryCsv(planner::ReadTextFile(args.trajectory, kMaxTrajectoryBytes), args.trajectory);
    input.subtitle += "; flights from " + FileName(args.trajectory);
  }
  if (!args.metrics.empty()) {
    const auto metrics = viewer::ParseMetricsJson(planner::ReadTextFile(args.metrics), args.metrics);
    trials = viewer::JoinMetrics(std::move(trials), metrics);
    input.measured_source = FileName(args.metrics);
  } else {
    input.measured_source = "computed from the trajectory";
  }
  input.trials = std::move(trials);
  WriteViewPage(args.output, std::move(input), inputs);
  return 0;
}

}  // namespace tetherplan::cli
