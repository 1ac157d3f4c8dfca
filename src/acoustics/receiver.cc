// Virtual receiver (paper §III-E, Eq. 5) and the sliding Leq of its snapshots.
#include "noisevsl/acoustics/receiver.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>

#include "noisevsl/acoustics/levels.h"

namespace noisevsl::acoustics {

namespace {
const double kEqFiveFactor = std::pow(10.0, -1.1);  // the −11 dB of Eq. 5
}  // namespace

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

double Receiver::PaperLevel(const PointSource& v) const {
  const double dx = v.x_m - pos_.x_m, dy = v.y_m - pos_.y_m, dz = source_height_m_ - pos_.z_m;
  const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
  return PointSourceLevel(model_->VehicleLwA(v.category, v.speed_mps * 3.6), d);
}

double Receiver::VehicleLevel(const PointSource& v) const {
  if (!table_) return PaperLevel(v);
  const double e = TableEnergies(v).cnossos;
  return e > 0 ? 10.0 * std::log10(e) : kSilenceDb;
}

Receiver::Energies Receiver::TableEnergies(const PointSource& v) const {
  const PropagationTable& t = *table_;
  std::size_t lane = 0;
  for (std::size_t j = 1; j < t.lane_y_m.size(); ++j) {
    if (std::abs(v.y_m - t.lane_y_m[j]) < std::abs(v.y_m - t.lane_y_m[lane])) lane = j;
  }
  const std::size_t n = t.x_m.size();
  const double x = std::clamp(v.x_m, t.x_m.front(), t.x_m.back());
  // Node k with x_m[k] <= x < x_m[k + 1] (k <= n − 2).
  const auto it = std::upper_bound(t.x_m.begin(), t.x_m.end(), x);
  const std::size_t k = std::min(
      static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - t.x_m.begin() - 1, 0)), n - 2);
  const double w = (x - t.x_m[k]) / (t.x_m[k + 1] - t.x_m[k]);
  const BandLevels& a = t.factor[lane * n + k];
  const BandLevels& b = t.factor[lane * n + k + 1];
  const BandLevels lw = model_->VehicleBandEnergies(v.category, v.speed_mps * 3.6);
  Energies e{0, 0};
  for (int i = 0; i < kBands; ++i) {
    e.cnossos += lw[i] * (a[i] + w * (b[i] - a[i]));
    e.paper += lw[i] * t.a_weighting[i];
  }
  // Eq. 5: LW,A − 20 lg d − 11.
  const double dx = v.x_m - pos_.x_m, dy = v.y_m - pos_.y_m, dz = source_height_m_ - pos_.z_m;
  e.paper *= kEqFiveFactor / (dx * dx + dy * dy + dz * dz);
  return e;
}

PropagationPath RoadPath(const RoadSite& road, ReceiverPosition receiver, double source_x_m,
                         double source_y_m, double source_height_m) {
  const double dx = source_x_m - receiver.x_m;
  const double lat = std::abs(receiver.y_m - source_y_m);
  const double len = std::hypot(dx, lat);  // horizontal length of the vertical plane
  const double to_edge = std::abs(road.road_edge_y_m - source_y_m) / lat;  // share on the road
  PropagationPath p;
  p.source = {0, source_height_m};
  p.receiver = {len, receiver.z_m};
  p.terrain = {{0, 0}, {len, 0}};
  const double edge_d = len * to_edge;
  p.ground = {{0, edge_d, road.site.road_g}, {edge_d, len, road.site.verge_g}};
  p.source_ground_g = road.site.road_g;
  if (road.site.barrier_from_road_edge_m) {
    const double b =
        (std::abs(road.road_edge_y_m - source_y_m) + *road.site.barrier_from_road_edge_m) / lat;
    p.screens = {{len * b, road.site.barrier_height_m}};
  }
  return p;
}

