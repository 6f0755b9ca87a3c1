// tetherplan: plan, simulate and benchmark tethered-UAV paths.  Exit codes are the contract's.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <iostream>
#include <new>

#include "bench_options.hpp"
#include "calibrate_options.hpp"
#include "campaign_command.hpp"
#include "commands.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/tetherplan.hpp"

namespace {

int Fail(const std::string& message, int code) {
  std::cerr << "error: " << message << "\n";
  return code;
}

// tetherplan plan's options; *max_speed is --max-speed (given or not).
CLI::App* AddPlan(CLI::App& app, tetherplan::cli::PlanArgs& plan, CLI::Option** max_speed_out) {
  CLI::App* plan_cmd = app.add_subcommand("plan", "a Cartesian path in, an optimised waypoint plan out");
  plan_cmd->add_option("INPUT", plan.input, "path file (CSV x,y,z or JSON)")->required();
  plan_cmd->add_option("-o,--output", plan.output, "plan file (default: stdout)");
  plan_cmd->add_option("--scene", plan.scene, "scene JSON (limits, singular cone, obstacles)");
  plan_cmd->add_option("--controller", plan.controller, "composite|position|velocity")->capture_default_str();
  plan_cmd->add_option("--spacing", plan.spacing, "optimized|uniform:H (H in metres)")->capture_default_str();
  plan_cmd->add_option("--planning", plan.planning, "auto|off")->capture_default_str();
  plan_cmd->add_option("--tether-contact", plan.tether_contact,
                       "forbid|allow: allow lets the tether wrap round obstacle edges to reach corners behind them")
      ->capture_default_str();
  plan_cmd->add_option("--edge-friction", plan.edge_friction,
                       "contact plans in the dynamic plant: the tether's friction coefficient at an edge, in [0, 2]")
      ->capture_default_str();
  plan_cmd->add_option("--smoothness-weight", plan.smoothness_weight, "w of J = CTE + w * angle (m/deg)")
      ->capture_default_str();
  plan_cmd->add_option("--seed", plan.seed, "random seed")->capture_default_str();
  plan_cmd->add_option("--planner", plan.planner, "rrtconnect|rrtstar|bitstar|prmstar (detours)")
      ->capture_default_str();
  plan_cmd
      ->add_option("--planning-iterations", plan.planning_iterations,
                   "budget per detour: RRTConnect's iterations (the same plan on any machine)")
      ->capture_default_str();
  plan_cmd
      ->add_option("--planning-time", plan.planning_time_s,
                   "wall-clock guard per detour (s); a detour it stops may differ between machines")
      ->capture_default_str();
  plan_cmd->add_option("--plant", plan.plant, "plant parameters JSON to optimise for (as simulate --plant)");
  plan_cmd->add_option("--pareto", plan.pareto, "write the Pareto front over the smoothness weight (CSV, SVG beside)");
  CLI::Option* max_speed =
      plan_cmd->add_option("--max-speed", plan.max_speed, "highest speed a leg may be given (m/s; default: the reel's)");
  plan_cmd->add_option("--model", plan.model,
                       "plant-aware prediction model JSON, made by tetherplan calibrate (default: the shipped one)");
  plan_cmd->add_option("--plant-band", plan.plant_band, "optimise over plants off --plant by up to this fraction")
      ->capture_default_str();
  plan_cmd->add_option("--verify-trials", plan.verification_trials, "simulated trials per verified candidate")
      ->capture_default_str();
  plan_cmd->add_option("--safety-trials", plan.safety_trials,
                       "flights of the finished plan over the plant band before it is written (0: none)")
      ->capture_default_str();
  plan_cmd->add_flag("--verbose", plan.verbose, "the optimiser's report and wall times on stderr");
  *max_speed_out = max_speed;
  return plan_cmd;
}

CLI::App* AddSimulate(CLI::App& app, tetherplan::cli::SimulateArgs& sim) {
  CLI::App* sim_cmd = app.add_subcommand("simulate", "fly a plan in the simulated tether plant");
  sim_cmd->add_option("PLAN", sim.plan, "plan JSON written by tetherplan plan")->required();
  sim_cmd->add_option("--trials", sim.trials, "number of trials")->capture_default_str();
  sim_cmd->add_option("--seed", sim.seed, "random seed")->capture_default_str();
  sim_cmd->add_option("--trajectory", sim.trajectory, "trajectory CSV to write");
  sim_cmd->add_option("--metrics", sim.metrics, "metrics JSON to write");
  sim_cmd->add_option("--plant", sim.plant, "plant parameters JSON");
  sim_cmd->add_option("--scene", sim.scene, "judge the flights against this scene (default: the plan's own)");
  sim_cmd
      ->add_option("--velocity-form", sim.velocity_form,
                   "paper (Eq. 10 exactly) | dls (damped least squares near the apex)")
      ->capture_default_str();
  sim_cmd->add_option("--edge-friction", sim.edge_friction,
                      "contact plans in the dynamic plant: the tether's friction coefficient at an edge, in [0, 2]")
      ->capture_default_str();
  sim_cmd->add_option("--view", sim.view, "write the 3-D page of the plan and these flights (HTML)");
  return sim_cmd;
}

CLI::App* AddTune(CLI::App& app, tetherplan::cli::TuneArgs& tune) {
  CLI::App* tune_cmd = app.add_subcommand("tune", "tune the controllers' parameters on simulated flights (NLopt)");
  tune_cmd->add_option("--controller", tune.controller, "composite|position|velocity")->capture_default_str();
  tune_cmd->add_option("--evaluations", tune.evaluations, "NLopt's budget of objective evaluations")
      ->capture_default_str();
  tune_cmd->add_option("--trials", tune.trials, "training trials per path and evaluation")->capture_default_str();
  tune_cmd->add_option("--evaluation-trials", tune.evaluation_trials, "trials per path on the held-apart seeds")
      ->capture_default_str();
  tune_cmd->add_option("--seed", tune.seed, "random seed")->capture_default_str();
  tune_cmd->add_option("--plant", tune.plant, "plant parameters JSON");
  tune_cmd->add_option("-o,--output", tune.output, "tuning record JSON (default: stdout)");
  tune_cmd->add_flag("--gains-only", tune.gains_only, "tune the gains only (speed 0.3 m/s, radius 0.4 m kept)");
  return tune_cmd;
}

CLI::App* AddExport(CLI::App& app, tetherplan::cli::ExportArgs& exp) {
  CLI::App* export_cmd =
      app.add_subcommand("export", "write a plan for ground stations and autopilots (QGroundControl, MAVLink)");
  export_cmd->add_option("PLAN", exp.plan, "plan JSON written by tetherplan plan")->required();
  export_cmd->add_option("--format", exp.format, "qgc | mavlink-csv | geojson | csv")->required();
  export_cmd->add_option("--reel-lat", exp.reel_lat, "the reel's latitude, degrees (WGS84)")->required();
  export_cmd->add_option("--reel-lon", exp.reel_lon, "the reel's longitude, degrees (WGS84)")->required();
  export_cmd->add_option("--reel-alt", exp.reel_alt, "the reel's altitude, metres AMSL")->required();
  export_cmd
      ->add_option("--reel-heading-deg", exp.reel_heading,
                   "compass direction of the reel frame's +z, degrees clockwise from north")
      ->capture_default_str();
  export_cmd->add_option("-o,--output", exp.output, "output file (default: stdout)");
  return export_cmd;
}

CLI::App* AddView(CLI::App& app, tetherplan::cli::ViewArgs& view) {
  CLI::App* view_cmd =
      app.add_subcommand("view", "a self-contained 3-D page of a plan, its scene and its flights (HTML)");
  view_cmd->add_option("PLAN", view.plan, "plan JSON written by tetherplan plan")->required();
  view_cmd->add_option("--trajectory", view.trajectory, "trajectory CSV written by tetherplan simulate");
  view_cmd->add_option("--scene", view.scene, "scene JSON (default: the plan's own)");
  view_cmd->add_option("--metrics", view.metrics, "metrics JSON written by tetherplan simulate");
  view_cmd->add_option("-o,--output", view.output, "the page to write (HTML)")->required();
  return view_cmd;
}

}  // namespace

