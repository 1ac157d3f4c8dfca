#include "noisevsl/sim/network_xml.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace noisevsl::sim {

using network::Layout;
using network::MainlineEdge;
using network::RampEdge;
using network::RampKind;

std::string RampNodeId(const RampEdge& ramp) { return "r_" + ramp.id; }

std::string JunctionId(std::size_t i) { return fmt::format("n{}", i); }

std::size_t MainlineIndex(const Layout& l, const std::string& id) {
  for (std::size_t i = 0; i < l.mainline.size(); ++i)
    if (l.mainline[i].id == id) return i;
  return l.mainline.size();
}

namespace {
constexpr double kEndLoopBeforeEndM = 1;
const MainlineEdge& LastE2Edge(const Layout& l, std::size_t gantry) {
  return l.mainline[MainlineIndex(l, l.gantries[gantry].e2.edges.back())];
}
}  // namespace

std::vector<std::string> EndLoopIds(const Layout& l, std::size_t gantry) {
  std::vector<std::string> out;
  if (l.kind == network::NetworkKind::kCorridor) return out;
  const MainlineEdge& e = LastE2Edge(l, gantry);
  for (int k = 0; k < e.lanes; ++k)
    out.push_back(fmt::format("{}_end_{}", l.gantries[gantry].name, k));
  return out;
}

std::string DetectorsXml(const Layout& l) {
  if (l.kind == network::NetworkKind::kCorridor) return "";
  std::string out =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!-- noisevsl: where each gantry's zone ends "
      "(docs/networks.md) -->\n<additional>\n";
  for (std::size_t g = 0; g < l.gantries.size(); ++g) {
    const MainlineEdge& e = LastE2Edge(l, g);
    const std::vector<std::string> ids = EndLoopIds(l, g);
    for (std::size_t k = 0; k < ids.size(); ++k) {
      out += fmt::format(
          "    <inductionLoop id=\"{}\" lane=\"{}_{}\" pos=\"{}\" period=\"86400\" "
          "file=\"NUL\"/>\n",
          ids[k], e.id, k, e.end_m - e.start_m - kEndLoopBeforeEndM);
    }
  }
  for (const network::CountSection& c : l.counts) {
    for (int k = 0; k < c.lanes; ++k) {
      out += fmt::format(
          "    <inductionLoop id=\"{}_{}\" lane=\"{}_{}\" pos=\"{}\" period=\"86400\" "
          "file=\"NUL\"/>\n",
          c.name, k, c.edge, k, c.pos_m);
    }
  }
  out += "</additional>\n";
  return out;
}

std::vector<std::string> CountLoopIds(const network::CountSection& c) {
  std::vector<std::string> out;
  out.reserve(static_cast<std::size_t>(std::max(c.lanes, 0)));
  for (int k = 0; k < c.lanes; ++k) out.push_back(fmt::format("{}_{}", c.name, k));
  return out;
}

namespace {

// Elevation of each mainline node (m), from the gradients of the edges before it.
std::vector<double> Elevations(const Layout& l) {
  std::vector<double> z = {0};
  for (const MainlineEdge& e : l.mainline)
    z.push_back(z.back() + (e.end_m - e.start_m) * e.gradient_pct / 100);
  return z;
}

bool Flat(const std::vector<double>& z) {
  return std::all_of(z.begin(), z.end(), [](double v) { return v == 0; });
}

// Through lanes of the edge before and after node i: its lanes without the acceleration
// lanes that end at the node (before) or start at it (after).
struct NodeLanes {
  int up = 0, up_first = 0;      // through lanes before the node and the index of the first
  int down = 0, down_first = 0;  // after
};

NodeLanes LanesAt(const Layout& l, std::size_t node) {
  const MainlineEdge& up = l.mainline[node - 1];
  const MainlineEdge& down = l.mainline[node];
  NodeLanes n;
  // Auxiliary lanes (acceleration or deceleration, on the right) ending or starting here.
  const int up_aux = up.accel_lanes + up.decel_lanes,
            down_aux = down.accel_lanes + down.decel_lanes;
  const bool aux_ends = up.accel_lanes > down.accel_lanes || up.decel_lanes > down.decel_lanes;
  const bool aux_starts = down.accel_lanes > up.accel_lanes || down.decel_lanes > up.decel_lanes;
  n.up_first = aux_ends ? up_aux : 0;
  n.up = up.lanes - n.up_first;
  n.down_first = aux_starts ? down_aux : 0;
  n.down = down.lanes - n.down_first;
  return n;
}

std::string Connection(const std::string& from, int from_lane, const std::string& to, int to_lane) {
  return fmt::format("    <connection from=\"{}\" to=\"{}\" fromLane=\"{}\" toLane=\"{}\"/>\n",
                     from, to, from_lane, to_lane);
}

// The mainline lanes through node i: lane k before → lane k after; lanes beyond the lanes
// after end at the node without a connection (a lane drop on the left: its vehicles change
// lanes before it ends, as at an acceleration lane's end; SUMO's zipper nodes collide at
// motorway speeds); lanes after beyond the lanes before come from its leftmost lane.
std::string ThroughConnections(const Layout& l, std::size_t node) {
  const NodeLanes n = LanesAt(l, node);
  const std::string& from = l.mainline[node - 1].id;
  const std::string& to = l.mainline[node].id;
  std::string out;
  for (int k = 0; k < n.down; ++k)
    out += Connection(from, n.up_first + std::min(k, n.up - 1), to, n.down_first + k);
  return out;
}

}  // namespace

