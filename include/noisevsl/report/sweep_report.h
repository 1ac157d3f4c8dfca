// The sweep report (docs/sweeps.md): DIR/sweep_report.md and a self-contained
// DIR/sweep_report.html from DIR/sweep.csv (results/sweep_table.h) — the table per point ×
// scenario, the mobility–noise Pareto figure (ΔLeq 24 h in dB against the mean speed of all
// vehicles over 24 h in km/h: S2 per point, S1 and S3 as reference points, the non-dominated
// S2 points of each condition marked, the paper's S2 point), one sensitivity figure per axis
// (ΔLeq 24 h of S2 and S3 against the axis value) and the monotonic sanity checks with the
// cause of a failure where it is known. Conditions: the values of the axes that are not
// control.* decisions (demand, fleet, compliance); fronts compare decisions within one. Figures:
// gnuplot scripts and their data files in DIR/sweep_figures/data/ (every text from the input is a
// data field or an inert literal, report/figures.h GnuplotLiteral), rendered as report/figures.h
// does.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "noisevsl/common/env.h"
#include "noisevsl/common/status.h"
#include "noisevsl/results/sweep_table.h"

namespace noisevsl::report {

struct SweepReportOptions {
  Env* env = nullptr;
  bool figures = true;  // render with gnuplot (data and scripts are always written)
  std::string gnuplot = "gnuplot";
  // The base configuration's control interval, stages and warm-up: whether the controller's
  // initial descent from stage 0 reaches into the evaluated window (the N_persist check).
  double control_interval_s = 60;
  int num_stages = 5;
  double discard_s = 3600;
};

// For points (speed km/h: higher is better, ΔLeq dB: lower is better): true where no other
// point is at least as good in both and better in one. NaN points are never non-dominated.
std::vector<bool> NonDominated(const std::vector<std::pair<double, double>>& speed_dleq);

// Writes the report of DIR (which holds sweep.csv). Errors: sweep.csv missing or malformed
// (kInvalidInput naming it), I/O. A figure gnuplot could not draw is reported in the report
// (not an error).
Status WriteSweepReport(const std::string& dir, const SweepReportOptions& options);

}  // namespace noisevsl::report
