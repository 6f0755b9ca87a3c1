#include "tetherplan/campaign/campaign.hpp"

#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tetherplan/model/error.hpp"
#include "tetherplan/model/json_document.hpp"
#include "tetherplan/model/kinematics.hpp"
#include "tetherplan/model/plant_band.hpp"
#include "tetherplan/model/random.hpp"
#include "tetherplan/planner/path_io.hpp"
#include "tetherplan/planner/scene.hpp"
#include "tetherplan/planner/spacing.hpp"

namespace tetherplan::campaign {

namespace {

using Json = nlohmann::ordered_json;

[[noreturn]] void Fail(const std::string& source, const std::string& what) {
  throw Error(ErrorKind::kMalformedInput, source + ": " + what);
}

std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

using model::OnlyKeys;

const Json& ObjectAt(const Json& parent, const char* key, const std::string& source, const std::string& where) {
  const Json& v = parent.at(key);
  if (!v.is_object()) Fail(source, "key \"" + where + key + "\" must be an object");
  return v;
}

std::string StringAt(const Json& parent, const char* key, const std::string& source, const std::string& where) {
  const Json& v = parent.at(key);
  if (!v.is_string()) Fail(source, "key \"" + where + key + "\" must be a string");
  return v.get<std::string>();
}

// An optional "model" key: kinematic (also when absent) or dynamic.
model::PlantModel ModelAt(const Json& p, const std::string& source, const std::string& where) {
  if (!p.contains("model")) return model::PlantModel::kKinematic;
  const std::string m = StringAt(p, "model", source, where);
  if (m != "kinematic" && m != "dynamic")
    Fail(source, "key \"" + where + "model\" = \"" + m + "\" must be kinematic or dynamic");
  return m == "dynamic" ? model::PlantModel::kDynamic : model::PlantModel::kKinematic;
}

// A "planning" key (present): auto or off.
planner::PlanningMode PlanningAt(const Json& p, const std::string& source, const std::string& where) {
  const std::string m = StringAt(p, "planning", source, where);
  planner::PlanningMode mode = planner::PlanningMode::kAuto;
  if (!planner::ParsePlanningMode(m.c_str(), &mode))
    Fail(source, "key \"" + where + "planning\" = \"" + m + "\" must be auto or off");
  return mode;
}

// A path entry's own "scene" (the contract's scene JSON: limits, cone, obstacles) and "planning".
void PathOptions(const Json& p, const std::string& source, const std::string& where, CampaignPath* cp) {
  if (p.contains("scene")) {
    ObjectAt(p, "scene", source, where);
    cp->scene = planner::ParseSceneJson(p["scene"].dump(), source + " (" + where + "scene)");
    cp->has_scene = true;
  }
  if (p.contains("planning")) {
    cp->planning = PlanningAt(p, source, where);
    cp->has_planning = true;
  }
}

double NumberAt(const Json& parent, const char* key, double lo, double hi, const std::string& source,
                const std::string& where) {
  const Json& v = parent.at(key);
  if (!v.is_number()) Fail(source, "key \"" + where + key + "\" must be a number");
  const double x = v.get<double>();
  if (!(std::isfinite(x) && x >= lo && x <= hi))
    Fail(source, "key \"" + where + key + "\" = " + Num(x) + " must be within [" + Num(lo) + ", " + Num(hi) + "]");
  return x;
}

std::int64_t IntegerAt(const Json& parent, const char* key, std::int64_t lo, std::int64_t hi, const std::string& source,
                       const std::string& where) {
  const Json& v = parent.at(key);
  if (!v.is_number_integer() && !v.is_number_unsigned())
    Fail(source, "key \"" + where + key + "\" must be an integer");
  const double x = v.get<double>();
  if (!(x >= static_cast<double>(lo) && x <= static_cast<double>(hi)))
    Fail(source, "key \"" + where + key + "\" = " + Num(x) + " must be within [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  return v.get<std::int64_t>();
}

std::uint64_t SeedAt(const Json& parent, const char* key, const std::string& source, const std::string& where) {
  const Json& v = parent.at(key);
  if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<std::int64_t>() >= 0))
    Fail(source, "key \"" + where + key + "\" must be a non-negative integer");
  return v.get<std::uint64_t>();
}

// A [lo, hi] pair within [min, max].
std::pair<double, double> RangeAt(const Json& parent, const char* key, double min, double max,
                                  const std::string& source, const std::string& where) {
  const Json& v = parent.at(key);
  if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number())
    Fail(source, "key \"" + where + key + "\" must be [low, high]");
  const double lo = v[0].get<double>(), hi = v[1].get<double>();
  if (!(std::isfinite(lo) && std::isfinite(hi) && lo >= min && hi <= max && lo <= hi))
    Fail(source, "key \"" + where + key + "\" = [" + Num(lo) + ", " + Num(hi) + "] must satisfy " + Num(min) +
                     " <= low <= high <= " + Num(max));
  return {lo, hi};
}

