#include "noisevsl/report/figures.h"

#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <utility>

#include "noisevsl/common/subprocess.h"
#include "noisevsl/common/text.h"
#include "noisevsl/report/report.h"
#include "noisevsl/results/station_calibration.h"

namespace noisevsl::report {
namespace {

constexpr int kWidth = 1100;
constexpr int kHeight = 480;
constexpr double kBinS = 300;  // Fig. 4 smoothing: 5 min Leq

// By role: the baseline blue, the controller orange, the static low limit green (the
// paper's S1, S2, S3); other scenarios from a palette by their index.
std::string ScenarioColour(const results::ScenarioRoles& roles, const std::string& name,
                           std::size_t index) {
  const std::string paper_name = roles.PaperName(name);
  if (paper_name == "S1") return "#0072B2";
  if (paper_name == "S2") return "#D55E00";
  if (paper_name == "S3") return "#009E73";
  static const char* kOthers[] = {"#CC79A7", "#56B4E9", "#E69F00", "#000000"};
  return kOthers[index % 4];
}

std::string PeriodColour(const std::string& period) {
  if (period == "day") return "#FFF4CC";
  if (period == "evening") return "#FCE0C8";
  if (period == "night") return "#DCE3F0";
  return "#EEEEEE";
}

std::string Num(double v) {
  if (!std::isfinite(v)) return "NaN";
  return fmt::format("{:.4f}", v);
}

}  // namespace

std::string GpStr(std::string_view s) { return GnuplotLiteral(s, false); }
std::string GpLabel(std::string_view s) { return GnuplotLiteral(s, true); }

bool IsInertGnuplotLiteral(std::string_view lit) {
  if (lit.size() < 2 || lit.front() != '"' || lit.back() != '"') return false;
  const std::string_view body = lit.substr(1, lit.size() - 2);
  for (std::size_t i = 0; i < body.size(); ++i) {
    const char c = body[i];
    if (c == '\\') {
      if (i + 1 < body.size() && body[i + 1] == '\\') {  // enhanced-text escape
        ++i;
        continue;
      }
      if (i + 3 >= body.size()) return false;
      for (std::size_t k = 1; k <= 3; ++k) {
        if (body[i + k] < '0' || body[i + k] > '7') return false;
      }
      i += 3;
      continue;
    }
    const bool plain = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                       std::string_view(" ,.:;()%+=/-").find(c) != std::string_view::npos;
    if (!plain) return false;
  }
  return true;
}

std::string GnuplotLiteral(std::string_view text, bool enhanced) {
  // Control characters become spaces, invalid UTF-8 U+FFFD: the value stays printable text.
  std::string s = ToValidUtf8(text);
  for (char& c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7F) c = ' ';
  }
  std::string out = "\"";
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    const bool plain = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                       std::string_view(" ,.:;()%+=/-").find(c) != std::string_view::npos;
    if (enhanced && std::string_view("^_@&~{}\\").find(c) != std::string_view::npos) out += "\\\\";
    if (plain) {
      out += c;
    } else {
      out += fmt::format("\\{:03o}", u);
    }
  }
  return out + "\"";
}

namespace {

// A comment line: only printable ASCII other than backquote, '@' and backslash; the rest '?'.
std::string GpComment(std::string_view s) {
  std::string out;
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    out += (u >= 0x20 && u < 0x7F && c != '`' && c != '@' && c != '\\') ? c : '?';
  }
  return out;
}

// The control_60s.csv columns the figures read.
const results::Columns kControlColumns = {"clock_s",    "period",       "indicator_obs_dba",
                                          "target_dba", "active_stage", "desired_stage",
                                          "pass_kmh",   "hgv_kmh"};

struct RunSeries {
  std::uint32_t seed = 0;
  bool has_control = false, has_receiver = false;
  results::ControlSeries control;
  results::ReceiverSeries receiver;
};

struct PeriodSpan {
  std::string name;
  double from_h = 0, to_h = 0;
};

// Contiguous runs of the same period in one control series; each row covers the interval
// ending at its clock_s.
std::vector<PeriodSpan> PeriodSpans(const results::ControlSeries& c) {
  std::vector<PeriodSpan> out;
  if (c.clock_s.empty()) return out;
  const double dt = c.clock_s.size() > 1 ? c.clock_s[1] - c.clock_s[0] : 60;
  for (std::size_t i = 0; i < c.clock_s.size(); ++i) {
    const double from = (c.clock_s[i] - dt) / 3600, to = c.clock_s[i] / 3600;
    if (out.empty() || out.back().name != c.period[i]) {
      out.push_back({c.period[i], from, to});
    } else {
      out.back().to_h = to;
    }
  }
  return out;
}

std::string ShadePeriods(const std::vector<PeriodSpan>& spans, bool labels) {
  std::string s;
  int obj = 1;
  for (const auto& p : spans) {
    s += fmt::format(
        "set object {} rect from {:.4f}, graph 0 to {:.4f}, graph 1 behind fc rgb \"{}\" fs solid "
        "1.0 noborder\n",
        obj, p.from_h, p.to_h, PeriodColour(p.name));
    if (labels && p.to_h - p.from_h > 1.5) {
      s += fmt::format(
          "set label {} {} at {:.4f}, graph 0.96 center font \",10\" tc rgb \"#555555\" front\n",
          obj, GpLabel(p.name), 0.5 * (p.from_h + p.to_h));
    }
    ++obj;
  }
  return s;
}

std::string Preamble(const std::string& id, const std::string& title) {
  return fmt::format(
      "# {}\n"
      "# Written by noisevsl report with the data files in this folder. Re-make with\n"
      "#   gnuplot {}.gp        (writes ../{}.png and ../{}.svg; -e \"out='dir/'\" writes "
      "elsewhere)\n"
      "if (!exists(\"out\")) out = \"../\"\n"
      "set encoding utf8\n"
      "set datafile separator \",\"\n"
      "set datafile columnheaders\n",
      GpComment(title), id, id, id);
}

std::string Script(const std::string& id, const std::string& title, const std::string& body,
                   int height = kHeight) {
  std::string s = Preamble(id, title);
  s += fmt::format(
      "set terminal pngcairo size {},{} enhanced font \"DejaVu Sans,11\" background rgb \"white\"\n"
      "set output out.\"{}.png\"\n",
      kWidth, height, id);
  s += body + "unset output\n";
  s += fmt::format(
      "set terminal svg size {},{} dynamic enhanced font \"DejaVu Sans,11\" background rgb "
      "\"white\"\n"
      "set output out.\"{}.svg\"\n",
      kWidth, height, id);
  s += body + "unset output\n";
  return s;
}

std::string ClockAxis(double min_h, double max_h) {
  return fmt::format("set xrange [{:.0f}:{:.0f}]\n{}\nset xlabel \"Local time (hh:mm)\"\n",
                     std::floor(min_h), std::ceil(max_h), ClockTics(min_h, max_h, 2));
}

std::string StageLabel(int k, const results::ControlSeries& c) {
  for (std::size_t i = 0; i < c.active_stage.size(); ++i) {
    if (std::llround(c.active_stage[i]) == k && std::isfinite(c.pass_kmh[i]) &&
        std::isfinite(c.hgv_kmh[i])) {
      return fmt::format("{} ({:.0f}/{:.0f})", k, c.pass_kmh[i], c.hgv_kmh[i]);
    }
  }
  return fmt::format("{}", k);
}

std::string Lo(const MeanSd& s) { return Num(std::isfinite(s.sd) ? s.mean - s.sd : s.mean); }
std::string Hi(const MeanSd& s) { return Num(std::isfinite(s.sd) ? s.mean + s.sd : s.mean); }

}  // namespace

std::string ClockTics(double min_h, double max_h, int step_h) {
  const long lo = std::lround(std::floor(min_h));
  const long hi = std::lround(std::ceil(max_h));
  std::string s = "set xtics (";
  bool first = true;
  for (long h = lo; h <= hi; h += step_h) {
    s += fmt::format("{}\"{:02d}:00\" {}", first ? "" : ", ", ((h % 24) + 24) % 24, h);
    first = false;
  }
  return s + ")";
}

