#include "tetherplan/viewer/flight_files.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string_view>

#include "tetherplan/model/error.hpp"
#include "tetherplan/model/json_document.hpp"
#include "tetherplan/model/number_text.hpp"
#include "tetherplan/planner/path_io.hpp"

namespace tetherplan::viewer {

namespace {

[[noreturn]] void Fail(const std::string& message) { throw Error(ErrorKind::kMalformedInput, message); }

std::vector<std::string_view> Split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t from = 0;
  while (true) {
    const auto comma = line.find(',', from);
    out.push_back(line.substr(from, comma == std::string_view::npos ? std::string_view::npos : comma - from));
    if (comma == std::string_view::npos) return out;
    from = comma + 1;
  }
}

// A whole non-negative integer within [0, limit].
bool ParseIndex(std::string_view text, long limit, long* value) {
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, *value);
  return ec == std::errc() && ptr == end && *value >= 0 && *value <= limit;
}

constexpr long kMaxTrial = 100000000;
// Far beyond any tether (the scene's max_length is at most a few hundred metres) and any flight,
// but well inside what the page's millimetres and milliseconds can hold.
constexpr double kMaxCoordinateM = 100000.0;
constexpr double kMaxTimeS = 10000000.0;
constexpr long kMaxWaypoint = 100000000;
const std::set<std::string> kStatuses{"completed", "timeout", "stuck", "fault", "collision"};

}  // namespace

std::vector<TrialView> ParseTrajectoryCsv(const std::string& text, const std::string& source) {
  std::string_view rest(text);
  if (rest.substr(0, 3) == "\xEF\xBB\xBF") rest.remove_prefix(3);  // a UTF-8 BOM
  long line_number = 0;
  auto next_line = [&](std::string_view* line) {
    if (rest.empty()) return false;
    const auto nl = rest.find('\n');
    *line = rest.substr(0, nl);
    rest = nl == std::string_view::npos ? std::string_view() : rest.substr(nl + 1);
    if (!line->empty() && line->back() == '\r') line->remove_suffix(1);
    ++line_number;
    return true;
  };
  std::string_view header;
  if (!next_line(&header)) Fail(source + ": empty: a trajectory CSV starts with its header (trial,t,x,y,z,...)");
  const std::vector<std::string_view> names = Split(header);
  const std::vector<std::string> required{"trial", "t", "x", "y", "z", "x_sensed", "y_sensed", "z_sensed",
                                          "mode", "waypoint"};
  std::map<std::string, std::size_t> column;
  for (std::size_t c = 0; c < names.size(); ++c) {
    const std::string name(names[c]);
    if (!column.emplace(name, c).second) Fail(source + ":1: column '" + name + "' appears twice");
  }
  std::vector<std::size_t> at;
  for (const auto& r : required) {
    const auto it = column.find(r);
    if (it == column.end()) Fail(source + ":1: no column '" + r + "' (the trajectory CSV of tetherplan simulate)");
    at.push_back(it->second);
  }

  std::map<long, TrialView> trials;
  std::string_view line;
  while (next_line(&line)) {
    if (line.empty()) continue;
    const std::vector<std::string_view> fields = Split(line);
    const std::string where = source + ":" + std::to_string(line_number);
    if (fields.size() != names.size())
      Fail(where + ": " + std::to_string(fields.size()) + " fields, the header has " + std::to_string(names.size()));
    long trial = 0, waypoint = 0;
    if (!ParseIndex(fields[at[0]], kMaxTrial, &trial))
      Fail(where + ": trial '" + std::string(fields[at[0]]) + "' is not an integer within [0, " +
           std::to_string(kMaxTrial) + "]");
    double v[7];
    for (int k = 0; k < 7; ++k) {
      const std::string token(fields[at[1 + k]]);
      if (planner::ParseFiniteDouble(token, &v[k]) != planner::NumberStatus::kOk)
        Fail(where + ": " + required[1 + k] + " '" + token + "' is not a finite number");
    }
    if (v[0] < 0.0 || v[0] > kMaxTimeS)
      Fail(where + ": t " + std::string(fields[at[1]]) + " s is outside [0, " + std::to_string(static_cast<long>(kMaxTimeS)) +
           "] s");
    for (int k = 1; k < 7; ++k)
      if (std::abs(v[k]) > kMaxCoordinateM)
        Fail(where + ": " + required[1 + k] + " " + std::string(fields[at[1 + k]]) + " m is beyond +-" +
             std::to_string(static_cast<long>(kMaxCoordinateM)) + " m of the reel");
    control::FlightSample s;
    s.t_s = v[0];
    s.position = model::Vec3(v[1], v[2], v[3]);
    s.sensed_position = model::Vec3(v[4], v[5], v[6]);
    const std::string mode(fields[at[8]]);
    if (!control::ParsePrimitive(mode.c_str(), &s.mode))
      Fail(where + ": mode '" + mode + "' is not position or velocity");
    if (!ParseIndex(fields[at[9]], kMaxWaypoint, &waypoint))
      Fail(where + ": waypoint '" + std::string(fields[at[9]]) + "' is not an integer within [0, " +
           std::to_string(kMaxWaypoint) + "]");
    s.waypoint = static_cast<int>(waypoint);
    TrialView& t = trials[trial];
    t.trial = static_cast<int>(trial);
    if (!t.record.samples.empty() && s.t_s < t.record.samples.back().t_s)
      Fail(where + ": t " + std::string(fields[at[1]]) + " s is before the trial's previous sample (" +
           std::to_string(t.record.samples.back().t_s) + " s): each trial's rows are in time order");
    t.record.samples.push_back(s);
  }
  if (trials.empty()) Fail(source + ": no samples after the header");
  std::vector<TrialView> out;
  for (auto& [number, t] : trials) {
    t.record.time_s = t.record.samples.back().t_s;
    out.push_back(std::move(t));
  }
  return out;
}