std::string Resolve(const std::string& file, const std::string& base_dir) {
  std::filesystem::path p(file);
  if (p.is_relative() && !base_dir.empty()) p = std::filesystem::path(base_dir) / p;
  std::error_code ec;
  const std::filesystem::path absolute = std::filesystem::absolute(p, ec);
  return (ec ? p : absolute).lexically_normal().string();
}

double Uniform(model::Rng& rng, double lo, double hi) { return lo + (hi - lo) * rng.Uniform01(); }

// Random corners within the limits: a first corner in the tether shell, then legs in random
// directions whose end stays within it (rejection sampling, bounded).
model::Polyline GeneratePath(const Json& g, std::uint64_t seed, const std::string& source, const std::string& where) {
  const auto corners = RangeAt(g, "corners", 2, 50, source, where);
  const auto length = RangeAt(g, "length_m", 0.5, 45.0, source, where);
  const auto elevation = RangeAt(g, "elevation_deg", 0.0, 89.0, source, where);
  const auto leg = RangeAt(g, "leg_m", 0.1, 90.0, source, where);
  const double min_height = g.contains("min_height_m") ? NumberAt(g, "min_height_m", 0.0, 45.0, source, where) : 1.0;
  model::Rng rng(seed);
  const int lo = static_cast<int>(std::ceil(corners.first)), hi = static_cast<int>(std::floor(corners.second));
  if (lo > hi) Fail(source, "key \"" + where + "corners\" holds no integer");
  auto inside = [&](const model::Vec3& p) {
    const model::TetherState q = model::ToTether(p).state;
    const double e = q.elevation * model::kRadToDeg;
    return q.length >= length.first && q.length <= length.second && e >= elevation.first && e <= elevation.second &&
           p.y() >= min_height;
  };
  for (int attempt = 0; attempt < 1000; ++attempt) {
    const int n = lo + static_cast<int>(rng.NextU64() % static_cast<std::uint64_t>(hi - lo + 1));
    model::Polyline path;
    for (int tries = 0; tries < 100 && path.empty(); ++tries) {
      const model::TetherState q{Uniform(rng, length.first, length.second),
                                 Uniform(rng, elevation.first, elevation.second) * model::kDegToRad,
                                 Uniform(rng, -model::kPi, model::kPi)};
      const model::Vec3 p = model::ToCartesian(q);
      if (inside(p)) path.push_back(p);
    }
    while (!path.empty() && static_cast<int>(path.size()) < n) {
      bool placed = false;
      for (int tries = 0; tries < 100 && !placed; ++tries) {
        // A uniformly random direction (Marsaglia), a length within the leg range.
        const double z = Uniform(rng, -1.0, 1.0), a = Uniform(rng, -model::kPi, model::kPi);
        const double r = std::sqrt(1.0 - z * z);
        const model::Vec3 next =
            path.back() + Uniform(rng, leg.first, leg.second) * model::Vec3(r * std::cos(a), z, r * std::sin(a));
        if (inside(next)) {
          path.push_back(next);
          placed = true;
        }
      }
      if (!placed) break;
    }
    if (static_cast<int>(path.size()) == n) {
      // Rounded to the millimetre, as a user's file would be: the same numbers in every report.
      for (auto& p : path)
        for (int k = 0; k < 3; ++k) p[k] = std::round(p[k] * 1000.0) / 1000.0;
      return path;
    }
  }
  Fail(source, "key \"" + where + "\": no path of those limits found in 1000 attempts (legs too long for the shell?)");
}