std::uint32_t RepresentativeSeed(const ScenarioResults& scenario) {
  auto it = scenario.leq_dba.find("24h");
  if (it == scenario.leq_dba.end() || !std::isfinite(it->second.mean)) return 0;
  std::uint32_t best = 0;
  double best_d = 0;
  for (const auto& r : scenario.runs) {
    if (!r.ok || !r.has_run_json) continue;
    auto l = r.leq_dba.find("24h");
    if (l == r.leq_dba.end() || !std::isfinite(l->second)) continue;
    const double d = std::fabs(l->second - it->second.mean);
    if (best == 0 || d < best_d || (d == best_d && r.seed < best)) {
      best = r.seed;
      best_d = d;
    }
  }
  return best;
}

namespace {

// What every figure reads: the experiment, the tables, the runs' time series and the
// shared x axis (clock time, shading of the assessment periods).
struct FigureContext {
  FigureContext(const ExperimentResults& r, const ReportTables& t, Env* e, std::string dir)
      : results(r), tables(t), env(e), data_dir(std::move(dir)) {}
  const ExperimentResults& results;
  const ReportTables& tables;
  Env* env;
  std::string data_dir;
  std::map<std::string, std::vector<RunSeries>> series;  // scenario → ok runs
  double min_h = 1e300, max_h = -1e300;
  std::vector<PeriodSpan> spans;
  std::string shade, clock;
  results::ScenarioRoles roles = results.roles();  // colours and the baseline's series
  const ScenarioResults* ctrl = nullptr;           // the controller scenario (Table V, Fig. 5)
  const RunSeries* rep = nullptr;                  // its representative seed's series

