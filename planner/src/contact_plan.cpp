#include "tetherplan/planner/contact_plan.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <sstream>

#include "text_util.hpp"

#include "tetherplan/control/executor.hpp"
#include "tetherplan/control/parallel.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/model/random.hpp"
#include "tetherplan/planner/flight_batch.hpp"
#include "tetherplan/planner/motion_validity.hpp"
#include "tetherplan/planner/planner.hpp"
#include "tetherplan/planner/safety_verification.hpp"
#include "tetherplan/planner/spacing.hpp"

namespace tetherplan::planner {

using control::TetherContact;
using Chain = std::vector<TetherContact>;
using internal::Coordinates;

const char* ToString(TetherContactMode m) { return m == TetherContactMode::kAllow ? "allow" : "forbid"; }

bool ParseTetherContactMode(const char* text, TetherContactMode* out) {
  if (std::strcmp(text, "forbid") == 0)
    *out = TetherContactMode::kForbid;
  else if (std::strcmp(text, "allow") == 0)
    *out = TetherContactMode::kAllow;
  else
    return false;
  return true;
}

bool HasContacts(const control::WaypointList& waypoints) {
  for (const control::Waypoint& w : waypoints)
    if (!w.contacts.empty()) return true;
  return false;
}

std::vector<int> PlannedEdges(const control::WaypointList& waypoints) {
  std::vector<int> edges;
  for (const control::Waypoint& w : waypoints)
    for (const TetherContact& c : w.contacts) edges.push_back(c.edge);
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  return edges;
}

std::vector<TetherContact> ContactsOf(const ContactGraph::Chain& chain) {
  Chain out;
  for (std::size_t i = 0; i < chain.edge_ids.size() && i < chain.tether.contacts.size(); ++i)
    out.push_back({chain.edge_ids[i], chain.tether.contacts[i]});
  return out;
}

Scene SceneAbout(const Scene& scene, const Vec3& reel, double wrapped_m, int holder, int wrap_target,
                 int unwrap_source) {
  Scene s = scene;
  s.max_length_m = scene.max_length_m - wrapped_m;
  s.min_height_m = scene.min_height_m - reel.y();
  s.tracking.reel_holder = holder;
  s.tracking.ground_y_m = -reel.y();
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    Obstacle& o = s.obstacles[i];
    const int index = static_cast<int>(i);
    if (index == holder || index == wrap_target || index == unwrap_source) {
      const double shrink = o.type == Obstacle::Type::kBox
                                ? std::min(0.03, 0.25 * (o.max - o.min).minCoeff())
                                : std::min(0.03, 0.25 * std::min(o.radius, 0.5 * o.height));
      o = o.Grown(-shrink);
    }
    o.min -= reel;
    o.max -= reel;
    o.base -= reel;
  }
  return s;
}

std::optional<Violation> CheckPointOnChain(const Scene& scene, const Vec3& p, const Chain& chain) {
  const control::ChainReel end = control::ReelOf(chain);
  Scene open = scene;
  open.obstacles.clear();
  if (auto v = CheckPoint(SceneAbout(open, end.reel, end.wrapped_m, -1), p - end.reel, false)) return v;
  for (std::size_t k = 0; k < scene.obstacles.size(); ++k) {
    const double clearance = scene.obstacles[k].Distance(p);
    if (clearance < scene.uav_radius_m)
      return Violation{Violation::Kind::kObstacle, "waypoint is " + internal::FormatNumber(clearance) +
                                                       " m from obstacles[" + std::to_string(k) + "] < uav_radius " +
                                                       internal::FormatNumber(scene.uav_radius_m) + " m"};
  }
  return std::nullopt;
}

double ContactSlidePerMetre(const Vec3& before, const Vec3& contact, const Vec3& uav, const Vec3& along) {
  const Vec3 d = along.normalized(), ca = before - contact, cu = uav - contact;
  const double la = ca.norm(), lu = cu.norm();
  if (la < 1e-9 || lu < 1e-9) return 0.0;
  const double da = d.dot(ca) / la, du = d.dot(cu) / lu;
  const double stiffness = (1.0 - da * da) / la + (1.0 - du * du) / lu;
  if (!(stiffness > 1e-12)) return std::numeric_limits<double>::infinity();
  return std::sqrt(std::max(0.0, 1.0 - du * du)) / (lu * stiffness);
}

