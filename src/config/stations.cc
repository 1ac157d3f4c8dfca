// [demand.stations] resolved once every section is read (docs/networks.md §Demand from
// stations): each station's row, chainage and hourly demand; from them the count points of
// the road and the ramps' shares (network/station_split.h).
#include <fmt/core.h>
#include <toml++/toml.h>

#include <cmath>

#include "config/readers.h"
#include "config/toml_reader.h"
#include "noisevsl/demand/bast.h"
#include "noisevsl/demand/station_stats.h"
#include "noisevsl/network/station_split.h"

namespace noisevsl::config::readers {

namespace {

// The error at numbers[i] (its own line).
struct StationErrors {
  TableReader* t;
  const toml::array* numbers;
  void At(std::size_t i, std::string_view key, std::string_view message) const {
    const toml::array* a = key == "numbers" ? numbers : t->Array(key);
    const toml::node* n = a != nullptr && i < a->size() ? &(*a)[i] : nullptr;
    t->errors()->Add(n, fmt::format("{}[{}]", t->KeyPath(key), i), message);
  }
};

// One station's hourly flow per limit group and clock hour (veh/h).
network::GroupHourFlows GroupFlows(const demand::DailyProfile& p, const Scenario& s) {
  network::GroupHourFlows out{};
  for (std::size_t h = 0; h < 24; ++h) {
    for (std::size_t k = 0; k < acoustics::kCategories; ++k) {
      const bool hgv = s.control.groups[k] == traffic::LimitGroup::kHgv;
      out[hgv ? 1 : 0][h] += p.flow_vph[h][k];
    }
  }
  return out;
}

// The chainage of station i: given, or from its Betriebs_km; nullopt after an error.
std::optional<double> ChainageOf(const demand::StationsSpec& st, std::size_t i,
                                 const demand::StationRow& row, double origin_km,
                                 const StationErrors& err) {
  if (st.at_m_given) return st.at_m[i];
  if (!row.km) {
    err.At(i, "numbers",
           fmt::format("station {} has no Betriebs_km in the file: give demand.stations.at_m",
                       row.number));
    return std::nullopt;
  }
  return std::abs(*row.km - origin_km) * 1000.0;
}

// The count point of station i, its chainage checked against the road and the station
// before it.
std::optional<network::CountPointSpec> CountPoint(const Scenario& s, std::size_t i,
                                                  const demand::StationTable& table,
                                                  const demand::BastTable& shape, double* origin_km,
                                                  const StationErrors& err) {
  const demand::StationsSpec& st = s.demand.stations;
  auto row = demand::FindStation(table, st.numbers[i]);
  if (!row.ok()) {
    err.At(i, "numbers", row.status().message());
    return std::nullopt;
  }
  auto in = demand::StationInputs(table, **row, s.demand.direction);
  if (!in.ok()) {
    err.At(i, "numbers", in.status().message());
    return std::nullopt;
  }
  if (i == 0 && *origin_km < 0 && (*row)->km) *origin_km = *(*row)->km;
  const std::optional<double> at = ChainageOf(st, i, **row, *origin_km, err);
  if (!at) return std::nullopt;
  const double length_m = network::RoadLengthM(s.network);
  const char* key = st.at_m_given ? "at_m" : "numbers";
  if (*at > length_m) {
    err.At(i, key,
           fmt::format("station {} at {:g} m lies beyond the road's end ({:g} m)", st.numbers[i],
                       *at, length_m));
    return std::nullopt;
  }
  demand::DemandSpec spec = s.demand;
  spec.station.number = st.numbers[i];
  demand::DemandAnomalies anomalies;
  auto profile = demand::StationProfile(*in, shape, spec, &anomalies, nullptr);
  if (!profile.ok()) {
    err.At(i, "numbers", profile.status().message());
    return std::nullopt;
  }
  network::CountPointSpec c;
  c.station = st.numbers[i];
  c.name = fmt::format("st{}", st.numbers[i]);
  c.at_m = *at;
  c.observed_vph = GroupFlows(*profile, s);
  return c;
}

}  // namespace

void ResolveStations(Scenario& s, TableReader& root, Env* env) {
  if (!s.demand.stations.enabled()) return;
  TableReader t = root.Sub("demand").Sub("stations");
  if (s.network.kind != network::NetworkKind::kRoad) {
    root.Sub("demand").Error("stations",
                             "only with network.kind = \"road\" (ramps between "
                             "the stations carry the changes of flow)");
    return;
  }
  if (s.evaluation.start_h != std::floor(s.evaluation.start_h)) {
    root.Sub("evaluation")
        .Error("start_h",
               "with [demand.stations] a whole hour (the "
               "calibration compares clock hours)");
    return;
  }
  const StationErrors err{&t, t.Array("numbers")};
  auto table = demand::LoadStationStats(s.demand.station.file, env);
  auto shape = demand::LoadBast(s.demand.bast_file, env);
  if (!table.ok() || !shape.ok()) {  // both were read and checked by ReadDemand
    t.Error("numbers", !table.ok() ? table.status().message() : shape.status().message());
    return;
  }
  double origin_km = s.demand.stations.origin_km;
  std::vector<network::CountPointSpec> points;
  for (std::size_t i = 0; i < s.demand.stations.numbers.size(); ++i) {
    std::optional<network::CountPointSpec> c = CountPoint(s, i, *table, *shape, &origin_km, err);
    if (!c) return;
    if (!points.empty() && !(c->at_m > points.back().at_m)) {
      err.At(
          i, s.demand.stations.at_m_given ? "at_m" : "numbers",
          fmt::format("stations in driving order: station {} at {:g} m is not beyond station "
                      "{} at {:g} m (chainage |Betriebs_km - origin_km| x 1000, origin_km = "
                      "{:g})",
                      c->station, c->at_m, points.back().station, points.back().at_m, origin_km));
      return;
    }
    points.push_back(std::move(*c));
  }
  s.network.count_points = std::move(points);
  std::vector<network::GroupHourFlows> counts;
  for (const network::CountPointSpec& c : s.network.count_points) counts.push_back(c.observed_vph);
  const std::vector<network::RampShare> shares = network::RampSharesFromCounts(
      s.network, counts, s.demand.stations.exchange_pct, &s.station_split);
  for (std::size_t k = 0; k < shares.size(); ++k) s.network.ramps[k].share = shares[k];
}

}  // namespace noisevsl::config::readers