  Status Write(const std::string& name, const std::string& text) const {
    return env->WriteFileAtomic(data_dir + "/" + name, text);
  }
};

// Reads the control and receiver series of every ok run; missing ones are warnings.
Status LoadSeries(FigureContext& ctx, FigureSet& set) {
  const ExperimentResults& results = ctx.results;
  Env* env = ctx.env;
  auto& series = ctx.series;
  double min_h = ctx.min_h, max_h = ctx.max_h;

  for (const auto& s : results.scenarios) {
    for (const auto& r : s.runs) {
      if (!r.ok) continue;
      RunSeries rs;
      rs.seed = r.seed;
      const std::string base = results.dir + "/" + r.dir + "/";
      const std::string cpath = base + "control_60s.csv";
      if (env->FileExists(cpath)) {
        auto text = env->ReadFile(cpath);
        if (!text.ok()) return text.status();
        auto c = results::ParseControlCsv(*text, cpath, kControlColumns);
        if (!c.ok()) return c.status();
        rs.control = std::move(*c);
        rs.has_control = true;
        for (double t : rs.control.clock_s) {
          min_h = std::min(min_h, t / 3600 - 1.0 / 60);
          max_h = std::max(max_h, t / 3600);
        }
      } else {
        set.warnings.push_back(cpath + ": missing; left out of Figs. 3 and 5");
      }
      const std::string rpath = base + "receiver_10s.csv";
      if (env->FileExists(rpath)) {
        auto text = env->ReadFile(rpath);
        if (!text.ok()) return text.status();
        auto rc = results::ParseReceiverCsv(*text, rpath, {"clock_s", "lp_dba"});
        if (!rc.ok()) return rc.status();
        rs.receiver = std::move(*rc);
        rs.has_receiver = true;
      } else {
        set.warnings.push_back(rpath + ": missing; left out of Fig. 4");
      }
      series[s.name].push_back(std::move(rs));
    }
  }
  if (min_h > max_h) {
    min_h = 7;
    max_h = 31;
  }
  std::vector<PeriodSpan>& spans = ctx.spans;
  for (const auto& [name, runs] : series) {
    for (const auto& r : runs) {
      if (spans.empty() && r.has_control) spans = PeriodSpans(r.control);
    }
  }
  std::string periods_csv = "period,from_h,to_h\n";
  for (const auto& p : spans)
    periods_csv += fmt::format("{},{},{}\n", p.name, Num(p.from_h), Num(p.to_h));
  NOISEVSL_RETURN_IF_ERROR(ctx.Write("periods.csv", periods_csv));
  ctx.min_h = min_h;
  ctx.max_h = max_h;
  ctx.shade = ShadePeriods(spans, true);
  ctx.clock = ClockAxis(min_h, max_h);
  return Status::Ok();
}

// The representative seed of the controller scenario (Fig. 5; its target feeds Fig. 3).
void FindRepresentative(FigureContext& ctx, FigureSet& set) {
  ctx.ctrl = ControllerScenario(ctx.results);
  if (ctx.ctrl == nullptr) return;
  set.representative_seed = RepresentativeSeed(*ctx.ctrl);
  for (const auto& r : ctx.series[ctx.ctrl->name]) {
    if (r.seed == set.representative_seed && r.has_control) ctx.rep = &r;
  }
}

// Fig. 2: demand.
Status WriteDemandFigure(FigureContext& ctx, FigureSet& set) {
  const ExperimentResults& results = ctx.results;
  Env* env = ctx.env;
  const double min_h = ctx.min_h;
  const double max_h = ctx.max_h;
  const std::vector<PeriodSpan>& spans = ctx.spans;
  const std::string& shade = ctx.shade;
  Figure f;
  f.id = "fig2_demand";
  f.title = "Fig. 2 — Diurnal traffic demand, " + DemandSourceTitle(results);
  std::string csv = "clock_h,total_vph,hgv_share_pct\n";
  const std::string path = results.dir + "/demand_hourly.csv";
  double dmin = min_h, dmax = max_h, max_total = 0, max_share = 0;
  if (env->FileExists(path)) {
    auto text = env->ReadFile(path);
    if (!text.ok()) return text.status();
    auto d = results::ParseDemandCsv(*text, path, {"clock_h", "total_vph", "hgv_share_pct"});
    if (!d.ok()) return d.status();
    // demand_hourly.csv gives the hour of the day (0-23) in simulation order; the figure's
    // axis is the simulated timeline (07:00 -> 07:00 next day): hours after midnight go
    // on at 24, 25, ... instead of falling back to the left edge.
    double day_offset_h = 0, previous_h = -1;
    for (std::size_t i = 0; i < d->clock_h.size(); ++i) {
      double clock_h = d->clock_h[i] + day_offset_h;
      if (clock_h < previous_h) {
        day_offset_h += 24;
        clock_h += 24;
      }
      previous_h = clock_h;
      csv += fmt::format("{},{},{}\n", Num(clock_h + 0.5), Num(d->total_vph[i]),
                         Num(d->hgv_share_pct[i]));
      dmin = std::min(dmin, clock_h);
      dmax = std::max(dmax, clock_h + 1);
      if (std::isfinite(d->total_vph[i])) max_total = std::max(max_total, d->total_vph[i]);
      if (std::isfinite(d->hgv_share_pct[i])) max_share = std::max(max_share, d->hgv_share_pct[i]);
    }
    f.has_data = !d->clock_h.empty();
  } else {
    set.warnings.push_back(path + ": missing; no Fig. 2");
  }
  NOISEVSL_RETURN_IF_ERROR(ctx.Write(f.id + ".csv", csv));
  f.caption =
      "Simulated hourly demand (demand_hourly.csv): total volume (bars, left axis) and HGV share "
      "(line, right "
      "axis), per simulated hour, plotted at the hour's middle. Shading: assessment periods.";
  std::string warmup;
  if (!spans.empty() && spans.front().from_h > dmin + 1e-6) {
    warmup = fmt::format(
        "set object 99 rect from {0:.4f}, graph 0 to {1:.4f}, graph 1 behind fc rgb \"#E6E6E6\" "
        "fs solid 1.0 "
        "noborder\nset label 99 \"not evaluated\" at {2:.4f}, graph 0.5 center rotate by 90 font "
        "\",9\" tc rgb "
        "\"#555555\" front\n",
        dmin, spans.front().from_h, 0.5 * (dmin + spans.front().from_h));
  }
  std::string body =
      shade + warmup + ClockAxis(dmin, dmax) +
      fmt::format(
          "set ylabel \"Total traffic volume (veh/h)\"\nset y2label \"HGV share (%)\"\n"
          "set yrange [0:{:.0f}]\nset y2range [0:{:.0f}]\n",
          std::max(100.0, std::ceil(max_total * 1.18 / 100) * 100),
          std::max(5.0, std::ceil(max_share * 1.3 / 5) * 5)) +
      "set ytics nomirror\nset y2tics\n"
      "set boxwidth 0.85\nset style fill solid 0.7 noborder\nset grid ytics lc rgb \"#DDDDDD\"\n"
      "set key outside bottom center horizontal\nset title " +
      GpLabel(f.title) +
      "\nplot \"fig2_demand.csv\" using \"clock_h\":\"total_vph\" with boxes lc rgb \"#5A7FA8\" "
      "title \"total volume (veh/h, left axis)\", \\\n     \"\" using "
      "\"clock_h\":\"hgv_share_pct\" axes x1y2 "
      "with linespoints lc rgb \"#B03030\" lw 2 pt 7 ps 0.7 title \"HGV share (%, right "
      "axis)\"\n";
  NOISEVSL_RETURN_IF_ERROR(ctx.Write(f.id + ".gp", Script(f.id, f.title, body)));
  set.figures.push_back(std::move(f));
  return Status::Ok();
}

// Fig. 3: S1 indicator ± 1σ and the target.
// Fig. 3's target profile: the representative S2 run's target per control clock, and the
// transition rows (the target differs from its period's plateau, its most frequent value).
struct TargetProfile {
  std::map<long long, double> target;
  std::map<long long, std::string> period_at;
  std::map<std::string, long long> plateau;  // per period, the target × 1e4 rounded
};

TargetProfile TargetProfileOf(const RunSeries* rep) {
  TargetProfile tp;
  if (rep == nullptr) return tp;
  std::map<std::string, std::map<long long, int>> counts;
  for (std::size_t i = 0; i < rep->control.clock_s.size(); ++i) {
    const long long k = std::llround(rep->control.clock_s[i]);
    const double t = rep->control.target_dba[i];
    tp.target[k] = t;
    if (std::isfinite(t)) counts[rep->control.period[i]][std::llround(t * 1e4)]++;
    tp.period_at[k] = rep->control.period[i];
  }
  for (const auto& [p, c] : counts) {
    tp.plateau[p] = std::max_element(c.begin(), c.end(), [](auto& a, auto& b) {
                      return a.second < b.second;
                    })->first;
  }
  return tp;
}

// Whether the target at each clock of `keys` is in a transition between plateaus.
std::vector<char> TransitionRows(const std::vector<long long>& keys, TargetProfile& tp) {
  std::vector<char> in_transition(keys.size(), 0);
  for (std::size_t i = 0; i < keys.size(); ++i) {
    auto t = tp.target.find(keys[i]);
    if (t == tp.target.end() || !std::isfinite(t->second)) continue;
    auto pl = tp.plateau.find(tp.period_at[keys[i]]);
    in_transition[i] = pl != tp.plateau.end() && std::llround(t->second * 1e4) != pl->second;
  }
  return in_transition;
}

Status WriteIndicatorFigure(FigureContext& ctx, FigureSet& set) {
  auto& series = ctx.series;
  const std::string& shade = ctx.shade;
  const std::string& clock = ctx.clock;
  const RunSeries* rep = ctx.rep;
  Figure f;
  f.id = "fig3_indicator";
  f.title = fmt::format("Fig. 3 — {} baseline emission indicator and the control target",
                        ctx.tables.baseline);
  std::map<long long, std::vector<double>> ind;
  int nseeds = 0;
  for (const auto& r : series[ctx.tables.baseline]) {
    if (!r.has_control) continue;
    ++nseeds;
    for (std::size_t i = 0; i < r.control.clock_s.size(); ++i) {
      ind[std::llround(r.control.clock_s[i])].push_back(r.control.indicator_obs_dba[i]);
    }
  }
  TargetProfile tp = TargetProfileOf(rep);
  std::vector<long long> keys;
  keys.reserve(ind.size() + tp.target.size());
  for (const auto& [k, v] : ind) keys.push_back(k);
  for (const auto& [k, v] : tp.target) {
    if (!ind.count(k)) keys.push_back(k);
  }
  std::sort(keys.begin(), keys.end());
  const std::vector<char> in_transition = TransitionRows(keys, tp);
  std::string csv =
      "clock_h,indicator_mean_dba,indicator_sd_dba,indicator_lo_dba,indicator_hi_dba,n,target_"
      "dba,"
      "target_plateau_dba,target_transition_dba\n";
  std::string windows;
  double win_start = kNaN;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    MeanSd s;
    if (auto it = ind.find(keys[i]); it != ind.end()) s = ComputeMeanSd(it->second);
    const double t = tp.target.count(keys[i]) ? tp.target[keys[i]] : kNaN;
    const bool tr = in_transition[i];
    const bool near =
        tr || (i > 0 && in_transition[i - 1]) || (i + 1 < keys.size() && in_transition[i + 1]);
    csv +=
        fmt::format("{},{},{},{},{},{},{},{},{}\n", Num(keys[i] / 3600.0), Num(s.mean), Num(s.sd),
                    Lo(s), Hi(s), s.n, Num(t), tr ? "NaN" : Num(t), near ? Num(t) : "NaN");
    f.has_data = f.has_data || std::isfinite(s.mean);
    if (tr && !std::isfinite(win_start)) win_start = keys[i] / 3600.0;
    if (!tr && std::isfinite(win_start)) {
      windows += fmt::format(
          "set arrow from {0:.4f}, graph 0 to {0:.4f}, graph 1 nohead dt 3 lc rgb \"#888888\"\n"
          "set arrow from {1:.4f}, graph 0 to {1:.4f}, graph 1 nohead dt 3 lc rgb \"#888888\"\n",
          win_start, keys[i - 1] / 3600.0);
      win_start = kNaN;
    }
  }
  NOISEVSL_RETURN_IF_ERROR(ctx.Write(f.id + ".csv", csv));
  f.caption = fmt::format(
      "Emission indicator of S1 (Eq. 2–3 with observed flows and speeds, control_60s.csv "
      "indicator_obs_dba) per "
      "control interval: mean (line) ± 1σ (band) over {} seed(s). Black: the control target "
      "L_target(t) of the "
      "S2 run with seed {} (control_60s.csv target_dba); dashed where it is interpolated between "
      "periods, the "
      "transition windows are marked by dotted vertical lines. Shading: assessment periods.",
      nseeds,
      set.representative_seed == 0 ? std::string("n/a") : std::to_string(set.representative_seed));
  if (rep == nullptr)
    set.warnings.emplace_back("Fig. 3: no S2 control_60s.csv; the target profile is not drawn");
  std::string body =
      shade + windows + clock +
      "set ylabel \"Emission indicator L_{W,eq,line} (dB(A))\"\nset grid ytics lc rgb "
      "\"#DDDDDD\"\n"
      "set key bottom left opaque box\nset title " +
      GpLabel(f.title) +
      "\nplot \"fig3_indicator.csv\" using \"clock_h\":\"indicator_lo_dba\":\"indicator_hi_dba\" "
      "with filledcurves fc rgb \"#0072B2\" fs transparent solid 0.25 noborder title \"S1 ±1σ "
      "over "
      "seeds\", \\\n     \"\" using \"clock_h\":\"indicator_mean_dba\" with lines lc rgb "
      "\"#0072B2\" "
      "lw 1.5 title \"S1 indicator (mean)\", \\\n     \"\" using "
      "\"clock_h\":\"target_plateau_dba\" "
      "with lines lc rgb \"black\" lw 2.5 title \"L_{target}\", \\\n     \"\" using "
      "\"clock_h\":\"target_transition_dba\" with lines lc rgb \"black\" lw 2.5 dt 2 title "
      "\"L_{target} (transition)\"\n";
  NOISEVSL_RETURN_IF_ERROR(ctx.Write(f.id + ".gp", Script(f.id, f.title, body)));
  set.figures.push_back(std::move(f));
  return Status::Ok();
}

