// The optimiser: the prediction model's derivatives against finite differences (and Ipopt's own
// derivative checker), the fit, Ipopt against a global NLopt search on the same model, and the
// whole optimised plan (verification, fallback, determinism, bad weights).
#include <algorithm>
#include "tetherplan/planner/optimizer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

#include "optimizer/spacing_problem.hpp"
#include "tetherplan/control/parallel.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/model/random.hpp"
#include "tetherplan/planner/detour.hpp"
#include "tetherplan/planner/plan.hpp"
#include "tetherplan/planner/planner.hpp"
#include "tetherplan/planner/plant_aware_model.hpp"
#include "tetherplan/planner/spacing.hpp"

namespace tetherplan::planner {
namespace {

const model::Polyline kPath1{{1.5, 1.0, -1.5}, {1.5, 1.0, 1.5}, {-1.5, 2.0, 1.5}};

// A model with random non-negative coefficients of realistic size (seeded).
PredictionModel RandomModel(model::Rng& rng, control::ControllerKind controller) {
  PredictionModel m;
  m.controller = controller;
  for (PrimitiveFit* f : {&m.velocity, &m.position}) {
    f->error = {0.02 + 0.02 * rng.Uniform01(), 0.5 + rng.Uniform01(), 0.01 * rng.Uniform01(),
                0.05 * rng.Uniform01(),        0.1 * rng.Uniform01(),  0.05 * rng.Uniform01(),
                0.005 * rng.Uniform01()};
    f->angle = {3.0 + 2.0 * rng.Uniform01(), 0.5 * rng.Uniform01(), 0.8 + 0.4 * rng.Uniform01(),
                0.5 * rng.Uniform01(), 2.0 * rng.Uniform01()};
  }
  m.position.error[5] = m.position.error[6] = 0.0;
  m.position.angle[3] = m.position.angle[4] = 0.0;
  return m;
}

std::vector<LegGeometry> Legs(const model::Polyline& reference,
                              control::ControllerKind controller = control::ControllerKind::kComposite) {
  return DescribeLegs(reference, controller, control::SingularityGuard{}, model::PlantParams{}, LegBounds{});
}

// Path 1's legs, a random composite model (seeded) and the spacing problem over them.
struct Path1Problem {
  explicit Path1Problem(std::uint64_t seed) : rng(seed), legs(Legs(kPath1)),
      model(RandomModel(rng, control::ControllerKind::kComposite)) {
    problem.model.per_plan = &model;
    problem.model.controller = model.controller;
    problem.legs = &legs;
  }
  Path1Problem(const Path1Problem&) = delete;  // the problem points into its own members
  model::Rng rng;
  std::vector<LegGeometry> legs;
  PredictionModel model;
  internal::SpacingProblem problem;
};

TEST(PredictionModel, LegGradientAndHessianMatchFiniteDifferences) {
  model::Rng rng(11);
  const auto legs = Legs(kPath1);
  int checked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const PredictionModel m = RandomModel(rng, control::ControllerKind::kComposite);
    const LegGeometry& leg = legs[trial % legs.size()];
    const double w = 0.001 + 0.1 * rng.Uniform01();
    const LegChoice c{1.0 + (leg.max_segments - 1.0) * rng.Uniform01(), 0.15 + 0.4 * rng.Uniform01(),
                      0.2 + 0.6 * rng.Uniform01(), rng.Uniform01()};
    const LegObjective o = m.Leg(leg, c, w);
    auto at = [&](int k, double h) {
      LegChoice d = c;
      double* v[] = {&d.segments, &d.speed_mps, &d.acceptance_radius_m, &d.velocity_share};
      *v[k] += h;
      return m.Leg(leg, d, w);
    };
    for (int k = 0; k < 4; ++k) {
      const double h = 1e-6;
      const double fd = (at(k, h).value - at(k, -h).value) / (2 * h);
      EXPECT_NEAR(o.gradient[k], fd, 1e-6 * std::max(1.0, std::abs(fd))) << "gradient " << k << " trial " << trial;
      for (int j = 0; j < 4; ++j) {
        const double fh = (at(k, h).gradient[j] - at(k, -h).gradient[j]) / (2 * h);
        EXPECT_NEAR(o.hessian[j][k], fh, 1e-5 * std::max(1.0, std::abs(fh))) << "hessian " << j << k;
      }
      ++checked;
    }
    EXPECT_TRUE(std::isfinite(o.value));
  }
  EXPECT_EQ(checked, 1200);
}

TEST(SpacingProblem, GradientAndHessianOfTheWholeProblemMatchFiniteDifferences) {
  Path1Problem fixture(12);
  model::Rng& rng = fixture.rng;
  internal::SpacingProblem& p = fixture.problem;
  p.speed_regularisation = 1e-3;  // large enough to be seen in the check
  std::vector<double> lo, hi;
  p.Bounds(lo, hi);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> x(lo.size());
    for (std::size_t k = 0; k < x.size(); ++k) x[k] = lo[k] + (hi[k] - lo[k]) * rng.Uniform01();
    std::vector<double> g(x.size()), hv(internal::SpacingProblem::HessianEntries(2));
    p.Evaluate(x.data(), g.data(), hv.data());
    std::vector<int> rows(hv.size()), cols(hv.size());
    internal::SpacingProblem::HessianStructure(2, rows.data(), cols.data());
    for (std::size_t k = 0; k < x.size(); ++k) {
      const double h = 1e-6;
      std::vector<double> a = x, b = x;
      a[k] += h;
      b[k] -= h;
      std::vector<double> ga(x.size()), gb(x.size());
      const double fa = p.Evaluate(a.data(), ga.data(), nullptr), fb = p.Evaluate(b.data(), gb.data(), nullptr);
      EXPECT_NEAR(g[k], (fa - fb) / (2 * h), 1e-6);
      for (std::size_t e = 0; e < hv.size(); ++e)
        if (cols[e] == static_cast<int>(k)) {
          EXPECT_NEAR(hv[e], (ga[rows[e]] - gb[rows[e]]) / (2 * h), 1e-5);
        }
    }
  }
}

