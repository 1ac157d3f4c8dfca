// The operator metrics of one run (issue #15: mobility through E1 + E2 and air on E1 + E2)
// as run.json holds them: RunResult accumulators → results::RunSummary "mobility" and
// "air" (docs/outputs.md). Units in the keys: s, h, veh/h, kg, g, mg per vehicle-km.
#pragma once

#include <array>
#include <vector>

#include "noisevsl/results/run_summary.h"
#include "noisevsl/run/run_loop.h"

namespace noisevsl::run {

// Nearest-rank 95th percentile (the smallest value with at least 95 % of the values at or
// below it); NaN for none. `values` is reordered.
double Percentile95(std::vector<double> values);

// Fills summary->mobility and summary->air from `record` ("24h" first, then each period).
void AddOperatorMetrics(const RunResult& record, results::RunSummary* summary);
// The same for one zone's accumulators (a gantry's ZoneAccounts) of `record`'s periods.
void ZoneOperatorMetrics(const RunResult& record,
                         const std::vector<std::array<MobilityAcc, 3>>& mobility,
                         const std::vector<AirAcc>& air,
                         std::vector<results::PeriodMobility>* mobility_out,
                         results::MetricTable* air_out);

// A road's mainline totals over the evaluated time (run.json "road"; empty for the corridor).
results::MetricTable RoadMetrics(const RunResult& record);

}  // namespace noisevsl::run
