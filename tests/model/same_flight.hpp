// Two plants flown with the same commands end in the same state, bit for bit: the test that a
// plant's contact machinery leaves a plant without contact edges as it was (plant_test.cpp,
// dynamic_plant_test.cpp).
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "tetherplan/model/plant.hpp"

namespace tetherplan::model {

inline void ExpectTheSameFlightBitForBit(Plant& a, Plant& b, int steps) {
  for (int k = 0; k < steps; ++k) {
    const TetherState u{0.1 * std::sin(0.01 * k), 0.05, -0.1};
    a.Command(u);
    b.Command(u);
    a.Step();
    b.Step();
  }
  const Vec3 pa = a.Position(), pb = b.Position();
  EXPECT_EQ(std::memcmp(&pa, &pb, sizeof pa), 0);
  const SensorReading ra = a.Sense(), rb = b.Sense();
  EXPECT_EQ(std::memcmp(&ra.tether, &rb.tether, sizeof ra.tether), 0);
}

}  // namespace tetherplan::model
