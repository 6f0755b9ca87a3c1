#include "tetherplan/viewer/view_page.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string_view>
#include <utility>
#include <vector>

#include "tetherplan/model/error.hpp"
#include "tetherplan/model/tether_chain.hpp"
#include "tetherplan/planner/contact_chain.hpp"
#include "tetherplan/planner/contact_plan.hpp"
#include "tetherplan/planner/flight_judgement.hpp"
#include "tetherplan/version.hpp"

namespace tetherplan::viewer {

namespace assets {
extern const char* const kPageHtml;
extern const char* const kViewerCss;
extern const char* const kViewerJs;
extern const char* const kThreeCore;
extern const char* const kThreeModule;
extern const char* const kOrbitControls;
extern const char* const kThreeVersion;
}  // namespace assets

namespace {

using Json = nlohmann::ordered_json;
using model::Vec3;

// Millimetres and milliseconds are finer than the page can show, and keep it small.
double Milli(double v) { return std::round(v * 1000.0) / 1000.0; }
Json NumberOrNull(double v) { return std::isfinite(v) ? Json(Milli(v)) : Json(nullptr); }
Json Point(const Vec3& p) { return Json::array({Milli(p.x()), Milli(p.y()), Milli(p.z())}); }

std::string Base64(std::string_view in) {
  static const char* const kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const unsigned v = static_cast<unsigned char>(in[i]) << 16 | static_cast<unsigned char>(in[i + 1]) << 8 |
                       static_cast<unsigned char>(in[i + 2]);
    out += kAlphabet[v >> 18 & 63];
    out += kAlphabet[v >> 12 & 63];
    out += kAlphabet[v >> 6 & 63];
    out += kAlphabet[v & 63];
  }
  if (i < in.size()) {
    unsigned v = static_cast<unsigned char>(in[i]) << 16;
    if (i + 1 < in.size()) v |= static_cast<unsigned char>(in[i + 1]) << 8;
    out += kAlphabet[v >> 18 & 63];
    out += kAlphabet[v >> 12 & 63];
    out += i + 1 < in.size() ? kAlphabet[v >> 6 & 63] : '=';
    out += '=';
  }
  return out;
}

std::string DataUrl(const char* script) { return "data:text/javascript;base64," + Base64(script); }

// JSON inside <script>: '<', '>' and '&' only occur in strings, where \u escapes are the same text.
std::string ScriptSafe(const std::string& json) {
  std::string out;
  out.reserve(json.size());
  for (char c : json) {
    if (c == '<')
      out += "\\u003c";
    else if (c == '>')
      out += "\\u003e";
    else if (c == '&')
      out += "\\u0026";
    else
      out += c;
  }
  return out;
}

std::string HtmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// The template with each marker replaced by its value, markers in the order they appear: a value
// (a title, say) is never searched for the markers after it.
std::string Fill(const std::string& page, const std::vector<std::pair<std::string, std::string>>& values) {
  std::string out;
  std::size_t from = 0;
  for (const auto& [marker, value] : values) {
    const auto at = page.find(marker, from);
    if (at == std::string::npos) throw Error(ErrorKind::kInternal, "view page template: no " + marker);
    out.append(page, from, at - from);
    out += value;
    from = at + marker.size();
  }
  out.append(page, from, std::string::npos);
  return out;
}

Json SceneJson(const planner::Scene& s) {
  Json j;
  j["min_length_m"] = s.min_length_m;
  j["max_length_m"] = s.max_length_m;
  j["singular_cone_half_angle_deg"] = s.singular_cone_half_angle_deg;
  j["min_height_m"] = s.min_height_m;
  j["uav_radius_m"] = s.uav_radius_m;
  Json obstacles = Json::array();
  for (const auto& o : s.obstacles) {
    if (o.type == planner::Obstacle::Type::kBox)
      obstacles.push_back({{"type", "box"}, {"min", Point(o.min)}, {"max", Point(o.max)}});
    else
      obstacles.push_back({{"type", "cylinder"}, {"base", Point(o.base)}, {"radius", Milli(o.radius)},
                           {"height", Milli(o.height)}});
  }
  j["obstacles"] = obstacles;
  return j;
}

Json PlanJson(const planner::Plan& plan, const planner::Scene& scene) {
  Json j;
  j["controller"] = control::ToString(plan.controller);
  j["spacing"] = plan.spacing.kind == planner::SpacingSpec::Kind::kOptimized
                     ? std::string("optimized")
                     : "uniform:" + Json(plan.spacing.interval_m).dump();
  j["selected"] = plan.selected;
  j["planning"] = planner::ToString(plan.planning);
  Json reference = Json::array();
  for (const Vec3& p : plan.reference)
    for (int k = 0; k < 3; ++k) reference.push_back(Milli(p[k]));
  j["reference"] = reference;
  Json waypoints = Json::array();
  for (const auto& w : plan.waypoints) {
    Json wj = {{"p", Point(w.position)},
               {"mode", control::ToString(w.mode)},
               {"acceptance_radius", Milli(w.acceptance_radius_m)},
               {"speed", Milli(w.speed_mps)}};
    // A contact plan's waypoint: its planned chain, the reel's side first (only where it has one,
    // so that a page without contacts is as it was).
    if (!w.contacts.empty()) {
      Json chain = Json::array();
      for (const control::TetherContact& c : w.contacts)
        for (int k = 0; k < 3; ++k) chain.push_back(Milli(c.at[k]));
      wj["contacts"] = chain;
    }
    waypoints.push_back(std::move(wj));
  }
  j["waypoints"] = waypoints;
  // The edges the plan wraps round (where its contacts slide), only for a plan with contacts.
  if (planner::HasContacts(plan.waypoints)) {
    const std::vector<model::ContactEdge> edges = planner::ContactEdges(scene);
    Json wrapped = Json::array();
    for (int e : planner::PlannedEdges(plan.waypoints))
      if (e >= 0 && static_cast<std::size_t>(e) < edges.size())
        wrapped.push_back({{"edge", e}, {"a", Point(edges[static_cast<std::size_t>(e)].a)},
                           {"b", Point(edges[static_cast<std::size_t>(e)].b)}});
    j["contact_edges"] = wrapped;
  }
  const auto& p = plan.predicted;
  j["predicted"] = {{"cross_track_error_m", NumberOrNull(p.cross_track_error_m)},
                    {"angular_difference_deg", NumberOrNull(p.angular_difference_deg)},
                    {"objective", NumberOrNull(p.objective)},
                    {"completion_rate", NumberOrNull(p.completion_rate)},
                    {"trials", p.trials}};
  j["detours"] = plan.detours.size();
  // The plan's own verification flights (safety_verification.hpp), where it has them.
  j["safety_uav_clearance_min_m"] = plan.safety.has ? NumberOrNull(plan.safety.uav.min) : Json(nullptr);
  j["safety_tether_clearance_min_m"] = plan.safety.has ? NumberOrNull(plan.safety.tether.min) : Json(nullptr);
  return j;
}

// A contact plan's flight replayed through the plant's tether model (model::WrappedTether round
// the scene's edges), from the plan's first chain along the flown positions: `each` is called
// with every sample's index and the tether's contacts there.  A record read from a trajectory
// file has no contacts of its own; the view draws and judges the ones this gives (the plant
// follows the tether every physics step, this every logged sample: the same wraps but for a
// sweep shorter than a sample's).
template <typename Each>
void ReplayTether(const control::FlightRecord& record, const planner::Plan& plan,
                  const std::vector<model::ContactEdge>& edges, Each&& each) {
  const auto& samples = record.samples;
  if (samples.empty()) return;
  model::WrappedTether tether(edges);
  std::vector<int> first;
  for (const control::TetherContact& c : plan.waypoints.front().contacts) first.push_back(c.edge);
  auto known = [&](int e) { return e >= 0 && static_cast<std::size_t>(e) < edges.size(); };
  if (std::all_of(first.begin(), first.end(), known))
    tether.ResetWrapped(samples.front().position, first);
  else
    tether.Reset(samples.front().position);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    if (k > 0) tether.MoveTo(samples[k].position);
    each(k, tether);
  }
}

