// Plans whose tether wraps round obstacle edges (contact_plan.hpp), planned and flown: behind a
// box, the plan's chains change by one contact per leg, every flight in the kinematic plant
// wraps round the planned edges only and completes; a plan file keeps its chains; what forbid,
// the dynamic plant and a chain that jumps do instead; a reference names its narrowest place.
#include "tetherplan/planner/contact_plan.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <optional>

#include "tetherplan/control/parallel.hpp"
#include "tetherplan/control/rate_limits.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/model/kinematic_plant.hpp"
#include "tetherplan/model/random.hpp"
#include "tetherplan/model/tether_chain.hpp"
#include "tetherplan/planner/contact_chain.hpp"
#include "tetherplan/planner/flight_batch.hpp"
#include "tetherplan/planner/path_io.hpp"
#include "tetherplan/planner/plan.hpp"
#include "tetherplan/planner/planner.hpp"

namespace tetherplan::planner {
namespace {

// A box 3-4 m in front of the reel; the goal 2 m behind it, the start beside it.
Scene BoxScene() {
  Scene s;
  s.max_length_m = 12.0;
  s.obstacles.push_back(Obstacle::Box(Vec3(-0.5, 0.0, 3.0), Vec3(0.5, 3.0, 4.0)));
  return s;
}

PlanRequest BehindTheBox(TetherContactMode contacts) {
  PlanRequest r;
  r.path = {Vec3(2.0, 2.0, 3.5), Vec3(0.0, 2.0, 6.0)};
  r.scene = BoxScene();
  r.tether_contact = contacts;
  r.spacing = ParseSpacingSpec("uniform:0.5");
  r.safety.trials = 0;
  r.prediction_trials = 0;
  r.seed = 3;
  return r;
}

// MakePlan's refusal of `r`, or nothing when it writes a plan.
std::optional<Error> RefusalOf(const PlanRequest& r) {
  try {
    MakePlan(r);
  } catch (const Error& e) {
    return e;
  }
  return std::nullopt;
}

TEST(ContactPlan, ForbidIsTheDefaultAndRefusesTheGoalBehindTheBox) {
  PlanRequest r = BehindTheBox(TetherContactMode::kForbid);
  EXPECT_EQ(PlanRequest{}.tether_contact, TetherContactMode::kForbid);
  const std::optional<Error> refusal = RefusalOf(r);
  ASSERT_TRUE(refusal.has_value()) << "planned behind the box with a straight tether";
  EXPECT_EQ(refusal->kind(), ErrorKind::kInfeasible);
  EXPECT_NE(std::string(refusal->what()).find("tether"), std::string::npos) << refusal->what();
}

TEST(ContactPlan, BehindTheBoxEachLegWrapsOrUnwrapsAtMostOnceAndEndsOnTheGoalsChain) {
  const Plan plan = MakePlan(BehindTheBox(TetherContactMode::kAllow)).plan;
  ASSERT_TRUE(HasContacts(plan.waypoints));
  EXPECT_TRUE(plan.waypoints.front().contacts.empty());  // the start sees the reel
  const ContactGraph::Chain goal = ContactGraph(BoxScene()).ShortestTo(Vec3(0.0, 2.0, 6.0));
  ASSERT_TRUE(goal.found);
  const auto& last = plan.waypoints.back().contacts;
  ASSERT_EQ(last.size(), goal.edge_ids.size());
  for (std::size_t i = 0; i < last.size(); ++i) EXPECT_EQ(last[i].edge, goal.edge_ids[i]);
  const std::vector<model::ContactEdge> edges = ContactEdges(BoxScene());
  for (std::size_t k = 1; k < plan.waypoints.size(); ++k) {
    const auto& a = plan.waypoints[k - 1].contacts;
    const auto& b = plan.waypoints[k].contacts;
    EXPECT_LE(std::max(a.size(), b.size()) - std::min(a.size(), b.size()), 1u) << "waypoint " << k;
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) EXPECT_EQ(a[i].edge, b[i].edge);
    // Each contact on its edge, its virtual reel's last segment outside the obstacle's solid.
    for (const control::TetherContact& c : b) {
      const model::ContactEdge& e = edges[static_cast<std::size_t>(c.edge)];
      const Vec3 d = e.b - e.a;
      const double s = (c.at - e.a).dot(d) / d.squaredNorm();
      EXPECT_NEAR((e.a + s * d - c.at).norm(), 0.0, 1e-9);
      EXPECT_GE(s, -1e-9);
      EXPECT_LE(s, 1.0 + 1e-9);
    }
  }
}

// A contact plan's flight as it should be: completed, clear, every wrap round a planned edge, and
// (regression: with too little hysteresis a drifting flight confirmed a wrap its tether never made
// and "completed" believing it was at the goal) the ground truth at the goal holding its chain,
// within the acceptance radius and four standard deviations of the localiser's drift (0.4 + 4 *
// 0.14 m) of it.
void ExpectFlownRoundThePlannedEdges(const FlownFlight& f, const Plan& plan, const std::string& which) {
  const std::vector<int> planned = PlannedEdges(plan.waypoints);
  EXPECT_TRUE(f.record.completed()) << which << ": " << control::ToString(f.record.status) << " " << f.record.fault;
  EXPECT_FALSE(f.safety.collided) << which << ": " << f.safety.Describe();
  int wraps = 0;
  std::string events;
  for (const control::ContactEvent& e : f.record.contact_events) {
    wraps += e.wrapped;
    EXPECT_TRUE(std::find(planned.begin(), planned.end(), e.edge) != planned.end()) << which << ": edge " << e.edge;
    events += (e.wrapped ? " +" : " -") + std::to_string(e.edge) + "@" + std::to_string(e.t_s);
  }
  EXPECT_GE(wraps, static_cast<int>(plan.waypoints.back().contacts.size())) << which << ":" << events;
  ASSERT_FALSE(f.record.samples.empty());
  EXPECT_LT((f.record.samples.back().position - plan.waypoints.back().position).norm(), 0.96) << which;
  EXPECT_EQ(f.record.samples.back().contacts, static_cast<int>(plan.waypoints.back().contacts.size())) << which;
}

// `flights` flights of the plan in the default kinematic plant, judged against its scene, their
// samples kept.
std::vector<FlownFlight> FlyInTheDefaultPlant(const Plan& plan, int flights, std::uint64_t seed) {
  FlightBatch batch;
  batch.plans.push_back({&plan.waypoints, plan.controller, &plan.reference, 0.01, &plan.scene});
  batch.plants = {model::PlantParams{}};
  batch.flights = TrialsOverBand(0, 1, flights, seed, 0);
  for (BatchFlight& f : batch.flights) f.keep_samples = true;
  return FlyBatch(batch);
}

TEST(ContactPlan, EveryFlightInTheKinematicPlantCompletesWrappingRoundThePlannedEdgesOnly) {
  const Plan plan = MakePlan(BehindTheBox(TetherContactMode::kAllow)).plan;
  const std::vector<FlownFlight> flown = FlyInTheDefaultPlant(plan, 40, 11);
  for (std::size_t t = 0; t < flown.size(); ++t) ExpectFlownRoundThePlannedEdges(flown[t], plan, "flight " + std::to_string(t));
  // Judged as if nothing had been planned, the same wraps are collisions of the tether.
  const JudgedFlights kept = FlyJudged(plan, plan.scene, model::PlantParams{}, control::FlightOptions{}, 1, 11, true);
  const FlightSafety unplanned = AssessFlight(kept.records.front(), plan.scene, {});
  EXPECT_TRUE(unplanned.collided);
  EXPECT_EQ(unplanned.collision_by, "tether");
  EXPECT_GE(unplanned.unplanned_edge, 0);
  EXPECT_NE(unplanned.Describe().find("which the plan does not"), std::string::npos) << unplanned.Describe();
}

// Regression (2026-12-24): tests/data/wrap_near_its_plane.json (a `cluttered.json` plan, written by a
// via-point rule tried that day) wraps pillar obstacles[6] on its leg to waypoint 11, which is only
// 0.41 m past the plane the tether wraps in: a UAV the localiser believes at waypoint 11 may be
// short of it, the tether unwrapped.  The executor held there for the wrap's confirmation and the
// flight ended stuck (contact_unconfirmed: trials 43 and 98 of `simulate --trials 100 --seed 5`).
// Now it flies on towards waypoint 12 until the wrap is sensed, and every one of those flights
// completes (or touches pillar obstacles[5], as trial 54 always did, before it gets there).
TEST(ContactPlan, AtAWaypointWhoseWrapIsNotSensedTheExecutorFliesOnUntilItIs) {
  const char* root = std::getenv("TETHERPLAN_SOURCE_DIR");
  ASSERT_NE(root, nullptr);
  const std::string file = std::string(root) + "/tests/data/wrap_near_its_plane.json";
  const Plan plan = ParsePlanJson(ReadTextFile(file), file);
  control::FlightOptions options;
  options.executor.controller = plan.controller;
  options.executor.limits = control::RateLimits::FromPlant(model::PlantParams{});
  const JudgedFlights flights = FlyJudged(plan, plan.scene, model::PlantParams{}, options, 100, 5, false);
  int completed = 0, unconfirmed = 0;
  for (const control::FlightRecord& r : flights.records) {
    completed += r.completed() ? 1 : 0;
    unconfirmed += r.fault.rfind("contact_unconfirmed", 0) == 0 ? 1 : 0;
  }
  EXPECT_EQ(unconfirmed, 0);
  EXPECT_EQ(completed + flights.collisions, 100);
  EXPECT_GE(completed, 98);
}

// Behind the box and out again on its other side: the tether wraps the box's edge and unwraps it.
// Regression (2026-12-22): the leg after the unwrap was refused ("no detour ... (the tether
// straight from the reel)"), the tether there leaving the edge 1 cm outside the box, which that
// leg's scene did not shrink as it shrinks the edge a leg wraps onto.  Now planned, and every
// flight wraps round the planned edge, unwraps it and completes.
TEST(ContactPlan, BehindTheBoxAndOutAgainTheLegAfterTheUnwrapIsPlannedAndFlown) {
  PlanRequest r = BehindTheBox(TetherContactMode::kAllow);
  r.path.push_back(Vec3(-2.0, 2.0, 5.0));
  const Plan plan = MakePlan(r).plan;
  ASSERT_TRUE(HasContacts(plan.waypoints));
  EXPECT_TRUE(plan.waypoints.back().contacts.empty());  // out again: the goal sees the reel
  const std::vector<FlownFlight> flown = FlyInTheDefaultPlant(plan, 20, 13);
  for (std::size_t t = 0; t < flown.size(); ++t) {
    ExpectFlownRoundThePlannedEdges(flown[t], plan, "flight " + std::to_string(t));
    int wraps = 0, unwraps = 0;
    for (const control::ContactEvent& e : flown[t].record.contact_events) (e.wrapped ? wraps : unwraps)++;
    EXPECT_GE(wraps, 1) << "flight " << t;
    EXPECT_GE(unwraps, 1) << "flight " << t;
  }
}

// A map a few centimetres off (FlightOptions::world_contact_edges): the plant wraps round the
// real edges, the executor keeps the plan's.  The map itself as the world changes nothing, bit for
// bit; a world without the map's edges is a usage error; the box 3 cm off still flies, its flown
// contacts on the real edges, not the planned ones.
TEST(ContactPlan, TheTetherWrapsRoundTheRealEdgesWhenTheMapIsOffAndTheFlightStillCompletes) {
  const Plan plan = MakePlan(BehindTheBox(TetherContactMode::kAllow)).plan;
  Scene world = plan.scene;
  const Vec3 off(0.03, 0.0, 0.0);
  world.obstacles[0].min += off;
  world.obstacles[0].max += off;
  auto fly = [&](const Scene* real, int trials, bool keep) {
    FlightBatch batch;
    batch.plans.push_back({&plan.waypoints, plan.controller, &plan.reference, 0.01, real ? real : &plan.scene});
    if (real) {
      batch.options.contact_edges = std::make_shared<const std::vector<model::ContactEdge>>(ContactEdges(plan.scene));
      batch.options.world_contact_edges = std::make_shared<const std::vector<model::ContactEdge>>(ContactEdges(*real));
    }
    batch.plants = {model::PlantParams{}};
    batch.flights = TrialsOverBand(0, 1, trials, 5, 0);
    for (BatchFlight& f : batch.flights) f.keep_samples = keep;
    return FlyBatch(batch);
  };
  const std::vector<FlownFlight> as_planned = fly(nullptr, 2, true);
  const std::vector<FlownFlight> map_as_world = fly(&plan.scene, 2, true);
  for (std::size_t t = 0; t < as_planned.size(); ++t) {
    ASSERT_EQ(as_planned[t].record.samples.size(), map_as_world[t].record.samples.size());
    EXPECT_EQ(as_planned[t].record.samples.back().position, map_as_world[t].record.samples.back().position);
  }
  const std::vector<FlownFlight> flown = fly(&world, 20, true);
  const std::vector<model::ContactEdge> real = ContactEdges(world);
  for (const FlownFlight& f : flown) {
    EXPECT_TRUE(f.record.completed()) << control::ToString(f.record.status) << " " << f.record.fault;
    EXPECT_FALSE(f.safety.collided) << f.safety.Describe();
    for (const control::ContactEvent& e : f.record.contact_events) {
      if (!e.wrapped) continue;
      const model::ContactEdge& edge = real[static_cast<std::size_t>(e.edge)];
      const Vec3 d = edge.b - edge.a;
      const double s = std::clamp((e.at - edge.a).dot(d) / d.squaredNorm(), 0.0, 1.0);
      EXPECT_LT((edge.a + s * d - e.at).norm(), 1e-6) << "a contact off the real edge " << e.edge;
      EXPECT_NEAR(std::abs(e.at.x() - plan.waypoints.back().contacts.front().at.x()), 0.03, 1e-6);
    }
  }
  Scene fewer = world;
  fewer.obstacles.push_back(Obstacle::Box(Vec3(5.0, 0.0, 5.0), Vec3(6.0, 1.0, 6.0)));
  try {
    fly(&fewer, 1, false);
    FAIL() << "flew with a world whose edges are not the map's";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kUsage);
  }
}