namespace {

// A chain's virtual reel, the length wrapped up to it, and the obstacle that holds it.
struct Frame {
  Vec3 reel = Vec3::Zero();
  double wrapped_m = 0.0;
  int holder = -1;
};
Frame FrameOf(const Chain& chain, const std::vector<int>& owner) {
  Frame f;
  const control::ChainReel r = control::ReelOf(chain);
  f.reel = r.reel;
  f.wrapped_m = r.wrapped_m;
  if (!chain.empty()) f.holder = owner[static_cast<std::size_t>(chain.back().edge)];
  return f;
}

// The scene a via point beyond chain[j] is checked in: about that contact's virtual reel, the
// margin asked everywhere (a point of the plan's own choosing: no relief).
struct ViaScene {
  Scene about;
  Vec3 reel = Vec3::Zero();
};
ViaScene ViaSceneOf(const Scene& scene, const Chain& chain, std::size_t j, const std::vector<int>& owner,
                    double margin_m) {
  const Chain upto(chain.begin(), chain.begin() + static_cast<long>(j) + 1);
  const Frame f = FrameOf(upto, owner);
  ViaScene v{SceneAbout(scene, f.reel, f.wrapped_m, f.holder), f.reel};
  v.about.tracking.margin_m = margin_m;
  return v;
}

// The point where the tether, coming from the contact before `chain[j]`, runs straight through it
// `standoff` beyond: the first standoff valid for the UAV about that contact.
bool ViaPointThrough(const Scene& scene, const Chain& chain, std::size_t j, const std::vector<int>& owner,
                     const ContactReferenceOptions& options, double margin_m, Vec3* via) {
  const Vec3 before = j == 0 ? Vec3::Zero() : chain[j - 1].at;
  const Vec3 direction = (chain[j].at - before).normalized();
  const ViaScene v = ViaSceneOf(scene, chain, j, owner, margin_m);
  for (double d : options.standoffs_m) {
    const Vec3 p = chain[j].at + d * direction;
    if (!CheckPoint(v.about, p - v.reel)) {
      *via = p;
      return true;
    }
  }
  return false;
}

// Other places on chain[j]'s edge for the tether to meet it at a via point, nearest chain[j]'s own
// first: a tenth of the edge apart, none within 5 cm of chain[j] nor of the edge's ends.
std::vector<Vec3> OtherPlacesOnEdge(const model::ContactEdge& e, const Vec3& at) {
  const Vec3 ab = e.b - e.a;
  const double length = ab.norm();
  if (!(length > 0.2)) return {};
  const double own = std::clamp((at - e.a).dot(ab) / (length * length), 0.0, 1.0);
  std::vector<double> fractions;
  for (int k = 1; k < 10; ++k) {
    const double f = 0.1 * k;
    if (std::abs(f - own) * length >= 0.05 && std::min(f, 1.0 - f) * length >= 0.05) fractions.push_back(f);
  }
  std::stable_sort(fractions.begin(), fractions.end(),
                   [&](double x, double y) { return std::abs(x - own) < std::abs(y - own); });
  std::vector<Vec3> out;
  for (double f : fractions) out.push_back(e.a + f * ab);
  return out;
}

// Where the UAV wraps (or unwraps) the tether on chain[j]'s edge, and where the tether meets the
// edge there.
struct Via {
  Vec3 uav = Vec3::Zero();
  Chain chain;  // the chain with chain[j] where the tether meets the edge at the via point
};

// A contact on a box's edge while the UAV drifts: its distance from the edge's nearer end, and the
// slide a drift of `drift_m` would make (ContactSlidePerMetre).  Nearer the end than the slide, the
// tether may slip past the box's corner onto the next edge.  A pillar's prism edges are not
// counted: its contact slides round it as one (AssessFlight).
struct EdgeSlide {
  bool counted = false;  // a box's edge
  double room_m = 0.0, slide_m = 0.0;
  double spare_m() const { return counted ? room_m - slide_m : std::numeric_limits<double>::infinity(); }
};
EdgeSlide SlideOf(const Scene& scene, const std::vector<model::ContactEdge>& edges, const std::vector<int>& owner,
                  const Vec3& before, const TetherContact& contact, const Vec3& uav, double drift_m) {
  EdgeSlide out;
  const int o = owner[static_cast<std::size_t>(contact.edge)];
  if (scene.obstacles[static_cast<std::size_t>(o)].type != Obstacle::Type::kBox) return out;
  const model::ContactEdge& e = edges[static_cast<std::size_t>(contact.edge)];
  const Vec3 ab = e.b - e.a;
  const double length = ab.norm();
  const double t = std::clamp((contact.at - e.a).dot(ab) / length, 0.0, length);
  out.counted = true;
  out.room_m = std::min(t, length - t);
  out.slide_m = drift_m * ContactSlidePerMetre(before, contact.at, uav, ab);
  return out;
}

// A via point beyond chain[j] valid at `margin_m`: through chain[j]'s own place on its edge (where
// the corner's taut chain holds it) when a standoff there is valid, else through another place on
// the same edge that a drift of `drift_m` would not slide off a box's edge.  The tether wraps that
// edge wherever it meets it and slides along it to the corner's place as the UAV flies on
// (SpaceContactReference makes each waypoint's chain taut), so the via point need not lie on the
// one line through the corner's contact.
bool ViaPoint(const Scene& scene, const Chain& chain, std::size_t j, const std::vector<int>& owner,
              const std::vector<model::ContactEdge>& edges, const ContactReferenceOptions& options, double margin_m,
              double drift_m, Via* via) {
  via->chain = chain;
  if (ViaPointThrough(scene, chain, j, owner, options, margin_m, &via->uav)) return true;
  // The legs either side of the via point are planned about the frames without chain[j] and with it
  // where the corner's chain holds it (PlanLeg): the via point must be valid in both.
  const int held = owner[static_cast<std::size_t>(chain[j].edge)];
  const Frame without = FrameOf(Chain(chain.begin(), chain.begin() + static_cast<long>(j)), owner);
  const Frame with = FrameOf(Chain(chain.begin(), chain.begin() + static_cast<long>(j) + 1), owner);
  const Scene about_without = SceneAbout(scene, without.reel, without.wrapped_m, without.holder, held);
  const Scene about_with = SceneAbout(scene, with.reel, with.wrapped_m, with.holder);
  for (const Vec3& place : OtherPlacesOnEdge(edges[static_cast<std::size_t>(chain[j].edge)], chain[j].at)) {
    Chain moved = chain;
    moved[j].at = place;
    Vec3 p;
    if (ViaPointThrough(scene, moved, j, owner, options, margin_m, &p) &&
        !CheckPoint(about_without, p - without.reel) && !CheckPoint(about_with, p - with.reel) &&
        SlideOf(scene, edges, owner, without.reel, moved[j], p, drift_m).spare_m() >= 0.0) {
      via->uav = p;
      via->chain = std::move(moved);
      return true;
    }
  }
  return false;
}

}  // namespace

