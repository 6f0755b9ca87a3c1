#include "tetherplan/planner/safety_verification.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "tetherplan/model/random.hpp"
#include "tetherplan/planner/flight_batch.hpp"
#include "tetherplan/planner/flight_judgement.hpp"

namespace tetherplan::planner {

namespace {

// Seeds of the safety flights: a stream of their own, apart from the optimiser's calibration and
// verification and from `simulate`'s trials.
constexpr std::uint64_t kSafetyStream = 0x73616600;  // "saf"

// Room left between a leg's end and the grown obstacles: more than the motion checks' conservative
// tether sweep (kTetherSweepResolutionM) and contact tolerance, so that motions can leave the end.
constexpr double kEndSlackM = 0.05;

// The distance from p to the segment [a, b].
double SegmentPointDistance(const Vec3& a, const Vec3& b, const Vec3& p) {
  const Vec3 d = b - a;
  const double dd = d.squaredNorm();
  const double t = dd > 0.0 ? std::clamp((p - a).dot(d) / dd, 0.0, 1.0) : 0.0;
  return (a + t * d - p).norm();
}

// A user corner's neighbourhood: where flights arrive at it (the acceptance radius, 0.4 m, plus
// the localisation drift, up to about 0.6 m after a long detour) and leave it.
constexpr double kCornerRegionM = 1.0;

struct TrialSafety {
  bool completed = false, collided = false;
  int contact_leg = -1;
  std::string collision;
  std::vector<double> deviation, uav, tether;  // per input leg, every sample
  std::vector<double> body;                    // per input leg, least clearance away from its corners
  std::vector<double> corner;                  // per corner, least clearance near it
  SampleClearance least;                       // over the flight
  double height_min = FlightSafety::kNone;
};

}  // namespace

double TailExtrapolation(std::vector<double> values, double probability, bool upper, double slope_bound) {
  if (values.empty()) return std::numeric_limits<double>::infinity();
  if (upper)
    for (double& v : values) v = -v;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  // The outer tenth of the sample (at least 5 points) against the logarithm of its plotting
  // position (i - 1/2) / n, a least-squares line, read at ln(probability): an exponential tail.
  // A flight's least clearance is the extreme of a drifting process, and its tail is heavier than
  // a normal's: on issue 9's box a normal-plot line through the lowest 20 of 200 flights read
  // +0.25 m at 4 sd where flights in the judging plants reached -0.07 m about once in 1000.
  const std::size_t m = std::min(n, std::max<std::size_t>(5, n / 10));
  double out = values.front();
  if (m >= 2) {
    double sx = 0.0, sv = 0.0, sxx = 0.0, sxv = 0.0;
    for (std::size_t i = 0; i < m; ++i) {
      const double x = std::log((static_cast<double>(i) + 0.5) / static_cast<double>(n));
      sx += x;
      sv += values[i];
      sxx += x * x;
      sxv += x * values[i];
    }
    const double md = static_cast<double>(m);
    const double denominator = md * sxx - sx * sx;
    if (denominator > 0.0) {
      const double slope = std::max(0.0, (md * sxv - sx * sv) / denominator);
      const double intercept = (sv - slope * sx) / md;
      // Read with the slope's one-sided 95 % upper bound, not the fitted slope: m points of an
      // exponential tail estimate its scale to about 1/sqrt(m), and the reading is four decades
      // beyond the sample.  With the fitted slope, a slot plan read +0.045 m at one flight in
      // 33 333 and touched the wall once in 1000 flights of a plant with drift +30 %.
      const double bounded = slope * (1.0 + slope_bound / std::sqrt(md));
      const double pivot = std::log(md / (2.0 * static_cast<double>(n)));  // the fitted points' middle
      out = std::min(values.front(), intercept + slope * pivot + bounded * (std::log(probability) - pivot));
    }
  }
  return upper ? -out : out;
}

ClearanceQuantiles QuantilesOf(const std::vector<double>& v) {
  ClearanceQuantiles q;
  q.min = Quantile(v, 0.0);
  q.q01 = Quantile(v, 0.01);
  q.q05 = Quantile(v, 0.05);
  q.q50 = Quantile(v, 0.5);
  return q;
}

std::string SafetyOptions::Validate() const {
  std::ostringstream os;
  if (!(trials >= 0 && trials <= 100000))
    os << "--safety-trials " << trials << " must be within [0, 100000]";
  else if (!(probe_trials >= 1 && probe_trials <= 100000))
    os << "safety probe_trials " << probe_trials << " must be within [1, 100000]";
  else if (!(std::isfinite(tail_probability) && tail_probability >= 1e-9 && tail_probability <= 0.5))
    os << "safety tail_probability " << tail_probability << " must be within [1e-9, 0.5]";
  else if (!(std::isfinite(growth_m) && growth_m > 0.0 && growth_m <= 10.0))
    os << "safety growth_m " << growth_m << " must be within (0, 10]";
  else if (!(std::isfinite(max_margin_m) && max_margin_m >= 0.0 && max_margin_m <= 50.0))
    os << "safety max_margin_m " << max_margin_m << " must be within [0, 50]";
  else if (!(max_rounds >= 1 && max_rounds <= 50))
    os << "safety max_rounds " << max_rounds << " must be within [1, 50]";
  else if (!(resolve_factor >= 1 && resolve_factor <= 100))
    os << "safety resolve_factor " << resolve_factor << " must be within [1, 100]";
  return os.str();
}

double Quantile(std::vector<double> values, double q) {
  if (values.empty()) return std::numeric_limits<double>::infinity();
  std::sort(values.begin(), values.end());
  const double at = std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(at));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  if (!std::isfinite(values[lo]) || !std::isfinite(values[hi])) return values[lo];
  return values[lo] + (at - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

double CornerMargin(const Scene& scene, const Vec3& end, double margin_m) {
  auto valid = [&](double m) {
    Scene s = scene;
    s.tracking = TrackingMargin{};
    s.tracking.margin_m = m + kEndSlackM;
    s.tracking.reel_holder = scene.tracking.reel_holder;
    s.tracking.ground_y_m = scene.tracking.ground_y_m;
    return !CheckPoint(s, end, true);
  };
  if (valid(margin_m)) return margin_m;
  double lo = 0.0, hi = margin_m;
  for (int k = 0; k < 20; ++k) {
    const double mid = 0.5 * (lo + hi);
    (valid(mid) ? lo : hi) = mid;
  }
  return lo;
}

Scene InflateScene(const Scene& scene, double margin_m, const Vec3& a, const Vec3& b) {
  Scene out = scene;
  out.tracking = TrackingMargin{};
  out.tracking.reel_holder = scene.tracking.reel_holder;
  out.tracking.ground_y_m = scene.tracking.ground_y_m;
  out.tracking.more_m = scene.tracking.more_m;
  if (!(margin_m > 0.0)) return out;
  out.tracking.margin_m = margin_m;
  out.tracking.reliefs = {{a, CornerMargin(scene, a, margin_m)}, {b, CornerMargin(scene, b, margin_m)}};
  return out;
}

namespace {

// Each waypoint's reference segment: a sample flying to waypoint k lies along the reference
// between waypoints k - 1 and k, so only those segments (and one either side) are searched for
// its nearest point — linear in the samples, not in samples x segments, and never nearer than
// the true nearest point (a deviation can only come out larger).
std::vector<std::size_t> SegmentOfWaypoints(const control::WaypointList& waypoints, const model::Polyline& reference) {
  const std::size_t segments = reference.size() - 1;
  std::vector<std::size_t> segment_of(waypoints.size(), 0);
  // Waypoints come in order along the reference: each is searched from its predecessor's segment
  // on (a closed path's last corner is its first one, and belongs to the last segment).
  for (std::size_t k = 0; k < waypoints.size(); ++k) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t j = k > 0 ? segment_of[k - 1] : 0; j < segments; ++j) {
      const double d = SegmentPointDistance(reference[j], reference[j + 1], waypoints[k].position);
      if (d < best - 1e-9) {
        best = d;
        segment_of[k] = j;
      }
    }
  }
  return segment_of;
}

// One safety flight's samples, each by the leg of its nearest reference segment near its waypoint
// and, within kCornerRegionM of a corner, by that corner; up to its first contact.
TrialSafety JudgeSafetyFlight(const control::FlightRecord& record, int t, std::size_t plant,
                            const control::WaypointList& waypoints, const model::Polyline& reference,
                            const std::vector<std::size_t>& segment_of, const std::vector<int>& leg_of_segment,
                            int legs, const Scene& scene, const std::vector<Vec3>& corners) {
  const std::size_t segments = reference.size() - 1;
  TrialSafety r;
  r.deviation.assign(static_cast<std::size_t>(legs), 0.0);
  r.uav.assign(static_cast<std::size_t>(legs), FlightSafety::kNone);
  r.tether.assign(static_cast<std::size_t>(legs), FlightSafety::kNone);
  r.body.assign(static_cast<std::size_t>(legs), FlightSafety::kNone);
  r.corner.assign(static_cast<std::size_t>(legs) + 1, FlightSafety::kNone);
  ClearanceBounds bounds;
  for (const control::FlightSample& sample : record.samples) {
    const Vec3& p = sample.position;
    // The sample's leg: that of the nearest reference segment near its waypoint.
    double best = std::numeric_limits<double>::infinity();
    std::size_t segment = 0;
    const std::size_t to = std::min<std::size_t>(static_cast<std::size_t>(std::max(sample.waypoint, 0)),
                                                 waypoints.empty() ? 0 : waypoints.size() - 1);
    const std::size_t lo_wp = to > 0 ? to - 1 : 0;
    const std::size_t first = waypoints.empty() ? 0 : segment_of[lo_wp] > 0 ? segment_of[lo_wp] - 1 : 0;
    const std::size_t last = waypoints.empty() ? segments - 1 : std::min(segments - 1, segment_of[to] + 1);
    for (std::size_t k = std::min(first, last); k <= last; ++k) {
      const double d = SegmentPointDistance(reference[k], reference[k + 1], p);
      if (d < best) {
        best = d;
        segment = k;
      }
    }
    const int leg = std::clamp(segment < leg_of_segment.size() ? leg_of_segment[segment] : 0, 0, legs - 1);
    r.deviation[leg] = std::max(r.deviation[leg], best);
    r.height_min = std::min(r.height_min, p.y() - scene.min_height_m);
    // Near one of its leg's corners the sample counts for the corner, else for the leg's body:
    // the flight starts at the first corner, so every flight's least clearance there is that
    // corner's own, and pooled with the leg it would hide the tail of the other end (on a
    // tether-only box, arrivals 0.7 m off the end corner after a long detour).
    const double to_start = (p - corners[static_cast<std::size_t>(leg)]).norm();
    const double to_end = (p - corners[static_cast<std::size_t>(leg) + 1]).norm();
    double& region = std::min(to_start, to_end) < kCornerRegionM
                         ? r.corner[static_cast<std::size_t>(leg) + (to_end < to_start ? 1 : 0)]
                         : r.body[leg];
    // Every sample against the ground (a contact ends the flight), the obstacles where there are
    // any: each measured where it could lower the leg's, the region's or the flight's least
    // (r.least is at most the leg's) or be a contact (ClearanceBounds), the same bits as every one.
    SampleClearance below;
    below.uav_m = std::max(r.uav[leg], region);
    below.tether_m = std::max(r.tether[leg], region);
    const SampleClearance c = bounds.At(scene, p, Vec3::Zero(), -1, below);
    r.uav[leg] = std::min(r.uav[leg], c.uav_m);
    r.tether[leg] = std::min(r.tether[leg], c.tether_m);
    r.least.KeepLeast(c);
    region = std::min(region, std::min(c.uav_m, c.tether_m));
    if (c.contact()) {
      // The flight ends at its first contact (EndAtCollision): nothing after it counts.
      std::ostringstream os;
      os.precision(3);
      os << std::fixed << "trial " << t << " (plant " << plant << "): " << c.ContactBy() << " touched "
         << ObstacleName(c.ContactObstacle()) << " at " << sample.t_s << " s, on leg " << leg + 1;
      r.collided = true;
      r.contact_leg = leg;
      r.collision = os.str();
      break;
    }
  }
  r.completed = record.completed() && !r.collided;
  return r;
}

// The flights' per-leg and per-corner figures, their tails read at `tail_probability`.
void Tally(const std::vector<TrialSafety>& results, int legs, const Scene& scene, double tail_probability,
           SafetyFlights& out) {
  std::vector<double> uav, tether, height;
  std::vector<std::vector<double>> deviation(static_cast<std::size_t>(legs)), clearance(static_cast<std::size_t>(legs)),
      corner(static_cast<std::size_t>(legs) + 1);
  SampleClearance least;  // over all flights
  for (const TrialSafety& r : results) {
    out.completed += r.completed ? 1 : 0;
    if (r.collided) {
      ++out.collisions;
      ++out.leg_collisions[static_cast<std::size_t>(r.contact_leg)];
      if (out.first_collision.empty()) out.first_collision = r.collision;
    }
    for (std::size_t c = 0; c < corner.size(); ++c) {
      if (std::isfinite(r.corner[c])) corner[c].push_back(r.corner[c]);
      out.corner_clearance_min_m[c] = std::min(out.corner_clearance_min_m[c], r.corner[c]);
    }
    for (int l = 0; l < legs; ++l) {
      deviation[l].push_back(r.deviation[l]);
      if (std::isfinite(r.body[l])) clearance[l].push_back(r.body[l]);
      out.leg_uav_clearance_m[l] = std::min(out.leg_uav_clearance_m[l], r.uav[l]);
      out.leg_tether_clearance_m[l] = std::min(out.leg_tether_clearance_m[l], r.tether[l]);
    }
    uav.push_back(r.least.uav_m);
    tether.push_back(r.least.tether_m);
    height.push_back(r.height_min);
    least.KeepLeast(r.least);
  }
  for (int l = 0; l < legs; ++l) {
    // The margin is a first guess that the verification judges: read as fitted (a bounded
    // slope would detour every leg further than its flights call for).
    out.leg_deviation_m[l] = TailExtrapolation(deviation[l], tail_probability, true, 0.0);
    out.leg_deviation_max_m[l] =
        deviation[l].empty() ? 0.0 : *std::max_element(deviation[l].begin(), deviation[l].end());
    if (clearance[l].empty()) continue;
    out.leg_clearance_low_m[l] = TailExtrapolation(clearance[l], tail_probability, false);
    out.least_fitted_m = std::min(out.least_fitted_m, TailExtrapolation(clearance[l], tail_probability, false, 0.0));
  }
  for (std::size_t c = 0; c < corner.size(); ++c) {
    if (corner[c].empty()) continue;
    out.corner_clearance_low_m[c] = TailExtrapolation(corner[c], tail_probability, false);
    out.least_fitted_m = std::min(out.least_fitted_m, TailExtrapolation(corner[c], tail_probability, false, 0.0));
  }
  if (!scene.obstacles.empty()) {
    out.uav = QuantilesOf(uav);
    out.tether = QuantilesOf(tether);
    const bool by_uav = least.uav_m <= least.tether_m;
    out.closest_obstacle = by_uav ? least.uav_obstacle : least.tether_obstacle;
    out.closest_by = by_uav ? "uav" : "tether";
  }
  out.height = QuantilesOf(height);
}

}  // namespace