// Fig. 4: receiver level, 5 min Leq, mean ± 1σ per scenario.
Status WriteReceiverFigure(FigureContext& ctx, FigureSet& set) {
  const ExperimentResults& results = ctx.results;
  auto& series = ctx.series;
  const std::string& shade = ctx.shade;
  const std::string& clock = ctx.clock;
  Figure f;
  f.id = "fig4_receiver";
  f.title = "Fig. 4 — Receiver sound pressure level (5 min Leq)";
  std::map<long long, std::map<std::string, std::vector<double>>>
      bins;  // bin → scenario → per seed
  std::map<std::string, int> nseeds;
  for (const auto& s : results.scenarios) {
    for (const auto& r : series[s.name]) {
      if (!r.has_receiver) continue;
      ++nseeds[s.name];
      std::map<long long, std::pair<double, int>> acc;  // bin → (energy sum, samples)
      for (std::size_t i = 0; i < r.receiver.clock_s.size(); ++i) {
        // A sample at clock_s covers (clock_s − Δt, clock_s]; bin by its start.
        const long long b =
            static_cast<long long>(std::floor((r.receiver.clock_s[i] - 1e-6) / kBinS));
        auto& a = acc[b];
        if (std::isfinite(r.receiver.lp_dba[i]))
          a.first += std::pow(10.0, r.receiver.lp_dba[i] / 10);
        a.second += 1;
      }
      for (const auto& [b, a] : acc) {
        bins[b][s.name].push_back(a.first > 0 ? 10 * std::log10(a.first / a.second) : kNaN);
      }
    }
  }
  std::string header = "clock_h";
  for (const auto& s : results.scenarios) {
    header += fmt::format(",{0}_mean_dba,{0}_sd_dba,{0}_lo_dba,{0}_hi_dba,{0}_n", s.name);
  }
  std::string csv = header + "\n";
  for (const auto& [b, per] : bins) {
    csv += Num((b + 0.5) * kBinS / 3600);
    for (const auto& s : results.scenarios) {
      MeanSd st;
      if (auto it = per.find(s.name); it != per.end()) st = ComputeMeanSd(it->second);
      csv += fmt::format(",{},{},{},{},{}", Num(st.mean), Num(st.sd), Lo(st), Hi(st), st.n);
      f.has_data = f.has_data || std::isfinite(st.mean);
    }
    csv += "\n";
  }
  NOISEVSL_RETURN_IF_ERROR(ctx.Write(f.id + ".csv", csv));
  std::string seeds_text;
  for (const auto& s : results.scenarios) {
    seeds_text += fmt::format("{}{}: {}", seeds_text.empty() ? "" : ", ", s.name, nseeds[s.name]);
  }
  f.caption = fmt::format(
      "Receiver level (receiver_10s.csv lp_dba, the energetic sum over vehicles on E2) smoothed "
      "for readability "
      "to a 5 min Leq per seed (energy mean of the 10 s samples; samples without a vehicle count "
      "as silence), "
      "then mean (line) ± 1σ (band) over seeds ({} seeds). The paper plots the 60 s Leq. "
      "Shading: assessment "
      "periods.",
      seeds_text);
  std::string plot = "plot ";
  std::size_t idx = 0;
  for (const auto& s : results.scenarios) {
    const std::string c = ScenarioColour(ctx.roles, s.name, idx++);
    plot += fmt::format(
        "{}\"fig4_receiver.csv\" using \"clock_h\":{}:{} with filledcurves fc rgb \"{}\" fs "
        "transparent solid 0.2 noborder notitle, \\\n     \"\" using \"clock_h\":{} with lines "
        "lc rgb "
        "\"{}\" lw 1.5 title {}",
        idx == 1 ? "" : ", \\\n     ", GpStr(s.name + "_lo_dba"), GpStr(s.name + "_hi_dba"), c,
        GpStr(s.name + "_mean_dba"), c, GpLabel(s.name + " (mean ± 1σ)"));
  }
  std::string body =
      shade + clock +
      "set ylabel \"Receiver level L_{eq,5min} (dB(A))\"\nset grid ytics lc rgb \"#DDDDDD\"\n"
      "set key bottom left opaque box\nset title " +
      GpLabel(f.title) + "\n" + plot + "\n";
  NOISEVSL_RETURN_IF_ERROR(ctx.Write(f.id + ".gp", Script(f.id, f.title, body)));
  set.figures.push_back(std::move(f));
  return Status::Ok();
}

// Fig. 5: stage evolution of the representative controller seed.
Status WriteStagesFigure(FigureContext& ctx, FigureSet& set) {
  const std::string& shade = ctx.shade;
  const std::string& clock = ctx.clock;
  const ScenarioResults* ctrl = ctx.ctrl;
  const RunSeries* rep = ctx.rep;
  Figure f;
  f.id = "fig5_stages";
  f.title = "Fig. 5 — VSL stage evolution" +
            (ctrl != nullptr ? fmt::format(" of {}, seed {}", ctrl->name, set.representative_seed)
                             : std::string());
  std::string csv = "clock_h,active_stage,desired_stage\n";
  int max_stage = 4;
  if (rep != nullptr) {
    for (std::size_t i = 0; i < rep->control.clock_s.size(); ++i) {
      csv += fmt::format("{},{},{}\n", Num(rep->control.clock_s[i] / 3600),
                         Num(rep->control.active_stage[i]), Num(rep->control.desired_stage[i]));
      max_stage = std::max(max_stage, static_cast<int>(std::llround(rep->control.active_stage[i])));
    }
    f.has_data = !rep->control.clock_s.empty();
  }
  NOISEVSL_RETURN_IF_ERROR(ctx.Write(f.id + ".csv", csv));
  f.caption = fmt::format(
      "Active stage (solid) and the controller's desired stage (dotted) per control interval of "
      "the "
      "representative seed {}: the {} run whose 24 h Leq is closest to the {} mean over seeds. "
      "Tick labels: "
      "stage (car/HGV limit, km/h). Shading: assessment periods.",
      set.representative_seed, ctrl != nullptr ? ctrl->name : "controller",
      ctrl != nullptr ? ctrl->name : "");
  std::string ytics = "set ytics (";
  for (int k = 0; k <= max_stage; ++k) {
    ytics +=
        fmt::format("{}{} {}", k ? ", " : "",
                    GpLabel(rep != nullptr ? StageLabel(k, rep->control) : std::to_string(k)), k);
  }
  ytics += ")\n";
  std::string body =
      shade + clock + ytics + fmt::format("set yrange [-0.5:{}.5]\n", max_stage) +
      "set ylabel \"Active stage (car/HGV km/h)\"\nset grid ytics lc rgb \"#DDDDDD\"\n"
      "set key bottom right opaque box\nset title " +
      GpLabel(f.title) +
      "\nplot \"fig5_stages.csv\" using \"clock_h\":\"desired_stage\" with steps lc rgb "
      "\"#777777\" "
      "lw 1 dt 3 title \"desired stage\", \\\n     \"\" using \"clock_h\":\"active_stage\" with "
      "steps lc "
      "rgb \"#D55E00\" lw 2.5 title \"active stage\"\n";
  NOISEVSL_RETURN_IF_ERROR(ctx.Write(f.id + ".gp", Script(f.id, f.title, body)));
  set.figures.push_back(std::move(f));
  return Status::Ok();
}

