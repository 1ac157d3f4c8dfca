// Comparators: the schedule and the traffic-oriented VSL (comparators.h).
#include "noisevsl/control/comparators.h"

#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <span>
#include <tuple>

#include "noisevsl/common/clock.h"
#include "noisevsl/common/text.h"
#include "noisevsl/traffic/cross_section.h"

namespace noisevsl::control {

namespace {

bool LimitOk(double v) { return v >= kMinLimitKmh && v <= kMaxLimitKmh; }

std::string LimitRange() { return fmt::format("[{}, {}]", kMinLimitKmh, kMaxLimitKmh); }

}  // namespace

int ScheduleEntryAt(const ScheduleSpec& schedule, double clock_s) {
  if (schedule.entries.empty()) return -1;
  std::array<double, 24> start_h{};  // ValidateSchedule: at most 24 entries
  const std::size_t n = std::min(schedule.entries.size(), start_h.size());
  for (std::size_t i = 0; i < n; ++i) start_h[i] = schedule.entries[i].start_h;
  return static_cast<int>(DailyIntervalAt(std::span(start_h.data(), n), clock_s));
}

StageSpec ScheduleLimitsAt(const ScheduleSpec& schedule, double clock_s) {
  const int i = ScheduleEntryAt(schedule, clock_s);
  if (i < 0) return {};
  const ScheduleEntry& e = schedule.entries[static_cast<std::size_t>(i)];
  return {e.pass_kmh, e.hgv_kmh};
}

Problems ValidateSchedule(const ScheduleSpec& schedule) {
  Problems out;
  if (schedule.entries.empty() || schedule.entries.size() > 24) {
    out.push_back({"schedule", fmt::format("expected 1 to 24 [[...schedule]] entries, got {}",
                                           schedule.entries.size())});
    return out;
  }
  for (std::size_t i = 0; i < schedule.entries.size(); ++i) {
    const ScheduleEntry& e = schedule.entries[i];
    const int el = static_cast<int>(i);
    const std::string p = fmt::format("schedule[{}].", i);
    if (!(e.start_h >= 0 && e.start_h < 24)) {
      out.push_back(
          {p + "start_h", fmt::format("expected a number in [0, 24), got {}", e.start_h), el});
    } else if (i > 0 && !(e.start_h > schedule.entries[i - 1].start_h)) {
      out.push_back({p + "start_h",
                     fmt::format("must be greater than schedule[{}].start_h ({}), got {}", i - 1,
                                 schedule.entries[i - 1].start_h, e.start_h),
                     el});
    }
    if (!LimitOk(e.pass_kmh)) {
      out.push_back({p + "pass_kmh",
                     fmt::format("expected a number in {}, got {}", LimitRange(), e.pass_kmh), el});
    }
    if (!LimitOk(e.hgv_kmh)) {
      out.push_back({p + "hgv_kmh",
                     fmt::format("expected a number in {}, got {}", LimitRange(), e.hgv_kmh), el});
    }
  }
  return out;
}

Problems ValidateTrafficVsl(const TrafficVslSpec& spec) {
  Problems out;
  if (!LimitOk(spec.baseline.pass_kmh)) {
    out.push_back({"baseline.pass_kmh", fmt::format("expected a number in {}, got {}", LimitRange(),
                                                    spec.baseline.pass_kmh)});
  }
  if (!LimitOk(spec.baseline.hgv_kmh)) {
    out.push_back({"baseline.hgv_kmh", fmt::format("expected a number in {}, got {}", LimitRange(),
                                                   spec.baseline.hgv_kmh)});
  }
  if (spec.min_vehicles < 1) {
    out.push_back(
        {"min_vehicles", fmt::format("expected an integer >= 1, got {}", spec.min_vehicles)});
  }
  if (spec.levels.empty() || spec.levels.size() > static_cast<std::size_t>(kMaxStages)) {
    out.push_back({"levels", fmt::format("expected 1 to {} [[...levels]] tables, got {}",
                                         kMaxStages, spec.levels.size())});
    return out;
  }
  std::set<std::string> names;
  StageSpec prev = spec.baseline;
  std::string prev_name = "baseline";
  for (std::size_t i = 0; i < spec.levels.size(); ++i) {
    const TrafficLevelSpec& l = spec.levels[i];
    const int el = static_cast<int>(i);
    const std::string p = fmt::format("levels[{}].", i);
    if (l.name.empty()) {
      out.push_back({p + "name", "expected a non-empty name", el});
    } else if (!names.insert(l.name).second) {
      out.push_back({p + "name", fmt::format("duplicate level name {}", QuoteInput(l.name)), el});
    }
    for (const auto& [key, v, bound] : {std::tuple{"pass_kmh", l.pass_kmh, prev.pass_kmh},
                                        std::tuple{"hgv_kmh", l.hgv_kmh, prev.hgv_kmh}}) {
      if (!LimitOk(v)) {
        out.push_back(
            {p + key, fmt::format("expected a number in {}, got {}", LimitRange(), v), el});
      } else if (LimitOk(bound) && v > bound) {
        out.push_back({p + key,
                       fmt::format("must be <= the {} limit ({}): levels run from least to most "
                                   "restrictive, got {}",
                                   prev_name, bound, v),
                       el});
      }
    }
    prev = {l.pass_kmh, l.hgv_kmh};
    prev_name = fmt::format("levels[{}]", i);
    struct Pair {
      const char* on_key;
      const char* off_key;
      double on, off;
      bool low_is_on;  // speed: on when v <= on
    };
    const Pair pairs[] = {
        {"on_flow_vph_lane", "off_flow_vph_lane", l.on_flow_vph_lane, l.off_flow_vph_lane, false},
        {"on_density_veh_km_lane", "off_density_veh_km_lane", l.on_density_veh_km_lane,
         l.off_density_veh_km_lane, false},
        {"on_speed_kmh", "off_speed_kmh", l.on_speed_kmh, l.off_speed_kmh, true},
    };
    bool any_on = false;
    for (const Pair& pr : pairs) {
      if (!(pr.on >= 0) || !std::isfinite(pr.on)) {
        out.push_back({p + pr.on_key, fmt::format("expected a number >= 0, got {}", pr.on), el});
        continue;
      }
      if (!(pr.off >= 0) || !std::isfinite(pr.off)) {
        out.push_back({p + pr.off_key, fmt::format("expected a number >= 0, got {}", pr.off), el});
        continue;
      }
      if (pr.on == 0) {
        if (pr.off != 0) {
          out.push_back({p + pr.off_key,
                         fmt::format("given without {} (0 = criterion unused)", pr.on_key), el});
        }
        continue;
      }
      any_on = true;
      if (pr.off == 0) {
        out.push_back({p + pr.off_key,
                       fmt::format("required with {} (the switch-off threshold)", pr.on_key), el});
      } else if (pr.low_is_on ? pr.off < pr.on : pr.off > pr.on) {
        out.push_back({p + pr.off_key,
                       fmt::format("must be {} {} ({}) for hysteresis, got {}",
                                   pr.low_is_on ? ">=" : "<=", pr.on_key, pr.on, pr.off),
                       el});
      }
    }
    if (!any_on) {
      out.push_back({p + "on_flow_vph_lane",
                     "expected at least one switch-on criterion (on_flow_vph_lane, "
                     "on_density_veh_km_lane, on_speed_kmh)",
                     el});
    }
    if (!(l.min_on_s >= 0) || !(l.min_on_s <= 86400)) {
      out.push_back(
          {p + "min_on_s", fmt::format("expected a number in [0, 86400], got {}", l.min_on_s), el});
    }
  }
  return out;
}

Result<TrafficVsl> TrafficVsl::Create(const TrafficVslSpec& spec, int lanes) {
  NOISEVSL_RETURN_IF_ERROR(ProblemsStatus(ValidateTrafficVsl(spec), "traffic."));
  if (lanes <= 0) return Status::InvalidInput(fmt::format("lanes must be > 0, got {}", lanes));
  return TrafficVsl(spec, lanes);
}

TrafficDecision TrafficVsl::Decide(const traffic::TrafficState& state, double time_s) {
  const traffic::CrossSection x = traffic::AggregateCrossSection(state);
  TrafficDecision d;
  const double lanes = static_cast<double>(lanes_);
  d.flow_vph_lane = x.flow_vph / lanes;
  d.density_veh_km_lane = x.density_veh_km / lanes;
  d.speed_kmh = x.speed_kmh;
  const bool speed_known = x.count >= spec_.min_vehicles;
  for (std::size_t i = 0; i < spec_.levels.size(); ++i) {
    const TrafficLevelSpec& l = spec_.levels[i];
    const bool on_q = l.on_flow_vph_lane > 0 && d.flow_vph_lane >= l.on_flow_vph_lane;
    const bool on_k = l.on_density_veh_km_lane > 0 && speed_known &&
                      d.density_veh_km_lane >= l.on_density_veh_km_lane;
    const bool on_v = l.on_speed_kmh > 0 && speed_known && d.speed_kmh <= l.on_speed_kmh;
    // Off side: every criterion in use is clear; an unknown speed (empty window) is clear.
    const bool off_q = l.on_flow_vph_lane == 0 || d.flow_vph_lane < l.off_flow_vph_lane;
    const bool off_k = l.on_density_veh_km_lane == 0 || !speed_known ||
                       d.density_veh_km_lane < l.off_density_veh_km_lane;
    const bool off_v = l.on_speed_kmh == 0 || !speed_known || d.speed_kmh > l.off_speed_kmh;
    double& since = on_since_s_[i];
    if (since < 0) {
      if (on_q || on_k || on_v) since = time_s;
    } else if (off_q && off_k && off_v && time_s - since >= l.min_on_s - 1e-9) {
      since = -1;
    }
  }
  d.limits = spec_.baseline;
  for (std::size_t i = spec_.levels.size(); i-- > 0;) {
    if (on_since_s_[i] >= 0) {
      d.level = static_cast<int>(i);
      d.limits = {spec_.levels[i].pass_kmh, spec_.levels[i].hgv_kmh};
      break;
    }
  }
  return d;
}

}  // namespace noisevsl::control