// A plant from {"name": ..., "model": ...}, {"file": ...}.
model::PlantParams PlantFrom(const Json& p, const std::string& base_dir, const std::string& source,
                             const std::string& where, std::string* name, Json* canonical) {
  if (p.contains("file")) {
    OnlyKeys(p, {"file", "name"}, source, where);
    const std::string file = Resolve(StringAt(p, "file", source, where), base_dir);
    (*canonical)["file"] = file;
    *name = p.contains("name") ? StringAt(p, "name", source, where)
                               : std::filesystem::path(file).stem().string();
    return model::ParsePlantParamsJson(planner::ReadTextFile(file), file);
  }
  OnlyKeys(p, {"name", "model"}, source, where);
  model::PlantParams params;
  params.model = ModelAt(p, source, where);
  *name = p.contains("name") ? StringAt(p, "name", source, where) : std::string(model::ToString(params.model));
  return params;
}

}  // namespace

// Names go into CSV cells: no commas, quotes or line breaks.
static std::string CellSafe(std::string s) {
  for (char& ch : s)
    if (ch == ',' || ch == '"' || ch == '\n' || ch == '\r') ch = '_';
  return s;
}

const std::vector<std::string>& MetricNames() {
  static const std::vector<std::string> names = {
      "time_s",          "cross_track_error_mean_m", "cross_track_error_max_m", "angular_difference_mean_deg",
      "objective",       "uav_clearance_min_m",      "tether_clearance_min_m",  "ground_clearance_m",
      "length_margin_m"};
  return names;
}

std::int64_t Campaign::Combinations() const {
  return static_cast<std::int64_t>(paths.size()) * static_cast<std::int64_t>(controllers.size()) *
         static_cast<std::int64_t>(spacings.size()) * static_cast<std::int64_t>(plants.size());
}

FlightKey KeyOf(const Campaign& c, std::int64_t flight) {
  FlightKey k;
  std::int64_t rest = flight;
  k.trial = static_cast<int>(rest % c.trials);
  rest /= c.trials;
  k.plant = static_cast<int>(rest % static_cast<std::int64_t>(c.plants.size()));
  rest /= static_cast<std::int64_t>(c.plants.size());
  k.spacing = static_cast<int>(rest % static_cast<std::int64_t>(c.spacings.size()));
  rest /= static_cast<std::int64_t>(c.spacings.size());
  k.controller = static_cast<int>(rest % static_cast<std::int64_t>(c.controllers.size()));
  k.path = static_cast<int>(rest / static_cast<std::int64_t>(c.controllers.size()));
  return k;
}

std::uint64_t FlightSeed(const Campaign& c, std::int64_t flight) {
  return model::DeriveSeed(c.seed, static_cast<std::uint64_t>(flight));
}