namespace {

// A via point beyond chain[j] with the largest of the margins that leaves one.
bool ViaPointWithMargin(const Scene& scene, const Chain& chain, std::size_t j, const std::vector<int>& owner,
                        const std::vector<model::ContactEdge>& edges, const ContactReferenceOptions& options, Via* via,
                        double* margin_m) {
  for (double m : options.margins_m)
    if (m >= options.least_margin_m &&
        ViaPoint(scene, chain, j, owner, edges, options, m, options.margins_m.front(), via)) {
      *margin_m = m;
      return true;
    }
  return false;
}

// Why the via point `via` beyond chain[j] would not be valid at `margin_m`.
std::string ViaPointWhy(const Scene& scene, const Chain& chain, std::size_t j, const std::vector<int>& owner,
                        const Vec3& via, double margin_m) {
  const ViaScene v = ViaSceneOf(scene, chain, j, owner, margin_m);
  const auto broken = CheckPoint(v.about, via - v.reel);
  return broken ? broken->message : "no standoff on the tether's line valid";
}

// The words a refusal at the least margin flown uses (LeastNote), which the summary of a refused
// plan counts (RefusalSummary).
constexpr char kLeastFlown[] = "the least margin flown";

// The least of the options' margins a way keeps (the least at or above least_margin_m).
double LeastKeptM(const ContactReferenceOptions& options) {
  double least = std::numeric_limits<double>::infinity();
  for (double m : options.margins_m)
    if (m >= options.least_margin_m) least = std::min(least, m);
  return least;
}

// What a refusal says when the margins stopped short of 0 (ContactReferenceOptions::least_margin_m).
std::string LeastNote(const ContactReferenceOptions& options) {
  if (!(options.least_margin_m > 0.0)) return "";
  return " keeping " + internal::FormatNumber(LeastKeptM(options)) + " m, " + kLeastFlown +
         " (the localiser's 95 % error in the plant planned for is " + internal::FormatNumber(options.least_margin_m) +
         " m)";
}

// The next larger margin than `margin_m` in the options' list (the one that did not leave the
// place), or a negative number when it is the largest.
double NextLarger(const ContactReferenceOptions& options, double margin_m) {
  double next = -1.0;
  for (double m : options.margins_m)
    if (m > margin_m && (next < 0.0 || m < next)) next = m;
  return next;
}

// The contact a drift of `drift_m` would slide nearest off its box's edge, kept in the reference
// where it is the least so far (`slide_spare_m`, `slide_note`; SlideOf).
void NoteSlideRoom(const Scene& scene, const std::vector<model::ContactEdge>& edges, const std::vector<int>& owner,
                   const Vec3& before, const TetherContact& contact, const Vec3& uav, double drift_m,
                   const std::string& where, ContactReference& ref) {
  const EdgeSlide s = SlideOf(scene, edges, owner, before, contact, uav, drift_m);
  if (!s.counted || s.spare_m() >= ref.slide_spare_m) return;
  ref.slide_spare_m = s.spare_m();
  ref.slide_note = where + ", the contact at " + Coordinates(contact.at) + " is " + internal::FormatNumber(s.room_m) +
                   " m from the end of its edge of obstacles[" +
                   std::to_string(owner[static_cast<std::size_t>(contact.edge)]) + "]; a drift of " +
                   internal::FormatNumber(drift_m) + " m would slide it " + internal::FormatNumber(s.slide_m) + " m";
}

// The corners and the via points, each with its chain.  Throws Error(kNoPlan).
void AddStations(const Scene& scene, const model::Polyline& corners, const std::vector<Chain>& corner_chains,
                 const std::vector<model::ContactEdge>& edges, const std::vector<int>& owner, const std::string& source,
                 const ContactReferenceOptions& options, ContactReference& ref) {
  const double drift = options.margins_m.empty() ? 0.0 : options.margins_m.front();
  // Each point's last contact, with the UAV there.
  auto slide_room = [&](const Chain& chain, std::size_t j, const Vec3& uav, const std::string& where) {
    NoteSlideRoom(scene, edges, owner, j == 0 ? Vec3::Zero() : chain[j - 1].at, chain[j], uav, drift, where, ref);
  };
  auto add_point = [&](const Vec3& p, const Chain& chain) {
    ref.points.push_back(p);
    ref.chains.push_back(chain);
  };
  auto via = [&](const Chain& chain, std::size_t j, std::size_t leg, const char* what) {
    Via v;
    double margin = 0.0;
    if (!ViaPointWithMargin(scene, chain, j, owner, edges, options, &v, &margin))
      throw Error(ErrorKind::kNoPlan, source + ": leg " + std::to_string(leg + 1) +
                                          ": no point beyond the contact at " + Coordinates(chain[j].at) + " to " +
                                          what + " the tether from is clear" + LeastNote(options));
    const Vec3& p = v.uav;
    if (margin < ref.margin_m) {
      const double larger = NextLarger(options, margin);
      ref.narrowest =
          "the point beyond the contact at " + Coordinates(v.chain[j].at) + " to " + what + " the tether from";
      if (larger > 0.0)
        ref.narrowest += " (at " + internal::FormatNumber(larger) +
                         " m no standoff on the tether's line through its edge was clear; this one: " +
                         ViaPointWhy(scene, v.chain, j, owner, p, larger) + ")";
    }
    ref.margin_m = std::min(ref.margin_m, margin);
    slide_room(v.chain, j, p, "at leg " + std::to_string(leg + 1) + "'s point to " + std::string(what) + " the tether");
    add_point(p, Chain(chain.begin(), chain.begin() + static_cast<long>(j)));
  };
  for (std::size_t i = 0; i < corners.size(); ++i)
    if (!corner_chains[i].empty())
      slide_room(corner_chains[i], corner_chains[i].size() - 1, corners[i], "at waypoint " + std::to_string(i + 1));
  add_point(corners.front(), corner_chains.front());
  for (std::size_t i = 0; i + 1 < corners.size(); ++i) {
    const Chain& a = corner_chains[i];
    const Chain& b = corner_chains[i + 1];
    std::size_t common = 0;
    while (common < a.size() && common < b.size() && a[common].edge == b[common].edge) ++common;
    // Unwrap a's contacts beyond the common ones, the last first; then wrap b's.
    for (std::size_t j = a.size(); j-- > common;) via(a, j, i, "unwrap");
    for (std::size_t j = common; j < b.size(); ++j) via(b, j, i, "wrap");
    add_point(corners[i + 1], b);
  }
}

// One leg of the reference, planned on its own (PlanLeg): its path, the margin it keeps, the chain
// whose last contact is its virtual reel, where it is narrow and why the next larger margin failed.
struct PlannedLeg {
  model::Polyline path;
  double margin_m = 0.0;
  Chain frame;
  std::string narrowest;       // "the motion a -> b ..." with why the margin above failed (when not the largest)
  std::optional<Error> error;  // no margin left one: Error(kNoPlan)
};

// Leg k of the reference about its virtual reel: straight where valid, else a detour in the reel's
// scene, with the largest of the margins that leaves one (a detour at a margin that may not be
// the last tries for at most options.margin_iterations).  It reads only the reference's points and chains, so the legs
// can be planned at once, each on its own seed (7000 + k).
PlannedLeg PlanLeg(const Scene& scene, const std::vector<int>& owner, const std::string& source,
                   const ContactReferenceOptions& options, std::size_t k, const ContactReference& ref) {
  const Chain& frame = ref.chains[k].size() > ref.chains[k + 1].size() ? ref.chains[k] : ref.chains[k + 1];
  const Frame f = FrameOf(frame, owner);
  const Vec3 a = ref.points[k] - f.reel, b = ref.points[k + 1] - f.reel;
  // A leg that ends where the tether wraps: its tether meets that edge there.
  int target = -1;
  if (k + 2 < ref.points.size() && ref.chains[k + 2].size() > ref.chains[k + 1].size())
    target = owner[static_cast<std::size_t>(ref.chains[k + 2].back().edge)];
  // A leg that starts where the tether unwraps: its tether leaves that edge there.
  int unwrapped = -1;
  if (k > 0 && ref.chains[k - 1].size() > ref.chains[k].size())
    unwrapped = owner[static_cast<std::size_t>(ref.chains[k - 1].back().edge)];
  Scene seen = SceneAbout(scene, f.reel, f.wrapped_m, f.holder, target, unwrapped);
  seen.tracking.more_m = options.keep_more_m;
  // The largest margin that leaves a leg, found from below: the straight motion is valid at every
  // margin under the largest at which it is, and a detour found at a margin is found at a smaller
  // one (more room, the same seed), so going up from there and stopping at the first margin that
  // leaves none costs one detour that fails (its whole budget) instead of one per margin above.
  std::size_t usable = 0;  // the margins the options allow: options.margins_m[0, usable)
  while (usable < options.margins_m.size() && options.margins_m[usable] >= options.least_margin_m) ++usable;
  // Each margin's scene, and why the straight motion fails in it, from the largest margin down to
  // the first at which it is valid (`best`, the leg straight) or to the least usable.
  std::vector<Scene> scenes;
  std::vector<Violation> straight_fails;
  std::optional<std::size_t> best;
  for (std::size_t m = 0; m < usable && !best; ++m) {
    scenes.push_back(InflateScene(seen, options.margins_m[m], a, b));
    if (std::optional<Violation> v = CheckMotion(scenes.back(), a, b))
      straight_fails.push_back(std::move(*v));
    else
      best = m;
  }
  std::optional<model::Polyline> leg;
  if (best) leg = model::Polyline{ref.points[k], ref.points[k + 1]};
  // A detour at margin m, whose straight motion fails; none when no detour was found (`why`).
  std::string why, straight_why;
  auto detour = [&](std::size_t m) -> std::optional<model::Polyline> {
    DetourOptions d = options.detour;
    d.seed = model::DeriveSeed(options.detour.seed, 7000 + k);
    if (m + 1 < options.margins_m.size())
      d.iterations = std::max(1u, std::min(d.iterations, options.margin_iterations));
    const DetourResult r = PlanDetour(scenes[m], a, b, d);
    if (r.status != DetourStatus::kFound) {
      why = std::string(ToString(r.status)) + ": " + r.message;
      straight_why = straight_fails[m].message;
      return std::nullopt;
    }
    model::Polyline path;
    for (const Vec3& p : r.path) path.push_back(p + f.reel);
    return path;
  };
  for (std::size_t m = best ? *best : usable; m-- > 0;) {
    std::optional<model::Polyline> wider = detour(m);
    if (!wider) break;
    best = m;
    leg = std::move(wider);
  }
  if (best) {
    const std::size_t m = *best;
    PlannedLeg out;
    out.path = std::move(*leg);
    out.margin_m = options.margins_m[m];
    out.frame = frame;
    out.narrowest = "the motion " + Coordinates(ref.points[k]) + " -> " + Coordinates(ref.points[k + 1]) +
                    (frame.empty() ? std::string(" (the tether straight from the reel)")
                                   : " about the contact at " + Coordinates(f.reel));
    if (m > 0)
      out.narrowest += " (at " + internal::FormatNumber(options.margins_m[m - 1]) +
                       " m no detour was found; the straight motion: " + straight_why + ")";
    return out;
  }
  PlannedLeg out;
  const std::string about =
      frame.empty() ? " (the tether straight from the reel)" : " about the contact at " + Coordinates(f.reel);
  out.error = Error(ErrorKind::kNoPlan, source + ": the motion " + Coordinates(ref.points[k]) + " -> " +
                                            Coordinates(ref.points[k + 1]) + about + ": no detour" +
                                            LeastNote(options) + " (" + why + ")");
  return out;
}

}  // namespace