// The contacts at each of the samples kept: flat [x, y, z, ...] per sample, the reel's side first.
Json FlownChains(const control::FlightRecord& record, const planner::Plan& plan,
                 const std::vector<model::ContactEdge>& edges, int stride) {
  Json chains = Json::array();
  const std::size_t last = record.samples.size() - 1;
  ReplayTether(record, plan, edges, [&](std::size_t k, const model::WrappedTether& tether) {
    if (k % static_cast<std::size_t>(stride) != 0 && k != last) return;
    Json flat = Json::array();
    for (const Vec3& c : tether.chain().contacts)
      for (int i = 0; i < 3; ++i) flat.push_back(Milli(c[i]));
    chains.push_back(std::move(flat));
  });
  return chains;
}

// A record without contacts of its own (read from a trajectory file) given the replayed ones:
// each sample's virtual reel and count, and the wraps and unwraps as events, so that
// planner::AssessFlight judges it with the wrapped tether.
void AddReplayedContacts(control::FlightRecord& record, const planner::Plan& plan,
                         const std::vector<model::ContactEdge>& edges) {
  std::vector<int> held;
  std::vector<Vec3> at;
  ReplayTether(record, plan, edges, [&](std::size_t k, const model::WrappedTether& tether) {
    control::FlightSample& sample = record.samples[k];
    const std::vector<int>& now = tether.wrapped();
    std::size_t common = 0;
    while (common < held.size() && common < now.size() && held[common] == now[common]) ++common;
    for (std::size_t i = held.size(); i-- > common;) record.contact_events.push_back({sample.t_s, held[i], false, at[i]});
    for (std::size_t i = common; i < now.size(); ++i)
      record.contact_events.push_back({sample.t_s, now[i], true, tether.chain().contacts[i]});
    held = now;
    at = tether.chain().contacts;
    sample.reel = tether.chain().VirtualReel();
    sample.contacts = static_cast<int>(now.size());
  });
}

}  // namespace

