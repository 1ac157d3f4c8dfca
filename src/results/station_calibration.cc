#include "noisevsl/results/station_calibration.h"

#include <fmt/core.h>

#include <array>
#include <cmath>
#include <limits>

#include "noisevsl/results/csv.h"

namespace noisevsl::results {

namespace {

constexpr std::array<const char*, 3> kGroups = {"car", "hgv", "all"};

// Σ over runs and count of the simulated hours of one section at each clock hour and group.
struct HourSums {
  std::array<std::array<double, 24>, 2> sum{};
  std::array<int, 24> n{};
};

const SectionCount* FindCount(const RunSummary& run, const std::string& name) {
  for (const SectionCount& c : run.counts)
    if (c.name == name) return &c;
  return nullptr;
}

HourSums SumHours(const SectionCount& c, double start_h, double discard_h, double duration_h) {
  HourSums s;
  const auto first = static_cast<std::size_t>(std::ceil(discard_h - 1e-9));
  for (std::size_t h = first; h < c.car.size() && h < c.hgv.size(); ++h) {
    if (static_cast<double>(h + 1) > duration_h + 1e-9) break;
    const auto clock = static_cast<std::size_t>(std::lround(start_h + static_cast<double>(h))) % 24;
    s.sum[0][clock] += static_cast<double>(c.car[h]);
    s.sum[1][clock] += static_cast<double>(c.hgv[h]);
    ++s.n[clock];
  }
  return s;
}

}  // namespace

double Geh(double m, double c) {
  const double sum = m + c;
  return sum > 0 ? std::sqrt(2.0 * (m - c) * (m - c) / sum) : 0.0;
}

double GehAcceptableShare(const StationCalibration& c, std::string_view group) {
  std::int64_t n = 0, ok = 0;
  for (const StationCalibrationRow& r : c.rows) {
    if (!group.empty() && r.group != group) continue;
    ++n;
    if (r.geh < kGehAcceptable) ++ok;
  }
  return n > 0 ? static_cast<double>(ok) / static_cast<double>(n)
               : std::numeric_limits<double>::quiet_NaN();
}

StationCalibration CalibrateStations(const std::vector<network::CountPointSpec>& points,
                                     const std::vector<const RunSummary*>& runs,
                                     const std::string& scenario, double start_h, double discard_h,
                                     double duration_h) {
  StationCalibration out;
  out.scenario = scenario;
  std::vector<const RunSummary*> with_counts;
  for (const RunSummary* r : runs)
    if (r != nullptr && !r->counts.empty()) with_counts.push_back(r);
  out.runs = static_cast<int>(with_counts.size());
  if (with_counts.empty()) return out;
  for (const network::CountPointSpec& p : points) {
    HourSums total;
    for (const RunSummary* r : with_counts) {
      const SectionCount* c = FindCount(*r, p.name);
      if (c == nullptr) continue;
      const HourSums s = SumHours(*c, start_h, discard_h, duration_h);
      for (std::size_t h = 0; h < 24; ++h) {
        total.sum[0][h] += s.sum[0][h];
        total.sum[1][h] += s.sum[1][h];
        total.n[h] += s.n[h];
      }
    }
    for (std::size_t h = 0; h < 24; ++h) {
      if (total.n[h] == 0) continue;  // a clock hour the runs did not evaluate
      const double n = total.n[h];
      const std::array<double, 3> sim = {total.sum[0][h] / n, total.sum[1][h] / n,
                                         (total.sum[0][h] + total.sum[1][h]) / n};
      const std::array<double, 3> obs = {p.observed_vph[0][h], p.observed_vph[1][h],
                                         p.observed_vph[0][h] + p.observed_vph[1][h]};
      for (std::size_t g = 0; g < 3; ++g) {
        out.rows.push_back(
            {p.station, static_cast<int>(h), kGroups[g], obs[g], sim[g], Geh(sim[g], obs[g])});
      }
    }
  }
  return out;
}

std::string CalibrationStationsCsv(const StationCalibration& c) {
  std::string out = "station,hour,group,observed_vph,simulated_vph,geh\n";
  for (const StationCalibrationRow& r : c.rows) {
    out += fmt::format("{},{},{},{:.3f},{:.3f},{:.3f}\n", r.station, r.hour, r.group,
                       r.observed_vph, r.simulated_vph, r.geh);
  }
  return out;
}

Result<StationCalibration> ParseCalibrationStationsCsv(std::string_view text,
                                                       const std::string& name) {
  auto t = CsvTable::Parse(text, name);
  if (!t.ok()) return t.status();
  if (t->rows() > kMaxCalibrationRows)
    return Status::InvalidInput(fmt::format("{}: more than {} rows", name, kMaxCalibrationRows));
  std::vector<double> station, hour, obs, sim, geh;
  std::vector<std::string> group;
  NOISEVSL_RETURN_IF_ERROR(t->NumberColumn("station", &station, false));
  NOISEVSL_RETURN_IF_ERROR(t->NumberColumn("hour", &hour, false));
  NOISEVSL_RETURN_IF_ERROR(t->StringColumn("group", &group));
  NOISEVSL_RETURN_IF_ERROR(t->NumberColumn("observed_vph", &obs, false));
  NOISEVSL_RETURN_IF_ERROR(t->NumberColumn("simulated_vph", &sim, false));
  NOISEVSL_RETURN_IF_ERROR(t->NumberColumn("geh", &geh, false));
  StationCalibration out;
  for (std::size_t i = 0; i < station.size(); ++i) {
    const bool known = group[i] == "car" || group[i] == "hgv" || group[i] == "all";
    if (!(station[i] >= 1 && station[i] <= 999999999 && hour[i] >= 0 && hour[i] <= 23 &&
          hour[i] == std::floor(hour[i]) && known && obs[i] >= 0 && sim[i] >= 0 && geh[i] >= 0 &&
          std::isfinite(obs[i] + sim[i] + geh[i]))) {
      return Status::InvalidInput(
          fmt::format("{}: row {}: expected a station number, a clock hour 0-23, car/hgv/all and "
                      "non-negative flows and GEH",
                      name, i + 1));
    }
    out.rows.push_back({static_cast<std::int64_t>(station[i]), static_cast<int>(hour[i]), group[i],
                        obs[i], sim[i], geh[i]});
  }
  return out;
}

}  // namespace noisevsl::results
