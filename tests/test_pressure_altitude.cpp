#include <gtest/gtest.h>

#include "munes/baro/pressure_altitude.hpp"

using namespace munes::baro;

TEST(PressureAltitude, HandWorkedValues) {
  // 44330 * (1 - (100000/101325)^(1/5.255)): ln(0.986923)/5.255 = -0.0025048,
  // 1 - exp(-0.0025048) = 0.0025017, times 44330 = 110.90 m.
  EXPECT_NEAR(altitude_from_pressure(100000.0, 101325.0), 110.90, 0.01);
  EXPECT_DOUBLE_EQ(altitude_from_pressure(101325.0, 101325.0), 0.0);
  // Near sea level 1 Pa is about 0.083 m.
  EXPECT_NEAR(altitude_from_pressure(101324.0, 101325.0), 0.0832, 0.0005);
}

TEST(PressureAltitude, RoundTripWithinOneMillimetre) {
  for (double ref : {95000.0, 101325.0, 103000.0})
    for (double z = -50.0; z <= 200.0; z += 3.64)
      EXPECT_NEAR(altitude_from_pressure(pressure_from_altitude(z, ref), ref), z, 1e-3);
}