std::vector<TrialView> ParseMetricsJson(const std::string& text, const std::string& source) {
  const nlohmann::json doc = model::ParseJsonDocument<nlohmann::json>(text, source);
  if (!doc.is_object() || !doc.contains("trials") || !doc["trials"].is_array())
    Fail(source + ": \"trials\": expected an array of trials (the metrics JSON of tetherplan simulate)");
  std::vector<TrialView> out;
  std::set<long> seen;
  for (std::size_t i = 0; i < doc["trials"].size(); ++i) {
    const auto& j = doc["trials"][i];
    const std::string key = "trials[" + std::to_string(i) + "]";
    if (!j.is_object()) Fail(source + ": " + key + ": expected an object");
    auto number = [&](const char* name, bool required) {
      if (!j.contains(name)) {
        if (required) Fail(source + ": " + key + "." + name + ": missing");
        return std::numeric_limits<double>::quiet_NaN();
      }
      const auto& v = j[name];
      if (!v.is_number() || !std::isfinite(v.get<double>()))
        Fail(source + ": " + key + "." + name + ": expected a finite number, got " + v.dump());
      if (v.get<double>() < 0.0) Fail(source + ": " + key + "." + name + ": " + v.dump() + " < 0");
      return v.get<double>();
    };
    TrialView t;
    if (!j.contains("trial") || !j["trial"].is_number_integer() || j["trial"].get<long>() < 0 ||
        j["trial"].get<long>() > kMaxTrial)
      Fail(source + ": " + key + ".trial: expected an integer within [0, " + std::to_string(kMaxTrial) + "]");
    t.trial = j["trial"].get<int>();
    if (!seen.insert(t.trial).second) Fail(source + ": " + key + ".trial: trial " + std::to_string(t.trial) + " twice");
    if (!j.contains("completed") || !j["completed"].is_boolean()) Fail(source + ": " + key + ".completed: expected true or false");
    if (!j.contains("status") || !j["status"].is_string() || kStatuses.count(j["status"].get<std::string>()) == 0)
      Fail(source + ": " + key + ".status: expected one of completed, timeout, stuck, fault, collision");
    t.has_status = true;
    t.completed = j["completed"].get<bool>();
    t.status = j["status"].get<std::string>();
    if (t.completed != (t.status == "completed"))
      Fail(source + ": " + key + ": completed " + (t.completed ? "true" : "false") + " but status " + t.status);
    t.has_metrics = true;
    t.metrics.trial = t.trial;
    t.metrics.completed = t.completed;
    t.metrics.status = t.status;
    t.metrics.time_s = number("time_s", true);
    t.metrics.cross_track_error_mean_m = number("cross_track_error_mean_m", true);
    t.metrics.cross_track_error_max_m = number("cross_track_error_max_m", true);
    t.metrics.angular_difference_mean_deg = number("angular_difference_mean_deg", true);
    t.metrics.objective = number("objective", false);
    if (j.contains("clearance")) {
      const auto& c = j["clearance"];
      if (!c.is_object()) Fail(source + ": " + key + ".clearance: expected an object");
      auto clearance = [&](const char* name) {
        if (!c.contains(name) || c[name].is_null()) return planner::ClearanceQuantiles::kNone;
        if (!c[name].is_number() || !std::isfinite(c[name].get<double>()))
          Fail(source + ": " + key + ".clearance." + name + ": expected a finite number or null, got " + c[name].dump());
        return c[name].get<double>();
      };
      t.uav_clearance_m = clearance("uav_clearance_m");
      t.tether_clearance_m = clearance("tether_clearance_m");
    }
    out.push_back(std::move(t));
  }
  return out;
}

