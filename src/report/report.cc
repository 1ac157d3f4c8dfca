#include "noisevsl/report/report.h"

#include <fmt/core.h>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <string>
#include <utility>

#include "noisevsl/common/embedded.h"
#include "noisevsl/common/text.h"
#include "noisevsl/report/paper.h"
#include "noisevsl/report/results.h"

namespace noisevsl::report {
namespace {

// A tiny document model rendered both as Markdown and as HTML.
struct Block {
  enum Kind { kH1, kH2, kH3, kPara, kQuote, kTable, kFigure, kCode, kList } kind;
  std::string text;                // Markdown inline text (headings, paragraphs, code body)
  std::string md, html;            // kTable
  std::vector<std::string> items;  // kList
  int figure = -1;                 // kFigure: index into FigureSet
};

// Markdown inline (`code`, **bold**, *italic*) → HTML, escaping everything else.
std::string InlineHtml(const std::string& md) {
  std::string out;
  std::size_t i = 0;
  while (i < md.size()) {
    if (md[i] == '`') {
      const std::size_t j = md.find('`', i + 1);
      if (j != std::string::npos) {
        out += "<code>" + HtmlEscape(md.substr(i + 1, j - i - 1)) + "</code>";
        i = j + 1;
        continue;
      }
    }
    if (md.compare(i, 2, "**") == 0) {
      const std::size_t j = md.find("**", i + 2);
      if (j != std::string::npos) {
        out += "<strong>" + InlineHtml(md.substr(i + 2, j - i - 2)) + "</strong>";
        i = j + 2;
        continue;
      }
    }
    if (md[i] == '*' && i + 1 < md.size() && md[i + 1] != ' ') {
      const std::size_t j = md.find('*', i + 1);
      if (j != std::string::npos) {
        out += "<em>" + InlineHtml(md.substr(i + 1, j - i - 1)) + "</em>";
        i = j + 1;
        continue;
      }
    }
    out += HtmlEscape(std::string(1, md[i]));
    ++i;
  }
  return out;
}

std::string Join(const std::vector<std::string>& v, const std::string& sep) {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? sep : "") + v[i];
  return out;
}

std::string Slug(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (std::isalnum(static_cast<unsigned char>(c)))
      out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    else if (!out.empty() && out.back() != '-')
      out += '-';
  }
  return out;
}

// Runs table: one row per run, anomaly counts as columns.
std::pair<std::string, std::string> RunsTable(const ExperimentResults& r) {
  std::vector<std::string> anomaly_names;
  for (const auto& s : r.scenarios) {
    for (const auto& run : s.runs) {
      for (const auto& [name, v] : run.anomalies) {
        (void)v;
        if (std::find(anomaly_names.begin(), anomaly_names.end(), name) == anomaly_names.end()) {
          anomaly_names.push_back(name);
        }
      }
    }
  }
  std::vector<std::string> header = {
      "Scenario", "Seed", "Status", "Wall time (s)", "Vehicles inserted", "Vehicles arrived"};
  for (const auto& a : anomaly_names) {
    std::string label = a;
    std::replace(label.begin(), label.end(), '_', ' ');
    header.push_back(label);
  }
  header.emplace_back("Error");
  std::vector<std::vector<std::string>> rows;
  for (const auto& s : r.scenarios) {
    for (const auto& run : s.runs) {
      std::vector<std::string> row = {
          s.name,
          std::to_string(run.seed),
          run.ok ? (run.has_run_json ? "ok" : "ok (run.json missing)") : "FAILED",
          FormatNumber(run.wall_time_s, 0),
          FormatNumber(run.vehicles_inserted, 0),
          FormatNumber(run.vehicles_arrived, 0)};
      for (const auto& a : anomaly_names) {
        double v = kNaN;
        for (const auto& [name, count] : run.anomalies) {
          if (name == a) v = count;
        }
        row.push_back(FormatNumber(v, 0));
      }
      row.push_back(run.error.empty() ? "" : run.error);
      rows.push_back(std::move(row));
    }
  }
  std::string md = "| " + Join(header, " | ") + " |\n|" + std::string();
  for (std::size_t i = 0; i < header.size(); ++i) md += "---|";
  md += "\n";
  std::string html = "<table>\n<thead><tr>";
  for (const auto& h : header) html += "<th>" + HtmlEscape(h) + "</th>";
  html += "</tr></thead>\n<tbody>\n";
  for (const auto& row : rows) {
    std::vector<std::string> cells;
    html += "<tr>";
    for (const auto& c : row) {
      std::string m;
      for (char ch : c) m += ch == '|' ? std::string("\\|") : std::string(1, ch);
      cells.push_back(m);
      html += std::string(c == "FAILED" ? "<td class=\"bad\">" : "<td>") + HtmlEscape(c) + "</td>";
    }
    md += "| " + Join(cells, " | ") + " |\n";
    html += "</tr>\n";
  }
  html += "</tbody>\n</table>\n";
  return {md, html};
}

