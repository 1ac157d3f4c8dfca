// One LimitPolicy per scenario kind (limit_policy.h).
#include "noisevsl/run/limit_policy.h"

#include <utility>
#include <vector>

#include "noisevsl/control/comparators.h"
#include "noisevsl/control/controller.h"

namespace noisevsl::run {

bool AspectChanged(const Aspect& a, const Aspect& b) {
  return a.stage != b.stage || a.limits.pass_kmh != b.limits.pass_kmh ||
         a.limits.hgv_kmh != b.limits.hgv_kmh;
}

namespace {

// The row of the stage table with exactly these limits, or -1. Only at policy creation:
// the limits a comparator or static scenario shows come from its configuration.
int StageRow(const std::vector<control::StageSpec>& stages, const control::StageSpec& s) {
  for (std::size_t k = 0; k < stages.size(); ++k) {
    if (stages[k].pass_kmh == s.pass_kmh && stages[k].hgv_kmh == s.hgv_kmh)
      return static_cast<int>(k);
  }
  return -1;
}

// The noise-aware controller (paper §II-C, control/controller.h).
class ControllerPolicy final : public LimitPolicy {
 public:
  explicit ControllerPolicy(control::Controller c) : controller_(std::move(c)) {}
  [[nodiscard]] Aspect Initial(double /*clock0_s*/) const override {
    const int k = controller_.active_stage();
    return {controller_.stage(k), k};
  }
  PolicyDecision Decide(const traffic::TrafficState& state, double /*time_s*/,
                        double clock_s) override {
    const control::Decision d = controller_.Decide(state, clock_s);
    PolicyDecision out;
    out.aspect = {d.limits, d.active_stage};
    out.desired_stage = d.desired_stage;
    out.persistence_count = d.persistence_count;
    out.indicator_dba = d.indicator_dba;
    out.reason = control::ReasonName(d.reason);
    return out;
  }

 private:
  control::Controller controller_;
};

// Policies that do not use the noise indicator still record it for every stage
// (control_60s.csv), so S1's series calibrates S2 and the report compares them.
class IndicatorRecorder {
 public:
  IndicatorRecorder(const control::ControlSpec& control, const acoustics::EmissionModel& model)
      : control_(&control), model_(&model) {}
  void Fill(const traffic::TrafficState& state, PolicyDecision* d) const {
    for (std::size_t k = 0; k < control_->stages.size(); ++k) {
      d->indicator_dba[k] =
          control::StageIndicatorDba(*model_, control_->stages[k], control_->groups, state);
    }
  }

 private:
  const control::ControlSpec* control_;
  const acoustics::EmissionModel* model_;
};

// A static scenario: one aspect all day.
class StaticPolicy final : public LimitPolicy {
 public:
  StaticPolicy(Aspect aspect, IndicatorRecorder rec) : aspect_(aspect), rec_(rec) {}
  [[nodiscard]] Aspect Initial(double /*clock0_s*/) const override { return aspect_; }
  PolicyDecision Decide(const traffic::TrafficState& state, double /*time_s*/,
                        double /*clock_s*/) override {
    PolicyDecision d;
    rec_.Fill(state, &d);
    d.aspect = aspect_;
    d.desired_stage = aspect_.stage;
    d.reason = "static";
    return d;
  }

 private:
  Aspect aspect_;
  IndicatorRecorder rec_;
};

// A time-of-day schedule (control/comparators.h); each entry's stage row found once.
class SchedulePolicy final : public LimitPolicy {
 public:
  SchedulePolicy(const control::ScheduleSpec& schedule, std::vector<Aspect> entries,
                 IndicatorRecorder rec)
      : schedule_(&schedule), entries_(std::move(entries)), rec_(rec) {}
  [[nodiscard]] Aspect Initial(double clock0_s) const override { return At(clock0_s); }
  PolicyDecision Decide(const traffic::TrafficState& state, double /*time_s*/,
                        double clock_s) override {
    PolicyDecision d;
    rec_.Fill(state, &d);
    d.aspect = At(clock_s);
    d.desired_stage = d.aspect.stage;
    d.reason = "schedule";
    return d;
  }