namespace {

// "paths": files, inline corners, generated polylines.
void ReadPaths(const Json& doc, const std::string& source, const std::string& base_dir, Campaign& c, Json& canonical) {
  if (!doc.contains("paths")) Fail(source, "key \"paths\" is required");
  const Json& paths = doc["paths"];
  if (!paths.is_array() || paths.empty()) Fail(source, "key \"paths\" must be a non-empty array");
  for (std::size_t i = 0; i < paths.size(); ++i) {
    const std::string where = "paths[" + std::to_string(i) + "].";
    const Json& p = paths[i];
    if (!p.is_object()) Fail(source, "key \"paths[" + std::to_string(i) + "]\" must be an object");
    if (p.contains("file")) {
      OnlyKeys(p, {"file", "name", "scene", "planning"}, source, where);
      const std::string file = Resolve(StringAt(p, "file", source, where), base_dir);
      canonical["paths"][i]["file"] = file;
      CampaignPath cp;
      cp.name = p.contains("name") ? StringAt(p, "name", source, where) : std::filesystem::path(file).stem().string();
      cp.origin = file;
      cp.corners = planner::ParsePathCsv(planner::ReadTextFile(file), file);
      PathOptions(p, source, where, &cp);
      c.paths.push_back(cp);
    } else if (p.contains("corners")) {
      OnlyKeys(p, {"corners", "name", "scene", "planning"}, source, where);
      const Json& corners = p["corners"];
      if (!corners.is_array() || corners.size() < 2) Fail(source, "key \"" + where + "corners\" must hold >= 2 points");
      CampaignPath cp;
      cp.name = p.contains("name") ? StringAt(p, "name", source, where) : "path" + std::to_string(i);
      cp.origin = "inline";
      for (const Json& q : corners) {
        if (!q.is_array() || q.size() != 3 || !q[0].is_number() || !q[1].is_number() || !q[2].is_number())
          Fail(source, "key \"" + where + "corners\" must hold [x, y, z] points");
        const model::Vec3 v(q[0].get<double>(), q[1].get<double>(), q[2].get<double>());
        if (!v.allFinite()) Fail(source, "key \"" + where + "corners\" holds a non-finite coordinate");
        cp.corners.push_back(v);
      }
      PathOptions(p, source, where, &cp);
      c.paths.push_back(cp);
    } else if (p.contains("generate")) {
      OnlyKeys(p, {"generate"}, source, where);
      const Json& g = ObjectAt(p, "generate", source, where);
      const std::string gw = where + "generate.";
      OnlyKeys(g, {"count", "seed", "corners", "length_m", "elevation_deg", "leg_m", "min_height_m"}, source, gw);
      for (const char* k : {"count", "corners", "length_m", "elevation_deg", "leg_m"})
        if (!g.contains(k)) Fail(source, "key \"" + gw + k + "\" is required");
      const auto count = IntegerAt(g, "count", 1, 1000000, source, gw);
      const std::uint64_t seed = g.contains("seed") ? SeedAt(g, "seed", source, gw) : c.seed;
      for (std::int64_t k = 0; k < count; ++k) {
        CampaignPath cp;
        cp.name = "gen" + std::to_string(i) + "_" + std::to_string(k);
        cp.origin = "generated";
        cp.corners = GeneratePath(g, model::DeriveSeed(seed, static_cast<std::uint64_t>(k)), source, gw);
        c.paths.push_back(cp);
      }
    } else {
      Fail(source, "key \"paths[" + std::to_string(i) + "]\" needs \"file\", \"corners\" or \"generate\"");
    }
  }
}

// "controllers", "spacings", "planning".
void ReadFactors(const Json& doc, const std::string& source, Campaign& c) {
  if (doc.contains("controllers")) {
    const Json& v = doc["controllers"];
    if (!v.is_array() || v.empty()) Fail(source, "key \"controllers\" must be a non-empty array");
    for (const Json& s : v) {
      control::ControllerKind k;
      if (!s.is_string() || !control::ParseControllerKind(s.get<std::string>().c_str(), &k))
        Fail(source, "key \"controllers\": " + s.dump() + " is not position, velocity or composite");
      c.controllers.push_back(k);
    }
  } else {
    c.controllers = {control::ControllerKind::kComposite};
  }
  if (doc.contains("spacings")) {
    const Json& v = doc["spacings"];
    if (!v.is_array() || v.empty()) Fail(source, "key \"spacings\" must be a non-empty array");
    for (const Json& s : v) {
      if (!s.is_string()) Fail(source, "key \"spacings\" must hold strings");
      try {
        (void)planner::ParseSpacingSpec(s.get<std::string>());
      } catch (const Error& e) {
        Fail(source, std::string("key \"spacings\": ") + e.what());
      }
      c.spacings.push_back(s.get<std::string>());
    }
  } else {
    c.spacings = {"optimized"};
  }
  if (doc.contains("planning")) c.planning = PlanningAt(doc, source, "");
}

// plants[i]'s "sample": `count` plants of a model, from its Latin-hypercube band and/or per-field
// distributions.
void SamplePlants(const Json& p, const std::string& source, const std::string& where, std::size_t i, Campaign& c) {
  OnlyKeys(p, {"sample"}, source, where);
  const Json& s = ObjectAt(p, "sample", source, where);
  const std::string sw = where + "sample.";
  OnlyKeys(s, {"model", "count", "seed", "fraction", "fields"}, source, sw);
  if (!s.contains("count")) Fail(source, "key \"" + sw + "count\" is required");
  const int count = static_cast<int>(IntegerAt(s, "count", 1, 999, source, sw));
  const std::uint64_t seed = s.contains("seed") ? SeedAt(s, "seed", source, sw) : c.seed;
  model::PlantParams nominal;
  nominal.model = ModelAt(s, source, sw);
  // The Latin-hypercube band of PlantBand around the model's nominal plant (element 0, the
  // nominal itself, is not part of the sample).
  std::vector<model::PlantParams> drawn(static_cast<std::size_t>(count), nominal);
  if (s.contains("fraction")) {
    model::PlantBandOptions band;
    band.plants = count + 1;
    band.fraction = NumberAt(s, "fraction", 0.0, 0.9, source, sw);
    band.seed = seed;
    const auto b = model::PlantBand(nominal, band);
    for (int k = 0; k < count; ++k) drawn[static_cast<std::size_t>(k)] = b[static_cast<std::size_t>(k) + 1];
  }
  // Per-field distributions, drawn per plant from the sample's own stream, applied through
  // the plant JSON reader so that a field name or a drawn value out of its limits is named.
  std::vector<std::vector<std::pair<std::string, double>>> varied(static_cast<std::size_t>(count));
  if (s.contains("fields")) {
    const Json& fields = ObjectAt(s, "fields", source, sw);
    model::Rng rng(model::DeriveSeed(seed, 0x6669656c64ull));  // "field"
    for (int k = 0; k < count; ++k) {
      Json plant_doc = nlohmann::ordered_json::parse(model::PlantParamsToJson(drawn[static_cast<std::size_t>(k)]));
      for (const auto& [name, dist] : fields.items()) {
        const std::string fw = sw + "fields." + name + ".";
        if (!dist.is_object() || dist.size() != 1 || !(dist.contains("uniform") || dist.contains("normal")))
          Fail(source, "key \"" + sw + "fields." + name + "\" must be {\"uniform\": [lo, hi]} or {\"normal\": [mean, std]}");
        const bool uniform = dist.contains("uniform");
        double value;
        if (uniform) {
          const auto ab = RangeAt(dist, "uniform", -1e9, 1e9, source, fw);
          value = Uniform(rng, ab.first, ab.second);
        } else {
          const Json& n = dist["normal"];
          if (!n.is_array() || n.size() != 2 || !n[0].is_number() || !n[1].is_number() ||
              !std::isfinite(n[0].get<double>()) || !(n[1].get<double>() >= 0.0 && std::isfinite(n[1].get<double>())))
            Fail(source, "key \"" + fw + "normal\" must be [mean, std] with std >= 0");
          value = n[0].get<double>() + n[1].get<double>() * rng.StandardNormal();
        }
        if (!plant_doc.contains(name))
          Fail(source, "key \"" + sw + "fields\": \"" + name + "\" is not a field of the " +
                           model::ToString(nominal.model) + " plant");
        plant_doc[name] = value;
        varied[static_cast<std::size_t>(k)].push_back({name, value});
      }
      try {
        drawn[static_cast<std::size_t>(k)] = model::ParsePlantParamsJson(plant_doc.dump(), source);
      } catch (const Error& e) {
        Fail(source, "key \"" + sw + "fields\": plant " + std::to_string(k) + " of the sample: " + e.what());
      }
    }
  } else if (s.contains("fraction")) {
    for (int k = 0; k < count; ++k) {
      const model::PlantParams& q = drawn[static_cast<std::size_t>(k)];
      varied[static_cast<std::size_t>(k)] = {{"gust_std_mps", q.gust_std_mps},
                                             {"localisation_drift_std_m", q.localisation_drift_std_m},
                                             {"max_azimuth_rate_radps", q.max_azimuth_rate_radps},
                                             {"max_length_rate_mps", q.max_length_rate_mps}};
    }
  }
  for (int k = 0; k < count; ++k) {
    CampaignPlant cp;
    cp.name = std::string(model::ToString(nominal.model)) + std::to_string(i) + "_" + std::to_string(k);
    cp.params = drawn[static_cast<std::size_t>(k)];
    cp.varied = varied[static_cast<std::size_t>(k)];
    c.plants.push_back(cp);
  }
}

// "plan_plant" and "plants".
void ReadPlants(const Json& doc, const std::string& source, const std::string& base_dir, Campaign& c, Json& canonical) {
  if (doc.contains("plan_plant")) {
    std::string ignored;
    Json canon = doc["plan_plant"];
    c.plan_plant = PlantFrom(ObjectAt(doc, "plan_plant", source, ""), base_dir, source, "plan_plant.", &ignored, &canon);
    canonical["plan_plant"] = canon;
  }
  if (doc.contains("plants")) {
    const Json& plants = doc["plants"];
    if (!plants.is_array() || plants.empty()) Fail(source, "key \"plants\" must be a non-empty array");
    for (std::size_t i = 0; i < plants.size(); ++i) {
      const std::string where = "plants[" + std::to_string(i) + "].";
      if (!plants[i].is_object()) Fail(source, "key \"plants[" + std::to_string(i) + "]\" must be an object");
      const Json& p = plants[i];
      if (!p.contains("sample")) {
        CampaignPlant cp;
        Json canon = p;
        cp.params = PlantFrom(p, base_dir, source, where, &cp.name, &canon);
        canonical["plants"][i] = canon;
        c.plants.push_back(cp);
        continue;
      }
      SamplePlants(p, source, where, i, c);
    }
  } else {
    c.plants.push_back({"default", model::PlantParams{}, {}});
  }
}

// "metrics": the columns kept, in MetricNames() order.
void ReadMetrics(const Json& doc, const std::string& source, Campaign& c) {
  if (doc.contains("metrics")) {
    const Json& v = doc["metrics"];
    if (!v.is_array()) Fail(source, "key \"metrics\" must be an array");
    for (const std::string& name : MetricNames())
      for (const Json& m : v)
        if (m.is_string() && m.get<std::string>() == name) c.metrics.push_back(name);
    for (const Json& m : v) {
      bool known = false;
      for (const std::string& name : MetricNames()) known = known || (m.is_string() && m.get<std::string>() == name);
      if (!known) Fail(source, "key \"metrics\": " + m.dump() + " is not a metric (docs/campaigns.md lists them)");
    }
  } else {
    c.metrics = MetricNames();
  }
}

}  // namespace

