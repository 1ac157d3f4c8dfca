// Sliding-window traffic-state estimator and aggregate conversion (paper §II-B).
#include "noisevsl/traffic/estimator.h"

#include <fmt/format.h>

#include <cmath>
#include <string>

namespace noisevsl::traffic {

Result<WindowEstimator> WindowEstimator::Create(double window_s) {
  if (!std::isfinite(window_s) || window_s <= 0) {
    return Status::InvalidInput(
        fmt::format("control.window_s: expected a finite number > 0, got {}", window_s));
  }
  WindowEstimator e(window_s);
  e.ring_.resize(64);
  return e;
}

void WindowEstimator::Grow() {
  std::vector<Observation> bigger(ring_.size() * 2);
  for (std::size_t i = 0; i < size_; ++i) bigger[i] = ring_[(head_ + i) % ring_.size()];
  ring_.swap(bigger);
  head_ = 0;
}

void WindowEstimator::Add(const Observation& obs) {
  if (!std::isfinite(obs.time_s) || !std::isfinite(obs.speed_kmh) || obs.speed_kmh < 0 ||
      acoustics::Index(obs.category) < 0 ||
      acoustics::Index(obs.category) >= acoustics::kCategories) {
    ++invalid_count_;
    return;
  }
  Observation o = obs;
  if (o.time_s < last_time_s_) {
    ++out_of_order_count_;
    o.time_s = last_time_s_;
  }
  last_time_s_ = o.time_s;
  if (size_ == ring_.size()) Grow();
  ring_[(head_ + size_) % ring_.size()] = o;
  ++size_;
}

TrafficState WindowEstimator::Estimate(double now_s) {
  const double lower = now_s - window_s_;
  // Discard passages at or before the window's open lower edge (times are sorted).
  while (size_ > 0 && ring_[head_].time_s <= lower) {
    head_ = (head_ + 1) % ring_.size();
    --size_;
  }
  TrafficState s;
  s.time_s = now_s;
  s.window_s = window_s_;
  std::array<double, acoustics::kCategories> speed_sum{};
  for (std::size_t i = 0; i < size_; ++i) {
    const Observation& o = ring_[(head_ + i) % ring_.size()];
    if (o.time_s > now_s) break;  // sorted: the rest is later too
    const int m = acoustics::Index(o.category);
    ++s.categories[m].count;
    speed_sum[m] += o.speed_kmh;
  }
  for (int m = 0; m < acoustics::kCategories; ++m) {
    CategoryState& c = s.categories[m];
    c.flow_vph = c.count * 3600.0 / window_s_;
    c.mean_speed_kmh = c.count > 0 ? speed_sum[m] / c.count : 0.0;
    s.total_count += c.count;
  }
  return s;
}

namespace {
constexpr std::array<const char*, acoustics::kCategories> kNames = {"1", "2", "3", "4a", "4b"};
}  // namespace

Status ValidateAggregate(const Aggregate& agg) {
  if (!std::isfinite(agg.start_s)) {
    return Status::InvalidInput(
        fmt::format("start_s: expected a finite number, got {}", agg.start_s));
  }
  if (!std::isfinite(agg.length_s) || agg.length_s <= 0) {
    return Status::InvalidInput(
        fmt::format("length_s: expected a finite number > 0, got {}", agg.length_s));
  }
  for (int m = 0; m < acoustics::kCategories; ++m) {
    const char* name = kNames[m];
    if (agg.count[m] < 0) {
      return Status::InvalidInput(
          fmt::format("count[{}]: expected an integer >= 0, got {}", name, agg.count[m]));
    }
    const double v = agg.mean_speed_kmh[m];
    if (agg.count[m] > 0 && (!std::isfinite(v) || v < 0)) {
      return Status::InvalidInput(
          fmt::format("mean_speed_kmh[{}]: expected a finite number >= 0 (count {}), got {}", name,
                      agg.count[m], v));
    }
  }
  return Status::Ok();
}

TrafficState StateFromAggregate(const Aggregate& agg) {
  TrafficState s;
  s.time_s = agg.start_s + agg.length_s;
  s.window_s = agg.length_s;
  for (int m = 0; m < acoustics::kCategories; ++m) {
    CategoryState& c = s.categories[m];
    c.count = agg.count[m];
    c.flow_vph = agg.count[m] * 3600.0 / agg.length_s;
    c.mean_speed_kmh = agg.count[m] > 0 ? agg.mean_speed_kmh[m] : 0.0;
    s.total_count += agg.count[m];
  }
  return s;
}

}  // namespace noisevsl::traffic
