// Traffic-stability indicators at E1 (paper §IV-C), per vehicle over the steps it is on E1:
//   speed_sd_mps   population standard deviation of its speed samples (m/s);
//   max_decel_mps2 largest deceleration, max(0, −a) over its samples (m/s², positive);
//   reversals      acceleration–deceleration reversals: sign changes of a, where samples
//                  with |a| < dead_band_mps2 (default 0.1 m/s²) are ignored (they neither
//                  count nor reset the last sign).
// Per class (car = passenger group, hgv = HGV group): arithmetic means over vehicles.
// Only vehicles that crossed E1 completely (seen from entry to exit onto E2) are recorded.
// SUMO-free; docs/simulation.md §Stability.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <unordered_map>
#include <vector>

#include "noisevsl/acoustics/cnossos.h"
#include "noisevsl/traffic/vehicle.h"

namespace noisevsl::traffic {

inline constexpr double kDefaultReversalDeadBandMps2 = 0.1;

struct VehicleStability {
  int handle = -1;
  acoustics::Category category = acoustics::Category::k1;
  LimitGroup group = LimitGroup::kPassenger;
  double entry_time_s = 0;
  double speed_sd_mps = 0;
  double max_decel_mps2 = 0;
  int reversals = 0;
  int samples = 0;
};

struct ClassStability {
  double speed_sd_mps = 0, max_decel_mps2 = 0, reversals = 0;  // means; 0 if no vehicle
  std::int64_t vehicles = 0;
};

class StabilityTracker {
 public:
  StabilityTracker(std::array<LimitGroup, acoustics::kCategories> groups,
                   double dead_band_mps2 = kDefaultReversalDeadBandMps2);

  // All vehicles on E1 at time_s (one call per step). A handle seen for the first time
  // starts a track with entry_time_s = time_s.
  void Observe(double time_s, std::span<const VehicleSample> on_e1);
  // The vehicle left E1 onto E2: its track is complete. Returns false if it had no track.
  // The record is kept only if record == true (e.g. entered during evaluation).
  bool Finish(int handle, bool record);
  // Drops tracks not observed at the last Observe (teleported or removed vehicles).
  // Returns how many were dropped.
  int DropStale();

  [[nodiscard]] const std::vector<VehicleStability>& records() const { return records_; }
  [[nodiscard]] std::size_t open_tracks() const { return tracks_.size(); }
  [[nodiscard]] ClassStability Summary(LimitGroup group) const;
  // Entry time of an open track, or a negative value.
  [[nodiscard]] double EntryTime(int handle) const;

 private:
  struct Track {
    acoustics::Category category;
    double entry_time_s;
    double mean = 0, m2 = 0;  // Welford
    int n = 0;
    double max_decel = 0;
    int last_sign = 0;
    int reversals = 0;
    std::uint64_t seen_at = 0;
  };
  std::array<LimitGroup, acoustics::kCategories> groups_;
  double dead_band_;
  std::uint64_t tick_ = 0;
  std::unordered_map<int, Track> tracks_;
  std::vector<VehicleStability> records_;
  std::vector<int> stale_;
};

}  // namespace noisevsl::traffic