Campaign ParseCampaignJson(const std::string& text, const std::string& source, const std::string& base_dir) {
  const Json doc = model::ParseJsonDocument<Json>(text, source);
  if (!doc.is_object()) Fail(source, "a campaign must be a JSON object");
  OnlyKeys(doc, {"name", "seed", "trials", "flights", "paths", "controllers", "spacings", "planning", "safety_trials", "plan_plant",
                 "plants", "metrics"},
           source, "");
  Campaign c;
  Json canonical = doc;
  try {
    if (doc.contains("name")) c.name = StringAt(doc, "name", source, "");
    if (doc.contains("seed")) c.seed = SeedAt(doc, "seed", source, "");
    if (doc.contains("trials")) c.trials = static_cast<int>(IntegerAt(doc, "trials", 1, 10000000, source, ""));
    if (doc.contains("safety_trials"))
      c.safety_trials = static_cast<int>(IntegerAt(doc, "safety_trials", 0, 100000, source, ""));

    ReadPaths(doc, source, base_dir, c, canonical);
    ReadFactors(doc, source, c);
    ReadPlants(doc, source, base_dir, c, canonical);
    ReadMetrics(doc, source, c);
  } catch (const Json::exception& e) {
    Fail(source, std::string("wrong type: ") + e.what());
  }
  if (c.Slots() > 100000000LL)
    Fail(source, "the campaign has " + std::to_string(c.Slots()) + " flights; the limit is 10^8");
  if (doc.contains("flights")) {
    const std::int64_t n = IntegerAt(doc, "flights", 1, 100000000, source, "");
    // "flights" trims the last trial: within (combinations x (trials - 1), combinations x trials].
    const std::int64_t lo = c.Combinations() * (c.trials - 1) + 1, hi = c.Slots();
    if (n < lo || n > hi)
      Fail(source, "key \"flights\" = " + std::to_string(n) + " must be within [" + std::to_string(lo) + ", " +
                       std::to_string(hi) + "] for its " + std::to_string(c.trials) + " trials of " +
                       std::to_string(c.Combinations()) + " combinations");
    c.flights_limit = n == hi ? 0 : n;
  }
  for (auto& p : c.paths) p.name = CellSafe(p.name);
  for (auto& p : c.plants) p.name = CellSafe(p.name);
  c.canonical = canonical.dump(2) + "\n";
  return c;
}

