// Noise indicators of one receiver series (indicators.h, docs/indicators.md).
#include "noisevsl/acoustics/indicators.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "noisevsl/acoustics/levels.h"
#include "noisevsl/common/clock.h"

namespace noisevsl::acoustics {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
// A clock on the step grid may sit a rounding error below a whole hour.
constexpr double kClockEpsS = 1e-6;

// Day, evening, night of the indicator periods (0, 1, 2) and the 16. BImSchV day/night
// (0, 1) of a whole clock hour, by common/clock.h's rule.
std::size_t DenOfHour(const IndicatorSpec& spec, int hour) {
  const std::array<double, 3> start_h = {static_cast<double>(spec.day_start_h),
                                         static_cast<double>(spec.evening_start_h),
                                         static_cast<double>(spec.night_start_h)};
  return DailyIntervalOfHour(start_h, hour);
}
bool BImSchVDay(int hour) {
  const std::array<double, 2> start_h = {kBImSchVDayStartH, kBImSchVNightStartH};
  return DailyIntervalOfHour(start_h, hour) == 0;
}

double Energy(double level_db) { return level_db == -kInf ? 0.0 : std::pow(10.0, level_db / 10.0); }

// Leq of an accumulator; NaN without samples.
double LeqOrNaN(const EnergyAccumulator& a) { return a.count() > 0 ? a.LeqDb() : kNaN; }

double MaxOrNaN(std::span<const double> levels) {
  if (levels.empty()) return kNaN;
  return *std::max_element(levels.begin(), levels.end());
}

// IR = 100 · (energy of samples above Leq + K) / (energy of all samples).
double IntermittencyPct(std::span<const double> levels, double leq_dba, double k_db) {
  if (levels.empty() || !std::isfinite(leq_dba)) return kNaN;
  const double threshold = leq_dba + k_db;
  double total = 0, events = 0;
  for (double l : levels) {
    const double e = Energy(l);
    total += e;
    if (l > threshold) events += e;
  }
  return total > 0 ? 100.0 * events / total : kNaN;
}

}  // namespace

int SampleHour(double clock_s, double interval_s) {
  const double start_h = std::floor((clock_s - interval_s + kClockEpsS) / 3600.0);
  const long long h = static_cast<long long>(start_h) % 24;
  return static_cast<int>(h < 0 ? h + 24 : h);
}

double ExceededLevel(std::span<double> levels, double percent_exceeded) {
  const std::size_t n = levels.size();
  if (n == 0) return kNaN;
  std::sort(levels.begin(), levels.end());
  const double rank = std::ceil((100.0 - percent_exceeded) / 100.0 * static_cast<double>(n));
  const std::size_t k =
      std::clamp<std::size_t>(static_cast<std::size_t>(std::max(rank, 1.0)), 1, n);
  return levels[k - 1];
}

DayIndicators ComputeIndicators(std::span<const double> clock_s, std::span<const double> lp_dba,
                                double interval_s, const IndicatorSpec& spec) {
  DayIndicators out{};
  std::array<std::vector<double>, 24> by_hour;
  std::array<EnergyAccumulator, 24> hour_acc{};
  EnergyAccumulator all, day, evening, night, lr_day, lr_night;
  std::vector<double> night_levels;
  std::int64_t events = 0;
  double last_above_s = -kInf;
  const std::size_t n = std::min(clock_s.size(), lp_dba.size());
  // Consecutive samples above the threshold are always one event.
  const double separation_s = std::max(spec.event_separation_s, interval_s);
  for (std::size_t i = 0; i < n; ++i) {
    const double l = lp_dba[i];
    const int h = SampleHour(clock_s[i], interval_s);
    by_hour[static_cast<std::size_t>(h)].push_back(l);
    hour_acc[static_cast<std::size_t>(h)].Add(l);
    all.Add(l);
    const std::size_t den = DenOfHour(spec, h);
    const bool is_night = den == 2;
    if (den == 0) {
      day.Add(l);
    } else if (den == 1) {
      evening.Add(l);
    } else {
      night.Add(l);
      night_levels.push_back(l);
    }
    (BImSchVDay(h) ? lr_day : lr_night).Add(l);
    if (l > spec.event_threshold_dba) {
      if (clock_s[i] - last_above_s > separation_s + kClockEpsS && is_night) ++events;
      last_above_s = clock_s[i];
    }
  }
  std::vector<double> every;
  every.reserve(n);
  for (std::size_t h = 0; h < 24; ++h) {
    HourIndicators& hi = out.hour[h];
    std::vector<double>& v = by_hour[h];
    hi.samples = static_cast<std::int64_t>(v.size());
    hi.leq_dba = LeqOrNaN(hour_acc[h]);
    hi.lafmax_dba = MaxOrNaN(v);
    every.insert(every.end(), v.begin(), v.end());
    hi.la10_dba = ExceededLevel(v, 10);
    hi.la50_dba = ExceededLevel(v, 50);
    hi.la90_dba = ExceededLevel(v, 90);
  }
  out.leq_24h_dba = LeqOrNaN(all);
  out.lday_dba = LeqOrNaN(day);
  out.levening_dba = LeqOrNaN(evening);
  out.lnight_dba = LeqOrNaN(night);
  const int ld_h = (spec.evening_start_h - spec.day_start_h + 24) % 24;
  const int le_h = (spec.night_start_h - spec.evening_start_h + 24) % 24;
  const int ln_h = 24 - ld_h - le_h;
  if (day.count() > 0 && evening.count() > 0 && night.count() > 0) {
    const double e = ld_h * Energy(out.lday_dba) + le_h * Energy(out.levening_dba + 5.0) +
                     ln_h * Energy(out.lnight_dba + 10.0);
    out.lden_dba = e > 0 ? 10.0 * std::log10(e / 24.0) : -kInf;
  } else {
    out.lden_dba = kNaN;
  }
  out.lr_day_dba = LeqOrNaN(lr_day);
  out.lr_night_dba = LeqOrNaN(lr_night);
  out.lafmax_dba = MaxOrNaN(every);
  out.la10_dba = ExceededLevel(every, 10);
  out.la50_dba = ExceededLevel(every, 50);
  out.la90_dba = ExceededLevel(every, 90);
  out.night_events = events;
  out.ir_pct = IntermittencyPct(lp_dba.first(n), out.leq_24h_dba, spec.ir_k_db);
  out.ir_night_pct = IntermittencyPct(night_levels, out.lnight_dba, spec.ir_k_db);
  return out;
}

}  // namespace noisevsl::acoustics
