// The view page's data and the flight-file readers.  What the page does in a browser is
// tests/viewer/browser_test.sh's.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <regex>

#include "tetherplan/control/metrics.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/model/random.hpp"
#include "tetherplan/planner/contact_plan.hpp"
#include "tetherplan/planner/flight_batch.hpp"
#include "tetherplan/planner/flight_judgement.hpp"
#include "tetherplan/planner/planner.hpp"
#include "tetherplan/viewer/flight_files.hpp"
#include "tetherplan/viewer/view_page.hpp"
#include "tetherplan/viewer/flight_files.hpp"

namespace tetherplan::viewer {
namespace {

using model::Vec3;

planner::Plan SmallPlan() {
  planner::Plan plan;
  plan.reference = {Vec3(1.5, 1.0, -1.5), Vec3(1.5, 1.0, 1.5), Vec3(-1.5, 2.0, 1.5)};
  for (const Vec3& p : plan.reference) {
    control::Waypoint w;
    w.position = p;
    w.mode = p.y() > 1.5 ? control::Primitive::kPosition : control::Primitive::kVelocity;
    plan.waypoints.push_back(w);
  }
  plan.predicted.cross_track_error_m = 0.1;
  return plan;
}

// A seeded random walk along the reference: `seconds` at 120 Hz.
control::FlightRecord Walk(std::uint64_t seed, double seconds) {
  model::Rng rng(seed);
  control::FlightRecord r;
  const int n = static_cast<int>(seconds * 120.0);
  for (int k = 0; k <= n; ++k) {
    control::FlightSample s;
    s.t_s = k / 120.0;
    const double u = static_cast<double>(k) / n;
    s.position = Vec3(1.5 - 3.0 * std::max(0.0, 2 * u - 1), 1.0 + std::max(0.0, 2 * u - 1),
                      -1.5 + 3.0 * std::min(1.0, 2 * u)) +
                 0.05 * Vec3(rng.StandardNormal(), rng.StandardNormal(), rng.StandardNormal());
    s.sensed_position = s.position + 0.02 * Vec3(rng.StandardNormal(), rng.StandardNormal(), rng.StandardNormal());
    s.mode = k % 2 ? control::Primitive::kPosition : control::Primitive::kVelocity;
    s.waypoint = 1 + (2 * k) / (n + 1);
    r.samples.push_back(s);
  }
  r.time_s = r.samples.back().t_s;
  return r;
}

ViewInput Input(int trials, double seconds) {
  ViewInput in;
  in.title = "plan.json";
  in.plan = SmallPlan();
  planner::Obstacle box;
  box.min = Vec3(-0.4, 0, 0.6);
  box.max = Vec3(0.4, 1.8, 1.4);
  in.scene.obstacles.push_back(box);
  for (int t = 0; t < trials; ++t) {
    TrialView v;
    v.trial = t;
    v.record = Walk(100 + t, seconds);
    v.has_status = true;
    v.status = t == 1 ? "stuck" : "completed";
    v.completed = t != 1;
    in.trials.push_back(v);
  }
  return in;
}

// The JSON block the page's script reads.
nlohmann::json PageData(const std::string& page) {
  const std::string open = "<script type=\"application/json\" id=\"tetherplan-data\">";
  const auto from = page.find(open);
  EXPECT_NE(from, std::string::npos);
  const auto to = page.find("</script>", from);
  return nlohmann::json::parse(page.substr(from + open.size(), to - from - open.size()));
}

TEST(ViewPage, HoldsThePlanTheSceneAndEveryTrialAndTheSameBytesTwice) {
  ViewInput in = Input(3, 5.0);
  ComputeMissingFigures(in);
  ViewSummary summary;
  const std::string page = ViewPageHtml(in, {}, &summary);
  EXPECT_EQ(page, ViewPageHtml(in));
  const auto data = PageData(page);
  EXPECT_EQ(data["plan"]["waypoints"].size(), 3u);
  EXPECT_EQ(data["plan"]["waypoints"][2]["mode"], "position");
  EXPECT_EQ(data["plan"]["reference"].size(), 9u);
  EXPECT_EQ(data["scene"]["obstacles"].size(), 1u);
  EXPECT_EQ(data["scene"]["obstacles"][0]["type"], "box");
  ASSERT_EQ(data["trials"].size(), 3u);
  EXPECT_EQ(data["trials"][1]["status"], "stuck");
  EXPECT_EQ(data["trials"][1]["completed"], false);
  EXPECT_EQ(data["measured"]["completed"], 2);
  EXPECT_EQ(summary.stride, 1);
  EXPECT_EQ(summary.samples_kept, summary.samples);
  // Every sample, at millimetre resolution.
  const auto& truth = data["trials"][0]["truth"];
  ASSERT_EQ(truth.size(), 3 * in.trials[0].record.samples.size());
  EXPECT_NEAR(truth[3].get<double>(), in.trials[0].record.samples[1].position.x(), 5e-4);
  EXPECT_NEAR(data["trials"][0]["sensed"][5].get<double>(), in.trials[0].record.samples[1].sensed_position.z(), 5e-4);
  EXPECT_EQ(data["trials"][0]["t"].size(), in.trials[0].record.samples.size());
}

// A contact plan (issue 22): a goal behind a wall-like box, the tether round its edges.
planner::Plan BehindTheBox() {
  planner::PlanRequest r;
  r.path = {Vec3(2.0, 2.0, 3.5), Vec3(0.0, 2.0, 6.0)};
  r.scene.max_length_m = 12.0;
  planner::Obstacle box;
  box.type = planner::Obstacle::Type::kBox;
  box.min = Vec3(-0.5, 0.0, 3.0);
  box.max = Vec3(0.5, 3.0, 4.0);
  r.scene.obstacles.push_back(box);
  r.tether_contact = planner::TetherContactMode::kAllow;
  r.spacing.kind = planner::SpacingSpec::Kind::kUniform;
  r.spacing.interval_m = 0.5;
  r.safety.trials = 0;
  r.prediction_trials = 0;
  r.seed = 1;
  return planner::MakePlan(r).plan;
}

TEST(ViewPage, AContactPlansFlightsReadFromATrajectoryAreJudgedAndDrawnWrappedAsFlown) {
  const planner::Plan plan = BehindTheBox();
  ASSERT_TRUE(planner::HasContacts(plan.waypoints));
  const planner::JudgedFlights flown = planner::FlyJudged(plan, plan.scene, {}, {}, 3, 7, true);
  ViewInput as_flown;
  as_flown.plan = plan;
  as_flown.scene = plan.scene;
  as_flown.trials = TrialViewsOf(flown);
  // The same flights as a trajectory file gives them: positions alone, no contacts.
  ViewInput as_read = as_flown;
  for (TrialView& t : as_read.trials) {
    t.has_metrics = false;
    t.uav_clearance_m = t.tether_clearance_m = planner::ClearanceQuantiles::kNone;
    t.record.contact_events.clear();
    for (control::FlightSample& s : t.record.samples) {
      s.reel = Vec3::Zero();
      s.contacts = 0;
    }
  }
  ComputeMissingFigures(as_read);
  for (std::size_t k = 0; k < flown.safety.size(); ++k) {
    ASSERT_FALSE(flown.safety[k].collided) << flown.safety[k].Describe();
    // Judged straight, the tether would cut the box; replayed round its edges, it clears it as flown.
    EXPECT_GT(as_read.trials[k].tether_clearance_m, 0.0);
    EXPECT_NEAR(as_read.trials[k].tether_clearance_m, flown.safety[k].tether_clearance_m, 5e-3);
    EXPECT_NEAR(as_read.trials[k].uav_clearance_m, flown.safety[k].uav_clearance_m, 1e-9);
  }
  const auto data = PageData(ViewPageHtml(as_read));
  ASSERT_TRUE(data["plan"].contains("contact_edges"));
  EXPECT_EQ(data["plan"]["contact_edges"].size(), planner::PlannedEdges(plan.waypoints).size());
  EXPECT_TRUE(data["plan"]["waypoints"].back().contains("contacts"));
  EXPECT_FALSE(data["plan"]["waypoints"].front().contains("contacts"));
  for (const auto& t : data["trials"]) {
    ASSERT_EQ(t["chain"].size(), t["t"].size());
    EXPECT_TRUE(t["chain"].front().empty());  // straight at the start
    EXPECT_FALSE(t["chain"].back().empty());  // wrapped at the goal
  }
  // A plan without contacts has none of these keys.
  const auto straight = PageData(ViewPageHtml(Input(2, 3.0)));
  EXPECT_FALSE(straight["plan"].contains("contact_edges"));
  EXPECT_FALSE(straight["trials"][0].contains("chain"));
}

TEST(ViewPage, ComputedFiguresAreTheMetricsOfTheSamples) {
  ViewInput in = Input(2, 4.0);
  for (auto& t : in.trials) t.has_status = false;
  ComputeMissingFigures(in);
  for (const auto& t : in.trials) {
    const auto m = control::EvaluateTrial(t.trial, t.record, in.plan.reference, in.plan.smoothness_weight_m_per_deg);
    EXPECT_DOUBLE_EQ(t.metrics.cross_track_error_mean_m, m.cross_track_error_mean_m);
    EXPECT_DOUBLE_EQ(t.metrics.angular_difference_mean_deg, m.angular_difference_mean_deg);
    const auto s = planner::AssessFlight(t.record, in.scene);
    EXPECT_DOUBLE_EQ(t.uav_clearance_m, s.uav_clearance_m);
    EXPECT_DOUBLE_EQ(t.tether_clearance_m, s.tether_clearance_m);
  }
  const auto data = PageData(ViewPageHtml(in));
  EXPECT_TRUE(data["trials"][0]["status"].is_null());  // unknown, not "completed"
  EXPECT_TRUE(data["measured"]["completed"].is_null());
}

TEST(ViewPage, AHundredTrialsOfAMinuteAt120HzStayUnder10MBAndKeepEachFlightsEnd) {
  ViewInput in = Input(100, 60.0);
  ViewSummary summary;
  const std::string page = ViewPageHtml(in, {}, &summary);
  EXPECT_EQ(summary.samples, 100 * 7201);
  EXPECT_LE(summary.samples_kept, ViewOptions{}.max_samples + 100);  // the last samples are extra
  EXPECT_GT(summary.stride, 1);
  EXPECT_LT(page.size(), 10u * 1000 * 1000);
  const auto data = PageData(page);
  const auto& last = in.trials[7].record.samples.back();
  const auto& t = data["trials"][7];
  EXPECT_NEAR(t["t"].back().get<double>(), last.t_s, 5e-4);
  EXPECT_NEAR(t["truth"][t["truth"].size() - 1].get<double>(), last.position.z(), 5e-4);
}

TEST(ViewPage, AnyTitleStaysTextAndTheScriptsAreAllInline) {
  ViewInput in = Input(1, 1.0);
  in.title = "</script><script>alert(1)</script> & \"quoted\" @DATA@ @SCRIPT@";
  const std::string page = ViewPageHtml(in);
  EXPECT_EQ(PageData(page)["title"], in.title);
  // Exactly the page's own scripts: the data, the import map and the viewer.
  const std::regex script("<script[ >]");
  EXPECT_EQ(std::distance(std::sregex_iterator(page.begin(), page.end(), script), std::sregex_iterator()), 3);
  EXPECT_EQ(page.find("<script src"), std::string::npos);
  EXPECT_EQ(page.find("<link"), std::string::npos);
  EXPECT_NE(page.find("default-src 'none'"), std::string::npos);
  const auto at = page.find("<script type=\"importmap\">");
  const auto map = nlohmann::json::parse(page.substr(at + 25, page.find("</script>", at) - at - 25));
  for (const auto& [name, url] : map["imports"].items()) EXPECT_EQ(url.get<std::string>().rfind("data:", 0), 0u) << name;
  EXPECT_FALSE(ThreeJsVersion().empty());
}

TEST(ViewPage, InvalidOptionsAreAUsageError) {
  ViewOptions o;
  o.max_samples = 1;
  try {
    ViewPageHtml(Input(1, 1.0), o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kUsage);
  }
}

TEST(FlightFiles, TheTrajectoryCsvSimulateWritesReadsBackPerTrial) {
  std::vector<control::FlightRecord> records{Walk(1, 2.0), Walk(2, 3.0)};
  const auto trials = ParseTrajectoryCsv(TrajectoryCsv(records), "t.csv");
  ASSERT_EQ(trials.size(), 2u);
  for (int t = 0; t < 2; ++t) {
    EXPECT_EQ(trials[t].trial, t);
    EXPECT_FALSE(trials[t].has_status);
    ASSERT_EQ(trials[t].record.samples.size(), records[t].samples.size());
    for (std::size_t k = 0; k < records[t].samples.size(); k += 37) {
      const auto& a = trials[t].record.samples[k];
      const auto& b = records[t].samples[k];
      EXPECT_NEAR((a.position - b.position).norm(), 0.0, 1e-6);
      EXPECT_NEAR((a.sensed_position - b.sensed_position).norm(), 0.0, 1e-6);
      EXPECT_EQ(a.mode, b.mode);
      EXPECT_EQ(a.waypoint, b.waypoint);
    }
  }
}

void ExpectError(const std::string& text, const std::string& needle) {
  try {
    ParseTrajectoryCsv(text, "t.csv");
    FAIL() << "no error for " << needle;
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kMalformedInput);
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(FlightFiles, ABadTrajectoryNamesTheLineTheColumnAndTheValue) {
  const std::string header = "trial,t,x,y,z,x_sensed,y_sensed,z_sensed,mode,waypoint\n";
  ExpectError("", "t.csv: empty");
  ExpectError("trial,t,x,y,z\n", "t.csv:1: no column 'x_sensed'");
  ExpectError("trial,t,x,x,y,z\n", "t.csv:1: column 'x' appears twice");
  ExpectError(header, "no samples");
  ExpectError(header + "0,0,1,1,1,1,1,1,position,1\n0,0.1,nan,1,1,1,1,1,position,1\n", "t.csv:3: x 'nan' is not a finite number");
  ExpectError(header + "0,0,1,1,1,1,1,1,hover,1\n", "t.csv:2: mode 'hover'");
  ExpectError(header + "-1,0,1,1,1,1,1,1,position,1\n", "t.csv:2: trial '-1'");
  ExpectError(header + "0,0,1,1,1,1,1,1,position,1.5\n", "t.csv:2: waypoint '1.5'");
  ExpectError(header + "0,0,1,1,1,1,1,1,position\n", "t.csv:2: 9 fields, the header has 10");
  ExpectError(header + "0,1,1,1,1,1,1,1,position,1\n0,0.5,1,1,1,1,1,1,position,1\n", "t.csv:3: t 0.5 s is before");
  ExpectError(header + "0,-0.001,1,1,1,1,1,1,position,1\n", "t.csv:2: t -0.001 s is outside [0, 10000000] s");
  ExpectError(header + "0,10000000.5,1,1,1,1,1,1,position,1\n", "t.csv:2: t 10000000.5 s is outside");
  ExpectError(header + "0,0,1,1,100000.01,1,1,1,position,1\n", "t.csv:2: z 100000.01 m is beyond +-100000 m");
  ExpectError(header + "0,0,1,1,1,1,-1e300,1,position,1\n", "t.csv:2: y_sensed -1e300 m is beyond");
  EXPECT_EQ(ParseTrajectoryCsv(header + "0,10000000,100000,-100000,1,1,1,1,position,1\n", "t.csv").size(), 1u);
  // Just inside: a BOM, CRLF, an extra column, a blank last line, trials interleaved.
  const auto ok = ParseTrajectoryCsv(
      "\xEF\xBB\xBFtrial,t,x,y,z,x_sensed,y_sensed,z_sensed,mode,waypoint,extra\r\n"
      "1,0,1,1,1,1,1,1,velocity,1,a\r\n0,0,2,2,2,2,2,2,position,0,b\r\n1,0.5,1,1,1,1,1,1,velocity,1,c\r\n\r\n",
      "t.csv");
  ASSERT_EQ(ok.size(), 2u);
  EXPECT_EQ(ok[0].trial, 0);
  EXPECT_EQ(ok[1].record.samples.size(), 2u);
}

TEST(FlightFiles, MetricsJoinTheTrajectoryByTrialAndBadOnesNameTheKey) {
  const std::string metrics = R"({"trials": [
    {"trial": 0, "completed": true, "status": "completed", "time_s": 10, "cross_track_error_mean_m": 0.1,
     "cross_track_error_max_m": 0.3, "angular_difference_mean_deg": 5, "objective": 0.15,
     "clearance": {"uav_clearance_m": 0.5, "tether_clearance_m": null}},
    {"trial": 2, "completed": false, "status": "stuck", "time_s": 12, "cross_track_error_mean_m": 0.2,
     "cross_track_error_max_m": 0.5, "angular_difference_mean_deg": 9}], "aggregate": {}})";
  const auto m = ParseMetricsJson(metrics, "m.json");
  ASSERT_EQ(m.size(), 2u);
  EXPECT_DOUBLE_EQ(m[0].uav_clearance_m, 0.5);
  EXPECT_EQ(m[0].tether_clearance_m, planner::ClearanceQuantiles::kNone);
  std::vector<TrialView> trajectory(2);
  trajectory[0].trial = 0;
  trajectory[0].record = Walk(3, 1.0);
  trajectory[1].trial = 1;
  trajectory[1].record = Walk(4, 1.0);
  const auto joined = JoinMetrics(trajectory, m);
  ASSERT_EQ(joined.size(), 3u);
  EXPECT_EQ(joined[0].status, "completed");
  EXPECT_EQ(joined[0].record.samples.size(), trajectory[0].record.samples.size());
  EXPECT_FALSE(joined[1].has_status);  // trial 1: samples, no metrics
  EXPECT_EQ(joined[2].status, "stuck");
  EXPECT_TRUE(joined[2].record.samples.empty());  // trial 2: metrics, no samples

  auto expect = [](const std::string& text, const std::string& needle) {
    try {
      ParseMetricsJson(text, "m.json");
      FAIL() << needle;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect("{", "m.json:1: invalid JSON");
  // Found by the fuzz corpus: a number beyond a double was an uncaught out_of_range (a crash).
  expect(R"({"trials": [{"trial": 0, "time_s": 1e400}]})", "m.json: invalid JSON");
  expect("{\"trials\": 3}", "\"trials\": expected an array");
  expect(R"({"trials": [{"trial": 0, "completed": true, "status": "lost"}]})", "trials[0].status");
  expect(R"({"trials": [{"trial": 0, "completed": false, "status": "completed"}]})", "completed false but status completed");
  expect(R"({"trials": [{"trial": 0, "completed": true, "status": "completed", "time_s": -1}]})", "trials[0].time_s: -1 < 0");
  expect(R"({"trials": [{"trial": 0, "completed": true, "status": "completed", "time_s": 1,
     "cross_track_error_mean_m": 0.1, "cross_track_error_max_m": 0.3, "angular_difference_mean_deg": 5},
     {"trial": 0, "completed": true, "status": "completed"}]})", "trial 0 twice");
}

}  // namespace
}  // namespace tetherplan::viewer
