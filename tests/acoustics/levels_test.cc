// Tests of levels.h: energetic sums, A-weighting, Leq, the point-source level.
#include "noisevsl/acoustics/levels.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace noisevsl::acoustics {
namespace {

TEST(Levels, SumsAndLeq) {
  const std::vector<double> two = {60.0, 60.0};
  EXPECT_NEAR(EnergeticSum(two), 60 + 10 * std::log10(2.0), 1e-12);
  EXPECT_EQ(EnergeticSum({}), kSilenceDb);
  const std::vector<double> silent = {kSilenceDb, kSilenceDb};
  EXPECT_EQ(EnergeticSum(silent), kSilenceDb);
  const std::vector<double> mix = {70.0, kSilenceDb};
  EXPECT_NEAR(LeqOfSamples(mix), 70 - 10 * std::log10(2.0), 1e-12);
  EXPECT_EQ(LeqOfSamples({}), kSilenceDb);
  BandLevels flat;
  flat.fill(80.0);
  double e = 0;
  for (double a : kAWeightingDb) e += std::pow(10, (80 + a) / 10);
  EXPECT_NEAR(AWeightedTotal(flat), 10 * std::log10(e), 1e-12);
  EXPECT_NEAR(PointSourceLevel(100, 10), 69, 1e-12);
}

TEST(Levels, AccumulatorMatchesFunctions) {
  const std::vector<double> xs = {55.0, 61.5, kSilenceDb, 70.25};
  EnergyAccumulator acc;
  for (double x : xs) acc.Add(x);
  EXPECT_NEAR(acc.SumDb(), EnergeticSum(xs), 1e-12);
  EXPECT_NEAR(acc.LeqDb(), LeqOfSamples(xs), 1e-12);
  EXPECT_EQ(acc.count(), 4u);
}

}  // namespace
}  // namespace noisevsl::acoustics
