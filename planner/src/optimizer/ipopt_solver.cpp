// The Ipopt adapter (Ipopt 3.11 from Debian, MUMPS): the spacing problem as an Ipopt::TNLP with
// exact first and second derivatives.  Private: nothing outside the planner sees Ipopt's types.
#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>

#include "spacing_problem.hpp"

namespace tetherplan::planner::internal {

namespace {

using Ipopt::Index;
using Ipopt::Number;

const char* StatusName(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found:
      return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option:
      return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception:
      return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown:
      return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory:
      return "Insufficient_Memory";
    case Ipopt::Internal_Error:
      return "Internal_Error";
  }
  return "Unknown_Status";
}

bool AllFinite(const double* v, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

// Bound-constrained: no constraints g, so m = 0 and the Hessian of the Lagrangian is the
// objective's, scaled by obj_factor.
class SpacingTnlp : public Ipopt::TNLP {
 public:
  SpacingTnlp(const SpacingProblem& problem, const std::vector<LegChoice>& start, control::WorkerTeam* team)
      : team_(team), problem_(problem), legs_(static_cast<int>(problem.legs->size())), start_(SpacingProblem::Pack(start)) {
    problem_.Bounds(lower_, upper_);
    hessian_.resize(static_cast<std::size_t>(SpacingProblem::HessianEntries(legs_)));
    gradient_.resize(static_cast<std::size_t>(problem.variables()));
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n = problem_.variables();
    m = 0;
    nnz_jac_g = 0;
    nnz_h_lag = SpacingProblem::HessianEntries(legs_);
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index, Number*, Number*) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = lower_[i];
      x_u[i] = upper_[i];
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*, Index, bool init_lambda,
                          Number*) override {
    if (init_z || init_lambda) return false;
    if (init_x)
      for (Index i = 0; i < n; ++i) x[i] = std::clamp(start_[i], lower_[i], upper_[i]);
    return true;
  }

  // Ipopt asks for the value at a trial point, and, when its line search accepts the point (most
  // of the time), for the gradient and the Hessian there next.  So the value is evaluated with
  // its derivatives, kept for those calls: one pass over the legs instead of two.  The value is
  // the same bits either way (the derivatives are accumulated beside it, not into it).
  bool eval_f(Index n, const Number* x, bool, Number& obj_value) override {
    obj_value = EvaluateAt(n, x);
    return std::isfinite(obj_value);  // false makes Ipopt cut the step rather than take a NaN
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad_f) override {
    EvaluateAt(n, x);
    std::copy(gradient_.begin(), gradient_.end(), grad_f);
    return AllFinite(grad_f, n);
  }

  bool eval_g(Index, const Number*, bool, Index, Number*) override { return true; }
  bool eval_jac_g(Index, const Number*, bool, Index, Index, Index*, Index*, Number*) override { return true; }

  bool eval_h(Index, const Number* x, bool, Number obj_factor, Index, const Number*, bool, Index nele_hess,
              Index* iRow, Index* jCol, Number* values) override {
    if (values == nullptr) {
      SpacingProblem::HessianStructure(legs_, iRow, jCol);
      return true;
    }
    EvaluateAt(static_cast<Index>(lower_.size()), x);
    for (Index k = 0; k < nele_hess; ++k) values[k] = obj_factor * hessian_[k];
    return AllFinite(values, nele_hess);
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*, const Number*, Index,
                         const Number*, const Number*, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    solution_.assign(x, x + n);
  }

  const std::vector<double>& solution() const { return solution_; }

 private:
  // The value, gradient and Hessian at x, evaluated once per point (at_ holds the last point).
  double EvaluateAt(Index n, const Number* x) {
    if (at_.empty() || !std::equal(at_.begin(), at_.end(), x)) {
      value_ = problem_.Evaluate(x, gradient_.data(), hessian_.data(), team_);
      at_.assign(x, x + n);
    }
    return value_;
  }

  std::vector<double> at_;  // where value_, gradient_ and hessian_ were last evaluated (empty: nowhere)
  double value_ = 0.0;
  control::WorkerTeam* team_;      // the evaluations' threads (null: this one)
  const SpacingProblem& problem_;
  int legs_;
  std::vector<double> start_, lower_, upper_, gradient_, hessian_, solution_;
};

std::mutex& IpoptMutex() {
  static std::mutex m;
  return m;
}

}  // namespace

