// Tests of the noise-aware VSL controller: stage indicator, stage selection,
// persistence, core night, outages, validation; plus properties over random days.
#include "noisevsl/control/controller.h"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "testing/fixtures.h"

namespace noisevsl::control {
namespace {

using acoustics::Category;
constexpr double kH = 3600.0;
constexpr double kNoon = 12 * kH;  // day period, far from ramps: target 88.04

std::vector<StageSpec> TableII() { return {{100, 80}, {90, 80}, {80, 80}, {70, 70}, {60, 60}}; }

ControlSpec PaperControl() {
  ControlSpec c;
  c.stages = TableII();
  c.target.periods = {{"day", 7, 89.54}, {"evening", 19, 88.10}, {"night", 23, 80.01}};
  return c;  // window 60 s, interval 60 s, N_persist 5, outage 600 s → stage 2
}

const acoustics::EmissionModel& Model() {
  static const acoustics::EmissionModel m = [] {
    auto r = acoustics::EmissionModel::Create(acoustics::CoefficientSet::k2015, {});
    if (!r.ok()) ADD_FAILURE() << r.status().ToString();
    return std::move(r).value();
  }();
  return m;
}

Controller MakeController(const ControlSpec& c, int initial = 0) {
  auto t = TargetProfile::Create(c.target, {});
  EXPECT_TRUE(t.ok()) << t.status().ToString();
  auto r = Controller::Create(c, Model(), std::move(t).value(), initial);
  EXPECT_TRUE(r.ok()) << r.status().ToString();
  return std::move(r).value();
}

// Indicators that make `desired` the desired stage against target `target`.
std::vector<double> Want(int desired, double target, int n = 5) {
  std::vector<double> ind(n);
  for (int k = 0; k < n; ++k) ind[k] = k < desired ? target + 1.0 : target - 1.0;
  return ind;
}

// --- stage table and creation ----------------------------------------------------------
// The one stage-table check (control/params.h), used by config and Controller::Create.
std::string StageErrors(const std::vector<StageSpec>& stages) {
  const Status s = ProblemsStatus(ValidateStages(stages), "control.");
  return s.ok() ? std::string("OK") : s.message();
}

TEST(ValidateStages, AcceptsTableIIAndNamesEveryError) {
  EXPECT_EQ(StageErrors(TableII()), "OK");
  EXPECT_EQ(StageErrors(PaperStages()), "OK");
  EXPECT_EQ(StageErrors({}), "control.stages: expected 1 to 16 [[control.stages]] tables, got 0");
  const std::string m = StageErrors({{100, 80}, {90, 90}, {0, 70}, {95, 60}});
  EXPECT_NE(m.find("control.stages[1].hgv_kmh: must be <= stages[0].hgv_kmh (80), got 90"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("control.stages[2].pass_kmh: expected a number in [5, 200], got 0"),
            std::string::npos)
      << m;
  // A limit out of range is not compared with its neighbours (95 after the invalid 0).
  EXPECT_EQ(m.find("stages[3].pass_kmh"), std::string::npos) << m;
  const Problems p = ValidateStages(std::vector<StageSpec>{{100, 80}, {90, 90}});
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].key, "stages[1].hgv_kmh");
  EXPECT_EQ(p[0].element, 1);
  std::vector<StageSpec> many(kMaxStages + 1, {80, 80});
  EXPECT_NE(StageErrors(many).find("expected 1 to 16"), std::string::npos);
  EXPECT_EQ(StageErrors(std::vector<StageSpec>(kMaxStages, {80, 80})), "OK");
}

TEST(Controller, CreateValidates) {
  auto t = TargetProfile::Create(PaperControl().target, {});
  ASSERT_TRUE(t.ok());
  auto err = [&](ControlSpec c, int initial = 0) {
    auto r = Controller::Create(c, Model(), t.value(), initial);
    return r.ok() ? std::string("OK") : r.status().message();
  };
  ControlSpec c = PaperControl();
  EXPECT_EQ(err(c), "OK");
  EXPECT_NE(err(c, 5).find("initial stage"), std::string::npos);
  c.outage.failsafe_stage = 5;
  EXPECT_NE(err(c).find("control.outage.failsafe_stage"), std::string::npos);
  c = PaperControl();
  c.persist_intervals = 0;
  EXPECT_NE(err(c).find("control.persist_intervals"), std::string::npos);
  c = PaperControl();
  c.outage.timeout_s = 0;
  EXPECT_NE(err(c).find("control.outage.timeout_s"), std::string::npos);
  c = PaperControl();
  c.stages[2].pass_kmh = 95;
  EXPECT_NE(err(c).find("control.stages[2].pass_kmh"), std::string::npos);
}

// --- indicator and stage selection -------------------------------------------------------
traffic::TrafficState State(double cars, double medium, double heavy, double moto = 0) {
  traffic::TrafficState s;
  s.categories[0].flow_vph = cars;
  s.categories[1].flow_vph = medium;
  s.categories[2].flow_vph = heavy;
  s.categories[4].flow_vph = moto;
  return s;
}

TEST(Controller, StageIndicatorUsesGroupLimitsAndEnergeticSum) {
  Controller c = MakeController(PaperControl());
  const auto s = State(3000, 150, 400, 30);
  const auto& m = Model();
  for (int k = 0; k < 5; ++k) {
    const double vp = TableII()[k].pass_kmh, vh = TableII()[k].hgv_kmh;
    const double e = std::pow(10, m.LineLwA(Category::k1, 3000, vp) / 10) +
                     std::pow(10, m.LineLwA(Category::k2, 150, vh) / 10) +
                     std::pow(10, m.LineLwA(Category::k3, 400, vh) / 10) +
                     std::pow(10, m.LineLwA(Category::k4b, 30, vp) / 10);
    EXPECT_THAT(c.StageIndicatorDba(s, k), test::DbNear(10 * std::log10(e), 1e-9)) << k;
  }
  // Stages 1 and 2 differ only in the car limit; with cars only they must differ, with
  // HGVs only they must be equal.
  EXPECT_LT(c.StageIndicatorDba(State(3000, 0, 0), 2), c.StageIndicatorDba(State(3000, 0, 0), 1));
  EXPECT_DOUBLE_EQ(c.StageIndicatorDba(State(0, 100, 300), 2),
                   c.StageIndicatorDba(State(0, 100, 300), 0));
  // Groups are configurable: put category 3 on the car limit.
  ControlSpec spec = PaperControl();
  spec.groups[2] = traffic::LimitGroup::kPassenger;
  Controller c2 = MakeController(spec);
  EXPECT_THAT(c2.StageIndicatorDba(State(0, 0, 400), 0),
              test::DbNear(m.LineLwA(Category::k3, 400, 100), 1e-9));
}

TEST(Controller, EmptyRoadIsSilentAndDesiresStageZero) {
  Controller c = MakeController(PaperControl(), 3);
  const auto empty = State(0, 0, 0);
  EXPECT_EQ(c.StageIndicatorDba(empty, 0), -std::numeric_limits<double>::infinity());
  Decision d = c.Decide(empty, kNoon);
  EXPECT_EQ(d.desired_stage, 0);
  EXPECT_EQ(d.reason, Reason::kPersisting);
}

// A flow that is not a number >= 0 (infinite: 10^6 vehicles in 1e-300 s; NaN; negative)
// is no silence: the indicator is +inf and the controller desires the most restrictive
// stage, never stage 0 (was: -inf, the least restrictive; issue #11 item 13).
TEST(Controller, NonFiniteOrNegativeFlowDesiresTheMostRestrictiveStage) {
  Controller c = MakeController(PaperControl(), 3);
  const double inf = std::numeric_limits<double>::infinity();
  for (const auto& bad : {State(inf, 0, 0), State(std::numeric_limits<double>::quiet_NaN(), 0, 0),
                          State(3000, -5, 0), State(0, 0, inf)}) {
    EXPECT_EQ(c.StageIndicatorDba(bad, 0), inf);
    const Decision d = c.Decide(bad, kNoon);
    EXPECT_EQ(d.desired_stage, c.num_stages() - 1);
  }
}

TEST(Controller, DesiredStageIsLeastRestrictiveMeetingTarget) {
  Controller c = MakeController(PaperControl());
  std::array<double, kMaxStages> ind{};
  ind = {90, 89, 88, 87, 86};
  EXPECT_EQ(c.DesiredStage(ind, 95), 0);
  EXPECT_EQ(c.DesiredStage(ind, 88), 2);  // equality satisfies the constraint
  EXPECT_EQ(c.DesiredStage(ind, 87.5), 3);
  EXPECT_EQ(c.DesiredStage(ind, 80), 4);  // none satisfies: most restrictive
  ind = {90, 85, 91, 84, 83};             // not monotone: still the minimum k
  EXPECT_EQ(c.DesiredStage(ind, 86), 1);
}

TEST(Controller, DecideWithRealFlowsPicksConsistentStage) {
  Controller c = MakeController(PaperControl());
  const auto s = State(4000, 200, 500);
  Decision d = c.Decide(s, kNoon);
  EXPECT_EQ(d.num_stages, 5);
  EXPECT_DOUBLE_EQ(d.target_dba, 88.04);
  EXPECT_TRUE(d.data_ok);
  for (int k = 0; k < 5; ++k) EXPECT_DOUBLE_EQ(d.indicator_dba[k], c.StageIndicatorDba(s, k));
  EXPECT_EQ(d.desired_stage, c.DesiredStage(d.indicator_dba, d.target_dba));
  for (int k = 0; k < d.desired_stage; ++k) EXPECT_GT(d.indicator_dba[k], d.target_dba);
  if (d.desired_stage < 4) {
    EXPECT_LE(d.indicator_dba[d.desired_stage], d.target_dba);
  }
}

// --- persistence --------------------------------------------------------------------------
TEST(Persistence, FiveConsistentIntervalsThenOneStage) {
  Controller c = MakeController(PaperControl());
  const double T = 88.04;
  double t = kNoon;
  for (int i = 1; i <= 4; ++i, t += 60) {
    Decision d = c.DecideWithIndicators(Want(3, T), t);
    EXPECT_EQ(d.active_stage, 0);
    EXPECT_EQ(d.desired_stage, 3);
    EXPECT_EQ(d.persistence_count, i);
    EXPECT_EQ(d.direction, 1);
    EXPECT_EQ(d.reason, Reason::kPersisting);
  }
  Decision d = c.DecideWithIndicators(Want(3, T), t);
  t += 60;
  EXPECT_EQ(d.previous_stage, 0);
  EXPECT_EQ(d.active_stage, 1);  // one stage, not three
  EXPECT_EQ(d.reason, Reason::kStepDown);
  EXPECT_EQ(d.persistence_count, 0);
  EXPECT_DOUBLE_EQ(d.limits.pass_kmh, 90);
  // After a move the count restarts: four more intervals hold, the fifth moves.
  for (int i = 1; i <= 4; ++i, t += 60)
    EXPECT_EQ(c.DecideWithIndicators(Want(3, T), t).active_stage, 1);
  EXPECT_EQ(c.DecideWithIndicators(Want(3, T), t).active_stage, 2);
}

TEST(Persistence, MagnitudeMayChangeOnlyDirectionCounts) {
  Controller c = MakeController(PaperControl(), 1);
  const double T = 88.04;
  const int desired[] = {3, 2, 4, 2, 3};
  for (int i = 0; i < 5; ++i) {
    Decision d = c.DecideWithIndicators(Want(desired[i], T), kNoon + 60 * i);
    EXPECT_EQ(d.active_stage, i < 4 ? 1 : 2) << i;
  }
}

TEST(Persistence, DesiredEqualsActiveResetsToZero) {
  Controller c = MakeController(PaperControl(), 2);
  const double T = 88.04;
  double t = kNoon;
  for (int i = 0; i < 4; ++i, t += 60) c.DecideWithIndicators(Want(4, T), t);
  Decision d = c.DecideWithIndicators(Want(2, T), t);
  t += 60;
  EXPECT_EQ(d.reason, Reason::kHold);
  EXPECT_EQ(d.persistence_count, 0);
  EXPECT_EQ(d.direction, 0);
  for (int i = 1; i <= 4; ++i, t += 60) {
    EXPECT_EQ(c.DecideWithIndicators(Want(4, T), t).persistence_count, i);
  }
  EXPECT_EQ(c.active_stage(), 2);
  EXPECT_EQ(c.DecideWithIndicators(Want(4, T), t).active_stage, 3);
}

TEST(Persistence, DirectionFlipRestartsAtOne) {
  Controller c = MakeController(PaperControl(), 2);
  const double T = 88.04;
  double t = kNoon;
  for (int i = 0; i < 4; ++i, t += 60) c.DecideWithIndicators(Want(4, T), t);
  Decision d = c.DecideWithIndicators(Want(0, T), t);
  t += 60;
  EXPECT_EQ(d.persistence_count, 1);  // the flipped interval counts for the new direction
  EXPECT_EQ(d.direction, -1);
  EXPECT_EQ(d.active_stage, 2);
  for (int i = 2; i <= 4; ++i, t += 60)
    EXPECT_EQ(c.DecideWithIndicators(Want(0, T), t).persistence_count, i);
  d = c.DecideWithIndicators(Want(1, T), t);
  EXPECT_EQ(d.active_stage, 1);
  EXPECT_EQ(d.reason, Reason::kStepUp);
}

TEST(Persistence, NPersistOneMovesEveryInterval) {
  ControlSpec spec = PaperControl();
  spec.persist_intervals = 1;
  Controller c = MakeController(spec);
  for (int i = 1; i <= 4; ++i)
    EXPECT_EQ(c.DecideWithIndicators(Want(4, 88.04), kNoon + 60 * i).active_stage, i);
  EXPECT_EQ(c.DecideWithIndicators(Want(4, 88.04), kNoon + 300).reason, Reason::kHold);
}

// --- core night ----------------------------------------------------------------------------
TEST(CoreNight, EntryJumpsToLastStageAndExitResumesPersistence) {
  Controller c = MakeController(PaperControl(), 1);
  double t = 24 * kH - 180;  // 23:57 on day 1: night ramp, not core
  const double low = -100;   // indicators far below any target: desired 0
  const std::vector<double> quiet(5, low);
  Decision d = c.DecideWithIndicators(Want(3, c.target().TargetDba(t)), t);
  EXPECT_FALSE(d.core_night);
  EXPECT_EQ(d.persistence_count, 1);
  t += 180;  // 00:00 day 2 (clock keeps counting: 86400)
  d = c.DecideWithIndicators(quiet, t);
  EXPECT_TRUE(d.core_night);
  EXPECT_EQ(d.previous_stage, 1);
  EXPECT_EQ(d.active_stage, 4);
  EXPECT_EQ(d.desired_stage, 0);  // still reported for explanation
  EXPECT_EQ(d.reason, Reason::kCoreNightEnforced);
  EXPECT_EQ(d.persistence_count, 0);
  for (t += 60; t < 24 * kH + 6 * kH; t += 60) {
    d = c.DecideWithIndicators(quiet, t);
    ASSERT_EQ(d.active_stage, 4);
    ASSERT_EQ(d.reason, Reason::kCoreNightEnforced);
  }
  // 06:00: first interval after core night: normal rules from stage 4, counter 1.
  d = c.DecideWithIndicators(quiet, t);
  EXPECT_FALSE(d.core_night);
  EXPECT_EQ(d.reason, Reason::kCoreNightExit);
  EXPECT_EQ(d.active_stage, 4);
  EXPECT_EQ(d.persistence_count, 1);
  for (int i = 2; i <= 4; ++i)
    EXPECT_EQ(c.DecideWithIndicators(quiet, t += 60).reason, Reason::kPersisting);
  d = c.DecideWithIndicators(quiet, t += 60);
  EXPECT_EQ(d.active_stage, 3);
  EXPECT_EQ(d.reason, Reason::kStepUp);
}

TEST(CoreNight, NotEnforcedWhenDisabled) {
  ControlSpec spec = PaperControl();
  spec.target.enforce_core_night = false;
  Controller c = MakeController(spec, 1);
  Decision d = c.DecideWithIndicators(std::vector<double>(5, -100), 3 * kH);
  EXPECT_FALSE(d.core_night);
  EXPECT_EQ(d.active_stage, 1);
}

// --- outage ----------------------------------------------------------------------------------
TEST(Outage, HoldThenFailsafeThenRecovery) {
  Controller c = MakeController(PaperControl(), 0);
  double t = kNoon;
  for (int i = 0; i < 3; ++i, t += 60) c.DecideWithIndicators(Want(4, 88.04), t);  // count 3
  for (int i = 1; i <= 9; ++i, t += 60) {  // 9 × 60 s < 600 s
    Decision d = c.DecideNoData(t);
    EXPECT_FALSE(d.data_ok);
    EXPECT_EQ(d.reason, Reason::kNoDataHold);
    EXPECT_EQ(d.active_stage, 0);
    EXPECT_EQ(d.no_data_intervals, i);
    EXPECT_EQ(d.persistence_count, 0);
    EXPECT_TRUE(std::isnan(d.indicator_dba[0]));
  }
  Decision d = c.DecideNoData(t);  // 10 × 60 s = timeout
  t += 60;
  EXPECT_EQ(d.reason, Reason::kFailsafe);
  EXPECT_EQ(d.active_stage, 2);
  EXPECT_EQ(d.previous_stage, 0);
  EXPECT_EQ(c.DecideNoData(t).reason, Reason::kFailsafe);
  t += 60;
  // Data returns: normal rules from stage 2, the pre-outage count does not carry over.
  d = c.DecideWithIndicators(Want(4, 88.04), t);
  t += 60;
  EXPECT_TRUE(d.data_ok);
  EXPECT_EQ(d.reason, Reason::kRecovered);
  EXPECT_EQ(d.active_stage, 2);
  EXPECT_EQ(d.persistence_count, 1);
  EXPECT_EQ(d.no_data_intervals, 0);
  for (int i = 2; i <= 4; ++i, t += 60)
    EXPECT_EQ(c.DecideWithIndicators(Want(4, 88.04), t).active_stage, 2);
  EXPECT_EQ(c.DecideWithIndicators(Want(4, 88.04), t).active_stage, 3);
}

TEST(Outage, ShortOutageHoldsAndBreaksPersistence) {
  Controller c = MakeController(PaperControl(), 1);
  double t = kNoon;
  for (int i = 0; i < 4; ++i, t += 60) c.DecideWithIndicators(Want(0, 88.04), t);
  c.DecideNoData(t);
  t += 60;
  Decision d = c.DecideWithIndicators(Want(0, 88.04), t);
  EXPECT_EQ(d.active_stage, 1);  // would have moved without the gap
  EXPECT_EQ(d.reason, Reason::kRecovered);
  EXPECT_EQ(d.persistence_count, 1);
}

TEST(Outage, CoreNightStillEnforcedWithoutData) {
  Controller c = MakeController(PaperControl(), 0);
  Decision d = c.DecideNoData(2 * kH);
  EXPECT_EQ(d.active_stage, 4);
  EXPECT_EQ(d.reason, Reason::kCoreNightEnforced);
  // An outage lasting past 06:00 falls to the failsafe stage once the timeout is reached.
  for (double t = 2 * kH + 60; t < 6 * kH; t += 60) c.DecideNoData(t);
  d = c.DecideNoData(6 * kH);
  EXPECT_EQ(d.reason, Reason::kFailsafe);
  EXPECT_EQ(d.active_stage, 2);
}

TEST(Reason, Names) {
  EXPECT_EQ(ReasonName(Reason::kHold), "hold");
  EXPECT_EQ(ReasonName(Reason::kStepDown), "step_down");
  EXPECT_EQ(ReasonName(Reason::kCoreNightEnforced), "core_night");
  EXPECT_EQ(ReasonName(Reason::kRecovered), "recovered");
}

// --- properties over random days ------------------------------------------------------------
// A day of 1440 one-minute intervals from 06:00, flows held for random spells (1–30
// intervals) with random per-category levels, occasional outages.
RC_GTEST_PROP(ControllerProp, StageBoundsAndPersistence, ()) {
  ControlSpec spec = PaperControl();
  spec.persist_intervals = *rc::gen::inRange(1, 8);
  const int n_persist = spec.persist_intervals;
  const int initial = *rc::gen::inRange(0, 5);
  Controller c = MakeController(spec, initial);
  // The day itself comes from a seeded engine (fast to shrink: only the seed and the
  // parameters are generated).
  std::mt19937_64 rng(*rc::gen::arbitrary<std::uint32_t>());
  auto uniform = [&rng](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  std::vector<Decision> log;
  double t = 6 * kH;
  while (log.size() < 1440) {
    const int spell = std::uniform_int_distribution<int>(1, 30)(rng);
    const bool outage = std::uniform_int_distribution<int>(0, 40)(rng) == 0;
    traffic::TrafficState s;
    for (int m = 0; m < acoustics::kCategories; ++m) {
      const double max = m == 0 ? 6000 : (m == 3 ? 0 : 800);
      s.categories[m].flow_vph = uniform(0, max);
    }
    for (int i = 0; i < spell && log.size() < 1440; ++i, t += 60) {
      traffic::TrafficState si = s;  // small per-interval noise on the car flow
      si.categories[0].flow_vph *= uniform(0.95, 1.05);
      log.push_back(outage ? c.DecideNoData(t) : c.Decide(si, t));
    }
  }
  int prev = initial, steps = 0;
  for (const Decision& d : log)
    steps += d.reason == Reason::kStepDown || d.reason == Reason::kStepUp;
  RC_CLASSIFY(steps == 0, "no persistence step");
  RC_CLASSIFY(steps > 0 && steps < 20, "1-19 steps");
  RC_CLASSIFY(steps >= 20, ">=20 steps");
  for (std::size_t i = 0; i < log.size(); ++i) {
    const Decision& d = log[i];
    RC_ASSERT(d.active_stage >= 0 && d.active_stage <= 4);
    RC_ASSERT(d.previous_stage == prev);
    RC_ASSERT(d.core_night == c.target().InCoreNight(d.time_s));
    if (d.core_night) RC_ASSERT(d.active_stage == 4);
    const int change = d.active_stage - prev;
    const bool exempt = d.reason == Reason::kCoreNightEnforced || d.reason == Reason::kFailsafe;
    if (change != 0 && !exempt) {
      RC_ASSERT(std::abs(change) == 1);
      // The last N_persist decisions (this one included) had data, no move and the
      // desired stage on the same side of the active stage.
      RC_ASSERT(i + 1 >= static_cast<std::size_t>(n_persist));
      for (int j = 0; j < n_persist; ++j) {
        const Decision& e = log[i - j];
        RC_ASSERT(e.data_ok);
        RC_ASSERT(!e.core_night);
        RC_ASSERT(e.previous_stage == prev);
        const int dir = (e.desired_stage > e.previous_stage) - (e.desired_stage < e.previous_stage);
        RC_ASSERT(dir == change);
      }
    }
    prev = d.active_stage;
  }
}

}  // namespace
}  // namespace noisevsl::control
