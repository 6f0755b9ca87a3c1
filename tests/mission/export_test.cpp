// Mission export: the reel frame to WGS84 and back through GeographicLib, the files QGroundControl
// and the MAVLink tools load, and every number carried.
#include "tetherplan/mission/export.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <sstream>

#include "tetherplan/model/error.hpp"
#include "tetherplan/model/random.hpp"

namespace tetherplan::mission {
namespace {

using Json = nlohmann::json;

// Points within the tether's reach: up to 45 m from the reel, above the ground.
std::vector<Vec3> RandomReachablePoints(int n, std::uint64_t seed) {
  model::Rng rng(seed);
  std::vector<Vec3> out;
  while (static_cast<int>(out.size()) < n) {
    const Vec3 p{-45.0 + 90.0 * rng.Uniform01(), 45.0 * rng.Uniform01(), -45.0 + 90.0 * rng.Uniform01()};
    if (p.norm() <= 45.0) out.push_back(p);
  }
  out.push_back({45.0, 0.0, 0.0});  // the extremes of the reach
  out.push_back({0.0, 0.0, -45.0});
  out.push_back({0.0, 45.0, 0.0});
  return out;
}

planner::Plan PlanThrough(const std::vector<Vec3>& points) {
  planner::Plan plan;
  for (std::size_t i = 0; i < points.size(); ++i) {
    control::Waypoint w;
    w.position = points[i];
    w.mode = i % 3 == 0 ? control::Primitive::kPosition : control::Primitive::kVelocity;
    w.acceptance_radius_m = 0.2 + 0.05 * static_cast<double>(i % 5);
    w.speed_mps = i < points.size() / 2 ? 0.3 : 0.5;
    plan.waypoints.push_back(w);
  }
  return plan;
}

struct Site {
  const char* name;
  double lat, lon;
};
const Site kSites[] = {{"equator", 0.0, 10.0}, {"sixty_north", 60.0, 24.9}, {"antimeridian", -16.8, 179.9999995},
                       {"antimeridian_west", 52.0, -179.9999997}};

class RoundTrip : public ::testing::TestWithParam<std::tuple<int, double>> {};

// Export, read the file back, and return to the reel frame: within 1 mm everywhere.
TEST_P(RoundTrip, EveryFormatComesBackWithinAMillimetre) {
  const Site& site = kSites[std::get<0>(GetParam())];
  ExportOptions options;
  options.site = {site.lat, site.lon, 312.5, std::get<1>(GetParam())};
  const std::vector<Vec3> points = RandomReachablePoints(200, 7);
  const planner::Plan plan = PlanThrough(points);
  const SiteFrame frame(options.site);
  for (ExportFormat format : {ExportFormat::kQgc, ExportFormat::kMavlinkCsv}) {
    const std::string text = ExportPlan(plan, options, format);
    const Mission m = format == ExportFormat::kQgc ? ReadQgcPlan(text, "m.plan") : ReadMavlinkCsv(text, "m.waypoints");
    ASSERT_EQ(m.waypoints.size(), points.size()) << ToString(format);
    EXPECT_NEAR(m.home.latitude_deg, site.lat, 1e-12);
    double worst = 0.0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      worst = std::max(worst, (frame.ToReel(m.waypoints[i].position) - points[i]).norm());
      EXPECT_DOUBLE_EQ(m.waypoints[i].acceptance_radius_m, plan.waypoints[i].acceptance_radius_m);
      EXPECT_DOUBLE_EQ(m.waypoints[i].speed_mps, plan.waypoints[i].speed_mps);
    }
    EXPECT_LT(worst, 1e-3) << site.name << " " << ToString(format);
  }
  // The CSV's own columns: lat, lon, alt.
  std::istringstream csv(ExportPlan(plan, options, ExportFormat::kCsv));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "index,x,y,z,lat,lon,alt,mode,acceptance_radius,speed");
  for (std::size_t i = 0; std::getline(csv, line); ++i) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) f.push_back(c);
    ASSERT_EQ(f.size(), 10u);
    const Geodetic g{std::stod(f[4]), std::stod(f[5]), std::stod(f[6])};
    EXPECT_LT((frame.ToReel(g) - points[i]).norm(), 1e-3) << line;
    EXPECT_EQ(f[7], control::ToString(plan.waypoints[i].mode));
  }
}

