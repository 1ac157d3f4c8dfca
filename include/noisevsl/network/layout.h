// Layout: a road resolved into what the simulator builds and reads (issue #25,
// docs/networks.md): the mainline as consecutive edges cut at every chainage that matters
// (section boundaries, ramps, acceleration-lane ends, gantry zone boundaries), so every
// gantry zone is a whole number of edges; the ramps' edges; each gantry's E1 and E2 as
// edge lists with their exact chainage span. The corridor is the layout of three edges
// (warmup, E1, E2) and one gantry. Units: m (chainage from the start of the road), lanes.
#pragma once

#include <string>
#include <vector>

#include "noisevsl/network/params.h"

namespace noisevsl::network {

// One mainline edge [start_m, end_m). Its rightmost `accel_lanes` lanes (index 0..) are an
// on-ramp's acceleration lanes: they start at the merge and end, without a connection, at
// end_m of the last edge of that ramp's acceleration lane.
struct MainlineEdge {
  std::string id;
  double start_m = 0, end_m = 0;
  int lanes = 0;        // all lanes, acceleration lanes included
  int accel_lanes = 0;  // of them, the acceleration lanes
  int decel_lanes = 0;  // of them, an off-ramp's deceleration lanes (rightmost, index 0..)
  double gradient_pct = 0;
};

struct RampEdge {
  std::string id;        // the ramp's name
  std::size_t ramp = 0;  // index in NetworkSpec::ramps
  RampKind kind = RampKind::kOn;
  double at_m = 0;
  std::size_t node = 0;  // the mainline node (between mainline[node − 1] and mainline[node])
  int lanes = 1;
  double speed_kmh = 80;
};

// A gantry zone: the edges covering [start_m, end_m], whole edges.
struct ZoneEdges {
  double start_m = 0, end_m = 0;
  double length_m = 0;  // end_m − start_m (the corridor: its e1_m or e2_m as given)
  std::vector<std::string> edges;
};

struct GantryLayout {
  std::string name;
  double at_m = 0;
  ZoneEdges e1, e2;
  int lanes = 0;  // through lanes at the display cross-section
};

// A counting cross-section: its edge, the position on it and the through lanes there.
struct CountSection {
  std::string name;
  double at_m = 0;
  std::string edge;
  double pos_m = 0;  // from the edge's start, at least 0.5 m inside it
  int lanes = 0;     // all lanes of the edge (an acceleration lane is counted too)
};

struct Layout {
  NetworkKind kind = NetworkKind::kCorridor;
  double length_m = 0;
  double lane_width_m = 3.5;
  double speed_kmh = 100;
  std::vector<MainlineEdge> mainline;  // in driving order, end_m of one = start_m of the next
  std::vector<RampEdge> ramps;         // in driving order
  std::vector<GantryLayout> gantries;  // in driving order
  std::vector<CountSection> counts;    // in driving order (spec.count_points)
};

// Cut points closer than this merge into the first (no edge is shorter than 1 m).
inline constexpr double kMinEdgeM = 1;

// The layout of a road description. Precondition: ValidateNetwork(spec) found nothing.
Layout RoadLayout(const NetworkSpec& spec);

// The paper's corridor: edges "warmup", "E1", "E2" of the given lengths and lanes, one
// gantry named "gantry" at the E1/E2 boundary.
Layout CorridorLayout(double warmup_m, double e1_m, double e2_m, int lanes, double lane_width_m,
                      double speed_kmh);

}  // namespace noisevsl::network
