// The plan `tetherplan plan` writes and `tetherplan simulate` reads (the contract's format).
#pragma once

#include <cstdint>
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
};

// Optimized plans: what was chosen for each leg of the reference (corner to corner).
struct LegRecord {
  int segments = 1;
  double speed_mps = 0.3;
  double acceptance_radius_m = 0.4;
  control::Primitive mode = control::Primitive::kVelocity;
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
  std::string planning = "off";  // "auto" or "off"
  std::vector<DetourRecord> detours;
  std::uint64_t seed = 0;
  // The scene the plan was made in (limits, cone, obstacles): `simulate` judges flights against it.
  bool has_scene = false;
  Scene scene;
};

// Byte-stable JSON (fixed key order, shortest round-trip numbers).
std::string PlanToJson(const Plan& plan);
// Throws Error(kMalformedInput) naming the key.
Plan ParsePlanJson(const std::string& text, const std::string& source);

}  // namespace tetherplan::planner