INSTANTIATE_TEST_SUITE_P(SitesAndHeadings, RoundTrip,
                         ::testing::Combine(::testing::Range(0, 4), ::testing::Values(0.0, 90.0, 270.0)),
                         [](const auto& param_info) {
                           return std::string(kSites[std::get<0>(param_info.param)].name) + "_heading_" +
                                  std::to_string(static_cast<int>(std::get<1>(param_info.param)));
                         });

TEST(SiteFrame, HeadingTurnsTheReelFrameClockwiseFromNorth) {
  const SiteFrame north({47.0, 8.0, 400.0, 0.0}), east({47.0, 8.0, 400.0, 90.0}), west({47.0, 8.0, 400.0, 270.0});
  const Geodetic reel = north.ToGeodetic({0, 0, 0});
  // +z 10 m: north of the reel at heading 0, east at 90, west at 270.
  EXPECT_GT(north.ToGeodetic({0, 0, 10}).latitude_deg, reel.latitude_deg + 8e-5);
  EXPECT_GT(east.ToGeodetic({0, 0, 10}).longitude_deg, reel.longitude_deg + 1.2e-4);
  EXPECT_LT(west.ToGeodetic({0, 0, 10}).longitude_deg, reel.longitude_deg - 1.2e-4);
  // +x is east at heading 0 and south at 90.
  EXPECT_GT(north.ToGeodetic({10, 0, 0}).longitude_deg, reel.longitude_deg + 1.2e-4);
  EXPECT_LT(east.ToGeodetic({10, 0, 0}).latitude_deg, reel.latitude_deg - 8e-5);
  // Up is up: 30 m above the reel is 30 m higher (within the curvature's 0.1 mm).
  EXPECT_NEAR(north.ToGeodetic({0, 30, 0}).altitude_m, 430.0, 1e-4);
  EXPECT_NEAR(north.ToGeodetic({0, 0, 0}).latitude_deg, 47.0, 1e-12);
}