// Fig. 6: stability indicators.
Status WriteStabilityFigure(FigureContext& ctx, FigureSet& set) {
  const ExperimentResults& results = ctx.results;
  const ReportTables& tables = ctx.tables;
  Figure f;
  f.id = "fig6_stability";
  f.title = "Fig. 6 — Traffic stability at E1";
  const Table* ts = tables.Find("stability_e1");
  std::string csv = "class,metric,scenario,x,mean,sd,paper\n";
  const std::vector<std::pair<std::string, std::string>> classes = {{"car", "car"}, {"HGV", "hgv"}};
  const std::vector<std::pair<std::string, std::string>> metrics = {
      {"speed sd", "speed_sd_mps"},
      {"max deceleration", "max_decel_mps2"},
      {"reversals", "reversals"}};
  const std::size_t ns = results.scenarios.size();
  const double width = 0.8 / static_cast<double>(std::max<std::size_t>(ns, 1));
  for (std::size_t ci = 0; ci < classes.size(); ++ci) {
    for (const auto& [label, metric] : metrics) {
      for (std::size_t si = 0; si < ns; ++si) {
        const auto& s = results.scenarios[si];
        const TableRow* r = ts != nullptr ? ts->Find({classes[ci].first, label, s.name}) : nullptr;
        const double x = static_cast<double>(ci) +
                         (static_cast<double>(si) - (static_cast<double>(ns) - 1) / 2) * width;
        csv += fmt::format("{},{},{},{},{},{},{}\n", classes[ci].second, metric, s.name, Num(x),
                           Num(r ? r->ours.mean : kNaN), Num(r ? r->ours.sd : kNaN),
                           Num(r && r->paper ? *r->paper : kNaN));
        f.has_data = f.has_data || (r != nullptr && std::isfinite(r->ours.mean));
      }
    }
  }
  NOISEVSL_RETURN_IF_ERROR(ctx.Write(f.id + ".csv", csv));
  f.caption =
      "Stability indicators at E1 (stability_e1.csv via run.json): mean over seeds (bars) with "
      "±1 sd error bars, "
      "per vehicle class and scenario; black diamonds: the paper's values (§IV-C; it gives no "
      "reversal counts).";
  std::string body = "set multiplot layout 1,3 title " + GpLabel(f.title) + "\n" +
                     fmt::format("set boxwidth {:.4f}\n", width * 0.95) +
                     "set style fill solid 0.85 noborder\nset xrange [-0.6:1.6]\nset xtics "
                     "(\"car\" 0, \"HGV\" 1)\n"
                     "set yrange [0:*]\nset offsets 0, 0, graph 0.25, 0\nset grid ytics lc rgb "
                     "\"#DDDDDD\"\nset bars 2\nset bmargin 4\n";
  const std::vector<std::pair<std::string, std::string>> panels = {
      {"speed_sd_mps", "Speed standard deviation (m/s)"},
      {"max_decel_mps2", "Maximum deceleration (m/s^2)"},
      {"reversals", "Acceleration reversals (per vehicle)"}};
  for (std::size_t pi = 0; pi < panels.size(); ++pi) {
    body += fmt::format("set ylabel \"{}\"\n", panels[pi].second);  // a constant of this file
    // One key for the three panels, under them: inside a panel it covered the paper's
    // points (the S3 car speed sd, 2.39 m/s, sat under a top-left key).
    body += pi == 0 ? "set key at screen 0.5, screen 0.045 center center horizontal samplen 2 "
                      "width 1\n"
                    : "unset key\n";
    std::vector<std::string> boxes, bars, points;
    for (std::size_t si = 0; si < ns; ++si) {
      const auto& s = results.scenarios[si];
      const std::string sel = fmt::format(
          "(strcol(\"scenario\") eq {} && strcol(\"metric\") eq {} ? "
          "column(\"x\") : NaN)",
          GpStr(s.name), GpStr(panels[pi].first));
      boxes.push_back(
          fmt::format("\"fig6_stability.csv\" using {}:\"mean\" with boxes lc rgb \"{}\" title {}",
                      sel, ScenarioColour(ctx.roles, s.name, si), GpLabel(s.name)));
      bars.push_back(fmt::format(
          "\"\" using {}:(column(\"mean\")-column(\"sd\")):(0):(2*column(\"sd\")) with vectors "
          "heads size {:.3f},90 lc rgb \"black\" lw 1.2 notitle",
          sel, width * 0.3));
      points.push_back(
          fmt::format("\"\" using {}:\"paper\" with points pt 13 ps 1.4 lc rgb \"black\" {}", sel,
                      si + 1 == ns ? "title \"paper\"" : "notitle"));
    }
    std::vector<std::string> all = boxes;
    all.insert(all.end(), bars.begin(), bars.end());
    all.insert(all.end(), points.begin(), points.end());
    std::string plot = "plot ";
    for (std::size_t i = 0; i < all.size(); ++i) plot += (i ? ", \\\n     " : "") + all[i];
    body += plot + "\n";
  }
  body += "unset multiplot\n";
  NOISEVSL_RETURN_IF_ERROR(ctx.Write(f.id + ".gp", Script(f.id, f.title, body, 440)));
  set.figures.push_back(std::move(f));
  return Status::Ok();
}

// Fig. 7 (beyond the paper): ΔLeq vs mean speed.
Status WriteTradeoffFigure(FigureContext& ctx, FigureSet& set) {
  const ExperimentResults& results = ctx.results;
  const ReportTables& tables = ctx.tables;
  Figure f;
  f.id = "fig7_tradeoff";
  // The baseline is a safe name (results::ParseSummaryJson checks the roles): plain text in
  // a gnuplot string.
  const std::string& base = ctx.tables.baseline;
  f.title = fmt::format("Mobility–noise trade-off: ΔLeq vs {} against mean speed", base);
  const Table* t3 = tables.Find("table3_overall");
  const Table* t4 = tables.Find("table4_periods");
  std::string csv =
      "scenario,period,speed_mean_kmh,speed_sd_kmh,dleq_mean_db,dleq_sd_db,paper_speed_kmh,paper_"
      "dleq_db\n";
  std::vector<std::string> periods = {"24h"};
  for (const auto& p : results.periods) periods.push_back(p);
  for (const auto& s : results.scenarios) {
    for (const auto& p : periods) {
      const TableRow* sp = nullptr;
      const TableRow* dl = nullptr;
      if (p == "24h" && t3 != nullptr) {
        sp = t3->Find({"Mean speed all", s.name});
        dl = t3->Find({"ΔLeq vs " + ctx.tables.baseline, s.name});
      } else if (t4 != nullptr) {
        sp = t4->Find({p, "Mean speed all", s.name});
        dl = t4->Find({p, "ΔLeq vs " + ctx.tables.baseline, s.name});
      }
      const bool is_base = s.name == ctx.tables.baseline;
      const double dm = is_base ? 0.0 : (dl ? dl->ours.mean : kNaN);
      const double ds = is_base ? 0.0 : (dl ? dl->ours.sd : kNaN);
      const double pd = is_base ? 0.0 : (dl && dl->paper ? *dl->paper : kNaN);
      csv +=
          fmt::format("{},{},{},{},{},{},{},{}\n", s.name, p, Num(sp ? sp->ours.mean : kNaN),
                      Num(sp ? sp->ours.sd : kNaN), Num(dm), Num(ds),
                      Num(sp && sp->paper ? *sp->paper : kNaN), Num(sp && sp->paper ? pd : kNaN));
      f.has_data =
          f.has_data || (sp != nullptr && std::isfinite(sp->ours.mean) && std::isfinite(dm));
    }
  }
  NOISEVSL_RETURN_IF_ERROR(ctx.Write(f.id + ".csv", csv));
  f.caption =
      "Beyond the paper: each scenario (colour) and period (symbol) as a point of mean speed of "
      "all vehicles "
      "(x) and ΔLeq vs " +
      base +
      " (y), filled symbols with ±1 sd error bars (speed: sd over seeds; ΔLeq: "
      "sd of paired "
      "per-seed differences), open symbols: the paper's Tables III/IV. Up-right is better "
      "mobility, down is "
      "quieter.";
  const std::vector<std::pair<std::string, std::pair<int, int>>> shapes = {
      {"24h", {7, 6}}, {"day", {9, 8}}, {"evening", {5, 4}}, {"night", {13, 12}}};
  std::string plot = "plot ";
  bool first = true;
  for (std::size_t si = 0; si < results.scenarios.size(); ++si) {
    const auto& s = results.scenarios[si];
    const std::string c = ScenarioColour(ctx.roles, s.name, si);
    for (const auto& [p, pts] : shapes) {
      const std::string sel = fmt::format(
          "(strcol(\"scenario\") eq {} && strcol(\"period\") eq {} ? ", GpStr(s.name), GpStr(p));
      plot += fmt::format(
          "{}\"fig7_tradeoff.csv\" using {}column(\"speed_mean_kmh\") : "
          "NaN):\"dleq_mean_db\":\"speed_sd_kmh\":"
          "\"dleq_sd_db\" with xyerrorbars pt {} ps 1.5 lc rgb \"{}\" {}, \\\n     \"\" using "
          "{}column(\"paper_speed_kmh\") : NaN):\"paper_dleq_db\" with points pt {} ps 1.8 lw "
          "1.5 lc rgb \"{}\" notitle",
          first ? "" : ", \\\n     ", sel, pts.first, c,
          p == "24h" ? "title " + GpLabel(s.name) : "notitle", sel, pts.second, c);
      first = false;
    }
  }
  for (const auto& [p, pts] : shapes) {
    plot += fmt::format(", \\\n     NaN with points pt {} ps 1.5 lc rgb \"#444444\" title \"{}\"",
                        pts.first, p == "24h" ? "24 h" : p);
  }
  plot += ", \\\n     NaN with points pt 6 ps 1.5 lc rgb \"#444444\" title \"paper (open)\"";
  std::string body = "set xlabel \"Mean speed, all vehicles (km/h)\"\nset ylabel \"ΔL_{eq} vs " +
                     base +
                     " (dB)\"\n"
                     "set grid lc rgb \"#DDDDDD\"\nset key outside right top box\nset title " +
                     GpLabel(f.title) +
                     "\nset offsets graph 0.05, graph 0.05, graph 0.1, graph 0.1\n" + plot + "\n";
  NOISEVSL_RETURN_IF_ERROR(ctx.Write(f.id + ".gp", Script(f.id, f.title, body)));
  set.figures.push_back(std::move(f));
  return Status::Ok();
}

