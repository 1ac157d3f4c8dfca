// noisevsl demand stations FILE [--config CFG] [--pass-kmh V --hgv-kmh V] [--sort rms]
//   one line per station of a BASt annual statistics file (Jawe<year>.csv): number, name,
//   lanes, DTV, heavy share and the indicator of paper Eq. 2–3 per period of the demand
//   [demand.station] would build for it, next to the paper's L̄_p (docs/demand.md).
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "noisevsl/acoustics/cnossos.h"
#include "noisevsl/common/embedded.h"
#include "noisevsl/common/env.h"
#include "noisevsl/common/text.h"
#include "noisevsl/config/scenario.h"
#include "noisevsl/demand/bast.h"
#include "noisevsl/demand/station_stats.h"
#include "noisevsl/report/paper.h"

namespace noisevsl::cli {
namespace {

struct StationsOptions {
  std::string file;
  std::string config;
  double pass_kmh = 0;  // 0: the first stage's limits
  double hgv_kmh = 0;
  std::string sort = "file";
};

constexpr std::string_view kCommand = "demand stations";

std::string Opt(const std::optional<double>& v, const char* fmt_spec, int width) {
  if (!v) return fmt::format("{:>{}}", "-", width);
  return fmt::format(fmt::runtime(fmt_spec), *v);
}

// The statistics file given with --file: stat before open (a FIFO would block), at most
// demand::kMaxStationFileBytes. The built-in copy needs no check.
Status CheckStationsFile(const std::string& file) {
  if (file == embedded::kStationsA66Name) return Status::Ok();
  std::error_code ec;
  const auto st = std::filesystem::status(file, ec);
  if (ec || !std::filesystem::exists(st))
    return Status::InvalidInput(fmt::format("{}: no such file", QuoteInput(file)));
  if (!std::filesystem::is_regular_file(st))
    return Status::InvalidInput(fmt::format("{}: not a regular file", QuoteInput(file)));
  const auto size = std::filesystem::file_size(file, ec);
  if (!ec && size > demand::kMaxStationFileBytes) {
    return Status::InvalidInput(fmt::format("{}: {} bytes, more than {} MB", QuoteInput(file), size,
                                            demand::kMaxStationFileBytes >> 20));
  }
  return Status::Ok();
}

// The rms difference of a station's period levels from the paper's L̄_p (NaN when none).
double RmsFromPaper(const demand::StationSummary& s,
                    const std::vector<std::optional<double>>& paper_levels) {
  double sq = 0;
  int n = 0;
  for (std::size_t i = 0; i < s.period_mean_dba.size(); ++i) {
    if (!paper_levels[i] || !std::isfinite(s.period_mean_dba[i])) continue;
    sq += std::pow(s.period_mean_dba[i] - *paper_levels[i], 2);
    ++n;
  }
  return n > 0 && s.problem.empty() ? std::sqrt(sq / n) : std::nan("");
}

// `name` cut at and padded to 28 characters (UTF-8: ü counts two bytes, one character).
std::string NameColumn(const std::string& name) {
  std::size_t chars = 0, cut = name.size();
  for (std::size_t i = 0; i < name.size(); ++i) {
    if ((static_cast<unsigned char>(name[i]) & 0xC0) != 0x80) {
      if (chars == 28) {
        cut = i;
        break;
      }
      ++chars;
    }
  }
  return name.substr(0, cut) + std::string(28 - std::min<std::size_t>(chars, 28), ' ');
}

void PrintStationsHead(const demand::StationTable& table, const config::Scenario& sc,
                       const control::StageSpec& speeds,
                       const std::vector<std::optional<double>>& paper_levels) {
  const auto& periods = sc.control.target.periods;
  fmt::print(
      "# BASt annual statistics {} ({} stations); demand of [demand] in {}: direction {}, "
      "hourly shape {}, D/E/N from {:02d}/{:02d}/{:02d} h (assumption)\n",
      table.source_name, table.rows.size(), TerminalSafe(sc.source_name), sc.demand.direction,
      TerminalSafe(sc.demand.bast_file), sc.demand.station.day_start_h,
      sc.demand.station.evening_start_h, sc.demand.station.night_start_h);
  fmt::print(
      "# Eq. 2-3 indicator per period: mean over the period's hours at {:g}/{:g} km/h "
      "(passenger/HGV); heavy = CNOSSOS 2+3 of the built demand; dens = heavy share of "
      "vehicles present (flows / speed)\n",
      speeds.pass_kmh, speeds.hgv_kmh);
  std::string head = fmt::format("{:>6}  {:<28} {:>5} {:>8} {:>6} {:>7} {:>7} {:>6}", "DZ_Nr",
                                 "name", "lanes", "DTV", "pSV%", "dir/d", "heavy%", "dens%");
  std::string paper_line = fmt::format("{:>6}  {:<28} {:>5} {:>8} {:>6} {:>7} {:>7} {:>6}", "paper",
                                       "(L̄_p, paper §III-C)", "", "", "", "", "", "");
  for (std::size_t i = 0; i < periods.size(); ++i) {
    head += fmt::format(" {:>9}", periods[i].name.substr(0, 9));
    paper_line +=
        paper_levels[i] ? fmt::format(" {:9.2f}", *paper_levels[i]) : fmt::format(" {:>9}", "-");
  }
  head += fmt::format(" {:>7} {:>8}", "rms_dB", "ident%");
  fmt::print("{}\n{}\n", head, paper_line);
}

std::string StationLine(const demand::StationSummary& s, double rms) {
  std::string line = fmt::format("{:>6}  {} {} {} {}", s.number, TerminalSafe(NameColumn(s.name)),
                                 Opt(s.lanes, "{:5.0f}", 5), Opt(s.dtv_q, "{:8.0f}", 8),
                                 Opt(s.psv_q, "{:6.1f}", 6));
  if (!s.problem.empty()) return line + "  " + s.problem;
  line += fmt::format(" {:7.0f} {:7.1f} {:6.1f}", s.direction_dtv, 100 * s.hgv_share,
                      100 * s.hgv_density_share);
  for (const double l : s.period_mean_dba) line += fmt::format(" {:9.2f}", l);
  return line + fmt::format(" {:7.2f} {:8.3f}", rms, 100 * s.identity_rel);
}

int RunStations(const StationsOptions& o) {
  Env* env = Env::Default();
  auto sc = config::LoadScenario(o.config, env);
  if (!sc.ok()) return Fail(kCommand, sc.status());
  if (Status st = CheckStationsFile(o.file); !st.ok()) return Fail(kCommand, st);
  auto table = demand::LoadStationStats(o.file, env);
  if (!table.ok()) return Fail(kCommand, table.status());
  auto shape = demand::LoadBast(sc->demand.bast_file, env);
  if (!shape.ok()) return Fail(kCommand, shape.status());
  auto model = acoustics::EmissionModel::Create(sc->acoustics.coefficients, sc->acoustics.road);
  if (!model.ok()) return Fail(kCommand, model.status());
  control::StageSpec speeds = sc->control.stages.front();
  if (o.pass_kmh > 0) speeds.pass_kmh = o.pass_kmh;
  if (o.hgv_kmh > 0) speeds.hgv_kmh = o.hgv_kmh;
  auto paper = report::ParsePaperResults(embedded::PaperResultsJson(), "paper_results.json");
  if (!paper.ok()) return Fail(kCommand, paper.status());
  auto sums = demand::SummariseStations(*table, *shape, sc->demand, sc->control.target, *model,
                                        speeds, sc->control.groups);
  if (!sums.ok()) return Fail(kCommand, sums.status());

  const auto& periods = sc->control.target.periods;
  std::vector<std::optional<double>> paper_levels;
  paper_levels.reserve(periods.size());
  for (const auto& p : periods) {
    paper_levels.push_back(report::Lookup(paper->calibration_mean_level_dba, p.name));
  }
  auto rms = [&](const demand::StationSummary& s) { return RmsFromPaper(s, paper_levels); };
  std::vector<const demand::StationSummary*> order;
  order.reserve(sums->size());
  for (const auto& s : *sums) order.push_back(&s);
  if (o.sort == "rms") {
    std::stable_sort(order.begin(), order.end(), [&](const auto* a, const auto* b) {
      const double ra = rms(*a), rb = rms(*b);
      if (std::isnan(ra) != std::isnan(rb)) return std::isnan(rb);
      return ra < rb;
    });
  }

  PrintStationsHead(*table, *sc, speeds, paper_levels);
  for (const auto* s : order) fmt::print("{}\n", StationLine(*s, rms(*s)));
  return exit_code::kOk;
}

}  // namespace

Action AddDemandCommand(CLI::App& root) {
  CLI::App* cmd = root.add_subcommand("demand", "Inspect demand data");
  cmd->require_subcommand(1);
  auto o = std::make_shared<StationsOptions>();
  CLI::App* st = cmd->add_subcommand(
      "stations",
      "One line per station of a BASt annual statistics file (Jawe<year>.csv): DTV, heavy "
      "share, Eq. 2-3 indicator per period next to the paper's L̄_p");
  st->add_option("FILE", o->file,
                 "Jawe<year>.csv, or builtin:Jawe2023_A66.csv (the shipped A 66 stations)")
      ->required();
  st->add_option("--config", o->config,
                 "configuration whose [demand] (direction, hourly shape file and days, class "
                 "maps, D/E/N hours), periods and model are used (default: embedded paper.toml)");
  st->add_option("--pass-kmh", o->pass_kmh,
                 "passenger speed for Eq. 2-3 (default: the first stage's limit)")
      ->check(CLI::Range(5.0, 200.0));
  st->add_option("--hgv-kmh", o->hgv_kmh,
                 "HGV speed for Eq. 2-3 (default: the first stage's limit)")
      ->check(CLI::Range(5.0, 200.0));
  st->add_option("--sort", o->sort, "\"file\" (file order) or \"rms\" (closest to the paper first)")
      ->check(CLI::IsMember({"file", "rms"}));
  return [o]() -> int { return RunStations(*o); };
}

}  // namespace noisevsl::cli