void SetFlights(Campaign& c, std::int64_t flights) {
  const std::int64_t combinations = c.Combinations();
  const std::int64_t per = (flights + combinations - 1) / combinations;
  if (flights < 1 || per > 10000000 || flights > 100000000LL)
    throw Error(ErrorKind::kUsage, "--flights " + std::to_string(flights) + " must be within [1, 10^8]");
  Override(c, static_cast<int>(per), c.seed);
  c.flights_limit = flights == c.Slots() ? 0 : flights;
  Json doc = Json::parse(c.canonical);
  if (c.flights_limit > 0)
    doc["flights"] = flights;
  else
    doc.erase("flights");
  c.canonical = doc.dump(2) + "\n";
}

void Override(Campaign& c, int trials, std::uint64_t seed) {
  c.trials = trials;
  c.seed = seed;
  Json doc = Json::parse(c.canonical);
  doc["seed"] = seed;
  doc["trials"] = trials;
  c.canonical = doc.dump(2) + "\n";
}

bool IsBuiltinCampaign(const std::string& name) {
  return name == "robustness" || name == "robustness-dynamic" || name == "paper" || name == "optimizer";
}

namespace {

// The built-in campaigns' files (bench --campaign NAME).
constexpr const char* kPaperCampaign = R"({
  "name": "paper",
  "seed": 1,
  "trials": 3,
  "paths": [
    {"name": "path1", "corners": [[1.5, 1.0, -1.5], [1.5, 1.0, 1.5], [-1.5, 2.0, 1.5]]},
    {"name": "path2", "corners": [[1.06, 1.5, 1.06], [-1.06, 1.5, -1.06]]}
  ],
  "controllers": ["position", "velocity", "composite"],
  "spacings": ["uniform:0.2", "uniform:0.5", "uniform:1", "uniform:1.5", "uniform:3"],
  "planning": "off",
  "plants": [{"name": "default"}]
}
)";