// A long path's legs are evaluated on a team of threads (Ipopt's evaluations, the grid start):
// each leg into its own slot, summed in order, so the value, the gradient and the Hessian are the
// bits of the one-thread evaluation.
TEST(SpacingProblem, EvaluatedOnATeamItIsTheOneThreadEvaluationBitForBit) {
  const PlantAwareModel& shipped = ShippedModel(model::PlantModel::kKinematic);
  ASSERT_FALSE(shipped.empty());
  model::Polyline path;
  for (int k = 0; k <= 40; ++k) path.push_back({(5.0 + std::sin(0.4 * k)) * std::sin(0.2 * k), 3.0, 5.0 * std::cos(0.2 * k)});
  const std::vector<LegGeometry> legs = Legs(path);
  ASSERT_GE(legs.size(), internal::kParallelLegs);
  const std::vector<model::PlantParams> band =
      model::PlantBand(model::PlantParams{}, model::PlantBandOptions{});
  internal::SpacingProblem p;
  p.model.plant_aware = &shipped;
  p.model.band = &band;
  p.model.Prepare(legs);
  p.legs = &legs;
  std::vector<double> lo, hi;
  p.Bounds(lo, hi);
  model::Rng rng(5);
  control::WorkerTeam team(2);
  ASSERT_EQ(team.threads(), 2u);
  const int n = internal::SpacingProblem::HessianEntries(static_cast<int>(legs.size()));
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<double> x(lo.size());
    for (std::size_t k = 0; k < x.size(); ++k) x[k] = lo[k] + (hi[k] - lo[k]) * rng.Uniform01();
    std::vector<double> g1(x.size()), g2(x.size()), h1(n), h2(n);
    const double v1 = p.Evaluate(x.data(), g1.data(), h1.data()), v2 = p.Evaluate(x.data(), g2.data(), h2.data(), &team);
    EXPECT_EQ(std::memcmp(&v1, &v2, sizeof v1), 0) << trial;
    EXPECT_EQ(std::memcmp(g1.data(), g2.data(), g1.size() * sizeof(double)), 0) << trial;
    EXPECT_EQ(std::memcmp(h1.data(), h2.data(), h1.size() * sizeof(double)), 0) << trial;
    const double f2 = p.Evaluate(x.data(), nullptr, nullptr, &team);
    EXPECT_EQ(std::memcmp(&v1, &f2, sizeof v1), 0) << trial;
  }
}

TEST(SpacingProblem, IpoptsDerivativeCheckerFindsNoError) {
  Path1Problem fixture(13);
  internal::SpacingProblem& p = fixture.problem;
  internal::IpoptSettings s;
  const std::string report = ::testing::TempDir() + "/ipopt_derivative_check.txt";
  s.derivative_test_file = report;
  const internal::IpoptOutcome out =
      internal::SolveWithIpopt(p, {LegChoice{3, 0.3, 0.4, 0.5}, LegChoice{3, 0.3, 0.4, 0.5}}, s);
  EXPECT_TRUE(out.succeeded) << out.status;
  std::ifstream in(report);
  std::stringstream text;
  text << in.rdbuf();
  ASSERT_FALSE(text.str().empty()) << "Ipopt wrote no report to " << report;
  EXPECT_NE(text.str().find("No errors detected by derivative checker"), std::string::npos) << text.str();
  std::remove(report.c_str());
}

