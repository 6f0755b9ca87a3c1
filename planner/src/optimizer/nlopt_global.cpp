// The NLopt cross-check of the Ipopt solve: DIRECT-L (Gablonsky's locally biased DIRECT, a
// deterministic global search over the box) and a BOBYQA polish of its best point.  NLopt's C++
// build (libnlopt-cxx-dev).  Private to the planner.
#include <cmath>
#include <limits>
#include <nlopt.hpp>

#include "spacing_problem.hpp"

namespace tetherplan::planner::internal {

namespace {

struct Context {
  const SpacingProblem* problem;
  std::vector<double> lower, upper;
  std::vector<int> free;  // indices of the variables that are not fixed
  std::vector<double> full;
  int evaluations = 0;
};

// NLopt sees only the free variables (DIRECT divides every dimension, fixed ones included).
double Objective(unsigned n, const double* x, double* grad, void* data) {
  auto* c = static_cast<Context*>(data);
  for (unsigned k = 0; k < n; ++k) c->full[c->free[k]] = x[k];
  ++c->evaluations;
  if (grad) {
    std::vector<double> g(c->full.size());
    const double v = c->problem->Evaluate(c->full.data(), g.data(), nullptr);
    for (unsigned k = 0; k < n; ++k) grad[k] = g[c->free[k]];
    return std::isfinite(v) ? v : std::numeric_limits<double>::max();
  }
  const double v = c->problem->Evaluate(c->full.data(), nullptr, nullptr);
  return std::isfinite(v) ? v : std::numeric_limits<double>::max();
}

}  // namespace

GlobalOutcome SolveGloballyWithNlopt(const SpacingProblem& problem, int max_evaluations) {
  GlobalOutcome out;
  out.algorithm = "GN_DIRECT_L + LN_BOBYQA";
  Context c;
  c.problem = &problem;
  problem.Bounds(c.lower, c.upper);
  c.full = c.lower;
  std::vector<double> lo, hi, x;
  for (std::size_t k = 0; k < c.lower.size(); ++k) {
    if (c.upper[k] > c.lower[k]) {
      c.free.push_back(static_cast<int>(k));
      lo.push_back(c.lower[k]);
      hi.push_back(c.upper[k]);
      x.push_back(0.5 * (c.lower[k] + c.upper[k]));
    }
  }
  const int legs = static_cast<int>(problem.legs->size());
  if (c.free.empty()) {
    out.succeeded = true;
    out.choices = SpacingProblem::Unpack(c.full.data(), legs);
    out.objective = problem.model.Plan(*problem.legs, out.choices, problem.smoothness_weight_m_per_deg).objective;
    return out;
  }
  const unsigned n = static_cast<unsigned>(c.free.size());
  double best = std::numeric_limits<double>::infinity();
  try {
    nlopt::opt global(nlopt::GN_DIRECT_L, n);
    global.set_lower_bounds(lo);
    global.set_upper_bounds(hi);
    global.set_min_objective(Objective, &c);
    global.set_maxeval(max_evaluations);
    global.optimize(x, best);
  } catch (const nlopt::roundoff_limited&) {
    // x still holds the best point found.
  } catch (const std::exception&) {
    return out;
  }
  try {
    nlopt::opt local(nlopt::LN_BOBYQA, n);
    local.set_lower_bounds(lo);
    local.set_upper_bounds(hi);
    local.set_min_objective(Objective, &c);
    local.set_xtol_rel(1e-10);
    local.set_maxeval(max_evaluations);
    std::vector<double> polished = x;
    double value = best;
    local.optimize(polished, value);
    if (value <= best) x = polished;
  } catch (const std::exception&) {
    // keep DIRECT's point
  }
  for (unsigned k = 0; k < n; ++k) {
    if (!std::isfinite(x[k])) return out;
    c.full[c.free[k]] = x[k];
  }
  out.succeeded = true;
  out.evaluations = c.evaluations;
  out.choices = SpacingProblem::Unpack(c.full.data(), legs);
  out.objective = problem.model.Plan(*problem.legs, out.choices, problem.smoothness_weight_m_per_deg).objective;
  return out;
}

}  // namespace tetherplan::planner::internal
