// `tetherplan plan INPUT`: a Cartesian path in, a waypoint plan out.
#include <iostream>

#include "commands.hpp"
#include "output.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/planner/path_io.hpp"
#include "tetherplan/planner/planner.hpp"

namespace tetherplan::cli {

int RunPlan(const PlanArgs& args) {
  // Before anything else touches OMPL: its seed only takes effect before its first random number.
  planner::ConfigureOmpl(args.seed);
  planner::PlanRequest request;
  // Options first: a usage error is reported before any file is read.
  if (!control::ParseControllerKind(args.controller.c_str(), &request.controller))
    throw Error(ErrorKind::kUsage, "--controller: '" + args.controller + "' is not composite, position or velocity");
  if (args.planning == "auto")
    request.planning = planner::PlanningMode::kAuto;
  else if (args.planning == "off")
    request.planning = planner::PlanningMode::kOff;
  else
    throw Error(ErrorKind::kUsage, "--planning: '" + args.planning + "' is not auto or off");
  request.spacing = planner::ParseSpacingSpec(args.spacing);
  if (!planner::ParsePlannerKind(args.planner, &request.detour.planner))
    throw Error(ErrorKind::kUsage, "--planner: '" + args.planner + "' is not rrtconnect, rrtstar, bitstar or prmstar");
  request.detour.time_limit_s = args.planning_time_s;
  request.smoothness_weight_m_per_deg = args.smoothness_weight;
  request.seed = args.seed;
  {
    const std::string why = request.Validate();
    if (!why.empty()) throw Error(ErrorKind::kUsage, why);
  }
  if (!args.output.empty()) CheckWritable(args.output, {args.input, args.scene});

  request.path = planner::ReadPathFile(args.input);
  request.source = args.input;
  if (!args.scene.empty()) request.scene = planner::ParseSceneJson(planner::ReadTextFile(args.scene), args.scene);

  const planner::PlanResult result = planner::MakePlan(request);
  for (const auto& w : result.warnings) std::cerr << "warning: " << w << "\n";
  const std::string json = planner::PlanToJson(result.plan);
  if (args.output.empty()) {
    WriteStdout(json);
  } else {
    WriteFileAtomically(args.output, json, {args.input, args.scene});
    std::cerr << "tetherplan: wrote " << args.output << " (" << result.plan.waypoints.size()
              << " waypoints, predicted cross-track error " << Fixed(result.plan.predicted.cross_track_error_m, 3)
              << " m)\n";
  }
  return 0;
}

}  // namespace tetherplan::cli
