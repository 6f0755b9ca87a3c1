// Whether the plant-aware prediction model ranks the plans a user would fly (issue 21,
// docs/optimizer.md): on the optimiser suite's eight missions and on generated paths held out of
// every calibration campaign, in the kinematic and the dynamic plant, the fifteen uniform plans
// (the paper's five densities with position, velocity or composite control), the composite's
// five with position legs and the optimised plan `plan --plant` writes, each predicted over the
// plan's band of plants and flown over it.
// Prints per mission the mean |predicted - flown| / flown, the worst plan and Spearman's rank
// correlation of predicted and flown J, and the totals.
//
// Usage: tetherplan_prediction_fit [--trials N] [--held-out K] [--kinematic MODEL.json]
//                                  [--dynamic MODEL.json] [--physics kinematic|dynamic|both]
// (default: 48 flights per plan, 8 held-out paths, the shipped models, both physics).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numeric>
#include <string>

#include "tetherplan/campaign/calibration.hpp"
#include "tetherplan/campaign/suites.hpp"
#include "tetherplan/control/metrics.hpp"
#include "tetherplan/model/plant_band.hpp"
#include "tetherplan/planner/flight_batch.hpp"
#include "tetherplan/planner/path_io.hpp"
#include "tetherplan/planner/planner.hpp"
#include "tetherplan/planner/plant_aware_model.hpp"
#include "tetherplan/planner/spacing.hpp"

namespace tp = tetherplan;

