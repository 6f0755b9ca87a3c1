// JSON form of PlantParams: a flat object whose keys are the field names.
#include <functional>
#include <nlohmann/json.hpp>
#include <utility>
#include <vector>

#include "tetherplan/model/error.hpp"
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

[[noreturn]] void Fail(const std::string& source, const std::string& what) {
  throw Error(ErrorKind::kMalformedInput, source + ": " + what);
}

}  // namespace

PlantParams ParsePlantParamsJson(const std::string& text, const std::string& source) {
  Json doc;
  try {
    doc = Json::parse(text);
  } catch (const Json::exception& e) {  // parse_error, and out_of_range for 1e400
    Fail(source, std::string("invalid JSON: ") + e.what());
  }
  if (!doc.is_object()) Fail(source, "plant config must be a JSON object");
  PlantParams params;
  const auto fields = NumericFields();
  for (const auto& [key, value] : doc.items()) {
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
    if (!known) Fail(source, "unknown key \"" + key + "\"");
  }
  const std::string why = params.Validate();
  if (!why.empty()) Fail(source, why);
  return params;
}

std::string PlantParamsToJson(const PlantParams& params) {
  Json doc = Json::object();
  for (const auto& [name, member] : NumericFields()) doc[name] = params.*member;
  doc["sensor_fault"] = ToString(params.sensor_fault);
  return doc.dump(2);
}

}  // namespace tetherplan::model
