// The run summary: what one run folder's run.json holds (docs/outputs.md "run.json";
// docs/results-layer.md). Levels dB(A) (receiver Leq per period and "24h"), speeds km/h
// (space-mean speeds on E2), stability m/s, m/s² and counts (per vehicle crossing E1),
// stage shares fractions 0..1 of a period's control intervals. NaN is JSON null (nothing
// to average: no vehicle, no sample). Names in lists keep the file's order (period order
// of control.target.periods, "24h" first), so writing what was read gives the same bytes.
//
// The seal: run.json lists every result file of the run with its size and FNV-1a 64 digest
// under "files" and ends with "digest", the FNV-1a 64 of its own compact JSON text
// without that key. A folder is complete only if its seal verifies, so a deleted,
// truncated or replaced CSV, or a hand-edited run.json, makes the run incomplete (redone
// on resume, refused by the report). The digests guard against accidents, not against
// someone who can rewrite every file of the folder. run.json is written last.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "noisevsl/common/env.h"
#include "noisevsl/common/status.h"
#include "noisevsl/results/stats.h"

namespace noisevsl::results {

// A number per name, in file order; NaN = null.
using NamedValues = std::vector<std::pair<std::string, double>>;
// A count per name, in file order.
using NamedCounts = std::vector<std::pair<std::string, std::int64_t>>;

// NaN when `name` is not in `values`.
double ValueOf(const NamedValues& values, std::string_view name);

struct ClassSpeed {
  std::string name;                     // "car", "hgv", "all"
  NamedValues period_kmh;               // "24h", then each period
  std::optional<std::int64_t> samples;  // vehicle samples over the 24 h
};

struct ClassStability {
  std::string name;                                            // "car", "hgv"
  double speed_sd_mps = 0, max_decel_mps2 = 0, reversals = 0;  // means over vehicles; NaN: none
  std::int64_t vehicles = 0;
};

struct PeriodStages {
  std::string period;
  std::vector<double> share;                // per stage, fraction of the period's intervals
  std::optional<std::int64_t> transitions;  // stage changes within the period
  std::optional<std::int64_t> intervals;    // control intervals of the period
};

// Metrics per name: "car" → {"travel_time_mean_s": 71.2, ...}, or a period → metrics.
using MetricTable = std::vector<std::pair<std::string, NamedValues>>;

// Mobility through E1 + E2 of one period ("24h" first), by class "car", "hgv", "all":
// passages, travel_time_mean_s, travel_time_p95_s, delay_mean_s, throughput_vph,
// vehicle_hours_h, stops, stops_per_vehicle (docs/outputs.md "mobility").
struct PeriodMobility {
  std::string period;
  MetricTable classes;
};

struct FileSeal {
  std::string name;  // a safe name inside the run folder, "control_60s.csv"
  std::uint64_t bytes = 0;
  std::string fnv1a64;  // 16 hex digits
};

// One receiver of the run (run.json "receivers", docs/outputs.md, docs/indicators.md): where
// it stands, its series file, Leq per control period as leq_dba, and the noise indicators:
// `levels` "leq_24h_dba", "lday_dba", "levening_dba", "lnight_dba", "lden_dba",
// "lr_day_dba", "lr_night_dba", "lafmax_dba", "la10_dba", "la50_dba", "la90_dba" (dB(A)),
// "ir_pct", "ir_night_pct" (%); `hourly` "leq_dba", "lafmax_dba", "la10_dba", "la50_dba",
// "la90_dba", "samples" each by hour of day "00".."23". NaN = null.
struct ReceiverSummary {
  std::string name, series, side;
  double along_m = kNaN, offset_m = kNaN, height_m = kNaN;
  NamedValues leq_dba;
  std::optional<NamedValues> leq_paper_dba;
  NamedValues levels;
  std::optional<std::int64_t> night_events;
  std::vector<std::pair<std::string, NamedValues>> hourly;
};
// The hours of day as run.json keys them.
std::string HourKey(int hour);

// One gantry's zone (its E1 + E2) on a road of several gantries (run.json "gantries",
// issue #25): the zone metrics of the run level, under the gantry's name.
struct GantrySummary {
  std::string name;
  std::vector<ClassSpeed> speed_kmh;
  std::vector<PeriodStages> stages;
  std::vector<ClassStability> stability;
  std::vector<PeriodMobility> mobility;
  MetricTable air;
};

// The vehicles one count section (a station of [demand.stations]) saw per simulated hour
// h (simulation time [h, h + 1) h, clock hour (start_h + h) mod 24) and limit group (run.json
// "counts", issue #25; warm-up included).
struct SectionCount {
  std::string name;  // "st6902"
  double at_m = 0;
  std::vector<std::int64_t> car, hgv;
};

struct RunSummary {
  bool ok = false;
  std::string scenario;
  std::uint32_t seed = 0;
  std::string config_hash, sumo_version, noisevsl_version;
  double wall_time_s = kNaN, sim_time_s = kNaN;
  NamedValues leq_dba;  // "24h", then each period; empty when absent
  // The receiver's propagation model when not the paper's ("cnossos"; "" = paper, the key
  // is then absent) and, with it, the same Leq under the paper's Eq. 5 for comparison.
  std::string receiver_model;
  std::optional<NamedValues> leq_paper_dba;
  // Every receiver (the first is the one of leq_dba) and the indicators' settings
  // ("day_start_h", ..., "sample_interval_s"); empty/nullopt in run.json of older versions.
  std::vector<ReceiverSummary> receivers;
  std::optional<NamedValues> indicator_settings;
  std::vector<ClassSpeed> speed_kmh;
  std::vector<PeriodStages> stages;
  std::vector<ClassStability> stability;
  std::optional<NamedValues> period_means_dba;  // L̄_p used by the run; nullopt = null
  NamedCounts anomalies;
  std::optional<std::int64_t> vehicles_inserted, vehicles_arrived;
  // Operator metrics (absent in older run.json): mobility, and air per period ("24h"
  // first): co2_kg, nox_g, pm10_g, the same per hour (_per_h), per vehicle-km (co2_g_per_vkm,
  // nox_mg_per_vkm, pm10_mg_per_vkm) and vehicle_km (docs/outputs.md "air").
  std::vector<PeriodMobility> mobility;
  MetricTable air;
  // Every gantry of a road in driving order (absent for the corridor: its one gantry's
  // metrics are the ones above).
  std::vector<GantrySummary> gantries;
  std::vector<SectionCount> counts;  // a road's count sections (absent: none)
  // A road's whole mainline per period ("24h" first): vehicle_km, vehicle_hours_h,
  // mean_speed_kmh, co2_kg, co2_g_per_vkm (absent for the corridor).
  MetricTable road;
  // A failed run ("ok": false).
  std::string error;
  std::optional<int> exit_code;
  // The seal as read: "files", "digest", whether the digest matches the text, and what
  // is wrong with the seal's own shape ("" if nothing; RunSealProblem checks the files).
  std::vector<FileSeal> files;
  std::string digest;
  bool digest_matches = false;
  std::string seal_problem;
};

// run.json of a successful run without its seal, deterministic (2-space indented JSON).
std::string RunSummaryJson(const RunSummary& run);
// run.json of a failed run: {"ok": false, "scenario", "seed", "config_hash", "error",
// "exit_code"}.
std::string FailedRunJson(const std::string& scenario, std::uint32_t seed,
                          const std::string& config_hash, const Status& error);
// `run_json` with "files" (of `files`: name → contents) and "digest" added.
Result<std::string> SealRunJson(std::string_view run_json,
                                const std::vector<std::pair<std::string, std::string>>& files);

// The one parser of run.json. Every section is optional; a present one must have the
// documented shape (kInvalidInput naming `name` and the key path: "run.json:
// stages.day.share[0]: expected a share of control intervals in [0, 1], got 40").
Result<RunSummary> ParseRunSummary(std::string_view text, const std::string& name);
// Reads and parses run_dir/run.json.
Result<RunSummary> ReadRunSummary(const std::string& run_dir, Env* env);

// "" if `run` (parsed from run_dir/run.json) carries a seal that verifies against the
// files in run_dir, else what does not hold, naming the file.
std::string RunSealProblem(const std::string& run_dir, const RunSummary& run, Env* env);

// The resume rule: "" when run_dir/run.json exists, parses, has "ok": true, the given
// config_hash, scenario and seed, and its seal verifies; else why not (names the file).
std::string IncompleteRunReason(const std::string& run_dir, const std::string& config_hash,
                                const std::string& scenario, std::uint32_t seed, Env* env);
// The "config_hash" of run_dir/run.json, or "" when it has none (missing, not JSON, no
// such key).
std::string RunConfigHash(const std::string& run_dir, Env* env);

}  // namespace noisevsl::results
