#include "noisevsl/report/tables.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "noisevsl/report/operator_tables.h"
#include "noisevsl/results/csv.h"

namespace noisevsl::report {
namespace {

constexpr double kVerdictEps = 1e-9;

std::string ClassLabel(const std::string& cls) {
  if (cls == "car") return "car";
  if (cls == "hgv") return "HGV";
  if (cls == "all") return "all";
  return cls;
}

std::optional<double> PaperAt(const std::map<std::string, std::map<std::string, double>>& m,
                              const std::string& a, const std::string& b) {
  auto it = m.find(a);
  if (it == m.end()) return std::nullopt;
  return Lookup(it->second, b);
}

MeanSd StatAt(const std::map<std::string, MeanSd>& m, const std::string& key) {
  auto it = m.find(key);
  return it == m.end() ? MeanSd{} : it->second;
}

MeanSd StatAt(const std::map<std::string, std::map<std::string, MeanSd>>& m, const std::string& a,
              const std::string& b) {
  auto it = m.find(a);
  return it == m.end() ? MeanSd{} : StatAt(it->second, b);
}

double RunAt(const std::map<std::string, double>& m, const std::string& key) {
  auto it = m.find(key);
  return it == m.end() ? kNaN : it->second;
}

double RunAt(const std::map<std::string, std::map<std::string, double>>& m, const std::string& a,
             const std::string& b) {
  auto it = m.find(a);
  return it == m.end() ? kNaN : RunAt(it->second, b);
}

std::string CsvNumber(double v) {
  if (!std::isfinite(v)) return "";
  std::string s = fmt::format("{:.4f}", v);
  if (s == "-0.0000") s = "0.0000";
  return s;
}

std::string MdCell(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|')
      out += "\\|";
    else
      out += c;
  }
  return out;
}

Headline MakeHeadline(std::string item, std::string unit, const MeanSd& ours,
                      std::optional<double> paper, int decimals, double tolerance,
                      std::string paper_ref) {
  Headline h;
  h.item = std::move(item);
  h.unit = std::move(unit);
  h.ours_text = FormatMeanSd(ours, decimals);
  h.paper_text = paper ? FormatNumber(*paper, decimals) : "n/a";
  h.tolerance = tolerance;
  h.paper_ref = std::move(paper_ref);
  if (paper && std::isfinite(ours.mean)) {
    h.diff = ours.mean - *paper;
    h.verdict =
        std::fabs(h.diff) <= tolerance + kVerdictEps ? Verdict::kReproduces : Verdict::kDiffers;
  }
  return h;
}

}  // namespace

std::optional<double> TableRow::Diff() const {
  if (!paper || !std::isfinite(ours.mean) || !std::isfinite(*paper)) return std::nullopt;
  return ours.mean - *paper;
}