// What QGroundControl's loader (PlanMasterController, MissionController, SimpleMissionItem,
// GeoFenceController, RallyPointController) checks, key by key and type by type.
TEST(QgcPlan, HasTheKeysAndTypesQGroundControlsLoaderChecks) {
  ExportOptions options;
  options.site = {47.397742, 8.545594, 488.0, 30.0};
  options.fence_radius_m = 45.0;
  const planner::Plan plan = PlanThrough({{1, 1, 1}, {2, 1.5, 1}, {2, 2, -1}, {-1, 1, 2}});
  const Json doc = Json::parse(ExportPlan(plan, options, ExportFormat::kQgc));
  EXPECT_EQ(doc.at("fileType"), "Plan");
  EXPECT_EQ(doc.at("version"), 1);
  EXPECT_TRUE(doc.at("groundStation").is_string());
  const Json& m = doc.at("mission");
  EXPECT_EQ(m.at("version"), 2);
  EXPECT_TRUE(m.at("firmwareType").is_number_integer());
  EXPECT_TRUE(m.at("vehicleType").is_number_integer());
  EXPECT_TRUE(m.at("cruiseSpeed").is_number());
  EXPECT_TRUE(m.at("hoverSpeed").is_number());
  ASSERT_TRUE(m.at("plannedHomePosition").is_array());
  ASSERT_EQ(m.at("plannedHomePosition").size(), 3u);
  EXPECT_DOUBLE_EQ(m["plannedHomePosition"][0].get<double>(), 47.397742);
  EXPECT_DOUBLE_EQ(m["plannedHomePosition"][2].get<double>(), 488.0);
  const Json& items = m.at("items");
  ASSERT_TRUE(items.is_array());
  ASSERT_FALSE(items.empty());
  int waypoints = 0, speeds = 0, id = 0;
  for (const Json& it : items) {
    EXPECT_EQ(it.at("type"), "SimpleItem");
    EXPECT_TRUE(it.at("autoContinue").is_boolean());
    EXPECT_EQ(it.at("doJumpId").get<int>(), ++id);  // 1, 2, 3, ...: unique and in order
    EXPECT_TRUE(it.at("command").is_number_integer());
    EXPECT_TRUE(it.at("frame").is_number_integer());
    ASSERT_EQ(it.at("params").size(), 7u);
    for (const Json& p : it["params"]) EXPECT_TRUE(p.is_number() || p.is_null());
    // AltitudeMode, Altitude, AMSLAltAboveTerrain: all or none.
    const int altitude_keys = int(it.contains("AltitudeMode")) + int(it.contains("Altitude")) +
                              int(it.contains("AMSLAltAboveTerrain"));
    EXPECT_TRUE(altitude_keys == 0 || altitude_keys == 3);
    if (it["command"] == 16) {
      ++waypoints;
      EXPECT_EQ(it["frame"], 3);  // MAV_FRAME_GLOBAL_RELATIVE_ALT
      EXPECT_EQ(altitude_keys, 3);
      EXPECT_DOUBLE_EQ(it["Altitude"].get<double>(), it["params"][6].get<double>());
      EXPECT_NE(it.at("comment").get<std::string>().find("control"), std::string::npos);
    } else {
      EXPECT_EQ(it["command"], 178);  // MAV_CMD_DO_CHANGE_SPEED
      ++speeds;
    }
  }
  EXPECT_EQ(waypoints, 4);
  EXPECT_EQ(speeds, 2);  // 0.3 m/s for the first two, 0.5 m/s after
  EXPECT_DOUBLE_EQ(items[1]["params"][1].get<double>(), plan.waypoints[0].acceptance_radius_m);
  const Json& fence = doc.at("geoFence");
  EXPECT_EQ(fence.at("version"), 2);
  ASSERT_EQ(fence.at("circles").size(), 1u);
  EXPECT_TRUE(fence["circles"][0].at("inclusion").get<bool>());
  EXPECT_EQ(fence["circles"][0].at("version"), 1);
  EXPECT_DOUBLE_EQ(fence["circles"][0]["circle"].at("radius").get<double>(), 45.0);
  EXPECT_EQ(fence["circles"][0]["circle"].at("center").size(), 2u);
  EXPECT_TRUE(fence.at("polygons").is_array());
  const Json& rally = doc.at("rallyPoints");
  EXPECT_EQ(rally.at("version"), 2);
  ASSERT_EQ(rally.at("points").size(), 1u);
  EXPECT_EQ(rally["points"][0].size(), 3u);
}

TEST(MavlinkCsv, IsQgcWpl110TabSeparatedWithHomeFirst) {
  ExportOptions options;
  options.site = {-33.9, 151.2, 20.0, 0.0};
  const std::string text = ExportPlan(PlanThrough({{1, 1, 1}, {2, 2, 2}}), options, ExportFormat::kMavlinkCsv);
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "QGC WPL 110");
  int rows = 0;
  while (std::getline(in, line)) {
    int tabs = 0;
    for (char c : line) tabs += c == '\t' ? 1 : 0;
    EXPECT_EQ(tabs, 11) << line;
    EXPECT_EQ(line.rfind(std::to_string(rows) + "\t", 0), 0u) << line;
    if (rows == 0) {
      EXPECT_EQ(line.substr(0, 9), "0\t1\t0\t16\t") << "home: current, absolute frame";
    }
    ++rows;
  }
  EXPECT_EQ(rows, 5);  // home, then a speed (0.3 m/s) and a waypoint, a speed (0.5 m/s) and a waypoint
  try {
    ReadMavlinkCsv("QGC WPL 110\n0\t1\t0\t16\t0\t0\t0\t0\tnan\t8\t400\t1\n", "bad.waypoints");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kMalformedInput);
    EXPECT_NE(std::string(e.what()).find("bad.waypoints:2"), std::string::npos) << e.what();
  }
}

