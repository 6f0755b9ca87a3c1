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

}  // namespace
}  // namespace tetherplan::model
