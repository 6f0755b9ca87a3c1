// How well the optimiser's prediction model predicts plans it was not fitted on: for each mission
// of `bench --suite optimizer`, the ten uniform plans a composite user could pick (the paper's five
// densities, with velocity legs or position legs), predicted by the model calibrated on that
// mission's own randomised flights ("own") and by a model fitted on the other seven missions'
// flights ("others": paths it was never fitted on), against their flown J over the band of plants.
// Usage: tetherplan_prediction_fit [TRIALS]   (default 32 flights per plan)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numeric>

#include "tetherplan/campaign/suites.hpp"
#include "tetherplan/control/metrics.hpp"
#include "tetherplan/control/parallel.hpp"
#include "tetherplan/model/random.hpp"
#include "tetherplan/planner/planner.hpp"
#include "tetherplan/planner/spacing.hpp"

namespace tp = tetherplan;

namespace {

double Pearson(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = static_cast<double>(a.size());
  const double ma = std::accumulate(a.begin(), a.end(), 0.0) / n, mb = std::accumulate(b.begin(), b.end(), 0.0) / n;
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

std::vector<double> Ranks(const std::vector<double>& v) {
  std::vector<std::size_t> idx(v.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  std::vector<double> r(v.size());
  for (std::size_t k = 0; k < idx.size(); ++k) r[idx[k]] = static_cast<double>(k);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const int trials = argc > 1 ? std::atoi(argv[1]) : 32;
  tp::planner::ConfigureOmpl(1);
  const auto& missions = tp::campaign::OptimizerMissions();
  std::vector<tp::planner::Calibration> cal;
  std::vector<tp::model::Polyline> references;
  std::vector<tp::planner::PlanRequest> requests;
  for (const auto& m : missions) {
    tp::planner::PlanRequest r = tp::campaign::MissionRequest(m, 1);
    r.spacing.kind = tp::planner::SpacingSpec::Kind::kUniform;
    r.spacing.interval_m = 1.0;
    r.safety.trials = 0;
    references.push_back(tp::planner::MakePlan(r).plan.reference);
    r.spacing.kind = tp::planner::SpacingSpec::Kind::kOptimized;
    requests.push_back(r);
    cal.push_back(tp::planner::CalibratePrediction(tp::planner::OptimizerRequestOf(r, references.back())));
  }
  std::printf("| mission | plan | flown J | own model | others' model |\n|---|---|---|---|---|\n");
  std::vector<double> all_flown, all_own, all_other;
  double own_abs = 0, other_abs = 0;
  int n = 0;
  double own_rank_sum = 0, other_rank_sum = 0;
  for (std::size_t m = 0; m < missions.size(); ++m) {
    // The pooled model of the other missions: their legs and observations, re-indexed.
    std::vector<tp::planner::LegGeometry> legs;
    std::vector<tp::planner::LegObservation> obs;
    for (std::size_t o = 0; o < missions.size(); ++o) {
      if (o == m) continue;
      const int offset = static_cast<int>(legs.size());
      legs.insert(legs.end(), cal[o].legs.begin(), cal[o].legs.end());
      for (auto ob : cal[o].leg_observations) {
        ob.leg += offset;
        obs.push_back(ob);
      }
    }
    const tp::planner::PredictionModel others =
        tp::planner::FitPredictionModel(tp::control::ControllerKind::kComposite, legs, obs);
    std::vector<double> flown, own, other;
    for (double h : {0.2, 0.5, 1.0, 1.5, 3.0})
      for (int position = 0; position < 2; ++position) {
        std::vector<tp::planner::LegChoice> choices;
        bool any_velocity = false;
        for (const auto& leg : cal[m].legs) {
          any_velocity = any_velocity || leg.velocity_allowed;
          choices.push_back({static_cast<double>(tp::planner::UniformParts(leg.start, leg.end, h)), 0.3, 0.4,
                             leg.velocity_allowed && position == 0 ? 1.0 : 0.0});
        }
        if (position == 1 && !any_velocity) continue;
        const auto waypoints = tp::planner::BuildWaypoints(cal[m].legs, choices, tp::control::ControllerKind::kComposite, 0.4);
        std::vector<tp::control::TrialMetrics> metrics(static_cast<std::size_t>(trials));
        tp::control::ParallelFor(trials, [&](int t) {
          const auto rec = tp::control::Fly(waypoints, cal[m].band[t % cal[m].band.size()], cal[m].flight,
                                            tp::model::DeriveSeed(77, static_cast<std::uint64_t>(t)));
          metrics[t] = tp::control::EvaluateTrial(t, rec, references[m], 0.01);
        });
        const double j = tp::control::Aggregate(metrics).objective;
        const double po = cal[m].model.Plan(cal[m].legs, choices, 0.01).objective;
        const double px = others.Plan(cal[m].legs, choices, 0.01).objective;
        flown.push_back(j);
        own.push_back(po);
        other.push_back(px);
        own_abs += std::abs(po - j);
        other_abs += std::abs(px - j);
        ++n;
        std::printf("| %s | uniform:%g%s | %.4f | %.4f | %.4f |\n", missions[m].name.c_str(), h,
                    position ? "/position" : "", j, po, px);
      }
    own_rank_sum += Pearson(Ranks(flown), Ranks(own));
    other_rank_sum += Pearson(Ranks(flown), Ranks(other));
    all_flown.insert(all_flown.end(), flown.begin(), flown.end());
    all_own.insert(all_own.end(), own.begin(), own.end());
    all_other.insert(all_other.end(), other.begin(), other.end());
  }
  const double k = static_cast<double>(missions.size());
  std::printf("\n%d plans, %d flights each over the band.\n", n, trials);
  std::printf("own model:     mean |predicted - flown| %.4f, Pearson r %.3f over all plans, Spearman within a mission %.3f (mean)\n",
              own_abs / n, Pearson(all_own, all_flown), own_rank_sum / k);
  std::printf("others' model: mean |predicted - flown| %.4f, Pearson r %.3f over all plans, Spearman within a mission %.3f (mean)\n",
              other_abs / n, Pearson(all_other, all_flown), other_rank_sum / k);
  return 0;
}
