// The paper's published results (Meng, Arockiasamy, Vinel, ITSC 2026), as printed in its
// Tables III, IV, V and the text of §III-C and §IV-C, read from data/paper/paper_results.json
// (embedded in the program). Units as in the paper: dB(A), km/h, m/s, m/s², percent.
// Keys: scenarios "S1".."S3", classes "car"/"hgv"/"all", periods "day"/"evening"/"night".
#pragma once

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "noisevsl/common/status.h"

namespace noisevsl::report {

struct PaperResults {
  std::string title, venue, demand;
  int seeds = 0;
  // Table III (24 h).
  std::string table3_cite;
  std::map<std::string, double> leq_24h_dba;                       // scenario → dB(A)
  std::map<std::string, double> delta_leq_dba;                     // scenario → dB vs S1
  std::map<std::string, std::map<std::string, double>> speed_kmh;  // class → scenario → km/h
  // Table IV (per period; speed of all vehicles).
  std::string table4_cite;
  std::map<std::string, std::map<std::string, double>> period_leq_dba;    // period → scenario
  std::map<std::string, std::map<std::string, double>> period_speed_kmh;  // period → scenario
  // Table V and §IV-C: S2 stage shares in percent per period, mean transitions per period.
  std::string table5_cite, transitions_cite;
  std::map<std::string, std::vector<double>> stage_share_pct;
  std::map<std::string, double> transitions;
  // §IV-C: class → metric ("speed_sd_mps", "max_decel_mps2") → scenario.
  std::string stability_cite;
  std::map<std::string, std::map<std::string, std::map<std::string, double>>> stability;
  // §III-C: L̄_p per period and ΔL.
  std::string calibration_cite;
  std::map<std::string, double> calibration_mean_level_dba;
  double delta_l_db = 0;
  // Abstract / §V.
  std::string headline_cite;
  double s2_minus_s3_speed_kmh = 0;
};

// Parses paper_results.json text; errors name `name` and the key path.
Result<PaperResults> ParsePaperResults(std::string_view json_text, const std::string& name);
// The embedded data/paper/paper_results.json; a broken embedded file is kInternal.
Result<PaperResults> EmbeddedPaperResults();

// Look-up helper: the value at `key` or nullopt.
std::optional<double> Lookup(const std::map<std::string, double>& m, const std::string& key);

}  // namespace noisevsl::report