// Fig. 8 (issue #15, beyond the paper): the three-way trade-off across all scenarios —
// ΔLeq at the receiver vs S1 (y) against the mean travel time through E1 + E2 (x), the
// colour the CO2 emitted on E1 + E2 per hour. Data from the report's tables only.
Status WriteTradeoff3Figure(FigureContext& ctx, FigureSet& set) {
  const ExperimentResults& results = ctx.results;
  const ReportTables& tables = ctx.tables;
  Figure f;
  f.id = "fig8_tradeoff3";
  f.title = "Noise, travel time and CO2 across scenarios (24 h)";
  const Table* t3 = tables.Find("table3_overall");
  const Table* mob = tables.Find("mobility");
  const Table* air = tables.Find("air");
  std::string csv =
      "scenario,travel_time_mean_s,travel_time_sd_s,dleq_mean_db,dleq_sd_db,co2_mean_kg_per_h,"
      "co2_sd_kg_per_h\n";
  for (const auto& s : results.scenarios) {
    const TableRow* dl =
        t3 != nullptr ? t3->Find({"ΔLeq vs " + ctx.tables.baseline, s.name}) : nullptr;
    const TableRow* tt = mob != nullptr ? mob->Find({"Travel time, mean", s.name, "all"}) : nullptr;
    const TableRow* co2 = air != nullptr ? air->Find({"CO2", s.name, "24h"}) : nullptr;
    const bool is_base = s.name == ctx.tables.baseline;
    const double dm = is_base ? 0.0 : (dl ? dl->ours.mean : kNaN);
    const double ds = is_base ? 0.0 : (dl ? dl->ours.sd : kNaN);
    const double tm = tt ? tt->ours.mean : kNaN;
    const double cm = co2 ? co2->ours.mean : kNaN;
    csv += fmt::format("{},{},{},{},{},{},{}\n", s.name, Num(tm), Num(tt ? tt->ours.sd : kNaN),
                       Num(dm), Num(ds), Num(cm), Num(co2 ? co2->ours.sd : kNaN));
    f.has_data = f.has_data || (std::isfinite(tm) && std::isfinite(dm) && std::isfinite(cm));
  }
  // Folders without the operator metrics (older runs) keep their figure set unchanged.
  if (!f.has_data) return Status::Ok();
  NOISEVSL_RETURN_IF_ERROR(ctx.Write(f.id + ".csv", csv));
  f.caption =
      "Beyond the paper (issue #15): each scenario as a point of mean travel time through E1 + E2 "
      "of all vehicles (x, ±1 sd over seeds) and ΔLeq at the receiver vs " +
      ctx.tables.baseline +
      " over 24 h (y, ±1 sd of "
      "the paired per-seed differences); the colour is the CO2 emitted on E1 + E2 per hour "
      "(SUMO HBEFA3, mean over seeds), the label the scenario. Left and down is faster and "
      "quieter; compare the colours for CO2.";
  std::string body =
      "set datafile separator \",\"\nset key noautotitle\n"
      "set xlabel \"Mean travel time through E1 + E2, all vehicles (s)\"\n"
      "set ylabel \"ΔL_{eq} vs " +
      ctx.tables.baseline +
      ", 24 h (dB)\"\nset cblabel \"CO_2 on E1 + E2 (kg/h)\"\n"
      "set palette defined (0 \"#1A9850\", 1 \"#FEE08B\", 2 \"#D73027\")\n"
      "set grid lc rgb \"#DDDDDD\"\nset title " +
      GpLabel(f.title) +
      "\nset offsets graph 0.1, graph 0.1, graph 0.1, graph 0.1\n"
      "plot \"fig8_tradeoff3.csv\" using \"travel_time_mean_s\":\"dleq_mean_db\":"
      "\"travel_time_sd_s\":\"dleq_sd_db\" with xyerrorbars lc rgb \"#888888\" pt -1, \\\n"
      "     \"\" using \"travel_time_mean_s\":\"dleq_mean_db\":\"co2_mean_kg_per_h\" with points "
      "pt "
      "7 ps 2.2 lc palette, \\\n"
      "     \"\" using \"travel_time_mean_s\":\"dleq_mean_db\":(stringcolumn(\"scenario\")) with "
      "labels offset char 1.2,0.8 left\n";
  NOISEVSL_RETURN_IF_ERROR(ctx.Write(f.id + ".gp", Script(f.id, f.title, body)));
  set.figures.push_back(std::move(f));
  return Status::Ok();
}

