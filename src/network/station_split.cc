#include "noisevsl/network/station_split.h"

#include <algorithm>

namespace noisevsl::network {

namespace {

// The ramps (indices into spec.ramps, driving order) with at_m in (from_m, to_m].
std::vector<std::size_t> RampsBetween(const NetworkSpec& spec, double from_m, double to_m) {
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < spec.ramps.size(); ++k)
    if (spec.ramps[k].at_m > from_m && spec.ramps[k].at_m <= to_m) out.push_back(k);
  return out;
}

// One gap between counts, one hour and group: the ramps' shares; q the modelled mainline
// flow, from upstream of the gap to downstream of it.
void SplitGap(const NetworkSpec& spec, const std::vector<std::size_t>& ramps, double target,
              double exchange, int g, int h, double* q, std::vector<RampShare>* out,
              SplitCounts* a) {
  std::size_t ons = 0, offs = 0;
  for (std::size_t k : ramps) (spec.ramps[k].kind == RampKind::kOn ? ons : offs) += 1;
  const double delta = target - *q;
  const double exch = ons > 0 && offs > 0 ? exchange / 100.0 * *q : 0.0;
  double on_total = std::max(0.0, delta) + exch, off_total = std::max(0.0, -delta) + exch;
  if (delta > 0 && ons == 0) ++a->rise_without_on_ramp;
  if (delta < 0 && offs == 0) ++a->fall_without_off_ramp;
  for (std::size_t k : ramps) {
    const bool on = spec.ramps[k].kind == RampKind::kOn;
    const double f =
        on ? on_total / static_cast<double>(ons) : off_total / static_cast<double>(offs);
    double share = 0;
    if (*q > 0) {
      share = f / *q;
    } else if (on && f > 0) {
      ++a->on_onto_empty_mainline;
    }
    if (!on && share > kMaxOffShare) {
      share = kMaxOffShare;
      ++a->off_capped;
    }
    *q += on ? share * *q : -share * *q;
    RampShare& s = (*out)[k];
    (g == 0 ? s.car_pct : s.hgv_pct)[static_cast<std::size_t>(h)] = 100.0 * share;
  }
}

}  // namespace

std::vector<RampShare> RampSharesFromCounts(const NetworkSpec& spec,
                                            const std::vector<GroupHourFlows>& counts,
                                            double exchange_pct, SplitCounts* a) {
  std::vector<RampShare> out(spec.ramps.size());
  const std::vector<CountPointSpec>& pts = spec.count_points;
  if (pts.empty() || counts.size() != pts.size()) return out;
  for (const RampSpec& r : spec.ramps)
    if (r.at_m <= pts.front().at_m || r.at_m > pts.back().at_m) ++a->ramps_outside_counts;
  std::vector<std::vector<std::size_t>> gaps;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i)
    gaps.push_back(RampsBetween(spec, pts[i].at_m, pts[i + 1].at_m));
  for (int g = 0; g < 2; ++g) {
    for (int h = 0; h < 24; ++h) {
      const auto gi = static_cast<std::size_t>(g), hi = static_cast<std::size_t>(h);
      double q = counts[0][gi][hi];
      for (std::size_t i = 0; i < gaps.size(); ++i)
        SplitGap(spec, gaps[i], counts[i + 1][gi][hi], exchange_pct, g, h, &q, &out, a);
    }
  }
  return out;
}

}  // namespace noisevsl::network
