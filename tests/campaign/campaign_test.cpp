// Campaigns: the file's errors name their key, expansion is deterministic and within its limits,
// the flights' order and seeds, rows that round-trip, any slice flies the rows of the whole, and
// the summary's statistics.
#include "tetherplan/campaign/campaign.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "tetherplan/campaign/flights.hpp"
#include "tetherplan/campaign/suites.hpp"
#include "tetherplan/campaign/summary.hpp"
#include "tetherplan/planner/spacing.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/model/kinematics.hpp"

namespace tetherplan::campaign {
namespace {

const char* kSmall = R"({
  "name": "t", "seed": 4, "trials": 2,
  "paths": [{"name": "leg", "corners": [[1.5, 1.0, -1.0], [1.5, 1.2, 1.0]]},
            {"generate": {"count": 2, "seed": 3, "corners": [2, 3], "length_m": [1.5, 5], "elevation_deg": [15, 60], "leg_m": [0.8, 2]}}],
  "controllers": ["velocity", "position"],
  "spacings": ["uniform:0.5"],
  "plants": [{"name": "default"}, {"name": "dyn", "model": "dynamic"}]
})";

std::string Message(const std::string& text) {
  try {
    ParseCampaignJson(text, "c.json", "");
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kMalformedInput) << e.what();
    return e.what();
  }
  return "accepted";
}

TEST(Campaign, ErrorsNameTheKeyAndTheLimit) {
  EXPECT_NE(Message(R"({"paths": [{"file": "x"}], "trails": 3})").find("unknown key \"trails\""), std::string::npos);
  EXPECT_NE(Message(R"({})").find("\"paths\" is required"), std::string::npos);
  EXPECT_NE(Message(R"({"paths": [{"corners": [[1,1,1],[2,1,1]]}], "trials": 0})").find("\"trials\" = 0 must be within [1, 10000000]"),
            std::string::npos);
  EXPECT_NE(Message(R"({"paths": [{"corners": [[1,1,1],[2,1,1]]}], "controllers": ["pid"]})").find("\"pid\" is not position"),
            std::string::npos);
  EXPECT_NE(Message(R"({"paths": [{"corners": [[1,1,1],[2,1,1]]}], "spacings": ["uniform:-1"]})").find("key \"spacings\""),
            std::string::npos);
  EXPECT_NE(Message(R"({"paths": [{"generate": {"count": 2, "corners": [2, 3], "length_m": [1, 50], "elevation_deg": [0, 40], "leg_m": [1, 2]}}]})")
                .find("paths[0].generate.length_m\" = [1, 50] must satisfy 0.5 <= low <= high <= 45"),
            std::string::npos);
  EXPECT_NE(Message(R"({"paths": [{"corners": [[1,1,1],[2,1,1]]}], "plants": [{"sample": {"count": 2, "fields": {"wind": {"uniform": [0, 1]}}}}]})")
                .find("\"wind\" is not a field of the kinematic plant"),
            std::string::npos);
  // A drawn value out of its field's limits is named with the plant it was drawn for.
  EXPECT_NE(Message(R"({"paths": [{"corners": [[1,1,1],[2,1,1]]}], "plants": [{"sample": {"count": 3, "fields": {"gust_std_mps": {"uniform": [-1, -0.5]}}}}]})")
                .find("gust_std_mps = -"),
            std::string::npos);
  EXPECT_NE(Message(R"({"paths": [{"corners": [[1,1,1],[2,1,1]]}], "plants": [{"name": "x", "model": "quantum"}]})")
                .find("plants[0].model\" = \"quantum\""),
            std::string::npos);
  EXPECT_NE(Message(R"({"paths": [{"corners": [[1,1,1],[2,1,1]]}], "metrics": ["speed"]})").find("\"speed\" is not a metric"),
            std::string::npos);
  EXPECT_NE(Message("[1]").find("JSON object"), std::string::npos);
  EXPECT_NE(Message("{").find("invalid JSON"), std::string::npos);
  try {
    ParseCampaignJson(R"({"paths": [{"file": "/no/such/path.csv"}]})", "c.json", "");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kCannotOpen);
  }
}

