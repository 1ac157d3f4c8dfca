// Several receivers in the run loop (run_loop.h LoopReceiver, ReceiversOf; docs/indicators.md)
// under both receiver models, with the scripted simulator: the first receiver gives exactly
// the samples of the paper's receiver alone, a left receiver mirrors a right one over
// mirror-symmetric traffic, and a farther receiver is quieter at every sample (and by more
// than 3 dB over the run).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "noisevsl/run/run_loop.h"
#include "testing/test_scenario.h"

namespace noisevsl::run {
namespace {

using acoustics::Category;

struct Fixture {
  config::Scenario scenario = testing::PaperLikeScenario();
  acoustics::EmissionModel model =
      acoustics::EmissionModel::Create(acoustics::CoefficientSet::k2015, {}).value();
  sim::CorridorGeometry geo{1000, 2000, 3000, 0};

  explicit Fixture(acoustics::ReceiverModel m) {
    scenario.evaluation.start_h = 6;
    scenario.evaluation.duration_h = 0.5;
    scenario.evaluation.discard_h = 0;
    scenario.acoustics.propagation.model = m;
  }
  // Mirror-symmetric traffic: every vehicle has a twin on the other outer lane.
  std::vector<sim::ScriptedVehicle> Traffic() const {
    std::vector<sim::ScriptedVehicle> v;
    const double end = scenario.evaluation.duration_h * 3600;
    for (double t = 0; t < end; t += 6) {
      v.push_back({Category::k1, t, 36, -3.5});
      v.push_back({Category::k1, t, 36, 3.5});
    }
    for (double t = 3; t < end; t += 30) {
      v.push_back({Category::k3, t, 24, -3.5});
      v.push_back({Category::k3, t, 24, 3.5});
    }
    return v;
  }
  Result<RunResult> Run(bool several) {
    if (several) {
      config::ReceiverSpec near, left, far;
      near.name = "near";
      left.name = "left";
      left.left = true;
      far.name = "far";
      far.offset_m = 100;
      scenario.evaluation.receivers = {near, left, far};
    } else {
      scenario.evaluation.receivers.clear();
    }
    sim::ScriptedSimulator sim(geo, Traffic(), scenario.control.groups, 1.0);
    LoopSpec spec;
    spec.scenario = &scenario;
    spec.run = &scenario.scenarios[0];
    spec.model = &model;
    spec.receivers = ReceiversOf(scenario, geo);
    spec.receiver = spec.receivers.front().position;
    spec.road = RoadSiteOf(scenario, geo);
    return RunLoop(sim, spec);
  }
};

class ReceiversLoop : public ::testing::TestWithParam<acoustics::ReceiverModel> {};

TEST_P(ReceiversLoop, EveryReceiverSampledUnderTheModel) {
  Fixture paper_alone(GetParam());
  auto alone = paper_alone.Run(false);
  ASSERT_TRUE(alone.ok()) << alone.status().ToString();
  ASSERT_EQ(alone->receiver_specs.size(), 1u);
  EXPECT_EQ(alone->receiver_specs[0].name, "paper");
  EXPECT_TRUE(alone->receivers.size() == 1);

  Fixture f(GetParam());
  auto r = f.Run(true);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->receiver_specs.size(), 3u);
  ASSERT_EQ(r->receivers.size(), 3u);
  const auto& near = r->receivers.front().rows;
  const auto& left = r->receivers[1].rows;
  const auto& far = r->receivers[2].rows;
  ASSERT_EQ(near.size(), 180u);  // 30 min / 10 s
  ASSERT_EQ(left.size(), near.size());
  ASSERT_EQ(far.size(), near.size());
  ASSERT_EQ(alone->receivers.front().rows.size(), near.size());
  int audible = 0;
  for (std::size_t k = 0; k < near.size(); ++k) {
    // The first receiver is the paper's: the same bits as without the list.
    EXPECT_EQ(near[k].lp_dba, alone->receivers.front().rows[k].lp_dba) << k;
    if (!std::isfinite(near[k].lp_dba)) continue;
    ++audible;
    EXPECT_NEAR(left[k].lp_dba, near[k].lp_dba, 1e-9) << k;
    EXPECT_LT(far[k].lp_dba, near[k].lp_dba) << k;  // every vehicle is closer to `near`
    EXPECT_EQ(left[k].vehicles, near[k].vehicles);
  }
  EXPECT_GT(audible, 150);
  EXPECT_LT(r->receivers[2].leq.back().LeqDb(), r->receivers.front().leq.back().LeqDb() - 3);
  EXPECT_DOUBLE_EQ(r->receiver_specs[2].offset_m, 100);
  EXPECT_DOUBLE_EQ(*r->receiver_specs[2].along_m, 500);  // E2 midpoint, resolved
  // Per receiver the period Leq is kept as for the first.
  EXPECT_NEAR(r->receivers[1].leq.back().LeqDb(), r->receivers.front().leq.back().LeqDb(), 1e-9);
  if (GetParam() == acoustics::ReceiverModel::kCnossos) {
    ASSERT_FALSE(r->receivers[2].leq_paper.empty());
    EXPECT_TRUE(std::isfinite(r->receivers[2].leq_paper.back().LeqDb()));
  }
}

INSTANTIATE_TEST_SUITE_P(Models, ReceiversLoop,
                         ::testing::Values(acoustics::ReceiverModel::kPaper,
                                           acoustics::ReceiverModel::kCnossos),
                         [](const auto& info) {
                           return std::string(acoustics::ReceiverModelName(info.param));
                         });

}  // namespace
}  // namespace noisevsl::run
