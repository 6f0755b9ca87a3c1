#include "tetherplan/planner/reference.hpp"

#include <algorithm>
#include <sstream>

#include "tetherplan/model/error.hpp"
#include "tetherplan/model/random.hpp"
#include "tetherplan/planner/motion_validity.hpp"
#include "tetherplan/planner/safety_verification.hpp"

namespace tetherplan::planner {

namespace {
constexpr std::uint64_t kDetourStream = 0x64657400;  // "det"

// Leg `leg_number` (1-based, named `leg`) replaced by its detour: the points, their leg, the record
// and the warning.
void AppendDetour(const ReferenceRequest& request, int leg_number, const std::string& leg, const std::string& reason,
                  const DetourResult& detour, Reference& ref) {
  ref.points.insert(ref.points.end(), detour.path.begin() + 1, detour.path.end());
  ref.leg_of_segment.insert(ref.leg_of_segment.end(), detour.path.size() - 1, leg_number - 1);
  ref.detours.push_back({leg_number, reason, ToString(request.detour.planner), static_cast<int>(detour.path.size()),
                         detour.time_s});
  std::ostringstream os;
  os.precision(3);
  os << request.source << ": " << leg << " is not valid (" << reason << "); replaced by a " << detour.path.size()
     << "-point " << ToString(request.detour.planner) << " detour in " << detour.time_s * 1e3 << " ms";
  ref.warnings.push_back(os.str());
}

}  // namespace

Reference BuildReference(const ReferenceRequest& request, const std::vector<double>& margins,
                         const std::vector<double>& floors) {
  const model::Polyline& corners = request.corners;
  const bool planning = request.planning;
  Reference ref;
  ref.points.push_back(corners.front());
  ref.margins.assign(corners.size() - 1, 0.0);
  for (std::size_t i = 1; i < corners.size(); ++i) {
    const Vec3 &a = corners[i - 1], &b = corners[i];
    double margin = planning ? margins[i - 1] : 0.0;
    Scene scene = margin > 0.0 ? InflateScene(request.scene, margin, a, b) : request.scene;
    const std::optional<Violation> broken = planning ? CheckMotion(scene, a, b) : std::nullopt;
    ref.margins[i - 1] = margin;
    if (!broken) {
      ref.points.push_back(b);
      ref.leg_of_segment.push_back(static_cast<int>(i - 1));
      continue;
    }
    // The reason in the real scene if the leg breaks it; else the margin's.
    const std::optional<Violation> real = margin > 0.0 ? CheckMotion(request.scene, a, b) : broken;
    std::ostringstream reason;
    reason.precision(3);
    if (real)
      reason << real->message;
    else
      reason << "it comes within the tracking margin " << margin << " m of an obstacle: " << broken->message;
    const std::string leg = "the leg from waypoint " + std::to_string(i) + " to " + std::to_string(i + 1);
    // Each attempt's detour seeded from the request's seed, its leg and the attempt: the same
    // request plans the same detours whatever was planned before it in the process.
    DetourOptions detour_options = request.detour;
    detour_options.seed = model::DeriveSeed(request.seed, kDetourStream + 8 * (i - 1));
    DetourResult detour = PlanDetour(scene, a, b, detour_options);
    // A margin that leaves no detour within the time limit is brought halfway to its floor, twice,
    // then to the floor, then dropped: the verification flights judge what the smaller margin
    // costs.  If the smaller margin makes the straight leg valid, it is kept.
    const double floor = i - 1 < floors.size() ? std::clamp(floors[i - 1], 0.0, margin) : 0.0;
    bool straight = false;
    for (int halvings = 0; detour.status != DetourStatus::kFound && margin > 0.0 && !straight; ++halvings) {
      margin = halvings < 2 ? floor + 0.5 * (margin - floor) : halvings == 2 && floor > 0.0 ? floor : 0.0;
      scene = margin > 0.0 ? InflateScene(request.scene, margin, a, b) : request.scene;
      straight = !CheckMotion(scene, a, b);
      detour_options.seed = model::DeriveSeed(request.seed, kDetourStream + 8 * (i - 1) + halvings + 1);
      if (!straight) detour = PlanDetour(scene, a, b, detour_options);
    }
    ref.margins[i - 1] = margin;
    if (straight) {
      ref.points.push_back(b);
      ref.leg_of_segment.push_back(static_cast<int>(i - 1));
      continue;
    }
    if (detour.status != DetourStatus::kFound) {
      std::ostringstream os;
      os.precision(3);
      os << request.source << ": " << leg << " is not valid (" << reason.str() << ") and " << detour.message;
      if (margins[i - 1] > 0.0) os << " (even with its tracking margin of " << margins[i - 1] << " m reduced)";
      throw Error(ErrorKind::kNoPlan, os.str());
    }
    // The detour, re-checked every 1 cm in the grown scene it was planned in.
    if (auto failure = DenseRecheck(scene, detour.path, request.detour.recheck_step_m)) {
      std::ostringstream os;
      os << request.source << ": the detour of " << leg << " fails the dense re-check at " << failure->arc_length_m
         << " m along it: " << failure->violation.message;
      throw Error(ErrorKind::kNoPlan, os.str());
    }
    AppendDetour(request, static_cast<int>(i), leg, reason.str(), detour, ref);
  }
  // The reference that will be written, re-checked every 1 cm in the real scene: a plan that fails
  // is never written.
  if (planning) {
    if (auto failure = DenseRecheck(request.scene, ref.points, request.detour.recheck_step_m)) {
      std::ostringstream os;
      os << request.source << ": the planned reference fails the dense re-check at " << failure->arc_length_m
         << " m along it: " << failure->violation.message;
      throw Error(ErrorKind::kNoPlan, os.str());
    }
  }
  return ref;
}

}  // namespace tetherplan::planner
