// Plans whose tether wraps round obstacle edges (issue 22; `plan --tether-contact allow`).
//
// Each corner of the input gets its chain: a taut tether to it round the scene's edges
// (ContactGraph: the shortest, or another way round, ContactReferenceOptions::way).  A leg whose ends hold different
// chains goes through one via point for each contact it loses and then each it gains: on the line from the contact
// before through that contact, a standoff beyond it, where the tether runs straight through the edge (the moment it
// wraps or unwraps).  So every leg of the reference changes the chain by at most one contact, at
// its start (a wrap) or its end (an unwrap), as the executor expects (control::ContactSwitching).
// Each leg is planned in the tether coordinates of its own virtual reel (the last contact of the
// longer of its ends' chains): straight where that motion is valid in the scene seen from the
// reel (translated, the length limit less the length wrapped up to it, the ground below it),
// else an OMPL detour there (PlanDetour, the same planner as the straight tether's).
// PlanWithContacts (planner.hpp) plans up to kContactWays ways round, the shortest first, and
// writes the first whose verification flights keep clear; a way whose flight touched an obstacle
// is planned again keeping more from it (kContactMoreStepM).
//
// docs/planner.md, "Tether contacts", argues the design and gives the measured figures.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "tetherplan/control/executor.hpp"
#include "tetherplan/control/waypoint.hpp"
#include "tetherplan/model/plant_params.hpp"
#include "tetherplan/model/polyline.hpp"
#include "tetherplan/planner/contact_chain.hpp"
#include "tetherplan/planner/detour.hpp"
#include "tetherplan/planner/scene.hpp"

