// The plant-aware prediction model's pieces: the network's exact derivatives, its training, the
// model's leg objective against finite differences, its file round trip, its trained band.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "tetherplan/control/metrics.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/model/kinematics.hpp"
#include "tetherplan/model/plant_band.hpp"
#include "tetherplan/model/random.hpp"
#include "tetherplan/planner/flight_batch.hpp"
#include "tetherplan/planner/leg_network.hpp"
#include "tetherplan/planner/plant_aware_model.hpp"

namespace tetherplan::planner {
namespace {

LegNetwork RandomNetwork(int inputs, int hidden, int outputs, model::Rng& rng) {
  LegNetwork n;
  n.in_mean = Eigen::VectorXd::Zero(inputs);
  n.in_scale = Eigen::VectorXd::Ones(inputs);
  n.out_mean = Eigen::VectorXd::Zero(outputs);
  n.out_scale = Eigen::VectorXd::Ones(outputs);
  n.w1 = Eigen::MatrixXd(hidden, inputs);
  n.b1 = Eigen::VectorXd(hidden);
  n.w2 = Eigen::MatrixXd(outputs, hidden);
  n.b2 = Eigen::VectorXd(outputs);
  for (int i = 0; i < inputs; ++i) {
    n.in_mean[i] = rng.StandardNormal();
    n.in_scale[i] = 0.5 + rng.Uniform01();
  }
  for (int o = 0; o < outputs; ++o) {
    n.out_mean[o] = rng.StandardNormal();
    n.out_scale[o] = 0.1 + rng.Uniform01();
    n.b2[o] = rng.StandardNormal();
  }
  for (int j = 0; j < hidden; ++j) {
    n.b1[j] = rng.StandardNormal();
    for (int i = 0; i < inputs; ++i) n.w1(j, i) = 0.4 * rng.StandardNormal();
    for (int o = 0; o < outputs; ++o) n.w2(o, j) = rng.StandardNormal();
  }
  return n;
}

// Inputs that read the variables through smooth maps (as LegModelInputs' do).
std::vector<NetworkInput> Inputs(const std::array<double, 3>& q, int n) {
  std::vector<NetworkInput> in;
  for (int i = 0; i < n; ++i) {
    const int var = i % 4 == 3 ? -1 : i % 4;
    if (var < 0) {
      in.push_back({0.3 * i, 0.0, 0.0, -1});
    } else if (i % 2 == 0) {
      in.push_back({std::log(q[var]), 1.0 / q[var], -1.0 / (q[var] * q[var]), var});
    } else {
      in.push_back({q[var] * q[var], 2.0 * q[var], 2.0, var});
    }
  }
  return in;
}

TEST(LegNetwork, GradientAndHessianMatchFiniteDifferences) {
  model::Rng rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const LegNetwork net = RandomNetwork(11, 9, 3, rng);
    const std::array<double, 3> q{1.0 + 5.0 * rng.Uniform01(), 0.2 + rng.Uniform01(), 0.2 + rng.Uniform01()};
    const NetworkOutput y = net.EvaluateWithDerivatives(Inputs(q, 11));
    for (int j = 0; j < 3; ++j) {
      const double h = 1e-5 * q[j];
      std::array<double, 3> up = q, down = q;
      up[j] += h;
      down[j] -= h;
      const NetworkOutput yu = net.EvaluateWithDerivatives(Inputs(up, 11));
      const NetworkOutput yd = net.EvaluateWithDerivatives(Inputs(down, 11));
      for (int o = 0; o < 3; ++o) {
        const double fd = (yu.value[o] - yd.value[o]) / (2 * h);
        EXPECT_NEAR(y.gradient[o][j], fd, 1e-6 * (1 + std::abs(fd))) << "trial " << trial << " o " << o << " j " << j;
        for (int k = 0; k < 3; ++k) {
          const double fd2 = (yu.gradient[o][k] - yd.gradient[o][k]) / (2 * h);
          EXPECT_NEAR(y.hessian[o][j][k], fd2, 1e-5 * (1 + std::abs(fd2)));
        }
      }
    }
    // The plain evaluation agrees with the one with derivatives.
    std::vector<double> raw;
    for (const auto& in : Inputs(q, 11)) raw.push_back(in.value);
    double plain[3];
    net.Evaluate(raw.data(), plain);
    for (int o = 0; o < 3; ++o) EXPECT_NEAR(plain[o], y.value[o], 1e-12 * (1 + std::abs(plain[o])));
  }
}

// Rows over (a, b) in [-2, 2] x [-1, 1], every tenth held out; `targets` appends row r's outputs
// and their masks (drawing any noise from the same stream).
TrainingSet TwoInputRows(int outputs, int rows, std::uint64_t seed,
                         const std::function<void(TrainingSet&, int, double, double, model::Rng&)>& targets) {
  TrainingSet set;
  set.inputs = 2;
  set.outputs = outputs;
  model::Rng rng(seed);
  for (int r = 0; r < rows; ++r) {
    const double a = -2 + 4 * rng.Uniform01(), b = -1 + 2 * rng.Uniform01();
    set.x.insert(set.x.end(), {a, b});
    targets(set, r, a, b, rng);
    set.weight.push_back(1.0);
    set.held_out.push_back(r % 10 == 9);
  }
  return set;
}

TEST(LegNetwork, LearnsASmoothFunctionAndIsDeterministic) {
  // y0 = sin(x0) + x1^2, y1 = x0 x1; y1 missing on a third of the rows.
  TrainingSet set = TwoInputRows(2, 4000, 3, [](TrainingSet& t, int r, double a, double b, model::Rng&) {
    t.y.insert(t.y.end(), {std::sin(a) + b * b, a * b});
    t.mask.insert(t.mask.end(), {1, static_cast<unsigned char>(r % 3 != 0)});
  });
  TrainingOptions options;
  options.hidden = 16;
  options.epochs = 40;
  options.batch = 32;
  TrainingSummary summary;
  const LegNetwork net = TrainLegNetwork(set, options, &summary);
  EXPECT_LT(summary.held_out_rms[0], 0.08);
  EXPECT_LT(summary.held_out_rms[1], 0.08);
  const LegNetwork again = TrainLegNetwork(set, options);
  EXPECT_EQ(net.w1, again.w1);
  EXPECT_EQ(net.w2, again.w2);
  options.hidden = 0;
  EXPECT_THROW(TrainLegNetwork(set, options), Error);
  set.x[5] = std::nan("");
  options.hidden = 4;
  EXPECT_THROW(TrainLegNetwork(set, options), Error);
}

// Polyak averaging over the last third's steps: on noisy rows, with a step large enough for Adam
// to wander, the averaged network lies nearer the noise-free function than the last step's does;
// and it is deterministic.
TEST(LegNetwork, AveragingTheLastThirdsStepsSmoothsTheWanderOfTheLastSteps) {
  auto truth = [](double a, double b) { return std::sin(a) + b * b; };
  const TrainingSet set = TwoInputRows(1, 6000, 11, [&](TrainingSet& t, int, double a, double b, model::Rng& rng) {
    t.y.push_back(truth(a, b) + 0.3 * rng.StandardNormal());
    t.mask.push_back(1);
  });
  TrainingOptions options;
  options.hidden = 16;
  options.epochs = 12;
  options.batch = 16;
  options.learning_rate = 0.01;
  auto error = [&](const LegNetwork& net) {
    double sum = 0.0;
    int n = 0;
    for (double a = -1.9; a <= 1.9; a += 0.1)
      for (double b = -0.95; b <= 0.95; b += 0.1) {
        const double x[2] = {a, b};
        double y[1];
        net.Evaluate(x, y);
        sum += (y[0] - truth(a, b)) * (y[0] - truth(a, b));
        ++n;
      }
    return std::sqrt(sum / n);
  };
  const LegNetwork plain = TrainLegNetwork(set, options);
  options.average = true;
  const LegNetwork averaged = TrainLegNetwork(set, options);
  const LegNetwork again = TrainLegNetwork(set, options);
  EXPECT_EQ(averaged.w1, again.w1);
  EXPECT_EQ(averaged.w2, again.w2);
  EXPECT_NE(averaged.w1, plain.w1);
  EXPECT_LT(error(averaged), error(plain)) << "plain " << error(plain) << " averaged " << error(averaged);
}

PlantAwareModel RandomModel(model::Rng& rng) {
  PlantAwareModel m;
  const int n = static_cast<int>(LegModelInputNames().size());
  m.velocity = RandomNetwork(n, 6, kLegModelOutputs, rng);
  m.position = RandomNetwork(n, 6, kLegModelOutputs, rng);
  // Inputs are logarithms and small ratios: keep the random network's normalisation near them.
  for (LegNetwork* net : {&m.velocity, &m.position}) {
    net->in_mean.setZero();
    net->in_scale.setConstant(0.3);
    net->out_mean << 0.2, 5.0, 0.0;
    net->out_scale << 0.05, 1.0, 0.05;
  }
  m.trained_band["gust_std_mps"] = {0.02, 0.08};
  return m;
}

TEST(PlantAwareModel, LegGradientAndHessianMatchFiniteDifferences) {
  model::Rng rng(11);
  const std::vector<model::PlantParams> plants(2);
  int checked = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const PlantAwareModel m = RandomModel(rng);
    const model::Polyline ref{{1.5, 1.0, -1.5}, {1.5, 1.0 + rng.Uniform01(), 1.5}, {-1.5, 2.0, 1.5}};
    const std::vector<LegGeometry> legs =
        DescribeLegs(ref, control::ControllerKind::kComposite, control::SingularityGuard{}, plants[0], LegBounds{});
    const LegGeometry& leg = legs[trial % 2];
    const LegChoice c{1.0 + 8.0 * rng.Uniform01(), 0.2 + 0.3 * rng.Uniform01(), 0.25 + 0.5 * rng.Uniform01(),
                      rng.Uniform01()};
    const LegObjective o = m.Leg(leg, c, plants, control::ControllerKind::kComposite, 0.01);
    auto at = [&](int var, double delta) {
      LegChoice d = c;
      double* v[] = {&d.segments, &d.speed_mps, &d.acceptance_radius_m, &d.velocity_share};
      *v[var] += delta;
      return m.Leg(leg, d, plants, control::ControllerKind::kComposite, 0.01);
    };
    for (int j = 0; j < 4; ++j) {
      const double h = 1e-6;
      const LegObjective up = at(j, h), down = at(j, -h);
      EXPECT_NEAR(o.gradient[j], (up.value - down.value) / (2 * h), 1e-5 * (1 + std::abs(o.gradient[j])));
      for (int k = 0; k < 4; ++k)
        EXPECT_NEAR(o.hessian[j][k], (up.gradient[k] - down.gradient[k]) / (2 * h),
                    1e-4 * (1 + std::abs(o.hessian[j][k])));
      ++checked;
    }
  }
  EXPECT_EQ(checked, 160);
}