constexpr const char* kRobustnessCampaign = R"({
  "name": "robustness",
  "seed": 1,
  "trials": 1,
  "paths": [
    {"generate": {"count": 1000, "seed": 11, "corners": [2, 4], "length_m": [1.5, 12],
                  "elevation_deg": [10, 75], "leg_m": [1, 6], "min_height_m": 1.0}}
  ],
  "controllers": ["position", "velocity", "composite"],
  "spacings": ["optimized", "uniform:0.5"],
  "planning": "off",
  "plants": [
    {"name": "default"},
    {"name": "dynamic", "model": "dynamic"},
    {"sample": {"model": "kinematic", "count": 7, "seed": 21, "fraction": 0.3}},
    {"sample": {"model": "dynamic", "count": 8, "seed": 22, "fraction": 0.3}}
  ]
}
)";

// The robustness suite's kind of paths with plans made for the dynamic plant (`plan --plant`),
// flown in it and in 8 dynamic plants 30 % off: what a change to the dynamic model or to the
// optimiser does to the plans made for that plant, paired flight by flight (the robustness suite's
// plans are all made for the kinematic plant).  300 of its paths and the default controller:
// 2 700 flights, 60 s on 2 cores (docs/optimizer.md, eleventh round).
constexpr const char* kRobustnessDynamicCampaign = R"({
  "name": "robustness-dynamic",
  "seed": 1,
  "trials": 1,
  "paths": [
    {"generate": {"count": 300, "seed": 11, "corners": [2, 4], "length_m": [1.5, 12],
                  "elevation_deg": [10, 75], "leg_m": [1, 6], "min_height_m": 1.0}}
  ],
  "controllers": ["composite"],
  "spacings": ["optimized"],
  "planning": "off",
  "plan_plant": {"name": "dynamic", "model": "dynamic"},
  "plants": [
    {"name": "dynamic", "model": "dynamic"},
    {"sample": {"model": "dynamic", "count": 8, "seed": 22, "fraction": 0.3}}
  ]
}
)";

