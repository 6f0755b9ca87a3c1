#include "tetherplan/mission/export.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "tetherplan/model/error.hpp"
#include "tetherplan/model/json_document.hpp"
#include "tetherplan/planner/contact_plan.hpp"

namespace tetherplan::mission {

namespace {

using Json = nlohmann::ordered_json;

// MAVLink's numbers (common.xml).
constexpr int kNavWaypoint = 16;      // MAV_CMD_NAV_WAYPOINT
constexpr int kDoChangeSpeed = 178;   // MAV_CMD_DO_CHANGE_SPEED
constexpr int kFrameGlobal = 0;       // MAV_FRAME_GLOBAL: altitude AMSL
constexpr int kFrameMission = 2;      // MAV_FRAME_MISSION: not a position
constexpr int kFrameRelativeAlt = 3;  // MAV_FRAME_GLOBAL_RELATIVE_ALT: altitude above home
constexpr int kAltitudeModeRelative = 1;  // QGroundControl's QGroundControlQmlGlobal::AltitudeModeRelative
constexpr int kSpeedTypeGround = 1;

struct Item {
  bool waypoint = false;     // else a speed change
  Geodetic position;
  double relative_altitude_m = 0.0;
  double acceptance_radius_m = 0.0;
  double speed_mps = 0.0;
  std::string comment;
};

std::string Number(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string out = buf;
  if (out == "-0" || out.find_first_not_of("-0.") == std::string::npos) out = out[0] == '-' ? out.substr(1) : out;
  return out;
}

// The mission as MAVLink items: a speed change before the first waypoint and wherever the speed
// changes, then each waypoint.
std::vector<Item> Items(const planner::Plan& plan, const SiteFrame& frame) {
  std::vector<Item> items;
  double speed = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < plan.waypoints.size(); ++i) {
    const control::Waypoint& w = plan.waypoints[i];
    if (!(w.speed_mps == speed)) {
      Item s;
      s.speed_mps = w.speed_mps;
      items.push_back(s);
      speed = w.speed_mps;
    }
    Item it;
    it.waypoint = true;
    it.position = frame.ToGeodetic(w.position);
    it.relative_altitude_m = it.position.altitude_m - frame.site().altitude_m;
    it.acceptance_radius_m = w.acceptance_radius_m;
    it.speed_mps = w.speed_mps;
    std::ostringstream os;
    os.precision(4);
    os << "tetherplan waypoint " << i + 1 << " of " << plan.waypoints.size() << ": "
       << control::ToString(w.mode) << " control"
       << (w.mode == control::Primitive::kVelocity ? " (the paper's Eq. 8-10)" : " (three PD loops on L, theta, phi)")
       << " at " << w.speed_mps << " m/s; reel frame (" << w.position.x() << ", " << w.position.y() << ", "
       << w.position.z() << ") m. MAVLink has no tether-coordinate primitive: the mode is not carried";
    // A contact plan (issue 22): where this waypoint's planned tether touches obstacle edges.
    if (!w.contacts.empty()) {
      os << ". The tether wraps round " << w.contacts.size() << " obstacle edge" << (w.contacts.size() > 1 ? "s" : "")
         << ", reel side first:";
      for (std::size_t k = 0; k < w.contacts.size(); ++k) {
        const control::TetherContact& c = w.contacts[k];
        const Geodetic g = frame.ToGeodetic(c.at);
        os << (k ? "; edge " : " edge ") << c.edge << " at (" << c.at.x() << ", " << c.at.y() << ", " << c.at.z() << ") m, lat "
           << Number(g.latitude_deg, 8) << " lon " << Number(g.longitude_deg, 8) << ", "
           << Number(g.altitude_m - frame.site().altitude_m, 2) << " m above home";
      }
      os << ". MAVLink has no tether contacts either: they are not carried";
    }
    it.comment = os.str();
    items.push_back(it);
  }
  return items;
}

double MaxSpeed(const planner::Plan& plan) {
  double v = 0.0;
  for (const control::Waypoint& w : plan.waypoints) v = std::max(v, w.speed_mps);
  return v;
}

std::string Qgc(const planner::Plan& plan, const ExportOptions& o, const SiteFrame& frame) {
  Json items = Json::array();
  int id = 1;
  for (const Item& it : Items(plan, frame)) {
    Json j;
    j["type"] = "SimpleItem";
    j["autoContinue"] = true;
    j["doJumpId"] = id++;
    if (it.waypoint) {
      j["command"] = kNavWaypoint;
      j["frame"] = kFrameRelativeAlt;
      // hold, acceptance radius, pass radius, yaw (NaN: unchanged, which QGroundControl writes as null), lat, lon, alt
      j["params"] = Json::array({0.0, it.acceptance_radius_m, 0.0, nullptr, it.position.latitude_deg,
                                 it.position.longitude_deg, it.relative_altitude_m});
      j["AltitudeMode"] = kAltitudeModeRelative;
      j["Altitude"] = it.relative_altitude_m;
      j["AMSLAltAboveTerrain"] = nullptr;
      j["comment"] = it.comment;
    } else {
      j["command"] = kDoChangeSpeed;
      j["frame"] = kFrameMission;
      j["params"] = Json::array({kSpeedTypeGround, it.speed_mps, -1, 0, 0, 0, 0});
    }
    items.push_back(j);
  }
  const ReelSite& s = o.site;
  const double speed = MaxSpeed(plan);
  Json mission;
  mission["version"] = 2;
  mission["firmwareType"] = o.firmware_type;
  mission["vehicleType"] = o.vehicle_type;
  mission["globalPlanAltitudeMode"] = kAltitudeModeRelative;
  mission["cruiseSpeed"] = speed;
  mission["hoverSpeed"] = speed;
  mission["plannedHomePosition"] = Json::array({s.latitude_deg, s.longitude_deg, s.altitude_m});
  mission["items"] = items;
  Json circle;
  circle["circle"] = {{"center", Json::array({s.latitude_deg, s.longitude_deg})}, {"radius", o.fence_radius_m}};
  circle["inclusion"] = true;
  circle["version"] = 1;
  Json doc;
  doc["fileType"] = "Plan";
  doc["version"] = 1;
  doc["groundStation"] = "tetherplan";
  doc["mission"] = mission;
  doc["geoFence"] = {{"version", 2}, {"circles", Json::array({circle})}, {"polygons", Json::array()}};
  // The reel, 0 m above home: where the tether brings the UAV back.
  doc["rallyPoints"] = {{"version", 2}, {"points", Json::array({Json::array({s.latitude_deg, s.longitude_deg, 0.0})})}};
  return doc.dump(4) + "\n";
}

std::string MavlinkCsv(const planner::Plan& plan, const ExportOptions& o, const SiteFrame& frame) {
  std::ostringstream os;
  os << "QGC WPL 110\n";
  // Row 0 is home, absolute altitude.
  auto row = [&](int index, int current, int frame_id, int command, double p1, double p2, double p3, double p4,
                 double x, double y, double z) {
    os << index << '\t' << current << '\t' << frame_id << '\t' << command << '\t' << Number(p1, 6) << '\t'
       << Number(p2, 6) << '\t' << Number(p3, 6) << '\t' << Number(p4, 6) << '\t' << Number(x, 10) << '\t'
       << Number(y, 10) << '\t' << Number(z, 6) << '\t' << 1 << '\n';
  };
  row(0, 1, kFrameGlobal, kNavWaypoint, 0, 0, 0, 0, o.site.latitude_deg, o.site.longitude_deg, o.site.altitude_m);
  int index = 1;
  for (const Item& it : Items(plan, frame)) {
    if (it.waypoint)
      row(index++, 0, kFrameRelativeAlt, kNavWaypoint, 0, it.acceptance_radius_m, 0, 0, it.position.latitude_deg,
          it.position.longitude_deg, it.relative_altitude_m);
    else
      row(index++, 0, kFrameMission, kDoChangeSpeed, kSpeedTypeGround, it.speed_mps, -1, 0, 0, 0, 0);
  }
  return os.str();
}

// A contact plan's tether contacts (issue 22), one feature per obstacle edge it wraps: where the
// contact slides along that edge over the waypoints that hold it (a LineString in waypoint
// order, or a Point where it does not move), with the first and last of those waypoints.
Json ContactFeatures(const planner::Plan& plan, const SiteFrame& frame) {
  std::vector<int> edges;
  for (const control::Waypoint& w : plan.waypoints)
    for (const control::TetherContact& c : w.contacts)
      if (std::find(edges.begin(), edges.end(), c.edge) == edges.end()) edges.push_back(c.edge);
  Json features = Json::array();
  for (int edge : edges) {
    Json coordinates = Json::array();
    std::size_t first = 0, last = 0;
    for (std::size_t i = 0; i < plan.waypoints.size(); ++i)
      for (const control::TetherContact& c : plan.waypoints[i].contacts) {
        if (c.edge != edge) continue;
        const Geodetic g = frame.ToGeodetic(c.at);
        const Json point = Json::array({g.longitude_deg, g.latitude_deg, g.altitude_m});
        if (coordinates.empty()) first = i;
        last = i;
        if (coordinates.empty() || coordinates.back() != point) coordinates.push_back(point);
      }
    Json f;
    f["type"] = "Feature";
    f["geometry"] = coordinates.size() == 1 ? Json{{"type", "Point"}, {"coordinates", coordinates[0]}}
                                            : Json{{"type", "LineString"}, {"coordinates", coordinates}};
    f["properties"] = {{"role", "tether_contact"}, {"edge", edge}, {"first_waypoint", first + 1},
                       {"last_waypoint", last + 1}};
    features.push_back(f);
  }
  return features;
}

std::string GeoJson(const planner::Plan& plan, const ExportOptions& o, const SiteFrame& frame) {
  // RFC 7946: [longitude, latitude, height]; a line that crosses the antimeridian is cut there.
  Json lines = Json::array();
  Json line = Json::array();
  Json points = Json::array();
  const ReelSite& s = o.site;
  Json reel;
  reel["type"] = "Feature";
  reel["geometry"] = {{"type", "Point"}, {"coordinates", Json::array({s.longitude_deg, s.latitude_deg, s.altitude_m})}};
  reel["properties"] = {{"role", "reel"}, {"heading_deg", s.heading_deg}, {"fence_radius_m", o.fence_radius_m}};
  points.push_back(reel);
  Geodetic previous;
  for (std::size_t i = 0; i < plan.waypoints.size(); ++i) {
    const control::Waypoint& w = plan.waypoints[i];
    const Geodetic g = frame.ToGeodetic(w.position);
    if (i > 0 && std::abs(g.longitude_deg - previous.longitude_deg) > 180.0) {
      // Where the segment meets +-180 deg, by linear interpolation (metres apart: exact enough).
      const double east = previous.longitude_deg > 0.0 ? 180.0 : -180.0;
      const double next_lon = g.longitude_deg + (east > 0.0 ? 360.0 : -360.0);
      const double t = (east - previous.longitude_deg) / (next_lon - previous.longitude_deg);
      const double lat = previous.latitude_deg + t * (g.latitude_deg - previous.latitude_deg);
      const double alt = previous.altitude_m + t * (g.altitude_m - previous.altitude_m);
      line.push_back(Json::array({east, lat, alt}));
      lines.push_back(line);
      line = Json::array({Json::array({-east, lat, alt})});
    }
    line.push_back(Json::array({g.longitude_deg, g.latitude_deg, g.altitude_m}));
    previous = g;
    Json p;
    p["type"] = "Feature";
    p["geometry"] = {{"type", "Point"}, {"coordinates", Json::array({g.longitude_deg, g.latitude_deg, g.altitude_m})}};
    p["properties"] = {{"role", "waypoint"},
                       {"index", i + 1},
                       {"mode", control::ToString(w.mode)},
                       {"acceptance_radius_m", w.acceptance_radius_m},
                       {"speed_mps", w.speed_mps},
                       {"x_m", w.position.x()},
                       {"y_m", w.position.y()},
                       {"z_m", w.position.z()}};
    if (!w.contacts.empty()) {
      Json contacts = Json::array();
      for (const control::TetherContact& c : w.contacts)
        contacts.push_back({{"edge", c.edge}, {"x_m", c.at.x()}, {"y_m", c.at.y()}, {"z_m", c.at.z()}});
      p["properties"]["tether_contacts"] = contacts;
    }
    points.push_back(p);
  }
  lines.push_back(line);
  Json path;
  path["type"] = "Feature";
  path["geometry"] = lines.size() == 1 ? Json{{"type", "LineString"}, {"coordinates", lines[0]}}
                                       : Json{{"type", "MultiLineString"}, {"coordinates", lines}};
  path["properties"] = {{"role", "path"}, {"waypoints", plan.waypoints.size()}, {"controller", control::ToString(plan.controller)}};
  Json features = Json::array({path});
  for (const Json& p : points) features.push_back(p);
  for (const Json& c : ContactFeatures(plan, frame)) features.push_back(c);
  Json doc;
  doc["type"] = "FeatureCollection";
  doc["features"] = features;
  return doc.dump(2) + "\n";
}

std::string Csv(const planner::Plan& plan, const SiteFrame& frame) {
  std::ostringstream os;
  // A contact plan's file has one more column: each waypoint's contacts, "edge:x:y:z" in the reel
  // frame, reel side first, separated by ';' (a plan without contacts is written as it always was).
  const bool contacts = planner::HasContacts(plan.waypoints);
  os << "index,x,y,z,lat,lon,alt,mode,acceptance_radius,speed" << (contacts ? ",contacts" : "") << "\n";
  for (std::size_t i = 0; i < plan.waypoints.size(); ++i) {
    const control::Waypoint& w = plan.waypoints[i];
    const Geodetic g = frame.ToGeodetic(w.position);
    os << i + 1 << ',' << Number(w.position.x(), 6) << ',' << Number(w.position.y(), 6) << ','
       << Number(w.position.z(), 6) << ',' << Number(g.latitude_deg, 10) << ',' << Number(g.longitude_deg, 10) << ','
       << Number(g.altitude_m, 6) << ',' << control::ToString(w.mode) << ',' << Number(w.acceptance_radius_m, 6) << ','
       << Number(w.speed_mps, 6);
    if (contacts) {
      os << ',';
      for (std::size_t k = 0; k < w.contacts.size(); ++k)
        os << (k ? ";" : "") << w.contacts[k].edge << ':' << Number(w.contacts[k].at.x(), 6) << ':'
           << Number(w.contacts[k].at.y(), 6) << ':' << Number(w.contacts[k].at.z(), 6);
    }
    os << '\n';
  }
  return os.str();
}

[[noreturn]] void Bad(const std::string& where, const std::string& what) {
  throw Error(ErrorKind::kMalformedInput, where + ": " + what);
}

double Num(const Json& j, const std::string& where) {
  if (!j.is_number()) Bad(where, "must be a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) Bad(where, "must be finite");
  return v;
}

}  // namespace

const char* ToString(ExportFormat f) {
  switch (f) {
    case ExportFormat::kQgc:
      return "qgc";
    case ExportFormat::kMavlinkCsv:
      return "mavlink-csv";
    case ExportFormat::kGeoJson:
      return "geojson";
    case ExportFormat::kCsv:
      return "csv";
  }
  return "?";
}

bool ParseExportFormat(const std::string& text, ExportFormat* out) {
  for (ExportFormat f : {ExportFormat::kQgc, ExportFormat::kMavlinkCsv, ExportFormat::kGeoJson, ExportFormat::kCsv})
    if (text == ToString(f)) {
      *out = f;
      return true;
    }
  return false;
}

std::string ExportOptions::Validate() const {
  const std::string site_why = site.Validate();
  if (!site_why.empty()) return site_why;
  std::ostringstream os;
  if (!(std::isfinite(fence_radius_m) && fence_radius_m > 0.0 && fence_radius_m <= 10000.0))
    os << "fence radius " << fence_radius_m << " m must be within (0, 10000] m";
  return os.str();
}

std::string ExportPlan(const planner::Plan& plan, const ExportOptions& options, ExportFormat format) {
  const std::string why = options.Validate();
  if (!why.empty()) throw Error(ErrorKind::kUsage, why);
  const SiteFrame frame(options.site);
  switch (format) {
    case ExportFormat::kQgc:
      return Qgc(plan, options, frame);
    case ExportFormat::kMavlinkCsv:
      return MavlinkCsv(plan, options, frame);
    case ExportFormat::kGeoJson:
      return GeoJson(plan, options, frame);
    case ExportFormat::kCsv:
      return Csv(plan, frame);
  }
  throw Error(ErrorKind::kInternal, "unknown export format");
}

Mission ReadQgcPlan(const std::string& text, const std::string& source) {
  const Json doc = model::ParseJsonDocument<Json>(text, source);
  if (!doc.is_object() || !doc.contains("fileType") || !doc["fileType"].is_string() || doc["fileType"] != "Plan")
    Bad(source, "key \"fileType\" must be \"Plan\"");
  if (!doc.contains("mission") || !doc["mission"].is_object()) Bad(source, "key \"mission\" must be an object");
  const Json& m = doc["mission"];
  if (!m.contains("plannedHomePosition") || !m["plannedHomePosition"].is_array() ||
      m["plannedHomePosition"].size() != 3)
    Bad(source, "key \"mission.plannedHomePosition\" must be [lat, lon, alt]");
  Mission out;
  out.home.latitude_deg = Num(m["plannedHomePosition"][0], source + ": mission.plannedHomePosition[0]");
  out.home.longitude_deg = Num(m["plannedHomePosition"][1], source + ": mission.plannedHomePosition[1]");
  out.home.altitude_m = Num(m["plannedHomePosition"][2], source + ": mission.plannedHomePosition[2]");
  if (!m.contains("items") || !m["items"].is_array()) Bad(source, "key \"mission.items\" must be an array");
  double speed = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < m["items"].size(); ++i) {
    const Json& it = m["items"][i];
    const std::string where = source + ": mission.items[" + std::to_string(i) + "]";
    if (!it.is_object() || !it.contains("command") || !it["command"].is_number_integer() || !it.contains("params") ||
        !it["params"].is_array() || it["params"].size() != 7)
      Bad(where, "must have an integer \"command\" and 7 \"params\"");
    const std::int64_t command = it["command"].get<std::int64_t>();
    const Json& p = it["params"];
    if (command == kDoChangeSpeed) {
      speed = Num(p[1], where + ".params[1]");
    } else if (command == kNavWaypoint) {
      MissionWaypoint w;
      w.acceptance_radius_m = Num(p[1], where + ".params[1]");
      w.position.latitude_deg = Num(p[4], where + ".params[4]");
      w.position.longitude_deg = Num(p[5], where + ".params[5]");
      const double alt = Num(p[6], where + ".params[6]");
      if (it.contains("frame") && !it["frame"].is_number_integer()) Bad(where + ".frame", "must be an integer");
      const std::int64_t frame_id = it.contains("frame") ? it["frame"].get<std::int64_t>() : kFrameRelativeAlt;
      w.position.altitude_m = frame_id == kFrameRelativeAlt ? out.home.altitude_m + alt : alt;
      w.speed_mps = speed;
      out.waypoints.push_back(w);
    }
  }
  return out;
}