int main(int argc, char** argv) {
  using tetherplan::cli::BenchArgs;
  using tetherplan::cli::PlanArgs;
  using tetherplan::cli::SimulateArgs;

  CLI::App app{"tetherplan: plans and executes paths for tethered UAVs"};
  app.set_version_flag("--version", std::string("tetherplan ") + tetherplan::kVersion);
  app.require_subcommand(1);

  PlanArgs plan;
  CLI::Option* max_speed = nullptr;
  CLI::App* plan_cmd = AddPlan(app, plan, &max_speed);
  SimulateArgs sim;
  CLI::App* sim_cmd = AddSimulate(app, sim);
  tetherplan::cli::TuneArgs tune;
  CLI::App* tune_cmd = AddTune(app, tune);
  tetherplan::cli::ExportArgs exp;
  CLI::App* export_cmd = AddExport(app, exp);

  BenchArgs bench;
  CLI::App* bench_cmd =
      app.add_subcommand("bench", "run a benchmark suite (the paper's experiments) or a Monte Carlo campaign");
  CLI::Option* bench_seed = tetherplan::cli::AddBenchOptions(bench_cmd, bench);

  tetherplan::cli::MergeArgs merge;
  CLI::App* merge_cmd = app.add_subcommand("merge", "merge a campaign's shards into the output of one run");
  merge_cmd->add_option("--out", merge.out, "output directory")->required();
  merge_cmd->add_option("SHARD_DIR", merge.shards, "the shards' output directories")->required();

  tetherplan::cli::ViewArgs view;
  CLI::App* view_cmd = AddView(app, view);

  tetherplan::cli::ReplayArgs replay;
  CLI::App* replay_cmd = app.add_subcommand("replay", "fly one flight of a campaign again, from its row");
  replay_cmd->add_option("FLIGHTS", replay.flights, "DIR/flights.csv written by bench --campaign")->required();
  replay_cmd->add_option("FLIGHT", replay.flight, "the flight (its row's first column)")->required();
  replay_cmd->add_option("--trajectory", replay.trajectory, "trajectory CSV to write");
  replay_cmd->add_option("--plan", replay.plan, "the plan the flight flew (JSON) to write");
  replay_cmd->add_option("--view", replay.view, "the flight's 3-D page (HTML) to write");

  tetherplan::cli::CalibrateArgs calibrate;
  CLI::App* calibrate_cmd = tetherplan::cli::AddCalibrateCommand(app, calibrate);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e, std::cout, std::cerr);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e, std::cout, std::cerr);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e, std::cout, std::cerr);
  } catch (const CLI::ParseError& e) {
    return Fail(std::string(e.what()) + " (run 'tetherplan --help')", 64);
  }

  plan.max_speed_given = max_speed->count() > 0;
  bench.seed_given = bench_seed->count() > 0;
  try {
    if (app.got_subcommand(plan_cmd)) return tetherplan::cli::RunPlan(plan);
    if (app.got_subcommand(sim_cmd)) return tetherplan::cli::RunSimulate(sim);
    if (app.got_subcommand(bench_cmd)) return tetherplan::cli::RunBench(bench);
    if (app.got_subcommand(merge_cmd)) return tetherplan::cli::RunMerge(merge);
    if (app.got_subcommand(replay_cmd)) return tetherplan::cli::RunReplay(replay);
    if (app.got_subcommand(tune_cmd)) return tetherplan::cli::RunTune(tune);
    if (app.got_subcommand(export_cmd)) return tetherplan::cli::RunExport(exp);
    if (app.got_subcommand(view_cmd)) return tetherplan::cli::RunView(view);
    if (app.got_subcommand(calibrate_cmd)) return tetherplan::cli::RunCalibrate(calibrate);
  } catch (const tetherplan::Error& e) {
    const std::string hint = e.kind() == tetherplan::ErrorKind::kUsage ? " (run 'tetherplan --help')" : "";
    return Fail(e.what() + hint, tetherplan::ExitCode(e.kind()));
  } catch (const std::bad_alloc&) {
    return Fail("internal error: out of memory", 70);
  } catch (const std::exception& e) {
    return Fail(std::string("internal error: ") + e.what(), 70);
  }
  return Fail("internal error: no subcommand ran", 70);
}
