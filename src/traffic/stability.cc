// Per-vehicle traffic-stability indicators on E1 (paper §IV-C).
#include "noisevsl/traffic/stability.h"

#include <algorithm>
#include <cmath>

namespace noisevsl::traffic {

StabilityTracker::StabilityTracker(std::array<LimitGroup, acoustics::kCategories> groups,
                                   double dead_band_mps2)
    : groups_(groups), dead_band_(dead_band_mps2) {
  tracks_.reserve(1024);
}

void StabilityTracker::Observe(double time_s, std::span<const VehicleSample> on_e1) {
  ++tick_;
  for (const VehicleSample& v : on_e1) {
    auto [it, inserted] = tracks_.try_emplace(v.handle, Track{v.category, time_s});
    Track& t = it->second;
    (void)inserted;
    t.seen_at = tick_;
    ++t.n;
    const double delta = v.speed_mps - t.mean;
    t.mean += delta / t.n;
    t.m2 += delta * (v.speed_mps - t.mean);
    t.max_decel = std::max(t.max_decel, -v.accel_mps2);
    if (std::fabs(v.accel_mps2) >= dead_band_) {
      const int sign = v.accel_mps2 > 0 ? 1 : -1;
      if (t.last_sign != 0 && sign != t.last_sign) ++t.reversals;
      t.last_sign = sign;
    }
  }
}

bool StabilityTracker::Finish(int handle, bool record) {
  auto it = tracks_.find(handle);
  if (it == tracks_.end()) return false;
  const Track& t = it->second;
  if (record && t.n > 0) {
    VehicleStability r;
    r.handle = handle;
    r.category = t.category;
    r.group = groups_[acoustics::Index(t.category)];
    r.entry_time_s = t.entry_time_s;
    r.speed_sd_mps = std::sqrt(std::max(0.0, t.m2 / t.n));
    r.max_decel_mps2 = t.max_decel;
    r.reversals = t.reversals;
    r.samples = t.n;
    records_.push_back(r);
  }
  tracks_.erase(it);
  return true;
}

int StabilityTracker::DropStale() {
  stale_.clear();
  for (const auto& [handle, t] : tracks_) {
    if (t.seen_at != tick_) stale_.push_back(handle);
  }
  for (int h : stale_) tracks_.erase(h);
  return static_cast<int>(stale_.size());
}

double StabilityTracker::EntryTime(int handle) const {
  auto it = tracks_.find(handle);
  return it == tracks_.end() ? -1.0 : it->second.entry_time_s;
}

ClassStability StabilityTracker::Summary(LimitGroup group) const {
  ClassStability s;
  for (const VehicleStability& r : records_) {
    if (r.group != group) continue;
    s.speed_sd_mps += r.speed_sd_mps;
    s.max_decel_mps2 += r.max_decel_mps2;
    s.reversals += r.reversals;
    ++s.vehicles;
  }
  if (s.vehicles > 0) {
    const double n = static_cast<double>(s.vehicles);
    s.speed_sd_mps /= n;
    s.max_decel_mps2 /= n;
    s.reversals /= n;
  }
  return s;
}

}  // namespace noisevsl::traffic