namespace {

// A reference with its via points placed and its legs not yet planned (BuildContactReference in
// two steps, so that the legs of several ways round can be planned on the cores together).
struct StationedReference {
  ContactReference ref;
  std::vector<int> owner;
  ContactReferenceOptions options;  // what its legs are planned with
};

// The corners' chains (the options' way round, from `graph`, the scene's) and the via points.
// Throws Error(kInfeasible) for a corner no chain reaches, Error(kNoPlan) for a via point that is
// nowhere clear.
StationedReference PlaceStations(const Scene& scene, const ContactGraph& graph, const model::Polyline& corners,
                                 const std::string& source, const ContactReferenceOptions& options) {
  StationedReference out;
  out.options = options;
  const std::vector<model::ContactEdge> edges = ContactEdges(scene, {}, &out.owner);
  std::vector<Chain> corner_chains;
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const std::vector<ContactGraph::Chain> ways = graph.ChainsTo(corners[i], options.way + 1);
    if (ways.empty())
      throw Error(ErrorKind::kInfeasible, source + ": waypoint " + std::to_string(i + 1) + " " +
                                              Coordinates(corners[i]) + ": " + graph.ShortestTo(corners[i]).why);
    corner_chains.push_back(ContactsOf(ways[std::min(options.way, ways.size() - 1)]));
  }
  // Each via point and each leg with the largest margin that leaves it (the tight places alone
  // get the small ones); the reference's margin is the least of them.
  out.ref.margin_m = options.margins_m.empty() ? 0.0 : options.margins_m.front();
  Scene kept = scene;  // the via points keep the more asked of some obstacles too
  kept.tracking.more_m = options.keep_more_m;
  AddStations(kept, corners, corner_chains, edges, out.owner, source, options, out.ref);
  return out;
}

// The legs taken in order, as planning them one after another would: the first left without a
// way refuses the reference (throws its Error(kNoPlan)), the first at a new least margin is where
// the reference is narrowest.
ContactReference TakeLegs(StationedReference&& stationed, std::vector<PlannedLeg>&& legs) {
  ContactReference& ref = stationed.ref;
  for (PlannedLeg& leg : legs) {
    if (leg.error) throw *leg.error;
    if (leg.margin_m < ref.margin_m) ref.narrowest = std::move(leg.narrowest);
    ref.margin_m = std::min(ref.margin_m, leg.margin_m);
    ref.frames.push_back(std::move(leg.frame));
    ref.legs.push_back(std::move(leg.path));
  }
  return std::move(ref);
}