// Ipopt 3.11's MUMPS aborted with four threads solving at once (../shared/docs/dependencies.md):
// the adapter serialises every solve, so concurrent callers all succeed, with the same answer.
TEST(SpacingProblem, ConcurrentSolvesAreSerialisedAndAgree) {
  Path1Problem fixture(14);
  const auto& legs = fixture.legs;
  internal::SpacingProblem& p = fixture.problem;
  const std::vector<LegChoice> start(legs.size(), LegChoice{2, 0.3, 0.4, 0.5});
  std::vector<internal::IpoptOutcome> out(8);
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t)
    threads.emplace_back([&, t] {
      for (int k = 0; k < 5; ++k) out[t] = internal::SolveWithIpopt(p, start, internal::IpoptSettings{});
    });
  for (auto& t : threads) t.join();
  for (const auto& o : out) {
    EXPECT_TRUE(o.succeeded) << o.status;
    EXPECT_EQ(o.objective, out[0].objective);
    EXPECT_EQ(o.iterations, out[0].iterations);
  }
}

// Drake-style conformance: the same problems on Ipopt and on NLopt's global DIRECT-L.
class IpoptAgainstNlopt : public ::testing::TestWithParam<int> {};

TEST_P(IpoptAgainstNlopt, ReachTheSameOptimum) {
  model::Rng rng(100 + GetParam());
  const control::ControllerKind controller =
      GetParam() % 3 == 0 ? control::ControllerKind::kVelocity : control::ControllerKind::kComposite;
  const model::Polyline path = GetParam() % 2 == 0 ? kPath1
                                                   : model::Polyline{{2, 1, 2}, {2, 1, -2}, {-2, 1.5, -2}};
  const auto legs = Legs(path, controller);
  const PredictionModel m = RandomModel(rng, controller);
  internal::SpacingProblem p;
  p.model.per_plan = &m;
  p.model.controller = m.controller;
  p.legs = &legs;
  p.smoothness_weight_m_per_deg = 0.005 + 0.02 * rng.Uniform01();
  std::vector<LegChoice> start(legs.size(), LegChoice{2, 0.3, 0.4, 1.0});
  if (controller != control::ControllerKind::kVelocity)
    for (auto& c : start) c.velocity_share = 0.5;
  const internal::IpoptOutcome ipopt = internal::SolveWithIpopt(p, start, internal::IpoptSettings{});
  const internal::GlobalOutcome global = internal::SolveGloballyWithNlopt(p, 20000);
  ASSERT_TRUE(ipopt.succeeded) << ipopt.status;
  ASSERT_TRUE(global.succeeded);
  EXPECT_NEAR(ipopt.objective, global.objective, 1e-4) << "Ipopt " << ipopt.objective << ", NLopt " << global.objective;
}
INSTANTIATE_TEST_SUITE_P(Problems, IpoptAgainstNlopt, ::testing::Range(0, 6));

TEST(ExactBow, EqualLengthLegArcsAndDenseWaypointsStraightenIt) {
  // Path 1's first leg: both ends at L = 2.345 m and azimuths 90 deg apart.  Held at constant
  // (L, theta) the UAV swings round a circle of radius 2.12 m, whose middle is
  // 2.12 (1 - cos 45 deg) = 0.62 m off the chord (the arc of the paper's Fig. 6).
  const Vec3 a{1.5, 1.0, -1.5}, b{1.5, 1.0, 1.5};
  const double b1 = ExactBow(a, b, 1), b4 = ExactBow(a, b, 4), b8 = ExactBow(a, b, 8);
  EXPECT_GT(b1, 0.3);
  EXPECT_LT(b1, 0.62);  // a mean below the peak
  EXPECT_NEAR(b4 / b8, 4.0, 0.5);  // sagitta: ~ h^2
  // A radial leg is a straight line in tether coordinates too: no bow.
  EXPECT_LT(ExactBow({1, 1, 1}, {3, 3, 3}, 1), 1e-9);
  const auto legs = Legs(kPath1);
  EXPECT_NEAR(legs[0].Bow(1.0), b1, 0.1 * b1);  // the smooth fit follows the exact values
  EXPECT_NEAR(legs[0].Bow(4.0), b4, 0.1 * b4 + 1e-3);
}

