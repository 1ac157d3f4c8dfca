// The time-varying control threshold L_target(t) of the noise-aware VSL controller
// (paper §III-C): per assessment period p a target L̄_p − ΔL (dB(A)), joined by linear
// ramps in symmetric windows of half-width T_smooth (s) around each period boundary.
// The profile is continuous (for T_smooth > 0), piecewise linear and periodic over 24 h.
// Also: calibration of L̄_p from a baseline (S1) indicator series. docs/controller.md §2.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "noisevsl/common/clock.h"
#include "noisevsl/common/status.h"
#include "noisevsl/control/params.h"

namespace noisevsl::control {

class TargetProfile {
 public:
  // L̄_p per period: spec.periods[p].mean_level_dba when given, otherwise
  // period_means_dba[p]. period_means_dba is either empty (every period must then give
  // mean_level_dba) or has one entry per period. Validates: at least one period, start_h
  // in [0, 24) strictly increasing, finite means, delta_l_db finite, T_smooth finite
  // >= 0 and 2·T_smooth <= every period's length, night_period names a period when
  // enforce_core_night. Errors name "control.target.<key>".
  static Result<TargetProfile> Create(const TargetSpec& spec,
                                      const std::vector<double>& period_means_dba);

  // clock_s = seconds since local midnight (any value; taken mod 86400).
  [[nodiscard]] double TargetDba(double clock_s) const;
  // Period containing clock_s (a period includes its start and excludes its end).
  [[nodiscard]] int PeriodIndex(double clock_s) const;
  // Inside the night period and outside its transition windows: [start + T_smooth,
  // end − T_smooth). Always false if the spec disables core night.
  [[nodiscard]] bool InCoreNight(double clock_s) const;

  [[nodiscard]] int num_periods() const { return static_cast<int>(start_s_.size()); }
  [[nodiscard]] double period_target_dba(int p) const { return target_dba_[p]; }
  [[nodiscard]] double period_start_s(int p) const { return start_s_[p]; }
  [[nodiscard]] double smooth_half_width_s() const { return smooth_s_; }
  // Largest |dL/dt| of the profile (dB/s); 0 when T_smooth == 0 or all targets equal.
  [[nodiscard]] double max_slope_db_per_s() const;

 private:
  TargetProfile() = default;
  std::vector<double> start_s_;     // period starts, seconds of day, increasing
  std::vector<double> target_dba_;  // L̄_p − ΔL
  double smooth_s_ = 0;
  int night_ = -1;  // index of the core-night period, or -1
};

// The period of spec.periods containing clock_s: TargetProfile::PeriodIndex without the
// means (a static scenario's periods need no L̄_p). spec.periods non-empty, start_h
// strictly increasing (ValidateTarget).
int PeriodIndex(const TargetSpec& spec, double clock_s);

// How CalibratePeriodMeans averages the samples of one period.
enum class MeanKind {
  kArithmetic,  // mean of the dB values (default; the paper's "mean emission indicator")
  kEnergetic,   // 10 lg(mean 10^(L/10))
};

// L̄_p from a baseline indicator series: samples (clock_s[i], indicator_dba[i]) are
// assigned to periods by PeriodIndex(clock_s[i] mod 86400); -inf samples (empty
// windows) are skipped. Errors: size mismatch, NaN or +inf sample, invalid periods, a
// period with no finite sample. Returns one mean per spec.periods entry.
Result<std::vector<double>> CalibratePeriodMeans(const TargetSpec& spec,
                                                 std::span<const double> clock_s,
                                                 std::span<const double> indicator_dba,
                                                 MeanKind kind = MeanKind::kArithmetic);

}  // namespace noisevsl::control
