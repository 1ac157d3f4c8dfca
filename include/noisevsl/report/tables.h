// The report's tables (docs/report.md): our statistics over seeds next to the paper's
// published value (paper Tables III, IV, V, §III-C, §IV-C) and the difference, plus the
// "against the paper" verdicts. Every table is written as CSV and Markdown.
//
// Rules: means and sample sds (n − 1) over the successful seeds come from summary.json.
// A difference between scenarios (ΔLeq vs the baseline, S2 − S3 speed) is the difference
// of the means; its sd is the sample sd of the per-seed paired differences (run.json of
// seeds that succeeded in both scenarios), n the number of pairs. Stage shares are shown
// in percent. "diff" is always (this run − paper).
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "noisevsl/report/paper.h"
#include "noisevsl/report/results.h"

namespace noisevsl::report {

// One row: key cells (metric, scenario, period, ...), our value, the paper's.
struct TableRow {
  std::vector<std::string> keys;
  std::string unit;
  MeanSd ours;
  std::optional<double> paper;
  std::string paper_ref;  // "Table III", "§IV-C", "derived from Table IV"
  int decimals = 2;       // Markdown display precision

  [[nodiscard]] std::optional<double> Diff() const;  // ours.mean − paper, if both finite
};

struct Table {
  std::string id;     // file stem: "table3_overall"
  std::string title;  // "Table III — 24 h performance"
  std::vector<std::string> key_columns;
  std::vector<TableRow> rows;
  std::string note;  // how the numbers were computed (Markdown, one paragraph)

  // CSV: key columns, unit, mean, sd, n, paper, diff, paper_ref; numbers with 4 decimals,
  // empty fields where a value is missing.
  [[nodiscard]] std::string ToCsv() const;
  // A Markdown table: keys | this run (mean ± sd) | n | paper | this − paper | source.
  [[nodiscard]] std::string ToMarkdown() const;
  // An HTML <table> (escaped), same columns as Markdown.
  [[nodiscard]] std::string ToHtml() const;
  // Finds a row by its key cells (tests, report text); nullptr if absent.
  [[nodiscard]] const TableRow* Find(const std::vector<std::string>& keys) const;
};

// Reproduction tolerances of the "against the paper" section (absolute differences).
struct Tolerances {
  double level_db = 1.0;   // ΔLeq
  double speed_kmh = 5.0;  // mean speeds, S2 − S3 speed difference
  double share_pp = 10.0;  // every stage share of a period, percentage points
};

enum class Verdict { kReproduces, kDiffers, kNotAvailable };
const char* VerdictText(Verdict v);  // "reproduces", "differs", "n/a"

// One headline number of the paper and whether our run reproduces it.
struct Headline {
  std::string item;  // "ΔLeq S2 vs S1 (24 h)"
  std::string unit;
  std::string ours_text;   // "-2.71 ± 0.12"
  std::string paper_text;  // "-2.9"
  double diff = kNaN;      // this − paper; for stage distributions the largest |Δ|
  double tolerance = 0;
  Verdict verdict = Verdict::kNotAvailable;
  std::string paper_ref;
};

struct ReportTables {
  std::vector<Table>
      tables;  // table3_overall, table4_periods, table5_stages, stability_e1, calibration
  std::vector<Headline> headlines;
  std::string baseline;  // the ΔLeq reference scenario the tables use
  [[nodiscard]] const Table* Find(const std::string& id) const;
};

// Builds every table and the headline verdicts. `baseline` is the ΔLeq reference; "" = the
// baseline role (ExperimentResults::roles). Paper values are looked up by role.
ReportTables BuildTables(const ExperimentResults& results, const PaperResults& paper,
                         const Tolerances& tol, const std::string& baseline = "");

// The controller scenario of Table V and Fig. 5: S2 (the paper's), else the first with
// stage statistics; nullptr if none.
const ScenarioResults* ControllerScenario(const ExperimentResults& results);

// Mean ± paired sd of (a − b) over seeds with run.json in both scenarios; `get` extracts the
// per-run value (NaN = missing). Mean is the difference of the summary means if given.
MeanSd PairedDifference(const ScenarioResults& a, const ScenarioResults& b,
                        const std::function<double(const RunRecord&)>& get, double mean_a,
                        double mean_b);

// The Markdown of the headline table and its CSV.
std::string HeadlinesMarkdown(const std::vector<Headline>& headlines);
std::string HeadlinesCsv(const std::vector<Headline>& headlines);
std::string HeadlinesHtml(const std::vector<Headline>& headlines);

// Formatting helpers shared by the report writers.
std::string FormatNumber(double v, int decimals);         // "n/a" for NaN
std::string FormatMeanSd(const MeanSd& v, int decimals);  // "1.23 ± 0.04", "1.23" (n<2), "n/a"
std::string HtmlEscape(std::string_view text);

// The noise indicators per scenario and receiver (run.json "receivers", docs/indicators.md):
// Lden, Lnight, Lr day/night, LAFmax, LA10, LA90, night events, IR, mean ± sample sd over the
// successful seeds. nullopt when no run has receivers (older run.json). indicator_table.cc.
std::optional<Table> ReceiverIndicatorsTable(const ExperimentResults& results);
// One receiver of a scenario over its seeds, in the table's order.
struct ReceiverRowStats {
  std::string scenario, receiver, side;
  double offset_m = kNaN;
  std::vector<std::pair<std::string, MeanSd>> values;  // indicator key → stats
};
std::vector<ReceiverRowStats> ReceiverIndicatorStats(const ExperimentResults& results);

}  // namespace noisevsl::report
