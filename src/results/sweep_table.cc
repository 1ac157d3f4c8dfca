// sweep.csv: writer and reader (results/sweep_table.h).
#include "noisevsl/results/sweep_table.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <utility>

#include "noisevsl/common/text.h"
#include "noisevsl/results/csv.h"

namespace noisevsl::results {
namespace {

std::string Num(double v) { return std::isfinite(v) ? fmt::format("{:.4f}", v) : ""; }

bool EndsWith(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

}  // namespace

int SweepTable::Metric(std::string_view name) const {
  const auto it = std::find(metrics.begin(), metrics.end(), name);
  return it == metrics.end() ? -1 : static_cast<int>(it - metrics.begin());
}

std::string Violation::Message(std::string_view axis, std::string_view metric) const {
  return fmt::format("{} -> {}: {} {:.4f} -> {:.4f} as {} {} -> {}", from->point, to->point, metric,
                     y_from, y_to, axis, from->axis_values[axis_index],
                     to->axis_values[axis_index]);
}

std::vector<Violation> MonotonicViolationPairs(const SweepTable& table, std::string_view axis,
                                               std::string_view metric, std::string_view scenario,
                                               bool non_increasing, double tolerance) {
  std::vector<Violation> out;
  const auto a = std::find(table.axes.begin(), table.axes.end(), axis);
  const int m = table.Metric(metric);
  if (a == table.axes.end() || m < 0) return out;
  const std::size_t ai = static_cast<std::size_t>(a - table.axes.begin());
  const auto mean = [m](const SweepRow& r) { return r.metrics[static_cast<std::size_t>(m)].mean; };
  // group (the other axes' values) -> (axis value, row)
  std::map<std::vector<std::string>, std::vector<std::pair<double, const SweepRow*>>> groups;
  for (const SweepRow& r : table.rows) {
    if (r.scenario != scenario || ai >= r.axis_values.size()) continue;
    char* end = nullptr;
    const double x = std::strtod(r.axis_values[ai].c_str(), &end);
    if (end == r.axis_values[ai].c_str() || *end != '\0' || !std::isfinite(x)) continue;
    if (!std::isfinite(mean(r))) continue;
    std::vector<std::string> key = r.axis_values;
    key.erase(key.begin() + static_cast<std::ptrdiff_t>(ai));
    groups[key].emplace_back(x, &r);
  }
  for (auto& [key, rows] : groups) {
    std::stable_sort(rows.begin(), rows.end(),
                     [](const auto& l, const auto& r) { return l.first < r.first; });
    for (std::size_t k = 1; k < rows.size(); ++k) {
      const double y0 = mean(*rows[k - 1].second), y1 = mean(*rows[k].second);
      const bool wrong = non_increasing ? y1 > y0 + tolerance : y1 < y0 - tolerance;
      if (wrong) {
        out.push_back(
            {rows[k - 1].second, rows[k].second, ai, rows[k - 1].first, rows[k].first, y0, y1});
      }
    }
  }
  return out;
}

std::vector<std::string> MonotonicViolations(const SweepTable& table, std::string_view axis,
                                             std::string_view metric, std::string_view scenario,
                                             bool non_increasing, double tolerance) {
  if (std::find(table.axes.begin(), table.axes.end(), axis) == table.axes.end() ||
      table.Metric(metric) < 0) {
    return {fmt::format("no axis {} or metric {}", axis, metric)};
  }
  std::vector<std::string> out;
  for (const Violation& v :
       MonotonicViolationPairs(table, axis, metric, scenario, non_increasing, tolerance)) {
    out.push_back(v.Message(axis, metric));
  }
  return out;
}

std::string SweepCsv(const SweepTable& table) {
  std::string out = "point,scenario,static_from";
  for (const std::string& a : table.axes) out += fmt::format(",{}", CsvField(a));
  out += ",n_ok";
  for (const std::string& m : table.metrics) out += fmt::format(",{}_mean,{}_sd", m, m);
  out += "\n";
  for (const SweepRow& r : table.rows) {
    out +=
        fmt::format("{},{},{}", CsvField(r.point), CsvField(r.scenario), CsvField(r.static_from));
    for (const std::string& v : r.axis_values) out += fmt::format(",{}", CsvField(v));
    out += fmt::format(",{}", r.n_ok);
    for (const MeanSd& m : r.metrics) out += fmt::format(",{},{}", Num(m.mean), Num(m.sd));
    out += "\n";
  }
  return out;
}

Result<SweepTable> ParseSweepCsv(std::string_view text, const std::string& name) {
  Result<CsvTable> csv = CsvTable::Parse(text, name);
  if (!csv.ok()) return csv.status();
  const std::vector<std::string>& h = csv->header();
  if (h.size() < 4 || h[0] != "point" || h[1] != "scenario" || h[2] != "static_from") {
    return Status::InvalidInput(fmt::format(
        "{}:1: expected a header point,scenario,static_from,...", QuoteInput(name, 200)));
  }
  SweepTable t;
  std::size_t k = 3;
  for (; k < h.size() && h[k] != "n_ok"; ++k) t.axes.push_back(h[k]);
  if (k == h.size())
    return Status::InvalidInput(fmt::format("{}:1: no n_ok column", QuoteInput(name, 200)));
  for (++k; k + 1 < h.size(); k += 2) {
    const std::string_view col = h[k];
    const std::string_view metric = col.substr(0, col.size() >= 5 ? col.size() - 5 : 0);
    if (!EndsWith(col, "_mean") || h[k + 1] != fmt::format("{}_sd", metric)) {
      return Status::InvalidInput(
          fmt::format("{}:1: column {}: expected <metric>_mean, <metric>_sd", QuoteInput(name, 200),
                      QuoteInput(h[k])));
    }
    t.metrics.emplace_back(metric);
  }
  if (k != h.size())
    return Status::InvalidInput(
        fmt::format("{}:1: a metric without its _sd", QuoteInput(name, 200)));
  std::vector<std::string> points, scenarios, from;
  NOISEVSL_RETURN_IF_ERROR(csv->StringColumn("point", &points));
  NOISEVSL_RETURN_IF_ERROR(csv->StringColumn("scenario", &scenarios));
  NOISEVSL_RETURN_IF_ERROR(csv->StringColumn("static_from", &from));
  std::vector<std::vector<std::string>> axes(t.axes.size());
  for (std::size_t a = 0; a < t.axes.size(); ++a)
    NOISEVSL_RETURN_IF_ERROR(csv->StringColumn(t.axes[a], &axes[a]));
  std::vector<double> n_ok;
  NOISEVSL_RETURN_IF_ERROR(csv->NumberColumn("n_ok", &n_ok, false));
  std::vector<std::vector<double>> means(t.metrics.size()), sds(t.metrics.size());
  for (std::size_t m = 0; m < t.metrics.size(); ++m) {
    NOISEVSL_RETURN_IF_ERROR(csv->NumberColumn(t.metrics[m] + "_mean", &means[m], true));
    NOISEVSL_RETURN_IF_ERROR(csv->NumberColumn(t.metrics[m] + "_sd", &sds[m], true));
  }
  for (std::size_t i = 0; i < csv->rows(); ++i) {
    SweepRow r;
    r.point = points[i];
    r.scenario = scenarios[i];
    r.static_from = from[i];
    for (std::size_t a = 0; a < t.axes.size(); ++a) r.axis_values.push_back(axes[a][i]);
    if (!(n_ok[i] >= 0 && n_ok[i] <= 1e6 && n_ok[i] == std::floor(n_ok[i]))) {
      return Status::InvalidInput(
          fmt::format("{}: row {}: n_ok: expected a count", QuoteInput(name, 200), i + 1));
    }
    r.n_ok = static_cast<int>(n_ok[i]);
    for (std::size_t m = 0; m < t.metrics.size(); ++m) {
      MeanSd s;
      s.mean = means[m][i];
      s.sd = sds[m][i];
      s.n = r.n_ok;
      r.metrics.push_back(s);
    }
    t.rows.push_back(std::move(r));
  }
  return t;
}

}  // namespace noisevsl::results