IpoptOutcome SolveWithIpopt(const SpacingProblem& problem, const std::vector<LegChoice>& start,
                            const IpoptSettings& settings) {
  IpoptOutcome out;
  const int legs = static_cast<int>(problem.legs->size());
  if (legs == 0 || static_cast<int>(start.size()) != legs) {
    out.status = "Invalid_Problem_Definition";
    out.message = "no legs to optimise";
    return out;
  }
  // One lock over the application's whole life: create, Initialize, OptimizeTNLP, destroy.
  std::lock_guard<std::mutex> lock(IpoptMutex());
  try {
    // The evaluations (most of a large solve) on every core; Ipopt and MUMPS stay in this thread.
    // Ipopt's max_cpu_time counts the process's CPU time, the team's threads' included.
    std::unique_ptr<control::WorkerTeam> team;
    if (problem.model.EvaluationsPayForThreads(static_cast<std::size_t>(legs)))
      team = std::make_unique<control::WorkerTeam>();
    Ipopt::SmartPtr<SpacingTnlp> nlp = new SpacingTnlp(problem, start, team.get());
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
    app->RethrowNonIpoptException(true);
    Ipopt::SmartPtr<Ipopt::OptionsList> options = app->Options();
    options->SetIntegerValue("print_level", 0);
    options->SetStringValue("sb", "yes");  // no banner
    options->SetNumericValue("tol", settings.tolerance);
    options->SetIntegerValue("max_iter", settings.max_iterations);
    options->SetNumericValue("max_cpu_time", settings.max_cpu_time_s);  // 3.11 has no max_wall_time
    options->SetStringValue("hessian_approximation", "exact");
    options->SetStringValue("mu_strategy", "adaptive");
    // MUMPS sizes its workspace at the estimate plus this percentage (Ipopt's default, 1000, is
    // eleven times the estimate: a fresh mmap and its page faults at every factorisation, 15 % of
    // a 100-leg solve).  MUMPS asks for more when the estimate falls short and Ipopt retries with
    // it, so the factors, and the plans, are the same bits (cmp on plans and bench --suite optimizer).
    options->SetIntegerValue("mumps_mem_percent", 25);
    if (!settings.derivative_test_file.empty()) {
      options->SetStringValue("derivative_test", "second-order");
      options->SetNumericValue("derivative_test_perturbation", 1e-7);
      options->SetNumericValue("derivative_test_tol", 1e-4);
      options->SetStringValue("output_file", settings.derivative_test_file);
      options->SetIntegerValue("file_print_level", 5);
    }
    // "" rather than the default: Initialize() would otherwise read ./ipopt.opt from the cwd.
    if (app->Initialize("") != Ipopt::Solve_Succeeded) {
      out.status = "Invalid_Option";
      out.message = "Ipopt could not be initialised";
      return out;
    }
    const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
    out.status = StatusName(status);
    out.succeeded = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
    // Statistics() is null after an early abort.
    if (Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics(); IsValid(stats))
      out.iterations = stats->IterationCount();
    const std::vector<double>& x = nlp->solution();
    if (static_cast<int>(x.size()) == problem.variables() && AllFinite(x.data(), problem.variables())) {
      out.choices = SpacingProblem::Unpack(x.data(), legs);
      out.objective = problem.model.Plan(*problem.legs, out.choices, problem.smoothness_weight_m_per_deg).objective;
    } else {
      out.succeeded = false;
      if (out.message.empty()) out.message = "Ipopt returned no finite solution";
    }
  } catch (const std::exception& e) {
    out.succeeded = false;
    out.status = "NonIpopt_Exception_Thrown";
    out.message = e.what();
  }
  return out;
}

}  // namespace tetherplan::planner::internal