TEST(FitPredictionModel, RecoversAModelFromItsOwnNoiseFreePredictions) {
  model::Rng rng(21);
  const model::Polyline square{{2, 1, 2}, {2, 1, -2}, {-2, 1, -2}, {-2, 1, 2}, {2, 1.5, 2}};
  const auto legs = Legs(square);
  PredictionModel truth = RandomModel(rng, control::ControllerKind::kComposite);
  std::vector<LegObservation> obs;
  for (int k = 0; k < 400; ++k) {
    LegObservation o;
    o.leg = k % static_cast<int>(legs.size());
    const LegGeometry& leg = legs[o.leg];
    o.choice = LegChoice{std::round(1.0 + (leg.max_segments - 1.0) * rng.Uniform01()), 0.15 + 0.45 * rng.Uniform01(),
                         0.2 + 0.6 * rng.Uniform01(), rng.Uniform01() < 0.5 ? 0.0 : 1.0};
    const LegObjective p = truth.Leg(leg, o.choice, 0.01);
    o.error_m = p.error_m;
    o.angle_deg = p.angle_deg;
    obs.push_back(o);
  }
  const PredictionModel fit = FitPredictionModel(control::ControllerKind::kComposite, legs, obs);
  EXPECT_GT(fit.velocity.observations, 150);
  EXPECT_GT(fit.position.observations, 150);
  EXPECT_LT(fit.velocity.error_rms_residual_m, 5e-3);
  EXPECT_LT(fit.position.angle_rms_residual_deg, 0.05);
  for (const auto& o : obs) {
    const LegObjective p = fit.Leg(legs[o.leg], o.choice, 0.01);
    EXPECT_NEAR(p.error_m, o.error_m, 0.01);
    EXPECT_NEAR(p.angle_deg, o.angle_deg, 0.1);
  }
  for (double c : fit.velocity.error) EXPECT_GE(c, 0.0);
  for (double c : fit.position.angle) EXPECT_GE(c, 0.0);
}

TEST(BuildWaypoints, KeepsEveryCornerAndCarriesEachLegsChoice) {
  const auto legs = Legs(kPath1);
  std::vector<int> first;
  const auto w = BuildWaypoints(legs, {LegChoice{3, 0.5, 0.3, 1.0}, LegChoice{2, 0.2, 0.6, 0.0}},
                                control::ControllerKind::kComposite, 0.4, &first);
  ASSERT_EQ(w.size(), 6u);
  EXPECT_EQ(first, (std::vector<int>{0, 3, 5}));
  EXPECT_EQ(w[3].position, kPath1[1]);
  EXPECT_EQ(w[5].position, kPath1[2]);
  EXPECT_EQ(w[2].mode, control::Primitive::kVelocity);
  EXPECT_DOUBLE_EQ(w[2].speed_mps, 0.5);
  EXPECT_EQ(w[4].mode, control::Primitive::kPosition);
  EXPECT_DOUBLE_EQ(w[4].acceptance_radius_m, 0.6);
  EXPECT_DOUBLE_EQ(w[5].acceptance_radius_m, 0.4);  // the mission's end keeps its own radius
}

// Regression: the verification's `uniform:H` candidates were not the plans `--spacing uniform:H`
// writes on legs near the apex (the whole leg was flown by position control instead of AssignModes'
// sub-leg rule), so "kept uniform:0.2" named a plan the user could not reproduce.
TEST(BuildWaypoints, UniformChoicesAreExactlyTheUniformPlans) {
  for (const model::Polyline& path : {kPath1, model::Polyline{{1.06, 1.5, 1.06}, {-1.06, 1.5, -1.06}}})
    for (double h : {0.2, 0.5, 1.0, 1.5, 3.0}) {
      PlanRequest r;
      r.path = path;
      r.planning = PlanningMode::kOff;
      r.spacing = ParseSpacingSpec("uniform:" + std::to_string(h));
      r.prediction_trials = 0;
      const Plan uniform = MakePlan(r).plan;
      const auto legs = Legs(path);
      std::vector<LegChoice> choices;
      for (const auto& leg : legs)
        choices.push_back({static_cast<double>(UniformParts(leg.start, leg.end, h)), 0.3, 0.4,
                           leg.velocity_allowed ? 1.0 : 0.0});
      const auto w = BuildWaypoints(legs, choices, control::ControllerKind::kComposite, 0.4);
      ASSERT_EQ(w.size(), uniform.waypoints.size()) << h;
      for (std::size_t k = 0; k < w.size(); ++k) {
        EXPECT_LT((w[k].position - uniform.waypoints[k].position).norm(), 1e-12) << h << " waypoint " << k;
        EXPECT_EQ(w[k].mode, uniform.waypoints[k].mode) << h << " waypoint " << k;
        EXPECT_EQ(w[k].speed_mps, uniform.waypoints[k].speed_mps);
        EXPECT_EQ(w[k].acceptance_radius_m, uniform.waypoints[k].acceptance_radius_m);
      }
    }
}

