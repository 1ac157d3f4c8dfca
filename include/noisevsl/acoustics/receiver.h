// Virtual receiver of the noise evaluation (paper §III-E, Eq. 5): every sample_interval_s
// each vehicle i on E2 contributes Lp,i = LW,A,m(v_i) − 20 lg d_i − 11 dB(A) (free field,
// no ground, absorption or shielding), d_i the 3-D distance from a point source at
// source_height_m above the vehicle's centre to the receiver; contributions add
// energetically (no vehicle → -inf). Leq over a sliding window of window_s and per period
// are energy means of the equally weighted snapshots (docs/simulation.md §Receiver).
// SUMO-free. Units: m, m/s, dB(A).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "noisevsl/acoustics/cnossos.h"
#include "noisevsl/common/status.h"

namespace noisevsl::acoustics {

struct ReceiverPosition {
  double x_m = 0, y_m = 0, z_m = 4;
};

// One moving point source seen by the receiver: a vehicle of `category` at (x_m, y_m)
// (network coordinates, vehicle centre; the source is source_height_m above it).
struct PointSource {
  Category category = Category::k1;
  double x_m = 0, y_m = 0;
  double speed_mps = 0;
};

struct ReceiverSample {
  double lp_dba = 0;  // energetic sum, -inf with no vehicle
  int vehicles = 0;
  int clamped = 0;  // vehicles below the CNOSSOS speed floor (evaluated at 20 km/h)
};

class Receiver {
 public:
  // source_height_m >= 0; the receiver must not coincide with a source (z_m != source height).
  static Result<Receiver> Create(const EmissionModel& model, ReceiverPosition position,
                                 double source_height_m);

  // One snapshot: Lp of every vehicle, summed energetically. No allocation.
  [[nodiscard]] ReceiverSample Sample(std::span<const PointSource> vehicles) const;
  // Lp of one vehicle (dB(A)).
  [[nodiscard]] double VehicleLevel(const PointSource& v) const;

  [[nodiscard]] const ReceiverPosition& position() const { return pos_; }

 private:
  Receiver(const EmissionModel& model, ReceiverPosition pos, double hs)
      : model_(&model), pos_(pos), source_height_m_(hs) {}
  const EmissionModel* model_;  // not owned; outlives the receiver
  ReceiverPosition pos_;
  double source_height_m_;
};

// Leq over the last `n` equally long snapshots (a ring; n = window_s / sample_interval_s,
// 6 for 60 s / 10 s). The value after Add(L_k) covers snapshots k−n+1..k, i.e. the
// window (t_k − window_s, t_k]; before n snapshots it covers the ones so far.
class SlidingLeq {
 public:
  explicit SlidingLeq(std::size_t n);
  void Add(double level_db);
  [[nodiscard]] double LeqDb() const;  // -inf if every snapshot in the window is silent
  [[nodiscard]] bool full() const { return count_ >= ring_.size(); }

 private:
  std::vector<double> ring_;  // energies 10^(L/10), 0 for silence
  std::size_t next_ = 0;
  std::size_t count_ = 0;
};

}  // namespace noisevsl::acoustics