// The legs of several stationed references, planned together on the
// available cores (inside a worker, one after another): each leg is independent of the others, its
// own seed and scene, and most of its time is its OMPL detours' time limits.  legs[r][k] is leg k
// of reference r.
std::vector<std::vector<PlannedLeg>> PlanLegs(const Scene& scene, const std::string& source,
                                              const std::vector<const StationedReference*>& refs) {
  std::vector<std::vector<PlannedLeg>> legs(refs.size());
  std::vector<std::pair<std::size_t, std::size_t>> jobs;
  for (std::size_t r = 0; r < refs.size(); ++r) {
    legs[r].resize(refs[r]->ref.points.size() - 1);
    for (std::size_t k = 0; k < legs[r].size(); ++k) jobs.emplace_back(r, k);
  }
  control::ParallelFor(static_cast<int>(jobs.size()), [&](int j) {
    const auto [r, k] = jobs[static_cast<std::size_t>(j)];
    legs[r][k] = PlanLeg(scene, refs[r]->owner, source, refs[r]->options, k, refs[r]->ref);
  });
  return legs;
}

}  // namespace

std::vector<std::vector<int>> ContactEdgesOf(const ContactReference& ref) {
  std::vector<std::vector<int>> out;
  for (const Chain& chain : ref.chains) {
    out.emplace_back();
    for (const TetherContact& c : chain) out.back().push_back(c.edge);
  }
  return out;
}

double LeastFlownMarginM(const model::PlantParams& plant) { return 2.7955 * plant.localisation_drift_std_m; }

bool SameReference(const ContactReference& a, const ContactReference& b) {
  return a.points == b.points && a.legs == b.legs && ContactEdgesOf(a) == ContactEdgesOf(b);
}

std::vector<std::size_t> FlightOrder(const std::vector<const ContactReference*>& flown,
                                     const std::vector<const ContactReference*>& pending) {
  std::vector<std::size_t> order(pending.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return pending[a]->margin_m > pending[b]->margin_m; });
  // The ways queued so far, the ways flown first: a pending way that is one of them point for point
  // and contact for contact is the same reference and is not flown twice.
  std::vector<const ContactReference*> queued(flown.begin(), flown.end());
  std::vector<std::size_t> out;
  for (std::size_t i : order) {
    if (std::any_of(queued.begin(), queued.end(),
                    [&](const ContactReference* q) { return SameReference(*q, *pending[i]); }))
      continue;
    queued.push_back(pending[i]);
    out.push_back(i);
  }
  return out;
}

