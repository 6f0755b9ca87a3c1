// The plan `tetherplan plan` writes and `tetherplan simulate` reads (the contract's format).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tetherplan/control/waypoint.hpp"
#include "tetherplan/model/polyline.hpp"
#include "tetherplan/planner/spacing.hpp"

namespace tetherplan::planner {

struct SolverSummary {
  std::string status = "not_run";  // e.g. Solve_Succeeded; "not_run" for uniform spacing
  int iterations = 0;
  double time_s = 0.0;
  std::string message;  // fallbacks and warnings, empty otherwise
};

struct Prediction {
  double cross_track_error_m = 0.0;
  double angular_difference_deg = 0.0;
  double objective = 0.0;
  int trials = 0;  // simulated trials behind the prediction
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
  double smoothness_weight_m_per_deg = 0.01;
  Prediction predicted;
  SolverSummary solver;
  std::string planning = "off";  // "auto" or "off"
  std::vector<DetourRecord> detours;
  std::uint64_t seed = 0;
};

// Byte-stable JSON (fixed key order, shortest round-trip numbers).
std::string PlanToJson(const Plan& plan);
// Throws Error(kMalformedInput) naming the key.
Plan ParsePlanJson(const std::string& text, const std::string& source);

}  // namespace tetherplan::planner
