#include "noisevsl/network/layout.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

namespace noisevsl::network {

namespace {

// Every chainage an edge must start or end at, sorted, closer ones merged.
std::vector<double> CutPoints(const NetworkSpec& s, double length_m) {
  std::vector<double> x = {0, length_m};
  double b = 0;
  for (const SectionSpec& sec : s.sections) x.push_back(b += sec.length_m);
  for (const RampSpec& r : s.ramps) {
    x.push_back(r.at_m);
    if (r.kind == RampKind::kOn) x.push_back(r.at_m + r.accel_lane_m);
    if (r.kind == RampKind::kOff && r.decel_lane_m > 0) x.push_back(r.at_m - r.decel_lane_m);
  }
  for (const GantrySpec& g : s.gantries) {
    x.push_back(g.at_m - g.perception_m);
    x.push_back(g.at_m);
    x.push_back(g.at_m + g.evaluation_m);
  }
  std::sort(x.begin(), x.end());
  std::vector<double> out;
  for (double v : x) {
    if (v < 0 || v > length_m) continue;
    if (out.empty() || v - out.back() >= kMinEdgeM) out.push_back(v);
  }
  if (length_m - out.back() < kMinEdgeM) out.back() = length_m;  // the road's end stays exact
  return out;
}

// The section a chainage lies in (the last one at the road's end).
const SectionSpec& SectionAt(const NetworkSpec& s, double x_m) {
  double b = 0;
  for (const SectionSpec& sec : s.sections) {
    b += sec.length_m;
    if (x_m < b) return sec;
  }
  return s.sections.back();
}

// The index of the cut point nearest to x (x itself or the point it merged into).
std::size_t NodeAt(const std::vector<double>& cuts, double x_m) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < cuts.size(); ++i)
    if (std::abs(cuts[i] - x_m) < std::abs(cuts[best] - x_m)) best = i;
  return best;
}

ZoneEdges ZoneOf(const Layout& l, std::size_t from_node, std::size_t to_node) {
  ZoneEdges z;
  z.start_m = l.mainline[from_node].start_m;
  z.end_m = l.mainline[to_node - 1].end_m;
  z.length_m = z.end_m - z.start_m;
  for (std::size_t i = from_node; i < to_node; ++i) z.edges.push_back(l.mainline[i].id);
  return z;
}

// The edge holding chainage at_m (the last one at the road's end), the loop kept 0.5 m
// inside it (SUMO places a loop on a lane, not on a junction).
CountSection CountSectionAt(const Layout& l, const CountPointSpec& c) {
  std::size_t i = 0;
  while (i + 1 < l.mainline.size() && c.at_m >= l.mainline[i].end_m) ++i;
  const MainlineEdge& e = l.mainline[i];
  const double len = e.end_m - e.start_m;
  const double pos =
      std::clamp(c.at_m - e.start_m, std::min(0.5, len / 2), std::max(len - 0.5, len / 2));
  return {c.name, c.at_m, e.id, pos, e.lanes};
}

}  // namespace

Layout RoadLayout(const NetworkSpec& s) {
  Layout l;
  l.kind = NetworkKind::kRoad;
  l.length_m = RoadLengthM(s);
  l.lane_width_m = s.lane_width_m;
  l.speed_kmh = s.speed_kmh;
  const std::vector<double> cuts = CutPoints(s, l.length_m);
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    MainlineEdge e;
    e.id = fmt::format("m{}", i);
    e.start_m = cuts[i];
    e.end_m = cuts[i + 1];
    const SectionSpec& sec = SectionAt(s, 0.5 * (e.start_m + e.end_m));
    e.lanes = sec.lanes;
    e.gradient_pct = sec.gradient_pct;
    l.mainline.push_back(e);
  }
  for (std::size_t k = 0; k < s.ramps.size(); ++k) {
    const RampSpec& r = s.ramps[k];
    const std::size_t node = NodeAt(cuts, r.at_m);
    l.ramps.push_back({r.name, k, r.kind, cuts[node], node, r.lanes, r.speed_kmh});
    if (r.kind == RampKind::kOff) {
      if (r.decel_lane_m <= 0) continue;
      for (std::size_t i = NodeAt(cuts, r.at_m - r.decel_lane_m); i < node; ++i) {
        l.mainline[i].lanes += r.lanes;
        l.mainline[i].decel_lanes += r.lanes;
      }
      continue;
    }
    const std::size_t end = NodeAt(cuts, r.at_m + r.accel_lane_m);
    for (std::size_t i = node; i < end; ++i) {
      l.mainline[i].lanes += r.lanes;
      l.mainline[i].accel_lanes += r.lanes;
    }
  }
  for (const GantrySpec& g : s.gantries) {
    GantryLayout gl;
    gl.name = g.name;
    const std::size_t at = NodeAt(cuts, g.at_m);
    gl.at_m = cuts[at];
    gl.e1 = ZoneOf(l, NodeAt(cuts, g.at_m - g.perception_m), at);
    gl.e2 = ZoneOf(l, at, NodeAt(cuts, g.at_m + g.evaluation_m));
    gl.lanes = l.mainline[at].lanes - l.mainline[at].accel_lanes - l.mainline[at].decel_lanes;
    l.gantries.push_back(std::move(gl));
  }
  for (const CountPointSpec& c : s.count_points) l.counts.push_back(CountSectionAt(l, c));
  return l;
}

Layout CorridorLayout(double warmup_m, double e1_m, double e2_m, int lanes, double lane_width_m,
                      double speed_kmh) {
  Layout l;
  l.kind = NetworkKind::kCorridor;
  l.length_m = warmup_m + e1_m + e2_m;
  l.lane_width_m = lane_width_m;
  l.speed_kmh = speed_kmh;
  l.mainline = {{"warmup", 0, warmup_m, lanes, 0, 0},
                {"E1", warmup_m, warmup_m + e1_m, lanes, 0, 0},
                {"E2", warmup_m + e1_m, l.length_m, lanes, 0, 0}};
  l.gantries = {{"gantry", warmup_m + e1_m, ZoneOf(l, 1, 2), ZoneOf(l, 2, 3), lanes}};
  l.gantries[0].e1.length_m = e1_m;
  l.gantries[0].e2.length_m = e2_m;
  return l;
}

}  // namespace noisevsl::network