PlanRequest OptimizedRequest(const model::Polyline& path) {
  PlanRequest r;
  r.path = path;
  r.planning = PlanningMode::kOff;
  r.seed = 3;
  return r;
}

TEST(MakePlan, OptimizedPlanIsVerifiedCompleteAndKeepsEveryCorner) {
  const PlanResult result = MakePlan(OptimizedRequest(kPath1));
  const Plan& plan = result.plan;
  EXPECT_EQ(plan.spacing.kind, SpacingSpec::Kind::kOptimized);
  EXPECT_EQ(plan.solver.status, "Solve_Succeeded");
  EXPECT_GT(plan.solver.iterations, 0);
  EXPECT_TRUE(plan.predicted.has_band);
  EXPECT_TRUE(plan.predicted.has_model);
  EXPECT_EQ(plan.predicted.band_plants, 8);
  EXPECT_DOUBLE_EQ(plan.predicted.completion_rate, 1.0);
  EXPECT_LE(plan.predicted.objective_min, plan.predicted.objective);
  EXPECT_GE(plan.predicted.objective_max, plan.predicted.objective);
  for (const auto& corner : kPath1) {
    bool found = false;
    for (const auto& w : plan.waypoints) found = found || w.position == corner;
    EXPECT_TRUE(found) << "corner dropped";
  }
  for (const auto& w : plan.waypoints) {
    EXPECT_GE(w.speed_mps, 0.15 - 1e-12);
    EXPECT_LE(w.speed_mps, 0.6 + 1e-12);
    EXPECT_GE(w.acceptance_radius_m, 0.2 - 1e-12);
    EXPECT_LE(w.acceptance_radius_m, 0.8 + 1e-12);
  }
  // Verify, do not trust: the kept plan is the best measured of the finalists.
  const OptimizerSummary& s = result.optimizer;
  ASSERT_GE(s.chosen, 0);
  const VerifiedCandidate& kept = s.candidates[s.chosen];
  EXPECT_EQ(kept.name, plan.selected);
  for (const auto& c : s.candidates) {
    EXPECT_GE(kept.completion_rate, c.completion_rate);
    if (c.trials == kept.trials && c.completion_rate == kept.completion_rate) {
      EXPECT_LE(kept.objective, c.objective);
    }
  }
  EXPECT_FALSE(s.BriefReport().empty());
  // The plan file round-trips byte for byte.
  const std::string json = PlanToJson(plan);
  EXPECT_EQ(PlanToJson(ParsePlanJson(json, "p.json")), json);
}

// The verification judges its flights against the scene: in issue 9's box scene (a detour that
// keeps only uav_radius from the box) the flights collide, the plan says so in predicted
// completion, and plan warns.  (Planning clear of the tracking error is issue 9's.)
// Without the safety verification (--safety-trials 0) the optimiser's own verification still
// judges its flights against the scene: the box across the path collides, and the plan says so.
TEST(MakePlan, UnverifiedPlanCountsCollisionsAndWarns) {
  PlanRequest r;
  r.path = {{-1.5, 1, 1}, {1.5, 1, 1}};
  r.scene.singular_cone_half_angle_deg = 12.0;
  r.scene.uav_radius_m = 0.2;
  r.scene.obstacles = {Obstacle::Box({-0.4, 0.0, 0.6}, {0.4, 1.8, 1.4})};
  r.seed = 0;  // its no-margin detour grazes the box (every seed's does, some more than others)
  r.safety.trials = 0;
  ConfigureOmpl(1);
  const PlanResult result = MakePlan(r);
  EXPECT_LT(result.plan.predicted.completion_rate, 1.0);
  bool warned = false, unverified = false;
  for (const auto& w : result.warnings) {
    warned = warned || w.find("verification flights") != std::string::npos;
    unverified = unverified || w.find("not verified in flight") != std::string::npos;
  }
  EXPECT_TRUE(warned);
  EXPECT_TRUE(unverified);
  EXPECT_TRUE(result.plan.safety.has);
  EXPECT_EQ(result.plan.safety.trials, 0);
  ASSERT_TRUE(result.plan.has_scene);
  EXPECT_EQ(result.plan.scene.obstacles.size(), 1u);
}

TEST(MakePlan, OptimizedPlanIsDeterministic) {
  const std::string a = PlanToJson(MakePlan(OptimizedRequest(kPath1)).plan);
  const std::string b = PlanToJson(MakePlan(OptimizedRequest(kPath1)).plan);
  EXPECT_EQ(a, b);
  PlanRequest other = OptimizedRequest(kPath1);
  other.seed = 4;
  EXPECT_NE(PlanToJson(MakePlan(other).plan), a);
}