std::string NodesXml(const Layout& l) {
  const std::vector<double> z = Elevations(l);
  const bool flat = Flat(z);
  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<nodes>\n";
  for (std::size_t i = 0; i <= l.mainline.size(); ++i) {
    const double x = i < l.mainline.size() ? l.mainline[i].start_m : l.length_m;
    out += fmt::format("    <node id=\"n{}\" x=\"{}\" y=\"0\"{} type=\"priority\"/>\n", i, x,
                       flat ? "" : fmt::format(" z=\"{}\"", z[i]));
  }
  const double y = -(kRampOffsetM + l.lane_width_m * 4);
  for (const RampEdge& r : l.ramps) {
    const double x = r.kind == RampKind::kOn ? r.at_m - kRampLengthM : r.at_m + kRampLengthM;
    out += fmt::format("    <node id=\"{}\" x=\"{}\" y=\"{}\"{} type=\"priority\"/>\n",
                       RampNodeId(r), x, y, flat ? "" : fmt::format(" z=\"{}\"", z[r.node]));
  }
  out += "</nodes>\n";
  return out;
}

std::string EdgesXml(const Layout& l) {
  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<edges>\n";
  const double speed_mps = l.speed_kmh / 3.6;
  for (std::size_t i = 0; i < l.mainline.size(); ++i) {
    const MainlineEdge& e = l.mainline[i];
    out += fmt::format(
        "    <edge id=\"{}\" from=\"n{}\" to=\"n{}\" priority=\"1\" numLanes=\"{}\" speed=\"{}\" "
        "width=\"{}\" "
        "length=\"{}\"/>\n",
        e.id, i, i + 1, e.lanes, speed_mps, l.lane_width_m, e.end_m - e.start_m);
  }
  for (const RampEdge& r : l.ramps) {
    const bool on = r.kind == RampKind::kOn;
    const std::string node = fmt::format("n{}", r.node);
    out += fmt::format(
        "    <edge id=\"{}\" from=\"{}\" to=\"{}\" priority=\"0\" numLanes=\"{}\" speed=\"{}\" "
        "width=\"{}\" length=\"{}\"/>\n",
        r.id, on ? RampNodeId(r) : node, on ? node : RampNodeId(r), r.lanes, r.speed_kmh / 3.6,
        l.lane_width_m, kRampLengthM);
  }
  out += "</edges>\n";
  return out;
}

std::string ConnectionsXml(const Layout& l) {
  if (l.kind == network::NetworkKind::kCorridor) return "";
  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<connections>\n";
  for (std::size_t i = 1; i < l.mainline.size(); ++i) out += ThroughConnections(l, i);
  for (const RampEdge& r : l.ramps) {
    if (r.kind == RampKind::kOn) {  // the ramp's lanes become the acceleration lanes
      for (int k = 0; k < r.lanes; ++k) out += Connection(r.id, k, l.mainline[r.node].id, k);
      continue;
    }
    // The deceleration lanes feed the ramp, or else the rightmost through lanes.
    const MainlineEdge& before = l.mainline[r.node - 1];
    const NodeLanes n = LanesAt(l, r.node);
    for (int k = 0; k < r.lanes; ++k) {
      const int from = before.decel_lanes > 0 ? std::min(k, before.decel_lanes - 1)
                                              : n.up_first + std::min(k, n.up - 1);
      out += Connection(before.id, from, r.id, k);
    }
  }
  out += "</connections>\n";
  return out;
}

}  // namespace noisevsl::sim
