// Level arithmetic for A-weighted and band levels in dB: energetic sums, A-weighting,
// the free-field point-source receiver level of the paper (Eq. 5) and Leq over samples.
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>
#include <span>

#include "noisevsl/acoustics/cnossos.h"

namespace noisevsl::acoustics {

inline constexpr double kSilenceDb = -std::numeric_limits<double>::infinity();

// A-weighting per octave band 63..8000 Hz (IEC 61672-1 rounded as in CNOSSOS-EU).
inline constexpr BandLevels kAWeightingDb = {-26.2, -16.1, -8.6, -3.2, 0.0, 1.2, 1.0, -1.1};

// 10 lg(sum 10^(L/10)); -inf (silence) for an empty span or all -inf.
double EnergeticSum(std::span<const double> levels_db);
// A-weighted total of a band spectrum.
double AWeightedTotal(const BandLevels& bands_db);

// Receiver level of one point source, free field (paper Eq. 5):
// Lp = LW,A − 20 lg(d) − 11, d in metres (three-dimensional distance, > 0).
inline double PointSourceLevel(double lwa_db, double distance_m) {
  return lwa_db - 20.0 * std::log10(distance_m) - 11.0;
}

// Energy-mean of equally long samples: Leq = 10 lg(mean 10^(L/10)).
// Samples at -inf count as silence. Empty input gives -inf.
double LeqOfSamples(std::span<const double> levels_db);

// Running accumulator of an energetic sum or an equal-weight Leq, no allocation.
class EnergyAccumulator {
 public:
  void Add(double level_db) {
    if (level_db != kSilenceDb) energy_ += std::pow(10.0, level_db / 10.0);
    ++count_;
  }
  void AddEnergy(double energy) {
    energy_ += energy;
    ++count_;
  }
  [[nodiscard]] double SumDb() const {
    return energy_ > 0 ? 10.0 * std::log10(energy_) : kSilenceDb;
  }
  [[nodiscard]] double LeqDb() const {
    return (count_ > 0 && energy_ > 0) ? 10.0 * std::log10(energy_ / static_cast<double>(count_))
                                       : kSilenceDb;
  }
  [[nodiscard]] std::size_t count() const { return count_; }
  [[nodiscard]] double energy() const { return energy_; }
  void Reset() {
    energy_ = 0;
    count_ = 0;
  }

 private:
  double energy_ = 0;
  std::size_t count_ = 0;
};

}  // namespace noisevsl::acoustics
