// The results report of an experiment folder (docs/report.md, docs/outputs.md): tables of
// our statistics over seeds next to the paper's published numbers (Tables III–V, §III-C,
// §IV-C), gnuplot figures (paper Figs. 2–6 and a trade-off plot), DIR/report.md and a
// self-contained DIR/report.html (figures inlined as base64 PNG), all written atomically.
//
// Figures are optional: without gnuplot the tables and the report are still written and
// the report says which figures are missing and why; WriteReport then returns OK (the
// outcome lists the problem) unless ReportOptions::require_figures is set (kExternal).
#pragma once

#include <string>
#include <vector>

#include "noisevsl/common/env.h"
#include "noisevsl/common/status.h"
#include "noisevsl/report/figures.h"
#include "noisevsl/report/tables.h"

namespace noisevsl::report {

struct ReportOptions {
  Env* env = nullptr;               // nullptr = Env::Default()
  bool figures = true;              // false: write figure data and scripts, do not run gnuplot
  bool require_figures = false;     // a figure failure makes WriteReport fail (kExternal)
  std::string gnuplot = "gnuplot";  // program name (PATH) or path
  Tolerances tolerances;            // "against the paper" reproduction tolerances
  std::string baseline;             // ΔLeq reference scenario; "" = the baseline role
};

struct ReportOutcome {
  std::vector<std::string> files;     // written, relative to DIR
  std::vector<std::string> warnings;  // not fatal: missing series, figures not drawn, ...
  Status figures_status;              // OK or why figures are missing (kExternal)
  ReportTables tables;
  FigureSet figures;
};

// Builds the whole report in DIR. Errors: NotFound/InvalidInput for a missing or malformed
// summary.json, run.json, calibration.json or CSV (the message names the file, line or key);
// kIoError when a file cannot be written; kExternal only with require_figures.
Result<ReportOutcome> BuildReport(const std::string& dir, const ReportOptions& options = {});

// BuildReport without the outcome: what the experiment runner calls after the last run.
Status WriteReport(const std::string& dir, const ReportOptions& options = {});

// The report documents from already built pieces (exposed for tests).
std::string RenderMarkdown(const ExperimentResults& results, const PaperResults& paper,
                           const ReportTables& tables, const FigureSet& figures,
                           const Tolerances& tol, const std::vector<std::string>& warnings);
// `png_bytes[i]` is the PNG of figures.figures[i] (empty if not rendered).
std::string RenderHtml(const ExperimentResults& results, const PaperResults& paper,
                       const ReportTables& tables, const FigureSet& figures,
                       const std::vector<std::string>& png_bytes, const Tolerances& tol,
                       const std::vector<std::string>& warnings);

// Standard base64 (RFC 4648) with padding.
std::string Base64(std::string_view bytes);

// Where the demand comes from, for captions (summary.json "setup", demand::
// DescribeDemandSource), escaped; a folder written before the setup was recorded says so.
std::string DemandSourceLabel(const ExperimentResults& results);
// Its short form, for figure titles (the long one goes into the caption).
std::string DemandSourceTitle(const ExperimentResults& results);
// The report's warning when the evaluated window is not the paper's 24 h (the setup's
// duration_h − discard_h): e.g. "**Window:** this experiment evaluates 1.5 h ...". Empty for
// a 24 h window or a folder without the setup.
std::string EvaluationWindowNote(const ExperimentResults& results);
// The road a folder's experiment ran when it has several gantries (summary.json setup
// "gantries"): which gantry's zone the report shows. "" for the corridor.
std::string RoadNote(const ExperimentResults& results);

}  // namespace noisevsl::report
