// A plan for ground stations and autopilots: QGroundControl's .plan, the QGC WPL 110 text
// format that ArduPilot's and PX4's tools load, GeoJSON and a flat CSV (docs/export.md).
//
// A MAVLink mission has a waypoint's position, its acceptance radius (NAV_WAYPOINT's param 2)
// and a speed (DO_CHANGE_SPEED before the waypoints it applies to); it has no place for the
// tether-coordinate primitive that flies each waypoint (position or velocity control), so each
// waypoint item says so in a comment (the .plan's "comment" key; GeoJSON and CSV carry the mode).
#pragma once

#include <string>
#include <vector>

#include "tetherplan/mission/reel_site.hpp"
#include "tetherplan/planner/plan.hpp"

namespace tetherplan::mission {

enum class ExportFormat { kQgc, kMavlinkCsv, kGeoJson, kCsv };
const char* ToString(ExportFormat f);  // "qgc", "mavlink-csv", "geojson", "csv"
bool ParseExportFormat(const std::string& text, ExportFormat* out);

struct ExportOptions {
  ReelSite site;
  // The inclusion geofence round the reel (.plan): the tether's maximum length.
  double fence_radius_m = 45.0;
  int firmware_type = 12;  // MAV_AUTOPILOT: 12 PX4, 3 ArduPilot
  int vehicle_type = 2;    // MAV_TYPE_QUADROTOR

  std::string Validate() const;
};

// The plan's waypoints in `format`.  Throws Error(kUsage) for invalid options.
std::string ExportPlan(const planner::Plan& plan, const ExportOptions& options, ExportFormat format);

// One waypoint as a mission file carries it: where, the acceptance radius, and the speed in
// force when it is flown to (NaN when the file sets none).
struct MissionWaypoint {
  Geodetic position;
  double acceptance_radius_m = 0.0;
  double speed_mps = 0.0;
};
struct Mission {
  Geodetic home;  // the reel
  std::vector<MissionWaypoint> waypoints;
};

// Reading the files back (the round-trip tests, and tools that take a mission back into the reel
// frame).  Throws Error(kMalformedInput) naming the file, line or key.
Mission ReadQgcPlan(const std::string& text, const std::string& source);
Mission ReadMavlinkCsv(const std::string& text, const std::string& source);

}  // namespace tetherplan::mission