// The optimizer suite's missions (OptimizerMissions in suites.hpp; the test
// BuiltinCampaigns.FlyTheSuitesMissions checks that they agree) as a campaign: every plan the
// suite compares, flown in the default plant and three within +-30 %.  The suite itself also picks the
// best uniform plan in hindsight on held-apart seeds; a campaign reports every plan per factor.
constexpr const char* kOptimizerCampaign = R"({
  "name": "optimizer",
  "seed": 1,
  "trials": 10,
  "paths": [
    {"name": "path1", "corners": [[1.5, 1.0, -1.5], [1.5, 1.0, 1.5], [-1.5, 2.0, 1.5]]},
    {"name": "path2", "corners": [[1.06, 1.5, 1.06], [-1.06, 1.5, -1.06]], "planning": "off"},
    {"name": "square", "corners": [[2, 1, 2], [2, 1, -2], [-2, 1, -2], [-2, 1, 2], [2, 1, 2]]},
    {"name": "outdoor_leg", "corners": [[-10, 8, 25], [10, 8, 25], [4, 14, 18]]},
    {"name": "zigzag", "corners": [[-2, 1.2, 1.5], [-1, 1.2, 2.5], [0, 1.2, 1.5], [1, 1.2, 2.5], [2, 1.2, 1.5]]},
    {"name": "near_apex", "corners": [[1.5, 2, -0.5], [-0.5, 2, 1.5]]},
    {"name": "climb", "corners": [[1.5, 0.6, 0.5], [3, 3.5, 1.5], [0.5, 3.5, 3]]},
    {"name": "obstacle", "corners": [[-1.5, 1, 1], [1.5, 1, 1]],
     "scene": {"singular_cone_half_angle_deg": 12, "uav_radius": 0.2,
               "obstacles": [{"type": "box", "min": [-0.4, 0, 0.6], "max": [0.4, 1.8, 1.4]}]}}
  ],
  "controllers": ["position", "velocity", "composite"],
  "spacings": ["optimized", "uniform:0.2", "uniform:0.5", "uniform:1", "uniform:1.5", "uniform:3"],
  "planning": "auto",
  "safety_trials": 200,
  "plants": [
    {"name": "default"},
    {"sample": {"model": "kinematic", "count": 3, "seed": 31, "fraction": 0.3}}
  ]
}
)";

}  // namespace

std::string BuiltinCampaignJson(const std::string& name) {
  if (name == "paper") return kPaperCampaign;
  if (name == "robustness") return kRobustnessCampaign;
  if (name == "robustness-dynamic") return kRobustnessDynamicCampaign;
  if (name == "optimizer") return kOptimizerCampaign;
  throw Error(ErrorKind::kUsage,
              "'" + name + "' is not a built-in campaign (paper, optimizer, robustness, robustness-dynamic)");
}

}  // namespace tetherplan::campaign