TEST(ContactPlan, TheVerifiedPlanIsWrittenWithItsChainsAndReadBackByteForByte) {
  PlanRequest r = BehindTheBox(TetherContactMode::kAllow);
  r.safety.trials = 24;
  const PlanResult result = MakePlan(r);
  EXPECT_EQ(result.plan.safety.trials, 24);
  EXPECT_EQ(result.plan.safety.collisions, 0);
  const std::string json = PlanToJson(result.plan);
  EXPECT_NE(json.find("\"contacts\""), std::string::npos);
  const Plan back = ParsePlanJson(json, "plan.json");
  EXPECT_EQ(PlanToJson(back), json);
  ASSERT_EQ(back.waypoints.size(), result.plan.waypoints.size());
  for (std::size_t k = 0; k < back.waypoints.size(); ++k)
    ASSERT_EQ(back.waypoints[k].contacts.size(), result.plan.waypoints[k].contacts.size());
  // The same request, the same bytes.
  EXPECT_EQ(PlanToJson(MakePlan(r).plan), json);
}

TEST(ContactPlan, APlanWithoutContactsWritesNoContactsKey) {
  PlanRequest r = BehindTheBox(TetherContactMode::kAllow);
  r.path = {Vec3(2.0, 2.0, 3.5), Vec3(2.0, 2.0, 5.0)};  // beside the box: the straight tether is clear
  const Plan plan = MakePlan(r).plan;
  EXPECT_FALSE(HasContacts(plan.waypoints));
  EXPECT_EQ(PlanToJson(plan).find("contacts"), std::string::npos);
  r.tether_contact = TetherContactMode::kForbid;
  EXPECT_EQ(PlanToJson(MakePlan(r).plan), PlanToJson(plan));
}