// The report's banner on the demand: against the paper's A 66 station data.
std::string DemandNote(const ExperimentResults& results, const std::string& demand,
                       const std::string& paper_demand) {
  if (results.setup && results.setup->demand_source == "station") {
    return fmt::format(
        "**Demand:** {}. The paper used {}; which A 66 station it used is not stated (the "
        "station here is an inference, see the configuration's comments and docs/results.md).",
        demand, paper_demand);
  }
  return fmt::format(
      "**Demand:** this experiment uses {}, not the paper's {}. Absolute levels and speeds depend "
      "on the demand and the fleet; the differences between scenarios are the more comparable "
      "numbers. The paper's own motorway is the default configuration (`noisevsl experiment` "
      "without --config; docs/results.md).",
      demand, paper_demand);
}

// The document as it is built: one method per kind of block.
class Doc {
 public:
  void H1(std::string t) { Add(Block::kH1, std::move(t)); }
  void H2(std::string t) { Add(Block::kH2, std::move(t)); }
  void H3(std::string t) { Add(Block::kH3, std::move(t)); }
  void Para(std::string t) { Add(Block::kPara, std::move(t)); }
  void Quote(std::string t) { Add(Block::kQuote, std::move(t)); }
  void Code(std::string t) { Add(Block::kCode, std::move(t)); }
  void Table(std::string md, std::string html) {
    blocks_.push_back({Block::kTable, "", std::move(md), std::move(html), {}, -1});
  }
  void List(std::vector<std::string> items) {
    blocks_.push_back({Block::kList, "", "", "", std::move(items), -1});
  }
  void Figure(int index) { blocks_.push_back({Block::kFigure, "", "", "", {}, index}); }
  std::vector<Block> Take() { return std::move(blocks_); }

 private:
  void Add(Block::Kind kind, std::string text) {
    blocks_.push_back({kind, std::move(text), "", "", {}, -1});
  }
  std::vector<Block> blocks_;
};

// The experiment folder's name as a reader knows it ("." and "dir/" resolved).
std::string FolderName(const std::string& dir) {
  std::filesystem::path folder = std::filesystem::path(dir).lexically_normal();
  if (folder.filename().empty() || folder.filename() == ".")
    folder = std::filesystem::absolute(folder).lexically_normal();
  std::string name = folder.filename().string();
  if (name.empty()) name = folder.parent_path().filename().string();
  return name;
}

