// The plan `tetherplan plan` writes and `tetherplan simulate` reads (the contract's format).
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "tetherplan/control/waypoint.hpp"
#include "tetherplan/model/polyline.hpp"
#include "tetherplan/planner/scene.hpp"
#include "tetherplan/planner/spacing.hpp"

namespace tetherplan::planner {

struct SolverSummary {
  std::string status = "not_run";  // e.g. Solve_Succeeded; "not_run" for uniform spacing
  int iterations = 0;
  double objective = 0.0;  // the prediction model's J at the solution (optimized spacing)
  // Always 0 in a file: plans are byte-stable, so wall time goes to stderr (plan --verbose).
  double time_s = 0.0;
  std::string message;  // fallbacks and warnings, empty otherwise
};

struct Prediction {
  double cross_track_error_m = 0.0;
  double angular_difference_deg = 0.0;
  double objective = 0.0;
  int trials = 0;  // simulated trials behind the prediction
  double completion_rate = 1.0;
  // Optimized plans: the trials were flown over a band of plants; the spread of the plants' means.
  bool has_band = false;
  int band_plants = 0;
  double band_fraction = 0.0;
  double objective_min = 0.0, objective_max = 0.0, completion_min = 0.0;
  // Optimized plans: what the calibrated prediction model expected.
  bool has_model = false;
  double model_cross_track_error_m = 0.0, model_angular_difference_deg = 0.0, model_objective = 0.0;
  // Optimized plans: the kept plan against the runner-up of the verification, on the same flights
  // (common random numbers): the mean of the per-trial differences of J (kept minus runner-up,
  // negative when the kept plan flew better) and its standard error.
  bool has_paired = false;
  std::string paired_against;
  double paired_difference = 0.0, paired_standard_error = 0.0;
  int paired_trials = 0;
};

// Optimized plans: what was chosen for each leg of the reference (corner to corner).
struct LegRecord {
  int segments = 1;
  double speed_mps = 0.3;
  double acceptance_radius_m = 0.4;
  control::Primitive mode = control::Primitive::kVelocity;
  bool guarded = true;  // false: flown through the apex without the composite's guard
  double predicted_cross_track_error_m = 0.0, predicted_angular_difference_deg = 0.0;
};

// One leg of the input replaced by a planned detour.
struct DetourRecord {
  int leg = 0;         // 1-based: the leg from input waypoint `leg` to `leg + 1`
  std::string reason;  // the limit the straight leg broke
  std::string planner;
  int points = 0;       // points of the detour, its ends included
  double time_s = 0.0;  // wall time; reported on stderr, never written (plans are byte-stable)
};

// What the safety verification (safety_verification.hpp) flew before the plan was written.  Clearances are
// +infinity where there is nothing to clear (no obstacles), written as null.
struct ClearanceQuantiles {
  static constexpr double kNone = std::numeric_limits<double>::infinity();
  // Over the verification flights, of each flight's least clearance: the least, and the 1 %, 5 %
  // and 50 % quantiles.
  double min = kNone, q01 = kNone, q05 = kNone, q50 = kNone;
};
// Per leg of the input (corner to corner; a detour belongs to the leg it replaced).
struct LegSafety {
  int leg = 0;             // 1-based, as in `detours`
  double margin_m = 0.0;   // what the obstacles were grown by when this leg was planned
  // The flights' greatest lateral deviation from the reference on this leg: extrapolated
  // into its upper tail to tail_probability (the margin they call for), and the
  // largest seen.
  double deviation_m = 0.0, deviation_max_m = 0.0;
  double uav_clearance_min_m = ClearanceQuantiles::kNone, tether_clearance_min_m = ClearanceQuantiles::kNone;
  int collisions = 0;  // flights whose first contact was on this leg
  // The flights' least clearance (UAV or tether) on this leg more than 1 m from its corners,
  // extrapolated into its lower tail.
  double clearance_low_m = ClearanceQuantiles::kNone;
};
// Per corner of the input (the user's waypoints, which the plan cannot move): the flights' least
// clearance (UAV or tether) within 1 m of it, the least seen and its lower tail.
struct CornerSafety {
  int corner = 0;  // 1-based, the input's waypoint
  double clearance_min_m = ClearanceQuantiles::kNone, clearance_low_m = ClearanceQuantiles::kNone;
};
struct SafetyRecord {
  bool has = false;
  int trials = 0;  // flights simulated (0: not verified, --safety-trials 0)
  int plants = 0;  // the band of plants they were spread over
  double band_fraction = 0.0;
  double tail_probability = 0.0;  // how far into their tails deviation_m and clearance_low_m are read
  int rounds = 0;                   // plans made and verified before this one passed
  int collisions = 0;               // in this plan's verification: 0 for every plan written
  double completion_rate = 1.0;
  std::vector<LegSafety> legs;
  std::vector<CornerSafety> corners;
  ClearanceQuantiles uav, tether, height;  // height: y - min_height
};

enum class PlanningMode {
  kAuto,  // keep valid legs, replace invalid ones by an OMPL detour
  kOff,   // the input as it is; only the waypoints' own limits are checked
};
const char* ToString(PlanningMode m);  // "auto", "off"
// "auto" or "off"; false (and *out unchanged) for anything else.
bool ParsePlanningMode(const char* text, PlanningMode* out);

struct Plan {
  control::ControllerKind controller = control::ControllerKind::kComposite;
  model::Polyline reference;  // what the flight is measured against
  control::WaypointList waypoints;
  SpacingSpec spacing;
  // Optimized plans: the plan the verification kept, "optimized" or a uniform one ("uniform:0.5").
  std::string selected;
  std::vector<LegRecord> legs;  // optimized plans whose selection is "optimized"
  double smoothness_weight_m_per_deg = 0.01;
  Prediction predicted;
  SolverSummary solver;
  PlanningMode planning = PlanningMode::kOff;
  std::vector<DetourRecord> detours;
  std::uint64_t seed = 0;
  // The scene the plan was made in (limits, cone, obstacles): `simulate` judges flights against it.
  bool has_scene = false;
  Scene scene;
  SafetyRecord safety;
};

// Byte-stable JSON (fixed key order, shortest round-trip numbers).
std::string PlanToJson(const Plan& plan);
// Throws Error(kMalformedInput) naming the key.
Plan ParsePlanJson(const std::string& text, const std::string& source);

}  // namespace tetherplan::planner
