// `tetherplan tune`: the controllers' parameters tuned by NLopt on simulated flights of the
// optimiser suite's studio missions (training seeds), and judged on held-apart seeds.
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "tetherplan/campaign/suites.hpp"
#include "tetherplan/planner/planner.hpp"
#include "output.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/planner/path_io.hpp"
#include "tetherplan/planner/tuning.hpp"

namespace tetherplan::cli {

int RunTune(const TuneArgs& args) {
  planner::TuningRequest request;
  if (!control::ParseControllerKind(args.controller.c_str(), &request.controller))
    throw Error(ErrorKind::kUsage, "--controller: '" + args.controller + "' is not composite, position or velocity");
  request.training_trials = args.trials;
  request.evaluation_trials = args.evaluation_trials;
  request.max_evaluations = args.evaluations;
  request.seed = args.seed;
  request.tune_plan_settings = !args.gains_only;
  // The studio-sized missions without obstacles (the long outdoor leg would dominate the time).
  for (const campaign::SuiteMission& m : campaign::OptimizerMissions())
    if (m.scene.obstacles.empty() && m.name != "outdoor_leg") request.paths.push_back(m.corners);
  {
    const std::string why = request.Validate();
    if (!why.empty()) throw Error(ErrorKind::kUsage, why);
  }
  if (!args.output.empty()) CheckWritable(args.output, {args.plant});
  if (!args.plant.empty())
    request.plant = model::ParsePlantParamsJson(planner::ReadTextFile(args.plant), args.plant);

  const planner::TuningResult r = planner::TuneController(request);
  using Json = nlohmann::ordered_json;
  Json doc;
  doc["format"] = "tetherplan-tuning";
  doc["controller"] = args.controller;
  doc["algorithm"] = r.algorithm;
  doc["status"] = r.status;
  doc["evaluations"] = r.evaluations;
  doc["gains_only"] = args.gains_only;
  doc["seed"] = args.seed;
  doc["training_trials_per_path"] = request.training_trials;
  doc["evaluation_trials_per_path"] = request.evaluation_trials;
  doc["parameters"] = Json::array();
  for (const auto& p : r.parameters)
    doc["parameters"].push_back(
        {{"name", p.name}, {"lower", p.lower}, {"upper", p.upper}, {"initial", p.initial}, {"tuned", p.tuned}});
  auto score = [](const planner::TuningScore& s) {
    return Json{{"objective", s.objective}, {"completion_rate", s.completion_rate}};  // per_trial: not kept
  };
  doc["training"] = {{"initial", score(r.training_initial)}, {"tuned", score(r.training_tuned)}};
  doc["held_apart"] = {{"initial", score(r.evaluation_initial)}, {"tuned", score(r.evaluation_tuned)}};
  doc["held_apart_gain"] = {{"mean", r.evaluation_gain}, {"standard_error", r.evaluation_gain_se}};
  doc["tuned_wins_on_held_apart_seeds"] = r.wins_on_evaluation;
  const std::string json = doc.dump(2) + "\n";
  if (args.output.empty()) {
    WriteStdout(json);
  } else {
    WriteFileAtomically(args.output, json, {args.plant});
  }
  std::cerr << r.BriefReport();
  return 0;
}

}  // namespace tetherplan::cli
