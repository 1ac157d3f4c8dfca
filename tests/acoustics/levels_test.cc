// Tests of levels.h: energetic sums, A-weighting, Leq, the point-source level.
#include "noisevsl/acoustics/levels.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "testing/fixtures.h"

namespace noisevsl::acoustics {
namespace {

TEST(Levels, SumsAndLeq) {
  const std::vector<double> two = {60.0, 60.0};
  EXPECT_THAT(EnergeticSum(two), test::DbNear(60 + 10 * std::log10(2.0), 1e-12));
  EXPECT_EQ(EnergeticSum({}), kSilenceDb);
  const std::vector<double> silent = {kSilenceDb, kSilenceDb};
  EXPECT_EQ(EnergeticSum(silent), kSilenceDb);
  const std::vector<double> mix = {70.0, kSilenceDb};
  EXPECT_THAT(LeqOfSamples(mix), test::DbNear(70 - 10 * std::log10(2.0), 1e-12));
  EXPECT_EQ(LeqOfSamples({}), kSilenceDb);
  BandLevels flat;
  flat.fill(80.0);
  double e = 0;
  for (double a : kAWeightingDb) e += std::pow(10, (80 + a) / 10);
  EXPECT_THAT(AWeightedTotal(flat), test::DbNear(10 * std::log10(e), 1e-12));
  EXPECT_THAT(PointSourceLevel(100, 10), test::DbNear(69, 1e-12));
}

TEST(Levels, AccumulatorMatchesFunctions) {
  const std::vector<double> xs = {55.0, 61.5, kSilenceDb, 70.25};
  EnergyAccumulator acc;
  for (double x : xs) acc.Add(x);
  EXPECT_THAT(acc.SumDb(), test::DbNear(EnergeticSum(xs), 1e-12));
  EXPECT_THAT(acc.LeqDb(), test::DbNear(LeqOfSamples(xs), 1e-12));
  EXPECT_EQ(acc.count(), 4u);
}

}  // namespace
}  // namespace noisevsl::acoustics
