// Virtual receiver (paper §III-E, Eq. 5) and the sliding Leq of its snapshots.
#include "noisevsl/acoustics/receiver.h"

#include <fmt/core.h>

#include <cmath>

#include "noisevsl/acoustics/levels.h"

namespace noisevsl::acoustics {

namespace {
constexpr double kCnossosSpeedFloorKmh = 20.0;
}

Result<Receiver> Receiver::Create(const EmissionModel& model, ReceiverPosition position,
                                  double source_height_m) {
  if (!std::isfinite(position.x_m) || !std::isfinite(position.y_m) ||
      !std::isfinite(position.z_m)) {
    return Status::InvalidInput("receiver: position must be finite");
  }
  if (!(source_height_m >= 0) || !std::isfinite(source_height_m)) {
    return Status::InvalidInput(fmt::format(
        "evaluation.source_height_m: expected a finite number >= 0, got {}", source_height_m));
  }
  if (position.z_m == source_height_m) {
    return Status::InvalidInput(
        "evaluation.receiver_height_m: must differ from source_height_m (zero distance)");
  }
  return Receiver(model, position, source_height_m);
}

double Receiver::VehicleLevel(const PointSource& v) const {
  const double dx = v.x_m - pos_.x_m, dy = v.y_m - pos_.y_m, dz = source_height_m_ - pos_.z_m;
  const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
  return PointSourceLevel(model_->VehicleLwA(v.category, v.speed_mps * 3.6), d);
}

ReceiverSample Receiver::Sample(std::span<const PointSource> vehicles) const {
  EnergyAccumulator acc;
  ReceiverSample out;
  for (const PointSource& v : vehicles) {
    acc.Add(VehicleLevel(v));
    if (v.speed_mps * 3.6 < kCnossosSpeedFloorKmh) ++out.clamped;
  }
  out.vehicles = static_cast<int>(vehicles.size());
  out.lp_dba = acc.SumDb();
  return out;
}

SlidingLeq::SlidingLeq(std::size_t n) : ring_(n == 0 ? 1 : n, 0.0) {}

void SlidingLeq::Add(double level_db) {
  ring_[next_] = level_db == kSilenceDb ? 0.0 : std::pow(10.0, level_db / 10.0);
  next_ = (next_ + 1) % ring_.size();
  ++count_;
}

double SlidingLeq::LeqDb() const {
  const std::size_t n = count_ < ring_.size() ? count_ : ring_.size();
  double e = 0;
  for (std::size_t i = 0; i < n; ++i) e += ring_[(next_ + ring_.size() - 1 - i) % ring_.size()];
  if (n == 0 || e <= 0) return kSilenceDb;
  return 10.0 * std::log10(e / static_cast<double>(n));
}

}  // namespace noisevsl::acoustics
