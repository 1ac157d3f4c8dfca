// Traffic-state estimation at the entrance of E1 (paper §II-B): vehicle passages are
// aggregated per CNOSSOS category over a sliding window of length T_win (s) into a
// flow Q_m (veh/h) and an arithmetic time-mean speed (km/h). Also converts aggregated
// detector records (one per interval) into the same TrafficState. Knows nothing of SUMO.
// Semantics (window edges, empty windows, anomalies): docs/controller.md §1.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "noisevsl/acoustics/cnossos.h"
#include "noisevsl/common/status.h"

namespace noisevsl::traffic {

// One vehicle passage at the E1 entry: time (s, any monotone clock), category, speed.
struct Observation {
  double time_s = 0;
  acoustics::Category category = acoustics::Category::k1;
  double speed_kmh = 0;
};

// Estimated state of one category over a window.
//   flow_vph = count * 3600 / window_s.
//   mean_speed_kmh = arithmetic mean of the passages' spot speeds (time-mean speed);
//   undefined for count == 0 and then reported as 0 (a category with zero flow is
//   silent in the emission indicator, so its speed is never used).
struct CategoryState {
  double flow_vph = 0;
  double mean_speed_kmh = 0;
  int count = 0;
};

struct TrafficState {
  double time_s = 0;     // end of the window
  double window_s = 60;  // window length (s)
  std::array<CategoryState, acoustics::kCategories> categories{};
  int total_count = 0;
};

// Sliding window of length window_s over vehicle passages. Passages are added with
// non-decreasing time; Estimate(now) counts those with time in (now - window_s, now].
// Estimate's `now` must be non-decreasing too: passages at or before now - window_s are
// discarded for good. Storage is a ring buffer that only grows when the window holds
// more passages than ever before, so steady-state Add/Estimate never allocate.
class WindowEstimator {
 public:
  // window_s must be finite and > 0.
  static Result<WindowEstimator> Create(double window_s);

  // Anomalies are counted, never logged: a passage with non-finite time or speed or a
  // negative speed is dropped (invalid_count); one earlier than the latest accepted
  // passage is kept with its time raised to that latest time (out_of_order_count).
  void Add(const Observation& obs);
  TrafficState Estimate(double now_s);

  [[nodiscard]] double window_s() const { return window_s_; }
  [[nodiscard]] std::int64_t invalid_count() const { return invalid_count_; }
  [[nodiscard]] std::int64_t out_of_order_count() const { return out_of_order_count_; }
  [[nodiscard]] std::size_t buffered() const { return size_; }  // passages held now

 private:
  explicit WindowEstimator(double window_s) : window_s_(window_s) {}
  void Grow();

  double window_s_;
  std::vector<Observation> ring_;  // capacity ring_.size(); live items [head_, head_+size_)
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  double last_time_s_ = -1e300;
  std::int64_t invalid_count_ = 0;
  std::int64_t out_of_order_count_ = 0;
};

// Aggregated detector input (one record per interval [start_s, start_s + length_s)):
// vehicle counts and arithmetic mean spot speeds per category (index acoustics::Index).
struct Aggregate {
  double start_s = 0;
  double length_s = 60;
  std::array<int, acoustics::kCategories> count{};
  std::array<double, acoustics::kCategories> mean_speed_kmh{};
};

// Checks an aggregate: finite start, finite length > 0, counts >= 0, and a finite
// speed >= 0 for every category with count > 0. Messages name the field
// ("length_s", "count[4b]", "mean_speed_kmh[2]").
Status ValidateAggregate(const Aggregate& agg);

// flow = count * 3600 / length_s; time_s = start_s + length_s; window_s = length_s.
// Precondition: ValidateAggregate(agg).ok(); a category with count 0 gets speed 0.
TrafficState StateFromAggregate(const Aggregate& agg);

}  // namespace noisevsl::traffic