void Banner(Doc& doc, const ExperimentResults& results, const PaperResults& paper,
            const std::string& demand) {
  std::vector<std::string> seeds;
  for (auto s : results.seeds) seeds.push_back(std::to_string(s));
  doc.H1("noisevsl results report");
  doc.Para(fmt::format(
      "Experiment folder `{}` · noisevsl {} · {} · configuration hash `{}` · seeds {}.",
      FolderName(results.dir), results.noisevsl_version.empty() ? "n/a" : results.noisevsl_version,
      results.sumo_version.empty() ? "SUMO n/a" : results.sumo_version,
      results.config_hash.empty() ? "n/a" : results.config_hash,
      seeds.empty() ? "n/a" : Join(seeds, ", ")));
  doc.Para(fmt::format(
      "Compared with *{}*, {}; {} seeds in the paper. Every paper value is cited by table or "
      "section "
      "(source: `data/paper/paper_results.json`). All differences are *this run − paper*.",
      paper.title, paper.venue, paper.seeds));
  doc.Quote(DemandNote(results, demand, paper.demand));
  if (const std::string window = EvaluationWindowNote(results); !window.empty()) doc.Quote(window);
  if (const std::string road = RoadNote(results); !road.empty()) doc.Quote(road);
}

// What a reader must see first: missing figures and failed scenarios.
void Alerts(Doc& doc, const ExperimentResults& results, const FigureSet& figures) {
  std::vector<std::string> failed_scenarios;
  for (const auto& s : results.scenarios) {
    if (!s.failed) continue;
    std::string why;
    for (const auto& r : s.runs) {
      if (!r.error.empty()) {
        why = r.error;
        break;
      }
    }
    failed_scenarios.push_back(
        fmt::format("{} (all {} runs failed{})", s.name, s.runs.size(),
                    why.empty() ? "" : "; first error: " + EscapeInput(why, 200)));
  }
  if (const std::vector<std::string> missing = figures.Missing(); !missing.empty()) {
    doc.Quote(
        fmt::format("**INCOMPLETE: {} of {} figures were asked for but are missing** ({}). Re-make "
                    "them with `noisevsl report` on this folder once the cause is fixed.",
                    missing.size(), figures.figures.size(), EscapeInput(Join(missing, "; "), 600)));
  }
  if (!failed_scenarios.empty()) {
    doc.Quote("**FAILED scenarios:** " + Join(failed_scenarios, ", ") +
              ". They have no statistics: their rows show n/a and they enter no comparison.");
  }
}

void AgainstPaper(Doc& doc, const ReportTables& tables, const Tolerances& tol) {
  doc.H2("Against the paper");
  int reproduced = 0, available = 0;
  for (const auto& h : tables.headlines) {
    if (h.verdict != Verdict::kNotAvailable) ++available;
    if (h.verdict == Verdict::kReproduces) ++reproduced;
  }
  doc.Para(fmt::format(
      "A headline number *reproduces* when |this run − paper| ≤ the tolerance: {:.1f} dB for ΔLeq, "
      "{:.1f} km/h for mean speeds and the S2 − S3 speed difference, {:.1f} percentage points for "
      "every stage share of a period (the table shows the largest |Δ| over the stages). The seed "
      "sd "
      "is shown for judgement but does not enter the verdict. **{} of {} headline numbers "
      "reproduce.**",
      tol.level_db, tol.speed_kmh, tol.share_pp, reproduced, available));
  doc.Table(HeadlinesMarkdown(tables.headlines), HeadlinesHtml(tables.headlines));
}

void RunsSection(Doc& doc, const ExperimentResults& results) {
  doc.H2("Runs, anomalies and failures");
  auto [runs_md, runs_html] = RunsTable(results);
  doc.Table(runs_md, runs_html);
  doc.Para(results.failed_runs.empty() ? "Failed runs: none."
                                       : "Failed runs (left out of every mean and sd): " +
                                             Join(results.failed_runs, ", ") + ".");
  std::vector<std::string> anomalies;
  for (const auto& [name, count] : results.anomalies)
    anomalies.push_back(fmt::format("{}: {:.0f}", name, count));
  doc.Para("Anomaly counts over all runs (summary.json): " +
           (anomalies.empty() ? std::string("none reported") : Join(anomalies, ", ")) + ".");
}