// Planned for the dynamic plant (its tension and the tether's weight over the contact), verified
// there, and flown there: every flight completes, wraps round planned edges only, and ends at the
// goal holding its chain; with friction at the edges too.
TEST(ContactPlan, TheDynamicPlantFliesItRoundThePlannedEdgesWithAndWithoutFriction) {
  PlanRequest r = BehindTheBox(TetherContactMode::kAllow);
  r.plant.model = model::PlantModel::kDynamic;
  r.safety.trials = 40;
  const PlanResult made = MakePlan(r);
  const Plan& plan = made.plan;
  ASSERT_TRUE(HasContacts(plan.waypoints));
  EXPECT_EQ(plan.safety.trials, 40);
  EXPECT_EQ(plan.safety.collisions, 0);
  for (double friction : {0.0, 0.5}) {
    FlightBatch batch;
    batch.plans.push_back({&plan.waypoints, plan.controller, &plan.reference, 0.01, &plan.scene});
    batch.plants = {r.plant};
    batch.told = r.plant;
    batch.options.edge_friction = friction;
    batch.flights = TrialsOverBand(0, 1, 12, 21, 0);
    for (BatchFlight& f : batch.flights) f.keep_samples = true;
    for (const FlownFlight& f : FlyBatch(batch))
      ExpectFlownRoundThePlannedEdges(f, plan, "friction " + std::to_string(friction));
  }
}

