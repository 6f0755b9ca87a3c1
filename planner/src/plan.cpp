#include "tetherplan/planner/plan.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "tetherplan/model/error.hpp"
#include "tetherplan/model/kinematics.hpp"
#include "tetherplan/planner/contact_plan.hpp"
#include "text_util.hpp"

namespace tetherplan::planner {

namespace {

using Json = nlohmann::ordered_json;

[[noreturn]] void Bad(const std::string& source, const std::string& what) {
  throw Error(ErrorKind::kMalformedInput, source + ": " + what);
}

const Json& Need(const Json& obj, const char* key, const std::string& source, const std::string& where) {
  if (!obj.is_object() || !obj.contains(key)) Bad(source, "missing key \"" + where + key + "\"");
  return obj[key];
}

double Finite(const Json& v, const std::string& source, const std::string& key) {
  if (!v.is_number()) Bad(source, "key \"" + key + "\" must be a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) Bad(source, "key \"" + key + "\" must be finite");
  return d;
}

// A plan is input too: a typo such as "acceptance_radis" must not silently fall back to the
// default, so every key of the plan and of its waypoints and legs must be one the format has.
using internal::OnlyKeys;

std::string Num(double v) { return internal::FormatNumber(v); }

// A clearance: null where there was nothing to clear.
Json Clear(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }
double ReadClear(const Json& v, const std::string& source, const std::string& key) {
  if (v.is_null()) return ClearanceQuantiles::kNone;
  return Finite(v, source, key);
}
int Integer(const Json& v, const std::string& source, const std::string& key, long long lo, long long hi) {
  if (!v.is_number_integer() || v.get<long long>() < lo || v.get<long long>() > hi)
    Bad(source,
        "key \"" + key + "\" must be an integer within [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return static_cast<int>(v.get<long long>());
}

Json QuantilesJson(const ClearanceQuantiles& q) {
  return {{"min", Clear(q.min)}, {"q01", Clear(q.q01)}, {"q05", Clear(q.q05)}, {"q50", Clear(q.q50)}};
}
ClearanceQuantiles ReadQuantiles(const Json& j, const std::string& source, const std::string& where) {
  if (!j.is_object()) Bad(source, "key \"" + where + "\" must be an object");
  OnlyKeys(j, {"min", "q01", "q05", "q50"}, source, where + ".");
  ClearanceQuantiles q;
  if (j.contains("min")) q.min = ReadClear(j["min"], source, where + ".min");
  if (j.contains("q01")) q.q01 = ReadClear(j["q01"], source, where + ".q01");
  if (j.contains("q05")) q.q05 = ReadClear(j["q05"], source, where + ".q05");
  if (j.contains("q50")) q.q50 = ReadClear(j["q50"], source, where + ".q50");
  return q;
}

Json SafetyJson(const SafetyRecord& s) {
  Json legs = Json::array();
  for (const LegSafety& l : s.legs)
    legs.push_back({{"leg", l.leg},
                    {"margin_m", l.margin_m},
                    {"deviation_m", l.deviation_m},
                    {"deviation_max_m", l.deviation_max_m},
                    {"uav_clearance_min_m", Clear(l.uav_clearance_min_m)},
                    {"tether_clearance_min_m", Clear(l.tether_clearance_min_m)},
                    {"clearance_low_m", Clear(l.clearance_low_m)},
                    {"collisions", l.collisions}});
  Json corners = Json::array();
  for (const CornerSafety& c : s.corners)
    corners.push_back({{"corner", c.corner},
                       {"clearance_min_m", Clear(c.clearance_min_m)},
                       {"clearance_low_m", Clear(c.clearance_low_m)}});
  return {{"trials", s.trials},
          {"plants", s.plants},
          {"band_fraction", s.band_fraction},
          {"tail_probability", s.tail_probability},
          {"rounds", s.rounds},
          {"collisions", s.collisions},
          {"completion_rate", s.completion_rate},
          {"legs", legs},
          {"corners", corners},
          {"clearance",
           {{"uav_m", QuantilesJson(s.uav)},
            {"tether_m", QuantilesJson(s.tether)},
            {"height_m", QuantilesJson(s.height)}}}};
}

SafetyRecord ReadSafety(const Json& j, const std::string& source) {
  if (!j.is_object()) Bad(source, "key \"safety\" must be an object");
  OnlyKeys(j,
           {"trials", "plants", "band_fraction", "tail_probability", "rounds", "collisions", "completion_rate", "legs",
            "corners", "clearance"},
           source, "safety.");
  SafetyRecord s;
  s.has = true;
  if (j.contains("trials")) s.trials = Integer(j["trials"], source, "safety.trials", 0, 100000000);
  if (j.contains("plants")) s.plants = Integer(j["plants"], source, "safety.plants", 0, 100000);
  if (j.contains("band_fraction")) s.band_fraction = Finite(j["band_fraction"], source, "safety.band_fraction");
  if (j.contains("tail_probability"))
    s.tail_probability = Finite(j["tail_probability"], source, "safety.tail_probability");
  if (j.contains("rounds")) s.rounds = Integer(j["rounds"], source, "safety.rounds", 0, 1000);
  if (j.contains("collisions")) s.collisions = Integer(j["collisions"], source, "safety.collisions", 0, 100000000);
  if (j.contains("completion_rate")) s.completion_rate = Finite(j["completion_rate"], source, "safety.completion_rate");
  if (j.contains("legs")) {
    const Json& legs = j["legs"];
    if (!legs.is_array()) Bad(source, "key \"safety.legs\" must be an array");
    for (std::size_t i = 0; i < legs.size(); ++i) {
      const std::string where = "safety.legs[" + std::to_string(i) + "]";
      const Json& l = legs[i];
      if (!l.is_object()) Bad(source, "key \"" + where + "\" must be an object");
      OnlyKeys(l,
               {"leg", "margin_m", "deviation_m", "deviation_max_m", "uav_clearance_min_m", "tether_clearance_min_m",
                "clearance_low_m", "collisions"},
               source, where + ".");
      LegSafety r;
      r.leg = Integer(Need(l, "leg", source, where + "."), source, where + ".leg", 1, 100000000);
      if (l.contains("margin_m")) r.margin_m = Finite(l["margin_m"], source, where + ".margin_m");
      if (l.contains("deviation_m")) r.deviation_m = Finite(l["deviation_m"], source, where + ".deviation_m");
      if (l.contains("deviation_max_m"))
        r.deviation_max_m = Finite(l["deviation_max_m"], source, where + ".deviation_max_m");
      if (l.contains("uav_clearance_min_m"))
        r.uav_clearance_min_m = ReadClear(l["uav_clearance_min_m"], source, where + ".uav_clearance_min_m");
      if (l.contains("tether_clearance_min_m"))
        r.tether_clearance_min_m = ReadClear(l["tether_clearance_min_m"], source, where + ".tether_clearance_min_m");
      if (l.contains("clearance_low_m"))
        r.clearance_low_m = ReadClear(l["clearance_low_m"], source, where + ".clearance_low_m");
      if (l.contains("collisions"))
        r.collisions = Integer(l["collisions"], source, where + ".collisions", 0, 100000000);
      s.legs.push_back(r);
    }
  }
  if (j.contains("corners")) {
    const Json& corners = j["corners"];
    if (!corners.is_array()) Bad(source, "key \"safety.corners\" must be an array");
    for (std::size_t i = 0; i < corners.size(); ++i) {
      const std::string where = "safety.corners[" + std::to_string(i) + "]";
      const Json& c = corners[i];
      if (!c.is_object()) Bad(source, "key \"" + where + "\" must be an object");
      OnlyKeys(c, {"corner", "clearance_min_m", "clearance_low_m"}, source, where + ".");
      CornerSafety r;
      r.corner = Integer(Need(c, "corner", source, where + "."), source, where + ".corner", 1, 100000000);
      if (c.contains("clearance_min_m"))
        r.clearance_min_m = ReadClear(c["clearance_min_m"], source, where + ".clearance_min_m");
      if (c.contains("clearance_low_m"))
        r.clearance_low_m = ReadClear(c["clearance_low_m"], source, where + ".clearance_low_m");
      s.corners.push_back(r);
    }
  }
  if (j.contains("clearance")) {
    const Json& c = j["clearance"];
    if (!c.is_object()) Bad(source, "key \"safety.clearance\" must be an object");
    OnlyKeys(c, {"uav_m", "tether_m", "height_m"}, source, "safety.clearance.");
    if (c.contains("uav_m")) s.uav = ReadQuantiles(c["uav_m"], source, "safety.clearance.uav_m");
    if (c.contains("tether_m")) s.tether = ReadQuantiles(c["tether_m"], source, "safety.clearance.tether_m");
    if (c.contains("height_m")) s.height = ReadQuantiles(c["height_m"], source, "safety.clearance.height_m");
  }
  return s;
}

// The redundant tether coordinates of a waypoint, when given, must be those of its x, y, z (Eq. 2).
void CheckRedundant(const Json& w, const Vec3& p, const std::string& source, const std::string& where) {
  const model::TetherConversion q = model::ToTether(p);
  const double tolerance = 1e-6;
  if (w.contains("length")) {
    const double l = Finite(w["length"], source, where + "length");
    if (std::abs(l - q.state.length) > tolerance * std::max(1.0, q.state.length))
      Bad(source, "key \"" + where + "length\" = " + Num(l) + " disagrees with the length " + Num(q.state.length) +
                      " m of its x, y, z");
  }
  if (w.contains("elevation")) {
    const double e = Finite(w["elevation"], source, where + "elevation");
    if (std::abs(e - q.state.elevation) > tolerance)
      Bad(source, "key \"" + where + "elevation\" = " + Num(e) + " disagrees with the elevation " +
                      Num(q.state.elevation) + " rad of its x, y, z");
  }
  if (w.contains("azimuth")) {
    const double a = Finite(w["azimuth"], source, where + "azimuth");
    // Above the reel the azimuth has no meaning: any value agrees.
    if (q.azimuth_defined && std::hypot(p.x(), p.z()) > 1e-9 &&
        std::abs(model::WrapAngle(a - q.state.azimuth)) > tolerance)
      Bad(source, "key \"" + where + "azimuth\" = " + Num(a) + " disagrees with the azimuth " + Num(q.state.azimuth) +
                      " rad of its x, y, z");
  }
}

}  // namespace

const char* ToString(PlanningMode m) { return m == PlanningMode::kAuto ? "auto" : "off"; }

bool ParsePlanningMode(const char* text, PlanningMode* out) {
  const std::string s = text ? text : "";
  if (s != "auto" && s != "off") return false;
  *out = s == "auto" ? PlanningMode::kAuto : PlanningMode::kOff;
  return true;
}

namespace {

// Each waypoint with its tether coordinates (Eq. 2), mode, acceptance radius and speed.
Json WaypointsJson(const control::WaypointList& list) {
  Json waypoints = Json::array();
  for (const auto& w : list) {
    const model::TetherState q = model::ToTether(w.position).state;
    Json j;
    j["x"] = w.position.x();
    j["y"] = w.position.y();
    j["z"] = w.position.z();
    j["length"] = q.length;
    j["elevation"] = q.elevation;
    j["azimuth"] = q.azimuth;
    j["mode"] = control::ToString(w.mode);
    j["acceptance_radius"] = w.acceptance_radius_m;
    j["speed"] = w.speed_mps;
    if (!w.guarded) j["guard"] = false;  // written only when off: guarded plans keep their bytes
    // Contact plans: the planned chain, reel side first (written only when there is one).
    if (!w.contacts.empty()) {
      Json chain = Json::array();
      for (const control::TetherContact& c : w.contacts)
        chain.push_back({{"edge", c.edge}, {"x", c.at.x()}, {"y", c.at.y()}, {"z", c.at.z()}});
      j["contacts"] = chain;
    }
    waypoints.push_back(j);
  }
  return waypoints;
}

Json PredictionJson(const Prediction& pr) {
  Json predicted = {{"cross_track_error_m", pr.cross_track_error_m},
                    {"angular_difference_deg", pr.angular_difference_deg},
                    {"objective", pr.objective},
                    {"trials", pr.trials},
                    {"completion_rate", pr.completion_rate}};
  if (pr.has_band)
    predicted["band"] = {{"plants", pr.band_plants},
                         {"fraction", pr.band_fraction},
                         {"objective_min", pr.objective_min},
                         {"objective_max", pr.objective_max},
                         {"completion_min", pr.completion_min}};
  if (pr.has_model)
    predicted["model"] = {{"cross_track_error_m", pr.model_cross_track_error_m},
                          {"angular_difference_deg", pr.model_angular_difference_deg},
                          {"objective", pr.model_objective}};
  if (pr.has_paired)
    predicted["paired"] = {{"against", pr.paired_against},
                           {"difference", pr.paired_difference},
                           {"standard_error", pr.paired_standard_error},
                           {"trials", pr.paired_trials}};
  return predicted;
}

}  // namespace

std::string PlanToJson(const Plan& plan) {
  Json doc;
  doc["format"] = "tetherplan-plan";
  doc["version"] = 1;
  doc["controller"] = control::ToString(plan.controller);
  doc["planning"] = ToString(plan.planning);
  doc["seed"] = plan.seed;
  if (!plan.detours.empty()) {
    Json detours = Json::array();
    for (const auto& d : plan.detours)
      detours.push_back({{"leg", d.leg}, {"reason", d.reason}, {"planner", d.planner}, {"points", d.points}});
    doc["detours"] = detours;
  }
  Json reference = Json::array();
  for (const auto& p : plan.reference) reference.push_back({p.x(), p.y(), p.z()});
  doc["reference"] = reference;
  doc["waypoints"] = WaypointsJson(plan.waypoints);
  Json spacing;
  if (plan.spacing.kind == SpacingSpec::Kind::kUniform) {
    spacing["kind"] = "uniform";
    spacing["interval_m"] = plan.spacing.interval_m;
  } else {
    spacing["kind"] = "optimized";
    if (!plan.selected.empty()) spacing["selected"] = plan.selected;
  }
  doc["spacing"] = spacing;
  if (!plan.legs.empty()) {
    Json legs = Json::array();
    for (std::size_t i = 0; i < plan.legs.size(); ++i) {
      const LegRecord& l = plan.legs[i];
      Json leg = {{"leg", i + 1},
                  {"segments", l.segments},
                  {"mode", control::ToString(l.mode)},
                  {"speed", l.speed_mps},
                  {"acceptance_radius", l.acceptance_radius_m},
                  {"predicted_cross_track_error_m", l.predicted_cross_track_error_m},
                  {"predicted_angular_difference_deg", l.predicted_angular_difference_deg}};
      if (!l.guarded) leg["guard"] = false;
      legs.push_back(leg);
    }
    doc["legs"] = legs;
  }
  doc["objective"] = {{"smoothness_weight_m_per_deg", plan.smoothness_weight_m_per_deg}};
  doc["predicted"] = PredictionJson(plan.predicted);
  Json solver = {{"status", plan.solver.status},
                 {"iterations", plan.solver.iterations},
                 {"objective", plan.solver.objective},
                 {"time_s", plan.solver.time_s}};
  if (!plan.solver.message.empty()) solver["message"] = plan.solver.message;
  doc["solver"] = solver;
  if (plan.safety.has) doc["safety"] = SafetyJson(plan.safety);
  if (plan.has_scene) doc["scene"] = Json::parse(SceneToJson(plan.scene));
  return doc.dump(2) + "\n";
}

namespace {

// The detours the plan records (written by plan; read leniently, they only inform).
void ReadDetours(const Json& doc, Plan& plan) {
  if (doc.contains("detours") && doc["detours"].is_array()) {
    for (const Json& d : doc["detours"]) {
      if (!d.is_object()) continue;
      DetourRecord r;
      if (d.contains("leg") && d["leg"].is_number_integer()) r.leg = d["leg"].get<int>();
      if (d.contains("reason") && d["reason"].is_string()) r.reason = d["reason"].get<std::string>();
      if (d.contains("planner") && d["planner"].is_string()) r.planner = d["planner"].get<std::string>();
      if (d.contains("points") && d["points"].is_number_integer()) r.points = d["points"].get<int>();
      plan.detours.push_back(r);
    }
  }
}

// A waypoint's planned chain: each contact an edge index and its point.
void ReadContacts(const Json& chain, const std::string& source, const std::string& where, control::Waypoint& wp) {
  if (!chain.is_array()) Bad(source, "key \"" + where + "contacts\" must be an array");
  for (std::size_t k = 0; k < chain.size(); ++k) {
    const std::string at = where + "contacts[" + std::to_string(k) + "].";
    const Json& c = chain[k];
    if (!c.is_object()) Bad(source, "key \"" + at.substr(0, at.size() - 1) + "\" must be an object");
    OnlyKeys(c, {"edge", "x", "y", "z"}, source, at);
    const Json& edge = Need(c, "edge", source, at);
    if (!edge.is_number_integer() || edge.get<long long>() < 0 || edge.get<long long>() > 1000000)
      Bad(source, "key \"" + at + "edge\" = " + edge.dump() + " must be an edge index within [0, 1000000]");
    wp.contacts.push_back({static_cast<int>(edge.get<long long>()),
                           {Finite(Need(c, "x", source, at), source, at + "x"),
                            Finite(Need(c, "y", source, at), source, at + "y"),
                            Finite(Need(c, "z", source, at), source, at + "z")}});
  }
}

// The waypoints: at least 2, each x, y, z (and any tether coordinates agreeing with them), its
// mode (else the controller's), acceptance radius and speed within their limits.
void ReadWaypoints(const Json& doc, const std::string& source, Plan& plan) {
  const Json& wps = Need(doc, "waypoints", source, "");
  if (!wps.is_array()) Bad(source, "key \"waypoints\" must be an array");
  if (wps.size() < 2) Bad(source, "need at least 2 waypoints, found " + std::to_string(wps.size()));
  for (std::size_t i = 0; i < wps.size(); ++i) {
    const std::string where = "waypoints[" + std::to_string(i) + "].";
    const Json& w = wps[i];
    if (!w.is_object()) Bad(source, "key \"waypoints[" + std::to_string(i) + "]\" must be an object");
    OnlyKeys(w,
             {"x", "y", "z", "length", "elevation", "azimuth", "mode", "acceptance_radius", "speed", "guard", "contacts"},
             source, where);
    control::Waypoint wp;
    wp.position = {Finite(Need(w, "x", source, where), source, where + "x"),
                   Finite(Need(w, "y", source, where), source, where + "y"),
                   Finite(Need(w, "z", source, where), source, where + "z")};
    CheckRedundant(w, wp.position, source, where);
    if (w.contains("mode")) {
      if (!w["mode"].is_string() || !control::ParsePrimitive(w["mode"].get<std::string>().c_str(), &wp.mode))
        Bad(source, "key \"" + where + "mode\" must be position or velocity");
    } else {
      wp.mode = plan.controller == control::ControllerKind::kPosition ? control::Primitive::kPosition
                                                                      : control::Primitive::kVelocity;
    }
    if (w.contains("guard")) {
      if (!w["guard"].is_boolean()) Bad(source, "key \"" + where + "guard\" must be true or false");
      wp.guarded = w["guard"].get<bool>();
    }
    if (w.contains("acceptance_radius")) {
      wp.acceptance_radius_m = Finite(w["acceptance_radius"], source, where + "acceptance_radius");
      if (!(wp.acceptance_radius_m > 0.0 && wp.acceptance_radius_m <= 10.0))
        Bad(source, "key \"" + where + "acceptance_radius\" must be within (0, 10] m");
    }
    if (w.contains("speed")) {
      wp.speed_mps = Finite(w["speed"], source, where + "speed");
      if (!(wp.speed_mps > 0.0 && wp.speed_mps <= 10.0))
        Bad(source, "key \"" + where + "speed\" must be within (0, 10] m/s");
    }
    if (w.contains("contacts")) ReadContacts(w["contacts"], source, where, wp);
    plan.waypoints.push_back(wp);
  }
}

// A contact plan's chains: edges of its scene, one wrap or unwrap per leg at most.
void CheckContacts(const Plan& plan, const std::string& source) {
  if (!HasContacts(plan.waypoints)) return;
  if (!plan.has_scene) Bad(source, "waypoints carry tether contacts but the plan has no \"scene\" to take edges from");
  const std::size_t edges = ContactEdges(plan.scene).size();
  for (std::size_t i = 0; i < plan.waypoints.size(); ++i) {
    const auto& chain = plan.waypoints[i].contacts;
    const std::string where = "waypoints[" + std::to_string(i) + "].contacts";
    for (const control::TetherContact& c : chain)
      if (c.edge >= static_cast<int>(edges))
        Bad(source, "key \"" + where + "\": edge " + std::to_string(c.edge) + " >= the scene's " +
                        std::to_string(edges) + " contact edges");
    if (i == 0) continue;
    const auto& before = plan.waypoints[i - 1].contacts;
    const std::size_t common = std::min(before.size(), chain.size());
    bool same = before.size() + 1 >= chain.size() && chain.size() + 1 >= before.size();
    for (std::size_t k = 0; k < common && same; ++k) same = before[k].edge == chain[k].edge;
    if (!same)
      Bad(source, "key \"" + where + "\": the chain differs from waypoint " + std::to_string(i - 1) +
                      "'s by more than one contact at its end (one wrap or unwrap per leg)");
  }
}

// The optimised plan's legs.
void ReadLegs(const Json& doc, const std::string& source, Plan& plan) {
  if (doc.contains("legs")) {
    const Json& legs = doc["legs"];
    if (!legs.is_array()) Bad(source, "key \"legs\" must be an array");
    for (std::size_t i = 0; i < legs.size(); ++i) {
      const std::string where = "legs[" + std::to_string(i) + "].";
      const Json& l = legs[i];
      if (!l.is_object()) Bad(source, "key \"legs[" + std::to_string(i) + "]\" must be an object");
      OnlyKeys(l,
               {"leg", "segments", "mode", "speed", "acceptance_radius", "predicted_cross_track_error_m",
                "predicted_angular_difference_deg", "guard"},
               source, where);
      LegRecord r;
      const Json& segments = Need(l, "segments", source, where);
      if (!segments.is_number_integer() || segments.get<long long>() < 1 || segments.get<long long>() > 1000000)
        Bad(source, "key \"" + where + "segments\" must be an integer within [1, 1000000]");
      r.segments = segments.get<int>();
      const Json& mode = Need(l, "mode", source, where);
      if (!mode.is_string() || !control::ParsePrimitive(mode.get<std::string>().c_str(), &r.mode))
        Bad(source, "key \"" + where + "mode\" must be position or velocity");
      r.speed_mps = Finite(Need(l, "speed", source, where), source, where + "speed");
      if (l.contains("guard")) {
        if (!l["guard"].is_boolean()) Bad(source, "key \"" + where + "guard\" must be true or false");
        r.guarded = l["guard"].get<bool>();
      }
      r.acceptance_radius_m = Finite(Need(l, "acceptance_radius", source, where), source, where + "acceptance_radius");
      if (l.contains("predicted_cross_track_error_m"))
        r.predicted_cross_track_error_m =
            Finite(l["predicted_cross_track_error_m"], source, where + "predicted_cross_track_error_m");
      if (l.contains("predicted_angular_difference_deg"))
        r.predicted_angular_difference_deg =
            Finite(l["predicted_angular_difference_deg"], source, where + "predicted_angular_difference_deg");
      plan.legs.push_back(r);
    }
  }
}

// The prediction: the verified figures, the band's, the model's.
void ReadPredicted(const Json& doc, const std::string& source, Prediction& predicted) {
  if (doc.contains("predicted") && doc["predicted"].is_object()) {
    const Json& p = doc["predicted"];
    if (p.contains("cross_track_error_m"))
      predicted.cross_track_error_m = Finite(p["cross_track_error_m"], source, "predicted.cross_track_error_m");
    if (p.contains("angular_difference_deg"))
      predicted.angular_difference_deg =
          Finite(p["angular_difference_deg"], source, "predicted.angular_difference_deg");
    if (p.contains("objective")) predicted.objective = Finite(p["objective"], source, "predicted.objective");
    if (p.contains("trials") && p["trials"].is_number_integer()) predicted.trials = p["trials"].get<int>();
    if (p.contains("completion_rate"))
      predicted.completion_rate = Finite(p["completion_rate"], source, "predicted.completion_rate");
    if (p.contains("band") && p["band"].is_object()) {
      const Json& b = p["band"];
      predicted.has_band = true;
      if (b.contains("plants") && b["plants"].is_number_integer()) predicted.band_plants = b["plants"].get<int>();
      if (b.contains("fraction"))
        predicted.band_fraction = Finite(b["fraction"], source, "predicted.band.fraction");
      if (b.contains("objective_min"))
        predicted.objective_min = Finite(b["objective_min"], source, "predicted.band.objective_min");
      if (b.contains("objective_max"))
        predicted.objective_max = Finite(b["objective_max"], source, "predicted.band.objective_max");
      if (b.contains("completion_min"))
        predicted.completion_min = Finite(b["completion_min"], source, "predicted.band.completion_min");
    }
    if (p.contains("model") && p["model"].is_object()) {
      const Json& m = p["model"];
      predicted.has_model = true;
      if (m.contains("cross_track_error_m"))
        predicted.model_cross_track_error_m =
            Finite(m["cross_track_error_m"], source, "predicted.model.cross_track_error_m");
      if (m.contains("angular_difference_deg"))
        predicted.model_angular_difference_deg =
            Finite(m["angular_difference_deg"], source, "predicted.model.angular_difference_deg");
      if (m.contains("objective"))
        predicted.model_objective = Finite(m["objective"], source, "predicted.model.objective");
    }
    if (p.contains("paired") && p["paired"].is_object()) {
      const Json& d = p["paired"];
      predicted.has_paired = true;
      if (d.contains("against") && d["against"].is_string()) predicted.paired_against = d["against"].get<std::string>();
      if (d.contains("difference"))
        predicted.paired_difference = Finite(d["difference"], source, "predicted.paired.difference");
      if (d.contains("standard_error"))
        predicted.paired_standard_error = Finite(d["standard_error"], source, "predicted.paired.standard_error");
      if (d.contains("trials") && d["trials"].is_number_integer()) predicted.paired_trials = d["trials"].get<int>();
    }
  }
}

// What the optimiser's solver did.
void ReadSolver(const Json& doc, const std::string& source, SolverSummary& solver) {
  if (doc.contains("solver") && doc["solver"].is_object()) {
    const Json& s = doc["solver"];
    if (s.contains("status") && s["status"].is_string()) solver.status = s["status"].get<std::string>();
    if (s.contains("iterations") && s["iterations"].is_number_integer())
      solver.iterations = s["iterations"].get<int>();
    if (s.contains("objective")) solver.objective = Finite(s["objective"], source, "solver.objective");
    if (s.contains("time_s")) solver.time_s = Finite(s["time_s"], source, "solver.time_s");
    if (s.contains("message") && s["message"].is_string()) solver.message = s["message"].get<std::string>();
  }
}

}  // namespace

Plan ParsePlanJson(const std::string& text, const std::string& source) {
  const Json doc = internal::ParseJsonDocument<Json>(text, source);
  if (!doc.is_object()) Bad(source, "a plan must be a JSON object");
  const Json& format = Need(doc, "format", source, "");
  if (!format.is_string() || format.get<std::string>() != "tetherplan-plan")
    Bad(source, "key \"format\" must be \"tetherplan-plan\"");
  const Json& version = Need(doc, "version", source, "");
  if (!version.is_number_integer() || version.get<int>() != 1)
    Bad(source, "key \"version\" = " + version.dump() + " is not supported (expected 1)");
  OnlyKeys(doc,
           {"format", "version", "controller", "planning", "seed", "detours", "reference", "waypoints", "spacing",
            "legs", "objective", "predicted", "solver", "safety", "scene"},
           source, "");
  Plan plan;
  if (doc.contains("controller")) {
    if (!doc["controller"].is_string() ||
        !control::ParseControllerKind(doc["controller"].get<std::string>().c_str(), &plan.controller))
      Bad(source, "key \"controller\" must be composite, position or velocity");
  }
  if (doc.contains("planning") &&
      !(doc["planning"].is_string() && ParsePlanningMode(doc["planning"].get<std::string>().c_str(), &plan.planning)))
    Bad(source, "key \"planning\" = " + doc["planning"].dump() + " must be \"auto\" or \"off\"");
  if (doc.contains("seed") && doc["seed"].is_number_unsigned()) plan.seed = doc["seed"].get<std::uint64_t>();
  ReadDetours(doc, plan);
  ReadWaypoints(doc, source, plan);
  if (doc.contains("reference")) {
    const Json& ref = doc["reference"];
    if (!ref.is_array()) Bad(source, "key \"reference\" must be an array of [x, y, z]");
    for (std::size_t i = 0; i < ref.size(); ++i) {
      const std::string key = "reference[" + std::to_string(i) + "]";
      if (!ref[i].is_array() || ref[i].size() != 3) Bad(source, "key \"" + key + "\" must be [x, y, z]");
      plan.reference.push_back(
          {Finite(ref[i][0], source, key), Finite(ref[i][1], source, key), Finite(ref[i][2], source, key)});
    }
  }
  if (plan.reference.size() < 2)
    for (const auto& w : plan.waypoints) plan.reference.push_back(w.position);
  if (doc.contains("spacing") && doc["spacing"].is_object()) {
    const Json& s = doc["spacing"];
    if (s.contains("kind") && s["kind"] == "uniform") {
      plan.spacing.kind = SpacingSpec::Kind::kUniform;
      if (s.contains("interval_m")) plan.spacing.interval_m = Finite(s["interval_m"], source, "spacing.interval_m");
    }
    if (s.contains("selected") && s["selected"].is_string()) plan.selected = s["selected"].get<std::string>();
  }
  ReadLegs(doc, source, plan);
  if (doc.contains("objective") && doc["objective"].is_object() &&
      doc["objective"].contains("smoothness_weight_m_per_deg"))
    plan.smoothness_weight_m_per_deg =
        Finite(doc["objective"]["smoothness_weight_m_per_deg"], source, "objective.smoothness_weight_m_per_deg");
  ReadPredicted(doc, source, plan.predicted);
  if (doc.contains("safety")) plan.safety = ReadSafety(doc["safety"], source);
  if (doc.contains("scene")) {
    plan.scene = ParseSceneJson(doc["scene"].dump(), source + ": key \"scene\"");
    plan.has_scene = true;
  }
  ReadSolver(doc, source, plan.solver);
  CheckContacts(plan, source);
  return plan;
}

}  // namespace tetherplan::planner