void TablesSection(Doc& doc, const ReportTables& tables) {
  doc.H2("Tables");
  doc.Para(
      "Each table is also written as CSV and Markdown in `tables/`. Mean ± sample sd (n − 1) over "
      "the successful "
      "seeds; n = number of seeds (for differences: seed pairs).");
  for (const auto& t : tables.tables) {
    doc.H3(t.title);
    if (t.rows.empty()) {
      doc.Para("*No data in this experiment folder.*");
    } else {
      doc.Table(t.ToMarkdown(), t.ToHtml());
    }
    doc.Para(t.note + fmt::format(" Files: `tables/{0}.csv`, `tables/{0}.md`.", t.id));
  }
}

void FiguresSection(Doc& doc, const FigureSet& figures, const std::string& demand,
                    const PaperResults& paper) {
  doc.H2("Figures");
  doc.Para(
      "Made with gnuplot from the data files in `figures/data/` (each figure's `.gp` script is "
      "next to its data; "
      "re-make a figure with `cd figures/data && gnuplot <name>.gp`). Colours: S1 blue, S2 orange, "
      "S3 green.");
  for (std::size_t i = 0; i < figures.figures.size(); ++i) {
    const auto& f = figures.figures[i];
    doc.H3(f.title);
    doc.Figure(static_cast<int>(i));
    std::string caption = f.caption;
    if (f.id == "fig2_demand")
      caption += fmt::format(" Source: {} (the paper used {}).", demand, paper.demand);
    doc.Para(caption);
  }
}

// The configuration, the software versions, and the notes from building the report.
void Provenance(Doc& doc, const ExperimentResults& results,
                const std::vector<std::string>& warnings) {
  doc.H2("Configuration");
  if (results.config_toml.empty()) {
    doc.Para("*config.toml is missing from the experiment folder.*");
  } else {
    doc.Para("The configuration used (`config.toml`, normalised copy written by the experiment):");
    doc.Code(results.config_toml);
  }
  doc.H2("Software");
  std::set<std::string> nv, sv;
  for (const auto& s : results.scenarios) {
    for (const auto& r : s.runs) {
      if (!r.noisevsl_version.empty()) nv.insert(r.noisevsl_version);
      if (!r.sumo_version.empty()) sv.insert(r.sumo_version);
    }
  }
  doc.List({fmt::format("noisevsl: {} (summary.json); in run.json: {}",
                        results.noisevsl_version.empty() ? "n/a" : results.noisevsl_version,
                        nv.empty() ? "n/a" : Join({nv.begin(), nv.end()}, ", ")),
            fmt::format("SUMO: {} (summary.json); in run.json: {}",
                        results.sumo_version.empty() ? "n/a" : results.sumo_version,
                        sv.empty() ? "n/a" : Join({sv.begin(), sv.end()}, ", ")),
            fmt::format("Report written by noisevsl {}", NOISEVSL_VERSION)});
  if (nv.size() > 1 || sv.size() > 1)
    doc.Para("**Warning:** the runs were made with different software versions.");
  doc.H2("Notes from building this report");
  if (warnings.empty()) {
    doc.Para("None: every expected file was present and consistent.");
  } else {
    doc.List(warnings);
  }
}

std::vector<Block> BuildDocument(const ExperimentResults& results, const PaperResults& paper,
                                 const ReportTables& tables, const FigureSet& figures,
                                 const Tolerances& tol, const std::vector<std::string>& warnings) {
  Doc doc;
  const std::string demand = DemandSourceLabel(results);
  Banner(doc, results, paper, demand);
  Alerts(doc, results, figures);
  AgainstPaper(doc, tables, tol);
  RunsSection(doc, results);
  TablesSection(doc, tables);
  FiguresSection(doc, figures, demand, paper);
  Provenance(doc, results, warnings);
  return doc.Take();
}