// Fig. 9 (issue #15): Lden, Lnight and Leq against the receiver's distance from the centreline,
// per scenario; only with two or more receivers (no figure for the paper's receiver alone).
Status WriteDistanceFigure(FigureContext& ctx, FigureSet& set) {
  const std::vector<ReceiverRowStats> stats = ReceiverIndicatorStats(ctx.results);
  bool several = false;
  for (const ReceiverRowStats& a : stats) {
    for (const ReceiverRowStats& b : stats) {
      several = several || (a.scenario == b.scenario && a.offset_m != b.offset_m);
    }
  }
  if (!several) return Status::Ok();
  Figure f;
  f.id = "fig9_distance";
  f.title = "Lden, Lnight and Leq against the receiver's distance from the road";
  std::string csv =
      "scenario,receiver,side,offset_m,lden_mean_dba,lden_sd_dba,lnight_mean_dba,lnight_sd_dba,"
      "leq_mean_dba,leq_sd_dba\n";
  auto at = [](const ReceiverRowStats& r, const char* key) {
    for (const auto& [k, v] : r.values) {
      if (k == key) return v;
    }
    return MeanSd{};
  };
  for (const ReceiverRowStats& r : stats) {
    const MeanSd lden = at(r, "lden_dba"), lnight = at(r, "lnight_dba"), leq = at(r, "leq_24h_dba");
    csv += fmt::format("{},{},{},{},{},{},{},{},{},{}\n", r.scenario, r.receiver, r.side,
                       Num(r.offset_m), Num(lden.mean), Num(lden.sd), Num(lnight.mean),
                       Num(lnight.sd), Num(leq.mean), Num(leq.sd));
    f.has_data = f.has_data || std::isfinite(lden.mean) || std::isfinite(lnight.mean) ||
                 std::isfinite(leq.mean);
  }
  NOISEVSL_RETURN_IF_ERROR(ctx.Write(f.id + ".csv", csv));
  f.caption =
      "Beyond the paper: per scenario (colour) Lden (filled circles, solid), Lnight (open "
      "circles, dashed) and the Leq of the evaluated span (squares, dotted) of every receiver "
      "against its distance from the centreline (log scale), mean ± sample sd over the seeds "
      "(run.json receivers; docs/indicators.md). Receivers on either side share the x axis.";
  std::string plot = "plot ";
  for (std::size_t si = 0; si < ctx.results.scenarios.size(); ++si) {
    const auto& s = ctx.results.scenarios[si];
    const std::string c = ScenarioColour(ctx.roles, s.name, si);
    const std::string sel =
        fmt::format("(strcol(\"scenario\") eq {} ? column(\"offset_m\") : NaN)", GpStr(s.name));
    plot += fmt::format(
        "{}\"fig9_distance.csv\" using {}:\"lden_mean_dba\":\"lden_sd_dba\" with yerrorlines "
        "pt 7 ps 1.3 lw 1.5 lc rgb \"{}\" title {}, \\\n     \"\" using "
        "{}:\"lnight_mean_dba\":\"lnight_sd_dba\" with yerrorlines pt 6 ps 1.3 lw 1.5 dt 2 lc "
        "rgb \"{}\" notitle, \\\n     \"\" using {}:\"leq_mean_dba\":\"leq_sd_dba\" with "
        "yerrorlines pt 4 ps 1.1 lw 1 dt 3 lc rgb \"{}\" notitle",
        si ? ", \\\n     " : "", sel, c, GpLabel(s.name), sel, c, sel, c);
  }
  plot +=
      ", \\\n     NaN with linespoints pt 7 lw 1.5 lc rgb \"#444444\" title \"Lden\""
      ", \\\n     NaN with linespoints pt 6 lw 1.5 dt 2 lc rgb \"#444444\" title \"Lnight\""
      ", \\\n     NaN with linespoints pt 4 lw 1 dt 3 lc rgb \"#444444\" title \"Leq\"";
  std::string body =
      "set xlabel \"Distance from the road centreline (m)\"\nset ylabel \"Level (dB(A))\"\n"
      "set logscale x\nset grid lc rgb \"#DDDDDD\"\nset key outside right top box\nset title " +
      GpLabel(f.title) + "\nset offsets graph 0.05, graph 0.05, graph 0.1, graph 0.1\n" + plot +
      "\n";
  NOISEVSL_RETURN_IF_ERROR(ctx.Write(f.id + ".gp", Script(f.id, f.title, body)));
  set.figures.push_back(std::move(f));
  return Status::Ok();
}

// A road's space–time diagram of speed (beyond the paper, issue #25): per scenario its
// representative seed's spacetime_60s.csv, chainage × clock time, one panel each.
Status WriteSpaceTimeFigure(FigureContext& ctx, FigureSet& set) {
  Figure f;
  f.id = "fig10_spacetime";
  f.title = "Space-time diagram of speed along the road";
  std::string csv = "scenario,t_h,x_km,half_dt_h,half_dx_km,speed_kmh\n";
  std::vector<std::pair<std::string, std::uint32_t>> panels;
  for (const ScenarioResults& s : ctx.results.scenarios) {
    std::uint32_t seed = RepresentativeSeed(s);
    const RunRecord* run = seed != 0 ? s.FindRun(seed) : nullptr;
    if (run == nullptr) continue;
    const std::string path = ctx.results.dir + "/" + run->dir + "/spacetime_60s.csv";
    if (!ctx.env->FileExists(path)) continue;
    auto text = ctx.env->ReadFile(path);
    if (!text.ok()) return text.status();
    auto st = results::ParseSpaceTimeCsv(*text, path);
    if (!st.ok()) return st.status();
    for (std::size_t i = 0; i < st->time_s.size(); ++i) {
      if (!std::isfinite(st->speed_kmh[i])) continue;  // no vehicle: left blank
      csv += fmt::format("{},{},{},{},{},{}\n", s.name, Num(st->clock_s[i] / 3600 - 1.0 / 120),
                         Num(0.5 * (st->start_m[i] + st->end_m[i]) / 1000), Num(1.0 / 120),
                         Num(0.5 * (st->end_m[i] - st->start_m[i]) / 1000), Num(st->speed_kmh[i]));
      f.has_data = true;
    }
    panels.emplace_back(s.name, seed);
  }
  if (panels.empty()) return Status::Ok();
  NOISEVSL_RETURN_IF_ERROR(ctx.Write(f.id + ".csv", csv));
  f.caption =
      "Beyond the paper: the speed of the vehicles on each mainline edge (vehicle-weighted "
      "mean over the 10 s samples of each minute, spacetime_60s.csv) by chainage (driving "
      "direction upwards) and local time, one panel per scenario (its representative seed: the "
      "run whose 24 h Leq is nearest the mean). Red: slow, congested; green: free flow; blank: "
      "no vehicle.";
  std::string body = fmt::format(
      "set multiplot layout {},1\nset palette defined (0 \"#7f0000\", 30 \"#e31a1c\", 60 "
      "\"#fdbf2f\", 90 \"#74c476\", 130 \"#006d2c\")\nset cbrange [0:130]\nset cblabel "
      "\"Speed (km/h)\"\nset ylabel \"Chainage (km)\"\n{}",
      panels.size(), ctx.clock);
  for (const auto& [name, seed] : panels) {
    body += fmt::format(
        "set title {}\nplot \"fig10_spacetime.csv\" using (strcol(\"scenario\") eq {} ? "
        "column(\"t_h\") : NaN):\"x_km\":\"half_dt_h\":\"half_dx_km\":\"speed_kmh\" with "
        "boxxyerror fs solid 1.0 noborder fc palette notitle\n",
        GpLabel(fmt::format("{} (seed {})", name, seed)), GpStr(name));
  }
  body += "unset multiplot\n";
  NOISEVSL_RETURN_IF_ERROR(ctx.Write(
      f.id + ".gp", Script(f.id, f.title, body, 60 + 300 * static_cast<int>(panels.size()))));
  set.figures.push_back(std::move(f));
  return Status::Ok();
}