// The uniform plans' first verification flights fly while Ipopt solves (on the other cores), or
// after it on one thread (an MPI rank, a campaign's worker): the same plan either way.
TEST(MakePlan, TheSamePlanWhetherTheUniformFlightsOverlapTheSolveOrNot) {
  const std::string overlapped = PlanToJson(MakePlan(OptimizedRequest(kPath1)).plan);
  control::SetDefaultThreads(1);
  const std::string after = PlanToJson(MakePlan(OptimizedRequest(kPath1)).plan);
  control::SetDefaultThreads(0);
  EXPECT_EQ(overlapped, after);
}

TEST(MakePlan, IpoptFailureFallsBackToTheBestVerifiedUniformPlan) {
  PlanRequest r = OptimizedRequest(kPath1);
  r.optimizer.max_iterations = 0;  // Ipopt stops at once: Maximum_Iterations_Exceeded
  const PlanResult result = MakePlan(r);
  EXPECT_EQ(result.plan.solver.status, "Maximum_Iterations_Exceeded");
  EXPECT_TRUE(result.optimizer.fell_back);
  EXPECT_EQ(result.plan.selected.rfind("uniform:", 0), 0u) << result.plan.selected;
  EXPECT_NE(result.plan.solver.message.find("kept the best verified uniform plan"), std::string::npos);
  ASSERT_FALSE(result.warnings.empty());
  EXPECT_TRUE(result.plan.legs.empty());
  EXPECT_TRUE(std::isfinite(result.plan.predicted.objective));
  EXPECT_GE(result.plan.waypoints.size(), 3u);
}

// Issue 21, item 4: the verification flies the optimised plan's neighbours in speed and radius (its
// counts and primitives, every leg's speed or radius scaled within the leg's bounds), and flies no
// waypoint list twice: a uniform density that makes the same plan as another (uniform:3 and
// uniform:1.5 on legs shorter than 1.5 m) is listed once, the other name in its same_as.
TEST(MakePlan, VerificationFliesTheNeighboursAndNoPlanTwice) {
  PlanRequest r = OptimizedRequest({{1.5, 1.0, -0.5}, {1.5, 1.0, 0.5}, {0.5, 1.5, 0.5}, {0.5, 1.2, -0.4}});
  r.safety.trials = 0;
  const PlanResult result = MakePlan(r);
  const OptimizerSummary& s = result.optimizer;
  std::vector<std::string> names, duplicates;
  for (const VerifiedCandidate& c : s.candidates) {
    names.push_back(c.name);
    duplicates.insert(duplicates.end(), c.same_as.begin(), c.same_as.end());
  }
  for (const char* n : {"optimized", "optimized:slower", "optimized:faster", "optimized:tighter", "optimized:wider",
                        "optimized:sparser", "optimized:denser"}) {
    const bool listed = std::find(names.begin(), names.end(), n) != names.end();
    const bool same = std::find(duplicates.begin(), duplicates.end(), n) != duplicates.end();
    EXPECT_TRUE(listed != same) << n << ": listed " << listed << ", same as another " << same;
  }
  EXPECT_EQ(s.candidates.front().name, "optimized");
  // Every leg is shorter than 1.5 m: uniform:3 is uniform:1.5, flown once.
  EXPECT_EQ(std::find(names.begin(), names.end(), "uniform:3"), names.end());
  EXPECT_NE(std::find(duplicates.begin(), duplicates.end(), "uniform:3"), duplicates.end());
  for (std::size_t a = 0; a < names.size(); ++a)
    for (std::size_t b = 0; b < a; ++b) EXPECT_NE(names[a], names[b]);
  // The neighbours in speed and radius have the optimised plan's waypoint count, the denser one
  // more and the sparser one no more; whichever is kept, it is a listed candidate.
  for (const VerifiedCandidate& c : s.candidates) {
    const int n = s.candidates.front().waypoints;
    if (c.name == "optimized:denser") {
      EXPECT_GT(c.waypoints, n);
    } else if (c.name == "optimized:sparser") {
      EXPECT_LT(c.waypoints, n);
    } else if (c.name.rfind("optimized:", 0) == 0 && c.name.find('+') == std::string::npos) {
      EXPECT_EQ(c.waypoints, n) << c.name;
    }
  }
  EXPECT_EQ(s.candidates[s.chosen].name, result.plan.selected);
  EXPECT_NE(s.BriefReport().find("uniform:1.5 = uniform:3"), std::string::npos) << s.BriefReport();
}

