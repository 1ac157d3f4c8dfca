// [network]: the road a study simulates, owned by the network layer (issue #25,
// docs/networks.md). Three kinds: the paper's synthetic corridor ([corridor], one gantry),
// a road description (sections, ramps, lane drops; noisevsl builds the SUMO network with
// netconvert) and the user's own SUMO network (net_file, route). Chainage `at_m` along
// the mainline, from the start of the road in metres, is the one coordinate users give.
// config reads the TOML section into NetworkSpec and reports ValidateNetwork's problems
// with the "network." prefix and the TOML line. Units: m, %, km/h, lanes.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "noisevsl/common/problems.h"

namespace noisevsl::network {

enum class NetworkKind : std::uint8_t { kCorridor, kRoad, kSumo };
std::string_view NetworkKindName(NetworkKind kind);  // "corridor", "road", "sumo"

// [[network.sections]]: one stretch of the mainline in driving order.
struct SectionSpec {
  double length_m = 0;
  int lanes = 0;
  double gradient_pct = 0;  // + uphill in the driving direction
};

enum class RampKind : std::uint8_t { kOn, kOff };

// A ramp's flow as a share of the mainline flow just upstream of it (%), per clock hour
// 0..23 and limit group (car, hgv): the demand of ramps where it does not come from
// stations.
struct RampShare {
  std::array<double, 24> car_pct{}, hgv_pct{};
};

// [[network.ramps]]: an on- or off-ramp joining the mainline at chainage at_m (road) or
// the SUMO edge `edge` that joins or leaves the route (sumo).
struct RampSpec {
  std::string name;  // a safe name (default "ramp<i>"): route and flow ids
  double at_m = 0;   // the merge (on) or diverge (off) cross-section
  RampKind kind = RampKind::kOn;
  int lanes = 1;
  double accel_lane_m = 250;       // on-ramps: length of the acceleration lane (RAA: 250 m)
  double speed_kmh = 80;           // the ramp's lane limit
  std::string edge;                // kind sumo: the ramp's edge
  std::optional<RampShare> share;  // none: demand from stations
  // Off-ramps: length of the deceleration lane, `lanes` added on the right before the
  // diverge that only lead onto the ramp (0 = none: the rightmost through lanes feed it).
  double decel_lane_m = 0;
};

// [[network.gantries]]: a display cross-section at at_m with its perception zone E1
// upstream and evaluation zone E2 downstream (paper §III-A, one per gantry).
struct GantrySpec {
  std::string name;
  double at_m = 0;
  double perception_m = 1000;  // E1: [at_m − perception_m, at_m]
  double evaluation_m = 1000;  // E2: [at_m, at_m + evaluation_m]
};

// Hourly flow per limit group (0 car, 1 hgv) and clock hour 0..23, veh/h.
using GroupHourFlows = std::array<std::array<double, 24>, 2>;

// A counting cross-section on the mainline (a station of [demand.stations], set by config):
// the simulator counts the vehicles passing it; observed_vph is what the station's
// statistics give there (calibration_stations.csv, docs/networks.md §Calibration).
struct CountPointSpec {
  std::string name;          // "st6902": detector ids "<name>_<lane>"
  std::int64_t station = 0;  // DZ_Nr
  double at_m = 0;
  GroupHourFlows observed_vph{};
};

// Most of each list a configuration may hold (every one costs a SUMO edge or detector and
// a controller; the A 66 stretch has 11 gantries and 20 ramps).
inline constexpr std::size_t kMaxSections = 200;
inline constexpr std::size_t kMaxRamps = 200;
inline constexpr std::size_t kMaxGantries = 100;
inline constexpr std::size_t kMaxRouteEdges = 10000;
// A road is at most 500 km long; a section at least 20 m (longer than any vehicle).
inline constexpr double kMaxRoadM = 500000;
inline constexpr double kMinSectionM = 20;
// A road runs on at least this far past the last gantry's E2: vehicles leave every zone
// (its end loops count them) before they leave the simulation.
inline constexpr double kRunOutM = 100;

struct NetworkSpec {
  NetworkKind kind = NetworkKind::kCorridor;
  // kind road:
  std::vector<SectionSpec> sections;
  double lane_width_m = 3.5;
  double speed_kmh = 100;  // the mainline's lane limit (as corridor.entry_speed_kmh)
  // kind sumo:
  std::string net_file;            // resolved against the configuration's folder
  std::vector<std::string> route;  // mainline edges in driving order
  // kinds road and sumo:
  std::vector<RampSpec> ramps;
  std::vector<GantrySpec> gantries;
  // kind road: the ramps' flows come from counts ([demand.stations]), not share_pct.
  bool ramp_flows_from_counts = false;
  std::vector<CountPointSpec> count_points;  // in driving order
};

// The checks between the section's own keys that need no network file: sections and ramps
// in range and in order, ramps on the road (road: at_m inside it, an on-ramp's
// acceleration lane before the road's end), gantries in driving order whose zones lie on
// the road and overlap no other gantry's zones, names unique. Keys relative to [network]
// ("gantries[2].at_m"). For kind sumo the road's length is the route's (LayoutOf checks).
Problems ValidateNetwork(const NetworkSpec& spec);

// The length of a road description (Σ sections), 0 for other kinds.
double RoadLengthM(const NetworkSpec& spec);

}  // namespace noisevsl::network