TEST(Campaign, GeneratedPathsAreDeterministicAndWithinTheirLimits) {
  const char* text = R"({"paths": [{"generate": {"count": 200, "seed": 9, "corners": [2, 5], "length_m": [2, 10],
                         "elevation_deg": [10, 70], "leg_m": [1, 4], "min_height_m": 1.2}}]})";
  const Campaign a = ParseCampaignJson(text, "c.json", ""), b = ParseCampaignJson(text, "c.json", "");
  ASSERT_EQ(a.paths.size(), 200u);
  int corners_seen[6] = {0};
  for (std::size_t i = 0; i < a.paths.size(); ++i) {
    ASSERT_EQ(a.paths[i].corners, b.paths[i].corners);
    const auto& c = a.paths[i].corners;
    ASSERT_GE(c.size(), 2u);
    ASSERT_LE(c.size(), 5u);
    ++corners_seen[c.size()];
    for (std::size_t k = 0; k < c.size(); ++k) {
      const model::TetherState q = model::ToTether(c[k]).state;
      EXPECT_GE(q.length, 2.0 - 2e-3);
      EXPECT_LE(q.length, 10.0 + 2e-3);
      EXPECT_GE(c[k].y(), 1.2 - 1e-3);
      EXPECT_LE(q.elevation * model::kRadToDeg, 70.0 + 0.1);
      if (k > 0) {
        EXPECT_GE((c[k] - c[k - 1]).norm(), 1.0 - 2e-3);
        EXPECT_LE((c[k] - c[k - 1]).norm(), 4.0 + 2e-3);
      }
    }
  }
  for (int n = 2; n <= 5; ++n) EXPECT_GT(corners_seen[n], 20) << n << " corners";
}

TEST(Campaign, FlightsAreNumberedTrialFastestWithTheirOwnSeeds) {
  const Campaign c = ParseCampaignJson(kSmall, "c.json", "");
  ASSERT_EQ(c.paths.size(), 3u);
  EXPECT_EQ(c.Flights(), 3 * 2 * 1 * 2 * 2);
  const FlightKey k = KeyOf(c, 13);  // ((path 1, controller 1), spacing 0, plant 0, trial 1)
  EXPECT_EQ(k.trial, 1);
  EXPECT_EQ(k.plant, 0);
  EXPECT_EQ(k.controller, 1);
  EXPECT_EQ(k.path, 1);
  EXPECT_NE(FlightSeed(c, 0), FlightSeed(c, 1));
  for (std::int64_t f = 0; f < c.Flights(); ++f) {
    const FlightKey q = KeyOf(c, f);
    EXPECT_EQ(((((q.path * 2 + q.controller) * 1 + q.spacing) * 2 + q.plant) * 2 + q.trial), f);
  }
}

TEST(Campaign, AnySliceFliesTheRowsOfTheWholeAndTheyRoundTrip) {
  const Campaign c = ParseCampaignJson(kSmall, "c.json", "");
  const std::vector<std::string> all = RunFlights(c, {});
  ASSERT_EQ(static_cast<std::int64_t>(all.size()), c.Flights());
  RunOptions slice;
  slice.first = 5;
  slice.last = 17;
  slice.threads = 1;
  const std::vector<std::string> part = RunFlights(c, slice);
  ASSERT_EQ(part.size(), 12u);
  for (std::size_t i = 0; i < part.size(); ++i) EXPECT_EQ(part[i], all[5 + i]);
  for (std::size_t i = 0; i < all.size(); ++i) {
    const FlightRow r = ParseFlightsCsvRow(c, all[i], "f.csv", static_cast<long>(i) + 2);
    EXPECT_EQ(r.flight, static_cast<std::int64_t>(i));
    EXPECT_EQ(r.line, all[i]);
    EXPECT_EQ(r.metrics.size(), MetricNames().size());
  }
  // A replay is the row.
  EXPECT_EQ(ReplayFlight(c, 9).row, all[9]);
  // Rows of another campaign are refused.
  const Campaign other = ParseCampaignJson(std::string(kSmall).replace(std::string(kSmall).find("\"seed\": 4"), 9, "\"seed\": 5"),
                                           "o.json", "");
  EXPECT_THROW(ParseFlightsCsvRow(other, all[3], "f.csv", 5), Error);
  EXPECT_THROW(ParseFlightsCsvRow(c, all[3] + ",extra", "f.csv", 5), Error);
}

