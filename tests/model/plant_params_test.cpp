#include "tetherplan/model/plant_params.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tetherplan/model/error.hpp"

namespace tetherplan::model {
namespace {

TEST(PlantParams, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(PlantParams{}.IsValid(&why)) << why;
}

TEST(PlantParams, EveryLimitJustInsideAndJustOutside) {
  struct Case {
    double PlantParams::*field;
    double inside, outside;
    const char* name;
  };
  const Case cases[] = {
      {&PlantParams::physics_rate_hz, 100.0, 99.999, "physics_rate_hz"},
      {&PlantParams::reel_time_constant_s, 1e-9, 0.0, "reel_time_constant_s"},
      {&PlantParams::airframe_time_constant_s, 1e-9, -1e-9, "airframe_time_constant_s"},
      {&PlantParams::max_length_rate_mps, 1e-9, 0.0, "max_length_rate_mps"},
      {&PlantParams::min_length_m, 44.999, 45.0, "min_length_m"},
      {&PlantParams::max_elevation_deg, 89.9, 89.90001, "max_elevation_deg"},
      {&PlantParams::min_elevation_deg, 84.999, 85.0, "min_elevation_deg"},
      {&PlantParams::gust_std_mps, 0.0, -1e-12, "gust_std_mps"},
      {&PlantParams::direction_noise_std_deg, 45.0, 45.001, "direction_noise_std_deg"},
      {&PlantParams::catenary_residual_fraction, 1.0, 1.0001, "catenary_residual_fraction"},
      {&PlantParams::localisation_drift_std_m, 0.0, std::numeric_limits<double>::quiet_NaN(),
       "localisation_drift_std_m"},
      {&PlantParams::gust_time_constant_s, 1e-3, std::numeric_limits<double>::infinity(), "gust_time_constant_s"},
  };
  for (const Case& c : cases) {
    PlantParams p;
    p.*c.field = c.inside;
    std::string why;
    EXPECT_TRUE(p.IsValid(&why)) << c.name << " = " << c.inside << ": " << why;
    p.*c.field = c.outside;
    EXPECT_FALSE(p.IsValid(&why)) << c.name << " = " << c.outside;
    EXPECT_NE(why.find(c.name), std::string::npos) << why;
  }
}

TEST(PlantParams, JsonRoundTripAndErrorsNameTheKey) {
  PlantParams p;
  p.gust_std_mps = 0.5;
  p.sensor_fault = SensorFault::kFrozen;
  const PlantParams back = ParsePlantParamsJson(PlantParamsToJson(p), "plant.json");
  EXPECT_EQ(back.gust_std_mps, 0.5);
  EXPECT_EQ(back.sensor_fault, SensorFault::kFrozen);
  EXPECT_EQ(PlantParamsToJson(back), PlantParamsToJson(p));

  auto message = [](const std::string& text) {
    try {
      ParsePlantParamsJson(text, "plant.json");
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kMalformedInput);
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message(R"({"gust_std": 1})").find("unknown key \"gust_std\""), std::string::npos);
  EXPECT_NE(message(R"({"gust_std_mps": "1"})").find("\"gust_std_mps\" must be a number"), std::string::npos);
  EXPECT_NE(message(R"({"min_length_m": 50})").find("min_length_m = 50"), std::string::npos);
  EXPECT_NE(message(R"({"sensor_fault": "gremlins"})").find("sensor_fault"), std::string::npos);
  EXPECT_NE(message(R"([1, 2])").find("JSON object"), std::string::npos);
  EXPECT_NE(message(R"({"gust_std_mps": 1e400})"), "accepted");
  EXPECT_NE(message("{"), "accepted");
}

TEST(PlantParams, DynamicModelLimitsJustInsideAndJustOutside) {
  struct Case {
    double DynamicParams::*field;
    double inside, outside;
    const char* name;
  };
  const Case cases[] = {
      {&DynamicParams::mass_kg, 50.0, 50.001, "mass_kg"},
      {&DynamicParams::max_tilt_deg, 80.0, 80.001, "max_tilt_deg"},
      {&DynamicParams::attitude_time_constant_s, 2e-3, 1.999e-3, "attitude_time_constant_s"},  // 2 steps at 1 kHz
      {&DynamicParams::motor_time_constant_s, 5.0, 5.001, "motor_time_constant_s"},
      {&DynamicParams::drag_area_m2, 0.0, -1e-12, "drag_area_m2"},
      {&DynamicParams::mean_wind_east_mps, -30.0, -30.001, "mean_wind_east_mps"},
      {&DynamicParams::velocity_integral_gain_per_s2, 0.0, -1e-9, "velocity_integral_gain_per_s2"},
      {&DynamicParams::observer_bandwidth_radps, 20.0, 20.001, "observer_bandwidth_radps"},
      {&DynamicParams::reel_tension_n, 0.01, 0.0099, "reel_tension_n"},
      {&DynamicParams::tether_mass_kg_per_m, 0.0, std::numeric_limits<double>::quiet_NaN(), "tether_mass_kg_per_m"},
      // The thrust must lift 1 kg, the reel's 3 N and half of 45 m of 3 g/m tether, with 5 % margin.
      {&DynamicParams::thrust_to_weight, 1.45, 1.44, "thrust_to_weight"},
  };
  for (const Case& c : cases) {
    PlantParams p;
    p.model = PlantModel::kDynamic;
    p.dynamic.*c.field = c.inside;
    std::string why;
    EXPECT_TRUE(p.IsValid(&why)) << c.name << " = " << c.inside << ": " << why;
    p.dynamic.*c.field = c.outside;
    EXPECT_FALSE(p.IsValid(&why)) << c.name << " = " << c.outside;
    EXPECT_NE(why.find(c.name), std::string::npos) << why;
  }
  // The kinematic model does not read them.
  PlantParams k;
  k.dynamic.mass_kg = -1.0;
  EXPECT_TRUE(k.IsValid());
}

TEST(PlantParams, JsonNamesTheModelAndRejectsKeysTheModelDoesNotRead) {
  const PlantParams d = ParsePlantParamsJson(R"({"model": "dynamic", "mass_kg": 1.5, "gust_std_mps": 0.1})", "d.json");
  EXPECT_EQ(d.model, PlantModel::kDynamic);
  EXPECT_EQ(d.dynamic.mass_kg, 1.5);
  EXPECT_EQ(d.gust_std_mps, 0.1);
  EXPECT_EQ(ParsePlantParamsJson(R"({"model": "kinematic"})", "k.json").model, PlantModel::kKinematic);
  EXPECT_EQ(ParsePlantParamsJson("{}", "k.json").model, PlantModel::kKinematic);
  // Round trip, and the kinematic form is unchanged (no "model" key written for it).
  EXPECT_EQ(PlantParamsToJson(ParsePlantParamsJson(PlantParamsToJson(d), "d.json")), PlantParamsToJson(d));
  EXPECT_EQ(PlantParamsToJson(PlantParams{}).find("\"model\""), std::string::npos);
  EXPECT_EQ(PlantParamsToJson(d).find("airframe_time_constant_s"), std::string::npos);

  auto message = [](const std::string& text) {
    try {
      ParsePlantParamsJson(text, "plant.json");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message(R"({"model": "quantum"})").find("\"model\" = \"quantum\" must be kinematic or dynamic"),
            std::string::npos);
  EXPECT_NE(message(R"({"model": 2})").find("\"model\" must be a string"), std::string::npos);
  EXPECT_NE(message(R"({"mass_kg": 1.5})").find("\"mass_kg\" applies to the dynamic model only"), std::string::npos);
  EXPECT_NE(message(R"({"model": "dynamic", "max_elevation_deg": 80})").find("applies to the kinematic model only"),
            std::string::npos);
  EXPECT_NE(message(R"({"model": "dynamic", "mass_kg": "heavy"})").find("\"mass_kg\" must be a number"),
            std::string::npos);
  EXPECT_NE(message(R"({"model": "dynamic", "thrust_to_weight": 1.1})").find("plant.json: thrust_to_weight = 1.1"),
            std::string::npos);
}

}  // namespace
}  // namespace tetherplan::model
