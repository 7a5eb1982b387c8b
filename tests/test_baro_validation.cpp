// Bad pressure samples are rejected and counted, never used.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "munes/baro/baro_pipeline.hpp"
#include "munes/baro/sample_validation.hpp"
#include "munes/core/error.hpp"

using namespace munes;
using namespace munes::baro;

namespace {
std::vector<PressureSample> steady(int n, double p = 101000.0, double rate_hz = 1.0) {
  std::vector<PressureSample> s;
  for (int i = 0; i < n; ++i) s.push_back({i / rate_hz, p});
  return s;
}
}  // namespace

TEST(SampleValidation, EachKindOfBadSampleIsCountedOnce) {
  std::vector<PressureSample> s = steady(20);
  s[3].pressure_pa = std::numeric_limits<double>::quiet_NaN();
  s[5].pressure_pa = 0.0;
  s[7].pressure_pa = -101000.0;
  s[9].pressure_pa = 20000.0;    // 20 kPa: absurd
  s[11].pressure_pa = 130000.0;  // 130 kPa: absurd
  s[13].pressure_pa += 5000.0;   // a 50 hPa spike
  s[15].stamp = s[14].stamp;     // repeated time
  s[17].stamp = 2.0;             // time going back
  SampleReport r;
  const std::vector<PressureSample> kept = validate_pressure(s, {}, r);
  EXPECT_EQ(r.not_finite, 1u);
  EXPECT_EQ(r.non_positive, 2u);
  EXPECT_EQ(r.out_of_range, 2u);
  EXPECT_EQ(r.spikes, 1u);
  EXPECT_EQ(r.time_not_increasing, 2u);
  EXPECT_EQ(r.accepted, 12u);
  ASSERT_EQ(kept.size(), 12u);
  for (const PressureSample& k : kept) EXPECT_DOUBLE_EQ(k.pressure_pa, 101000.0);
  for (std::size_t i = 1; i < kept.size(); ++i) EXPECT_GT(kept[i].stamp, kept[i - 1].stamp);
}

TEST(SampleValidation, StaleFirstSampleIsASpikeButALiftRideIsNot) {
  std::vector<PressureSample> s = steady(30);
  s[0].pressure_pa += 340.0;  // a phone's cached reading, 28 m off
  // A lift at 2.5 m/s: 30 Pa/s at 1 Hz, sustained.
  for (int i = 10; i < 30; ++i) s[i].pressure_pa -= 30.0 * std::min(i - 10, 10);
  SampleReport r;
  const auto kept = validate_pressure(s, {}, r);
  EXPECT_EQ(r.spikes, 1u);
  EXPECT_EQ(kept.size(), 29u);
  EXPECT_DOUBLE_EQ(kept.front().stamp, 1.0);
}

TEST(SampleValidation, WhiteNoiseAt100HzIsNeverASpike) {
  std::vector<PressureSample> s = steady(1000, 101000.0, 100.0);
  for (std::size_t i = 0; i < s.size(); ++i) s[i].pressure_pa += (i % 2 ? 7.5 : -7.5);  // 3 sigma
  SampleReport r;
  EXPECT_EQ(validate_pressure(s, {}, r).size(), 1000u);
  EXPECT_EQ(r.rejected(), 0u);
}

TEST(SampleValidation, TooFewUsableSamplesIsAnInputError) {
  EXPECT_THROW(process_pressure({}, {}), InputError);
  std::vector<PressureSample> s = steady(5, std::numeric_limits<double>::quiet_NaN());
  s[2].pressure_pa = 101000.0;
  try {
    process_pressure(s, {});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("4 not finite"), std::string::npos) << e.what();
  }
}

TEST(SampleValidation, OneCorruptStampCostsOneSampleNotTheRestOfTheRun) {
  std::vector<PressureSample> s = steady(500, 101000.0, 50.0);
  s[100].stamp = 4294967295.0;  // a stamp's seconds field all ones
  SampleReport r;
  const std::vector<PressureSample> kept = validate_pressure(s, {}, r);
  EXPECT_EQ(r.time_outliers, 1u);
  EXPECT_EQ(r.time_not_increasing, 0u);
  EXPECT_EQ(kept.size(), 499u);
  EXPECT_NE(r.summary().find("1 with a stamp ahead"), std::string::npos) << r.summary();
}

TEST(SampleValidation, AClockThatJumpsAheadForGoodKeepsItsSamples) {
  std::vector<PressureSample> s = steady(200, 101000.0, 50.0);
  for (std::size_t i = 120; i < s.size(); ++i) s[i].stamp += 3600.0;  // the clock set forward
  SampleReport r;
  EXPECT_EQ(validate_pressure(s, {}, r).size(), 200u);
  EXPECT_EQ(r.rejected(), 0u);
}
