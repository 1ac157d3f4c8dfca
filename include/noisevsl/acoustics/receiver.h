// Virtual receiver of the noise evaluation (paper §III-E, Eq. 5): every sample_interval_s
// each vehicle i on E2 contributes Lp,i = LW,A,m(v_i) − 20 lg d_i − 11 dB(A) (free field,
// no ground, absorption or shielding), d_i the 3-D distance from a point source at
// source_height_m above the vehicle's centre to the receiver; contributions add
// energetically (no vehicle → -inf). Leq over a sliding window of window_s and per period
// are energy means of the equally weighted snapshots (docs/simulation.md §Receiver).
// With the CNOSSOS-EU model (Receiver::CreateCnossos, docs/propagation.md) each vehicle's
// band levels LW,i,m(v) are attenuated by the long-term A_div + A_atm + A_boundary of
// Annex II §2.5 (propagation.h) over a straight road: tabulated once per lane over the
// source positions, interpolated per vehicle. SUMO-free. Units: m, m/s, dB(A).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "noisevsl/acoustics/cnossos.h"
#include "noisevsl/acoustics/params.h"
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

// CNOSSOS-EU's speed range starts at 20 km/h (Annex II §2.2.1): slower vehicles are
// evaluated at 20 km/h and counted as clamped.
inline constexpr double kCnossosSpeedFloorKmh = 20.0;

struct ReceiverSample {
  double lp_dba = 0;  // energetic sum, -inf with no vehicle
  // The same vehicles under the paper's Eq. 5 (= lp_dba for the paper's receiver).
  double lp_paper_dba = 0;
  int vehicles = 0;
  int clamped = 0;  // vehicles below the CNOSSOS speed floor (evaluated at 20 km/h)
};

// The road as the CNOSSOS receiver sees it: straight along x, lanes at lane_y_m (sources
// are evaluated on the nearest lane), the near carriageway edge at road_edge_y_m (between
// the lanes and the receiver), source positions x_min_m..x_max_m tabulated (held at the
// ends outside).
struct RoadSite {
  PropagationSiteSpec site;
  std::vector<double> lane_y_m;
  double road_edge_y_m = 0;
  double x_min_m = 0, x_max_m = 0;
};
// Table nodes: every kTableStepM within kTableStepM / kTableRelativeStep of the receiver's
// x, farther apart by kTableRelativeStep of the along-road distance (2 %: the distance
// changes by at most 0.17 dB from one node to the next).
inline constexpr double kTableStepM = 0.5;
inline constexpr double kTableRelativeStep = 0.02;
inline constexpr std::size_t kMaxTableLanes = 16;
inline constexpr double kMaxTableLengthM = 250000;

// Per lane and node: 10^((A-weighting − A_LT)/10) per band (A_LT the long-term
// attenuation, propagation.h LongTermAttenuationDb).
struct PropagationTable {
  std::vector<double> lane_y_m;
  std::vector<double> x_m;         // nodes, ascending
  std::vector<BandLevels> factor;  // [lane * x_m.size() + k]
  BandLevels a_weighting{};        // 10^(A_i/10), for Eq. 5 from the same band energies
};
// The path of one source position to the receiver (flat ground z = 0; exposed for tests).
PropagationPath RoadPath(const RoadSite& road, ReceiverPosition receiver, double source_x_m,
                         double source_y_m, double source_height_m);
Result<PropagationTable> BuildPropagationTable(const RoadSite& road, ReceiverPosition receiver,
                                               double source_height_m);

class Receiver {
 public:
  // source_height_m >= 0; the receiver must not coincide with a source (z_m != source height).
  static Result<Receiver> Create(const EmissionModel& model, ReceiverPosition position,
                                 double source_height_m);
  // The CNOSSOS-EU receiver over `road` (site.model must be kCnossos; every lane and the
  // barrier on the road side of the receiver). Builds the table once.
  static Result<Receiver> CreateCnossos(const EmissionModel& model, ReceiverPosition position,
                                        double source_height_m, const RoadSite& road);

  // One snapshot: Lp of every vehicle, summed energetically. No allocation.
  [[nodiscard]] ReceiverSample Sample(std::span<const PointSource> vehicles) const;
  // Lp of one vehicle (dB(A)).
  [[nodiscard]] double VehicleLevel(const PointSource& v) const;

  // Lp of one vehicle under the paper's Eq. 5, whatever the model (dB(A)).
  [[nodiscard]] double PaperLevel(const PointSource& v) const;

  [[nodiscard]] const ReceiverPosition& position() const { return pos_; }
  [[nodiscard]] ReceiverModel model() const {
    return table_ ? ReceiverModel::kCnossos : ReceiverModel::kPaper;
  }

 private:
  Receiver(const EmissionModel& model, ReceiverPosition pos, double hs)
      : model_(&model), pos_(pos), source_height_m_(hs) {}
  // Energies 10^(L/10) of one vehicle: CNOSSOS-EU (table) and Eq. 5, from one spectrum.
  struct Energies {
    double cnossos, paper;
  };
  [[nodiscard]] Energies TableEnergies(const PointSource& v) const;
  const EmissionModel* model_;  // not owned; outlives the receiver
  ReceiverPosition pos_;
  double source_height_m_;
  std::shared_ptr<const PropagationTable> table_;  // CNOSSOS only; immutable, shared by copies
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
