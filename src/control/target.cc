// Time-varying control threshold L_target(t) and its calibration (paper §III-C).
#include "noisevsl/control/target.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "noisevsl/common/clock.h"

namespace noisevsl::control {
namespace {

double WrapDay(double clock_s) { return SecondOfDay(clock_s); }

// Period structure shared by TargetProfile and CalibratePeriodMeans.
Status ValidatePeriods(const TargetSpec& spec, std::vector<double>* start_s) {
  if (spec.periods.empty()) {
    return Status::InvalidInput("control.target.periods: expected at least one period");
  }
  start_s->clear();
  for (std::size_t p = 0; p < spec.periods.size(); ++p) {
    const double h = spec.periods[p].start_h;
    if (!std::isfinite(h) || h < 0 || h >= 24) {
      return Status::InvalidInput(fmt::format(
          "control.target.periods[{}].start_h: expected a number in [0, 24), got {}", p, h));
    }
    if (p > 0 && h <= spec.periods[p - 1].start_h) {
      return Status::InvalidInput(fmt::format(
          "control.target.periods[{}].start_h: must be > periods[{}].start_h ({}), got {}", p,
          p - 1, spec.periods[p - 1].start_h, h));
    }
    start_s->push_back(h * 3600.0);
  }
  return Status::Ok();
}

// The period of common/clock.h's rule over starts in seconds of the day.
int PeriodOf(const std::vector<double>& start_s, double t) {
  return static_cast<int>(DailyIntervalAt(
      start_s.size(), [&](std::size_t i) { return start_s[i] / 3600.0; }, t));
}

double PeriodLength(const std::vector<double>& start_s, int p) {
  const int n = static_cast<int>(start_s.size());
  if (n == 1) return kSecondsPerDay;
  const double end = p + 1 < n ? start_s[p + 1] : start_s[0] + kSecondsPerDay;
  return end - start_s[p];
}

}  // namespace

Result<TargetProfile> TargetProfile::Create(const TargetSpec& spec,
                                            const std::vector<double>& period_means_dba) {
  TargetProfile tp;
  NOISEVSL_RETURN_IF_ERROR(ValidatePeriods(spec, &tp.start_s_));
  const std::size_t n = spec.periods.size();
  if (!period_means_dba.empty() && period_means_dba.size() != n) {
    return Status::InvalidInput(
        fmt::format("control.target.periods: {} calibrated period means given for {} periods",
                    period_means_dba.size(), n));
  }
  if (!std::isfinite(spec.delta_l_db)) {
    return Status::InvalidInput(fmt::format(
        "control.target.delta_l_db: expected a finite number, got {}", spec.delta_l_db));
  }
  for (std::size_t p = 0; p < n; ++p) {
    double mean = 0;
    if (spec.periods[p].mean_level_dba) {
      mean = *spec.periods[p].mean_level_dba;
    } else if (!period_means_dba.empty()) {
      mean = period_means_dba[p];
    } else {
      return Status::InvalidInput(fmt::format(
          "control.target.periods[{}].mean_level_dba: not given and no calibrated mean for "
          "period \"{}\"",
          p, spec.periods[p].name));
    }
    if (!std::isfinite(mean)) {
      return Status::InvalidInput(fmt::format(
          "control.target.periods[{}].mean_level_dba: expected a finite level, got {}", p, mean));
    }
    tp.target_dba_.push_back(mean - spec.delta_l_db);
  }
  const double ts = spec.smooth_half_width_s;
  if (!std::isfinite(ts) || ts < 0) {
    return Status::InvalidInput(fmt::format(
        "control.target.smooth_half_width_s: expected a finite number >= 0, got {}", ts));
  }
  for (std::size_t p = 0; p < n; ++p) {
    const double len = PeriodLength(tp.start_s_, static_cast<int>(p));
    if (2 * ts > len) {
      return Status::InvalidInput(fmt::format(
          "control.target.smooth_half_width_s: 2*T_smooth ({} s) must not exceed the length of "
          "period \"{}\" ({} s)",
          2 * ts, spec.periods[p].name, len));
    }
  }
  tp.smooth_s_ = ts;
  tp.night_ = -1;
  if (spec.enforce_core_night) {
    for (std::size_t p = 0; p < n; ++p) {
      if (spec.periods[p].name == spec.night_period) tp.night_ = static_cast<int>(p);
    }
    if (tp.night_ < 0) {
      return Status::InvalidInput(fmt::format(
          "control.target.night_period: \"{}\" names no period in control.target.periods",
          spec.night_period));
    }
  }
  return tp;
}

int TargetProfile::PeriodIndex(double clock_s) const {
  return PeriodOf(start_s_, WrapDay(clock_s));
}

int PeriodIndex(const TargetSpec& spec, double clock_s) {
  return static_cast<int>(DailyIntervalAt(
      spec.periods.size(), [&](std::size_t i) { return spec.periods[i].start_h; }, clock_s));
}

double TargetProfile::TargetDba(double clock_s) const {
  const double t = WrapDay(clock_s);
  const int n = num_periods();
  if (smooth_s_ > 0) {
    for (int q = 0; q < n; ++q) {
      // Signed distance from boundary b = start of q to t, wrapped into [-12 h, 12 h).
      double d = t - start_s_[q];
      if (d >= kSecondsPerDay / 2) d -= kSecondsPerDay;
      if (d < -kSecondsPerDay / 2) d += kSecondsPerDay;
      if (d > -smooth_s_ && d < smooth_s_) {
        const double from = target_dba_[(q + n - 1) % n];
        const double to = target_dba_[q];
        return from + (to - from) * (d + smooth_s_) / (2 * smooth_s_);
      }
    }
  }
  return target_dba_[PeriodOf(start_s_, t)];
}

bool TargetProfile::InCoreNight(double clock_s) const {
  if (night_ < 0) return false;
  const double t = WrapDay(clock_s);
  double since = t - start_s_[night_];  // time since the night period started
  if (since < 0) since += kSecondsPerDay;
  const double len = PeriodLength(start_s_, night_);
  return since >= smooth_s_ && since < len - smooth_s_;
}

double TargetProfile::max_slope_db_per_s() const {
  if (smooth_s_ <= 0) return 0.0;
  const int n = num_periods();
  double m = 0;
  for (int q = 0; q < n; ++q) {
    m = std::max(m, std::abs(target_dba_[q] - target_dba_[(q + n - 1) % n]) / (2 * smooth_s_));
  }
  return m;
}

Result<std::vector<double>> CalibratePeriodMeans(const TargetSpec& spec,
                                                 std::span<const double> clock_s,
                                                 std::span<const double> indicator_dba,
                                                 MeanKind kind) {
  std::vector<double> start_s;
  NOISEVSL_RETURN_IF_ERROR(ValidatePeriods(spec, &start_s));
  if (clock_s.size() != indicator_dba.size()) {
    return Status::InvalidInput(fmt::format("calibration: {} sample times but {} indicator values",
                                            clock_s.size(), indicator_dba.size()));
  }
  const std::size_t n = spec.periods.size();
  std::vector<double> sum(n, 0.0);
  std::vector<long> count(n, 0);
  for (std::size_t i = 0; i < clock_s.size(); ++i) {
    const double l = indicator_dba[i];
    if (l == -std::numeric_limits<double>::infinity()) continue;  // empty window: silence
    if (!std::isfinite(l) || !std::isfinite(clock_s[i])) {
      return Status::InvalidInput(fmt::format(
          "calibration: sample {} (clock {} s): expected a finite level or -inf, got {}", i,
          clock_s[i], l));
    }
    const int p = PeriodOf(start_s, WrapDay(clock_s[i]));
    sum[p] += kind == MeanKind::kArithmetic ? l : std::pow(10.0, l / 10.0);
    ++count[p];
  }
  std::vector<double> means(n);
  for (std::size_t p = 0; p < n; ++p) {
    if (count[p] == 0) {
      return Status::InvalidInput(
          fmt::format("calibration: period \"{}\" has no sample with a finite indicator",
                      spec.periods[p].name));
    }
    const double m = sum[p] / static_cast<double>(count[p]);
    means[p] = kind == MeanKind::kArithmetic ? m : 10.0 * std::log10(m);
  }
  return means;
}

}  // namespace noisevsl::control
