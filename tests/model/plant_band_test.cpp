#include "tetherplan/model/plant_band.hpp"

#include <gtest/gtest.h>

#include "tetherplan/model/error.hpp"

namespace tetherplan::model {
namespace {

TEST(PlantBand, NominalFirstEveryPlantValidAndWithinTheFraction) {
  const PlantParams nominal;
  PlantBandOptions o;
  o.plants = 16;
  o.fraction = 0.3;
  o.seed = 5;
  const auto band = PlantBand(nominal, o);
  ASSERT_EQ(band.size(), 16u);
  EXPECT_EQ(band[0].airframe_time_constant_s, nominal.airframe_time_constant_s);
  EXPECT_EQ(band[0].localisation_drift_std_m, nominal.localisation_drift_std_m);
  double lo = 10, hi = 0;
  for (const auto& p : band) {
    EXPECT_TRUE(p.IsValid());
    const double f = p.airframe_time_constant_s / nominal.airframe_time_constant_s;
    EXPECT_GE(f, 0.7 - 1e-12);
    EXPECT_LE(f, 1.3 + 1e-12);
    EXPECT_GE(p.gust_std_mps / nominal.gust_std_mps, 0.7 - 1e-12);
    EXPECT_LE(p.max_azimuth_rate_radps / nominal.max_azimuth_rate_radps, 1.3 + 1e-12);
    EXPECT_EQ(p.max_elevation_deg, nominal.max_elevation_deg);  // geometry is not perturbed
    lo = std::min(lo, f);
    hi = std::max(hi, f);
  }
  // Stratified: 15 perturbed plants span nearly the whole range.
  EXPECT_LT(lo, 0.75);
  EXPECT_GT(hi, 1.25);
  const auto again = PlantBand(nominal, o);
  for (std::size_t k = 0; k < band.size(); ++k) EXPECT_EQ(band[k].gust_std_mps, again[k].gust_std_mps);
  o.seed = 6;
  EXPECT_NE(PlantBand(nominal, o)[1].gust_std_mps, band[1].gust_std_mps);
}

TEST(PlantBand, ADynamicBandAlsoVariesTheAirframeAndKeepsTheSharedDraws) {
  PlantParams nominal;
  nominal.model = PlantModel::kDynamic;
  PlantBandOptions o;
  o.plants = 12;
  const auto band = PlantBand(nominal, o);
  const auto kinematic = PlantBand(PlantParams{}, o);
  double lo = 10, hi = 0;
  for (std::size_t k = 0; k < band.size(); ++k) {
    std::string why;
    EXPECT_TRUE(band[k].IsValid(&why)) << why;
    EXPECT_EQ(band[k].model, PlantModel::kDynamic);
    // The shared fields are drawn first, in the same order: the same factors as a kinematic band.
    EXPECT_EQ(band[k].gust_std_mps, kinematic[k].gust_std_mps);
    const double f = band[k].dynamic.mass_kg / nominal.dynamic.mass_kg;
    EXPECT_GE(f, 0.7 - 1e-12);
    EXPECT_LE(f, 1.3 + 1e-12);
    lo = std::min(lo, f);
    hi = std::max(hi, f);
    EXPECT_EQ(band[k].dynamic.reel_tension_n, nominal.dynamic.reel_tension_n);  // the user's setting
  }
  EXPECT_LT(lo, 0.8);
  EXPECT_GT(hi, 1.2);
  EXPECT_EQ(kinematic[3].dynamic.mass_kg, nominal.dynamic.mass_kg) << "a kinematic band leaves them alone";
}

TEST(PlantBand, ZeroFractionIsTheNominalPlantAndBadOptionsAreUsageErrors) {
  PlantBandOptions o;
  o.fraction = 0.0;
  for (const auto& p : PlantBand(PlantParams{}, o)) EXPECT_EQ(p.reel_time_constant_s, PlantParams{}.reel_time_constant_s);
  o.fraction = 0.9;  // just inside
  EXPECT_NO_THROW(PlantBand(PlantParams{}, o));
  o.fraction = 0.91;  // just outside
  EXPECT_THROW(PlantBand(PlantParams{}, o), Error);
  o.fraction = 0.3;
  o.plants = 0;
  EXPECT_NE(o.Validate().find("plant band size 0"), std::string::npos);
}

// The safety verification's stressed corner: every field at the band's slow, disturbed end at once
// (the Latin hypercube's plants almost never are), and within the band's own ranges.
TEST(StressedCorner, EveryFieldAtTheSlowDisturbedEndAndValid) {
  PlantParams nominal;
  nominal.model = PlantModel::kDynamic;
  const PlantParams c = StressedCorner(nominal, 0.3);
  EXPECT_TRUE(c.IsValid());
  EXPECT_DOUBLE_EQ(c.reel_time_constant_s, 1.3 * nominal.reel_time_constant_s);
  EXPECT_DOUBLE_EQ(c.airframe_time_constant_s, 1.3 * nominal.airframe_time_constant_s);
  for (double PlantParams::*limit :
       {&PlantParams::max_length_rate_mps, &PlantParams::max_elevation_rate_radps, &PlantParams::max_azimuth_rate_radps,
        &PlantParams::max_length_accel_mps2, &PlantParams::max_angular_accel_radps2})
    EXPECT_DOUBLE_EQ(c.*limit, 0.7 * (nominal.*limit));
  for (double PlantParams::*d : {&PlantParams::gust_std_mps, &PlantParams::localisation_drift_std_m,
                                 &PlantParams::direction_noise_std_deg, &PlantParams::length_noise_std_m})
    EXPECT_DOUBLE_EQ(c.*d, 1.3 * (nominal.*d));
  EXPECT_DOUBLE_EQ(c.gust_time_constant_s, 0.7 * nominal.gust_time_constant_s);
  EXPECT_DOUBLE_EQ(c.localisation_drift_time_constant_s, 0.7 * nominal.localisation_drift_time_constant_s);
  EXPECT_DOUBLE_EQ(c.dynamic.mass_kg, 1.3 * nominal.dynamic.mass_kg);
  EXPECT_DOUBLE_EQ(c.dynamic.attitude_time_constant_s, 1.3 * nominal.dynamic.attitude_time_constant_s);
  EXPECT_DOUBLE_EQ(c.dynamic.max_speed_mps, 0.7 * nominal.dynamic.max_speed_mps);
  EXPECT_EQ(c.max_elevation_deg, nominal.max_elevation_deg);  // geometry is not perturbed
  // No fraction, the nominal plant; a fraction outside the band's limits, a usage error.
  EXPECT_EQ(StressedCorner(nominal, 0.0).gust_std_mps, nominal.gust_std_mps);
  EXPECT_NO_THROW(StressedCorner(nominal, 0.9));
  EXPECT_THROW(StressedCorner(nominal, 0.9000001), Error);
  EXPECT_THROW(StressedCorner(nominal, -1e-9), Error);
}

}  // namespace
}  // namespace tetherplan::model
