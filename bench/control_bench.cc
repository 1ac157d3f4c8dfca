// Micro-benchmarks of the controller hot path: one control interval with the five
// Table II stages, and one WindowEstimator Add+Estimate cycle.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <vector>

#include "noisevsl/control/controller.h"
#include "noisevsl/control/params.h"
#include "noisevsl/traffic/estimator.h"

namespace {

using namespace noisevsl;

control::Controller MakeBenchController() {
  control::ControlSpec c;
  c.stages = {{100, 80}, {90, 80}, {80, 80}, {70, 70}, {60, 60}};
  c.target.periods = {{"day", 7, 89.54}, {"evening", 19, 88.10}, {"night", 23, 80.01}};
  auto model = acoustics::EmissionModel::Create(acoustics::CoefficientSet::k2015, {});
  auto target = control::TargetProfile::Create(c.target, {});
  if (!model.ok() || !target.ok()) std::abort();
  auto ctl = control::Controller::Create(c, model.value(), std::move(target).value());
  if (!ctl.ok()) std::abort();
  return std::move(ctl).value();
}

void BM_ControllerInterval5Stages(benchmark::State& st) {
  control::Controller ctl = MakeBenchController();
  traffic::TrafficState s;
  s.categories[0].flow_vph = 3600;
  s.categories[1].flow_vph = 120;
  s.categories[2].flow_vph = 420;
  s.categories[4].flow_vph = 30;
  double t = 12 * 3600.0;
  for (auto _ : st) {
    s.categories[0].flow_vph = 3000 + static_cast<int>(t) % 1200;  // vary the desired stage
    benchmark::DoNotOptimize(ctl.Decide(s, t));
    t += 60;
    if (t > 18 * 3600.0) t = 12 * 3600.0;
  }
}
BENCHMARK(BM_ControllerInterval5Stages);

void BM_WindowEstimatorAddEstimate(benchmark::State& st) {
  auto e = traffic::WindowEstimator::Create(60).value();
  double t = 0;
  int i = 0;
  for (auto _ : st) {
    e.Add({t, acoustics::kAllCategories[i % 5 == 0 ? 2 : 0], 90.0 + i % 7});
    benchmark::DoNotOptimize(e.Estimate(t));
    t += 0.9;  // ~4000 veh/h: about 67 passages in the window
    ++i;
  }
}
BENCHMARK(BM_WindowEstimatorAddEstimate);

}  // namespace
