// Eq. 1 with mu_P the mean of the last N samples, P_ref the start window.
#include <gtest/gtest.h>

#include "munes/baro/altimeter.hpp"
#include "munes/baro/pressure_altitude.hpp"
#include "munes/baro/pressure_unit.hpp"
#include "munes/core/error.hpp"

using namespace munes;
using namespace munes::baro;

TEST(Altimeter, MeanOfTheLastNSamplesAgainstTheStartWindow) {
  AltimeterParams p;
  p.window_samples = 100;
  p.max_window_s = 0;  // samples only
  Altimeter altimeter(p);
  const double p0 = 101000.0, p1 = 100900.0;
  int t = 0;
  // The first 100 samples alternate around p0: P_ref is their mean, p0.
  for (; t < 100; ++t) EXPECT_FALSE(altimeter.update({t * 0.01, p0 + (t % 2 ? 5.0 : -5.0)}));
  for (int k = 1; k <= 100; ++k, ++t) {
    const auto a = altimeter.update({t * 0.01, p1});
    ASSERT_TRUE(a);
    // After k samples of p1 the window holds 100 - k of the old ones.
    double old_sum = 0;
    for (int j = k; j < 100; ++j) old_sum += p0 + (j % 2 ? 5.0 : -5.0);
    const double mu = (old_sum + k * p1) / 100.0;
    EXPECT_NEAR(a->altitude_m, altitude_from_pressure(mu, p0), 1e-9) << k;
  }
  ASSERT_TRUE(altimeter.reference_pa());
  EXPECT_DOUBLE_EQ(*altimeter.reference_pa(), p0);
  // 100 Pa lower at this level: 8.4 m up (Eq. 1 by hand: 44330 * (1 - (1009/1010)^0.19029)).
  EXPECT_NEAR(altitude_from_pressure(altimeter.mean_pressure_pa(), p0), 8.35, 0.01);
}

TEST(Altimeter, TimeLimitKeepsA1HzLogFromBeingAveragedOver100Seconds) {
  AltimeterParams p;  // 100 samples, at most 1 s
  const std::vector<PressureSample> samples{
      {0, 101000}, {1, 101000}, {2, 100990}, {3, 100960}, {4, 100960}};
  const std::vector<AltitudeSample> a = altitudes_from_pressure(samples, p);
  ASSERT_EQ(a.size(), samples.size());
  EXPECT_DOUBLE_EQ(a[0].altitude_m, 0.0);
  // At t = 3 the window is {t=2, t=3}: mean 100975.
  EXPECT_NEAR(a[3].altitude_m, altitude_from_pressure(100975.0, 101000.0), 1e-9);
  EXPECT_NEAR(a[4].altitude_m, altitude_from_pressure(100960.0, 101000.0), 1e-9);
}

TEST(Altimeter, KnownReferenceIsUsedFromTheFirstSample) {
  Altimeter altimeter;
  altimeter.set_reference(101325.0);
  const auto a = altimeter.update({0.0, 100000.0});
  ASSERT_TRUE(a);
  EXPECT_NEAR(a->altitude_m, 110.90, 0.01);
}

TEST(PressureUnit, PaHpaKpa) {
  EXPECT_DOUBLE_EQ(pascal_per_unit(parse_pressure_unit("Pa")), 1.0);
  EXPECT_DOUBLE_EQ(pascal_per_unit(parse_pressure_unit("hPa")), 100.0);
  EXPECT_DOUBLE_EQ(pascal_per_unit(parse_pressure_unit("mbar")), 100.0);
  EXPECT_DOUBLE_EQ(pascal_per_unit(parse_pressure_unit("KPA")), 1000.0);
  EXPECT_THROW(parse_pressure_unit("psi"), InputError);
}