SafetyFlights FlySafety(const control::WaypointList& waypoints, const model::Polyline& reference,
                        const std::vector<int>& leg_of_segment, int legs, const Scene& scene,
                        const std::vector<model::PlantParams>& band, const model::PlantParams& told,
                        const control::FlightOptions& flight, int trials, double tail_probability,
                        std::uint64_t seed) {
  SafetyFlights out;
  out.trials = trials;
  out.leg_deviation_m.assign(static_cast<std::size_t>(legs), 0.0);
  out.leg_deviation_max_m.assign(static_cast<std::size_t>(legs), 0.0);
  out.leg_uav_clearance_m.assign(static_cast<std::size_t>(legs), FlightSafety::kNone);
  out.leg_tether_clearance_m.assign(static_cast<std::size_t>(legs), FlightSafety::kNone);
  out.leg_collisions.assign(static_cast<std::size_t>(legs), 0);
  out.leg_clearance_low_m.assign(static_cast<std::size_t>(legs), FlightSafety::kNone);
  out.corner_clearance_min_m.assign(static_cast<std::size_t>(legs) + 1, FlightSafety::kNone);
  out.corner_clearance_low_m.assign(static_cast<std::size_t>(legs) + 1, FlightSafety::kNone);
  if (trials <= 0 || band.empty() || reference.size() < 2) return out;
  // The corners: the reference's first point and the end of each leg's last segment.
  out.corners.assign(static_cast<std::size_t>(legs) + 1, reference.front());
  for (std::size_t k = 0; k < leg_of_segment.size() && k + 1 < reference.size(); ++k) {
    const int l = std::clamp(leg_of_segment[k], 0, legs - 1);
    out.corners[static_cast<std::size_t>(l) + 1] = reference[k + 1];
  }

  const std::vector<std::size_t> segment_of = SegmentOfWaypoints(waypoints, reference);
  std::vector<TrialSafety> results(static_cast<std::size_t>(trials));
  FlightBatch batch;
  batch.plans.push_back({&waypoints, flight.executor.controller});
  batch.plants = band;
  batch.told = told;
  batch.options = flight;
  batch.flights = TrialsOverBand(0, static_cast<int>(band.size()), trials, seed, kSafetyStream);
  // Each sample judged here rather than by AssessFlight: by leg and corner, for the margins.
  batch.observe = [&](int t, const FlownFlight& flown) {
    results[static_cast<std::size_t>(t)] =
        JudgeSafetyFlight(flown.record, t, static_cast<std::size_t>(t) % band.size(), waypoints, reference,
                          segment_of, leg_of_segment, legs, scene, out.corners);
  };
  FlyBatch(batch);
  Tally(results, legs, scene, tail_probability, out);
  return out;
}

}  // namespace tetherplan::planner