TEST(Campaign, APathNoPlanCanBeMadeForEndsNoPlanWithTheReason) {
  const Campaign c = ParseCampaignJson(R"({"trials": 2, "paths": [{"corners": [[1, 1, 1], [60, 1, 1]]}], "spacings": ["uniform:1"]})",
                                       "c.json", "");
  const std::vector<std::string> rows = RunFlights(c, {});
  ASSERT_EQ(rows.size(), 2u);
  const FlightRow r = ParseFlightsCsvRow(c, rows[0], "f.csv", 2);
  EXPECT_EQ(r.status, "no_plan");
  EXPECT_NE(r.note.find("infeasible"), std::string::npos) << r.note;
}

TEST(Campaign, APathsOwnSceneAndPlanningArePlannedAndJudgedWith) {
  const Campaign c = ParseCampaignJson(R"({"trials": 1, "planning": "off", "spacings": ["uniform:0.5"],
    "paths": [{"name": "box", "corners": [[-1.5, 1, 1], [1.5, 1, 1]], "planning": "auto",
               "scene": {"uav_radius": 0.2, "obstacles": [{"type": "box", "min": [-0.4, 0, 0.6], "max": [0.4, 1.8, 1.4]}]}},
              {"name": "open", "corners": [[-1.5, 1, 1], [1.5, 1, 1]]}]})",
                                       "c.json", "");
  ASSERT_TRUE(c.paths[0].has_scene);
  EXPECT_EQ(c.PlanningOf(0), planner::PlanningMode::kAuto);
  EXPECT_EQ(c.PlanningOf(1), planner::PlanningMode::kOff);
  const Replayed boxed = ReplayFlight(c, 0), open = ReplayFlight(c, 1);
  ASSERT_TRUE(boxed.planned);
  EXPECT_EQ(boxed.plan.scene.obstacles.size(), 1u);
  EXPECT_EQ(boxed.plan.detours.size(), 1u);  // the straight leg runs through the box
  EXPECT_TRUE(open.plan.scene.obstacles.empty());
  const std::vector<std::string> rows = RunFlights(c, {});
  const FlightRow a = ParseFlightsCsvRow(c, rows[0], "f.csv", 2), b = ParseFlightsCsvRow(c, rows[1], "f.csv", 3);
  EXPECT_NE(rows[0].find(",box,composite,uniform:0.5,auto,"), std::string::npos) << rows[0];
  EXPECT_NE(rows[1].find(",open,composite,uniform:0.5,off,"), std::string::npos) << rows[1];
  // Judged against the path's scene: a clearance to the box, none where there is nothing.
  const auto uav = std::find(c.metrics.begin(), c.metrics.end(), "uav_clearance_min_m") - c.metrics.begin();
  EXPECT_TRUE(std::isfinite(a.metrics[static_cast<std::size_t>(uav)]));
  EXPECT_FALSE(std::isfinite(b.metrics[static_cast<std::size_t>(uav)]));

  EXPECT_NE(Message(R"({"paths": [{"corners": [[1, 1, 1], [2, 1, 1]], "scene": {"uav_radius": -1}}]})").find("paths[0].scene"),
            std::string::npos);
  EXPECT_NE(Message(R"({"paths": [{"corners": [[1, 1, 1], [2, 1, 1]], "scene": 3}]})").find("\"paths[0].scene\" must be an object"),
            std::string::npos);
  EXPECT_NE(Message(R"({"paths": [{"corners": [[1, 1, 1], [2, 1, 1]], "planning": "maybe"}]})")
                .find("\"paths[0].planning\" = \"maybe\" must be auto or off"),
            std::string::npos);
}

TEST(Campaign, TheOptimizerSuiteIsACampaignOfItsMissions) {
  const Campaign c = ParseCampaignJson(BuiltinCampaignJson("optimizer"), "optimizer", "");
  ASSERT_EQ(c.paths.size(), 8u);
  EXPECT_EQ(c.paths[1].name, "path2");
  EXPECT_EQ(c.PlanningOf(1), planner::PlanningMode::kOff);  // over the reel, as the paper flew it
  EXPECT_EQ(c.paths[7].name, "obstacle");
  ASSERT_TRUE(c.paths[7].has_scene);
  EXPECT_EQ(c.paths[7].scene.obstacles.size(), 1u);
  EXPECT_EQ(c.spacings.front(), "optimized");
  EXPECT_EQ(c.Flights(), 8 * 3 * 6 * 4 * 10);
  EXPECT_TRUE(IsBuiltinCampaign("optimizer"));
}

