// The SUMO scenario of the paper's corridor (§III-A): a straight one-direction motorway
// of three consecutive edges (warm-up, E1, E2) along y = 0 from x = 0, the fleet as one
// vTypeDistribution per CNOSSOS category (one Krauss vType per driver profile), and
// the hourly demand as one <flow> per simulated hour and category.
//
// Units: lengths and coordinates in metres (SUMO network coordinates), times in
// simulation seconds (0 = EvaluationSpec::start_h o'clock), flows veh/h. See docs/demand.md.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "noisevsl/acoustics/cnossos.h"
#include "noisevsl/common/env.h"
#include "noisevsl/common/status.h"
#include "noisevsl/config/scenario.h"
#include "noisevsl/network/layout.h"

namespace noisevsl::sim {

// The three edges, in driving order.
struct CorridorIds {
  std::string warmup_edge = "warmup", e1_edge = "E1", e2_edge = "E2";
};

struct SumoFiles {
  std::string dir;          // the folder holding all files below (absolute or as given)
  std::string net_file;     // dir/corridor.net.xml (built by netconvert)
  std::string route_file;   // dir/demand.rou.xml
  std::string vtype_file;   // dir/vtypes.add.xml
  std::string config_file;  // dir/corridor.sumocfg (file names in it are relative)
  bool detectors = false;   // dir/detectors.add.xml: a road's zone-end loops (network_xml.h)
  CorridorIds ids;
  // x coordinates (m) of the edge boundaries; the corridor runs from x = 0 along y = 0.
  double e1_start_m = 0, e2_start_m = 0, e2_end_m = 0;
  // y (m) of the centre of the carriageway: netconvert places the lanes right of the
  // edge line (spreadType "right"), so the lanes cover y in [-lanes·width, 0].
  double centreline_y_m = 0;
  int lanes = 0;
  double end_s = 0;          // simulation end (duration_h · 3600)
  double step_length_s = 1;  // SUMO step length (evaluation.step_length_s)
  std::vector<int>
      vehicles_per_category;  // vehicles per category (index acoustics::Index) the file inserts
                              // (demand.arrivals = "poisson": their expectation)
  std::string
      netconvert_version;  // "1.15.0", from the header comment netconvert wrote; empty if none
};

// Writes plain XML (nodes/edges), runs `netconvert` (searched on PATH, or `netconvert_program`)
// to build corridor.net.xml, writes vtypes.add.xml, demand.rou.xml and corridor.sumocfg
// into dir (created if missing). Flows use `number` vehicles evenly spaced over each hour,
// rounded with a carried remainder per category so the totals equal the demand; departLane
// "best", departSpeed "max". Deterministic: same inputs → byte-identical files (the
// netconvert header comment with date and paths is removed).
// Errors: kInvalidInput for a fleet that lacks a category with demand, kExternal if
// netconvert is missing or fails (message includes its output), kIoError for files.
Result<SumoFiles> WriteSumoFiles(const config::Scenario& scenario,
                                 const std::vector<std::array<double, 5>>& hourly_flows_vph,
                                 const std::string& dir, Env* env,
                                 const std::string& netconvert_program = "netconvert");

// One lane limit of a replay: from time_s (simulation seconds) on, speed_kmh on every
// lane of a gantry's E1 and E2.
struct LaneLimitStep {
  double time_s, speed_kmh;
};

// One gantry's zone in a replay: a variableSpeedSign `id` on `lanes` with `steps`.
struct ReplayZone {
  std::string id;
  std::vector<std::string> lanes;
  std::vector<LaneLimitStep> steps;
};

// The replay zones of a layout's gantries, `steps[g]` for gantry g: the corridor's one
// sign "noisevsl_limits" on every lane of E1 and E2; a road's "noisevsl_limits_<gantry>"
// on every lane of each gantry's zone edges.
std::vector<ReplayZone> ReplayZonesOf(const network::Layout& layout,
                                      std::vector<std::vector<LaneLimitStep>> steps);

// Writes replay_vss.add.xml (a variableSpeedSign on every lane of E1 and E2 with these
// steps, SUMO's §"Variable Speed Signs") and replay.sumocfg (corridor.sumocfg plus that
// file) into `dir` (files.dir, or a run's own folder: replay.sumocfg then names the files
// of files.dir by a relative path), so bare `sumo`/`sumo-gui -c replay.sumocfg` re-drives a
// run's lane limits without noisevsl. Returns the path of replay.sumocfg. HGV limits below
// the lane limit are not replayed (no per-class speed sign in SUMO 1.15). kInvalidInput for
// no steps, kIoError for files.
Result<std::string> WriteReplayFiles(const SumoFiles& files, const std::vector<ReplayZone>& zones,
                                     const std::string& dir, Env* env);

// "c1_normal" → Category::k1, "c4b_aggressive" → k4b, also "c3" (a distribution id) and
// "c2_normal@veh12" (a type renamed by SUMO). nullopt for anything else. No allocation.
std::optional<acoustics::Category> CategoryFromTypeId(std::string_view type_id);
// The vType id of a category × profile ("c1_normal") and the distribution id ("c1").
std::string TypeId(acoustics::Category category, std::string_view profile);
std::string DistributionId(acoustics::Category category);

// The version a SUMO command-line tool reports ("1.15.0" from "Eclipse SUMO netconvert
// Version 1.15.0"). kExternal if the program cannot run or prints no version.
Result<std::string> SumoToolVersion(const std::string& program);

}  // namespace noisevsl::sim