std::vector<int> PlannedEdges(const control::WaypointList& waypoints, const Scene& scene,
                              const std::vector<model::ContactEdge>* map_edges) {
  std::vector<int> owner;
  const std::vector<model::ContactEdge> scene_edges = ContactEdges(scene, {}, &owner);
  const std::vector<model::ContactEdge>& edges =
      map_edges && map_edges->size() == scene_edges.size() ? *map_edges : scene_edges;
  std::vector<int> out = PlannedEdges(waypoints);
  const double drift = ContactReferenceOptions{}.margins_m.front();
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    const control::Waypoint& w = waypoints[i];
    for (std::size_t j = 0; j < w.contacts.size(); ++j) {
      const TetherContact& c = w.contacts[j];
      if (c.edge < 0 || static_cast<std::size_t>(c.edge) >= edges.size()) continue;
      const Vec3 before = j == 0 ? Vec3::Zero() : w.contacts[j - 1].at;
      // The last contact's lever is the UAV: at this waypoint, and at the one before, where the
      // tether may have wrapped it (a via point's own chain is the one before the wrap).
      const bool last = j + 1 == w.contacts.size();
      const EdgeSlide here = SlideOf(scene, edges, owner, before, c, last ? w.position : w.contacts[j + 1].at, drift);
      double spare = here.spare_m();
      if (last && i > 0)
        spare = std::min(spare, SlideOf(scene, edges, owner, before, c, waypoints[i - 1].position, drift).spare_m());
      if (spare >= 0.0) continue;
      const model::ContactEdge& e = edges[static_cast<std::size_t>(c.edge)];
      const Vec3 vertex = (c.at - e.a).squaredNorm() < (c.at - e.b).squaredNorm() ? e.a : e.b;
      const int o = owner[static_cast<std::size_t>(c.edge)];
      for (std::size_t k = 0; k < edges.size(); ++k)
        if (owner[k] == o && ((edges[k].a - vertex).norm() < 1e-9 || (edges[k].b - vertex).norm() < 1e-9))
          out.push_back(static_cast<int>(k));
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

ContactReference BuildContactReference(const Scene& scene, const model::Polyline& corners, const std::string& source,
                                       const ContactReferenceOptions& options) {
  StationedReference stationed = PlaceStations(scene, ContactGraph(scene), corners, source, options);
  std::vector<std::vector<PlannedLeg>> legs = PlanLegs(scene, source, {&stationed});
  return TakeLegs(std::move(stationed), std::move(legs.front()));
}

control::WaypointList SpaceContactReference(const ContactReference& ref, const Scene& scene, double interval_m,
                                            double acceptance_radius_m, double speed_mps,
                                            control::ControllerKind controller,
                                            const control::SingularityGuard& guard) {
  const std::vector<model::ContactEdge> edges = ContactEdges(scene);
  control::WaypointList out;
  auto add = [&](const Vec3& p, Chain chain) {
    control::Waypoint w;
    w.position = p;
    w.acceptance_radius_m = acceptance_radius_m;
    w.speed_mps = speed_mps;
    w.contacts = std::move(chain);
    out.push_back(std::move(w));
  };
  add(ref.points.front(), ref.chains.front());
  for (std::size_t k = 0; k < ref.legs.size(); ++k) {
    // The leg's own points, each with its frame's edges made taut there (the contacts slide).
    const Chain& frame = ref.frames[k];
    std::vector<model::ContactEdge> held;
    std::vector<int> ids;
    for (const TetherContact& c : frame) {
      held.push_back(edges[static_cast<std::size_t>(c.edge)]);
      ids.push_back(c.edge);
    }
    const model::Polyline points = UniformSpacing(ref.legs[k], interval_m);
    for (std::size_t i = 1; i + 1 < points.size(); ++i) {
      const model::TetherChain taut = model::TautChain(held, points[i]);
      Chain chain;
      for (std::size_t j = 0; j < ids.size(); ++j) chain.push_back({ids[j], taut.contacts[j]});
      add(points[i], std::move(chain));
    }
    add(ref.points[k + 1], ref.chains[k + 1]);
  }
  // Modes: the paper's by controller, the composite's near-apex legs about their own reel.
  for (std::size_t i = 0; i < out.size(); ++i) {
    control::Primitive mode = control::Primitive::kVelocity;
    if (controller == control::ControllerKind::kPosition) {
      mode = control::Primitive::kPosition;
    } else if (controller == control::ControllerKind::kComposite && i > 0) {
      const Vec3 reel = out[i].contacts.empty() ? Vec3::Zero() : out[i].contacts.back().at;
      if (control::LegNearApex(out[i - 1].position - reel, out[i].position - reel, guard))
        mode = control::Primitive::kPosition;
    }
    out[i].mode = mode;
  }
  if (out.size() > 1) out[0].mode = out[1].mode;
  return out;
}

}  // namespace tetherplan::planner

// ---------------------------------------------------------------------------------------------
// MakePlan's contact route (planner.hpp).

namespace tetherplan::planner {

namespace {

// The reference the metrics measure against: the legs end to end.
model::Polyline ReferenceLine(const ContactReference& ref) {
  model::Polyline line = {ref.points.front()};
  for (const model::Polyline& leg : ref.legs) line.insert(line.end(), leg.begin() + 1, leg.end());
  return line;
}

// The verification flights over SafetyBand, judged with the wrapped tether, in batches: the
// first that touched anything, described (its index and plant; `touched` and `by`: the obstacle
// and "uav" or "tether"), or "" when none did — then the plan's safety record and a warning for
// flights that did not complete.  The flights are the same whether or not an earlier batch
// stopped it, so the first collision named is too.
std::string VerifyContactPlan(const PlanRequest& request, PlanResult& result, int* touched, std::string* by) {
  *touched = -1;
  by->clear();
  Plan& plan = result.plan;
  SafetyRecord& safety = plan.safety;
  const std::vector<model::PlantParams> band = SafetyBand(request);
  FlightBatch batch;
  batch.plans.push_back({&plan.waypoints, request.controller, nullptr, 0.0, &plan.scene});
  batch.plants = band;
  batch.told = request.plant;
  batch.options = request.flight;
  const std::vector<BatchFlight> all = TrialsOverBand(0, static_cast<int>(band.size()), request.safety.trials,
                                                      model::DeriveSeed(request.seed, 71), 0);
  // The first batch small (10, then 40, then 50 at a time): a way its flights refuse is often
  // refused by one of its first (flight 0, for three of the ways of the slowest refusal measured),
  // and a flight can last a minute.
  std::vector<FlownFlight> flown;
  for (std::size_t from = 0, size = 10; from < all.size(); from += size, size = from < 50 ? 50 - from : 50) {
    batch.flights.assign(all.begin() + static_cast<long>(from),
                         all.begin() + static_cast<long>(std::min(all.size(), from + size)));
    for (FlownFlight& f : FlyBatch(batch)) {
      const std::size_t t = flown.size();
      if (f.safety.collided) {
        *touched = f.safety.collision_obstacle;
        *by = f.safety.collision_by;
        return "the contact plan's safety flight " + std::to_string(t) + " (plant " + std::to_string(t % band.size()) +
               "): " + f.safety.Describe();
      }
      flown.push_back(std::move(f));
    }
  }
  int completed = 0;
  std::vector<double> uav, tether, height;
  for (const FlownFlight& f : flown) {
    completed += f.record.completed() ? 1 : 0;
    uav.push_back(f.safety.uav_clearance_m);
    tether.push_back(f.safety.tether_clearance_m);
    height.push_back(f.safety.height_margin_m);
  }
  safety.trials = request.safety.trials;
  safety.plants = static_cast<int>(band.size());
  safety.band_fraction = request.optimizer.band.fraction;
  safety.completion_rate = static_cast<double>(completed) / static_cast<double>(flown.size());
  safety.uav = QuantilesOf(uav);
  safety.tether = QuantilesOf(tether);
  safety.height = QuantilesOf(height);
  if (completed < static_cast<int>(flown.size()))
    result.warnings.push_back(request.source + ": the contact plan completed " +
                              internal::FormatNumber(100.0 * safety.completion_rate) + " % of its " +
                              std::to_string(flown.size()) +
                              " safety flights (none collided; simulate --metrics names how each ended)");
  return "";
}

// The plan of one reference: spaced, its modes, its (unverified) safety block.
PlanResult ContactPlanOf(const PlanRequest& request, const model::Polyline& corners, const ContactReference& ref) {
  PlanResult result;
  Plan& plan = result.plan;
  plan.controller = request.controller;
  plan.has_scene = true;
  plan.scene = request.scene;
  plan.reference = ReferenceLine(ref);
  plan.smoothness_weight_m_per_deg = request.smoothness_weight_m_per_deg;
  plan.planning = request.planning;
  plan.seed = request.seed;
  plan.spacing.kind = SpacingSpec::Kind::kUniform;
  plan.spacing.interval_m =
      request.spacing.kind == SpacingSpec::Kind::kUniform ? request.spacing.interval_m : kContactSpacingM;
  if (request.spacing.kind == SpacingSpec::Kind::kOptimized)
    result.warnings.push_back(request.source + ": the optimiser does not model tether contacts yet; the contact plan "
                                               "is spaced uniform:" +
                              internal::FormatNumber(kContactSpacingM) + " with the paper's modes");
  plan.waypoints = SpaceContactReference(ref, request.scene, plan.spacing.interval_m, request.acceptance_radius_m,
                                         request.speed_mps, request.controller, request.flight.executor.guard);
  plan.solver.status = "not_run";
  plan.solver.message = "tether contacts: uniform spacing, no optimisation";
  plan.safety.has = true;
  plan.safety.rounds = 1;
  for (std::size_t l = 0; l + 1 < corners.size(); ++l) {
    LegSafety leg;
    leg.leg = static_cast<int>(l) + 1;
    leg.margin_m = ref.margin_m;  // the least margin any of the contact plan's legs and via points has
    plan.safety.legs.push_back(leg);
  }
  plan.safety.tail_probability = request.safety.tail_probability;
  return result;
}

// One way round the obstacles (ContactGraph::ChainsTo's `way`), its reference, and the more it
// keeps from the obstacles earlier flights touched (ContactReferenceOptions::keep_more_m).
struct Way {
  std::size_t way = 0;
  ContactReference ref;
  std::vector<double> more_m;
};

// "way 2 round the obstacles, 0.2 m more from obstacles[9]".
std::string WayLabel(std::size_t way, const std::vector<double>& more_m) {
  std::string more;
  for (std::size_t o = 0; o < more_m.size(); ++o)
    if (more_m[o] > 0.0)
      more += (more.empty() ? ", " : " and ") + internal::FormatNumber(more_m[o]) + " m more from obstacles[" +
              std::to_string(o) + "]";
  return "way " + std::to_string(way + 1) + " round the obstacles" + more;
}

// The label and the margin its reference keeps: "... (margin 0.4 m)".
std::string WayName(const Way& way) {
  return WayLabel(way.way, way.more_m) + " (margin " + internal::FormatNumber(way.ref.margin_m) + " m)";
}

// The ways round the obstacles that leave a reference, distinct, built as they are asked for.
class WaysRound {
 public:
  WaysRound(const PlanRequest& request, const model::Polyline& corners)
      : request_(request), corners_(corners), graph_(request.scene) {}

  // Ways [next, to) built, those that leave a reference returned in order (QueueWays puts them in
  // FlightOrder); why each other one left none in refused().  Throws a corner's Error(kInfeasible)
  // (no chain reaches it: no way will).
  std::vector<Way> Build(std::size_t to) {
    std::vector<std::size_t> ways;
    for (; next_ < to && next_ < kContactWays; ++next_) ways.push_back(next_);
    return BuildWays(ways, {});
  }
  // Way `way` built again keeping more from the obstacle its flight touched than `way_more_m` (the
  // more it was built with; empty: none), or nothing when that obstacle is the ground, when it
  // already keeps kContactMostMoreM more from it, when kContactReplans ways have been built again,
  // or when the way leaves no reference that way.
  std::optional<Way> Rebuild(std::size_t way, std::vector<double> way_more_m, int touched) {
    way_more_m.resize(request_.scene.obstacles.size(), 0.0);
    if (touched < 0 || static_cast<std::size_t>(touched) >= way_more_m.size() || replans_ >= kContactReplans)
      return std::nullopt;
    double& more = way_more_m[static_cast<std::size_t>(touched)];
    if (more + kContactMoreStepM > kContactMostMoreM + 1e-12) return std::nullopt;
    more += kContactMoreStepM;
    ++replans_;
    std::vector<Way> built = BuildWays({way}, way_more_m);
    if (built.empty()) return std::nullopt;
    return std::move(built.front());
  }
  bool exhausted() const { return next_ >= kContactWays; }
  // The end of the next batch of ways to build: the shortest alone, then the next two, then the
  // rest, so that a goal the first ways serve does not wait for the others.
  std::size_t NextBatch() const { return next_ < 1 ? 1 : next_ < 3 ? 3 : kContactWays; }
  // How many different ways round (their contacts' edges) left a reference.
  std::size_t planned() const { return seen_.size(); }
  // The shortest way's own refusal, when no way left a reference.
  const std::optional<Error>& shortest_refusal() const { return shortest_; }
  std::vector<std::string>& refused() { return refused_; }
  // How many of the ways round (not counting those built again with more) left no place with the
  // least margin flown (their refusals name it).
  int narrow() const { return narrow_; }

 private:
  // The ways `ways`, each keeping `more_m` more from the obstacles (empty: none).
  std::vector<Way> BuildWays(const std::vector<std::size_t>& ways, const std::vector<double>& more_m) {
    // Every way's via points first, then all their legs on the cores together, then each way taken
    // in order as building them one after another would.
    struct Pending {
      std::size_t way = 0;
      ContactReferenceOptions options;
      std::optional<StationedReference> stationed;
      std::optional<Error> refusal;  // Error(kNoPlan) placing its via points
    };
    const bool more = !more_m.empty();
    std::vector<Pending> pending;
    for (std::size_t way : ways) {
      Pending p;
      p.way = way;
      p.options.detour = request_.detour;
      p.options.detour.seed = model::DeriveSeed(request_.seed, way == 0 ? 70 : 7000 + way);
      p.options.way = way;
      p.options.keep_more_m = more_m;
      if (request_.safety.trials > 0) p.options.least_margin_m = LeastFlownMarginM(request_.plant);
      try {
        p.stationed = PlaceStations(request_.scene, graph_, corners_, request_.source, p.options);
      } catch (const Error& e) {
        if (e.kind() != ErrorKind::kNoPlan) throw;
        p.refusal = e;
      }
      pending.push_back(std::move(p));
    }
    std::vector<const StationedReference*> refs;
    for (const Pending& p : pending)
      if (p.stationed) refs.push_back(&*p.stationed);
    std::vector<std::vector<PlannedLeg>> legs = PlanLegs(request_.scene, request_.source, refs);
    std::vector<Way> out;
    std::size_t r = 0;
    for (Pending& p : pending) {
      try {
        if (p.refusal) throw *p.refusal;
        ContactReference ref = TakeLegs(std::move(*p.stationed), std::move(legs[r++]));
        const auto edges = ContactEdgesOf(ref);
        if (std::find(seen_.begin(), seen_.end(), edges) == seen_.end()) seen_.push_back(edges);
        out.push_back({p.way, std::move(ref), p.options.keep_more_m});
      } catch (const Error& e) {
        if (e.kind() != ErrorKind::kNoPlan) throw;
        if (p.way == 0 && !more) shortest_ = e;
        refused_.push_back(WayLabel(p.way, p.options.keep_more_m) + ": " + e.what());
        if (!more && p.options.least_margin_m > 0.0 && std::string(e.what()).find(kLeastFlown) != std::string::npos)
          ++narrow_;
      }
    }
    return out;
  }

  const PlanRequest& request_;
  const model::Polyline& corners_;
  const ContactGraph graph_;  // the scene's, for every way round (its chains differ, not the graph)
  std::size_t next_ = 0;
  int replans_ = 0;
  std::vector<std::vector<std::vector<int>>> seen_;
  std::optional<Error> shortest_;
  std::vector<std::string> refused_;
  int narrow_ = 0;
};

// What refused the ways that were flown: who touched what, and how often, in the order first seen.
struct FlightRefusals {
  std::vector<std::pair<std::string, int>> touches;  // "the UAV touched obstacles[5]", count
  void Add(const std::string& by, int obstacle) {
    const std::string what = (by == "tether" ? "the tether touched " : "the UAV touched ") + ObstacleName(obstacle);
    for (auto& [t, n] : touches)
      if (t == what) {
        ++n;
        return;
      }
    touches.emplace_back(what, 1);
  }
};

// The refusal's summary for a crew, before each way's own reason: how many ways keep no margin as
// large as the localiser's error somewhere, and what the flights of the others touched.
std::string RefusalSummary(const WaysRound& ways, const FlightRefusals& flights, const PlanRequest& request) {
  std::string out;
  if (ways.narrow() > 0) {
    ContactReferenceOptions options;
    options.least_margin_m = LeastFlownMarginM(request.plant);
    out += "; " + std::to_string(ways.narrow()) + " of them " + (ways.narrow() == 1 ? "keeps" : "keep") +
           " no margin of " + internal::FormatNumber(LeastKeptM(options)) + " m somewhere (" + kLeastFlown +
           ", for the localiser's 95 % error of " + internal::FormatNumber(options.least_margin_m) + " m)";
  }
  int flown = 0;
  for (const auto& t : flights.touches) flown += t.second;
  if (flown > 0) {
    out += "; " + std::to_string(flown) + (flown == 1 ? " plan" : " plans") + " flown and refused:";
    for (std::size_t i = 0; i < flights.touches.size(); ++i)
      out += (i ? ", " : " ") + flights.touches[i].first + " (" + std::to_string(flights.touches[i].second) + ")";
  }
  return out;
}

// The ways not yet flown (queue[flown...]) and `more` queued after the ways flown, in FlightOrder.
void QueueWays(std::vector<Way>& queue, std::size_t flown, std::vector<Way>&& more) {
  std::vector<Way> pending(std::make_move_iterator(queue.begin() + static_cast<long>(flown)),
                           std::make_move_iterator(queue.end()));
  queue.resize(flown);
  pending.insert(pending.end(), std::make_move_iterator(more.begin()), std::make_move_iterator(more.end()));
  std::vector<const ContactReference*> flown_refs, pending_refs;
  for (const Way& w : queue) flown_refs.push_back(&w.ref);
  for (const Way& w : pending) pending_refs.push_back(&w.ref);
  for (std::size_t i : FlightOrder(flown_refs, pending_refs)) queue.push_back(std::move(pending[i]));
}

}  // namespace

PlanResult PlanWithContacts(const PlanRequest& request, const model::Polyline& corners) {
  for (std::size_t i = 0; i < corners.size(); ++i)
    if (auto v = CheckPointOnChain(request.scene, corners[i], {}))
      throw Error(ErrorKind::kInfeasible, request.source + ": waypoint " + std::to_string(i + 1) + " " +
                                              Coordinates(corners[i]) + ": " + v->message);
  // Each way round with the largest margins it leaves.  The shortest way is planned and flown
  // first, and written when its verification flights all keep clear and complete: the flights over
  // the band are the guard, and planning the other ways to look for a wider one cost more than the
  // rest of the plan (docs/performance.md).  When it is refused, or does not complete, the others
  // are planned and flown in order of their margin, the wider first (a tie keeps the shorter
  // first).  Without flights (--safety-trials 0) there is no guard: all the ways are planned when
  // the shortest keeps less than the largest margin, and the widest written.  A way whose flights
  // all keep clear but not all complete (stuck where a wrap is not confirmed, say) is kept while
  // the others are tried: the first that completes kContactCompletion of them is written, else the
  // one that completed most.  A way whose flight touched an obstacle is planned again keeping
  // kContactMoreStepM more from that obstacle and flown next (WaysRound::Rebuild).
  WaysRound ways(request, corners);
  std::vector<Way> queue;
  QueueWays(queue, 0, ways.Build(1));
  const bool unguarded = request.safety.trials <= 0;
  if (unguarded && !queue.empty() && queue.front().ref.margin_m < ContactReferenceOptions{}.margins_m.front())
    QueueWays(queue, 0, ways.Build(kContactWays));
  while (queue.empty() && !ways.exhausted()) QueueWays(queue, 0, ways.Build(ways.NextBatch()));
  if (queue.empty() && ways.shortest_refusal()) throw *ways.shortest_refusal();
  std::vector<std::string>& refused = ways.refused();
  std::optional<PlanResult> most_complete;
  FlightRefusals flight_refusals;
  for (std::size_t q = 0; q < queue.size(); ++q) {
    const Way& way = queue[q];
    PlanResult result = ContactPlanOf(request, corners, way.ref);
    const std::string which = WayName(way);
    if (request.log && !way.ref.narrowest.empty())
      request.log("contacts: " + which + " is narrowest at " + way.ref.narrowest);
    if (request.log && way.ref.slide_spare_m < 0.0)
      request.log("contacts: " + which + " may slip off an edge: " + way.ref.slide_note +
                  ", past the corner onto the next edge (the corner's edges are planned with it)");
    bool written = true;
    int touched = -1;
    std::string by;
    if (request.safety.trials <= 0) {
      result.warnings.push_back(request.source + ": --safety-trials 0: the contact plan is written without flying it");
    } else if (const std::string why = VerifyContactPlan(request, result, &touched, &by); !why.empty()) {
      flight_refusals.Add(by, touched);
      if (request.log) request.log("contacts: " + which + " refused: " + why);
      refused.push_back(which + ": " + why);
      written = false;
      // The same way again, keeping more from the obstacle its flight touched, flown next (unless
      // the more changes nothing of it: the same flights would touch it again).
      if (std::optional<Way> again = ways.Rebuild(way.way, way.more_m, touched))
        if (!SameReference(again->ref, way.ref))
          queue.insert(queue.begin() + static_cast<long>(q) + 1, std::move(*again));
    } else if (result.plan.safety.completion_rate < kContactCompletion) {
      if (request.log)
        request.log("contacts: " + which + " kept clear in every flight but completed " +
                    internal::FormatNumber(100.0 * result.plan.safety.completion_rate) + " %: the others tried first");
      if (!most_complete || result.plan.safety.completion_rate > most_complete->plan.safety.completion_rate)
        most_complete = std::move(result);
      written = false;
    }
    if (written) {
      most_complete = std::move(result);
      break;
    }
    while (q + 1 == queue.size() && !ways.exhausted()) QueueWays(queue, queue.size(), ways.Build(ways.NextBatch()));
  }
  if (most_complete) {  // the way written, or the most complete of those that kept clear
    PlanResult& result = *most_complete;
    result.plan.predicted = Predict(result.plan, request.plant, request.flight, request.prediction_trials, request.seed);
    return std::move(result);
  }
  std::string all;
  for (const std::string& r : refused) all += (all.empty() ? "" : "; ") + r;
  throw Error(ErrorKind::kNoPlan, request.source + ": no way round the obstacles passed its safety flights (" +
                                      std::to_string(ways.planned()) + " planned of " + std::to_string(kContactWays) +
                                      " tried" + RefusalSummary(ways, flight_refusals, request) + "): " + all);
}

}  // namespace tetherplan::planner