TEST(Summary, WilsonIntervalsAndNearestRankQuantiles) {
  const Rate zero = WilsonRate(0, 100);
  EXPECT_EQ(zero.value, 0.0);
  EXPECT_EQ(zero.low, 0.0);
  EXPECT_NEAR(zero.high, 0.0370, 1e-4);  // the rule of three's neighbour
  const Rate half = WilsonRate(50, 100);
  EXPECT_NEAR(half.low, 0.4038, 1e-4);
  EXPECT_NEAR(half.high, 0.5962, 1e-4);
  const Quantiles q = QuantilesOf({5, 1, 4, 2, 3, 10, 9, 8, 7, 6});
  EXPECT_EQ(q.p50, 5);
  EXPECT_EQ(q.p90, 9);
  EXPECT_EQ(q.p99, 10);
  EXPECT_EQ(q.max, 10);
  EXPECT_DOUBLE_EQ(q.mean, 5.5);
}

}  // namespace
}  // namespace tetherplan::campaign

namespace tetherplan::campaign {
namespace {

// The built-in campaigns `paper` and `optimizer` write their paths as campaign JSON (campaign.json
// stays byte-stable); the suites define the same missions in C++ (suites.hpp).  They must agree.
TEST(BuiltinCampaigns, TheDynamicRobustnessCampaignPlansForTheDynamicPlantAndFliesItsBand) {
  ASSERT_TRUE(IsBuiltinCampaign("robustness-dynamic"));
  const Campaign c = ParseCampaignJson(BuiltinCampaignJson("robustness-dynamic"), "robustness-dynamic", "");
  EXPECT_EQ(c.plan_plant.model, model::PlantModel::kDynamic);
  ASSERT_EQ(c.plants.size(), 9u);
  for (const auto& p : c.plants) EXPECT_EQ(p.params.model, model::PlantModel::kDynamic) << p.name;
  // Its paths are the first 300 of the robustness suite's.
  const Campaign robustness = ParseCampaignJson(BuiltinCampaignJson("robustness"), "robustness", "");
  ASSERT_EQ(c.paths.size(), 300u);
  for (std::size_t i = 0; i < c.paths.size(); ++i) EXPECT_EQ(c.paths[i].corners, robustness.paths[i].corners) << i;
  EXPECT_EQ(c.Slots(), 2700);
}

TEST(BuiltinCampaigns, FlyTheSuitesMissions) {
  const Campaign paper = ParseCampaignJson(BuiltinCampaignJson("paper"), "paper", "");
  ASSERT_EQ(paper.paths.size(), PaperPaths().size());
  for (std::size_t i = 0; i < paper.paths.size(); ++i) {
    EXPECT_EQ(paper.paths[i].name, PaperPaths()[i].name);
    EXPECT_EQ(paper.paths[i].corners, PaperPaths()[i].corners) << paper.paths[i].name;
  }
  ASSERT_EQ(paper.spacings.size(), std::size(planner::kPaperIntervalsM));
  for (std::size_t i = 0; i < paper.spacings.size(); ++i)
    EXPECT_EQ(planner::ParseSpacingSpec(paper.spacings[i]).interval_m, planner::kPaperIntervalsM[i]);

  const Campaign optimizer = ParseCampaignJson(BuiltinCampaignJson("optimizer"), "optimizer", "");
  const std::vector<SuiteMission>& missions = OptimizerMissions();
  ASSERT_EQ(optimizer.paths.size(), missions.size());
  for (std::size_t i = 0; i < missions.size(); ++i) {
    const CampaignPath& p = optimizer.paths[i];
    EXPECT_EQ(p.name, missions[i].name);
    EXPECT_EQ(p.corners, missions[i].corners) << p.name;
    EXPECT_EQ(optimizer.PlanningOf(static_cast<int>(i)), missions[i].planning) << p.name;
    const planner::Scene scene = p.has_scene ? p.scene : planner::Scene{};
    EXPECT_EQ(planner::SceneToJson(scene), planner::SceneToJson(missions[i].scene)) << p.name;
  }
}

}  // namespace
}  // namespace tetherplan::campaign