// Regressions found by fuzz_mission: a "fileType" that is not a string threw nlohmann's
// type_error and a number beyond double nlohmann's out_of_range (crashes: not tetherplan::Errors),
// and a frame of 1e300 was cast to int (UB).
TEST(MissionReadBack, WrongTypesAndHugeIntegersAreMalformedInputNotACrash) {
  for (const char* text : {R"({"fileType":{"ms": []}})", R"({"fileType": "Plan", "version": 47.4E9265})",
                           R"({"fileType": "Plan", "mission": {"plannedHomePosition":
      [1, 2, 3], "items": [{"command": 16, "frame": "3", "params": [0, 0.4, 0, null, 1, 2, 3]}]}})"}) {
    try {
      ReadQgcPlan(text, "f.plan");
      FAIL() << text;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kMalformedInput) << e.what();
    }
  }
  try {
    ReadMavlinkCsv("QGC WPL 110\n0\t1\t0\t16\t0\t0\t0\t0\t47\t8\t400\t1\n1\t0\t1e300\t16\t0\t0.4\t0\t0\t47\t8\t1\t1\n",
                   "f.waypoints");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("f.waypoints:3: field 3 must be an integer"), std::string::npos) << e.what();
  }
}

TEST(GeoJson, LineStringOfTheWaypointsAndPointsWithTheirProperties) {
  ExportOptions options;
  options.site = {10.0, 20.0, 5.0, 0.0};
  const planner::Plan plan = PlanThrough({{1, 1, 1}, {2, 2, 2}, {3, 1, 0}});
  const Json doc = Json::parse(ExportPlan(plan, options, ExportFormat::kGeoJson));
  EXPECT_EQ(doc.at("type"), "FeatureCollection");
  const Json& f = doc.at("features");
  ASSERT_EQ(f.size(), 5u);  // the path, the reel, three waypoints
  EXPECT_EQ(f[0]["geometry"]["type"], "LineString");
  EXPECT_EQ(f[0]["geometry"]["coordinates"].size(), 3u);
  EXPECT_EQ(f[1]["properties"]["role"], "reel");
  EXPECT_DOUBLE_EQ(f[1]["geometry"]["coordinates"][0].get<double>(), 20.0) << "[lon, lat, alt] (RFC 7946)";
  EXPECT_EQ(f[2]["properties"]["mode"], "position");
  EXPECT_EQ(f[3]["properties"]["mode"], "velocity");
  EXPECT_DOUBLE_EQ(f[4]["properties"]["x_m"].get<double>(), 3.0);
}

TEST(GeoJson, APathAcrossTheAntimeridianIsCutThere) {
  ExportOptions options;
  options.site = {0.0, 179.99999, 0.0, 0.0};  // 1.1 m west of the antimeridian
  const planner::Plan plan = PlanThrough({{-2, 1, 0}, {3, 1, 0}});  // x is east at heading 0
  const Json doc = Json::parse(ExportPlan(plan, options, ExportFormat::kGeoJson));
  const Json& g = doc["features"][0]["geometry"];
  ASSERT_EQ(g["type"], "MultiLineString");
  ASSERT_EQ(g["coordinates"].size(), 2u);
  EXPECT_DOUBLE_EQ(g["coordinates"][0].back()[0].get<double>(), 180.0);
  EXPECT_DOUBLE_EQ(g["coordinates"][1].front()[0].get<double>(), -180.0);
}

TEST(ExportOptions, TheReelsPlaceIsCheckedJustInsideAndOutside) {
  ExportOptions o;
  const planner::Plan plan = PlanThrough({{1, 1, 1}});
  for (double lat : {-90.0, 90.0}) {
    o.site = {lat, 0.0, 0.0, 0.0};
    EXPECT_EQ(o.Validate(), "") << lat;
  }
  for (double lat : {-90.000001, 90.000001, std::nan("")}) {
    o.site = {lat, 0.0, 0.0, 0.0};
    EXPECT_NE(o.Validate().find("--reel-lat"), std::string::npos) << lat;
    EXPECT_THROW(ExportPlan(plan, o, ExportFormat::kQgc), Error);
  }
  o.site = {0.0, 180.000001, 0.0, 0.0};
  EXPECT_NE(o.Validate().find("--reel-lon"), std::string::npos);
  o.site = {0.0, 0.0, 9000.5, 0.0};
  EXPECT_NE(o.Validate().find("--reel-alt"), std::string::npos);
  o.site = {0.0, 0.0, 0.0, std::numeric_limits<double>::infinity()};
  EXPECT_NE(o.Validate().find("--reel-heading-deg"), std::string::npos);
  ExportFormat f;
  EXPECT_TRUE(ParseExportFormat("mavlink-csv", &f));
  EXPECT_EQ(f, ExportFormat::kMavlinkCsv);
  EXPECT_FALSE(ParseExportFormat("kml", &f));
}