namespace {

// The flown J of a plan that did not complete every flight, for its rank: as the prediction
// counts an unfinished leg (planner::kUnfinishedPenaltyM per unfinished flight).
constexpr double kUnfinishedPenalty = tp::planner::kUnfinishedPenaltyM;

double Pearson(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = static_cast<double>(a.size());
  const double ma = std::accumulate(a.begin(), a.end(), 0.0) / n, mb = std::accumulate(b.begin(), b.end(), 0.0) / n;
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : 0.0;
}

std::vector<double> Ranks(const std::vector<double>& v) {
  std::vector<std::size_t> idx(v.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  std::vector<double> r(v.size());
  for (std::size_t k = 0; k < idx.size(); ++k) r[idx[k]] = static_cast<double>(k);
  return r;
}

struct Mission {
  std::string name;
  tp::model::Polyline reference;
};

struct Totals {
  double rel_sum = 0, worst = 0, spearman_sum = 0;
  int plans = 0, missions = 0;
  std::string worst_name;
  // The plans `plan` writes, apart: where Ipopt lands, the model may be optimistic (the winner's
  // curse) though it is right on the uniform plans.
  double optimised_signed_sum = 0;
  int optimised = 0, optimised_below = 0;
};

void Evaluate(const char* physics, const tp::planner::PlantAwareModel& model, const std::vector<Mission>& missions,
              int trials, Totals& t, const char* group) {
  tp::model::PlantParams nominal;
  nominal.model = model.plant_model;
  tp::model::PlantBandOptions band_options;
  band_options.seed = 1;
  const std::vector<tp::model::PlantParams> band = tp::model::PlantBand(nominal, band_options);
  const tp::control::SingularityGuard guard;
  for (const Mission& m : missions) {
    struct Candidate {
      std::string name;
      tp::control::ControllerKind controller;
      std::vector<tp::planner::LegChoice> choices;
      std::vector<tp::planner::LegGeometry> legs;
      tp::control::WaypointList waypoints;
      std::vector<int> first;
      bool optimised = false;  // the plan `plan` writes
    };
    std::vector<Candidate> plans;
    for (auto controller : {tp::control::ControllerKind::kPosition, tp::control::ControllerKind::kVelocity,
                            tp::control::ControllerKind::kComposite})
      for (int position_legs = 0; position_legs < (controller == tp::control::ControllerKind::kComposite ? 2 : 1);
           ++position_legs)
        for (double h : tp::planner::kPaperIntervalsM) {
          Candidate c;
          c.controller = controller;
          char h_text[16];
          std::snprintf(h_text, sizeof h_text, "%g", h);
          c.name = std::string(tp::control::ToString(controller)) + " uniform:" + h_text +
                   (position_legs ? "/position" : "");
          c.legs = tp::planner::DescribeLegs(m.reference, controller, guard, nominal, tp::planner::LegBounds{});
          for (const auto& leg : c.legs)
            c.choices.push_back({static_cast<double>(tp::planner::UniformParts(leg.start, leg.end, h)), 0.3, 0.4,
                                 leg.velocity_allowed && !position_legs ? 1.0 : 0.0});
          c.waypoints = tp::planner::BuildWaypoints(c.legs, c.choices, controller, 0.4, &c.first, guard);
          plans.push_back(std::move(c));
        }
    // The optimised plan `plan --plant` writes for this physics (the composite; when the
    // verification keeps the optimised plan or a neighbour, its legs as written).
    {
      tp::planner::PlanRequest r;
      r.path = m.reference;
      r.planning = tp::planner::PlanningMode::kOff;
      r.plant = nominal;
      r.seed = 1;
      r.safety.trials = 0;
      r.optimizer.model = &model;  // the model under test plans it too (the shipped one by default)
      const tp::planner::Plan plan = tp::planner::MakePlan(r).plan;
      Candidate c;
      c.optimised = true;
      c.controller = tp::control::ControllerKind::kComposite;
      c.name = "composite " + plan.selected;
      c.legs = tp::planner::DescribeLegs(plan.reference, c.controller, guard, nominal, tp::planner::LegBounds{});
      if (!plan.legs.empty() && plan.legs.size() == c.legs.size()) {
        c.first.push_back(0);
        for (const auto& l : plan.legs) {
          tp::planner::LegChoice choice{static_cast<double>(l.segments), l.speed_mps, l.acceptance_radius_m,
                                        l.mode == tp::control::Primitive::kVelocity ? 1.0 : 0.0};
          choice.guarded = l.guarded;
          c.choices.push_back(choice);
          c.first.push_back(c.first.back() + l.segments);
        }
        c.waypoints = plan.waypoints;
        plans.push_back(std::move(c));
      }
    }
    tp::planner::FlightBatch batch;
    for (const Candidate& c : plans) batch.plans.push_back({&c.waypoints, c.controller, &m.reference, 0.01, nullptr});
    batch.plants = band;
    batch.told = nominal;
    for (int p = 0; p < static_cast<int>(plans.size()); ++p) {
      const auto f = tp::planner::TrialsOverBand(p, static_cast<int>(band.size()), trials, 77, 0);
      batch.flights.insert(batch.flights.end(), f.begin(), f.end());
    }
    // What the legs measured (planner::ObserveLegs, as the calibration measures them), to tell the
    // model's error from the error of summing a plan's J over its legs.
    std::vector<double> legs_j(batch.flights.size(), 0.0);
    batch.observe = [&](int i, const tp::planner::FlownFlight& f) {
      const Candidate& c = plans[static_cast<std::size_t>(batch.flights[static_cast<std::size_t>(i)].plan)];
      double sum = 0, length = 0;
      for (const auto& o : tp::planner::ObserveLegs(f.record, m.reference, c.legs, c.choices, c.first)) {
        sum += c.legs[static_cast<std::size_t>(o.leg)].length_m * (o.error_m + 0.01 * o.angle_deg);
        length += c.legs[static_cast<std::size_t>(o.leg)].length_m;
      }
      legs_j[static_cast<std::size_t>(i)] = length > 0 ? sum / length : 0.0;
    };
    const auto flown = tp::planner::FlyBatch(batch);
    // A plan that does not complete every flight ranks below every one that does (the
    // verification's order); its J, over the flights that completed, is not compared.
    std::vector<double> flown_j, predicted_j;
    double rel_sum = 0, worst = 0;
    int compared = 0;
    std::string worst_name;
    for (std::size_t p = 0; p < plans.size(); ++p) {
      const auto metrics = tp::planner::MetricsOf(flown, p * static_cast<std::size_t>(trials), trials);
      const tp::control::AggregateMetrics a = tp::control::Aggregate(metrics);
      const Candidate& c = plans[p];
      // The leg's primitive as flown: the controller's, or for the composite the waypoints' own.
      double sum = 0, length = 0;
      for (std::size_t i = 0; i < c.legs.size(); ++i) {
        // As the optimiser asks the model (planner::AsFlown: a composite leg near the apex that
        // the plan gives no primitive flies as a guarded velocity leg).
        tp::planner::LegChoice choice = tp::planner::AsFlown(c.legs[i], c.choices[i], c.controller, guard);
        tp::planner::LegGeometry leg = c.legs[i];
        leg.velocity_allowed = true;
        if (c.controller == tp::control::ControllerKind::kPosition) choice.velocity_share = 0.0;
        if (c.controller == tp::control::ControllerKind::kVelocity) choice.velocity_share = 1.0;
        // An unguarded leg flies as the paper's velocity control does (as the optimiser predicts it).
        const auto flown_by = choice.guarded ? c.controller : tp::control::ControllerKind::kVelocity;
        sum += leg.length_m * model.Leg(leg, choice, band, flown_by, 0.01).value;
        length += leg.length_m;
      }
      const double predicted = sum / length;
      double legs_mean = 0;
      for (int k = 0; k < trials; ++k) legs_mean += legs_j[p * static_cast<std::size_t>(trials) + k] / trials;
      const bool complete = a.completion_rate >= 1.0;
      flown_j.push_back(a.objective + (complete ? 0.0 : kUnfinishedPenalty * (1.0 - a.completion_rate)));
      predicted_j.push_back(predicted);
      const double rel = complete ? std::abs(predicted - a.objective) / a.objective : 0.0;
      rel_sum += rel;
      compared += complete ? 1 : 0;
      if (c.optimised && complete) {
        ++t.optimised;
        t.optimised_signed_sum += (predicted - a.objective) / a.objective;
        t.optimised_below += predicted < a.objective ? 1 : 0;
      }
      if (rel > worst) {
        worst = rel;
        worst_name = c.name;
      }
      if (rel > t.worst) {
        t.worst = rel;
        t.worst_name = std::string(physics) + " " + m.name + " " + c.name;
      }
      std::fprintf(stderr, "  %-9s %-12s %-34s flown %.4f (legs %.4f, completed %3.0f %%) predicted %.4f (%+5.1f %%)\n",
                   physics, m.name.c_str(), c.name.c_str(), a.objective, legs_mean, 100.0 * a.completion_rate,
                   predicted, 100.0 * (predicted - a.objective) / a.objective);
    }
    const double rho = Pearson(Ranks(flown_j), Ranks(predicted_j));
    std::printf("| %s | %s | %s | %d | %.1f %% | %.1f %% (%s) | %.2f |\n", physics, group, m.name.c_str(), compared,
                100.0 * rel_sum / std::max(compared, 1), 100.0 * worst, worst_name.c_str(), rho);
    std::fflush(stdout);
    t.rel_sum += rel_sum;
    t.plans += compared;
    t.spearman_sum += rho;
    ++t.missions;
  }
}

}  // namespace

int main(int argc, char** argv) {
  int trials = 48, held_out = 8;
  std::string kinematic_file, dynamic_file, physics = "both";
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--trials")) trials = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--held-out")) held_out = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--kinematic")) kinematic_file = argv[i + 1];
    else if (!std::strcmp(argv[i], "--dynamic")) dynamic_file = argv[i + 1];
    else if (!std::strcmp(argv[i], "--physics")) physics = argv[i + 1];
  }
  tp::planner::ConfigureOmpl(1);
  std::vector<Mission> suite, generated;
  for (const auto& m : tp::campaign::OptimizerMissions()) {
    tp::planner::PlanRequest r = tp::campaign::MissionRequest(m, 1);
    r.spacing.kind = tp::planner::SpacingSpec::Kind::kUniform;
    r.spacing.interval_m = 1.0;
    r.safety.trials = 0;
    suite.push_back({m.name, tp::planner::MakePlan(r).plan.reference});
  }
  // Held out of every campaign: drawn by the campaign's generator on a seed no campaign uses.
  tp::campaign::CalibrationCampaign held;
  held.seed = 0x686f6c64;  // "hold"
  for (int k = 0; k < held_out; ++k)
    generated.push_back({"gen" + std::to_string(k), tp::campaign::DrawCalibrationFlight(held, k).reference});

  std::printf(
      "| physics | missions | mission | plans complete | mean error | worst plan | Spearman |\n"
      "|---|---|---|---|---|---|---|\n");
  for (const char* kind : {"kinematic", "dynamic"}) {
    if (physics != "both" && physics != kind) continue;
    const bool dynamic = std::string(kind) == "dynamic";
    const std::string& file = dynamic ? dynamic_file : kinematic_file;
    tp::planner::PlantAwareModel model;
    if (!file.empty())
      model = tp::planner::ParsePlantAwareModelJson(tp::planner::ReadTextFile(file, 1u << 26), file);
    else
      model = tp::planner::ShippedModel(dynamic ? tp::model::PlantModel::kDynamic : tp::model::PlantModel::kKinematic);
    if (model.empty()) {
      std::printf("| %s | no model | | | | |\n", kind);
      continue;
    }
    Totals suite_t, gen_t;
    Evaluate(kind, model, suite, trials, suite_t, "suite");
    Evaluate(kind, model, generated, trials, gen_t, "held-out");
    for (const auto* t : {&suite_t, &gen_t})
      std::printf("%s %s: %d plans over %d missions, %d flights each: mean |predicted - flown| / flown %.1f %%, "
                  "worst %.1f %% (%s), Spearman within a mission %.2f (mean)\n",
                  kind, t == &suite_t ? "suite" : "held-out paths", t->plans, t->missions, trials,
                  100.0 * t->rel_sum / t->plans, 100.0 * t->worst, t->worst_name.c_str(), t->spearman_sum / t->missions);
    for (const auto* t : {&suite_t, &gen_t})
      std::printf("%s %s: the %d plans `plan` writes (of them): mean (predicted - flown) / flown %+.1f %%, "
                  "predicted below flown in %d\n",
                  kind, t == &suite_t ? "suite" : "held-out paths", t->optimised,
                  100.0 * t->optimised_signed_sum / std::max(t->optimised, 1), t->optimised_below);
  }
  return 0;
}