// Issue 21, item 4: the verification searches in flight round the first round's leader (its
// neighbours, named after it), and steps only where the pairing says a neighbour beats it by more
// than its noise.  Path 2 as `plan` makes it (its detour round the cone): the first round's leader
// is a uniform plan, and two steps from it are kept.  A search that never steps writes the plan
// without the search, byte for byte: the neighbours it flew are listed, never chosen.
TEST(MakePlan, TheFlightsSearchRoundTheLeaderAndStepOnlyOnAPairedWin) {
  PlanRequest r;
  r.path = {{1.06, 1.5, 1.06}, {-1.06, 1.5, -1.06}};
  r.safety.trials = 0;
  const PlanResult searched = MakePlan(r);
  const OptimizerSummary& s = searched.optimizer;
  std::vector<std::string> names;
  int first_round = s.candidates.front().trials;
  for (const VerifiedCandidate& c : s.candidates) first_round = std::min(first_round, c.trials);
  for (const VerifiedCandidate& c : s.candidates) {
    const std::size_t plus = c.name.rfind('+');
    // A search candidate's parent is listed before it; it flew the first round's trials, and a
    // finalist's twice as many again.
    if (plus != std::string::npos) {
      EXPECT_NE(std::find(names.begin(), names.end(), c.name.substr(0, plus)), names.end()) << c.name;
      EXPECT_TRUE(c.trials == first_round || c.trials == 3 * first_round) << c.name << " " << c.trials;
    }
    EXPECT_EQ(std::find(names.begin(), names.end(), c.name), names.end()) << c.name << " listed twice";
    names.push_back(c.name);
  }
  EXPECT_EQ(searched.plan.selected, "uniform:0.2+faster+faster") << s.BriefReport();
  // Five finalists on a short path (its first round all 12 trials).
  EXPECT_EQ(first_round, 12);
  EXPECT_EQ(std::count_if(s.candidates.begin(), s.candidates.end(),
                          [&](const VerifiedCandidate& c) { return c.trials == 3 * first_round; }),
            5);
  EXPECT_EQ(s.candidates[s.chosen].name, searched.plan.selected);

  r.optimizer.search_rounds = 0;
  const PlanResult plain = MakePlan(r);
  for (const VerifiedCandidate& c : plain.optimizer.candidates) EXPECT_EQ(c.name.find('+'), std::string::npos);
  EXPECT_EQ(plain.plan.selected.find('+'), std::string::npos);
  r.optimizer.search_rounds = 2;
  r.optimizer.search_step_standard_errors = 100.0;
  const PlanResult never = MakePlan(r);
  EXPECT_GT(never.optimizer.candidates.size(), plain.optimizer.candidates.size());
  EXPECT_EQ(PlanToJson(never.plan), PlanToJson(plain.plan));
  r.optimizer.search_step_standard_errors = -1.0;
  EXPECT_NE(r.optimizer.Validate().find("search_step_standard_errors -1 must be within [0, 100]"), std::string::npos);
  r.optimizer.search_step_standard_errors = 1.0;
  r.optimizer.search_rounds = 11;
  EXPECT_NE(r.optimizer.Validate().find("search_rounds 11 must be within [0, 10]"), std::string::npos);
}

// A long path, whose first round the verification budget cuts below 12 trials, keeps three
// finalists: its flights are what its plan costs.
TEST(MakePlan, ALongPathsVerificationKeepsItsThreeFinalists) {
  PlanRequest r = OptimizedRequest({{-10, 8, 25}, {10, 8, 25}, {4, 14, 18}});
  r.safety.trials = 0;
  const OptimizerSummary s = MakePlan(r).optimizer;
  int first_round = s.candidates.front().trials;
  for (const VerifiedCandidate& c : s.candidates) first_round = std::min(first_round, c.trials);
  ASSERT_LT(first_round, OptimizerOptions{}.verification_trials);
  EXPECT_EQ(std::count_if(s.candidates.begin(), s.candidates.end(),
                          [&](const VerifiedCandidate& c) { return c.trials == 3 * first_round; }),
            OptimizerOptions{}.long_path_finalists);
  r.optimizer.long_path_finalists = 21;
  EXPECT_NE(r.optimizer.Validate().find("long_path_finalists 21 must be within [0, 20]"), std::string::npos);
}

