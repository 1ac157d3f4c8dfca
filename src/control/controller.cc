// Noise-aware VSL controller (paper §II-D). Rules: docs/controller.md.
#include "noisevsl/control/controller.h"

#include <fmt/format.h>

#include <cassert>
#include <cmath>
#include <limits>
#include <string>

namespace noisevsl::control {
namespace {
constexpr double kNegInf = -std::numeric_limits<double>::infinity();
}  // namespace

std::string_view ReasonName(Reason r) {
  switch (r) {
    case Reason::kHold:
      return "hold";
    case Reason::kPersisting:
      return "persisting";
    case Reason::kStepDown:
      return "step_down";
    case Reason::kStepUp:
      return "step_up";
    case Reason::kCoreNightEnforced:
      return "core_night";
    case Reason::kCoreNightExit:
      return "core_night_exit";
    case Reason::kNoDataHold:
      return "no_data_hold";
    case Reason::kFailsafe:
      return "failsafe";
    case Reason::kRecovered:
      return "recovered";
  }
  return "unknown";
}

Result<Controller> Controller::Create(const ControlSpec& spec,
                                      const acoustics::EmissionModel& model, TargetProfile target,
                                      int initial_stage) {
  NOISEVSL_RETURN_IF_ERROR(ProblemsStatus(ValidateStages(spec.stages), "control."));
  const int n = static_cast<int>(spec.stages.size());
  if (spec.persist_intervals < 1) {
    return Status::InvalidInput(fmt::format(
        "control.persist_intervals: expected an integer >= 1, got {}", spec.persist_intervals));
  }
  if (!std::isfinite(spec.interval_s) || spec.interval_s <= 0) {
    return Status::InvalidInput(
        fmt::format("control.interval_s: expected a finite number > 0, got {}", spec.interval_s));
  }
  if (!std::isfinite(spec.outage.timeout_s) || spec.outage.timeout_s <= 0) {
    return Status::InvalidInput(fmt::format(
        "control.outage.timeout_s: expected a finite number > 0, got {}", spec.outage.timeout_s));
  }
  if (spec.outage.failsafe_stage < 0 || spec.outage.failsafe_stage >= n) {
    return Status::InvalidInput(
        fmt::format("control.outage.failsafe_stage: expected a stage in [0, {}], got {}", n - 1,
                    spec.outage.failsafe_stage));
  }
  if (initial_stage < 0 || initial_stage >= n) {
    return Status::InvalidInput(
        fmt::format("initial stage: expected a stage in [0, {}], got {}", n - 1, initial_stage));
  }
  Controller c(model, std::move(target));
  c.stages_ = spec.stages;
  c.groups_ = spec.groups;
  c.persist_ = spec.persist_intervals;
  c.interval_s_ = spec.interval_s;
  c.timeout_s_ = spec.outage.timeout_s;
  c.failsafe_stage_ = spec.outage.failsafe_stage;
  c.active_ = initial_stage;
  return c;
}

double StageIndicatorDba(const acoustics::EmissionModel& model, const StageSpec& stage,
                         const traffic::LimitGroups& groups, const traffic::TrafficState& state) {
  double energy = 0;
  for (int m = 0; m < acoustics::kCategories; ++m) {
    const double q = state.categories[m].flow_vph;
    // An infinite (or NaN) flow is no silence: it reads as the loudest indicator, so no
    // stage meets the target and the most restrictive one is chosen (issue #11 item 13).
    if (!(q >= 0) || std::isinf(q)) return std::numeric_limits<double>::infinity();
    if (q == 0) continue;  // zero flow: silence
    const double v_kmh = groups[m] == traffic::LimitGroup::kHgv ? stage.hgv_kmh : stage.pass_kmh;
    const double l = model.LineLwA(acoustics::kAllCategories[m], q, v_kmh);
    energy += std::pow(10.0, l / 10.0);
  }
  return energy > 0 ? 10.0 * std::log10(energy) : kNegInf;
}

double Controller::StageIndicatorDba(const traffic::TrafficState& state, int k) const {
  return control::StageIndicatorDba(model_, stages_[k], groups_, state);
}

int Controller::DesiredStage(const std::array<double, kMaxStages>& indicator_dba,
                             double target_dba) const {
  const int n = num_stages();
  for (int k = 0; k < n; ++k) {
    if (indicator_dba[k] <= target_dba) return k;
  }
  return n - 1;
}

Decision Controller::Decide(const traffic::TrafficState& state, double clock_s) {
  std::array<double, kMaxStages> indicator{};
  const int n = num_stages();
  for (int k = 0; k < n; ++k) indicator[k] = StageIndicatorDba(state, k);
  return DecideWithIndicators(std::span<const double>(indicator.data(), n), clock_s);
}

Decision Controller::StartDecision(double clock_s, bool data_ok) const {
  Decision d;
  d.time_s = clock_s;
  d.num_stages = num_stages();
  d.previous_stage = active_;
  d.target_dba = target_.TargetDba(clock_s);
  d.core_night = target_.InCoreNight(clock_s);
  d.data_ok = data_ok;
  return d;
}

Decision Controller::DecideWithIndicators(std::span<const double> indicator_dba, double clock_s) {
  const int n = num_stages();
  assert(static_cast<int>(indicator_dba.size()) == n);
  Decision d = StartDecision(clock_s, /*data_ok=*/true);
  for (int k = 0; k < n; ++k) {  // a short span (a caller bug) reads as "no stage meets"
    d.indicator_dba[k] = k < static_cast<int>(indicator_dba.size())
                             ? indicator_dba[k]
                             : std::numeric_limits<double>::infinity();
  }
  d.desired_stage = DesiredStage(d.indicator_dba, d.target_dba);
  const bool recovered = no_data_intervals_ > 0;
  no_data_intervals_ = 0;

  if (d.core_night) {
    active_ = n - 1;
    count_ = 0;
    direction_ = 0;
    was_core_night_ = true;
    d.reason = Reason::kCoreNightEnforced;
  } else {
    const bool night_exit = was_core_night_;
    was_core_night_ = false;
    const int dir = (d.desired_stage > active_) - (d.desired_stage < active_);
    if (dir == 0) {
      count_ = 0;
      direction_ = 0;
      d.reason = Reason::kHold;
    } else {
      count_ = dir == direction_ ? count_ + 1 : 1;
      direction_ = dir;
      d.reason = Reason::kPersisting;
      if (count_ >= persist_) {
        active_ += dir;
        count_ = 0;
        direction_ = 0;
        d.reason = dir > 0 ? Reason::kStepDown : Reason::kStepUp;
      }
    }
    if (d.reason == Reason::kHold || d.reason == Reason::kPersisting) {
      if (recovered) {
        d.reason = Reason::kRecovered;
      } else if (night_exit) {
        d.reason = Reason::kCoreNightExit;
      }
    }
  }
  d.active_stage = active_;
  d.persistence_count = count_;
  d.direction = direction_;
  d.no_data_intervals = 0;
  d.limits = stages_[active_];
  return d;
}

Decision Controller::DecideNoData(double clock_s) {
  const int n = num_stages();
  Decision d = StartDecision(clock_s, /*data_ok=*/false);
  for (int k = 0; k < n; ++k) d.indicator_dba[k] = std::numeric_limits<double>::quiet_NaN();
  ++no_data_intervals_;
  count_ = 0;
  direction_ = 0;
  if (d.core_night) {
    active_ = n - 1;
    was_core_night_ = true;
    d.reason = Reason::kCoreNightEnforced;
  } else {
    was_core_night_ = false;
    if (no_data_intervals_ * interval_s_ >= timeout_s_) {
      active_ = failsafe_stage_;
      d.reason = Reason::kFailsafe;
    } else {
      d.reason = Reason::kNoDataHold;
    }
  }
  d.desired_stage = active_;
  d.active_stage = active_;
  d.persistence_count = 0;
  d.direction = 0;
  d.no_data_intervals = no_data_intervals_;
  d.limits = stages_[active_];
  return d;
}

}  // namespace noisevsl::control