std::string ViewOptions::Validate() const {
  if (max_samples < 2) return "max_samples " + std::to_string(max_samples) + " must be at least 2";
  return "";
}

std::string ThreeJsVersion() {
  std::string v = assets::kThreeVersion;
  while (!v.empty() && (v.back() == '\n' || v.back() == '\r')) v.pop_back();
  return v;
}

TrialView TrialViewOf(const control::FlightRecord& record, const control::TrialMetrics& metrics) {
  TrialView v;
  v.trial = metrics.trial;
  v.record = record;
  v.has_status = true;
  v.status = metrics.status;
  v.completed = metrics.completed;
  v.has_metrics = true;
  v.metrics = metrics;
  return v;
}

std::vector<TrialView> TrialViewsOf(const planner::JudgedFlights& flights) {
  std::vector<TrialView> out;
  for (std::size_t t = 0; t < flights.records.size(); ++t) {
    TrialView v = TrialViewOf(flights.records[t], flights.metrics[t]);
    v.uav_clearance_m = flights.safety[t].uav_clearance_m;
    v.tether_clearance_m = flights.safety[t].tether_clearance_m;
    out.push_back(std::move(v));
  }
  return out;
}

void ComputeMissingFigures(ViewInput& input) {
  // A contact plan's flights read without their contacts are judged with the replayed ones.
  const bool contacts = !input.plan.waypoints.empty() && planner::HasContacts(input.plan.waypoints);
  const std::vector<model::ContactEdge> edges =
      contacts ? planner::ContactEdges(input.scene) : std::vector<model::ContactEdge>{};
  const std::vector<int> planned = contacts ? planner::PlannedEdges(input.plan.waypoints) : std::vector<int>{};
  for (TrialView& t : input.trials) {
    if (t.record.samples.empty()) continue;
    if (!t.has_metrics && !input.plan.reference.empty()) {
      const control::TrialMetrics m = control::EvaluateTrial(t.trial, t.record, input.plan.reference,
                                                             input.plan.smoothness_weight_m_per_deg);
      t.metrics.cross_track_error_mean_m = m.cross_track_error_mean_m;
      t.metrics.cross_track_error_max_m = m.cross_track_error_max_m;
      t.metrics.angular_difference_mean_deg = m.angular_difference_mean_deg;
      t.metrics.objective = m.objective;
      t.metrics.time_s = t.record.samples.back().t_s - t.record.samples.front().t_s;
      t.has_metrics = true;
    }
    if (contacts && t.record.contact_events.empty()) AddReplayedContacts(t.record, input.plan, edges);
    if (t.uav_clearance_m == planner::ClearanceQuantiles::kNone &&
        t.tether_clearance_m == planner::ClearanceQuantiles::kNone && !input.scene.obstacles.empty()) {
      const planner::FlightSafety s = planner::AssessFlight(t.record, input.scene, planned);
      t.uav_clearance_m = s.uav_clearance_m;
      t.tether_clearance_m = s.tether_clearance_m;
    }
  }
}