namespace tetherplan::planner {

// `plan --tether-contact`: forbid (the default: every plan keeps a straight tether, and a goal it
// cannot reach is refused) or allow (corners the straight tether cannot reach get contacts).
enum class TetherContactMode { kForbid, kAllow };
const char* ToString(TetherContactMode m);  // "forbid", "allow"
bool ParseTetherContactMode(const char* text, TetherContactMode* out);

// Whether any waypoint plans a contact.
bool HasContacts(const control::WaypointList& waypoints);
// The edges a plan's waypoints wrap round (indices into ContactEdges(scene)), sorted, each once.
std::vector<int> PlannedEdges(const control::WaypointList& waypoints);
// The edges a flight of the plan may wrap round without touching what the plan did not plan
// (AssessFlight's `planned_edges`): those, and where a contact on a box's edge is nearer its end
// than a drift of 0.8 m would slide it (ContactSlidePerMetre, with the UAV at its waypoint or at the
// one before: a via point's chain is the one before its wrap), every edge of that box meeting at
// that end: the tether slipping over the box's corner there touches what the plan said it would.
// The slide is the plan's, on `map_edges` when given (a flight judged among obstacles that are not
// where the map put them: FlightOptions::world_contact_edges), else on the scene's edges.
std::vector<int> PlannedEdges(const control::WaypointList& waypoints, const Scene& scene,
                              const std::vector<model::ContactEdge>* map_edges = nullptr);

// The chain of contacts, as a plan carries it, of a taut tether found on the contact graph.
std::vector<control::TetherContact> ContactsOf(const ContactGraph::Chain& chain);

// The scene as seen from a virtual reel at `reel` with `wrapped_m` of tether wrapped up to it: the
// obstacles and the ground translated, the length limit less the wrapped length.  The obstacle
// `holder` (-1: none) whose edge holds the reel is shrunk by 3 cm so that the tether leaving its
// edge, 1 cm outside it, does not count as touching it, and is the tracking margin's reel_holder
// (no margin asked of the tether from it); the flights judge the real scene.
// `wrap_target` (-1: none): the obstacle whose edge the tether meets at the motion's end (a via
// point where it wraps), shrunk alike, so that the tether through that edge's contact there does
// not touch it; the margin from it is relieved near the via point as near any leg's end.
// `unwrap_source` (-1: none): the obstacle whose edge the tether leaves at the motion's start (a via
// point where it unwraps), shrunk alike for the same reason at that end.
Scene SceneAbout(const Scene& scene, const Vec3& reel, double wrapped_m, int holder, int wrap_target = -1,
                 int unwrap_source = -1);

// Contact plans' waypoint spacing when optimized spacing is asked for (the optimiser does not model
// contacts yet): dense, the paper's finding for accurate position control.
inline constexpr double kContactSpacingM = 0.5;

// The ways round the obstacles a contact plan tries (ContactGraph::ChainsTo): the shortest, then
// (when it is refused) the next two, then the last three, each batch planned together and flown
// in order of the margin its references keep.  Six rather than three: 26 instead of 22 of the 51
// goals behind `cluttered.json`'s obstacles verified (docs/planner.md), the refusals slower.
inline constexpr std::size_t kContactWays = 6;
// A way whose verification flights all keep clear is written at once if this share of them
// completes; else the next way is tried, and the most complete of those that kept clear written.
inline constexpr double kContactCompletion = 0.99;
// A way whose verification flight touched an obstacle (the UAV or the tether) is planned again
// keeping kContactMoreStepM more from that obstacle (ContactReferenceOptions::keep_more_m) and
// flown next, up to kContactMostMoreM more from any one obstacle and kContactReplans such plans per
// `plan`: the flights have shown where the localiser's error and the tracking take the UAV, and
// the margins it was planned with are the same for every obstacle.  The other ways are planned
// without (asking it of them lost goals: docs/planner.md, "Flights that touch").
inline constexpr double kContactMoreStepM = 0.2;
inline constexpr double kContactMostMoreM = 0.4;
inline constexpr int kContactReplans = 3;

// A point's own limits when its tether is `chain` (empty: straight, its chain not found yet): the
// length limits about the chain's virtual reel with the whole chain counted, min_height, and the
// UAV's sphere clear of every obstacle; not the tether (the chain round the edges is what it is,
// judged in flight) nor the cone (as CheckPoint's check_cone false).
std::optional<Violation> CheckPointOnChain(const Scene& scene, const Vec3& p,
                                           const std::vector<control::TetherContact>& chain);

// How far a tether's contact on an edge slides along it per metre the UAV moves across the
// tether (the magnitude of d(contact)/d(UAV) along the edge): the taut chain's contact C on the edge
// (direction `along`) makes |C - A| + |C - U| stationary, A the point before it on the reel's side
// (the reel or the contact before) and U the UAV; differentiated in U, the slide is
// sqrt(1 - (d.u)^2) / (|CU| ((1 - (d.a)^2) / |CA| + (1 - (d.u)^2) / |CU|)), a and u the unit
// directions from C to A and U: |CA| / (|CA| + |CU|) where the tether crosses the edge square (a
// lever from the reel), more where it runs along the edge.  Infinite when it runs along it.
double ContactSlidePerMetre(const Vec3& before, const Vec3& contact, const Vec3& uav, const Vec3& along);

struct ContactReferenceOptions {
  // Via points: this far beyond the contact on the tether's line, the first of these that is valid.
  std::vector<double> standoffs_m = {1.0, 0.75, 1.5, 2.0, 0.5, 2.5, 3.0};
  // Tracking margins (scene.hpp, TrackingMargin) the reference is kept from the obstacles with:
  // for each via point and each leg, the first that leaves it (the primitives' tracking error and
  // the localiser's drift are 0.1-0.4 m).  Largest first.
  std::vector<double> margins_m = {0.8, 0.6, 0.5, 0.4, 0.3, 0.2, 0.1, 0.0};
  // The least of them tried: a via point or leg that keeps no margin this large refuses the way
  // (Error(kNoPlan)).  0: every margin.  PlanWithContacts asks LeastFlownMarginM of the ways it will fly.
  double least_margin_m = 0.0;
  DetourOptions detour;
  // A detour at a margin that may not be the last searches for at most this many of RRTConnect's
  // iterations (about 0.2-0.4 s here, the 0.3 s the clock allowed before).  The last margin has the
  // detour's whole budget.  A leg goes up from the largest margin its straight motion keeps and
  // stops at the first that leaves no detour (PlanLeg), so one failed detour per leg spends it.
  unsigned margin_iterations = 50000;
  // Which way round the obstacles each corner's tether goes: an index into
  // ContactGraph::ChainsTo's chains (0, the shortest; a corner with fewer takes its last).
  std::size_t way = 0;
  // More kept from some obstacles (indexed as the scene's; empty: none) by the UAV and by the
  // tether, at every margin, relieved at the legs' ends as the margins are (TrackingMargin::more_m):
  // the obstacles a way's verification flights touched (PlanWithContacts).
  std::vector<double> keep_more_m;
};

struct ContactReference {
  model::Polyline points;  // the corners and the via points, in order
  // Per point: its planned chain.
  std::vector<std::vector<control::TetherContact>> chains;
  // Per leg of `points` (points.size() - 1): its path (a straight leg's two ends, or a detour),
  // and the chain whose last contact is its virtual reel.
  std::vector<model::Polyline> legs;
  std::vector<std::vector<control::TetherContact>> frames;
  double margin_m = 0.0;  // the least tracking margin of its legs and via points
  // Where that least margin is set, and why no larger one was left there (for `plan --verbose`:
  // what a crew would move or accept to get a wider way).
  std::string narrowest;
  // The box edge contact nearest to slipping off its edge (ContactSlidePerMetre): its distance from
  // the edge's nearer end less the slide a drift of the largest margin would make, of each point's
  // last contact (a corner's, or the one a via point wraps or unwraps); negative: it may slip past
  // the corner onto the next edge.  `plan --verbose` names it; it does not refuse the way (a rule
  // that did was tried and not kept: docs/planner.md).
  double slide_spare_m = std::numeric_limits<double>::infinity();
  std::string slide_note;
};

// The least margin PlanWithContacts plans a way with when its verification flights will fly it:
// the 95th percentile of the localiser's 3-D error (2.7955 times its drift per axis, the square
// root of chi-squared's 95 % point with 3 degrees of freedom): 0.39 m in the default plant, the
// paper's "best localization accuracy achievable" of 0.4 m.  Narrower ways did not pass their
// flights: of the ways the verification flew keeping 0.3 m or less, none passed, in either plant
// (docs/planner.md); planning and flying them only delayed the refusal or the way that passes.
// With no flights (`--safety-trials 0`) every margin is planned.
double LeastFlownMarginM(const model::PlantParams& plant);

// Each point's chain as its contacts' edges: two ways round the obstacles with the same edges hold
// the same contacts.
std::vector<std::vector<int>> ContactEdgesOf(const ContactReference& reference);
// The same reference: point for point, leg for leg and contact for contact.
bool SameReference(const ContactReference& a, const ContactReference& b);

// The order PlanWithContacts flies the ways in: of `pending` (indices into it), the widest first
// (their margins; the earlier first where equal), each left out only when it is a way already
// flown or queued before it, point for point and contact for contact.  Ways that hold the same
// contacts are each flown: they differ in their via points and detours, and where one slips or
// touches the other may not (before 2026-12-22 only the widest of them was flown).
std::vector<std::size_t> FlightOrder(const std::vector<const ContactReference*>& flown,
                                     const std::vector<const ContactReference*>& pending);

// The reference through `corners` with their chains.  Throws Error(kInfeasible) for a corner no
// chain within the scene's limits reaches, Error(kNoPlan) for a leg neither straight nor by a
// detour.  Deterministic in options.detour.seed.
ContactReference BuildContactReference(const Scene& scene, const model::Polyline& corners, const std::string& source,
                                       const ContactReferenceOptions& options = {});

// Waypoints along each leg of the reference at most `interval_m` apart, each with its chain made
// taut there on its leg's edges; the reference's points are waypoints themselves.  Speed and
// acceptance radius as given; modes by the controller: for the composite, position control on
// legs that come near the apex of their own virtual reel (control::LegNearApex about it).
control::WaypointList SpaceContactReference(const ContactReference& reference, const Scene& scene,
                                            double interval_m, double acceptance_radius_m, double speed_mps,
                                            control::ControllerKind controller,
                                            const control::SingularityGuard& guard);

}  // namespace tetherplan::planner
