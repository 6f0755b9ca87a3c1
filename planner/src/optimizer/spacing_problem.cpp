#include "spacing_problem.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

namespace tetherplan::planner::internal {

PredictionModel::Totals Predictor::Plan(const std::vector<LegGeometry>& legs, const std::vector<LegChoice>& choices,
                                        double w) const {
  return PlanTotals(legs, [&](std::size_t i) { return Leg(legs[i], choices[i], w, false); });
}

void SpacingProblem::Bounds(std::vector<double>& lower, std::vector<double>& upper) const {
  const int n = variables();
  lower.assign(n, 0.0);
  upper.assign(n, 0.0);
  for (std::size_t i = 0; i < legs->size(); ++i) {
    const LegGeometry& leg = (*legs)[i];
    double* lo = &lower[kVariablesPerLeg * i];
    double* hi = &upper[kVariablesPerLeg * i];
    lo[0] = 1.0;
    hi[0] = leg.max_segments;
    lo[2] = leg.min_acceptance_radius_m;
    hi[2] = leg.max_acceptance_radius_m;
    const bool has_velocity = leg.velocity_allowed && model.controller != control::ControllerKind::kPosition;
    const bool has_position = model.controller != control::ControllerKind::kVelocity;
    lo[3] = has_position ? 0.0 : 1.0;
    hi[3] = has_velocity ? 1.0 : 0.0;
    if (has_velocity) {
      lo[1] = leg.min_speed_mps;
      hi[1] = leg.max_speed_mps;
    } else {
      // Position control ignores the speed: fixed at the nominal one (within the leg's cap).
      lo[1] = hi[1] = std::clamp(nominal_speed_mps, leg.min_speed_mps, leg.max_speed_mps);
    }
  }
}

std::vector<double> SpacingProblem::Pack(const std::vector<LegChoice>& choices) {
  std::vector<double> x;
  x.reserve(kVariablesPerLeg * choices.size());
  for (const auto& c : choices) x.insert(x.end(), {c.segments, c.speed_mps, c.acceptance_radius_m, c.velocity_share});
  return x;
}

std::vector<LegChoice> SpacingProblem::Unpack(const double* x, int legs) {
  std::vector<LegChoice> out(static_cast<std::size_t>(legs));
  for (int i = 0; i < legs; ++i)
    out[i] = LegChoice{x[kVariablesPerLeg * i], x[kVariablesPerLeg * i + 1], x[kVariablesPerLeg * i + 2],
                       x[kVariablesPerLeg * i + 3]};
  return out;
}

void SpacingProblem::HessianStructure(int legs, int* rows, int* cols) {
  int k = 0;
  for (int i = 0; i < legs; ++i)
    for (int r = 0; r < kVariablesPerLeg; ++r)
      for (int c = 0; c <= r; ++c) {
        rows[k] = kVariablesPerLeg * i + r;
        cols[k] = kVariablesPerLeg * i + c;
        ++k;
      }
}

void ForEachLeg(std::size_t legs, const std::function<void(int)>& job, control::WorkerTeam* team) {
  if (team) {
    team->Run(static_cast<int>(legs), job);
    return;
  }
  for (std::size_t i = 0; i < legs; ++i) job(static_cast<int>(i));
}

double SpacingProblem::Evaluate(const double* x, double* gradient, double* hessian_values,
                                control::WorkerTeam* team) const {
  double total_length = 0.0;
  for (const auto& leg : *legs) total_length += leg.length_m;
  // The legs are independent (J is a sum over them): evaluated on the team's cores, each into its
  // own slot, and summed below in the legs' order, so the value is the same bits on any core count.
  thread_local std::vector<LegObjective> objectives;
  objectives.resize(legs->size());
  LegObjective* slots = objectives.data();
  ForEachLeg(legs->size(), [&](int i) {
    const double* xi = x + kVariablesPerLeg * i;
    slots[i] = model.Leg((*legs)[i], LegChoice{xi[0], xi[1], xi[2], xi[3]}, smoothness_weight_m_per_deg,
                         gradient || hessian_values);
  }, team);
  double value = 0.0;
  int h = 0;
  for (std::size_t i = 0; i < legs->size(); ++i) {
    const LegGeometry& leg = (*legs)[i];
    const double* xi = x + kVariablesPerLeg * i;
    const LegObjective& o = slots[i];
    const double weight = leg.length_m / total_length;
    const double dv = (xi[1] - nominal_speed_mps) / nominal_speed_mps;
    value += weight * o.value + speed_regularisation * dv * dv;
    if (gradient) {
      for (int k = 0; k < kVariablesPerLeg; ++k) gradient[kVariablesPerLeg * i + k] = weight * o.gradient[k];
      gradient[kVariablesPerLeg * i + 1] += 2.0 * speed_regularisation * dv / nominal_speed_mps;
    }
    if (hessian_values) {
      for (int r = 0; r < kVariablesPerLeg; ++r)
        for (int c = 0; c <= r; ++c) {
          double v = weight * o.hessian[r][c];
          if (r == 1 && c == 1) v += 2.0 * speed_regularisation / (nominal_speed_mps * nominal_speed_mps);
          hessian_values[h++] = v;
        }
    }
  }
  return value;
}

}  // namespace tetherplan::planner::internal