 private:
  [[nodiscard]] Aspect At(double clock_s) const {
    const int i = control::ScheduleEntryAt(*schedule_, clock_s);
    return i < 0 ? Aspect{} : entries_[static_cast<std::size_t>(i)];
  }
  const control::ScheduleSpec* schedule_;
  std::vector<Aspect> entries_;
  IndicatorRecorder rec_;
};

// The traffic VSL (MARZ-style line control, control/comparators.h); each level's stage
// row found once (index 0: the baseline, i + 1: level i).
class TrafficPolicy final : public LimitPolicy {
 public:
  // spec: the configuration's (it outlives the run result, whose control rows keep the
  // level names as string_views); vsl holds its own copy.
  TrafficPolicy(const control::TrafficVslSpec& spec, control::TrafficVsl vsl,
                std::vector<Aspect> levels, IndicatorRecorder rec)
      : spec_(&spec), vsl_(std::move(vsl)), levels_(std::move(levels)), rec_(rec) {}
  [[nodiscard]] Aspect Initial(double /*clock0_s*/) const override { return levels_.front(); }
  PolicyDecision Decide(const traffic::TrafficState& state, double time_s,
                        double /*clock_s*/) override {
    PolicyDecision d;
    rec_.Fill(state, &d);
    const control::TrafficDecision t = vsl_.Decide(state, time_s);
    const int shown = t.level + 1;  // 0: the baseline
    d.aspect = levels_[static_cast<std::size_t>(shown)];
    d.desired_stage = d.aspect.stage;
    d.reason = t.level < 0
                   ? std::string_view("baseline")
                   : std::string_view(spec_->levels[static_cast<std::size_t>(t.level)].name);
    return d;
  }

 private:
  const control::TrafficVslSpec* spec_;
  control::TrafficVsl vsl_;
  std::vector<Aspect> levels_;
  IndicatorRecorder rec_;
};

}  // namespace

Result<std::unique_ptr<LimitPolicy>> MakeLimitPolicy(
    const config::ScenarioSpec& run, const control::ControlSpec& control,
    const acoustics::EmissionModel& model, const std::optional<control::TargetProfile>& target,
    int lanes) {
  const auto aspect = [&control](const control::StageSpec& s) {
    return Aspect{s, StageRow(control.stages, s)};
  };
  const IndicatorRecorder rec(control, model);
  switch (run.kind) {
    case config::ScenarioKind::kController: {
      if (!target) return Status::Internal("MakeLimitPolicy: a controller without a target");
      auto ctl = control::Controller::Create(control, model, *target, 0);
      if (!ctl.ok()) return ctl.status();
      return std::unique_ptr<LimitPolicy>(new ControllerPolicy(std::move(ctl).value()));
    }
    case config::ScenarioKind::kStatic:
      return std::unique_ptr<LimitPolicy>(new StaticPolicy(aspect(run.limits), rec));
    case config::ScenarioKind::kSchedule: {
      std::vector<Aspect> entries;
      for (const control::ScheduleEntry& e : run.schedule.entries)
        entries.push_back(aspect({e.pass_kmh, e.hgv_kmh}));
      return std::unique_ptr<LimitPolicy>(
          new SchedulePolicy(run.schedule, std::move(entries), rec));
    }
    case config::ScenarioKind::kTraffic: {
      auto vsl = control::TrafficVsl::Create(run.traffic, lanes);
      if (!vsl.ok()) return vsl.status();
      std::vector<Aspect> levels = {aspect(run.traffic.baseline)};
      for (const control::TrafficLevelSpec& l : run.traffic.levels)
        levels.push_back(aspect({l.pass_kmh, l.hgv_kmh}));
      return std::unique_ptr<LimitPolicy>(
          new TrafficPolicy(run.traffic, std::move(vsl).value(), std::move(levels), rec));
    }
  }
  return Status::Internal("MakeLimitPolicy: unknown scenario kind");
}

}  // namespace noisevsl::run