std::string FigureMarkdown(const Figure& f) {
  if (!f.rendered)
    return fmt::format("*Figure missing: {}.*\n",
                       f.missing_reason.empty() ? "not rendered" : f.missing_reason);
  return fmt::format(
      "![{}](figures/{}.png)\n\n[SVG](figures/{}.svg) · data: `figures/data/{}.csv`\n", f.title,
      f.id, f.id, f.id);
}

constexpr const char* kCss =
    R"(body{font-family:"DejaVu Sans",Arial,sans-serif;max-width:1160px;margin:24px auto;padding:0 16px;color:#222;line-height:1.45}
h1{border-bottom:2px solid #0072B2;padding-bottom:4px}h2{margin-top:2em;border-bottom:1px solid #ccc}h3{margin-top:1.4em}
table{border-collapse:collapse;margin:8px 0 4px 0;font-size:13px}th,td{border:1px solid #ccc;padding:3px 7px;text-align:left}
th{background:#f0f3f7}td.num{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}
td.ok{color:#0a6b2d;font-weight:bold}td.bad{color:#b00020;font-weight:bold}td.na{color:#777}
blockquote{background:#fff7e0;border-left:4px solid #e6a700;margin:12px 0;padding:8px 12px}
pre{background:#f6f6f6;border:1px solid #ddd;padding:8px;overflow:auto;font-size:12px;max-height:480px}
code{background:#f2f2f2;padding:0 3px}figure{margin:8px 0}img{max-width:100%;border:1px solid #ddd}
p.missing{color:#b00020;font-style:italic}div.wide{overflow-x:auto}td{vertical-align:top})";

}  // namespace

std::string Base64(std::string_view bytes) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string DemandSourceLabel(const ExperimentResults& results) {
  if (!results.setup) return "not recorded (a folder written before noisevsl recorded its setup)";
  return EscapeInput(results.setup->demand_description, 400);
}

std::string DemandSourceTitle(const ExperimentResults& results) {
  if (!results.setup || results.setup->demand_title.empty()) return "demand source not recorded";
  return EscapeInput(results.setup->demand_title, 120);
}

std::string RoadNote(const ExperimentResults& results) {
  if (!results.setup || results.setup->gantries.empty()) return "";
  const std::vector<std::string>& g = results.setup->gantries;
  return fmt::format(
      "**Road:** this experiment runs a road of {} gantries ({}), each with its own controller. "
      "The tables and figures below are the first gantry's zone ({}: its E1 and E2, the "
      "receivers beside its E2); every gantry's zone is in each run's run.json (\"gantries\") "
      "and limits.csv (docs/networks.md).",
      g.size(), fmt::join(g, ", "), g.front());
}

std::string EvaluationWindowNote(const ExperimentResults& results) {
  if (!results.setup) return "";
  const double start_h = results.setup->start_h;
  const double window_h = results.setup->duration_h - results.setup->discard_h;
  if (!(std::isfinite(window_h) && std::isfinite(start_h)) || std::abs(window_h - 24.0) < 1e-9) {
    return "";
  }
  const auto clock = [](double h) {
    const auto minutes = static_cast<long>(std::lround(h * 60.0));
    return fmt::format("{:02d}:{:02d}", (minutes / 60) % 24, minutes % 60);
  };
  return fmt::format(
      "**Window:** this experiment evaluates {:.4g} h ({} to {}), not the paper's 24 h. Rows "
      "marked \"24 h\" cover the evaluated window, and a period covers only the hours of it "
      "inside the window; the comparison with the paper's 24 h numbers is indicative only.",
      window_h, clock(start_h + results.setup->discard_h),
      clock(start_h + results.setup->duration_h));
}

std::string RenderMarkdown(const ExperimentResults& results, const PaperResults& paper,
                           const ReportTables& tables, const FigureSet& figures,
                           const Tolerances& tol, const std::vector<std::string>& warnings) {
  std::string out;
  for (const auto& b : BuildDocument(results, paper, tables, figures, tol, warnings)) {
    switch (b.kind) {
      case Block::kH1:
        out += "# " + b.text + "\n\n";
        break;
      case Block::kH2:
        out += "## " + b.text + "\n\n";
        break;
      case Block::kH3:
        out += "### " + b.text + "\n\n";
        break;
      case Block::kPara:
        out += b.text + "\n\n";
        break;
      case Block::kQuote:
        out += "> " + b.text + "\n\n";
        break;
      case Block::kTable:
        out += b.md + "\n";
        break;
      case Block::kFigure:
        out += FigureMarkdown(figures.figures[static_cast<std::size_t>(b.figure)]) + "\n";
        break;
      case Block::kCode:
        out += "```toml\n" + b.text + (b.text.ends_with('\n') ? "" : "\n") + "```\n\n";
        break;
      case Block::kList:
        for (const auto& item : b.items) out += "- " + item + "\n";
        out += "\n";
        break;
    }
  }
  return out;
}

std::string RenderHtml(const ExperimentResults& results, const PaperResults& paper,
                       const ReportTables& tables, const FigureSet& figures,
                       const std::vector<std::string>& png_bytes, const Tolerances& tol,
                       const std::vector<std::string>& warnings) {
  std::string out =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>noisevsl "
      "results report</title>\n"
      "<style>\n";
  out += kCss;
  out += "\n</style>\n</head>\n<body>\n";
  for (const auto& b : BuildDocument(results, paper, tables, figures, tol, warnings)) {
    switch (b.kind) {
      case Block::kH1:
        out += "<h1>" + InlineHtml(b.text) + "</h1>\n";
        break;
      case Block::kH2:
        out += "<h2 id=\"" + Slug(b.text) + "\">" + InlineHtml(b.text) + "</h2>\n";
        break;
      case Block::kH3:
        out += "<h3>" + InlineHtml(b.text) + "</h3>\n";
        break;
      case Block::kPara:
        out += "<p>" + InlineHtml(b.text) + "</p>\n";
        break;
      case Block::kQuote:
        out += "<blockquote>" + InlineHtml(b.text) + "</blockquote>\n";
        break;
      case Block::kTable:
        out += "<div class=\"wide\">\n" + b.html + "</div>\n";
        break;
      case Block::kFigure: {
        const auto idx = static_cast<std::size_t>(b.figure);
        const Figure& f = figures.figures[idx];
        if (f.rendered && idx < png_bytes.size() && !png_bytes[idx].empty()) {
          out += "<figure><img alt=\"" + HtmlEscape(f.title) + "\" src=\"data:image/png;base64," +
                 Base64(png_bytes[idx]) + "\"></figure>\n";
        } else {
          out += "<p class=\"missing\">Figure missing: " +
                 HtmlEscape(f.missing_reason.empty() ? "not rendered" : f.missing_reason) +
                 ".</p>\n";
        }
        break;
      }
      case Block::kCode:
        out += "<pre><code>" + HtmlEscape(b.text) + "</code></pre>\n";
        break;
      case Block::kList:
        out += "<ul>\n";
        for (const auto& item : b.items) out += "<li>" + InlineHtml(item) + "</li>\n";
        out += "</ul>\n";
        break;
    }
  }
  return out + "</body>\n</html>\n";
}

Result<ReportOutcome> BuildReport(const std::string& dir, const ReportOptions& options) {
  Env* env = options.env != nullptr ? options.env : Env::Default();
  // All or nothing: report.md and report.html are the report's completeness marks, written
  // last. Any earlier report goes first, also when this one fails before writing (a folder
  // that no longer verifies): a failed report leaves no report.md that would look complete.
  for (const char* mark : {"report.md", "report.html"}) {
    if (env->FileExists(dir + "/" + mark))
      NOISEVSL_RETURN_IF_ERROR(env->RemoveFile(dir + "/" + mark));
  }
  auto loaded = LoadExperiment(dir, env);
  if (!loaded.ok()) return loaded.status();
  const ExperimentResults& results = *loaded;
  auto paper = EmbeddedPaperResults();
  if (!paper.ok()) return paper.status();

  ReportOutcome out;
  out.warnings = results.warnings;
  out.tables = BuildTables(results, *paper, options.tolerances, options.baseline);

  const std::string tables_dir = dir + "/tables";
  NOISEVSL_RETURN_IF_ERROR(env->CreateDirs(tables_dir));
  auto write = [&](const std::string& rel, std::string_view text) -> Status {
    NOISEVSL_RETURN_IF_ERROR(env->WriteFileAtomic(dir + "/" + rel, text));
    out.files.push_back(rel);
    return Status::Ok();
  };
  for (const auto& t : out.tables.tables) {
    NOISEVSL_RETURN_IF_ERROR(write("tables/" + t.id + ".csv", t.ToCsv()));
    NOISEVSL_RETURN_IF_ERROR(
        write("tables/" + t.id + ".md",
              "### " + t.title + "\n\n" + t.ToMarkdown() + "\n" + t.note + "\n"));
  }
  NOISEVSL_RETURN_IF_ERROR(write("tables/against_paper.csv", HeadlinesCsv(out.tables.headlines)));
  NOISEVSL_RETURN_IF_ERROR(
      write("tables/against_paper.md",
            "### Against the paper\n\n" + HeadlinesMarkdown(out.tables.headlines)));

  const std::string figures_dir = dir + "/figures";
  auto figs = WriteFigureData(results, *paper, out.tables, figures_dir, env);
  if (!figs.ok()) return figs.status();
  out.figures = std::move(*figs);
  for (const auto& w : out.figures.warnings) out.warnings.push_back(w);
  if (options.figures) {
    out.figures_status = RenderFigures(&out.figures, figures_dir, options.gnuplot, env);
  } else {
    out.figures.requested = false;
    out.figures_status = Status::External("figures not rendered (--no-figures)");
    for (auto& f : out.figures.figures) {
      if (f.has_data)
        f.missing_reason =
            "not rendered (figures switched off); the data and scripts are in figures/data/";
    }
  }
  if (!out.figures_status.ok()) out.warnings.push_back("Figures: " + out.figures_status.message());
  std::vector<std::string> png;
  for (const auto& f : out.figures.figures) {
    std::string bytes;
    if (f.rendered) {
      auto b = env->ReadFile(figures_dir + "/" + f.id + ".png");
      if (!b.ok()) return b.status();
      bytes = std::move(*b);
      out.files.push_back("figures/" + f.id + ".png");
      out.files.push_back("figures/" + f.id + ".svg");
    }
    png.push_back(std::move(bytes));
  }
  NOISEVSL_RETURN_IF_ERROR(write(
      "report.md",
      RenderMarkdown(results, *paper, out.tables, out.figures, options.tolerances, out.warnings)));
  if (Status st = write("report.html", RenderHtml(results, *paper, out.tables, out.figures, png,
                                                  options.tolerances, out.warnings));
      !st.ok()) {
    (void)env->RemoveFile(dir + "/report.md");  // all or nothing (see above)
    return st;
  }
  if (options.require_figures && !out.figures_status.ok()) return out.figures_status;
  return out;
}

Status WriteReport(const std::string& dir, const ReportOptions& options) {
  auto r = BuildReport(dir, options);
  if (!r.ok()) return r.status();
  // Figures asked for but missing: the report is written and says so at its top, and the
  // caller's exit status says so too (kExternal).
  if (const std::vector<std::string> missing = r->figures.Missing(); !missing.empty()) {
    return Status::External(
        fmt::format("{} of {} figures missing ({}); the report says so at its top", missing.size(),
                    r->figures.figures.size(), Join(missing, "; ")));
  }
  return Status::Ok();
}

}  // namespace noisevsl::report
