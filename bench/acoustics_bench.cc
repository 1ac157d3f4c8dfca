// Micro-benchmarks of the CNOSSOS-EU model: the receiver's per-vehicle LW,A and the
// controller's per-stage line-source evaluation (4 categories).
#include <benchmark/benchmark.h>

#include <array>
#include <vector>

#include "noisevsl/acoustics/cnossos.h"

namespace {

using noisevsl::acoustics::Category;
using noisevsl::acoustics::CategoryFlow;
using noisevsl::acoustics::CoefficientSet;
using noisevsl::acoustics::EmissionModel;
using noisevsl::acoustics::RoadConditions;

EmissionModel Model(bool corrections) {
  RoadConditions r;
  if (corrections) {
    r.surface = "NL01";
    r.temperature_c = 12;
    r.slope_percent = 4;
    r.studded_months = 4;
    r.studded_fraction = 0.5;
  }
  return EmissionModel::Create(CoefficientSet::k2015, r).value();
}

void BM_CnossosVehicleLwA(benchmark::State& state) {
  const EmissionModel m = Model(state.range(0) != 0);
  const std::array<Category, 4> cats = {Category::k1, Category::k2, Category::k3, Category::k4b};
  double v = 30;
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(m.VehicleLwA(cats[k & 3], v));
    ++k;
    v = v < 130 ? v + 0.7 : 30;
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
  state.SetLabel(state.range(0) ? "NL01+temp+slope+studs" : "DEF");
}
BENCHMARK(BM_CnossosVehicleLwA)->Arg(0)->Arg(1);

void BM_CnossosVehicleLwBands(benchmark::State& state) {
  const EmissionModel m = Model(false);
  double v = 30;
  for (auto _ : state) {
    benchmark::DoNotOptimize(m.VehicleLw(Category::k3, v));
    v = v < 130 ? v + 0.7 : 30;
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}
BENCHMARK(BM_CnossosVehicleLwBands);

// One line-source evaluation: 4 categories (1, 2, 3, 4b), A-weighted total (paper Eq. 2–3).
void BM_CnossosLineLwATotal4(benchmark::State& state) {
  const EmissionModel m = Model(state.range(0) != 0);
  std::vector<CategoryFlow> flows = {{Category::k1, 3200, 120},
                                     {Category::k2, 250, 80},
                                     {Category::k3, 420, 80},
                                     {Category::k4b, 30, 120}};
  for (auto _ : state) {
    benchmark::DoNotOptimize(m.LineLwATotal(flows));
    flows[0].speed_kmh = flows[0].speed_kmh < 130 ? flows[0].speed_kmh + 0.5 : 60;
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
  state.SetLabel(state.range(0) ? "NL01+temp+slope+studs" : "DEF");
}
BENCHMARK(BM_CnossosLineLwATotal4)->Arg(0)->Arg(1);

void BM_CnossosCreate(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(Model(true));
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}
BENCHMARK(BM_CnossosCreate);

}  // namespace
