// The whole-run level fit: plateau levels under a curving weather drift, a
// level change known from the LiDAR, and a plateau without samples.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "munes/baro/level_fit.hpp"

using namespace munes::baro;

namespace {

// Plateaus of 60 s at these levels with 30 s gaps between them, sampled at
// 10 Hz; in a gap the sensor is in a pressurised stairwell (+1.5 m of
// apparent altitude, which the fit must not see). Drift: a 1 hPa/h trend
// turning over a 25-minute wander.
struct PlateauRun {
  std::vector<AltitudeSample> samples;
  std::vector<std::pair<double, double>> plateaus;
};

double drift(double t) { return 0.0025 * t + 0.4 * std::sin(2 * M_PI * t / 1500.0); }

PlateauRun make_run(const std::vector<double>& levels, double noise_m, std::uint64_t seed) {
  PlateauRun r;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, noise_m);
  double t = 0, correlated = 0;
  const double a = std::exp(-0.1 / 3.0);
  for (std::size_t p = 0; p < levels.size(); ++p) {
    r.plateaus.push_back({t, t + 60.0});
    for (; t < r.plateaus.back().second; t += 0.1) {
      correlated = a * correlated + std::sqrt(1 - a * a) * gauss(rng);
      r.samples.push_back({t, levels[p] + drift(t) + correlated});
    }
    if (p + 1 == levels.size()) break;
    for (const double gap_end = t + 30.0; t < gap_end; t += 0.1)
      r.samples.push_back({t, 0.5 * (levels[p] + levels[p + 1]) + 1.5 + drift(t)});
  }
  return r;
}

}  // namespace

TEST(LevelFit, NoiseFreeLevelsUnderCurvingDriftAreExact) {
  const std::vector<double> levels{0.0, 3.5, 7.0, 3.5, 0.0};
  const PlateauRun r = make_run(levels, 0.0, 1);
  FloorTrackerParams p;
  // Loose priors: with noise-free samples the plateaus' own slopes tell the drift.
  p.drift_slope_change_mps = 0.01;
  const LevelFit fit = fit_levels(r.samples, r.plateaus, p);
  ASSERT_EQ(fit.dz_m.size(), levels.size() - 1);
  for (std::size_t i = 0; i + 1 < levels.size(); ++i)
    EXPECT_NEAR(fit.dz_m[i], levels[i + 1] - levels[i], 0.01) << "gap " << i;
}

TEST(LevelFit, NoisyLevelsWithinTheirSigmaAndBetterThanPairByPair) {
  const std::vector<double> levels{0.0, 3.5, 7.0, 10.5, 7.0, 3.5, 0.0};
  const FloorTrackerParams p;
  int within_two_sigma = 0, gaps = 0;
  double whole_ss = 0, pair_ss = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const PlateauRun r = make_run(levels, 0.07, seed);
    const LevelFit fit = fit_levels(r.samples, r.plateaus, p);
    ASSERT_EQ(fit.dz_m.size(), levels.size() - 1);
    for (std::size_t i = 0; i + 1 < levels.size(); ++i) {
      const double truth = levels[i + 1] - levels[i];
      const double err = fit.dz_m[i] - truth;
      ASSERT_TRUE(std::isfinite(fit.dz_sigma_m[i]));
      within_two_sigma += std::abs(err) <= 2 * fit.dz_sigma_m[i];
      whole_ss += err * err;
      // The same fit on the two plateaus beside the gap only.
      const LevelFit pair = fit_levels(r.samples, {r.plateaus[i], r.plateaus[i + 1]}, p);
      pair_ss += std::pow(pair.dz_m[0] - truth, 2);
      ++gaps;
    }
  }
  EXPECT_GE(within_two_sigma, gaps * 9 / 10);
  EXPECT_LT(std::sqrt(whole_ss / gaps), 0.07);
  EXPECT_LT(whole_ss, pair_ss);
  std::printf("dz RMS: whole run %.3f m, pair by pair %.3f m\n", std::sqrt(whole_ss / gaps),
              std::sqrt(pair_ss / gaps));
}

TEST(LevelFit, ATieHoldsItsGapAndSharpensTheNext) {
  const std::vector<double> levels{0.0, 3.5, 7.0};
  const PlateauRun r = make_run(levels, 0.07, 7);
  const FloorTrackerParams p;
  const LevelFit alone = fit_levels(r.samples, r.plateaus, p);
  const LevelFit tied = fit_levels(r.samples, r.plateaus, p, {{0, 3.5, 0.005}});
  EXPECT_NEAR(tied.dz_m[0], 3.5, 0.01);
  EXPECT_LT(tied.dz_sigma_m[0], 0.01);
  // The tie tells the drift across gap 0, so gap 1's dz is better known.
  EXPECT_LT(tied.dz_sigma_m[1], alone.dz_sigma_m[1]);
}

TEST(LevelFit, APlateauWithoutSamplesLeavesItsGapsUnknown) {
  const PlateauRun r = make_run({0.0, 3.5, 7.0}, 0.07, 3);
  std::vector<std::pair<double, double>> plateaus = r.plateaus;
  plateaus.insert(plateaus.begin() + 1, {61.0, 61.0});  // inside the first gap: no floor samples
  // A sample exactly at 61 s belongs to the stairwell: keep the plateau empty.
  std::vector<AltitudeSample> samples;
  for (const AltitudeSample& s : r.samples)
    if (std::abs(s.stamp - 61.0) > 0.05) samples.push_back(s);
  const LevelFit fit = fit_levels(samples, plateaus, FloorTrackerParams{});
  ASSERT_EQ(fit.dz_sigma_m.size(), 3u);
  EXPECT_FALSE(std::isfinite(fit.dz_sigma_m[0]));
  EXPECT_FALSE(std::isfinite(fit.dz_sigma_m[1]));
  EXPECT_TRUE(std::isfinite(fit.dz_sigma_m[2]));
  EXPECT_NEAR(fit.dz_m[2], 3.5, 0.1);
}

TEST(LevelFit, NothingToFitGivesNothing) {
  EXPECT_TRUE(fit_levels({}, {{0, 10}}, FloorTrackerParams{}).level_m.empty());
  EXPECT_TRUE(fit_levels({{0, 1.0}}, {}, FloorTrackerParams{}).dz_m.empty());
}
