// The sweep table DIR/sweep.csv (docs/sweeps.md, docs/outputs.md): one row per point ×
// scenario with the axis values and every headline metric of the point's summary.json, mean
// and sample sd over the seeds (results/stats.h): leq_<period>_dba (dB(A)),
// speed_<class>_24h_kmh (km/h), transitions_<period> (stage changes per run) and
// transitions_total (their sum; sd empty), and against the point's
// reference (its S1, or its owner's: campaign/sweep.h) delta_leq_<period>_db (dB) and
// delta_speed_<class>_24h_kmh (km/h), the difference of the means (sd empty).
//
// Text: header point,scenario,static_from,<axis keys...>,n_ok,<metric>_mean,<metric>_sd,...;
// numbers with 4 decimals, empty for NaN; fields quoted as CsvField does.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "noisevsl/common/status.h"
#include "noisevsl/results/stats.h"

namespace noisevsl::results {

struct SweepRow {
  std::string point;        // "p03"
  std::string scenario;     // "S2"
  std::string static_from;  // the point whose static runs (S1, S3) are this point's ("p00")
  std::vector<std::string> axis_values;  // per SweepTable::axes
  int n_ok = 0;                          // seeds with a successful run
  std::vector<MeanSd> metrics;           // per SweepTable::metrics
};

struct SweepTable {
  std::vector<std::string> axes;     // key paths
  std::vector<std::string> metrics;  // "leq_24h_dba", ...
  std::vector<SweepRow> rows;

  // The index of a metric, or -1.
  [[nodiscard]] int Metric(std::string_view name) const;
};

// The monotonic sanity check (docs/sweeps.md): the rows of `scenario` grouped by the values
// of every other axis, ordered within a group by the numeric value of `axis`; one message per
// neighbour pair where the mean of `metric` moves the wrong way by more than tolerance
// ("p01 -> p03: leq_24h_dba 71.2000 -> 71.5000 as control.target.delta_l_db 1 -> 3").
// non_increasing: the metric must not grow with the axis (ΔL and the level of S2); else it
// must not shrink. Rows with a NaN mean or a non-numeric axis value are skipped.
struct Violation {
  const SweepRow* from = nullptr;  // the neighbour pair, in axis order
  const SweepRow* to = nullptr;
  std::size_t axis_index = 0;   // of the checked axis in SweepTable::axes
  double x_from = 0, x_to = 0;  // the axis values
  double y_from = 0, y_to = 0;  // the metric's means
  [[nodiscard]] std::string Message(std::string_view axis, std::string_view metric) const;
};
std::vector<Violation> MonotonicViolationPairs(const SweepTable& table, std::string_view axis,
                                               std::string_view metric, std::string_view scenario,
                                               bool non_increasing, double tolerance = 0);
// The pairs' messages; one message naming them when the axis or the metric is missing.
std::vector<std::string> MonotonicViolations(const SweepTable& table, std::string_view axis,
                                             std::string_view metric, std::string_view scenario,
                                             bool non_increasing, double tolerance = 0);

// sweep.csv text, deterministic.
std::string SweepCsv(const SweepTable& table);
// Reads sweep.csv text (columns after static_from up to n_ok are the axes; then metric pairs).
Result<SweepTable> ParseSweepCsv(std::string_view text, const std::string& name);

}  // namespace noisevsl::results
