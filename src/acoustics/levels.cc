// Level arithmetic (energetic sums, A-weighting, Leq).
#include "noisevsl/acoustics/levels.h"

namespace noisevsl::acoustics {

double EnergeticSum(std::span<const double> levels_db) {
  double energy = 0;
  for (double l : levels_db) {
    if (l != kSilenceDb) energy += std::pow(10.0, l / 10.0);
  }
  return energy > 0 ? 10.0 * std::log10(energy) : kSilenceDb;
}

double AWeightedTotal(const BandLevels& bands_db) {
  BandLevels weighted{};
  for (int i = 0; i < kBands; ++i) weighted[i] = bands_db[i] + kAWeightingDb[i];
  return EnergeticSum(weighted);
}

double LeqOfSamples(std::span<const double> levels_db) {
  if (levels_db.empty()) return kSilenceDb;
  EnergyAccumulator acc;
  for (double l : levels_db) acc.Add(l);
  return acc.LeqDb();
}

}  // namespace noisevsl::acoustics
