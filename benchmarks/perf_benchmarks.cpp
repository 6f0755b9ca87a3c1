// Performance benchmarks: the plant step, the control step, a 200-trial simulation of path 1, the
// whole paper suite, the optimiser's Ipopt solve and `plan` with the optimiser end to end.
// Run: build/release/benchmarks/tetherplan_benchmarks
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <thread>

#include "commands.hpp"
#include "tetherplan/campaign/suites.hpp"
#include "tetherplan/control/parallel.hpp"
#include "tetherplan/control/executor.hpp"
#include "tetherplan/control/flight.hpp"
#include "tetherplan/control/metrics.hpp"
#include "tetherplan/model/dynamic_plant.hpp"
#include "tetherplan/model/kinematic_plant.hpp"
#include "tetherplan/model/random.hpp"
#include "optimizer/spacing_problem.hpp"
#include "tetherplan/planner/flight_batch.hpp"
#include "tetherplan/planner/planner.hpp"

namespace tp = tetherplan;

// One physics step of the kinematic plant (1 kHz), with a changing command.
static void BM_PlantStep(benchmark::State& state) {
  tp::model::KinematicPlant plant{tp::model::PlantParams{}};
  plant.Reset({2.0, 0.4, 0.3}, 1);
  int i = 0;
  for (auto _ : state) {
    if ((++i & 1023) == 0) plant.Command({0.1, (i & 2048) ? 0.05 : -0.05, 0.02});
    plant.Step();
    benchmark::DoNotOptimize(plant.state());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PlantStep);

// One physics step of the dynamic plant (1 kHz; its flight controller, gusts and drift every 10th
// step, so the mean over steps includes them), with a changing command.
static void BM_DynamicPlantStep(benchmark::State& state) {
  tp::model::PlantParams params;
  params.model = tp::model::PlantModel::kDynamic;
  tp::model::DynamicPlant plant{params};
  plant.Reset({2.0, 0.4, 0.3}, 1);
  int i = 0;
  for (auto _ : state) {
    if ((++i & 1023) == 0) plant.Command({0.1, (i & 2048) ? 0.05 : -0.05, 0.02});
    plant.Step();
    benchmark::DoNotOptimize(plant.Position());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_DynamicPlantStep);

// One control step of the executor for each controller, on readings of a flight.
static void BM_ControlStep(benchmark::State& state) {
  tp::control::ExecutorOptions options;
  options.controller = static_cast<tp::control::ControllerKind>(state.range(0));
  tp::control::Executor executor(options);
  tp::control::WaypointList waypoints;
  for (const auto& p : tp::planner::UniformSpacing(tp::campaign::PaperPaths()[0].corners, 0.2)) {
    tp::control::Waypoint w;
    w.position = p;
    waypoints.push_back(w);
  }
  executor.Reset(waypoints);
  tp::model::Rng rng(3);
  std::vector<tp::model::SensorReading> readings;
  for (int k = 0; k < 4096; ++k)
    readings.push_back(
        {0.02 * k,
         {2.3 + 0.01 * rng.StandardNormal(), 0.45 + 0.01 * rng.StandardNormal(), -0.8 + 0.01 * rng.StandardNormal()}});
  tp::control::ExecutorOutput out;
  std::size_t k = 0;
  for (auto _ : state) {
    // Re-arm the executor when the synthetic readings make it end (stuck), outside the timing.
    if (executor.state() != tp::control::ExecutorState::kRunning) {
      state.PauseTiming();
      executor.Reset(waypoints);
      k = 0;
      state.ResumeTiming();
    }
    executor.Step(readings[k++ & 4095], out);
    benchmark::DoNotOptimize(out);
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(tp::control::ToString(options.controller));
}
BENCHMARK(BM_ControlStep)->Arg(0)->Arg(1)->Arg(2);

// Path 1 as the paper's composite at 0.5 m (13 waypoints), unverified: the benchmarks' flights.
static tp::planner::Plan Path1Plan() {
  tp::planner::PlanRequest request;
  request.path = tp::campaign::PaperPaths()[0].corners;
  request.spacing = tp::planner::ParseSpacingSpec("uniform:0.5");
  request.planning = tp::planner::PlanningMode::kOff;
  request.prediction_trials = 0;
  request.safety.trials = 0;
  const tp::planner::Plan plan = tp::planner::MakePlan(request).plan;
  return plan;
}

// `tetherplan simulate` of 200 trials of path 1 (composite, 0.5 m), in parallel on all cores;
// the counter is simulated seconds per wall-clock second.
static void BM_Simulate200TrialsPath1(benchmark::State& state) {
  const tp::planner::Plan plan = Path1Plan();
  tp::control::FlightOptions options;
  double simulated = 0.0;
  for (auto _ : state) {
    std::vector<double> times(200);
    tp::control::ParallelFor(200, [&](int t) {
      times[t] =
          tp::control::Fly(plan.waypoints, tp::model::PlantParams{}, options, tp::model::DeriveSeed(1, t)).time_s;
    });
    for (double t : times) simulated += t;
  }
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Simulate200TrialsPath1)->Unit(benchmark::kMillisecond)->UseRealTime();

// The whole `tetherplan bench --suite paper` (90 trials, files and figures written).
static void BM_PaperSuite(benchmark::State& state) {
  const std::string out = (std::filesystem::temp_directory_path() / "tetherplan-bench-perf").string();
  tp::cli::BenchArgs args;
  args.out = out;
  args.quiet = true;
  for (auto _ : state) tp::cli::RunBench(args);
  std::filesystem::remove_all(out);
}
BENCHMARK(BM_PaperSuite)->Unit(benchmark::kMillisecond)->UseRealTime();

// A 100-corner mission: a winding climb round the reel, legs of about 1.2 m, 3-9 m out.
static tp::model::Polyline HundredCorners() {
  tp::model::Polyline path;
  for (int k = 0; k <= 100; ++k) {
    const double a = 0.2 * k, r = 6.0 + 3.0 * std::sin(0.3 * k), h = 3.0 + 1.5 * std::sin(0.2 * k);
    path.push_back({r * std::sin(a), h, r * std::cos(a)});
  }
  return path;
}

// The Ipopt solve alone on a 100-leg path, the model's preparation outside the timing.
// range(0): 1 the shipped plant-aware model over the band, 0 a model calibrated on the path's own
// flights (the fallback), both from a fixed start on the legs as described; 2 the shipped model as
// MakePlan solves: every leg free to fly either primitive (the plant-aware composite's optimised
// legs) and from the grid's start, the grid timed too (it is part of the plan's solve; only the
// rounding is not).
static void BM_IpoptSolve100Legs(benchmark::State& state) {
  tp::planner::PlanRequest request;
  request.path = HundredCorners();
  request.planning = tp::planner::PlanningMode::kOff;
  tp::planner::OptimizerRequest o = tp::planner::OptimizerRequestOf(request, request.path);
  const bool as_planned = state.range(0) == 2;
  o.options.use_shipped_model = state.range(0) >= 1;
  const tp::planner::Calibration cal = tp::planner::CalibratePrediction(o);
  std::vector<tp::planner::LegGeometry> legs = cal.legs;
  if (as_planned)
    for (tp::planner::LegGeometry& leg : legs) leg.velocity_allowed = true;
  tp::planner::internal::SpacingProblem problem;
  problem.model.controller = cal.model.controller;
  problem.model.guard = cal.flight.executor.guard;
  if (cal.plant_aware) {
    problem.model.plant_aware = cal.plant_aware;
    problem.model.band = &cal.band;
    problem.model.Prepare(legs);
  } else {
    problem.model.per_plan = &cal.model;
  }
  state.SetLabel(as_planned        ? "plant-aware model, 8 plants, as plan solves (grid start, every leg free)"
                 : cal.plant_aware ? "plant-aware model, 8 plants"
                                   : "calibrated per plan");
  problem.legs = &legs;
  const std::vector<tp::planner::LegChoice> fixed(legs.size(), tp::planner::LegChoice{3, 0.3, 0.4, 0.5});
  int iterations = 0;
  double grid_s = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<tp::planner::LegChoice> start = as_planned ? tp::planner::internal::GridStart(problem) : fixed;
    grid_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto out = tp::planner::internal::SolveWithIpopt(problem, start, tp::planner::internal::IpoptSettings{});
    if (!out.succeeded) state.SkipWithError(out.status.c_str());
    iterations = out.iterations;
  }
  if (as_planned) state.counters["grid_ms"] = 1e3 * grid_s / static_cast<double>(state.iterations());
  state.counters["legs"] = static_cast<double>(legs.size());
  state.counters["ipopt_iterations"] = iterations;
}
BENCHMARK(BM_IpoptSolve100Legs)->Arg(1)->Arg(0)->Arg(2)->Unit(benchmark::kMillisecond);

// `plan` with the optimiser (calibration, Ipopt, verification in flight) and its safety
// verification (200 flights over the band), as MakePlan runs it; range(1) = 0 skips the safety
// flights (--safety-trials 0), to show what they cost.
static void BM_PlanOptimized(benchmark::State& state) {
  tp::planner::PlanRequest request;
  const int which = static_cast<int>(state.range(0));
  request.safety.trials = static_cast<int>(state.range(1));
  // 0 path 1, 1 path 2 over the reel (--planning off), 2 a 100-corner path, 3 path 2 as `plan`
  // makes it by default (--planning auto: a detour round the cone).
  request.path = which == 2 ? HundredCorners() : tp::campaign::PaperPaths()[which == 3 ? 1 : which].corners;
  request.planning = which == 3 ? tp::planner::PlanningMode::kAuto : tp::planner::PlanningMode::kOff;
  std::size_t waypoints = 0;
  for (auto _ : state) waypoints = tp::planner::MakePlan(request).plan.waypoints.size();
  state.SetLabel(std::string(which == 0 ? "path1" : which == 1 ? "path2 over the reel" : which == 2 ? "100 corners"
                                                                                                  : "path2 auto") +
                 (request.safety.trials > 0 ? ", safety verified" : ", --safety-trials 0"));
  state.counters["waypoints"] = static_cast<double>(waypoints);
}
BENCHMARK(BM_PlanOptimized)
    ->Args({0, 200})
    ->Args({1, 200})
    ->Args({2, 200})
    ->Args({3, 200})
    ->Args({0, 0})
    ->Args({1, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();


// One flight of path 1 (composite, uniform:0.5, the default kinematic or dynamic plant), judged
// against its scene and measured, as FlyBatch flies every flight, on one thread: the hot loop of
// every batch of flights (issue 20's real-time factor).
static void BM_FlyAndMeasurePath1(benchmark::State& state) {
  const tp::planner::Plan plan = Path1Plan();
  tp::model::PlantParams plant;
  if (state.range(0) == 1) plant.model = tp::model::PlantModel::kDynamic;
  tp::planner::FlightBatch batch;
  batch.plans.push_back({&plan.waypoints, plan.controller, &plan.reference, plan.smoothness_weight_m_per_deg, &plan.scene});
  batch.plants = {plant};
  batch.told = plant;
  batch.threads = 1;
  double simulated = 0.0;
  int trial = 0;
  for (auto _ : state) {
    batch.flights = tp::planner::TrialsOverBand(0, 1, 1, 1, 0, trial++);
    const std::vector<tp::planner::FlownFlight> flown = tp::planner::FlyBatch(batch);
    benchmark::DoNotOptimize(flown.front().metrics);
    simulated += flown.front().record.time_s;
  }
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.SetLabel(state.range(0) == 1 ? "dynamic" : "kinematic");
}
BENCHMARK(BM_FlyAndMeasurePath1)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