TEST(ContactPlan, AChainThatJumpsOrAnEdgeTheSceneLacksIsMalformedInput) {
  const Plan plan = MakePlan(BehindTheBox(TetherContactMode::kAllow)).plan;
  const std::string json = PlanToJson(plan);
  // The last waypoint's first contact's edge beyond the scene's edges.
  const std::size_t at = json.rfind("\"edge\":");
  ASSERT_NE(at, std::string::npos);
  std::string bad_edge = json;
  bad_edge.replace(at, json.find(',', at) - at, "\"edge\":999");
  try {
    ParsePlanJson(bad_edge, "plan.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kMalformedInput);
    EXPECT_NE(std::string(e.what()).find("contact edges"), std::string::npos) << e.what();
  }
  // A waypoint that drops every contact at once after one holding two.
  Plan jump = plan;
  ASSERT_GE(jump.waypoints.back().contacts.size(), 2u);
  control::Waypoint w = jump.waypoints.back();
  w.contacts.clear();
  w.position += Vec3(0.0, 0.0, 0.5);
  jump.waypoints.push_back(w);
  try {
    ParsePlanJson(PlanToJson(jump), "plan.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kMalformedInput);
    EXPECT_NE(std::string(e.what()).find("one wrap or unwrap per leg"), std::string::npos) << e.what();
  }
}

TEST(ContactReference, ItsNarrowestPlaceIsNamedWhereTheMarginIsLessThanTheLargest) {
  // Behind the box alone every piece keeps the largest margin, and nothing is named.
  const ContactReferenceOptions options;
  const model::Polyline corners = BehindTheBox(TetherContactMode::kAllow).path;
  const ContactReference open = BuildContactReference(BoxScene(), corners, "open");
  EXPECT_EQ(open.margin_m, options.margins_m.front());
  EXPECT_TRUE(open.narrowest.empty()) << open.narrowest;
  // With a pillar 0.3 m in radius added at `base`: a narrower reference, its narrowest place named.
  auto with_pillar = [&](const Vec3& base) {
    Scene scene = BoxScene();
    scene.obstacles.push_back(Obstacle::Cylinder(base, 0.3, 3.0));
    const ContactReference ref = BuildContactReference(scene, corners, "pillar");
    EXPECT_LT(ref.margin_m, options.margins_m.front());
    return ref.narrowest;
  };
  // Beside the box where the first leg's detour runs: that leg, flown with the tether straight
  // from the reel, is the narrowest place, the box beside it what it comes close to.
  const std::string leg = with_pillar(Vec3(-1.9, 0.0, 4.4));
  EXPECT_EQ(leg.rfind("the motion (2, 2, 3.5) -> ", 0), 0u) << leg;
  EXPECT_NE(leg.find("(the tether straight from the reel)"), std::string::npos) << leg;
  EXPECT_NE(leg.find("obstacles[0]"), std::string::npos) << leg;
  // Beyond the box's edge: the point the tether wraps from is the narrowest, the pillar named.
  const std::string via = with_pillar(Vec3(-1.3, 0.0, 4.6));
  EXPECT_EQ(via.rfind("the point beyond the contact at", 0), 0u) << via;
  EXPECT_NE(via.find("obstacles[1]"), std::string::npos) << via;
}

// The pillar at (-1.3, 5.6) stands on the line from the reel through the contact the goal's chain
// holds on the box's edge: before 2026-12-22 every via point on that line kept 0.3 m at most.  The
// tether wraps that edge wherever it meets it, so the via point now lies on the line through
// another place on the same edge, keeping 0.5 m; the waypoints after it hold the edge where their
// taut chains meet it, sliding to the goal's contact.
TEST(ContactReference, AViaPointBlockedOnTheCornersLineLiesOnTheLineThroughAnotherPlaceOnTheEdge) {
  Scene scene = BoxScene();
  scene.obstacles.push_back(Obstacle::Cylinder(Vec3(-1.3, 0.0, 5.6), 0.3, 3.0));
  const model::Polyline corners = BehindTheBox(TetherContactMode::kAllow).path;
  const ContactReference ref = BuildContactReference(scene, corners, "pillar");
  EXPECT_EQ(ref.margin_m, 0.5);
  ASSERT_EQ(ref.points.size(), 4u);  // start, the via points to wrap the two edges, the goal
  ASSERT_TRUE(ref.chains[1].empty());
  const std::vector<model::ContactEdge> edges = ContactEdges(scene);
  const control::TetherContact& goal_first = ref.chains.back().front();
  const model::ContactEdge& e = edges[static_cast<std::size_t>(goal_first.edge)];
  // The via point to wrap the first edge: the tether from the reel to it meets that edge, but not
  // where the goal's chain holds it.
  const Vec3 via = ref.points[1], ab = e.b - e.a;
  const Vec3 n = via.cross(ab);  // the line reel -> via against the edge's line
  const double gap = std::abs(e.a.dot(n)) / n.norm();
  EXPECT_LT(gap, 1e-9);
  const double s = (e.a.cross(via)).dot(n) / n.squaredNorm();  // where along the edge it meets it
  EXPECT_GT(s, 0.0);
  EXPECT_LT(s, 1.0);
  const Vec3 meets = e.a + s * ab;
  EXPECT_GT((meets - goal_first.at).norm(), 0.5);
  EXPECT_LT(via.normalized().dot(meets.normalized()), 1.0);
  EXPECT_GT(via.norm(), meets.norm());  // beyond the edge
  // Spaced into waypoints, the chains after the via point hold that edge, made taut.
  const control::WaypointList w = SpaceContactReference(ref, scene, 0.5, 0.4, 0.3, control::ControllerKind::kComposite,
                                                        control::SingularityGuard{});
  int held = 0;
  for (const control::Waypoint& wp : w)
    if (!wp.contacts.empty() && wp.contacts.front().edge == goal_first.edge) ++held;
  EXPECT_GT(held, 2);
}

TEST(ContactReference, NamesTheContactADriftWouldSlideOffItsBoxEdge) {
  // cluttered.json's goal (2.38, 4.31, 3.22) is wrapped round box 0's top edge 0.49 m from the
  // box's corner, and 2 of that plan's 1 200 flights (in the default plant and among obstacles
  // 3 cm off the map) slid the tether past the corner onto the next edge: the only unplanned
  // contacts in 10 800 kinematic flights (2026-12-22).  Its reference says so; behind the box the
  // contacts keep their room.
  const char* root = std::getenv("TETHERPLAN_SOURCE_DIR");
  ASSERT_NE(root, nullptr) << "TETHERPLAN_SOURCE_DIR is not set";
  const std::string file = std::string(root) + "/data/scenes/cluttered.json";
  const Scene cluttered = ParseSceneJson(ReadTextFile(file), file);
  const ContactReference slips =
      BuildContactReference(cluttered, {Vec3(0.0, 1.5, 1.0), Vec3(2.38, 4.31, 3.22)}, "slips");
  EXPECT_LT(slips.slide_spare_m, 0.0);
  EXPECT_NE(slips.slide_note.find("at leg 1's point to wrap the tether, the contact at (0.79, 2.51, 1.683) is 0.4935 m "
                                  "from the end of its edge of obstacles[0]; a drift of 0.8 m would slide it 0.5275 m"),
            std::string::npos)
      << slips.slide_note;
  const ContactReference holds =
      BuildContactReference(BoxScene(), BehindTheBox(TetherContactMode::kAllow).path, "holds");
  EXPECT_GE(holds.slide_spare_m, 0.0) << holds.slide_note;
  // Where it slid, it wrapped box 0's edge 0 at that corner: planned with the contact now
  // (PlannedEdges with the scene), though on no waypoint's chain.
  const control::WaypointList w = SpaceContactReference(
      slips, cluttered, 0.5, 0.4, 0.3, control::ControllerKind::kComposite, control::SingularityGuard{});
  const std::vector<int> chains = PlannedEdges(w), judged = PlannedEdges(w, cluttered);
  EXPECT_FALSE(std::binary_search(chains.begin(), chains.end(), 0));
  EXPECT_TRUE(std::binary_search(judged.begin(), judged.end(), 0));
  EXPECT_TRUE(std::includes(judged.begin(), judged.end(), chains.begin(), chains.end()));
  // Flown among obstacles off the map (box 0 3 cm further from that corner's side: its flight 74
  // of `tetherplan_contact_flights`), the slide is still the plan's, on the map's edges: measured on
  // the world's, the contact would have 3 cm more room and hold no corner.
  Scene world = cluttered;
  world.obstacles[0].min.z() -= 0.03;
  world.obstacles[0].max.z() -= 0.03;
  const std::vector<model::ContactEdge> map_edges = ContactEdges(cluttered);
  const std::vector<int> on_world = PlannedEdges(w, world), on_map = PlannedEdges(w, world, &map_edges);
  EXPECT_FALSE(std::binary_search(on_world.begin(), on_world.end(), 0));
  EXPECT_TRUE(std::binary_search(on_map.begin(), on_map.end(), 0));
}

// Behind the box and on along it (four corners; legs with the tether from the reel and about the
// box's edge, some of them detours): planned with its legs on the cores (the default) and inside a
// worker, where they are planned one after another; the same reference either way.  (The box alone
// leaves every leg a quick detour or a straight motion at the largest margin.)
TEST(ContactReference, PlannedOnTheCoresItIsTheReferencePlannedOneLegAfterAnother) {
  const model::Polyline corners = {Vec3(2.0, 2.0, 3.5), Vec3(0.0, 2.0, 6.0), Vec3(-1.0, 2.0, 7.0), Vec3(1.0, 2.5, 8.0)};
  const ContactReference together = BuildContactReference(BoxScene(), corners, "box");
  std::optional<ContactReference> alone;
  control::ParallelFor(1, [&](int) { alone = BuildContactReference(BoxScene(), corners, "box"); });
  ASSERT_TRUE(alone);
  ASSERT_GE(together.legs.size(), 4u);
  EXPECT_TRUE(std::any_of(together.legs.begin(), together.legs.end(),
                          [](const model::Polyline& leg) { return leg.size() > 2; }));  // a detour
  EXPECT_EQ(together.points, alone->points);
  EXPECT_EQ(ContactEdgesOf(together), ContactEdgesOf(*alone));
  EXPECT_EQ(together.legs, alone->legs);
  ASSERT_EQ(together.frames.size(), alone->frames.size());
  for (std::size_t k = 0; k < together.frames.size(); ++k)
    EXPECT_EQ(together.frames[k].size(), alone->frames[k].size());
  EXPECT_EQ(together.margin_m, alone->margin_m);
  EXPECT_EQ(together.narrowest, alone->narrowest);
}

// A pillar 1.8 m to the box's side, or the pillar scene above, keeps less than the localiser's 95 %
// error: 0.3 m on a leg beside the box, 0.3 m at the point the tether wraps from.  (1.9 m to its
// side it did too, until the detours below a contact and the iteration budget found 0.4 m there.)  A way that will be
// flown is refused there, naming the least margin flown; the point is flown with a localiser a quarter as drifty.
TEST(ContactReference, NarrowerThanTheLeastMarginFlownItIsRefusedNamingThatMargin) {
  const model::Polyline corners = BehindTheBox(TetherContactMode::kAllow).path;
  const double least = LeastFlownMarginM(model::PlantParams{});
  struct Place {
    Vec3 base;
    const char* refusal;
  };
  for (const Place& place : {Place{Vec3(-1.8, 0.0, 4.4), "pillar: the motion (2, 2, 3.5) -> "},
                             Place{Vec3(-1.3, 0.0, 4.6), "pillar: leg 1: no point beyond the contact at "}}) {
    Scene scene = BoxScene();
    scene.obstacles.push_back(Obstacle::Cylinder(place.base, 0.3, 3.0));
    ContactReferenceOptions options;
    EXPECT_LT(BuildContactReference(scene, corners, "pillar", options).margin_m, least);
    options.least_margin_m = least;
    try {
      BuildContactReference(scene, corners, "pillar", options);
      ADD_FAILURE() << "a way narrower than " << least << " m was planned to be flown";
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_EQ(e.kind(), ErrorKind::kNoPlan);
      EXPECT_EQ(what.rfind(place.refusal, 0), 0u) << what;
      EXPECT_NE(what.find("keeping 0.4 m, the least margin flown (the localiser's 95 % error in the plant planned "
                          "for is 0.3914 m)"),
                std::string::npos)
          << what;
    }
  }
  // The point the tether wraps from keeps 0.3 m (a point check, no detour): a localiser whose 95 %
  // error is 0.098 m flies it.
  Scene scene = BoxScene();
  scene.obstacles.push_back(Obstacle::Cylinder(Vec3(-1.3, 0.0, 4.6), 0.3, 3.0));
  model::PlantParams precise;
  precise.localisation_drift_std_m = 0.035;
  ContactReferenceOptions options;
  options.least_margin_m = LeastFlownMarginM(precise);
  const ContactReference flown = BuildContactReference(scene, corners, "pillar", options);
  EXPECT_GE(flown.margin_m, options.least_margin_m);
  EXPECT_NE(flown.narrowest.find("the point beyond the contact at"), std::string::npos) << flown.narrowest;
}

// A margin's detour that finds nothing ends at its iteration budget, not at the clock: the
// refusal names the budget, and it is the same refusal with the clock's guard at 10 minutes.
// (Before, a 0.3 s clock ended it, and a loaded host refused goals an idle one planned.)
TEST(ContactReference, AMarginsDetourEndsAtItsIterationBudgetWhateverTheClock) {
  const model::Polyline corners = BehindTheBox(TetherContactMode::kAllow).path;
  Scene scene = BoxScene();
  scene.obstacles.push_back(Obstacle::Cylinder(Vec3(-1.8, 0.0, 4.4), 0.3, 3.0));
  ContactReferenceOptions options;
  options.least_margin_m = LeastFlownMarginM(model::PlantParams{});
  options.margin_iterations = 3000;
  auto refusal = [&](double clock_s) {
    ContactReferenceOptions o = options;
    o.detour.time_limit_s = clock_s;
    try {
      BuildContactReference(scene, corners, "pillar", o);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("planned");
  };
  const std::string quick = refusal(10.0);
  EXPECT_NE(quick.find("no detour found by rrtconnect in 3000 iterations"), std::string::npos) << quick;
  EXPECT_EQ(refusal(600.0), quick);
}

// LeastFlownMarginM is the 95th percentile of the localiser's 3-D error: of 200 000 seeded draws of
// an isotropic Gaussian offset with the plant's drift per axis, 95 % fall within it.
TEST(ContactReference, TheLeastMarginFlownIsTheLocalisersNinetyFifthPercentile) {
  const model::PlantParams plant;
  const double least = LeastFlownMarginM(plant);
  EXPECT_GT(least, 0.3);
  EXPECT_LE(least, 0.4);  // the paper's 0.4 m, "the best localization accuracy achievable"
  model::Rng rng(11);
  int within = 0;
  constexpr int kDraws = 200000;
  for (int i = 0; i < kDraws; ++i) {
    const Vec3 e(rng.StandardNormal(), rng.StandardNormal(), rng.StandardNormal());
    within += e.norm() * plant.localisation_drift_std_m <= least;
  }
  EXPECT_NEAR(static_cast<double>(within) / kDraws, 0.95, 0.002);
}

// The ways are flown widest first, ways with the same contacts too (two such ways differ in their
// via points and detours, and where one slips or touches the other may not: 2026-12-22); a way that
// is one already flown or queued, point for point and contact for contact, is not flown again.
TEST(ContactPlan, TheWaysAreFlownWidestFirstAndNoneTwice) {
  auto way = [](std::vector<int> edges, double margin_m, double via_x) {
    ContactReference r;
    r.margin_m = margin_m;
    r.points = {Vec3(0.0, 1.0, 1.0), Vec3(via_x, 2.0, 3.0)};
    r.legs = {r.points};
    r.chains.emplace_back();  // the start, seeing the reel
    r.chains.emplace_back();
    for (int e : edges) r.chains.back().push_back(control::TetherContact{e, Vec3::Zero()});
    return r;
  };
  const ContactReference narrow = way({4}, 0.3, 0.0), other = way({7}, 0.5, 0.0), wide = way({4}, 0.6, 1.0),
                         top = way({4, 9}, 0.8, 0.0);
  EXPECT_EQ(FlightOrder({}, {&narrow, &other, &wide, &top}), (std::vector<std::size_t>{3, 2, 1, 0}));
  EXPECT_EQ(FlightOrder({&wide}, {&narrow, &other}), (std::vector<std::size_t>{1, 0}));
  const ContactReference again = way({4}, 0.6, 1.0);  // `wide`, point for point
  EXPECT_EQ(FlightOrder({&wide}, {&again, &narrow}), (std::vector<std::size_t>{1}));
  const ContactReference same = way({7}, 0.5, 0.0);
  EXPECT_EQ(FlightOrder({}, {&other, &same}), (std::vector<std::size_t>{0}));  // equal: the earlier
  const ContactReference moved = way({7}, 0.5, 0.5);  // the same contacts and margin, another via point
  EXPECT_EQ(FlightOrder({}, {&other, &moved}), (std::vector<std::size_t>{0, 1}));
}

// A verified contact plan (seed 0, spaced uniform:0.5, no prediction) from the benchmarks' start
// (0, 1.5, 1) to `goal` in the scene file `scene` (relative to the source tree).
PlanRequest FromTheStartTo(const std::string& scene, const Vec3& goal) {
  const char* root = std::getenv("TETHERPLAN_SOURCE_DIR");
  const std::string file = std::string(root ? root : ".") + "/" + scene;
  PlanRequest r;
  r.path = {Vec3(0.0, 1.5, 1.0), goal};
  r.scene = ParseSceneJson(ReadTextFile(file), file);
  r.tether_contact = TetherContactMode::kAllow;
  r.spacing = ParseSpacingSpec("uniform:0.5");
  r.prediction_trials = 0;
  r.seed = 0;
  return r;
}

// The shortest way is written when its verification flights all keep clear and complete, though
// it keeps less than the largest margin: the other ways are not planned (the flights are the guard,
// and planning them cost more than the rest of the plan).  Without flights there is no guard:
// every way is planned and the widest written.  tests/data/generated_20_obstacles.json (the
// 20-obstacle scene `tetherplan_reachability --write` writes, seed 1), goal (1.52, 0.97, 5.02): its
// shortest way keeps 0.5 m and passes, its second keeps 0.6 m.
TEST(ContactPlan, TheShortestWayIsWrittenWhenItVerifiesAndTheWidestWhenNothingIsFlown) {
  PlanRequest r = FromTheStartTo("tests/data/generated_20_obstacles.json",
                                 Vec3(1.5240030750919065, 0.97351845075856036, 5.0240789770780596));
  std::vector<std::string> ways;
  r.log = [&](const std::string& m) {
    if (m.rfind("contacts: way ", 0) == 0) ways.push_back(m);
  };
  const Plan verified = MakePlan(r).plan;
  ASSERT_FALSE(ways.empty());
  for (const std::string& m : ways) EXPECT_EQ(m.rfind("contacts: way 1 ", 0), 0u) << m;
  EXPECT_EQ(verified.safety.collisions, 0);
  ASSERT_FALSE(verified.safety.legs.empty());
  const double shortest_m = verified.safety.legs.front().margin_m;
  EXPECT_LT(shortest_m, ContactReferenceOptions{}.margins_m.front());
  r.safety.trials = 0;
  ways.clear();
  const Plan unflown = MakePlan(r).plan;
  ASSERT_FALSE(unflown.safety.legs.empty());
  EXPECT_GT(unflown.safety.legs.front().margin_m, shortest_m);
  ASSERT_FALSE(ways.empty());
  EXPECT_NE(ways.front().rfind("contacts: way 1 ", 0), 0u) << ways.front();
}

// Regression (2026-12-24): behind `cluttered.json`'s pillar obstacles[9], every way's approach keeps
// 0.4 m and one verification flight of the shortest touches that pillar with the UAV.  The shortest
// way planned again keeping 0.2 m more from it passes its flights and is written (before, the
// goal was refused after all six ways).
TEST(ContactPlan, AWayWhoseFlightTouchedAnObstacleIsPlannedAgainKeepingMoreFromIt) {
  PlanRequest r =
      FromTheStartTo("data/scenes/cluttered.json", Vec3(1.8257073167805729, 1.9577071661046619, -5.2740338455724807));
  std::vector<std::string> ways;
  r.log = [&](const std::string& m) {
    if (m.rfind("contacts: way ", 0) == 0 && m.find(" refused: ") != std::string::npos) ways.push_back(m);
  };
  const Plan plan = MakePlan(r).plan;
  ASSERT_EQ(ways.size(), 1u);
  EXPECT_EQ(ways[0].rfind("contacts: way 1 round the obstacles (margin 0.4 m) refused: ", 0), 0u) << ways[0];
  EXPECT_NE(ways[0].find("uav touched obstacles[9]"), std::string::npos) << ways[0];
  EXPECT_EQ(plan.safety.collisions, 0);
  EXPECT_EQ(plan.safety.trials, 200);
  // Its approach keeps more than the 0.4 m the first keeps from the pillar.
  double pillar_m = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < plan.reference.size(); ++i)
    for (int k = 0; k <= 100; ++k) {
      const Vec3 p = plan.reference[i] + (plan.reference[i + 1] - plan.reference[i]) * (k / 100.0);
      pillar_m = std::min(pillar_m, r.scene.obstacles[9].Distance(p) - r.scene.uav_radius_m);
    }
  EXPECT_GT(pillar_m, 0.6 - 0.05);
}

// Regression (2026-12-24): a goal whose straight tether is clear (CheckPoint), but whose straight
// motion from the start sweeps the tether through pillar obstacles[10] with no detour round it
// (none in 3 000 000 iterations), was refused with contacts allowed: contacts were asked for only
// where a corner's own straight tether is blocked.  The contact graph reaches it wrapped round the
// pillar's prism (a little wider than the pillar, and what the tether wraps round in flight), so
// the straight plan's refusal now hands the path to the contact route: the plan is written,
// verified by its flights, ending wrapped.  With contacts forbidden it is refused as before.
// tests/data/generated_13_obstacles.json: the held-out scene `tetherplan_reachability --write`
// writes (seed 1).
TEST(ContactPlan, AGoalTheStraightTetherReachesOnlyThroughAnObstacleIsReachedWrappedRoundAnEdge) {
  PlanRequest r = FromTheStartTo("tests/data/generated_13_obstacles.json", Vec3(3.70, 2.24, 2.79));
  const Plan plan = MakePlan(r).plan;
  EXPECT_EQ(plan.safety.collisions, 0);
  EXPECT_EQ(plan.safety.trials, 200);
  ASSERT_GE(plan.waypoints.size(), 3u);
  EXPECT_TRUE(plan.waypoints.front().contacts.empty());
  EXPECT_FALSE(plan.waypoints.back().contacts.empty());
  EXPECT_FALSE(CheckPoint(r.scene, plan.waypoints.back().position).has_value());  // its straight tether clear
  r.tether_contact = TetherContactMode::kForbid;
  const std::optional<Error> straight = RefusalOf(r);
  ASSERT_TRUE(straight.has_value()) << "a straight plan was written";
  EXPECT_EQ(straight->kind(), ErrorKind::kNoPlan);
  EXPECT_NE(std::string(straight->what()).find("sweeps through obstacles[10]"), std::string::npos) << straight->what();
}

// How many times `part` occurs in `text`.
int Occurrences(const std::string& text, const std::string& part) {
  int n = 0;
  for (std::size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + part.size())) ++n;
  return n;
}

// A refusal after every way round says first, for the crew, what refused the ways: how many no
// margin as large as the localiser's error left (their own reasons name the least margin flown),
// and what the flights of the others touched, with how often — counts that agree with the ways'
// own reasons listed after it.  `cluttered.json` goal (0.63, 2.89, -4.23): one way flown and
// refused, the others narrower than 0.4 m somewhere.
TEST(ContactPlan, ARefusalAfterEveryWaySaysWhatRefusedThemAndHowOften) {
  PlanRequest r =
      FromTheStartTo("data/scenes/cluttered.json", Vec3(0.63250032876059104, 2.8869715919706476, -4.2256115722169447));
  const std::optional<Error> refusal = RefusalOf(r);
  ASSERT_TRUE(refusal.has_value()) << "a plan was written";
  EXPECT_EQ(refusal->kind(), ErrorKind::kNoPlan);
  const std::string message = refusal->what();
  const std::string head = "no way round the obstacles passed its safety flights (";
  const std::size_t open = message.find(head);
  ASSERT_NE(open, std::string::npos) << message;
  const std::size_t close = message.find("): ", open);
  ASSERT_NE(close, std::string::npos) << message;
  const std::string summary = message.substr(open + head.size(), close - open - head.size());
  const std::string reasons = message.substr(close + 3);
  // The flights: "N plans flown and refused: the UAV touched X (a), the tether touched Y (b)".
  const std::size_t flown_at = summary.find(" flown and refused:");
  ASSERT_NE(flown_at, std::string::npos) << summary;
  const int flown = std::atoi(summary.substr(summary.rfind("; ", flown_at) + 2).c_str());
  EXPECT_GE(flown, 1);
  EXPECT_EQ(flown, Occurrences(reasons, "the contact plan's safety flight ")) << message;
  int listed = 0;
  for (std::size_t at = summary.find(" touched ", flown_at); at != std::string::npos;
       at = summary.find(" touched ", at + 1)) {
    const std::size_t by = summary.rfind(' ', at - 1) + 1;  // "UAV" or "tether"
    const std::size_t count = summary.find(" (", at);
    ASSERT_NE(count, std::string::npos) << summary;
    const int n = std::atoi(summary.substr(count + 2).c_str());
    const std::string who = summary.substr(by, at - by) == "UAV" ? "uav" : "tether";
    const std::string what = who + summary.substr(at, count - at) + " at ";  // as the flight says it
    EXPECT_EQ(n, Occurrences(reasons, what)) << what << " in " << message;
    listed += n;
  }
  EXPECT_EQ(listed, flown) << summary;
  // The narrow ways: "K of them keep no margin of 0.4 m somewhere", each a way (not one planned
  // again with more) whose reason names the least margin flown.
  const std::size_t narrow_at = summary.find(" of them keep");
  ASSERT_NE(narrow_at, std::string::npos) << summary;
  const int narrow = std::atoi(summary.substr(summary.rfind("; ", narrow_at) + 2).c_str());
  int named = 0;
  for (std::size_t at = 0; at < reasons.size();) {
    std::size_t end = reasons.find("; way ", at);
    if (end == std::string::npos) end = reasons.size();
    const std::string one = reasons.substr(at, end - at);
    const std::string label = one.substr(0, one.find(':'));
    if (label.find(" more from ") == std::string::npos && one.find("the least margin flown") != std::string::npos)
      ++named;
    at = end + 2;
  }
  EXPECT_GE(narrow, 1);
  EXPECT_EQ(narrow, named) << message;
}

// A contact on a box's edge nearer its end than a drift of 0.8 m would slide it holds the box's
// corner there: the edges meeting at that corner are planned with it (a flight whose tether slips
// over the corner onto one of them touches what the plan said it would), those at the other corner
// and every other obstacle's are not.  A contact with room along its edge plans its edge alone.
TEST(ContactPlan, AContactADriftWouldSlideOffItsBoxEdgePlansTheCornerItWouldSlipOver) {
  const Scene scene = BoxScene();
  std::vector<int> owner;
  const std::vector<model::ContactEdge> edges = ContactEdges(scene, {}, &owner);
  // The box's near top edge (along x at y 3, z 3), and the UAV behind the box near its +x end.
  int top = -1;
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const model::ContactEdge& e = edges[k];
    if (std::abs(e.a.y() - e.b.y()) < 1e-9 && e.a.y() > 2.9 && std::abs(e.a.z() - e.b.z()) < 1e-9 && e.a.z() < 3.5)
      top = static_cast<int>(k);
  }
  ASSERT_GE(top, 0);
  auto planned = [&](const Vec3& uav) {
    const model::TetherChain taut = model::TautChain({edges[static_cast<std::size_t>(top)]}, uav);
    control::Waypoint w;
    w.position = uav;
    w.contacts = {control::TetherContact{top, taut.contacts.front()}};
    return PlannedEdges(control::WaypointList{w}, scene);
  };
  EXPECT_EQ(planned(Vec3(0.0, 4.0, 6.0)), (std::vector<int>{top}));  // mid-edge: room either side
  const Vec3 near_end(0.46, 4.0, 6.0);
  const model::ContactEdge& e = edges[static_cast<std::size_t>(top)];
  const Vec3 corner = (e.a.x() > e.b.x()) ? e.a : e.b;  // the +x end
  std::vector<int> expected;
  for (std::size_t k = 0; k < edges.size(); ++k)
    if ((edges[k].a - corner).norm() < 1e-9 || (edges[k].b - corner).norm() < 1e-9)
      expected.push_back(static_cast<int>(k));
  EXPECT_EQ(expected.size(), 3u);  // the corner's three edges, the planned one among them
  EXPECT_EQ(planned(near_end), expected);
}