std::string FormatNumber(double v, int decimals) {
  if (!std::isfinite(v)) return "n/a";
  std::string s = fmt::format("{:.{}f}", v, decimals);
  // No "-0.0": a value that rounds to zero is shown as zero.
  if (s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

std::string FormatMeanSd(const MeanSd& v, int decimals) {
  if (!std::isfinite(v.mean)) return "n/a";
  if (!std::isfinite(v.sd)) return FormatNumber(v.mean, decimals);
  return FormatNumber(v.mean, decimals) + " ± " + FormatNumber(v.sd, decimals);
}

std::string HtmlEscape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

const char* VerdictText(Verdict v) {
  switch (v) {
    case Verdict::kReproduces:
      return "reproduces";
    case Verdict::kDiffers:
      return "differs";
    case Verdict::kNotAvailable:
      break;
  }
  return "n/a";
}

std::string Table::ToCsv() const {
  std::string out;
  for (const auto& k : key_columns) out += results::CsvField(k) + ",";
  out += "unit,mean,sd,n,paper,diff,paper_ref\n";
  for (const auto& r : rows) {
    for (const auto& k : r.keys) out += results::CsvField(k) + ",";
    const auto diff = r.Diff();
    out += fmt::format("{},{},{},{},{},{},{}\n", results::CsvField(r.unit), CsvNumber(r.ours.mean),
                       CsvNumber(r.ours.sd), r.ours.n, r.paper ? CsvNumber(*r.paper) : "",
                       diff ? CsvNumber(*diff) : "", results::CsvField(r.paper_ref));
  }
  return out;
}

std::string Table::ToMarkdown() const {
  std::string out = "| ";
  for (const auto& k : key_columns) out += MdCell(k) + " | ";
  out += "Unit | This run (mean ± sd) | n | Paper | This − paper | Paper source |\n|";
  for (std::size_t i = 0; i < key_columns.size(); ++i) out += "---|";
  out += "---|---:|---:|---:|---:|---|\n";
  for (const auto& r : rows) {
    out += "| ";
    for (const auto& k : r.keys) out += MdCell(k) + " | ";
    const auto diff = r.Diff();
    out += fmt::format("{} | {} | {} | {} | {} | {} |\n", MdCell(r.unit),
                       FormatMeanSd(r.ours, r.decimals), r.ours.n,
                       r.paper ? FormatNumber(*r.paper, r.decimals) : "–",
                       diff ? FormatNumber(*diff, r.decimals) : "–",
                       MdCell(r.paper_ref.empty() ? "–" : r.paper_ref));
  }
  return out;
}

std::string Table::ToHtml() const {
  std::string out = "<table>\n<thead><tr>";
  for (const auto& k : key_columns) out += "<th>" + HtmlEscape(k) + "</th>";
  out +=
      "<th>Unit</th><th>This run (mean ± sd)</th><th>n</th><th>Paper</th><th>This − "
      "paper</th><th>Paper source</th></tr></thead>\n<tbody>\n";
  for (const auto& r : rows) {
    out += "<tr>";
    for (const auto& k : r.keys) out += "<td>" + HtmlEscape(k) + "</td>";
    const auto diff = r.Diff();
    out += fmt::format(
        "<td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td>"
        "<td class=\"num\">{}</td><td>{}</td></tr>\n",
        HtmlEscape(r.unit), HtmlEscape(FormatMeanSd(r.ours, r.decimals)), r.ours.n,
        r.paper ? FormatNumber(*r.paper, r.decimals) : "–",
        diff ? FormatNumber(*diff, r.decimals) : "–",
        HtmlEscape(r.paper_ref.empty() ? "–" : r.paper_ref));
  }
  return out + "</tbody>\n</table>\n";
}

const TableRow* Table::Find(const std::vector<std::string>& keys) const {
  for (const auto& r : rows) {
    if (r.keys == keys) return &r;
  }
  return nullptr;
}

const Table* ReportTables::Find(const std::string& id) const {
  for (const auto& t : tables) {
    if (t.id == id) return &t;
  }
  return nullptr;
}

MeanSd PairedDifference(const ScenarioResults& a, const ScenarioResults& b,
                        const std::function<double(const RunRecord&)>& get, double mean_a,
                        double mean_b) {
  std::vector<double> diffs;
  for (const auto& ra : a.runs) {
    if (!ra.ok || !ra.has_run_json) continue;
    const RunRecord* rb = b.FindRun(ra.seed);
    if (rb == nullptr) continue;
    const double d = get(ra) - get(*rb);
    if (std::isfinite(d)) diffs.push_back(d);
  }
  MeanSd out = ComputeMeanSd(diffs);
  out.mean = mean_a - mean_b;  // difference of the means (docs/report.md)
  return out;
}

// Table III's row of the controller's speed minus the static low limit's (the paper's
// "S2 − S3", §V), and its key.
std::string ControlMinusLowLabel(const results::ScenarioRoles& roles) {
  return fmt::format("Mean speed all, {} − {}", roles.controller, roles.low);
}
std::string ControlMinusLowKey(const results::ScenarioRoles& roles) {
  return roles.controller + "−" + roles.low;
}

const ScenarioResults* ControllerScenario(const ExperimentResults& results) {
  // S2 (the paper's), else the first with stage statistics (static scenarios may report
  // stages too: 100 % at their fixed stage).
  if (const ScenarioResults* s2 = results.Find(results.roles().controller);
      s2 != nullptr && s2->has_stages)
    return s2;
  for (const auto& s : results.scenarios) {
    if (s.has_stages) return &s;
  }
  return nullptr;
}

namespace {

const std::vector<std::string> kClasses = {"car", "hgv", "all"};

// Table III: the 24 h evaluation period.
Table Table3Overall(const ExperimentResults& results, const PaperResults& paper,
                    const std::string& baseline) {
  const ScenarioResults* base = results.Find(baseline);
  const results::ScenarioRoles roles = results.roles();
  Table t3;
  t3.id = "table3_overall";
  t3.title = "Table III — overall performance, 24 h evaluation period";
  t3.key_columns = {"Metric", "Scenario"};
  t3.note = fmt::format(
      "Mean ± sample sd over the successful seeds (n). ΔLeq = difference of the scenario means; "
      "its sd is the sd "
      "of the per-seed paired differences (n = seeds that succeeded in both scenarios). Speeds are "
      "space-mean "
      "speeds on E2. Paper: {}.",
      paper.table3_cite);
  for (const auto& s : results.scenarios) {
    t3.rows.push_back({{"Leq 24 h", s.name},
                       "dB(A)",
                       StatAt(s.leq_dba, "24h"),
                       Lookup(paper.leq_24h_dba, roles.PaperName(s.name)),
                       "Table III",
                       2});
  }
  if (base != nullptr) {
    for (const auto& s : results.scenarios) {
      if (s.name == baseline) continue;
      MeanSd d = PairedDifference(
          s, *base, [](const RunRecord& r) { return RunAt(r.leq_dba, "24h"); },
          StatAt(s.leq_dba, "24h").mean, StatAt(base->leq_dba, "24h").mean);
      t3.rows.push_back({{"ΔLeq vs " + baseline, s.name},
                         "dB",
                         d,
                         Lookup(paper.delta_leq_dba, roles.PaperName(s.name)),
                         "Table III",
                         2});
    }
  }
  for (const auto& cls : kClasses) {
    for (const auto& s : results.scenarios) {
      t3.rows.push_back({{"Mean speed " + ClassLabel(cls), s.name},
                         "km/h",
                         StatAt(s.speed_kmh, cls, "24h"),
                         PaperAt(paper.speed_kmh, cls, roles.PaperName(s.name)),
                         "Table III",
                         1});
    }
  }
  const ScenarioResults* s2 = results.Find(roles.controller);
  const ScenarioResults* s3 = results.Find(roles.low);
  if (s2 != nullptr && s3 != nullptr) {
    const MeanSd s2_minus_s3 = PairedDifference(
        *s2, *s3, [](const RunRecord& r) { return RunAt(r.speed_kmh, "all", "24h"); },
        StatAt(s2->speed_kmh, "all", "24h").mean, StatAt(s3->speed_kmh, "all", "24h").mean);
    t3.rows.push_back({{ControlMinusLowLabel(roles), ControlMinusLowKey(roles)},
                       "km/h",
                       s2_minus_s3,
                       paper.s2_minus_s3_speed_kmh,
                       "Abstract, §V",
                       1});
  }
  return t3;
}

// Table IV: per assessment period.
Table Table4Periods(const ExperimentResults& results, const PaperResults& paper,
                    const std::string& baseline) {
  const ScenarioResults* base = results.Find(baseline);
  const results::ScenarioRoles roles = results.roles();
  Table t4;
  t4.id = "table4_periods";
  t4.title = "Table IV — receiver Leq and mean speed per assessment period";
  t4.key_columns = {"Period", "Metric", "Scenario"};
  t4.note = fmt::format(
      "Period Leq is the receiver Leq over the period's evaluated samples; speed is the space-mean "
      "speed of all "
      "vehicles on E2. ΔLeq as in Table III; the paper's ΔLeq per period is derived from its Table "
      "IV (its §IV-B "
      "text rounds the day value of S2 to −2.7 dB). Paper: {}.",
      paper.table4_cite);
  for (const auto& period : results.periods) {
    for (const auto& s : results.scenarios) {
      t4.rows.push_back({{period, "Leq", s.name},
                         "dB(A)",
                         StatAt(s.leq_dba, period),
                         PaperAt(paper.period_leq_dba, period, roles.PaperName(s.name)),
                         "Table IV",
                         2});
    }
    if (base != nullptr) {
      for (const auto& s : results.scenarios) {
        if (s.name == baseline) continue;
        MeanSd d = PairedDifference(
            s, *base, [&period](const RunRecord& r) { return RunAt(r.leq_dba, period); },
            StatAt(s.leq_dba, period).mean, StatAt(base->leq_dba, period).mean);
        std::optional<double> p;
        const auto ps = PaperAt(paper.period_leq_dba, period, roles.PaperName(s.name));
        const auto pb = PaperAt(paper.period_leq_dba, period, roles.PaperName(baseline));
        if (ps && pb) p = *ps - *pb;
        t4.rows.push_back({{period, "ΔLeq vs " + baseline, s.name},
                           "dB",
                           d,
                           p,
                           p ? "derived from Table IV" : "",
                           2});
      }
    }
    for (const auto& s : results.scenarios) {
      t4.rows.push_back({{period, "Mean speed all", s.name},
                         "km/h",
                         StatAt(s.speed_kmh, "all", period),
                         PaperAt(paper.period_speed_kmh, period, roles.PaperName(s.name)),
                         "Table IV",
                         1});
    }
  }
  return t4;
}

// Table V: stages of the controller scenario.
Table Table5Stages(const ExperimentResults& results, const PaperResults& paper) {
  const ScenarioResults* ctrl = ControllerScenario(results);
  Table t5;
  t5.id = "table5_stages";
  t5.title = "Table V — stage distribution and stage transitions" +
             (ctrl != nullptr ? " of " + ctrl->name : std::string());
  t5.key_columns = {"Period", "Quantity"};
  t5.note = fmt::format(
      "Share = percentage of the period's control intervals with that stage active, mean ± sd over "
      "seeds; "
      "transitions = number of stage changes within the period. The paper gives no night values "
      "(its controller "
      "enforces the last stage in the core night). Paper: {}; transitions: {}.",
      paper.table5_cite, paper.transitions_cite);
  if (ctrl != nullptr) {
    std::vector<std::string> periods = results.periods;
    for (const auto& [period, shares] : ctrl->stage_share) {
      (void)shares;
      if (std::find(periods.begin(), periods.end(), period) == periods.end())
        periods.push_back(period);
    }
    for (const auto& period : periods) {
      auto it = ctrl->stage_share.find(period);
      if (it == ctrl->stage_share.end()) continue;
      const std::vector<double>* paper_shares = nullptr;
      if (auto p = paper.stage_share_pct.find(period); p != paper.stage_share_pct.end())
        paper_shares = &p->second;
      for (std::size_t k = 0; k < it->second.size(); ++k) {
        MeanSd pct = it->second[k];
        pct.mean *= 100;
        pct.sd *= 100;
        std::optional<double> p;
        if (paper_shares != nullptr && k < paper_shares->size()) p = (*paper_shares)[k];
        t5.rows.push_back(
            {{period, fmt::format("stage {} share", k)}, "%", pct, p, p ? "Table V" : "", 1});
      }
      t5.rows.push_back({{period, "transitions"},
                         "count",
                         StatAt(ctrl->transitions, period),
                         Lookup(paper.transitions, period),
                         Lookup(paper.transitions, period) ? "§IV-C" : "",
                         1});
    }
  }
  return t5;
}

// Stability at E1 (paper Fig. 6).
Table StabilityTable(const ExperimentResults& results, const PaperResults& paper) {
  Table ts;
  ts.id = "stability_e1";
  ts.title = "Traffic stability at E1 (paper Fig. 6)";
  ts.key_columns = {"Class", "Indicator", "Scenario"};
  ts.note = fmt::format(
      "Per vehicle that crossed E1: the sd of its speed, its largest deceleration and its number "
      "of "
      "acceleration–deceleration reversals; per run the mean over vehicles of a class; here mean ± "
      "sd over "
      "seeds. The paper gives no reversal counts (\"nearly unchanged across scenarios\"). Paper: "
      "{}.",
      paper.stability_cite);
  const std::vector<std::pair<std::string, std::string>> metrics = {
      {"speed_sd_mps", "m/s"}, {"max_decel_mps2", "m/s²"}, {"reversals", "count"}};
  const std::map<std::string, std::string> metric_label = {{"speed_sd_mps", "speed sd"},
                                                           {"max_decel_mps2", "max deceleration"},
                                                           {"reversals", "reversals"}};
  for (const char* cls : {"car", "hgv"}) {
    for (const auto& [metric, unit] : metrics) {
      for (const auto& s : results.scenarios) {
        std::optional<double> p;
        if (auto c = paper.stability.find(cls); c != paper.stability.end())
          p = PaperAt(c->second, metric, s.name);
        ts.rows.push_back({{ClassLabel(cls), metric_label.at(metric), s.name},
                           unit,
                           StatAt(s.stability, cls, metric),
                           p,
                           p ? "§IV-C" : "",
                           2});
      }
    }
  }
  return ts;
}

// The control target calibration.
Table CalibrationTable(const ExperimentResults& results, const PaperResults& paper) {
  Table tc;
  tc.id = "calibration";
  tc.title = "Control target calibration: baseline emission indicator L̄_p and target L̄_p − ΔL";
  tc.key_columns = {"Period", "Quantity"};
  tc.note = fmt::format(
      "From calibration.json (method \"{}\", {} source runs; n = number of source runs). The "
      "paper's target is "
      "its L̄_p − ΔL with ΔL = {:.1f} dB ({}). Emission indicator levels are line-source sound "
      "power per metre, "
      "dB(A).",
      results.calibration.method.empty() ? "n/a" : results.calibration.method,
      results.calibration.source_runs.size(), paper.delta_l_db, paper.calibration_cite);
  const int ncal = static_cast<int>(results.calibration.source_runs.size());
  if (results.calibration.present) {
    for (const auto& p : results.calibration.periods) {
      const auto pl = Lookup(paper.calibration_mean_level_dba, p.name);
      tc.rows.push_back({{p.name, "L̄_p"},
                         "dB(A)",
                         MeanSd{p.mean_level_dba, kNaN, ncal},
                         pl,
                         pl ? "§III-C" : "",
                         2});
      std::optional<double> pt;
      if (pl) pt = *pl - paper.delta_l_db;
      tc.rows.push_back({{p.name, "target"},
                         "dB(A)",
                         MeanSd{p.target_dba, kNaN, ncal},
                         pt,
                         pt ? "§III-C (L̄_p − ΔL)" : "",
                         2});
    }
  } else {
    for (const auto& [period, level] : results.summary_calibration) {
      const auto pl = Lookup(paper.calibration_mean_level_dba, period);
      tc.rows.push_back(
          {{period, "L̄_p"}, "dB(A)", MeanSd{level, kNaN, 0}, pl, pl ? "§III-C" : "", 2});
    }
  }
  return tc;
}

// The headline verdicts of "against the paper", from Table III and the stage shares.
std::vector<Headline> Headlines(const ExperimentResults& results, const PaperResults& paper,
                                const Tolerances& tol, const std::string& baseline,
                                const Table& tab3) {
  std::vector<Headline> out;
  for (const auto& s : results.scenarios) {
    if (const TableRow* r = tab3.Find({"ΔLeq vs " + baseline, s.name}); r != nullptr && r->paper) {
      out.push_back(MakeHeadline("ΔLeq " + s.name + " vs " + baseline + " (24 h)", "dB", r->ours,
                                 r->paper, 2, tol.level_db, "Table III"));
    }
  }
  for (const auto& cls : kClasses) {
    for (const auto& s : results.scenarios) {
      if (const TableRow* r = tab3.Find({"Mean speed " + ClassLabel(cls), s.name});
          r != nullptr && r->paper) {
        out.push_back(MakeHeadline("Mean speed " + ClassLabel(cls) + " " + s.name + " (24 h)",
                                   "km/h", r->ours, r->paper, 1, tol.speed_kmh, "Table III"));
      }
    }
  }
  const results::ScenarioRoles roles = results.roles();
  if (const TableRow* r = tab3.Find({ControlMinusLowLabel(roles), ControlMinusLowKey(roles)});
      r != nullptr) {
    out.push_back(MakeHeadline(ControlMinusLowLabel(roles) + " (24 h)", "km/h", r->ours,
                               paper.s2_minus_s3_speed_kmh, 1, tol.speed_kmh, "Abstract, §V"));
  }
  if (const ScenarioResults* ctrl = ControllerScenario(results); ctrl != nullptr) {
    for (const auto& [period, pshares] : paper.stage_share_pct) {
      auto it = ctrl->stage_share.find(period);
      Headline h;
      h.item = "Stage distribution " + ctrl->name + ", " + period;
      h.unit = "% (largest |Δ| over stages, pp)";
      h.tolerance = tol.share_pp;
      h.paper_ref = "Table V";
      std::string paper_text;
      for (std::size_t k = 0; k < pshares.size(); ++k)
        paper_text += (k ? " / " : "") + FormatNumber(pshares[k], 1);
      h.paper_text = paper_text;
      if (it == ctrl->stage_share.end() || it->second.size() != pshares.size()) {
        h.ours_text = "n/a";
      } else {
        std::string ours_text;
        double worst = 0;
        bool all_finite = true;
        for (std::size_t k = 0; k < pshares.size(); ++k) {
          const double v = it->second[k].mean * 100;
          all_finite = all_finite && std::isfinite(v);
          ours_text += (k ? " / " : "") + FormatNumber(v, 1);
          if (std::isfinite(v)) worst = std::max(worst, std::fabs(v - pshares[k]));
        }
        h.ours_text = ours_text;
        if (all_finite) {
          h.diff = worst;
          h.verdict =
              worst <= tol.share_pp + kVerdictEps ? Verdict::kReproduces : Verdict::kDiffers;
        }
      }
      out.push_back(std::move(h));
    }
  }
  return out;
}

}  // namespace

namespace {

// Receiver levels under both models, only when the runs used the CNOSSOS-EU receiver
// (run.json "receiver_model"): the same samples by CNOSSOS-EU and by the paper's Eq. 5.
std::optional<Table> ReceiverModelsTable(const ExperimentResults& results) {
  bool any = false;
  for (const auto& s : results.scenarios) {
    for (const auto& r : s.runs) any = any || (r.has_run_json && !r.receiver_model.empty());
  }
  if (!any) return std::nullopt;
  Table t;
  t.id = "receiver_models";
  t.title = "Receiver levels under both models: CNOSSOS-EU propagation and the paper's Eq. 5";
  t.key_columns = {"Metric", "Scenario", "Period"};
  t.note =
      "The same receiver samples of the same runs: Leq by CNOSSOS-EU (Annex II §2.5 over the "
      "site of [acoustics.propagation], docs/propagation.md) and by the paper's free-field "
      "Eq. 5 (run.json leq_dba and leq_paper_dba). Mean ± sample sd over the seeds; the "
      "difference is per seed. The paper column stays empty: the paper reports Eq. 5 only.";
  auto stat = [](const ScenarioResults& s, auto get) {
    std::vector<double> v;
    for (const auto& r : s.runs) {
      if (!r.ok || !r.has_run_json || r.receiver_model.empty()) continue;
      const double x = get(r);
      if (std::isfinite(x)) v.push_back(x);
    }
    return ComputeMeanSd(v);
  };
  for (const auto& s : results.scenarios) {
    std::vector<std::string> periods = {"24h"};
    for (const auto& r : s.runs) {
      if (!r.has_run_json) continue;
      for (const auto& [name, v] : r.leq_dba) {
        if (name != "24h" && std::isfinite(v) &&
            std::find(periods.begin(), periods.end(), name) == periods.end())
          periods.push_back(name);
      }
    }
    for (const auto& period : periods) {
      const std::string pk = period;
      t.rows.push_back({{"Leq CNOSSOS-EU", s.name, pk},
                        "dB(A)",
                        stat(s, [&](const RunRecord& r) { return RunAt(r.leq_dba, pk); }),
                        std::nullopt,
                        "",
                        2});
      t.rows.push_back({{"Leq Eq. 5", s.name, pk},
                        "dB(A)",
                        stat(s, [&](const RunRecord& r) { return RunAt(r.leq_paper_dba, pk); }),
                        std::nullopt,
                        "",
                        2});
      t.rows.push_back({{"CNOSSOS-EU − Eq. 5", s.name, pk},
                        "dB",
                        stat(s,
                             [&](const RunRecord& r) {
                               return RunAt(r.leq_dba, pk) - RunAt(r.leq_paper_dba, pk);
                             }),
                        std::nullopt,
                        "",
                        2});
    }
  }
  return t;
}

}  // namespace

ReportTables BuildTables(const ExperimentResults& results, const PaperResults& paper,
                         const Tolerances& tol, const std::string& baseline_option) {
  ReportTables out;
  const std::string baseline = baseline_option.empty() ? results.roles().baseline : baseline_option;
  out.baseline = baseline;
  out.tables.push_back(Table3Overall(results, paper, baseline));
  out.tables.push_back(Table4Periods(results, paper, baseline));
  out.tables.push_back(Table5Stages(results, paper));
  out.tables.push_back(StabilityTable(results, paper));
  out.tables.push_back(CalibrationTable(results, paper));
  if (auto t = ReceiverModelsTable(results)) out.tables.push_back(std::move(*t));
  if (auto t = MobilityTable(results)) out.tables.push_back(std::move(*t));  // issue #15
  if (auto t = AirTable(results)) out.tables.push_back(std::move(*t));
  if (auto t = ReceiverIndicatorsTable(results)) out.tables.push_back(std::move(*t));
  out.headlines = Headlines(results, paper, tol, baseline, out.tables[0]);
  return out;
}

std::string HeadlinesMarkdown(const std::vector<Headline>& headlines) {
  std::string out =
      "| Headline number | Unit | This run (mean ± sd) | Paper | This − paper | Tolerance | "
      "Verdict | Paper source |\n"
      "|---|---|---:|---:|---:|---:|---|---|\n";
  for (const auto& h : headlines) {
    const int dec = h.unit == "km/h" ? 1 : (h.unit == "dB" ? 2 : 1);
    out += fmt::format("| {} | {} | {} | {} | {} | ±{} | **{}** | {} |\n", MdCell(h.item),
                       MdCell(h.unit), h.ours_text, h.paper_text, FormatNumber(h.diff, dec),
                       FormatNumber(h.tolerance, 1), VerdictText(h.verdict), h.paper_ref);
  }
  return out;
}

std::string HeadlinesCsv(const std::vector<Headline>& headlines) {
  std::string out = "item,unit,ours,paper,diff,tolerance,verdict,paper_ref\n";
  for (const auto& h : headlines) {
    out += fmt::format("{},{},{},{},{},{},{},{}\n", results::CsvField(h.item),
                       results::CsvField(h.unit), results::CsvField(h.ours_text),
                       results::CsvField(h.paper_text), CsvNumber(h.diff), CsvNumber(h.tolerance),
                       VerdictText(h.verdict), results::CsvField(h.paper_ref));
  }
  return out;
}

std::string HeadlinesHtml(const std::vector<Headline>& headlines) {
  std::string out =
      "<table>\n<thead><tr><th>Headline number</th><th>Unit</th><th>This run (mean ± "
      "sd)</th><th>Paper</th>"
      "<th>This − paper</th><th>Tolerance</th><th>Verdict</th><th>Paper "
      "source</th></tr></thead>\n<tbody>\n";
  for (const auto& h : headlines) {
    const int dec = h.unit == "km/h" ? 1 : (h.unit == "dB" ? 2 : 1);
    const char* cls =
        h.verdict == Verdict::kReproduces ? "ok" : (h.verdict == Verdict::kDiffers ? "bad" : "na");
    out += fmt::format(
        "<tr><td>{}</td><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td "
        "class=\"num\">{}</td>"
        "<td class=\"num\">±{}</td><td class=\"{}\">{}</td><td>{}</td></tr>\n",
        HtmlEscape(h.item), HtmlEscape(h.unit), HtmlEscape(h.ours_text), HtmlEscape(h.paper_text),
        FormatNumber(h.diff, dec), FormatNumber(h.tolerance, 1), cls, VerdictText(h.verdict),
        HtmlEscape(h.paper_ref));
  }
  return out + "</tbody>\n</table>\n";
}

}  // namespace noisevsl::report