TEST(PlantAwareModel, APreparedLegGivesTheSameValueAndDerivatives) {
  model::Rng rng(13);
  std::vector<model::PlantParams> plants(3);
  plants[1].gust_std_mps = 0.06;
  plants[2].max_azimuth_rate_radps = 0.6;
  const PlantAwareModel m = RandomModel(rng);
  const model::Polyline ref{{1.5, 1.0, -1.5}, {1.5, 1.0, 1.5}, {-1.5, 2.0, 1.5}};
  for (auto controller : {control::ControllerKind::kComposite, control::ControllerKind::kPosition}) {
    const auto legs = DescribeLegs(ref, controller, control::SingularityGuard{}, plants[0], LegBounds{});
    for (const LegGeometry& leg : legs) {
      const PreparedLeg prepared = m.Prepare(leg, plants, controller);
      for (int k = 0; k < 20; ++k) {
        const LegChoice c{1.0 + 10.0 * rng.Uniform01(), 0.15 + 0.4 * rng.Uniform01(), 0.2 + 0.6 * rng.Uniform01(),
                          rng.Uniform01()};
        const LegObjective slow = m.Leg(leg, c, plants, controller, 0.01);
        const LegObjective fast = m.Leg(leg, prepared, c, plants, 0.01, true);
        const LegObjective value = m.Leg(leg, prepared, c, plants, 0.01, false);
        EXPECT_NEAR(fast.value, slow.value, 1e-12);
        EXPECT_NEAR(value.value, slow.value, 1e-12);
        EXPECT_NEAR(value.error_m, slow.error_m, 1e-12);
        for (int i = 0; i < 4; ++i) {
          EXPECT_NEAR(fast.gradient[i], slow.gradient[i], 1e-10);
          for (int j = 0; j < 4; ++j) EXPECT_NEAR(fast.hessian[i][j], slow.hessian[i][j], 1e-9);
        }
      }
    }
  }
}