// Issue 21: with the shipped plant-aware model the composite may fly path 2 over the reel as one
// velocity leg without the apex guard where the plant has no trap (the dynamic plant), never
// where it has (the kinematic plant); the flag survives the plan file; a plant outside the
// model's band is calibrated per plan, and says so.
TEST(MakePlan, TheShippedModelUnguardsTheApexOnlyWhereThePlantHasNoTrap) {
  ASSERT_FALSE(ShippedModel(model::PlantModel::kKinematic).empty());
  ASSERT_FALSE(ShippedModel(model::PlantModel::kDynamic).empty());
  PlanRequest r;
  r.path = {{1.06, 1.5, 1.06}, {-1.06, 1.5, -1.06}};
  r.planning = PlanningMode::kOff;
  r.safety.trials = 40;
  auto unguarded = [](const Plan& p) {
    int n = 0;
    for (const auto& w : p.waypoints) n += w.guarded ? 0 : 1;
    return n;
  };
  const PlanResult kinematic = MakePlan(r);
  EXPECT_EQ(kinematic.optimizer.calibration_flights, 0);
  EXPECT_NE(kinematic.optimizer.model_source.find("plant-aware model (shipped, kinematic)"), std::string::npos);
  EXPECT_EQ(unguarded(kinematic.plan), 0);
  r.plant.model = model::PlantModel::kDynamic;
  const PlanResult dynamic = MakePlan(r);
  // The optimised plan or one of its neighbours in speed and radius (the same legs and primitives).
  ASSERT_EQ(dynamic.plan.selected.rfind("optimized", 0), 0u) << dynamic.plan.selected;
  EXPECT_GT(unguarded(dynamic.plan), 0);
  EXPECT_EQ(dynamic.plan.predicted.completion_rate, 1.0);
  const Plan back = ParsePlanJson(PlanToJson(dynamic.plan), "p.json");
  EXPECT_EQ(unguarded(back), unguarded(dynamic.plan));
  EXPECT_EQ(PlanToJson(back), PlanToJson(dynamic.plan));
  // Twice the trained band's gusts: calibrated on the plan's own flights, with the reason.
  r.plant = model::PlantParams{};
  r.plant.gust_std_mps = 0.2;
  const PlanResult outside = MakePlan(r);
  EXPECT_GT(outside.optimizer.calibration_flights, 0);
  ASSERT_FALSE(outside.warnings.empty());
  EXPECT_NE(outside.warnings.front().find("gust_std_mps 0.2 is outside the model's trained band"), std::string::npos)
      << outside.warnings.front();
}

TEST(MakePlan, SmoothnessWeightOutsideItsLimitsIsAUsageError) {
  for (double w : {0.0, -0.01, std::nan(""), 1.0000001, 1e9}) {
    PlanRequest r = OptimizedRequest(kPath1);
    r.smoothness_weight_m_per_deg = w;
    try {
      MakePlan(r);
      ADD_FAILURE() << "weight " << w << " accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kUsage);
      EXPECT_NE(std::string(e.what()).find("must be within (0, 1]"), std::string::npos) << e.what();
    }
  }
  for (double w : {1e-6, 1.0}) {  // just inside
    PlanRequest r = OptimizedRequest(kPath1);
    r.spacing = ParseSpacingSpec("uniform:1");
    r.smoothness_weight_m_per_deg = w;
    EXPECT_NO_THROW(MakePlan(r));
  }
}

TEST(MakePlan, ParetoFrontTradesErrorForSmoothness) {
  PlanRequest r = OptimizedRequest(kPath1);
  r.pareto_weights = {0.001, 0.1};
  const PlanResult result = MakePlan(r);
  ASSERT_EQ(result.pareto.size(), 2u);
  const ParetoPoint &low = result.pareto[0], &high = result.pareto[1];
  // On the model the front is monotone: a heavier weight on the angle never buys a larger angle.
  EXPECT_LE(high.model_angular_difference_deg, low.model_angular_difference_deg + 1e-9);
  EXPECT_GE(high.model_cross_track_error_m, low.model_cross_track_error_m - 1e-9);
  for (const auto& p : result.pareto) {
    EXPECT_GT(p.waypoints, 2);
    EXPECT_TRUE(std::isfinite(p.cross_track_error_m));
  }
}

TEST(MakePlan, OptimizerOptionsValidateThemselves) {
  EXPECT_EQ(OptimizerOptions{}.Validate(), "");
  OptimizerOptions o;
  o.bounds.max_speed_mps = 0.0;
  EXPECT_NE(o.Validate().find("--max-speed"), std::string::npos);
  o = OptimizerOptions{};
  o.band.fraction = 0.95;
  EXPECT_NE(o.Validate().find("fraction"), std::string::npos);
  o = OptimizerOptions{};
  o.verification_trials = 0;
  EXPECT_NE(o.Validate().find("verification trials"), std::string::npos);
}

}  // namespace
}  // namespace tetherplan::planner