TEST(ContactSlide, IsTheTautContactsDerivativeAlongItsEdge) {
  // Over seeded random single-edge chains whose contact is well inside its edge: the slide per
  // metre against central differences of the taut chain's contact (model::TautChain), in the
  // direction that moves it most (the gradient's norm).
  model::Rng rng(11);
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * rng.Uniform01(); };
  int checked = 0;
  for (int trial = 0; trial < 400 && checked < 100; ++trial) {
    const model::ContactEdge edge{Vec3(uniform(-2, 2), uniform(0, 3), uniform(2, 4)),
                                  Vec3(uniform(-2, 2), uniform(0, 3), uniform(2, 4))};
    const Vec3 uav(uniform(-3, 3), uniform(0.5, 4), uniform(5, 8));
    if ((edge.b - edge.a).norm() < 0.5) continue;
    const double length = (edge.b - edge.a).norm();
    auto along = [&](const Vec3& u) { return model::TautChain({edge}, u).at.front() * length; };
    const model::TetherChain chain = model::TautChain({edge}, uav);
    if (chain.at.front() < 0.2 || chain.at.front() > 0.8) continue;
    const double h = 1e-5;
    Vec3 gradient;
    for (int k = 0; k < 3; ++k) {
      Vec3 step = Vec3::Zero();
      step[k] = h;
      gradient[k] = (along(uav + step) - along(uav - step)) / (2.0 * h);
    }
    const double slide = ContactSlidePerMetre(Vec3::Zero(), chain.contacts.front(), uav, edge.b - edge.a);
    EXPECT_NEAR(slide, gradient.norm(), 1e-4 * std::max(1.0, gradient.norm())) << "trial " << trial;
    ++checked;
  }
  EXPECT_EQ(checked, 100);
  // Square across the edge: the lever from the reel, |CA| / (|CA| + |CU|).
  EXPECT_NEAR(ContactSlidePerMetre(Vec3::Zero(), Vec3(0, 0, 3), Vec3(0, 0, 5), Vec3(1, 0, 0)), 3.0 / 5.0, 1e-12);
}

TEST(SceneAbout, TranslatesTheSceneAndTakesTheWrappedLengthOffTheLimit) {
  const Scene s = SceneAbout(BoxScene(), Vec3(-0.51, 1.0, 2.99), 3.2, 0);
  EXPECT_DOUBLE_EQ(s.max_length_m, 12.0 - 3.2);
  EXPECT_DOUBLE_EQ(s.tracking.ground_y_m, -1.0);
  EXPECT_EQ(s.tracking.reel_holder, 0);
  // The holder shrunk by 3 cm, then moved with the reel.
  EXPECT_NEAR(s.obstacles[0].min.x(), -0.47 + 0.51, 1e-12);
  EXPECT_NEAR(s.obstacles[0].min.z(), 3.03 - 2.99, 1e-12);
}

}  // namespace
}  // namespace tetherplan::planner
