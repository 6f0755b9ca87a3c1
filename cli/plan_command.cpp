// `tetherplan plan INPUT`: a Cartesian path in, a waypoint plan out.
#include <cmath>
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "tetherplan/planner/plant_aware_model.hpp"
#include "output.hpp"
#include "tetherplan/viewer/svg_figures.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/planner/path_io.hpp"
#include "tetherplan/planner/planner.hpp"

namespace tetherplan::cli {

namespace {

// The weights of the front: a decade either side of the default 0.01 m/deg.
std::vector<double> ParetoWeights() { return {0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1}; }

std::string SvgBeside(const std::string& csv) {
  const std::string ext = ".csv";
  if (csv.size() > ext.size() && csv.compare(csv.size() - ext.size(), ext.size(), ext) == 0)
    return csv.substr(0, csv.size() - ext.size()) + ".svg";
  return csv + ".svg";
}

std::string ParetoCsv(const std::vector<planner::ParetoPoint>& front) {
  std::string s =
      "smoothness_weight_m_per_deg,waypoints,model_cross_track_error_m,model_angular_difference_deg,"
      "cross_track_error_m,angular_difference_deg,completion_rate\n";
  for (const auto& p : front)
    s += Fixed(p.smoothness_weight_m_per_deg, 4) + "," + std::to_string(p.waypoints) + "," +
         Fixed(p.model_cross_track_error_m, 4) + "," + Fixed(p.model_angular_difference_deg, 3) + "," +
         Fixed(p.cross_track_error_m, 4) + "," + Fixed(p.angular_difference_deg, 3) + "," +
         Fixed(p.completion_rate, 3) + "\n";
  return s;
}

std::string ParetoSvg(const std::vector<planner::ParetoPoint>& front) {
  viewer::Series model{"predicted (model)", {}, {}}, flown{"flown (band of plants)", {}, {}};
  for (const auto& p : front) {
    model.x.push_back(p.model_angular_difference_deg);
    model.y.push_back(p.model_cross_track_error_m);
    flown.x.push_back(p.angular_difference_deg);
    flown.y.push_back(p.cross_track_error_m);
  }
  return viewer::LineChartSvg("Pareto front over the smoothness weight (0.001 to 0.1 m/deg)", "angular difference, mean (deg)",
                      "cross-track error, mean (m)", {model, flown});
}

// "; 200 safety flights, 0 collisions, least clearance UAV 0.21 m, tether 0.35 m"
std::string SafetySummary(const planner::SafetyRecord& s) {
  if (!s.has || s.trials == 0) return "; not verified in flight";
  std::string out =
      "; " + std::to_string(s.trials) + " safety flights, " + std::to_string(s.collisions) + " collisions";
  if (std::isfinite(s.uav.min))
    out += ", least clearance UAV " + Fixed(s.uav.min, 3) + " m, tether " + Fixed(s.tether.min, 3) + " m";
  return out;
}

// plan --verbose: the safety verification leg by leg.
std::string SafetyReport(const planner::SafetyRecord& s) {
  std::ostringstream os;
  if (!s.has || s.trials == 0) return "safety: not verified (--safety-trials 0)\n";
  os << "safety: " << s.trials << " flights over " << s.plants << " plants (band " << Fixed(s.band_fraction, 2)
     << "), plan " << s.rounds << ", " << s.collisions << " collisions, completed "
     << Fixed(100.0 * s.completion_rate, 1) << " %\n";
  for (const planner::LegSafety& l : s.legs) {
    os << "  leg " << l.leg << ": margin " << Fixed(l.margin_m, 3) << " m, deviation " << Fixed(l.deviation_m, 3)
       << " m at one flight in " << std::lround(1.0 / s.tail_probability) << " (largest " << Fixed(l.deviation_max_m, 3)
       << " m)";
    if (std::isfinite(l.uav_clearance_min_m))
      os << ", least clearance UAV " << Fixed(l.uav_clearance_min_m, 3) << " m, tether "
         << Fixed(l.tether_clearance_min_m, 3) << " m, extrapolated " << Fixed(l.clearance_low_m, 3) << " m";
    os << "\n";
  }
  for (const planner::CornerSafety& c : s.corners)
    if (std::isfinite(c.clearance_min_m))
      os << "  waypoint " << c.corner << " (input corner): least clearance within 1 m " << Fixed(c.clearance_min_m, 3)
         << " m, extrapolated " << Fixed(c.clearance_low_m, 3) << " m\n";
  return os.str();
}

// --planner, --planning-iterations and --planning-time (checked again, with the rest, by
// PlanRequest::Validate).
planner::DetourOptions DetourOptionsOf(const PlanArgs& args) {
  planner::DetourOptions detour;
  if (!planner::ParsePlannerKind(args.planner, &detour.planner))
    throw Error(ErrorKind::kUsage, "--planner: '" + args.planner + "' is not rrtconnect, rrtstar, bitstar or prmstar");
  if (args.planning_iterations < 1 || args.planning_iterations > 100000000)
    throw Error(ErrorKind::kUsage, "--planning-iterations: " + std::to_string(args.planning_iterations) +
                                       " must be within [1, 100000000]");
  detour.iterations = static_cast<unsigned>(args.planning_iterations);
  detour.time_limit_s = args.planning_time_s;
  return detour;
}

}  // namespace

int RunPlan(const PlanArgs& args) {
  // Before anything else touches OMPL: its seed only takes effect before its first random number.
  planner::ConfigureOmpl(args.seed);
  planner::PlanRequest request;
  // Options first: a usage error is reported before any file is read.
  if (!control::ParseControllerKind(args.controller.c_str(), &request.controller))
    throw Error(ErrorKind::kUsage, "--controller: '" + args.controller + "' is not composite, position or velocity");
  if (!planner::ParsePlanningMode(args.planning.c_str(), &request.planning))
    throw Error(ErrorKind::kUsage, "--planning: '" + args.planning + "' is not auto or off");
  if (!planner::ParseTetherContactMode(args.tether_contact.c_str(), &request.tether_contact))
    throw Error(ErrorKind::kUsage, "--tether-contact: '" + args.tether_contact + "' is not forbid or allow");
  request.flight.edge_friction = args.edge_friction;
  if (const std::string why = request.flight.Validate(); !why.empty()) throw Error(ErrorKind::kUsage, "--" + why);
  request.spacing = planner::ParseSpacingSpec(args.spacing);
  request.detour = DetourOptionsOf(args);
  request.smoothness_weight_m_per_deg = args.smoothness_weight;
  request.seed = args.seed;
  if (args.max_speed_given) request.optimizer.bounds.max_speed_mps = args.max_speed;
  request.optimizer.band.fraction = args.plant_band;
  if (args.plant_band == 0.0) request.optimizer.band.plants = 1;
  request.optimizer.verification_trials = args.verification_trials;
  request.safety.trials = args.safety_trials;
  request.optimizer.min_verification_trials =
      std::min(request.optimizer.min_verification_trials, std::max(1, args.verification_trials));
  if (!args.pareto.empty()) {
    if (request.spacing.kind != planner::SpacingSpec::Kind::kOptimized)
      throw Error(ErrorKind::kUsage, "--pareto needs --spacing optimized (the front is the optimiser's)");
    request.pareto_weights = ParetoWeights();
  }
  if (const std::string why = request.Validate(); !why.empty()) throw Error(ErrorKind::kUsage, why);
  const std::vector<std::string> inputs{args.input, args.scene, args.plant, args.model};
  if (!args.output.empty()) CheckWritable(args.output, inputs);
  if (!args.pareto.empty()) {
    CheckWritable(args.pareto, inputs);
    CheckWritable(SvgBeside(args.pareto), inputs);
  }

  request.path = planner::ReadPathFile(args.input);
  request.source = args.input;
  if (!args.scene.empty()) request.scene = planner::ParseSceneJson(planner::ReadTextFile(args.scene), args.scene);
  if (!args.plant.empty()) {
    request.plant = model::ParsePlantParamsJson(planner::ReadTextFile(args.plant), args.plant);
    // The default top speed is what the plant's reel can follow.
    if (!args.max_speed_given) request.optimizer.bounds.max_speed_mps = request.plant.max_length_rate_mps;
  }

  planner::PlantAwareModel model;
  if (!args.model.empty()) {
    model = planner::ParsePlantAwareModelJson(planner::ReadTextFile(args.model), args.model);
    if (model.plant_model != request.plant.model)
      throw Error(ErrorKind::kMalformedInput, args.model + ": a " + model::ToString(model.plant_model) +
                                                  " model, but the plant is " + model::ToString(request.plant.model));
    request.optimizer.model = &model;
  }

  if (args.verbose) request.log = [](const std::string& line) { std::cerr << line << "\n"; };
  const planner::PlanResult result = planner::MakePlan(request);
  if (args.verbose) std::cerr << SafetyReport(result.plan.safety);
  for (const auto& w : result.warnings) std::cerr << "warning: " << w << "\n";
  if (args.verbose && request.spacing.kind == planner::SpacingSpec::Kind::kOptimized)
    std::cerr << result.optimizer.BriefReport();
  const std::string json = planner::PlanToJson(result.plan);
  if (!args.pareto.empty()) {
    WriteFileAtomically(args.pareto, ParetoCsv(result.pareto), inputs);
    WriteFileAtomically(SvgBeside(args.pareto), ParetoSvg(result.pareto), inputs);
  }
  if (args.output.empty()) {
    WriteStdout(json);
  } else {
    WriteFileAtomically(args.output, json, {args.input, args.scene});
    std::cerr << "tetherplan: wrote " << args.output << " (" << result.plan.waypoints.size()
              << " waypoints, predicted cross-track error " << Fixed(result.plan.predicted.cross_track_error_m, 3)
              << " m, J " << Fixed(result.plan.predicted.objective, 4) << SafetySummary(result.plan.safety) << ")\n";
  }
  return 0;
}

}  // namespace tetherplan::cli
