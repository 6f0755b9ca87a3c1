// `tetherplan tune`: NLopt's Subplex on simulated flights, judged on held-apart seeds.
#include "tetherplan/planner/tuning.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "tetherplan/model/error.hpp"

namespace tetherplan::planner {
namespace {

TuningRequest Small(control::ControllerKind c) {
  TuningRequest r;
  r.controller = c;
  r.paths = {{{1.5, 1.0, -1.5}, {1.5, 1.0, 1.5}, {-1.5, 2.0, 1.5}}};
  r.training_trials = 2;
  r.evaluation_trials = 4;
  r.max_evaluations = 6;
  r.band.plants = 2;
  r.seed = 3;
  return r;
}

TEST(Tuning, StaysWithinItsBoundsIsFiniteAndDeterministic) {
  const TuningResult a = TuneController(Small(control::ControllerKind::kComposite));
  EXPECT_EQ(a.algorithm, "LN_SBPLX");
  EXPECT_GT(a.evaluations, 0);
  EXPECT_LE(a.evaluations, 6);
  ASSERT_EQ(a.parameters.size(), 7u);  // kp_L, kp_angles, kd, look-ahead, guard, speed, radius
  for (const auto& p : a.parameters) {
    EXPECT_TRUE(std::isfinite(p.tuned)) << p.name;
    EXPECT_GE(p.tuned, p.lower) << p.name;
    EXPECT_LE(p.tuned, p.upper) << p.name;
  }
  // The best point evaluated is kept: never worse on the training seeds than where it started.
  EXPECT_LE(a.training_tuned.objective, a.training_initial.objective + 1e-12);
  EXPECT_TRUE(std::isfinite(a.evaluation_gain_se));
  EXPECT_EQ(a.tuned.Validate(), "");
  const TuningResult b = TuneController(Small(control::ControllerKind::kComposite));
  for (std::size_t k = 0; k < a.parameters.size(); ++k) EXPECT_EQ(a.parameters[k].tuned, b.parameters[k].tuned);
  EXPECT_EQ(a.evaluation_tuned.objective, b.evaluation_tuned.objective);
  EXPECT_FALSE(a.BriefReport().empty());
}

TEST(Tuning, EachControllerTunesOnlyWhatItHas) {
  EXPECT_EQ(TuneController(Small(control::ControllerKind::kPosition)).parameters.size(), 4u);  // no speed
  EXPECT_EQ(TuneController(Small(control::ControllerKind::kVelocity)).parameters.size(), 2u);  // speed, radius
  TuningRequest gains = Small(control::ControllerKind::kPosition);
  gains.tune_plan_settings = false;
  EXPECT_EQ(TuneController(gains).parameters.size(), 3u);
}

TEST(Tuning, BadRequestsAreUsageErrors) {
  TuningRequest r = Small(control::ControllerKind::kComposite);
  r.paths.clear();
  EXPECT_THROW(TuneController(r), Error);
  r = Small(control::ControllerKind::kComposite);
  r.max_evaluations = 0;
  try {
    TuneController(r);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kUsage);
    EXPECT_NE(std::string(e.what()).find("--evaluations 0"), std::string::npos);
  }
}

}  // namespace
}  // namespace tetherplan::planner
