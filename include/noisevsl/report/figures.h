// The report's figures (paper Figs. 2–6 and a mobility–noise trade-off plot), drawn with
// gnuplot run as a child process. Step 1 writes the plotted data as CSV plus one gnuplot
// script per figure into DIR/figures/data/ (the figures can be re-made from them alone:
// `cd figures/data && gnuplot fig3_indicator.gp`); step 2 runs gnuplot and moves each
// PNG (pngcairo) and SVG into DIR/figures/ atomically. Time axes are local clock time,
// levels dB(A), speeds km/h; colours per scenario are fixed (S1 blue, S2 orange, S3 green).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "noisevsl/common/env.h"
#include "noisevsl/common/status.h"
#include "noisevsl/report/paper.h"
#include "noisevsl/report/results.h"
#include "noisevsl/report/tables.h"

namespace noisevsl::report {

struct Figure {
  std::string id;              // file stem: "fig3_indicator" → figures/fig3_indicator.png|svg
  std::string title;           // "Fig. 3 — S1 baseline emission indicator and control target"
  std::string caption;         // what is shown and how it was computed (Markdown)
  bool has_data = false;       // the data file has at least one plotted value
  bool rendered = false;       // PNG and SVG exist
  std::string missing_reason;  // why not rendered
};

struct FigureSet {
  std::vector<Figure> figures;
  std::vector<std::string> warnings;      // missing/short time series etc.
  std::uint32_t representative_seed = 0;  // Fig. 5 (0 = none)
  bool requested = true;                  // rendering was asked for (false: report --no-figures)
  // Figures with data that were asked for but not rendered ("fig3_indicator: why").
  [[nodiscard]] std::vector<std::string> Missing() const {
    std::vector<std::string> out;
    if (!requested) return out;
    for (const auto& f : figures) {
      if (f.has_data && !f.rendered) out.push_back(f.id + ": " + f.missing_reason);
    }
    return out;
  }
};

// Reads the runs' time series and writes figures/data/*.csv and *.gp. Missing time series
// are warnings; a malformed one is an error naming file and line.
Result<FigureSet> WriteFigureData(const ExperimentResults& results, const PaperResults& paper,
                                  const ReportTables& tables, const std::string& figures_dir,
                                  Env* env);

// True when `gnuplot` (a program name on PATH or a path) runs (`gnuplot --version`).
bool GnuplotAvailable(const std::string& gnuplot);

// Runs gnuplot for every figure with data. Figures that fail keep rendered = false with a
// reason; the returned Status is kExternal naming the first failure (gnuplot missing or a
// script error), OK when every figure with data was rendered.
Status RenderFigures(FigureSet* set, const std::string& figures_dir, const std::string& gnuplot,
                     Env* env);

// The representative seed of a scenario: the successful run whose 24 h Leq (run.json) is
// closest to the scenario mean (summary.json); ties go to the smaller seed; 0 if none.
std::uint32_t RepresentativeSeed(const ScenarioResults& scenario);

// A gnuplot double-quoted string literal (quotes included) whose value is `text`, with
// control characters as spaces and invalid UTF-8 as U+FFFD. Every byte outside
// [A-Za-z0-9 ,.:;()%+=/-] is an octal escape \ooo, so the script holds no backquote
// (gnuplot's command substitution), '@' (macro), quote, backslash or line break of the
// input: any text becomes an inert literal (gnuplot 5.4 manual, "quote marks",
// "substitution"). With `enhanced`, enhanced-text markup (^ _ @ & ~ { } \) is escaped
// too, so a label prints as written. Every text in a generated script that comes from a
// configuration, a result file or a data file goes through this function.
std::string GnuplotLiteral(std::string_view text, bool enhanced);
// True if `literal` is of GnuplotLiteral's form: quotes around plain characters
// [A-Za-z0-9 ,.:;()%+=/-], octal escapes \ooo and the enhanced-text escape "\\" — nothing
// gnuplot's lexer substitutes (the check of the fuzz target and the tests).
bool IsInertGnuplotLiteral(std::string_view literal);
// GnuplotLiteral(text, false): exact values (column names, comparisons, file names).
std::string GpStr(std::string_view text);
// GnuplotLiteral(text, true): drawn text (titles, key entries, labels).
std::string GpLabel(std::string_view text);

// Clock-time tic labels for an x axis in hours since midnight of day 1: every `step_h`
// hours from floor(min_h), labelled "HH:00" modulo 24 (e.g. 31 → "07:00").
std::string ClockTics(double min_h, double max_h, int step_h);

}  // namespace noisevsl::report
