// The sweep report (report/sweep_report.h): tables, the Pareto and sensitivity figures, the
// monotonic sanity checks, as Markdown and self-contained HTML.
#include "noisevsl/report/sweep_report.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>
#include <set>

#include "noisevsl/common/paths.h"
#include "noisevsl/common/text.h"
#include "noisevsl/report/figures.h"
#include "noisevsl/report/paper.h"
#include "noisevsl/report/report.h"
#include "noisevsl/report/tables.h"

namespace noisevsl::report {
namespace {

using results::MeanSd;
using results::SweepRow;
using results::SweepTable;

constexpr const char* kFigDir = "sweep_figures";

std::string Num(double v, int decimals) {
  if (!std::isfinite(v)) return "";
  std::string s = fmt::format("{:.{}f}", v, decimals);
  if (s.size() > 1 && s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos)
    s = s.substr(1);
  return s;
}

// A CSV field of text from the input: quoted, quotes doubled, control characters as spaces.
std::string Field(std::string_view s) {
  std::string out = "\"";
  for (char c : EscapeInput(s, 400)) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// Markdown cell of input text: escaped (common/text.h), '|', '<', '`' neutralised.
std::string Md(std::string_view s) {
  std::string out;
  for (char c : EscapeInput(s, 400)) {
    if (c == '|' || c == '`' || c == '<' || c == '>' || c == '*' || c == '_' || c == '[' ||
        c == ']') {
      out += '\\';
    }
    out += c;
  }
  return out;
}

double Value(const SweepRow& r, int metric) {
  return metric < 0 ? results::kNaN : r.metrics[static_cast<std::size_t>(metric)].mean;
}

struct Doc {
  std::string md, html;
  void H(int level, const std::string& text) {
    md += std::string(static_cast<std::size_t>(level), '#') + " " + text + "\n\n";
    html += fmt::format("<h{}>{}</h{}>\n", level, HtmlEscape(text), level);
  }
  // `md_text` may hold Markdown code spans; `html_text` is the same, HTML-escaped.
  void P(const std::string& md_text, const std::string& plain) {
    md += md_text + "\n\n";
    html += "<p>" + HtmlEscape(plain) + "</p>\n";
  }
  void Table(const std::vector<std::string>& header,
             const std::vector<std::vector<std::string>>& rows) {
    md += "|";
    for (const auto& h : header) md += fmt::format(" {} |", Md(h));
    md += "\n|";
    for (std::size_t i = 0; i < header.size(); ++i) md += " --- |";
    md += "\n";
    html += "<table>\n<tr>";
    for (const auto& h : header) html += fmt::format("<th>{}</th>", HtmlEscape(h));
    html += "</tr>\n";
    for (const auto& r : rows) {
      md += "|";
      for (const auto& c : r) md += fmt::format(" {} |", Md(c));
      md += "\n";
      html += "<tr>";
      for (const auto& c : r) html += fmt::format("<td>{}</td>", HtmlEscape(EscapeInput(c, 400)));
      html += "</tr>\n";
    }
    md += "\n";
    html += "</table>\n";
  }
};

std::string Preamble(const std::string& id, const std::string& title, int height) {
  return fmt::format(
      "# {}: written by noisevsl sweep with the data files in this folder.\n"
      "if (!exists(\"out\")) out = \"../\"\n"
      "set encoding utf8\n"
      "set datafile separator \",\"\n"
      "set datafile columnheaders\n"
      "set terminal pngcairo size 1000,{} enhanced font \"DejaVu Sans,11\" background rgb "
      "\"white\"\n"
      "set output out.\"{}.png\"\n"
      "set title {}\n"
      "set grid\n",
      id, height, id, GpLabel(title));
}

// The PNG and SVG terminals around one plot body.
std::string Script(const std::string& id, const std::string& title, const std::string& body) {
  std::string s = Preamble(id, title, 560) + body + "unset output\n";
  s += fmt::format(
      "set terminal svg size 1000,560 dynamic enhanced font \"DejaVu Sans,11\" background rgb "
      "\"white\"\nset output out.\"{}.svg\"\nreplot\nunset output\n",
      id);
  return s;
}

}  // namespace

std::vector<bool> NonDominated(const std::vector<std::pair<double, double>>& pts) {
  std::vector<bool> out(pts.size(), false);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto [vi, li] = pts[i];
    if (!std::isfinite(vi) || !std::isfinite(li)) continue;
    bool dominated = false;
    for (std::size_t j = 0; j < pts.size() && !dominated; ++j) {
      const auto [vj, lj] = pts[j];
      if (j == i || !std::isfinite(vj) || !std::isfinite(lj)) continue;
      dominated = vj >= vi && lj <= li && (vj > vi || lj < li);
    }
    out[i] = !dominated;
  }
  return out;
}

namespace {

bool IsOther(const SweepRow& r) {
  return r.scenario != "S1" && r.scenario != "S2" && r.scenario != "S3";
}

// A sweep axis is a decision (what an operator sets: the controller's parameters, control.*)
// or a condition (what the operator meets: demand, fleet, compliance, everything else). A
// Pareto front compares decisions under one condition, so it is drawn per condition.
bool IsDecisionAxis(std::string_view key) { return key.rfind("control.", 0) == 0; }

// The rows a figure draws, by role; a static run shared by several points once.
struct Rows {
  std::vector<const SweepRow*> s2, s1, s3, others;
  std::vector<std::size_t> condition;   // per s2 row: index into conditions
  std::vector<std::string> conditions;  // "demand.heavy_share_pct = 3" ("" without any)
};

Rows RowsOf(const SweepTable& t) {
  Rows out;
  std::set<std::string> s1_seen, s3_seen, others_seen;
  for (const SweepRow& r : t.rows) {
    if (r.scenario == "S2") {
      std::string cond;
      for (std::size_t a = 0; a < t.axes.size(); ++a) {
        if (IsDecisionAxis(t.axes[a])) continue;
        cond += fmt::format("{}{} = {}", cond.empty() ? "" : ", ", t.axes[a], r.axis_values[a]);
      }
      auto it = std::find(out.conditions.begin(), out.conditions.end(), cond);
      if (it == out.conditions.end()) it = out.conditions.insert(out.conditions.end(), cond);
      out.s2.push_back(&r);
      out.condition.push_back(static_cast<std::size_t>(it - out.conditions.begin()));
    }
    if (r.scenario == "S3" && s3_seen.insert(r.static_from).second) out.s3.push_back(&r);
    if (r.scenario == "S1" && s1_seen.insert(r.static_from).second) out.s1.push_back(&r);
    if (IsOther(r) && others_seen.insert(r.scenario + " " + r.static_from).second)
      out.others.push_back(&r);
  }
  return out;
}

// The non-dominated S2 rows within each condition; x_better: the x metric's value with
// "higher is better" (speed as is, travel time negated).
std::vector<bool> FrontPerCondition(const Rows& rows,
                                    const std::function<double(const SweepRow&)>& x_better,
                                    int dleq) {
  std::vector<bool> front(rows.s2.size(), false);
  for (std::size_t c = 0; c < rows.conditions.size(); ++c) {
    std::vector<std::pair<double, double>> pts;
    std::vector<std::size_t> index;
    for (std::size_t i = 0; i < rows.s2.size(); ++i) {
      if (rows.condition[i] != c) continue;
      pts.emplace_back(x_better(*rows.s2[i]), Value(*rows.s2[i], dleq));
      index.push_back(i);
    }
    const std::vector<bool> f = NonDominated(pts);
    for (std::size_t k = 0; k < index.size(); ++k) front[index[k]] = f[k];
  }
  return front;
}

// What the Pareto figures share: the rows, the ΔLeq metric, the data folder.
struct ParetoContext {
  const SweepTable* table;
  const Rows* rows;
  int dleq;
  std::string data_dir;
  Env* env;
};

// "point,<x_name>,delta_leq_db" per row with finite values; a row's label is its point, with
// its scenario for scenarios other than S1–S3.
std::string XyCsv(const std::vector<const SweepRow*>& rows, int x_metric, std::string_view x_name,
                  int dleq) {
  std::string out = fmt::format("point,{},delta_leq_db\n", x_name);
  for (const SweepRow* r : rows) {
    const double x = Value(*r, x_metric), l = Value(*r, dleq);
    if (!std::isfinite(x) || !std::isfinite(l)) continue;
    out += fmt::format("{},{},{}\n", Field(IsOther(*r) ? r->scenario + " " + r->point : r->point),
                       Num(x, 4), Num(l, 4));
  }
  return out;
}

// The front of every condition as one gnuplot data block each (sorted by x, blocks separated
// by two blank lines: `index k`, each with its header line); one condition gives one block.
std::string FrontCsv(const ParetoContext& c, const std::vector<bool>& front, int x_metric,
                     std::string_view x_name) {
  std::string out = fmt::format("point,{},delta_leq_db\n", x_name);
  for (std::size_t k = 0; k < c.rows->conditions.size(); ++k) {
    // Points at the same place (as written) share one line and one label "p06/p08".
    std::map<std::pair<double, std::string>, std::string> at;  // (x, "x,l") -> points
    for (std::size_t i = 0; i < c.rows->s2.size(); ++i) {
      if (!front[i] || c.rows->condition[i] != k) continue;
      const SweepRow& r = *c.rows->s2[i];
      const double x = Value(r, x_metric), l = Value(r, c.dleq);
      if (!std::isfinite(x) || !std::isfinite(l)) continue;
      std::string& label = at[{x, fmt::format("{},{}", Num(x, 4), Num(l, 4))}];
      label += (label.empty() ? "" : "/") + r.point;  // no comma: the CSV separator
    }
    // gnuplot's `set datafile columnheaders` reads the first line of every block as a header.
    if (k > 0) out += fmt::format("\n\npoint,{},delta_leq_db\n", x_name);
    for (const auto& [key, label] : at) out += fmt::format("{},{}\n", Field(label), key.second);
  }
  return out;
}

// The name of condition k in figures and tables: its number (the report lists what it is;
// no text of the input goes into a gnuplot script).
std::string ConditionName(const Rows& rows, std::size_t k) {
  return rows.conditions.size() > 1 ? fmt::format("condition {}", k + 1) : std::string();
}

// The gnuplot plot clauses of the fronts, one per condition (labelled by their points).
std::string FrontPlot(const Rows& rows, const std::string& file) {
  static constexpr const char* kColours[] = {"#d62728", "#9467bd", "#8c564b", "#e377c2",
                                             "#17becf", "#bcbd22", "#1f77b4", "#7f7f7f"};
  std::string out;
  for (std::size_t k = 0; k < rows.conditions.size(); ++k) {
    const std::string title = rows.conditions.size() > 1
                                  ? "non-dominated S2, " + ConditionName(rows, k)
                                  : std::string("non-dominated S2");
    // Labels alternate above and below along the front, so neighbours do not overlap.
    out += fmt::format(
        "{0}'{1}' index {2} using 2:3 with linespoints lw 2 pt 6 ps 2.2 lc rgb \"{3}\" title {4}, "
        "\\\n  '{1}' index {2} using 2:3:(int($0) % 2 == 0 ? stringcolumn(1) : \"\") with labels "
        "offset 1,0.8 font \",9\" notitle, \\\n  '{1}' index {2} using 2:3:(int($0) % 2 == 1 ? "
        "stringcolumn(1) : \"\") with labels offset 1,-0.9 font \",9\" notitle",
        k == 0 ? "" : ", \\\n  ", file, k, kColours[k % 8], GpLabel(title));
  }
  return out;
}

// The other scenarios (configs/operators.toml's comparators), labelled, when there are any.
std::string OthersPlot(const Rows& rows, const std::string& file) {
  if (rows.others.empty()) return std::string();
  return ", \\\n  '" + file + "' using 2:3 with points pt 4 ps 1.4 lc rgb \"#555555\" title " +
         GpLabel("other scenarios") + ", \\\n  '" + file +
         "' using 2:3:1 with labels offset 1,-0.7 font \",8\" tc rgb \"#555555\" notitle";
}

// The plot body of a Pareto figure over the files `<prefix>_{front,s2,s1,s3,other}.csv`.
std::string ParetoBody(const Rows& rows, const std::string& prefix, const std::string& xlabel,
                       const std::string& extra) {
  return "set xlabel " + GpLabel(xlabel) + "\nset ylabel " + GpLabel("ΔLeq 24 h against S1 (dB)") +
         "\nset key outside right top\n"
         "set offsets graph 0.08, graph 0.08, graph 0.06, graph 0.06\nplot " +
         FrontPlot(rows, prefix + "_front.csv") + ", \\\n  '" + prefix +
         "_s2.csv' using 2:3 with points pt 7 ps 1.3 lc rgb \"#ff7f0e\" title " +
         GpLabel("S2 (per point)") + ", \\\n  '" + prefix +
         "_s1.csv' using 2:3 with points pt 5 ps 1.6 lc rgb \"#1f77b4\" title " +
         GpLabel("S1 (reference)") + ", \\\n  '" + prefix +
         "_s3.csv' using 2:3 with points pt 9 ps 1.6 lc rgb \"#2ca02c\" title " +
         GpLabel("S3 (static low)") + OthersPlot(rows, prefix + "_other.csv") + extra + "\n";
}

// Writes the data files of one Pareto figure.
Status WriteParetoData(const ParetoContext& c, const std::string& prefix,
                       const std::vector<bool>& front, int x_metric, std::string_view x_name) {
  const Rows& r = *c.rows;
  const std::string base = c.data_dir + "/" + prefix;
  NOISEVSL_RETURN_IF_ERROR(
      c.env->WriteFileAtomic(base + "_s2.csv", XyCsv(r.s2, x_metric, x_name, c.dleq)));
  NOISEVSL_RETURN_IF_ERROR(
      c.env->WriteFileAtomic(base + "_front.csv", FrontCsv(c, front, x_metric, x_name)));
  NOISEVSL_RETURN_IF_ERROR(
      c.env->WriteFileAtomic(base + "_s1.csv", XyCsv(r.s1, x_metric, x_name, c.dleq)));
  NOISEVSL_RETURN_IF_ERROR(
      c.env->WriteFileAtomic(base + "_s3.csv", XyCsv(r.s3, x_metric, x_name, c.dleq)));
  return c.env->WriteFileAtomic(base + "_other.csv", XyCsv(r.others, x_metric, x_name, c.dleq));
}

struct PaperPoint {
  double speed_kmh = results::kNaN, dleq_db = results::kNaN;
};

PaperPoint PaperS2(const PaperResults& paper) {
  PaperPoint p;
  if (paper.speed_kmh.count("all") != 0 && paper.speed_kmh.at("all").count("S2") != 0)
    p.speed_kmh = paper.speed_kmh.at("all").at("S2");
  if (paper.delta_leq_dba.count("S2") != 0) p.dleq_db = paper.delta_leq_dba.at("S2");
  return p;
}

// ΔLeq against the mean speed, with the paper's S2 point.
Result<Figure> SpeedPareto(const ParetoContext& c, const std::vector<bool>& front, int speed,
                           const PaperPoint& paper) {
  NOISEVSL_RETURN_IF_ERROR(WriteParetoData(c, "pareto", front, speed, "speed_kmh"));
  NOISEVSL_RETURN_IF_ERROR(
      c.env->WriteFileAtomic(c.data_dir + "/pareto_paper.csv",
                             fmt::format("point,speed_kmh,delta_leq_db\npaper,{},{}\n",
                                         Num(paper.speed_kmh, 4), Num(paper.dleq_db, 4))));
  Figure f;
  f.id = "pareto";
  f.title = "Mobility-noise trade-off: ΔLeq 24 h against the mean speed";
  f.caption =
      "ΔLeq 24 h against S1 (dB, lower is quieter) and the mean speed of all vehicles over 24 h "
      "(km/h), means over the seeds; S2 per point, the non-dominated S2 points of each "
      "condition (the values of the axes that are not control.* decisions) joined and "
      "labelled, S1 and S3 of the points as reference points, any other scenario of the points "
      "(labelled with its name), and the paper's S2 point.";
  for (const SweepRow* r : c.rows->s2)
    f.has_data =
        f.has_data || (std::isfinite(Value(*r, speed)) && std::isfinite(Value(*r, c.dleq)));
  const std::string paper_label =
      fmt::format("paper S2 ({} dB at {} km/h)", Num(paper.dleq_db, 1), Num(paper.speed_kmh, 1));
  const std::string extra =
      ", \\\n  'pareto_paper.csv' using 2:3 with points pt 3 ps 2.5 lw 2 lc rgb \"black\" title " +
      GpLabel(paper_label);
  NOISEVSL_RETURN_IF_ERROR(c.env->WriteFileAtomic(
      c.data_dir + "/pareto.gp",
      Script("pareto", f.title,
             ParetoBody(*c.rows, "pareto", "mean speed, all vehicles, 24 h (km/h)", extra))));
  return f;
}

// ΔLeq against the travel time (runs with issue #15's mobility).
Result<Figure> TravelTimePareto(const ParetoContext& c, const std::vector<bool>& front, int tt) {
  NOISEVSL_RETURN_IF_ERROR(WriteParetoData(c, "pareto_tt", front, tt, "travel_time_s"));
  Figure f;
  f.id = "pareto_travel_time";
  f.title = "Mobility-noise trade-off: ΔLeq 24 h against the travel time";
  f.caption =
      "ΔLeq 24 h against S1 (dB) and the mean travel time through E1 + E2 of all vehicles "
      "(s), means over the seeds; S2 per point, the non-dominated S2 points of each condition "
      "joined and labelled (no other S2 point of the condition both at most as slow and at "
      "least as quiet), S1 and S3 as reference points, any other scenario labelled with its "
      "name. The paper reports no travel time.";
  for (const SweepRow* r : c.rows->s2)
    f.has_data = f.has_data || (std::isfinite(Value(*r, tt)) && std::isfinite(Value(*r, c.dleq)));
  NOISEVSL_RETURN_IF_ERROR(c.env->WriteFileAtomic(
      c.data_dir + "/pareto_travel_time.gp",
      Script("pareto_travel_time", f.title,
             ParetoBody(*c.rows, "pareto_tt", "mean travel time through E1 + E2, all vehicles (s)",
                        ""))));
  return f;
}

// ΔLeq of S2 and S3 against the value of axis a.
Result<Figure> SensitivityFigure(const SweepTable& t, std::size_t a, int dleq, int dspeed,
                                 const std::string& data_dir, Env* env) {
  bool numeric = true;
  std::vector<std::string> values;
  for (const SweepRow& r : t.rows) {
    const std::string& v = r.axis_values[a];
    char* end = nullptr;
    std::strtod(v.c_str(), &end);
    if (end == v.c_str() || *end != '\0') numeric = false;
    if (std::find(values.begin(), values.end(), v) == values.end()) values.push_back(v);
  }
  std::string data = "x,label,scenario,point,delta_leq_db,delta_speed_kmh\n";
  Figure f;
  for (const SweepRow& r : t.rows) {
    if (r.scenario != "S2" && r.scenario != "S3") continue;
    const std::string& v = r.axis_values[a];
    const double x =
        numeric ? std::strtod(v.c_str(), nullptr)
                : static_cast<double>(std::find(values.begin(), values.end(), v) - values.begin());
    const double l = Value(r, dleq);
    if (!std::isfinite(l)) continue;
    f.has_data = true;
    data += fmt::format("{},{},{},{},{},{}\n", Num(x, 6), Field(v), r.scenario, Field(r.point),
                        Num(l, 4), Num(Value(r, dspeed), 4));
  }
  f.id = fmt::format("sensitivity_{}", a);
  f.title = "ΔLeq 24 h against " + t.axes[a];
  f.caption = fmt::format(
      "ΔLeq 24 h against S1 (dB) of S2 (orange) and S3 (green) at every point, against the "
      "value of {} (the other axes vary among the points at one value).",
      Md(t.axes[a]));
  const std::string csv = f.id + ".csv";
  NOISEVSL_RETURN_IF_ERROR(env->WriteFileAtomic(fmt::format("{}/{}", data_dir, csv), data));
  NOISEVSL_RETURN_IF_ERROR(env->WriteFileAtomic(
      fmt::format("{}/{}.gp", data_dir, f.id),
      Script(f.id, f.title,
             fmt::format("set xlabel {}\nset ylabel {}\nset key outside right top\n"
                         "set offsets graph 0.05, graph 0.05, 0, 0\n"
                         "plot '{}' using (strcol(3) eq \"S2\" ? $1 : NaN):5{} with points "
                         "pt 7 ps 1.4 lc rgb \"#ff7f0e\" title {}, \\\n"
                         "  '{}' using (strcol(3) eq \"S3\" ? $1 : NaN):5 with points pt 9 "
                         "ps 1.4 lc rgb \"#2ca02c\" title {}\n",
                         GpLabel(t.axes[a]), GpLabel("ΔLeq 24 h against S1 (dB)"), csv,
                         numeric ? "" : ":xtic(2)", GpLabel("S2"), csv, GpLabel("S3")))));
  return f;
}

// The table of every point × scenario.
void PointTable(const SweepTable& t, Doc* doc) {
  const int leq = t.Metric("leq_24h_dba"), dleq = t.Metric("delta_leq_24h_db");
  const int speed = t.Metric("speed_all_24h_kmh"), dspeed = t.Metric("delta_speed_all_24h_kmh");
  const int trans = t.Metric("transitions_total");
  std::vector<std::string> header = {"point", "scenario", "static runs of"};
  for (const auto& a : t.axes) header.push_back(a);
  for (const char* h : {"n", "Leq 24 h (dB(A))", "ΔLeq 24 h (dB)", "speed all 24 h (km/h)",
                        "Δspeed (km/h)", "transitions (all periods)"}) {
    header.emplace_back(h);
  }
  std::vector<std::vector<std::string>> rows;
  for (const SweepRow& r : t.rows) {
    std::vector<std::string> row = {r.point, r.scenario, r.static_from};
    for (const auto& v : r.axis_values) row.push_back(v);
    row.push_back(fmt::format("{}", r.n_ok));
    const auto with_sd = [&](int m, int d) {
      if (m < 0) return std::string();
      const MeanSd& s = r.metrics[static_cast<std::size_t>(m)];
      std::string out = Num(s.mean, d);
      if (std::isfinite(s.sd)) out += " (" + Num(s.sd, d) + ")";
      return out;
    };
    row.push_back(with_sd(leq, 2));
    row.push_back(Num(Value(r, dleq), 2));
    row.push_back(with_sd(speed, 1));
    row.push_back(Num(Value(r, dspeed), 1));
    row.push_back(with_sd(trans, 1));
    rows.push_back(std::move(row));
  }
  doc->Table(header, rows);
}

// The non-dominated S2 points of each condition.
void FrontSection(const SweepTable& t, const Rows& rows, const std::vector<bool>& front, int speed,
                  int dleq, const PaperPoint& paper, Doc* doc) {
  doc->H(2, "Pareto front (S2)");
  std::vector<std::vector<std::string>> table;
  for (std::size_t i = 0; i < rows.s2.size(); ++i) {
    if (!front[i]) continue;
    std::string values;
    for (std::size_t a = 0; a < t.axes.size(); ++a)
      values += fmt::format("{}{} = {}", a ? ", " : "", t.axes[a], rows.s2[i]->axis_values[a]);
    table.push_back({rows.s2[i]->point, ConditionName(rows, rows.condition[i]), values,
                     Num(Value(*rows.s2[i], speed), 1), Num(Value(*rows.s2[i], dleq), 2)});
  }
  const std::string conditions =
      rows.conditions.size() > 1
          ? fmt::format(
                " The {} conditions are the values of the axes that are not control.* "
                "decisions; points of different conditions are not compared.",
                rows.conditions.size())
          : "";
  const std::string text = fmt::format(
      "{} of {} S2 points are non-dominated: no other S2 point of the same condition is both "
      "at least as fast and at least as quiet, and better in one.{} The paper's S2: ΔLeq {} dB "
      "at {} km/h.",
      table.size(), rows.s2.size(), conditions, Num(paper.dleq_db, 1), Num(paper.speed_kmh, 1));
  doc->P(Md(text), text);
  if (rows.conditions.size() > 1) {
    std::vector<std::vector<std::string>> names;
    for (std::size_t k = 0; k < rows.conditions.size(); ++k)
      names.push_back({ConditionName(rows, k), rows.conditions[k]});
    doc->Table({"condition", "axis values"}, names);
  }
  doc->Table({"point", "condition", "axis values", "speed all 24 h (km/h)", "ΔLeq 24 h (dB)"},
             table);
}

// Why "a longer N_persist never adds transitions" can fail in a window shorter than a day:
// every run starts at stage 0 and the controller descends one stage per N_persist control
// intervals; when that descent lasts past the warm-up, its steps are counted in the window,
// and a longer N_persist moves more of them in. A violating pair is explained when the
// descent of its longer N_persist reaches past the warm-up.
bool DescentExplains(const results::Violation& v, const SweepReportOptions& o) {
  const double descent_s = std::max(v.x_from, v.x_to) * o.control_interval_s * (o.num_stages - 1);
  return o.num_stages > 1 && descent_s > o.discard_s;
}

void MonotonicSection(const SweepTable& t, const SweepReportOptions& o, Doc* doc) {
  doc->H(2, "Monotonic sanity");
  struct Check {
    const char* axis;
    const char* metric;
    bool descent;  // the warm-up descent can explain a violation
    const char* rule;
  };
  static constexpr Check kChecks[] = {
      {"control.target.delta_l_db", "leq_24h_dba", false, "a larger ΔL never makes S2 louder"},
      {"control.persist_intervals", "transitions_total", true,
       "a longer N_persist never adds transitions"}};
  bool any = false;
  for (const Check& c : kChecks) {
    if (std::find(t.axes.begin(), t.axes.end(), c.axis) == t.axes.end()) continue;
    any = true;
    const std::vector<results::Violation> v =
        results::MonotonicViolationPairs(t, c.axis, c.metric, "S2", true);
    std::size_t explained = 0;
    std::vector<std::vector<std::string>> rows;
    for (const results::Violation& x : v) {
      const bool e = c.descent && DescentExplains(x, o);
      explained += e ? 1 : 0;
      rows.push_back(
          {x.Message(c.axis, c.metric), e ? "the warm-up descent (below)" : "not explained"});
    }
    std::string line = fmt::format("{}: holds", c.rule);
    if (!v.empty() && explained == v.size()) {
      line = fmt::format("{}: {} pair(s) break it, all explained by the warm-up descent (below)",
                         c.rule, v.size());
    } else if (!v.empty()) {
      line = fmt::format(
          "{}: does NOT hold: {} pair(s) break it, {} explained by the warm-up "
          "descent, {} not explained",
          c.rule, v.size(), explained, v.size() - explained);
    }
    doc->P(line, line);
    if (explained > 0) {
      double longest = 0;
      for (const results::Violation& x : v) longest = std::max({longest, x.x_from, x.x_to});
      const std::string why = fmt::format(
          "Every run starts at stage 0 and the controller descends one stage per N_persist "
          "control intervals ({} s each, {} stages): with N_persist = {} the descent takes up to "
          "{} min, longer than the warm-up ({} min), so its steps are counted in the evaluated "
          "window, and a longer N_persist puts more of them there. It is a property of short "
          "windows: over a full day (docs/studies.md, study b′) the check holds.",
          Num(o.control_interval_s, 0), o.num_stages, Num(longest, 0),
          Num(longest * o.control_interval_s * (o.num_stages - 1) / 60.0, 0),
          Num(o.discard_s / 60.0, 0));
      doc->P(why, why);
    }
    if (!v.empty()) doc->Table({"pair (means over the seeds)", "cause"}, rows);
  }
  if (!any) doc->P("No ΔL or N_persist axis: nothing to check.", "No ΔL or N_persist axis.");
}

// The figures: each rendered PNG inline in the HTML, or why it is not drawn.
void FiguresSection(const FigureSet& set, const std::string& render_note,
                    const std::string& fig_dir, Env* env, Doc* doc) {
  doc->H(2, "Figures");
  if (!render_note.empty()) doc->P("Figures not rendered: " + Md(render_note), render_note);
  for (const Figure& f : set.figures) {
    doc->H(3, f.title);
    doc->md += f.caption + "\n\n";
    doc->html += "<p>" + HtmlEscape(f.caption) + "</p>\n";
    if (f.rendered) {
      doc->md += fmt::format("![{}]({}/{}.png)\n\n", Md(f.title), kFigDir, f.id);
      Result<std::string> png = env->ReadFile(fig_dir + "/" + f.id + ".png");
      if (png.ok()) {
        doc->html += "<figure><img alt=\"" + HtmlEscape(f.title) +
                     "\" src=\"data:image/png;base64," + Base64(*png) + "\"></figure>\n";
      }
    } else {
      const std::string why =
          f.has_data ? (f.missing_reason.empty() ? "not rendered" : f.missing_reason) : "no data";
      doc->md += "(figure not drawn: " + Md(why) + ")\n\n";
      doc->html += "<p><em>figure not drawn: " + HtmlEscape(why) + "</em></p>\n";
    }
  }
}

// Every figure's data and script (rendered when options.figures).
Result<FigureSet> SweepFigures(const SweepTable& t, const Rows& rows, const PaperPoint& paper,
                               const std::string& fig_dir, const SweepReportOptions& options,
                               std::vector<bool>* speed_front, std::string* render_note) {
  Env* env = options.env;
  const int dleq = t.Metric("delta_leq_24h_db"), speed = t.Metric("speed_all_24h_kmh");
  const std::string data_dir = fig_dir + "/data";
  const ParetoContext c{&t, &rows, dleq, data_dir, env};
  FigureSet set;
  set.requested = options.figures;
  *speed_front = FrontPerCondition(
      rows, [&](const SweepRow& r) { return Value(r, speed); }, dleq);
  auto pareto = SpeedPareto(c, *speed_front, speed, paper);
  if (!pareto.ok()) return pareto.status();
  set.figures.push_back(*pareto);
  if (const int tt = t.Metric("travel_time_all_24h_s"); tt >= 0) {
    const std::vector<bool> tfront = FrontPerCondition(
        rows, [&](const SweepRow& r) { return -Value(r, tt); }, dleq);
    auto f = TravelTimePareto(c, tfront, tt);
    if (!f.ok()) return f.status();
    set.figures.push_back(*f);
  }
  for (std::size_t a = 0; a < t.axes.size(); ++a) {
    auto f = SensitivityFigure(t, a, dleq, t.Metric("delta_speed_all_24h_kmh"), data_dir, env);
    if (!f.ok()) return f.status();
    set.figures.push_back(*f);
  }
  if (options.figures) {
    if (Status st = RenderFigures(&set, fig_dir, options.gnuplot, env); !st.ok())
      *render_note = st.message();
  }
  return set;
}

std::string Html(const std::string& body) {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>noisevsl "
         "sweep report</title>\n<style>\nbody{font-family:sans-serif;max-width:80em;margin:auto;}"
         "table{border-collapse:collapse;}td,th{border:1px solid #ccc;padding:2px 6px;}"
         "img{max-width:100%;}\n</style>\n</head>\n<body>\n" +
         body + "</body>\n</html>\n";
}

}  // namespace

Status WriteSweepReport(const std::string& dir, const SweepReportOptions& options) {
  Env* env = options.env;
  if (env == nullptr) return Status::Internal("WriteSweepReport: no Env");
  const std::string csv_path = dir + "/sweep.csv";
  Result<std::string> text = env->ReadFile(csv_path);
  if (!text.ok()) return text.status();
  Result<SweepTable> table = results::ParseSweepCsv(*text, csv_path);
  if (!table.ok()) return table.status();
  const SweepTable& t = *table;
  Result<PaperResults> paper_results = EmbeddedPaperResults();
  if (!paper_results.ok()) return paper_results.status();
  const PaperPoint paper = PaperS2(*paper_results);

  NOISEVSL_RETURN_IF_ERROR(CreateDirsInside(dir, std::string(kFigDir) + "/data"));
  const std::string fig_dir = dir + "/" + kFigDir;
  const Rows rows = RowsOf(t);
  std::vector<bool> front;
  std::string render_note;
  auto set = SweepFigures(t, rows, paper, fig_dir, options, &front, &render_note);
  if (!set.ok()) return set.status();

  Doc doc;
  doc.H(1, "Sweep report");
  std::string axes;
  for (const auto& a : t.axes) axes += (axes.empty() ? "" : ", ") + Md(a);
  doc.P(fmt::format("From `sweep.csv`: {} axes ({}), {} rows (point × scenario; means over the "
                    "seeds, sd in brackets). ΔLeq and Δspeed are against the point's S1 (column "
                    "S1 from).",
                    t.axes.size(), axes, t.rows.size()),
        fmt::format("From sweep.csv: {} axes, {} rows (point x scenario; means over the seeds, "
                    "sd in brackets). ΔLeq and Δspeed are against the point's S1.",
                    t.axes.size(), t.rows.size()));
  PointTable(t, &doc);
  FrontSection(t, rows, front, t.Metric("speed_all_24h_kmh"), t.Metric("delta_leq_24h_db"), paper,
               &doc);
  MonotonicSection(t, options, &doc);
  FiguresSection(*set, render_note, fig_dir, env, &doc);
  NOISEVSL_RETURN_IF_ERROR(env->WriteFileAtomic(dir + "/sweep_report.md", doc.md));
  return env->WriteFileAtomic(dir + "/sweep_report.html", Html(doc.html));
}

}  // namespace noisevsl::report
