// One batch of flights: plans x plants x trials in, each flight's record, metrics and judgement
// against its scene out.  Every place that flies a plan more than once (simulate, the optimiser's
// calibration and verification, the safety verification, tuning, campaigns, the suites) builds a
// FlightBatch and calls FlyBatch, so that the flight, its judging, the executor's configuration
// and the thread pool are written once.
//
// Determinism: each flight carries its own seed and its results go to its own slot, so the output
// does not depend on the scheduling or on the thread count.  The seeds are the caller's: the same
// plan flown by `simulate` and by the verification must be different flights, and one plan's
// candidates compared on common random numbers must be the same ones (TrialsOverBand).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "tetherplan/control/flight.hpp"
#include "tetherplan/control/metrics.hpp"
#include "tetherplan/model/plant_params.hpp"
#include "tetherplan/model/polyline.hpp"
#include "tetherplan/planner/flight_judgement.hpp"
#include "tetherplan/planner/plan.hpp"
#include "tetherplan/planner/scene.hpp"

namespace tetherplan::planner {

struct FlownFlight;

// What a batch flies: a waypoint list, flown by `controller`, measured against `reference` and
// judged against `scene`.  The pointers are the caller's and outlive the call.
struct BatchPlan {
  const control::WaypointList* waypoints = nullptr;
  control::ControllerKind controller = control::ControllerKind::kComposite;
  // The metrics' reference (null: no metrics) and the objective's weight.
  const model::Polyline* reference = nullptr;
  double smoothness_weight_m_per_deg = 0.0;
  // The scene the flight is judged against on the ground truth (null: not judged); a flight that
  // touches an obstacle ends there, `collision`, as `simulate` ends it.
  const Scene* scene = nullptr;
  // The plant this plan's executor is told it flies (null: the batch's `told`): the calibration
  // campaign flies every flight in its own plant, each told its own nominal.
  const model::PlantParams* told = nullptr;
};

// One flight: which plan, in which plant (an index into FlightBatch::plants), on which seed; the
// trial number its metrics carry; whether its record keeps the 120 Hz samples.
struct BatchFlight {
  int plan = 0;
  int plant = 0;
  int trial = 0;
  std::uint64_t seed = 0;
  bool keep_samples = false;
};

struct FlightBatch {
  std::vector<BatchPlan> plans;
  std::vector<model::PlantParams> plants;
  std::vector<BatchFlight> flights;
  // The flight's options; the executor's controller is each plan's, and its rate limits and
  // elevation stop those of `told`: the plant the executor is told it flies, which the plants
  // flown may differ from as a real airframe does.
  control::FlightOptions options;
  model::PlantParams told;
  unsigned threads = 0;  // 0: control::DefaultThreads()
  // progress(done, flights) after each flight, serialised.
  std::function<void(int, int)> progress;
  // observe(i, flown) in the worker that flew flight i, after its metrics and judgement and before
  // its samples are dropped: for callers that read more from the samples than the metrics, or
  // that stream results out.  Calls come from several threads at once.  A flight whose samples
  // are not kept logs no ground-truth tether state (FlightSample::tether) in them.
  std::function<void(int, const FlownFlight&)> observe;
};

struct FlownFlight {
  control::FlightRecord record;  // samples kept only where BatchFlight::keep_samples
  control::TrialMetrics metrics;  // trial = BatchFlight::trial; zero without a reference
  FlightSafety safety;            // empty without a scene
};

// The flights in order.  Throws what Fly throws (invalid options or plant), or what `observe`
// throws, after every thread has stopped.
std::vector<FlownFlight> FlyBatch(const FlightBatch& batch);

// Trials first_trial ... first_trial + trials - 1 of plan `plan`: trial t in plant t mod plants,
// on DeriveSeed(seed, stream + t).  Candidates given the same seed and stream fly on common random
// numbers: their differences are the plans', not the noise's.
std::vector<BatchFlight> TrialsOverBand(int plan, int plants, int trials, std::uint64_t seed, std::uint64_t stream,
                                        int first_trial = 0);

// The metrics of flights [first, first + count) of a batch's output (count < 0: to the end).
std::vector<control::TrialMetrics> MetricsOf(const std::vector<FlownFlight>& flown, std::size_t first = 0,
                                             long count = -1);

// A plan flown `trials` times the way `tetherplan simulate --seed` flies it (trial t on
// DeriveSeed(seed, t), over all cores; the executor flies `options.executor.controller` and is
// told `plant`), each judged on the ground truth against `scene`, ended at its first contact, and
// measured against the plan's reference.  The command line, the Python
// module and the examples share it, so their flights are the same flights.
struct JudgedFlights {
  std::vector<control::FlightRecord> records;  // samples dropped unless keep_samples
  std::vector<control::TrialMetrics> metrics;
  std::vector<FlightSafety> safety;
  int collisions = 0;
  // Over all trials: each least clearance and margin, and the samples in the cone.
  FlightSafety worst;
};
JudgedFlights FlyJudged(const Plan& plan, const Scene& scene, const model::PlantParams& plant,
                        const control::FlightOptions& options, int trials, std::uint64_t seed, bool keep_samples);

}  // namespace tetherplan::planner