// A contact plan (issue 22): where each waypoint's tether touches obstacle edges, in every file
// that has room for it, and a plan without contacts written as before.
TEST(Export, AContactPlansContactsAreInTheCommentsTheGeoJsonAndTheCsv) {
  ExportOptions options;
  options.site = {10.0, 20.0, 5.0, 0.0};
  planner::Plan plan = PlanThrough({{1, 1, 1}, {2, 2, 2}, {3, 1, 0}, {3, 1.5, -1}});
  const std::string straight_csv = ExportPlan(plan, options, ExportFormat::kCsv);
  plan.waypoints[2].contacts = {{7, Vec3(2.5, 0.5, 0.5)}};
  plan.waypoints[3].contacts = {{7, Vec3(2.5, 0.7, 0.5)}, {9, Vec3(2.8, 0.7, -0.5)}};

  const Json qgc = Json::parse(ExportPlan(plan, options, ExportFormat::kQgc));
  std::vector<std::string> comments;
  for (const Json& it : qgc["mission"]["items"])
    if (it["command"] == 16) comments.push_back(it["comment"]);
  ASSERT_EQ(comments.size(), 4u);
  EXPECT_EQ(comments[1].find("wraps"), std::string::npos);
  EXPECT_NE(comments[2].find("wraps round 1 obstacle edge, reel side first: edge 7 at (2.5, 0.5, 0.5) m"),
            std::string::npos) << comments[2];
  EXPECT_NE(comments[3].find("edge 7 at (2.5, 0.7, 0.5) m"), std::string::npos) << comments[3];
  EXPECT_NE(comments[3].find("; edge 9 at (2.8, 0.7, -0.5) m"), std::string::npos) << comments[3];

  const Json geo = Json::parse(ExportPlan(plan, options, ExportFormat::kGeoJson));
  std::vector<Json> contacts;
  for (const Json& f : geo["features"])
    if (f["properties"]["role"] == "tether_contact") contacts.push_back(f);
  ASSERT_EQ(contacts.size(), 2u);
  EXPECT_EQ(contacts[0]["properties"]["edge"], 7);
  EXPECT_EQ(contacts[0]["geometry"]["type"], "LineString");  // it slides from waypoint 3 to 4
  EXPECT_EQ(contacts[0]["properties"]["first_waypoint"], 3);
  EXPECT_EQ(contacts[0]["properties"]["last_waypoint"], 4);
  EXPECT_EQ(contacts[1]["geometry"]["type"], "Point");
  EXPECT_NEAR(contacts[1]["geometry"]["coordinates"][2].get<double>(), 5.7, 1e-6);  // the reel's 5 m + 0.7 m
  EXPECT_EQ(geo["features"][5]["properties"]["tether_contacts"].size(), 2u);

  const std::string csv = ExportPlan(plan, options, ExportFormat::kCsv);
  std::istringstream lines(csv);
  std::string header, row;
  std::getline(lines, header);
  EXPECT_EQ(header, "index,x,y,z,lat,lon,alt,mode,acceptance_radius,speed,contacts");
  for (int i = 0; i < 4; ++i) std::getline(lines, row);
  EXPECT_EQ(row.substr(row.rfind(',') + 1), "7:2.500000:0.700000:0.500000;9:2.800000:0.700000:-0.500000");
  EXPECT_EQ(straight_csv.substr(0, straight_csv.find('\n')), "index,x,y,z,lat,lon,alt,mode,acceptance_radius,speed");
}

TEST(Export, IsDeterministic) {
  ExportOptions o;
  o.site = {47.0, 8.0, 400.0, 45.0};
  const planner::Plan plan = PlanThrough(RandomReachablePoints(30, 3));
  for (ExportFormat f : {ExportFormat::kQgc, ExportFormat::kMavlinkCsv, ExportFormat::kGeoJson, ExportFormat::kCsv})
    EXPECT_EQ(ExportPlan(plan, o, f), ExportPlan(plan, o, f));
}

}  // namespace
}  // namespace tetherplan::mission
