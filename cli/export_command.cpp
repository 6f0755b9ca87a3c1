// `tetherplan export`: a plan for ground stations and autopilots (docs/export.md).
#include <iostream>

#include "commands.hpp"
#include "output.hpp"
#include "tetherplan/mission/export.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/planner/path_io.hpp"
#include "tetherplan/planner/planner.hpp"

namespace tetherplan::cli {

int RunExport(const ExportArgs& args) {
  mission::ExportFormat format;
  if (!mission::ParseExportFormat(args.format, &format))
    throw Error(ErrorKind::kUsage, "--format: '" + args.format + "' is not qgc, mavlink-csv, geojson or csv");
  mission::ExportOptions options;
  options.site = {args.reel_lat, args.reel_lon, args.reel_alt, args.reel_heading};
  const std::string why = options.site.Validate();
  if (!why.empty()) throw Error(ErrorKind::kUsage, why);
  if (!args.output.empty()) CheckWritable(args.output, {args.plan});

  const planner::Plan plan = planner::ParsePlanJson(planner::ReadTextFile(args.plan), args.plan);
  // A plan file is input too: its waypoints within the plan's scene and the plant's limits (exit 3).
  const model::PlantParams plant;
  planner::CheckPlanWithinLimits(plan, plan.scene, plant, args.plan);
  options.fence_radius_m = plan.has_scene ? plan.scene.max_length_m : plant.max_length_m;

  const std::string text = mission::ExportPlan(plan, options, format);
  if (args.output.empty()) {
    WriteStdout(text);
  } else {
    WriteFileAtomically(args.output, text, {args.plan});
    std::cerr << "tetherplan: wrote " << args.output << " (" << mission::ToString(format) << ", "
              << plan.waypoints.size() << " waypoints, reel at " << Fixed(args.reel_lat, 7) << ", "
              << Fixed(args.reel_lon, 7) << ", " << Fixed(args.reel_alt, 2) << " m)\n";
  }
  return 0;
}

}  // namespace tetherplan::cli