// The optimiser leans on two exact equalities (not tolerances): Ipopt's value at a trial point is
// taken from the evaluation with derivatives (ipopt_solver.cpp), and the grid start and the
// rounding read both shares of a point from one evaluation (LegAtShares).  Either differing by an
// ulp would change which plan is written.
TEST(PlantAwareModel, TheValueIsTheSameBitsWithOrWithoutDerivativesAndAtEveryShareOfOneEvaluation) {
  model::Rng rng(17);
  std::vector<model::PlantParams> plants(4);
  plants[1].gust_std_mps = 0.07;
  plants[2].max_elevation_rate_radps = 0.5;
  plants[3].max_length_rate_mps = 0.4;
  const PlantAwareModel m = RandomModel(rng);
  const model::Polyline ref{{1.5, 1.0, -1.5}, {1.5, 1.0, 1.5}, {-1.5, 2.0, 1.5}, {0.2, 4.0, 0.1}};
  const auto legs = DescribeLegs(ref, control::ControllerKind::kComposite, control::SingularityGuard{}, plants[0],
                                 LegBounds{});
  int checked = 0;
  for (const LegGeometry& leg : legs) {
    const PreparedLeg prepared = m.Prepare(leg, plants, control::ControllerKind::kComposite);
    for (int k = 0; k < 25; ++k) {
      const LegChoice c{1.0 + 10.0 * rng.Uniform01(), 0.15 + 0.4 * rng.Uniform01(), 0.2 + 0.6 * rng.Uniform01(),
                        rng.Uniform01()};
      const LegObjective with = m.Leg(leg, prepared, c, plants, 0.01, true);
      const LegObjective without = m.Leg(leg, prepared, c, plants, 0.01, false);
      EXPECT_EQ(with.value, without.value);
      EXPECT_EQ(with.error_m, without.error_m);
      EXPECT_EQ(with.angle_deg, without.angle_deg);
      const double shares[3] = {0.0, 1.0, c.velocity_share};
      LegObjective at[3];
      m.LegAtShares(leg, prepared, c, plants, 0.01, shares, 3, at);
      for (int i = 0; i < 3; ++i) {
        LegChoice one = c;
        one.velocity_share = shares[i];
        const LegObjective alone = m.Leg(leg, prepared, one, plants, 0.01, false);
        EXPECT_EQ(at[i].value, alone.value) << "share " << shares[i];
        EXPECT_EQ(at[i].error_m, alone.error_m);
        EXPECT_EQ(at[i].angle_deg, alone.angle_deg);
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 3 * 25 * static_cast<int>(legs.size()));
  EXPECT_GE(legs.size(), 3u);
}

TEST(PlantAwareModel, FileRoundTripsByteForByteAndRefusesAnotherBuildsInputs) {
  model::Rng rng(5);
  PlantAwareModel m = RandomModel(rng);
  m.command = "tetherplan calibrate c.json -o m.json";
  m.seed = 9;
  const std::string text = PlantAwareModelToJson(m);
  const PlantAwareModel back = ParsePlantAwareModelJson(text, "m.json");
  EXPECT_EQ(PlantAwareModelToJson(back), text);
  std::string other = text;
  other.replace(other.find("log_segments"), 12, "log_segmentz");
  try {
    ParsePlantAwareModelJson(other, "m.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kMalformedInput);
    EXPECT_NE(std::string(e.what()).find("m.json: its inputs are not this build's"), std::string::npos);
  }
  EXPECT_THROW(ParsePlantAwareModelJson("{\"tetherplan_model\": 1, \"oops\": 2}", "m.json"), Error);
}

TEST(PlantAwareModel, SaysWhenAPlantIsOutsideItsTrainedBand) {
  model::Rng rng(5);
  const PlantAwareModel m = RandomModel(rng);
  model::PlantParams p;
  p.gust_std_mps = 0.08;  // the band's own end is inside it
  EXPECT_EQ(m.OutsideBand(p), "");
  p.gust_std_mps = 0.0801;
  EXPECT_EQ(m.OutsideBand(p), "gust_std_mps 0.0801 is outside the model's trained band [0.02, 0.08]");
  p.model = model::PlantModel::kDynamic;
  EXPECT_EQ(m.OutsideBand(p), "the plant is dynamic, the model kinematic");
}

// A composite leg near the apex by its elevation but metres from the reel's axis: held-out path
// gen1's one leg (tetherplan_prediction_fit), 22.6 m to 19.1 m of tether at 76-78 deg, 2.9 m from
// the axis at its nearest.  And path 2's leg, over the reel.
const model::Polyline kHighLeg = {{3.193, 21.971, -4.487}, {-1.09, 18.671, -3.816}};
LegGeometry CompositeLeg(const model::Polyline& path) {
  const std::vector<LegGeometry> legs = DescribeLegs(path, control::ControllerKind::kComposite,
                                                     control::SingularityGuard{}, model::PlantParams{}, LegBounds{});
  EXPECT_EQ(legs.size(), 1u);
  return legs.front();
}

TEST(AsFlown, AsksACompositeLegNearTheApexAsAGuardedVelocityLegOutsideTheExitRadius) {
  const control::SingularityGuard guard;
  const LegGeometry high = CompositeLeg(kHighLeg);
  const LegGeometry over = CompositeLeg({model::ToCartesian({3.0, 45.0 * model::kDegToRad, 0.0}),
                                         model::ToCartesian({3.0, 45.0 * model::kDegToRad, model::kPi})});
  ASSERT_FALSE(high.velocity_allowed);
  ASSERT_GT(high.min_axis_radius_m, 2.0);
  ASSERT_FALSE(over.velocity_allowed);
  ASSERT_LT(over.min_axis_radius_m, guard.exit_radius_m);
  const auto share = [&](const LegGeometry& leg, const LegChoice& c, control::ControllerKind k) {
    return AsFlown(leg, c, k, guard).velocity_share;
  };
  const LegChoice choice{2.0, 0.3, 0.4, 0.0};
  EXPECT_EQ(share(high, choice, control::ControllerKind::kComposite), 1.0);
  EXPECT_EQ(share(over, choice, control::ControllerKind::kComposite), 0.0);
  // Only the composite's legs without a primitive of their own, and only guarded ones.
  EXPECT_EQ(share(high, choice, control::ControllerKind::kPosition), 0.0);
  LegGeometry allowed = high;
  allowed.velocity_allowed = true;
  EXPECT_EQ(share(allowed, choice, control::ControllerKind::kComposite), 0.0);
  LegChoice unguarded = choice;
  unguarded.guarded = false;
  EXPECT_EQ(share(high, unguarded, control::ControllerKind::kComposite), 0.0);
  // The guard's exit radius is the border.
  LegGeometry edge = high;
  edge.min_axis_radius_m = guard.exit_radius_m;
  EXPECT_EQ(share(edge, choice, control::ControllerKind::kComposite), 0.0);
  edge.min_axis_radius_m = std::nextafter(guard.exit_radius_m, 1.0);
  EXPECT_EQ(share(edge, choice, control::ControllerKind::kComposite), 1.0);
}

// In flight, the uniform plan on that leg flies velocity control on the sub-legs away from the
// apex and the guard's look-ahead position control near it, so its J hardly depends on the
// density; the shipped model asked as it flies predicts that.  Asked as the position leg it was
// (share 0), it saw the bows of the position primitive aiming at sparse waypoints.
TEST(AsFlown, TheShippedModelPredictsTheCompositesUniformPlansNearTheApexAsTheyFly) {
  const control::SingularityGuard guard;
  const model::PlantParams plant;
  const LegGeometry leg = CompositeLeg(kHighLeg);
  const PlantAwareModel& shipped = ShippedModel(model::PlantModel::kKinematic);
  ASSERT_FALSE(shipped.empty());
  model::PlantBandOptions band_options;
  band_options.seed = 3;
  const std::vector<model::PlantParams> band = model::PlantBand(plant, band_options);
  const auto predict = [&](const LegChoice& c) {
    return shipped.Leg(leg, c, band, control::ControllerKind::kComposite, 0.01).value;
  };
  // The paper's five densities, 16 trials each over the band.
  const std::vector<double> intervals = {0.2, 0.5, 1.0, 1.5, 3.0};
  std::vector<LegChoice> choices;
  std::vector<control::WaypointList> lists;
  for (double h : intervals) {
    choices.push_back(LegChoice{static_cast<double>(UniformParts(kHighLeg[0], kHighLeg[1], h)), 0.3, 0.4, 0.0});
    lists.push_back(BuildWaypoints({leg}, {choices.back()}, control::ControllerKind::kComposite, 0.4, nullptr, guard));
  }
  FlightBatch batch;
  batch.plants = band;
  batch.told = plant;
  constexpr int kTrials = 16;
  for (std::size_t k = 0; k < lists.size(); ++k) {
    batch.plans.push_back({&lists[k], control::ControllerKind::kComposite, &kHighLeg, 0.01, nullptr});
    const auto f = TrialsOverBand(static_cast<int>(k), static_cast<int>(band.size()), kTrials, 21, 0);
    batch.flights.insert(batch.flights.end(), f.begin(), f.end());
  }
  const std::vector<FlownFlight> flown = FlyBatch(batch);
  double least = 1e9, most = 0.0;
  for (std::size_t k = 0; k < lists.size(); ++k) {
    SCOPED_TRACE("uniform:" + std::to_string(intervals[k]));
    const control::AggregateMetrics a = control::Aggregate(MetricsOf(flown, k * kTrials, kTrials));
    ASSERT_EQ(a.completion_rate, 1.0);
    least = std::min(least, a.objective);
    most = std::max(most, a.objective);
    const double as_flown = predict(AsFlown(leg, choices[k], control::ControllerKind::kComposite, guard));
    EXPECT_LT(std::abs(as_flown - a.objective), 0.08 * a.objective) << "flown " << a.objective;
    // Asked as a position leg, the sparsest plan was predicted half as much again as it flew
    // (tetherplan_prediction_fit's gen1: +61 %).
    if (intervals[k] == 3.0) {
      EXPECT_GT(predict(choices[k]), 1.3 * a.objective);
    }
  }
  // The look-ahead flies the leg, not the waypoints: 15 waypoints or 2 give the same J within 3 %.
  EXPECT_LT(most, 1.03 * least);
}

}  // namespace
}  // namespace tetherplan::planner
