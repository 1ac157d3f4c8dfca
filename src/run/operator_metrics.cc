// Operator metrics of a run: see operator_metrics.h.
#include "noisevsl/run/operator_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace noisevsl::run {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double Ratio(double a, double b) { return b > 0 ? a / b : kNaN; }
}  // namespace

double Percentile95(std::vector<double> values) {
  if (values.empty()) return kNaN;
  const std::size_t n = values.size();
  const auto rank = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(n)));
  const std::size_t k = std::min(n, std::max<std::size_t>(rank, 1)) - 1;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

void AddOperatorMetrics(const RunResult& r, results::RunSummary* s) {
  ZoneOperatorMetrics(r, r.mobility, r.air, &s->mobility, &s->air);
}

void ZoneOperatorMetrics(const RunResult& r,
                         const std::vector<std::array<MobilityAcc, 3>>& mobility,
                         const std::vector<AirAcc>& air,
                         std::vector<results::PeriodMobility>* mobility_out,
                         results::MetricTable* air_out) {
  const std::size_t P = r.period_names.size();
  if (mobility.size() != P + 1 || air.size() != P + 1 || r.evaluated_s.size() != P + 1)
    return;  // a RunResult not made by RunLoop
  const char* kClass[3] = {"car", "hgv", "all"};
  auto period_name = [&](std::size_t q) { return q == P ? std::string("24h") : r.period_names[q]; };
  std::vector<std::size_t> order = {P};
  for (std::size_t p = 0; p < P; ++p) order.push_back(p);
  for (std::size_t q : order) {
    results::PeriodMobility pm;
    pm.period = period_name(q);
    const double hours = r.evaluated_s[q] / 3600.0;
    for (std::size_t g = 0; g < 3; ++g) {
      const MobilityAcc& m = mobility[q][g];
      const auto n = static_cast<double>(m.passages);
      results::NamedValues v;
      v.emplace_back("passages", n);
      v.emplace_back("travel_time_mean_s", Ratio(m.travel_time_sum_s, n));
      v.emplace_back("travel_time_p95_s", Percentile95(m.travel_times_s));
      v.emplace_back("delay_mean_s", Ratio(m.delay_sum_s, n));
      v.emplace_back("throughput_vph", Ratio(static_cast<double>(m.exits), hours));
      v.emplace_back("vehicle_hours_h", m.travel_time_sum_s / 3600.0);
      v.emplace_back("stops", static_cast<double>(m.stops));
      v.emplace_back("stops_per_vehicle", Ratio(static_cast<double>(m.stops), n));
      pm.classes.emplace_back(kClass[g], std::move(v));
    }
    mobility_out->push_back(std::move(pm));
    const AirAcc& a = air[q];
    const double vkm = a.vehicle_m / 1000.0;
    results::NamedValues v;
    v.emplace_back("co2_kg", a.co2_mg * 1e-6);
    v.emplace_back("nox_g", a.nox_mg * 1e-3);
    v.emplace_back("pm10_g", a.pm10_mg * 1e-3);
    v.emplace_back("co2_kg_per_h", Ratio(a.co2_mg * 1e-6, hours));
    v.emplace_back("nox_g_per_h", Ratio(a.nox_mg * 1e-3, hours));
    v.emplace_back("pm10_g_per_h", Ratio(a.pm10_mg * 1e-3, hours));
    v.emplace_back("co2_g_per_vkm", Ratio(a.co2_mg * 1e-3, vkm));
    v.emplace_back("nox_mg_per_vkm", Ratio(a.nox_mg, vkm));
    v.emplace_back("pm10_mg_per_vkm", Ratio(a.pm10_mg, vkm));
    v.emplace_back("vehicle_km", vkm);
    air_out->emplace_back(period_name(q), std::move(v));
  }
}

// A road's whole mainline (run.json "road"): per period ("24h" first) vehicle-km,
// vehicle-hours (= total time spent), their ratio (the space-mean speed), CO2.
results::MetricTable RoadMetrics(const RunResult& r) {
  results::MetricTable out;
  const std::size_t P = r.period_names.size();
  if (r.road.size() != P + 1) return out;
  std::vector<std::size_t> order = {P};
  for (std::size_t p = 0; p < P; ++p) order.push_back(p);
  for (std::size_t q : order) {
    const RoadAcc& a = r.road[q];
    results::NamedValues v;
    v.emplace_back("vehicle_km", a.vehicle_m / 1000.0);
    v.emplace_back("vehicle_hours_h", a.vehicle_s / 3600.0);
    v.emplace_back("mean_speed_kmh", Ratio(a.vehicle_m * 3.6, a.vehicle_s));
    v.emplace_back("co2_kg", a.co2_mg * 1e-6);
    v.emplace_back("co2_g_per_vkm", Ratio(a.co2_mg * 1e-3, a.vehicle_m / 1000.0));
    out.emplace_back(q == P ? std::string("24h") : r.period_names[q], std::move(v));
  }
  return out;
}

}  // namespace noisevsl::run
