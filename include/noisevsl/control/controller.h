// The noise-aware VSL controller (paper §II-D, Tables I–II): every control interval it
// evaluates the line-source emission indicator L'W,eq,line (paper Eq. 2–3, dB(A) re
// 1 pW per metre) of every stage with the observed flows and the stage-implied speeds,
// picks the least restrictive stage meeting L_target(t), and moves one stage toward it
// after N_persist consecutive intervals in the same direction. Core night enforces the
// last stage; detector outages hold, then fall back to a failsafe stage. Every rule
// and every choice the paper leaves open: docs/controller.md §3–§5. Depends only on
// estimated traffic state (no SUMO).
#pragma once

#include <array>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

#include "noisevsl/acoustics/cnossos.h"
#include "noisevsl/common/status.h"
#include "noisevsl/control/params.h"
#include "noisevsl/control/target.h"
#include "noisevsl/traffic/estimator.h"

namespace noisevsl::control {

enum class Reason {
  kHold,               // desired == active
  kPersisting,         // desired != active, persistence counter below N_persist
  kStepDown,           // moved one stage more restrictive (k + 1)
  kStepUp,             // moved one stage less restrictive (k − 1)
  kCoreNightEnforced,  // core night: last stage enforced
  kCoreNightExit,      // first interval after core night (normal rules, no move)
  kNoDataHold,         // no data, outage shorter than the timeout: stage held
  kFailsafe,           // no data for >= timeout: failsafe stage
  kRecovered,          // first interval with data after an outage (normal rules, no move)
};
// "hold", "persisting", "step_down", "step_up", "core_night", "core_night_exit",
// "no_data_hold", "failsafe", "recovered".
std::string_view ReasonName(Reason r);

struct Decision {
  double time_s = 0;  // clock time of the decision (s since local midnight of day 1)
  int num_stages = 0;
  // L'W,eq,line per stage (dB(A)); -inf when no vehicle was observed; NaN without data.
  std::array<double, kMaxStages> indicator_dba{};
  double target_dba = 0;
  int desired_stage = 0, active_stage = 0, previous_stage = 0;
  int persistence_count = 0;  // after this decision
  int direction = 0;          // sign of the counted change: +1 more restrictive, −1 less, 0
  bool data_ok = true;
  bool core_night = false;
  int no_data_intervals = 0;  // consecutive intervals without data, including this one
  Reason reason = Reason::kHold;
  StageSpec limits;  // of the active stage
};

class Controller {
 public:
  // Validates spec.stages (ValidateStages, control/params.h), persist_intervals >= 1,
  // interval_s > 0, outage.timeout_s > 0, outage.failsafe_stage and initial_stage in [0, N−1].
  static Result<Controller> Create(const ControlSpec& spec, const acoustics::EmissionModel& model,
                                   TargetProfile target, int initial_stage = 0);

  // One control interval with data. Flows that are not finite and > 0 count as zero.
  Decision Decide(const traffic::TrafficState& state, double clock_s);
  // The same rules on precomputed per-stage indicators (e.g. replayed from a decision
  // log); indicator_dba.size() must equal num_stages() (asserted).
  Decision DecideWithIndicators(std::span<const double> indicator_dba, double clock_s);
  // One control interval without data (detector outage).
  Decision DecideNoData(double clock_s);

  // L'W,eq,line (dB(A)) at stage k for the given state (control::StageIndicatorDba).
  [[nodiscard]] double StageIndicatorDba(const traffic::TrafficState& state, int k) const;
  // Least restrictive stage whose indicator <= target_dba, else N−1 (paper Eq. 4).
  [[nodiscard]] int DesiredStage(const std::array<double, kMaxStages>& indicator_dba,
                                 double target_dba) const;

  [[nodiscard]] int active_stage() const { return active_; }
  [[nodiscard]] int num_stages() const { return static_cast<int>(stages_.size()); }
  [[nodiscard]] const StageSpec& stage(int k) const { return stages_[k]; }
  [[nodiscard]] const TargetProfile& target() const { return target_; }

 private:
  // The fields every decision shares: time, stages, previous stage, target, core night.
  Decision StartDecision(double clock_s, bool data_ok) const;
  Controller(const acoustics::EmissionModel& model, TargetProfile target)
      : model_(model), target_(std::move(target)) {}

  acoustics::EmissionModel model_;
  TargetProfile target_;
  std::vector<StageSpec> stages_;
  traffic::LimitGroups groups_{};
  int persist_ = 5;
  double interval_s_ = 60;
  double timeout_s_ = 600;
  int failsafe_stage_ = 0;
  int active_ = 0;
  int count_ = 0;
  int direction_ = 0;
  int no_data_intervals_ = 0;
  bool was_core_night_ = false;
};

// L'W,eq,line (dB(A), paper Eq. 2–3) of `stage` for the estimated flows: each category at
// the limit of its group. -inf if every flow is zero (silence); +inf if a flow is not a
// finite number >= 0 (no stage meets a target). What the controller compares with the
// target, and what a static scenario logs per stage (no Controller, no target needed).
double StageIndicatorDba(const acoustics::EmissionModel& model, const StageSpec& stage,
                         const traffic::LimitGroups& groups, const traffic::TrafficState& state);

}  // namespace noisevsl::control
