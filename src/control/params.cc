// The control layer's parameters: the paper's defaults and their validation.
#include "noisevsl/control/params.h"

#include <fmt/format.h>

#include <cmath>
#include <set>

#include "noisevsl/common/text.h"

namespace noisevsl::control {

std::vector<StageSpec> PaperStages() { return {{100, 80}, {90, 80}, {80, 80}, {70, 70}, {60, 60}}; }

std::vector<PeriodSpec> PaperPeriods() {
  return {{"day", 7, 89.54}, {"evening", 19, 88.10}, {"night", 23, 80.01}};
}

std::optional<double> PaperMeanLevelDba(std::string_view name) {
  for (const PeriodSpec& p : PaperPeriods()) {
    if (p.name == name) return p.mean_level_dba;
  }
  return std::nullopt;
}

Problems ValidateStages(std::span<const StageSpec> stages) {
  Problems out;
  if (stages.empty() || stages.size() > static_cast<std::size_t>(kMaxStages)) {
    out.push_back({"stages", fmt::format("expected 1 to {} [[control.stages]] tables, got {}",
                                         kMaxStages, stages.size())});
  }
  auto in_range = [](double kmh) { return kmh >= kMinLimitKmh && kmh <= kMaxLimitKmh; };
  for (std::size_t k = 0; k < stages.size(); ++k) {
    const int element = static_cast<int>(k);
    const double lim[2] = {stages[k].pass_kmh, stages[k].hgv_kmh};
    static constexpr const char* kKeys[2] = {"pass_kmh", "hgv_kmh"};
    for (int j = 0; j < 2; ++j) {
      const std::string key = fmt::format("stages[{}].{}", k, kKeys[j]);
      if (!in_range(lim[j])) {
        out.push_back({key,
                       fmt::format("expected a number in [{}, {}], got {}", kMinLimitKmh,
                                   kMaxLimitKmh, lim[j]),
                       element});
        continue;
      }
      if (k == 0) continue;
      const double prev = j == 0 ? stages[k - 1].pass_kmh : stages[k - 1].hgv_kmh;
      if (in_range(prev) && lim[j] > prev) {
        out.push_back(
            {key,
             fmt::format("must be <= stages[{}].{} ({}), got {} (limits are non-increasing in k)",
                         k - 1, kKeys[j], prev, lim[j]),
             element});
      }
    }
  }
  return out;
}

Problems ValidateTarget(const TargetSpec& t) {
  Problems out;
  if (t.periods.size() < 2) {
    out.push_back(
        {"periods", fmt::format("expected at least 2 [[control.target.periods]] tables, got {}",
                                t.periods.size())});
  }
  auto start_ok = [](double h) { return h >= 0 && h < 24; };
  std::set<std::string> names;
  bool starts_ok = true;
  for (std::size_t i = 0; i < t.periods.size(); ++i) {
    const PeriodSpec& p = t.periods[i];
    const int element = static_cast<int>(i);
    if (!start_ok(p.start_h)) {
      starts_ok = false;
      out.push_back({fmt::format("periods[{}].start_h", i),
                     fmt::format("expected a number in [0, 24), got {}", p.start_h), element});
    }
    if (!p.name.empty() && !names.insert(p.name).second) {
      out.push_back({fmt::format("periods[{}].name", i),
                     fmt::format("duplicate period name {}", QuoteInput(p.name)), element});
    }
    if (i > 0 && start_ok(p.start_h) && start_ok(t.periods[i - 1].start_h) &&
        p.start_h <= t.periods[i - 1].start_h) {
      starts_ok = false;
      out.push_back(
          {fmt::format("periods[{}].start_h", i),
           fmt::format(
               "must be > periods[{}].start_h ({}), got {} (start hours strictly increasing)",
               i - 1, t.periods[i - 1].start_h, p.start_h),
           element});
    }
    if (t.calibrate == TargetCalibration::kConfig && !p.mean_level_dba) {
      out.push_back(
          {fmt::format("periods[{}].mean_level_dba", i),
           "required when control.target.calibrate = \"config\": expected a number in [0, 200]",
           element});
    }
  }
  if (names.find(t.night_period) == names.end() && !t.periods.empty()) {
    out.push_back(
        {"night_period", fmt::format("expected the name of one of control.target.periods, got {}",
                                     QuoteInput(t.night_period))});
  }
  if (starts_ok && t.periods.size() >= 2) {
    for (std::size_t i = 0; i < t.periods.size(); ++i) {
      const double start = t.periods[i].start_h;
      const double end =
          i + 1 < t.periods.size() ? t.periods[i + 1].start_h : t.periods[0].start_h + 24;
      const double length_s = (end - start) * 3600;
      if (2 * t.smooth_half_width_s > length_s) {
        out.push_back(
            {"smooth_half_width_s",
             fmt::format("2 x smooth_half_width_s ({} s) must be <= the length of period {} ({} s)",
                         2 * t.smooth_half_width_s, QuoteInput(t.periods[i].name), length_s)});
      }
    }
  }
  return out;
}

}  // namespace noisevsl::control