std::string ViewPageHtml(const ViewInput& input, const ViewOptions& options, ViewSummary* summary) {
  if (const std::string e = options.Validate(); !e.empty()) throw Error(ErrorKind::kUsage, "view: " + e);
  ViewSummary sum;
  for (const auto& t : input.trials) sum.samples += static_cast<std::int64_t>(t.record.samples.size());
  sum.stride = static_cast<int>(std::max<std::int64_t>(1, (sum.samples + options.max_samples - 1) / options.max_samples));
  sum.trials = static_cast<int>(input.trials.size());

  Json data;
  data["title"] = input.title;
  data["subtitle"] = input.subtitle;
  data["frame"] = "reel frame: x east, y up, z north (m)";
  data["scene"] = SceneJson(input.scene);
  data["plan"] = PlanJson(input.plan, input.scene);

  Json trials = Json::array();
  Json notes = Json::array();
  const bool contacts = !input.plan.waypoints.empty() && planner::HasContacts(input.plan.waypoints);
  const std::vector<model::ContactEdge> edges =
      contacts ? planner::ContactEdges(input.scene) : std::vector<model::ContactEdge>{};
  int with_status = 0, completed = 0, with_metrics = 0;
  double cte = 0.0, cte_max = 0.0, ang = 0.0, objective = 0.0;
  double uav_min = planner::ClearanceQuantiles::kNone, tether_min = planner::ClearanceQuantiles::kNone;
  for (const TrialView& t : input.trials) {
    Json j;
    j["trial"] = t.trial;
    j["status"] = t.has_status ? Json(t.status) : Json(nullptr);
    j["completed"] = t.has_status ? Json(t.completed) : Json(nullptr);
    j["time_s"] = t.has_metrics ? NumberOrNull(t.metrics.time_s) : Json(nullptr);
    j["cross_track_error_mean_m"] = t.has_metrics ? NumberOrNull(t.metrics.cross_track_error_mean_m) : Json(nullptr);
    j["cross_track_error_max_m"] = t.has_metrics ? NumberOrNull(t.metrics.cross_track_error_max_m) : Json(nullptr);
    j["angular_difference_mean_deg"] =
        t.has_metrics ? NumberOrNull(t.metrics.angular_difference_mean_deg) : Json(nullptr);
    j["clearance_m"] = NumberOrNull(std::min(t.uav_clearance_m, t.tether_clearance_m));
    // Every stride-th sample and the last: where the flight ended is always drawn.
    Json time = Json::array(), truth = Json::array(), sensed = Json::array();
    const auto& samples = t.record.samples;
    for (std::size_t k = 0; k < samples.size(); ++k) {
      if (k % static_cast<std::size_t>(sum.stride) != 0 && k + 1 != samples.size()) continue;
      time.push_back(Milli(samples[k].t_s));
      for (int c = 0; c < 3; ++c) truth.push_back(Milli(samples[k].position[c]));
      for (int c = 0; c < 3; ++c) sensed.push_back(Milli(samples[k].sensed_position[c]));
      ++sum.samples_kept;
    }
    j["t"] = time;
    j["truth"] = truth;
    j["sensed"] = sensed;
    if (contacts) j["chain"] = FlownChains(t.record, input.plan, edges, sum.stride);
    trials.push_back(j);

    if (t.has_status) {
      ++with_status;
      completed += t.completed ? 1 : 0;
    }
    if (t.has_metrics) {
      ++with_metrics;
      cte += t.metrics.cross_track_error_mean_m;
      cte_max += t.metrics.cross_track_error_max_m;
      ang += t.metrics.angular_difference_mean_deg;
      objective += t.metrics.objective;
    }
    uav_min = std::min(uav_min, t.uav_clearance_m);
    tether_min = std::min(tether_min, t.tether_clearance_m);
  }
  data["trials"] = trials;
  const double n = std::max(1, with_metrics);
  Json measured;
  measured["source"] = input.measured_source;
  measured["trials"] = static_cast<int>(input.trials.size());
  measured["completed"] = with_status == static_cast<int>(input.trials.size()) && with_status > 0 ? Json(completed)
                                                                                                    : Json(nullptr);
  measured["cross_track_error_mean_m"] = with_metrics ? NumberOrNull(cte / n) : Json(nullptr);
  measured["cross_track_error_max_m"] = with_metrics ? NumberOrNull(cte_max / n) : Json(nullptr);
  measured["angular_difference_mean_deg"] = with_metrics ? NumberOrNull(ang / n) : Json(nullptr);
  measured["objective"] = with_metrics ? NumberOrNull(objective / n) : Json(nullptr);
  measured["uav_clearance_min_m"] = NumberOrNull(uav_min);
  measured["tether_clearance_min_m"] = NumberOrNull(tether_min);
  data["measured"] = measured;
  data["decimation"] = {{"samples", sum.samples},
                        {"kept", sum.samples_kept},
                        {"stride", sum.stride},
                        {"rate_hz", 120.0 / sum.stride}};
  if (input.scene.obstacles.empty()) notes.push_back("No obstacles in the scene: the clearances are empty.");
  if (contacts)
    notes.push_back("The plan's tether wraps round obstacle edges: its contact points are drawn at each waypoint, and "
                    "each flight's tether through the contacts the plant's tether model gives its flown positions.");
  if (with_status < static_cast<int>(input.trials.size()))
    notes.push_back("Trials without a status were read from a trajectory alone (add --metrics).");
  data["notes"] = notes;

  Json imports;
  imports["imports"] = {{"three", DataUrl(assets::kThreeModule)},
                        {"three/core", DataUrl(assets::kThreeCore)},
                        {"three/addons/controls/OrbitControls.js", DataUrl(assets::kOrbitControls)}};

  const std::string page = Fill(assets::kPageHtml,
                                {{"@GENERATOR@", std::string("tetherplan ") + kVersion + ", three.js " + ThreeJsVersion()},
                                 {"@TITLE@", HtmlEscape(input.title)},
                                 {"@STYLE@", assets::kViewerCss},
                                 {"@DATA@", ScriptSafe(data.dump())},
                                 {"@IMPORTMAP@", imports.dump()},
                                 {"@SCRIPT@", assets::kViewerJs}});
  sum.bytes = page.size();
  if (summary != nullptr) *summary = sum;
  return page;
}

}  // namespace tetherplan::viewer