Result<PropagationTable> BuildPropagationTable(const RoadSite& road, ReceiverPosition receiver,
                                               double source_height_m) {
  NOISEVSL_RETURN_IF_ERROR(ValidatePropagationSite(road.site));
  if (road.lane_y_m.empty() || road.lane_y_m.size() > kMaxTableLanes) {
    return Status::InvalidInput(fmt::format("receiver: 1 to {} lanes expected, got {}",
                                            kMaxTableLanes, road.lane_y_m.size()));
  }
  if (!(road.x_max_m > road.x_min_m) || road.x_max_m - road.x_min_m > kMaxTableLengthM) {
    return Status::InvalidInput("receiver: tabulated source range must be (0, 250 km]");
  }
  // Every lane on the far side of the near edge, the receiver (and a barrier) beyond it.
  const double side = receiver.y_m < road.road_edge_y_m ? -1.0 : 1.0;
  for (double y : road.lane_y_m) {
    if ((road.road_edge_y_m - y) * side < 0) {
      return Status::InvalidInput("receiver: a lane lies beyond the near road edge");
    }
  }
  const double receiver_from_edge = (receiver.y_m - road.road_edge_y_m) * side;
  if (!(receiver_from_edge > 0)) {
    return Status::InvalidInput("evaluation.receiver_offset_m: the receiver stands on the road");
  }
  if (road.site.barrier_from_road_edge_m &&
      !(*road.site.barrier_from_road_edge_m < receiver_from_edge)) {
    return Status::InvalidInput(fmt::format(
        "acoustics.propagation.barrier_from_road_edge_m: must be less than the receiver's "
        "distance from the road edge ({} m), got {}",
        receiver_from_edge, *road.site.barrier_from_road_edge_m));
  }
  PropagationTable t;
  t.lane_y_m = road.lane_y_m;
  for (int i = 0; i < kBands; ++i) t.a_weighting[i] = std::pow(10.0, kAWeightingDb[i] / 10.0);
  // Nodes outward from the receiver's x (clamped into the range), then both ends.
  const double x0 = std::clamp(receiver.x_m, road.x_min_m, road.x_max_m);
  std::vector<double> right, left;
  for (double dx = 0; x0 + dx < road.x_max_m;
       dx += std::max(kTableStepM, kTableRelativeStep * dx)) {
    right.push_back(x0 + dx);
  }
  right.push_back(road.x_max_m);
  for (double dx = std::max(kTableStepM, 0.0); x0 - dx > road.x_min_m;
       dx += std::max(kTableStepM, kTableRelativeStep * dx)) {
    left.push_back(x0 - dx);
  }
  left.push_back(road.x_min_m);
  t.x_m.assign(left.rbegin(), left.rend());
  t.x_m.insert(t.x_m.end(), right.begin(), right.end());
  t.x_m.erase(std::unique(t.x_m.begin(), t.x_m.end()), t.x_m.end());
  if (t.x_m.size() < 2) return Status::Internal("receiver: table with fewer than two nodes");
  t.factor.reserve(t.lane_y_m.size() * t.x_m.size());
  for (double y : t.lane_y_m) {
    for (double x : t.x_m) {
      auto a =
          ComputeAttenuation(RoadPath(road, receiver, x, y, source_height_m), road.site.atmosphere);
      if (!a.ok()) return a.status().WithContext("receiver");
      const BandLevels att = LongTermAttenuationDb(*a, road.site.p_favourable);
      BandLevels f{};
      for (int i = 0; i < kBands; ++i) f[i] = std::pow(10.0, (kAWeightingDb[i] - att[i]) / 10.0);
      t.factor.push_back(f);
    }
  }
  return t;
}

Result<Receiver> Receiver::CreateCnossos(const EmissionModel& model, ReceiverPosition position,
                                         double source_height_m, const RoadSite& road) {
  auto r = Create(model, position, source_height_m);
  if (!r.ok()) return r.status();
  if (road.site.model != ReceiverModel::kCnossos) {
    return Status::Internal("Receiver::CreateCnossos with a site of the paper model");
  }
  auto table = BuildPropagationTable(road, position, source_height_m);
  if (!table.ok()) return table.status();
  Receiver out = std::move(r).value();
  out.table_ = std::make_shared<const PropagationTable>(std::move(table).value());
  return out;
}

ReceiverSample Receiver::Sample(std::span<const PointSource> vehicles) const {
  EnergyAccumulator acc;
  ReceiverSample out;
  if (table_) {
    EnergyAccumulator paper;
    for (const PointSource& v : vehicles) {
      const Energies e = TableEnergies(v);
      acc.AddEnergy(e.cnossos);
      paper.AddEnergy(e.paper);
      if (v.speed_mps * 3.6 < kCnossosSpeedFloorKmh) ++out.clamped;
    }
    out.vehicles = static_cast<int>(vehicles.size());
    out.lp_dba = acc.SumDb();
    out.lp_paper_dba = paper.SumDb();
    return out;
  }
  for (const PointSource& v : vehicles) {
    acc.Add(VehicleLevel(v));
    if (v.speed_mps * 3.6 < kCnossosSpeedFloorKmh) ++out.clamped;
  }
  out.vehicles = static_cast<int>(vehicles.size());
  out.lp_dba = acc.SumDb();
  out.lp_paper_dba = out.lp_dba;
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
