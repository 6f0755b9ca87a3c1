#include "tetherplan/planner/flight_batch.hpp"

#include <algorithm>

#include "tetherplan/control/parallel.hpp"
#include "tetherplan/control/rate_limits.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/model/random.hpp"
#include "tetherplan/planner/contact_plan.hpp"

namespace tetherplan::planner {

std::vector<FlownFlight> FlyBatch(const FlightBatch& batch) {
  for (const BatchFlight& f : batch.flights)
    if (f.plan < 0 || f.plan >= static_cast<int>(batch.plans.size()) || f.plant < 0 ||
        f.plant >= static_cast<int>(batch.plants.size()) || !batch.plans[static_cast<std::size_t>(f.plan)].waypoints)
      throw Error(ErrorKind::kUsage, "flight batch: a flight names plan " + std::to_string(f.plan) + " or plant " +
                                         std::to_string(f.plant) + " that the batch does not have");
  // The executor, once per plan: its controller, and the limits of the plant it is told about.
  std::vector<control::FlightOptions> options(batch.plans.size(), batch.options);
  // Plans with tether contacts: the scene's edges for the plant, and the edges the plan wraps
  // round for the judgement (any other is a collision).
  std::vector<std::vector<int>> planned_edges(batch.plans.size());
  for (std::size_t p = 0; p < options.size(); ++p) {
    const BatchPlan& plan = batch.plans[p];
    options[p].executor.controller = plan.controller;
    options[p].executor.limits = control::RateLimits::FromPlant(plan.told ? *plan.told : batch.told);
    if (!HasContacts(*plan.waypoints)) continue;
    if (!plan.scene)
      throw Error(ErrorKind::kUsage, "flight batch: plan " + std::to_string(p) +
                                         " has tether contacts but no scene to take the edges from");
    if (!options[p].contact_edges)
      options[p].contact_edges = std::make_shared<const std::vector<model::ContactEdge>>(ContactEdges(*plan.scene));
    planned_edges[p] = PlannedEdges(*plan.waypoints, *plan.scene, options[p].contact_edges.get());
  }
  // Each plan's executor, made once for all its flights (each flight flies a copy).
  // A flight whose samples are dropped logs no tether state: nothing but a kept trajectory reads it.
  std::vector<control::FlightOptions> dropping(options);
  for (control::FlightOptions& o : dropping) o.log_tether_state = false;
  std::vector<control::Executor> executors;
  for (std::size_t p = 0; p < options.size() && !batch.flights.empty(); ++p)
    executors.push_back(control::PreparedExecutor(*batch.plans[p].waypoints, options[p]));
  std::vector<FlownFlight> out(batch.flights.size());
  control::ParallelFor(
      static_cast<int>(batch.flights.size()),
      [&](int i) {
        const BatchFlight& f = batch.flights[static_cast<std::size_t>(i)];
        const BatchPlan& plan = batch.plans[static_cast<std::size_t>(f.plan)];
        FlownFlight& o = out[static_cast<std::size_t>(i)];
        // Each thread's sample storage, reused by its flights whose samples are not kept.
        thread_local std::vector<control::FlightSample> storage;
        o.record.samples = std::move(storage);
        control::FlyInto(executors[static_cast<std::size_t>(f.plan)], *plan.waypoints,
                         batch.plants[static_cast<std::size_t>(f.plant)],
                         (f.keep_samples ? options : dropping)[static_cast<std::size_t>(f.plan)], f.seed, o.record);
        if (plan.scene) {
          // Judged on the ground truth; a trial that touched an obstacle ends there, `collision`.
          o.safety = AssessFlight(o.record, *plan.scene, planned_edges[static_cast<std::size_t>(f.plan)]);
          EndAtCollision(o.record, o.safety);
        }
        if (plan.reference)
          o.metrics = control::EvaluateTrial(f.trial, o.record, *plan.reference, plan.smoothness_weight_m_per_deg);
        else
          o.metrics.trial = f.trial;
        if (batch.observe) batch.observe(i, o);
        if (!f.keep_samples) {
          storage = std::move(o.record.samples);
          o.record.samples = {};
        }
      },
      batch.threads, batch.progress);
  return out;
}

std::vector<BatchFlight> TrialsOverBand(int plan, int plants, int trials, std::uint64_t seed, std::uint64_t stream,
                                        int first_trial) {
  std::vector<BatchFlight> out;
  out.reserve(static_cast<std::size_t>(std::max(trials, 0)));
  for (int k = 0; k < trials; ++k) {
    const int t = first_trial + k;
    out.push_back({plan, t % std::max(plants, 1), t, model::DeriveSeed(seed, stream + static_cast<std::uint64_t>(t))});
  }
  return out;
}

std::vector<control::TrialMetrics> MetricsOf(const std::vector<FlownFlight>& flown, std::size_t first, long count) {
  const std::size_t end =
      count < 0 ? flown.size() : std::min(flown.size(), first + static_cast<std::size_t>(count));
  std::vector<control::TrialMetrics> out;
  for (std::size_t i = first; i < end; ++i) out.push_back(flown[i].metrics);
  return out;
}

JudgedFlights FlyJudged(const Plan& plan, const Scene& scene, const model::PlantParams& plant,
                        const control::FlightOptions& options, int trials, std::uint64_t seed, bool keep_samples) {
  FlightBatch batch;
  batch.plans.push_back({&plan.waypoints, options.executor.controller, &plan.reference,
                         plan.smoothness_weight_m_per_deg, &scene});
  batch.plants = {plant};
  batch.told = plant;
  batch.options = options;
  batch.flights = TrialsOverBand(0, 1, std::max(trials, 0), seed, 0);
  for (BatchFlight& f : batch.flights) f.keep_samples = keep_samples;
  std::vector<FlownFlight> flown = FlyBatch(batch);

  JudgedFlights out;
  FlightSafety& w = out.worst;
  for (FlownFlight& f : flown) {
    const FlightSafety& s = f.safety;
    out.collisions += s.collided ? 1 : 0;
    w.uav_clearance_m = std::min(w.uav_clearance_m, s.uav_clearance_m);
    w.tether_clearance_m = std::min(w.tether_clearance_m, s.tether_clearance_m);
    w.ground_clearance_m = std::min(w.ground_clearance_m, s.ground_clearance_m);
    w.height_margin_m = std::min(w.height_margin_m, s.height_margin_m);
    w.length_margin_m = std::min(w.length_margin_m, s.length_margin_m);
    w.cone_samples += s.cone_samples;
    out.records.push_back(std::move(f.record));
    out.metrics.push_back(f.metrics);
    out.safety.push_back(s);
  }
  return out;
}

}  // namespace tetherplan::planner
