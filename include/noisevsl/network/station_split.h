// The ramp flows of a road from counts along it (issue #25, docs/networks.md §Demand from
// stations): counting cross-sections (BASt stations) in driving order, each with its hourly
// flow per limit group. The first count enters at the start of the road. Between two
// consecutive counts the change of flow goes to the ramps between them: to the on-ramps
// where it rises, to the off-ramps where it falls (split equally among ramps of one kind),
// and where both kinds lie there, `exchange_pct` of the upstream flow also leaves by the
// off-ramps and enters again by the on-ramps. The change is taken against the modelled
// flow, so a change no ramp can carry does not accumulate. Each ramp's flow becomes its
// RampShare (a share of the mainline flow just upstream, network/od.h). Units: veh/h, %.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "noisevsl/network/params.h"

namespace noisevsl::network {

// What the split could not do, counted in (count gap, hour, group) cases: the flow rises
// but no on-ramp lies between the counts; it falls but no off-ramp does; the off-ramps
// would take more than the mainline carries (capped at kMaxOffShare); ramps before the
// first count or after the last (they get share 0); an on-ramp with flow onto an empty
// mainline (no share can carry it).
struct SplitCounts {
  std::int64_t rise_without_on_ramp = 0;
  std::int64_t fall_without_off_ramp = 0;
  std::int64_t off_capped = 0;
  std::int64_t ramps_outside_counts = 0;
  std::int64_t on_onto_empty_mainline = 0;
};
inline constexpr double kMaxOffShare = 0.95;

// The share of every ramp of `spec` (in its order). Precondition: `counts` is non-empty,
// spec.count_points has the same size, chainages strictly increasing, ramps in driving
// order (ValidateNetwork).
std::vector<RampShare> RampSharesFromCounts(const NetworkSpec& spec,
                                            const std::vector<GroupHourFlows>& counts,
                                            double exchange_pct, SplitCounts* anomalies);

}  // namespace noisevsl::network
