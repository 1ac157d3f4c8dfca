// Micro-benchmarks of the per-sample and per-step work of a run (docs/performance.md):
// one receiver snapshot over N vehicles on E2 (every 10 s) under the paper's Eq. 5 and under
// the CNOSSOS-EU table (docs/propagation.md; paired: same vehicles, same receiver), the
// table's construction once per run, and one step of the E1 stability tracker over N
// vehicles (every step).
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "noisevsl/acoustics/cnossos.h"
#include "noisevsl/acoustics/receiver.h"
#include "noisevsl/traffic/stability.h"

namespace {

using noisevsl::acoustics::Category;

std::vector<noisevsl::traffic::VehicleSample> Vehicles(int n, bool e2) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> x(e2 ? 2000 : 1000, e2 ? 3000 : 2000), v(15, 38), a(-2, 2);
  const Category cats[] = {Category::k1, Category::k1, Category::k1,
                           Category::k2, Category::k3, Category::k4b};
  std::vector<noisevsl::traffic::VehicleSample> out(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    auto& s = out[static_cast<std::size_t>(i)];
    s.handle = i;
    s.category = cats[i % 6];
    s.x_m = x(rng);
    s.y_m = -1.75 - 3.5 * (i % 3);
    s.speed_mps = v(rng);
    s.accel_mps2 = a(rng);
  }
  return out;
}

void BM_ReceiverSample(benchmark::State& state) {
  const auto model =
      noisevsl::acoustics::EmissionModel::Create(noisevsl::acoustics::CoefficientSet::k2015, {})
          .value();
  const noisevsl::acoustics::Receiver rec =
      noisevsl::acoustics::Receiver::Create(model, {2500, -30.25, 4}, 0.05).value();
  std::vector<noisevsl::acoustics::PointSource> sources;
  for (const auto& v : Vehicles(static_cast<int>(state.range(0)), true))
    sources.push_back({v.category, v.x_m, v.y_m, v.speed_mps});
  for (auto _ : state) benchmark::DoNotOptimize(rec.Sample(sources));
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * state.range(0));
}
BENCHMARK(BM_ReceiverSample)->Arg(100);

// The paper's corridor (3 lanes of 3.5 m, near edge y = −10.5) under CNOSSOS-EU: hard
// road, grass verge, p = 0.5; barrier 4 m high 10 m beyond the edge when barrier != 0.
noisevsl::acoustics::RoadSite Road(bool barrier) {
  noisevsl::acoustics::RoadSite r;
  r.site.model = noisevsl::acoustics::ReceiverModel::kCnossos;
  if (barrier) {
    r.site.barrier_from_road_edge_m = 10;
    r.site.barrier_height_m = 4;
  }
  r.lane_y_m = {-8.75, -5.25, -1.75};
  r.road_edge_y_m = -10.5;
  r.x_min_m = 1950;
  r.x_max_m = 3050;
  return r;
}

void BM_ReceiverSampleCnossos(benchmark::State& state) {
  const auto model =
      noisevsl::acoustics::EmissionModel::Create(noisevsl::acoustics::CoefficientSet::k2015, {})
          .value();
  const noisevsl::acoustics::Receiver rec =
      noisevsl::acoustics::Receiver::CreateCnossos(model, {2500, -30.25, 4}, 0.05,
                                                   Road(state.range(1) != 0))
          .value();
  std::vector<noisevsl::acoustics::PointSource> sources;
  for (const auto& v : Vehicles(static_cast<int>(state.range(0)), true))
    sources.push_back({v.category, v.x_m, v.y_m, v.speed_mps});
  for (auto _ : state) benchmark::DoNotOptimize(rec.Sample(sources));
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * state.range(0));
}
BENCHMARK(BM_ReceiverSampleCnossos)->Args({100, 0})->Args({100, 1});

void BM_PropagationTableBuild(benchmark::State& state) {
  const auto road = Road(state.range(0) != 0);
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        noisevsl::acoustics::BuildPropagationTable(road, {2500, -30.25, 4}, 0.05));
  }
}
BENCHMARK(BM_PropagationTableBuild)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_StabilityObserve(benchmark::State& state) {
  std::array<noisevsl::traffic::LimitGroup, noisevsl::acoustics::kCategories> groups{};
  noisevsl::traffic::StabilityTracker tracker(groups);
  auto vehicles = Vehicles(static_cast<int>(state.range(0)), false);
  double t = 0;
  for (auto _ : state) {
    for (auto& v : vehicles) v.accel_mps2 = -v.accel_mps2;
    tracker.Observe(t += 1, vehicles);
    benchmark::DoNotOptimize(tracker.DropStale());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * state.range(0));
}
BENCHMARK(BM_StabilityObserve)->Arg(100);

}  // namespace