// The calibration against a road's counting stations (issue #25): observed against
// simulated hourly flow of all vehicles, one point per station-hour, with the line of
// equality and the GEH = 5 bounds (calibration_stations.csv).
Status WriteCalibrationFigure(FigureContext& ctx, FigureSet& set) {
  const std::string path = ctx.results.dir + "/calibration_stations.csv";
  if (!ctx.env->FileExists(path)) return Status::Ok();
  auto text = ctx.env->ReadFile(path);
  if (!text.ok()) return text.status();
  auto cal = results::ParseCalibrationStationsCsv(*text, path);
  if (!cal.ok()) return cal.status();
  Figure f;
  f.id = "fig11_calibration";
  f.title = "Simulated against observed hourly flow at the counting stations";
  std::string csv = "station,hour,observed_vph,simulated_vph,geh,acceptable\n";
  int n = 0, ok = 0;
  for (const results::StationCalibrationRow& r : cal->rows) {
    if (r.group != "all") continue;
    const bool good = r.geh < results::kGehAcceptable;
    csv += fmt::format("{},{},{},{},{},{}\n", r.station, r.hour, Num(r.observed_vph),
                       Num(r.simulated_vph), Num(r.geh), good ? 1 : 0);
    ++n;
    ok += good ? 1 : 0;
    f.has_data = true;
  }
  if (n == 0) return Status::Ok();
  NOISEVSL_RETURN_IF_ERROR(ctx.Write(f.id + ".csv", csv));
  f.caption = fmt::format(
      "Beyond the paper: every station and clock hour (all vehicles; calibration_stations.csv, "
      "docs/networks.md §Calibration): the station statistics' hourly flow against the count of "
      "the simulated vehicles at the station's chainage (the calibration scenario, mean over its "
      "seeds). Dashed: GEH = 5. GEH < 5 on {} of {} station-hours ({:.1f} %; the UK DMRB "
      "criterion asks at least 85 %).",
      ok, n, 100.0 * ok / n);
  const std::string body =
      "set xlabel \"Observed flow (veh/h)\"\nset ylabel \"Simulated flow (veh/h)\"\n"
      "set grid lc rgb \"#DDDDDD\"\nset key left top box\nset size ratio -1\n"
      "set xrange [0:*]\nset yrange [0:*]\nset samples 400\n"
      "hi(c) = c + (25 + sqrt(625 + 400 * c)) / 4\nlo(c) = c + (25 - sqrt(625 + 400 * c)) / 4\n"
      "plot \"fig11_calibration.csv\" using \"observed_vph\":(column(\"acceptable\") == 1 ? "
      "column(\"simulated_vph\") : NaN) with points pt 7 ps 0.6 lc rgb \"#1b9e77\" title "
      "\"GEH < 5\", \\\n     \"\" using \"observed_vph\":(column(\"acceptable\") == 0 ? "
      "column(\"simulated_vph\") : NaN) with points pt 7 ps 0.6 lc rgb \"#d95f02\" title "
      "\"GEH >= 5\", \\\n     x with lines lc rgb \"#444444\" title \"equal\", \\\n"
      "     hi(x) with lines dt 2 lc rgb \"#888888\" title \"GEH = 5\", \\\n     lo(x) "
      "with lines dt 2 lc rgb \"#888888\" notitle\n";
  NOISEVSL_RETURN_IF_ERROR(ctx.Write(f.id + ".gp", Script(f.id, f.title, body)));
  set.figures.push_back(std::move(f));
  return Status::Ok();
}

}  // namespace

Result<FigureSet> WriteFigureData(const ExperimentResults& results, const PaperResults& paper,
                                  const ReportTables& tables, const std::string& figures_dir,
                                  Env* env) {
  (void)paper;
  FigureSet set;
  FigureContext ctx(results, tables, env, figures_dir + "/data");
  NOISEVSL_RETURN_IF_ERROR(env->CreateDirs(ctx.data_dir));
  NOISEVSL_RETURN_IF_ERROR(LoadSeries(ctx, set));
  NOISEVSL_RETURN_IF_ERROR(WriteDemandFigure(ctx, set));
  FindRepresentative(ctx, set);
  for (const auto& write : {WriteIndicatorFigure, WriteReceiverFigure, WriteStagesFigure,
                            WriteStabilityFigure, WriteTradeoffFigure, WriteTradeoff3Figure,
                            WriteDistanceFigure, WriteSpaceTimeFigure, WriteCalibrationFigure}) {
    NOISEVSL_RETURN_IF_ERROR(write(ctx, set));
  }
  for (auto& f : set.figures) {
    if (!f.has_data) f.missing_reason = "no data for this figure in the experiment folder";
  }
  return set;
}

namespace {

// gnuplot through common/subprocess.h: own process group, the tool time limit, stdin
// /dev/null, output captured in memory (bounded), interruptible (kCancelled).
Result<ToolResult> RunGnuplot(const std::string& gnuplot, const std::vector<std::string>& args,
                              const std::string& cwd) {
  ToolRun run;
  run.argv.push_back(gnuplot);
  run.argv.insert(run.argv.end(), args.begin(), args.end());
  run.cwd = cwd;
  run.max_output_bytes = std::size_t{16} * 1024;
  return RunTool(run);
}

}  // namespace

bool GnuplotAvailable(const std::string& gnuplot) {
  const Result<ToolResult> r = RunGnuplot(gnuplot, {"--version"}, "");
  return r.ok() && r->exit_code == 0;
}

Status RenderFigures(FigureSet* set, const std::string& figures_dir, const std::string& gnuplot,
                     Env* env) {
  Status first_error;
  const std::string data_dir = figures_dir + "/data";
  {
    const Result<ToolResult> probe = RunGnuplot(gnuplot, {"--version"}, "");
    if (!probe.ok() && probe.status().code() == StatusCode::kCancelled) return probe.status();
    if (!probe.ok() || probe->exit_code != 0) {
      std::string why =
          fmt::format("gnuplot (\"{}\") not found or not runnable; install gnuplot-nox", gnuplot);
      if (!probe.ok() && IsToolTimeout(probe.status())) why = probe.status().message();
      for (auto& f : set->figures) {
        if (f.has_data) f.missing_reason = why;
      }
      return Status::External(why);
    }
  }
  // gnuplot writes into a private folder (mkdtemp: new name, mode 0700) inside data/, so it
  // never writes through a name planted in a shared output folder; noisevsl then copies
  // each file into figures/ with WriteFileAtomic.
  std::string render_dir = data_dir + "/.render-XXXXXX";
  if (::mkdtemp(render_dir.data()) == nullptr) {
    return Status::IoError(
        fmt::format("{}: cannot create a temporary folder: {}", data_dir, std::strerror(errno)));
  }
  const std::string render_name =
      render_dir.substr(data_dir.size() + 1);  // [A-Za-z0-9.-]: safe in a gnuplot string
  std::string timed_out;  // the figure gnuplot hung on: the others are not tried
  for (auto& f : set->figures) {
    if (!f.has_data) continue;
    if (!timed_out.empty()) {
      f.missing_reason =
          fmt::format("not rendered: gnuplot did not finish {} within its time limit", timed_out);
      continue;
    }
    const Result<ToolResult> r =
        RunGnuplot(gnuplot, {"-e", "out='" + render_name + "/'", f.id + ".gp"}, data_dir);
    if (!r.ok() && r.status().code() == StatusCode::kCancelled) {
      std::error_code ec;
      std::filesystem::remove_all(render_dir, ec);
      f.missing_reason = r.status().message();
      return r.status();
    }
    Status st;
    if (!r.ok()) {
      st = Status::External(fmt::format("{}/{}.gp: {}", data_dir, f.id, r.status().message()));
      if (IsToolTimeout(r.status())) timed_out = f.id;
    } else if (r->exit_code != 0) {
      st = Status::External(fmt::format("{}/{}.gp: gnuplot exited with {}: {}", data_dir, f.id,
                                        r->exit_code, ToolOutputForMessage(r->output)));
    }
    for (const char* ext : {"png", "svg"}) {
      const std::string tmp = render_dir + "/" + f.id + "." + ext;
      if (st.ok()) {
        auto bytes = env->ReadFile(tmp);
        if (!bytes.ok() || bytes->empty()) {
          st = Status::External(
              fmt::format("{}/{}.gp: gnuplot wrote no {} file", data_dir, f.id, ext));
        } else {
          st = env->WriteFileAtomic(figures_dir + "/" + f.id + "." + ext, *bytes);
        }
      }
      if (env->FileExists(tmp)) (void)env->RemoveFile(tmp);
    }
    if (st.ok()) {
      f.rendered = true;
      f.missing_reason.clear();
    } else {
      f.missing_reason = st.message();
      if (first_error.ok()) first_error = st;
    }
  }
  std::error_code ec;
  std::filesystem::remove_all(render_dir, ec);
  return first_error;
}

}  // namespace noisevsl::report
