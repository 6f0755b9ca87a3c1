// docs/api.md's six steps for a mission planner, as one program the test suite builds and runs:
// read a path, plan it in a scene, check the result, simulate and read the metrics, export, and
// see it in 3-D.
// Usage: mission_planner PATH.csv SCENE.json OUT_DIR
#include <cmath>
#include <fstream>
#include <iostream>
#include <string>

#include "tetherplan/control/flight.hpp"
#include "tetherplan/control/metrics.hpp"
#include "tetherplan/mission/export.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/planner/flight_batch.hpp"
#include "tetherplan/planner/flight_judgement.hpp"
#include "tetherplan/planner/path_io.hpp"
#include "tetherplan/planner/planner.hpp"
#include "tetherplan/viewer/view_page.hpp"

namespace tp = tetherplan;

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: mission_planner PATH.csv SCENE.json OUT_DIR\n";
    return 64;
  }
  const std::string out_dir = argv[3];
  try {
    // [step 1: read a path]
    tp::planner::PlanRequest request;
    request.source = argv[1];
    request.path = tp::planner::ReadPathFile(argv[1]);  // CSV or JSON, reel frame (x east, y up, z north)
    request.scene = tp::planner::ParseSceneJson(tp::planner::ReadTextFile(argv[2]), argv[2]);
    // [end]

    // [step 2: plan]
    request.spacing = tp::planner::ParseSpacingSpec("optimized");  // Ipopt chooses the density
    request.planning = tp::planner::PlanningMode::kAuto;            // OMPL detours where a leg is not valid
    request.seed = 1;
    request.safety.trials = 200;  // every plan is flown 200 times before it is returned
    tp::planner::ConfigureOmpl(request.seed);
    const tp::planner::PlanResult result = tp::planner::MakePlan(request);
    // [end]

    // [step 3: check the result]
    const tp::planner::Plan& plan = result.plan;
    for (const std::string& w : result.warnings) std::cerr << "warning: " << w << "\n";
    std::cout << plan.waypoints.size() << " waypoints (" << plan.selected << "), predicted cross-track error "
              << plan.predicted.cross_track_error_m << " m; " << plan.safety.trials << " safety flights, "
              << plan.safety.collisions << " collisions, least UAV clearance " << plan.safety.uav.min << " m\n";
    if (plan.safety.collisions != 0) return 1;  // never happens: MakePlan throws kNoPlan instead
    // [end]

    // [step 4: simulate and read the metrics]
    const tp::model::PlantParams plant;  // the default plant; ParsePlantParamsJson reads another
    tp::control::FlightOptions options;
    options.executor.controller = plan.controller;
    options.executor.limits = tp::control::RateLimits::FromPlant(plant);
    // 20 flights, as `tetherplan simulate --trials 20 --seed 7` flies them, judged on the ground truth.
    const tp::planner::JudgedFlights flights =
        tp::planner::FlyJudged(plan, plan.scene, plant, options, 20, 7, /*keep_samples=*/false);
    const tp::control::AggregateMetrics metrics = tp::control::Aggregate(flights.metrics);
    const int completed = static_cast<int>(std::lround(metrics.completion_rate * 20));
    std::cout << completed << " of 20 flights completed, " << flights.collisions
              << " collided, mean cross-track error " << metrics.cross_track_error_mean_m << " m\n";
    // [end]

    // [step 5: export]
    tp::mission::ExportOptions site;
    site.site = {47.397742, 8.545594, 488.0, 0.0};  // the reel: latitude, longitude, m AMSL, heading of +z
    site.fence_radius_m = plan.scene.max_length_m;
    const std::string qgc = tp::mission::ExportPlan(plan, site, tp::mission::ExportFormat::kQgc);
    std::cout << "QGroundControl plan: " << qgc.size() << " bytes\n";
    // [end]
    // [step 6: see it in 3-D]
    tp::viewer::ViewInput view;  // the page `tetherplan simulate --view` writes (docs/viewer.md)
    view.title = "box_across";
    view.plan = plan;
    view.scene = plan.scene;
    view.trials = tp::viewer::TrialViewsOf(
        tp::planner::FlyJudged(plan, plan.scene, plant, options, 5, 7, /*keep_samples=*/true));
    std::ofstream(out_dir + "/mission.html") << tp::viewer::ViewPageHtml(view);
    // [end]
    const tp::mission::Mission back = tp::mission::ReadQgcPlan(qgc, "mission.plan");
    std::ifstream page(out_dir + "/mission.html");
    const std::string html((std::istreambuf_iterator<char>(page)), std::istreambuf_iterator<char>());
    return completed == 20 && flights.collisions == 0 && back.waypoints.size() == plan.waypoints.size() &&
                   html.find("tetherplan-data") != std::string::npos
               ? 0
               : 1;
  } catch (const tp::Error& e) {
    std::cerr << "error: " << e.what() << "\n";
    return tp::ExitCode(e.kind());
  }
}