std::vector<TrialView> JoinMetrics(std::vector<TrialView> trajectory, const std::vector<TrialView>& metrics) {
  std::map<int, const TrialView*> by_trial;
  for (const auto& m : metrics) by_trial[m.trial] = &m;
  std::set<int> drawn;
  for (TrialView& t : trajectory) {
    drawn.insert(t.trial);
    const auto it = by_trial.find(t.trial);
    if (it == by_trial.end()) continue;
    control::FlightRecord record = std::move(t.record);
    t = *it->second;
    t.record = std::move(record);
  }
  for (const auto& m : metrics)
    if (drawn.count(m.trial) == 0) trajectory.push_back(m);
  std::sort(trajectory.begin(), trajectory.end(), [](const TrialView& a, const TrialView& b) { return a.trial < b.trial; });
  return trajectory;
}

using model::Fixed;

std::string TrajectoryCsv(const std::vector<control::FlightRecord>& records) {
  std::string out =
      "trial,t,x,y,z,x_sensed,y_sensed,z_sensed,length,elevation,azimuth,mode,waypoint,"
      "length_rate_cmd,elevation_rate_cmd,azimuth_rate_cmd\n";
  std::size_t rows = 0;
  for (const auto& r : records) rows += r.samples.size();
  out.reserve(out.size() + rows * 140);
  for (std::size_t t = 0; t < records.size(); ++t) {
    const std::string trial = std::to_string(t);
    for (const auto& s : records[t].samples) {
      out += trial;
      const double values[] = {s.t_s,
                               s.position.x(),
                               s.position.y(),
                               s.position.z(),
                               s.sensed_position.x(),
                               s.sensed_position.y(),
                               s.sensed_position.z(),
                               s.tether.length,
                               s.tether.elevation,
                               s.tether.azimuth};
      for (double v : values) {
        out += ',';
        out += Fixed(v, 6);
      }
      out += ',';
      out += control::ToString(s.mode);
      out += ',';
      out += std::to_string(s.waypoint);
      for (double v : {s.command.length, s.command.elevation, s.command.azimuth}) {
        out += ',';
        out += Fixed(v, 6);
      }
      out += '\n';
    }
  }
  return out;
}


}  // namespace tetherplan::viewer