Mission ReadMavlinkCsv(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  std::string line;
  int number = 0;
  Mission out;
  double speed = std::numeric_limits<double>::quiet_NaN();
  bool home = false;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string where = source + ":" + std::to_string(number);
    if (number == 1) {
      if (line.rfind("QGC WPL 110", 0) != 0) Bad(where, "the first line must be \"QGC WPL 110\"");
      continue;
    }
    if (line.empty()) continue;
    std::vector<double> f;
    std::size_t begin = 0;
    while (begin <= line.size()) {
      const std::size_t end = std::min(line.find('\t', begin), line.size());
      double v = 0.0;
      const char* first = line.data() + begin;
      const char* last = line.data() + end;
      const auto r = std::from_chars(first, last, v);
      if (r.ec != std::errc() || r.ptr != last || !std::isfinite(v))
        Bad(where, "field " + std::to_string(f.size() + 1) + " '" + std::string(first, last) + "' is not a finite number");
      f.push_back(v);
      begin = end + 1;
    }
    if (f.size() != 12) Bad(where, std::to_string(f.size()) + " fields, a QGC WPL 110 row has 12");
    // Frame and command are small integers; anything else is not a row of this format (and a
    // double beyond int's range must not be cast).
    for (int k : {1, 2, 3, 11})
      if (!(f[k] >= 0.0 && f[k] <= 65535.0 && f[k] == std::floor(f[k])))
        Bad(where, "field " + std::to_string(k + 1) + " must be an integer within [0, 65535]");
    const int frame_id = static_cast<int>(f[2]), command = static_cast<int>(f[3]);
    if (!home) {
      out.home = {f[8], f[9], f[10]};
      home = true;
      continue;
    }
    if (command == kDoChangeSpeed) {
      speed = f[5];
    } else if (command == kNavWaypoint) {
      MissionWaypoint w;
      w.acceptance_radius_m = f[5];
      w.position = {f[8], f[9], frame_id == kFrameRelativeAlt ? out.home.altitude_m + f[10] : f[10]};
      w.speed_mps = speed;
      out.waypoints.push_back(w);
    }
  }
  if (!home) Bad(source, "no home row");
  return out;
}

}  // namespace tetherplan::mission