namespace tetherplan::campaign {
namespace {

// bench --flights N: exactly N flights, every combination trials - 1 or trials of them, the
// extra trial to the first combinations in canonical order; campaign.json says so and reads back.
TEST(SetFlights, ExactlyNFlightsBalancedOverTheCombinations) {
  for (std::int64_t n : {1, 7, 23, 24, 25, 100, 241}) {
    Campaign c = ParseCampaignJson(kSmall, "c.json", "");
    SetFlights(c, n);
    const std::int64_t combos = c.Combinations();
    EXPECT_EQ(c.trials, (n + combos - 1) / combos) << n;
    EXPECT_EQ(c.Flights(), n);
    std::vector<int> per_combination(static_cast<std::size_t>(combos), 0);
    std::int64_t kept = 0;
    for (std::int64_t f = 0; f < c.Slots(); ++f)
      if (c.Kept(f)) {
        ++kept;
        ++per_combination[static_cast<std::size_t>(f / c.trials)];
      }
    EXPECT_EQ(kept, n);
    EXPECT_FALSE(c.Kept(-1));
    EXPECT_FALSE(c.Kept(c.Slots()));
    for (std::size_t k = 0; k < per_combination.size(); ++k) {
      EXPECT_GE(per_combination[k], c.trials - 1) << n;
      EXPECT_LE(per_combination[k], c.trials) << n;
      if (k > 0) {
        EXPECT_LE(per_combination[k], per_combination[k - 1]) << "the extra trial goes to the first";
      }
    }
    // campaign.json is the same campaign.
    const Campaign back = ParseCampaignJson(c.canonical, "campaign.json", "");
    EXPECT_EQ(back.Flights(), n);
    EXPECT_EQ(back.canonical, c.canonical);
    EXPECT_EQ(c.flights_limit > 0, c.canonical.find("\"flights\"") != std::string::npos) << n;
  }
  // A size the trials reach exactly keeps the campaign as it was (no "flights" key).
  Campaign c = ParseCampaignJson(kSmall, "c.json", "");
  SetFlights(c, 3 * c.Combinations());
  EXPECT_EQ(c.flights_limit, 0);
  EXPECT_EQ(c.trials, 3);
  EXPECT_EQ(c.canonical.find("\"flights\""), std::string::npos);
  Campaign bad = ParseCampaignJson(kSmall, "c.json", "");
  EXPECT_THROW(SetFlights(bad, 0), Error);
  EXPECT_THROW(SetFlights(bad, 100000001), Error);
}

TEST(SetFlights, TheRowsAreTheKeptFlightsAndNoOther) {
  Campaign c = ParseCampaignJson(kSmall, "c.json", "");
  ASSERT_EQ(c.Combinations(), 12);
  SetFlights(c, 18);  // trials 2: the first 6 combinations fly both, the other 6 one
  ASSERT_EQ(c.trials, 2);
  RunOptions o;
  o.threads = 2;
  const std::vector<std::string> rows = RunFlights(c, o);
  ASSERT_EQ(rows.size(), 18u);
  std::int64_t last = -1;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const FlightRow r = ParseFlightsCsvRow(c, rows[i], "flights.csv", static_cast<long>(i + 2));
    EXPECT_TRUE(c.Kept(r.flight));
    EXPECT_GT(r.flight, last) << "in flight order";
    last = r.flight;
  }
  // Flight 13 (combination 6, trial 1) is not one of the 18: neither its row nor its replay.
  ASSERT_FALSE(c.Kept(13));
  std::string row13 = rows[12];  // combination 6's trial 0 is flight 12
  row13.replace(0, 2, "13");
  EXPECT_THROW(ParseFlightsCsvRow(c, row13, "flights.csv", 14), Error);
  EXPECT_THROW(ReplayFlight(c, 13), Error);
  // "flights" in a campaign file: within (combinations x (trials - 1), combinations x trials].
  const std::string text = std::string(kSmall).insert(1, "\"flights\": 10,");
  EXPECT_NE(Message(text).find("key \"flights\" = 10 must be within [13, 24]"), std::string::npos) << Message(text);
}

}  // namespace
}  // namespace tetherplan::campaign
