// JSON form of PlantParams: a flat object whose keys are the field names (the dynamic model's
// fields in the same object), with "model" naming which physics reads them.
#include <functional>
#include <nlohmann/json.hpp>
#include <utility>
#include <vector>

#include "tetherplan/model/error.hpp"
#include "tetherplan/model/json_document.hpp"
#include "tetherplan/model/plant_params.hpp"

namespace tetherplan::model {

namespace {

using Json = nlohmann::ordered_json;

// Every numeric field with its key, in declaration order.
std::vector<std::pair<const char*, double PlantParams::*>> NumericFields() {
  return {
      {"physics_rate_hz", &PlantParams::physics_rate_hz},
      {"reel_time_constant_s", &PlantParams::reel_time_constant_s},
      {"airframe_time_constant_s", &PlantParams::airframe_time_constant_s},
      {"max_length_rate_mps", &PlantParams::max_length_rate_mps},
      {"max_elevation_rate_radps", &PlantParams::max_elevation_rate_radps},
      {"max_azimuth_rate_radps", &PlantParams::max_azimuth_rate_radps},
      {"max_length_accel_mps2", &PlantParams::max_length_accel_mps2},
      {"max_angular_accel_radps2", &PlantParams::max_angular_accel_radps2},
      {"min_length_m", &PlantParams::min_length_m},
      {"max_length_m", &PlantParams::max_length_m},
      {"min_elevation_deg", &PlantParams::min_elevation_deg},
      {"max_elevation_deg", &PlantParams::max_elevation_deg},
      {"gust_std_mps", &PlantParams::gust_std_mps},
      {"gust_time_constant_s", &PlantParams::gust_time_constant_s},
      {"length_noise_std_m", &PlantParams::length_noise_std_m},
      {"direction_noise_std_deg", &PlantParams::direction_noise_std_deg},
      {"localisation_drift_std_m", &PlantParams::localisation_drift_std_m},
      {"localisation_drift_time_constant_s", &PlantParams::localisation_drift_time_constant_s},
      {"catenary_sag_deg_per_m", &PlantParams::catenary_sag_deg_per_m},
      {"catenary_residual_fraction", &PlantParams::catenary_residual_fraction},
      {"sensor_fault_time_s", &PlantParams::sensor_fault_time_s},
  };
}

// The dynamic model's fields, in declaration order.
std::vector<std::pair<const char*, double DynamicParams::*>> DynamicFields() {
  return {
      {"mass_kg", &DynamicParams::mass_kg},
      {"thrust_to_weight", &DynamicParams::thrust_to_weight},
      {"max_tilt_deg", &DynamicParams::max_tilt_deg},
      {"attitude_time_constant_s", &DynamicParams::attitude_time_constant_s},
      {"motor_time_constant_s", &DynamicParams::motor_time_constant_s},
      {"drag_area_m2", &DynamicParams::drag_area_m2},
      {"mean_wind_east_mps", &DynamicParams::mean_wind_east_mps},
      {"mean_wind_north_mps", &DynamicParams::mean_wind_north_mps},
      {"velocity_gain_per_s", &DynamicParams::velocity_gain_per_s},
      {"velocity_integral_gain_per_s2", &DynamicParams::velocity_integral_gain_per_s2},
      {"max_speed_mps", &DynamicParams::max_speed_mps},
      {"observer_bandwidth_radps", &DynamicParams::observer_bandwidth_radps},
      {"accel_noise_std_mps2", &DynamicParams::accel_noise_std_mps2},
      {"tension_noise_std_n", &DynamicParams::tension_noise_std_n},
      {"reel_tension_n", &DynamicParams::reel_tension_n},
      {"reel_drum_mass_kg", &DynamicParams::reel_drum_mass_kg},
      {"reel_damping_ns_per_m", &DynamicParams::reel_damping_ns_per_m},
      {"tether_mass_kg_per_m", &DynamicParams::tether_mass_kg_per_m},
  };
}

// The shared fields the dynamic model does not read (its physics has no axis lags, no elevation
// stops and its own catenary).
bool KinematicOnly(const std::string& key) {
  static const char* const kKeys[] = {"reel_time_constant_s",     "airframe_time_constant_s",
                                      "max_angular_accel_radps2", "min_elevation_deg",
                                      "max_elevation_deg",        "catenary_sag_deg_per_m",
                                      "catenary_residual_fraction"};
  for (const char* k : kKeys)
    if (key == k) return true;
  return false;
}

[[noreturn]] void Fail(const std::string& source, const std::string& what) {
  throw Error(ErrorKind::kMalformedInput, source + ": " + what);
}

}  // namespace

PlantParams ParsePlantParamsJson(const std::string& text, const std::string& source) {
  const Json doc = ParseJsonDocument<Json>(text, source);
  if (!doc.is_object()) Fail(source, "plant config must be a JSON object");
  PlantParams params;
  // The model first: which keys are allowed depends on it.
  if (doc.contains("model")) {
    const Json& m = doc["model"];
    if (!m.is_string()) Fail(source, "key \"model\" must be a string");
    const std::string name = m.get<std::string>();
    if (name == "kinematic")
      params.model = PlantModel::kKinematic;
    else if (name == "dynamic")
      params.model = PlantModel::kDynamic;
    else
      Fail(source, "key \"model\" = \"" + name + "\" must be kinematic or dynamic");
  }
  const bool dynamic = params.model == PlantModel::kDynamic;
  const auto fields = NumericFields();
  const auto dynamic_fields = DynamicFields();
  for (const auto& [key, value] : doc.items()) {
    if (key == "model") continue;
    if (dynamic && KinematicOnly(key))
      Fail(source, "key \"" + key + "\" applies to the kinematic model only; this plant is \"dynamic\"");
    if (key == "sensor_fault") {
      if (!value.is_string()) Fail(source, "key \"sensor_fault\" must be a string");
      const std::string s = value.get<std::string>();
      if (s == "none")
        params.sensor_fault = SensorFault::kNone;
      else if (s == "non_finite")
        params.sensor_fault = SensorFault::kNonFinite;
      else if (s == "frozen")
        params.sensor_fault = SensorFault::kFrozen;
      else
        Fail(source, "key \"sensor_fault\" = \"" + s + "\" must be none, non_finite or frozen");
      continue;
    }
    bool known = false;
    for (const auto& [name, member] : fields) {
      if (key != name) continue;
      known = true;
      if (!value.is_number()) Fail(source, "key \"" + key + "\" must be a number");
      params.*member = value.get<double>();
    }
    for (const auto& [name, member] : dynamic_fields) {
      if (key != name) continue;
      known = true;
      if (!dynamic) Fail(source, "key \"" + key + "\" applies to the dynamic model only; add \"model\": \"dynamic\"");
      if (!value.is_number()) Fail(source, "key \"" + key + "\" must be a number");
      params.dynamic.*member = value.get<double>();
    }
    if (!known) Fail(source, "unknown key \"" + key + "\"");
  }
  const std::string why = params.Validate();
  if (!why.empty()) Fail(source, why);
  return params;
}

std::string PlantParamsToJson(const PlantParams& params) {
  Json doc = Json::object();
  const bool dynamic = params.model == PlantModel::kDynamic;
  if (dynamic) doc["model"] = ToString(params.model);
  for (const auto& [name, member] : NumericFields())
    if (!(dynamic && KinematicOnly(name))) doc[name] = params.*member;
  doc["sensor_fault"] = ToString(params.sensor_fault);
  if (dynamic)
    for (const auto& [name, member] : DynamicFields()) doc[name] = params.dynamic.*member;
  return doc.dump(2);
}

}  // namespace tetherplan::model
