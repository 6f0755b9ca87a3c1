// The plan's safety verification (MakePlan's stage 3: VerifySafety in planner.hpp runs the loop
// below; this header has its flights and their reading).  Judging one flight against its scene
// is flight_judgement.hpp.
//
// Safe flights, not only safe plans.  A plan whose waypoints and legs keep uav_radius from every
// obstacle still hits things in flight: the primitives' tracking error is 0.1-0.5 m (the paper's
// Fig. 8 and 11) and the localisation error is of the order of the 0.4 m acceptance radius.  So
// `plan` (MakePlan) plans each leg of the input against obstacles grown by a tracking margin taken
// from simulated flights of this controller, density and plant band, and flies every finished plan
// before writing it:
//
//   1. probe: the plan made with no margin is flown `probe_trials` times over the band; each leg's
//      margin is the flights' greatest lateral deviation from the reference on that leg,
//      extrapolated into its upper tail to `tail_probability` (TailExtrapolation, an exponential
//      tail) — the deviation about one flight in 3*10^4 exceeds, not the largest of a few dozen
//      flights (only when the scene has obstacles: elsewhere a margin has nothing to
//      keep off);
//   2. plan with those margins (InflateScene per leg: detours around the grown obstacles, straight
//      legs that come within the margin detoured too) and verify: `trials` flights over the band
//      and its stressed corner (model::StressedCorner), judged on the ground truth against the
//      real scene (AssessFlight);
//   3. any collision, or a leg (or a corner) whose flights' least clearance, extrapolated the same
//      way into its lower tail but with the slope's 95 % upper bound, is below zero (a collision waiting for more flights; when it is below zero only at
//      the bound, resolve_factor times the flights decide): those legs
//      get a larger margin (by growth_m at least, to the new flights' deviation at least), and the
//      plan is made again, up to max_rounds plans; if none passes, Error(kNoPlan), exit 4, naming
//      the obstacle and the best clearance reached.  The corners are judged apart from the legs'
//      bodies (1 m round each): every flight starts at the first corner, with that corner's own
//      clearance, which would otherwise hide the tail of everything else on the leg.
//
// docs/safety.md has the design and the measurements.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "tetherplan/control/flight.hpp"
#include "tetherplan/model/plant_params.hpp"
#include "tetherplan/planner/plan.hpp"
#include "tetherplan/planner/scene.hpp"

namespace tetherplan::planner {

struct SafetyOptions {
  int trials = 200;               // `plan --safety-trials N`; 0 writes an unverified plan, with a warning
  int probe_trials = 48;          // flights of the no-margin plan that give the first margins
  // How far into their tails the margins and clearances are read: the per-flight probability.
  double tail_probability = 3e-5;
  double growth_m = 0.1;          // a leg whose flights touched an obstacle: its margin grows by at least this
  double max_margin_m = 2.0;
  int max_rounds = 6;  // plans made and verified (the probe's plan is the first)
  // A plan whose tails pass with their fitted slope and fail with its upper bound is flown again,
  // this many times `trials` (the same flights and more), and judged on all of them.
  int resolve_factor = 5;

  // Empty when valid, else the field, its value and its limit.
  std::string Validate() const;
};

// `scene` with the tracking margin `margin_m` for the leg a -> b (scene.hpp, TrackingMargin): the
// UAV kept uav_radius + margin from every obstacle and its tether the margin, scaled along it.
// Near the leg's own ends the margin is relieved to what keeps each end valid (with 5 cm to spare)
// plus the distance from it: the user's corners stay plannable, and the flights judge what that
// costs.
Scene InflateScene(const Scene& scene, double margin_m, const Vec3& a, const Vec3& b);

// The largest tracking margin, up to `up_to_m`, that a point (a corner of the input) keeps every
// limit of `scene` with, 5 cm to spare (bisection to 1/2^20 of up_to_m).
double CornerMargin(const Scene& scene, const Vec3& corner, double up_to_m);

// What a batch of flights of one plan measured, per leg of the input and over all flights.
struct SafetyFlights {
  int trials = 0, completed = 0, collisions = 0;
  // Per leg of the input, of the per-flight greatest lateral deviation (distance of the ground
  // truth from the reference, a sample belonging to the leg of its nearest reference segment):
  // its upper tail at tail_probability (the margin the flights call for) and the largest; the
  // least clearances, and the flights whose first contact was on it.
  std::vector<double> leg_deviation_m, leg_deviation_max_m, leg_uav_clearance_m, leg_tether_clearance_m;
  // Per leg, of the per-flight least clearance (UAV or tether, whichever is less) away from its
  // corners (more than 1 m from both): its lower tail at tail_probability, the clearance about
  // one flight in 3*10^4 falls below.  A leg with this below zero fails the verification as a
  // collision does (+inf: no obstacles, or no sample away from the corners).
  std::vector<double> leg_clearance_low_m;
  // The least of the legs' and corners' clearance tails read with the fitted slope itself
  // (slope_bound 0): above zero while a bounded reading is below it, the flights cannot tell, and
  // the verification flies resolve_factor times as many before it decides.
  double least_fitted_m = std::numeric_limits<double>::infinity();
  // Per corner of the input (legs + 1; the reference's first point and each leg's end): the
  // per-flight least clearance within 1 m of it, the least and its lower tail.  A corner's tail
  // below zero fails the legs that meet there: the corner itself is the user's and cannot move,
  // but the way the plan arrives at it can.
  std::vector<Vec3> corners;
  std::vector<double> corner_clearance_min_m, corner_clearance_low_m;
  std::vector<int> leg_collisions;
  ClearanceQuantiles uav, tether, height;
  // The first collision (lowest trial) and the obstacle the flights came closest to.
  std::string first_collision;  // "trial 17 (plant 1): uav touched obstacles[0] at 9.908 s"
  int closest_obstacle = -1;
  std::string closest_by;  // "uav" or "tether"
};

// Flies `waypoints` `trials` times, flight t in band[t % band.size()] with a seed derived from
// `seed` and t, and judges each on the ground truth against `scene`.  `leg_of_segment[k]` is the
// 0-based input leg of reference segment k; `legs` the number of input legs.  Deterministic.
SafetyFlights FlySafety(const control::WaypointList& waypoints, const model::Polyline& reference,
                        const std::vector<int>& leg_of_segment, int legs, const Scene& scene,
                        const std::vector<model::PlantParams>& band, const model::PlantParams& told,
                        const control::FlightOptions& flight, int trials, double tail_probability,
                        std::uint64_t seed);

// The standard normal's one-sided 95 % point: how far the tail's slope is read beyond its fit.
constexpr double kTailSlopeBound = 1.645;

// The value that a fraction `probability` of draws falls below (upper: exceeds), extrapolated from
// the sample's outer tenth (m points, at least 5) as an exponential tail (the value linear in the
// log of the plotting position), with the slope raised by `slope_bound` / sqrt(m) of itself beyond
// the fitted points (its one-sided upper confidence bound; 0 reads the fit itself), and never less
// extreme than the sample's own extreme.  +inf if empty.
double TailExtrapolation(std::vector<double> values, double probability, bool upper,
                         double slope_bound = kTailSlopeBound);

// The q-quantile (linear interpolation between order statistics) of `values`; +inf if empty.
double Quantile(std::vector<double> values, double q);
// The least, 1 %, 5 % and 50 % quantiles of a set of flights' clearances.
ClearanceQuantiles QuantilesOf(const std::vector<double>& values);

}  // namespace tetherplan::planner
