#include "noisevsl/network/od.h"

#include <numeric>

namespace noisevsl::network {

namespace {

// Origin o's first mainline edge (0 for the road's start, the merge node for a ramp) and
// its entry edge ("" for the road's start); destination d's last mainline edge (exclusive)
// and exit edge.
struct End {
  std::string ramp;      // "" = the road's own end
  std::size_t node = 0;  // mainline index where the route joins or leaves
};

std::vector<End> Origins(const Layout& l) {
  std::vector<End> out = {{"", 0}};
  for (const RampEdge& r : l.ramps)
    if (r.kind == RampKind::kOn) out.push_back({r.id, r.node});
  return out;
}

std::vector<End> Destinations(const Layout& l) {
  std::vector<End> out;
  for (const RampEdge& r : l.ramps)
    if (r.kind == RampKind::kOff) out.push_back({r.id, r.node});
  out.push_back({"", l.mainline.size()});
  return out;
}

}  // namespace

std::vector<OdRoute> OdRoutes(const Layout& l) {
  const std::vector<End> origins = Origins(l), destinations = Destinations(l);
  std::vector<OdRoute> out;
  for (std::size_t o = 0; o < origins.size(); ++o) {
    for (std::size_t d = 0; d < destinations.size(); ++d) {
      const End& a = origins[o];
      const End& b = destinations[d];
      if (b.node <= a.node) continue;  // an off-ramp at or before the merge
      OdRoute r;
      r.id = (a.ramp.empty() ? std::string("in") : a.ramp) + "_" +
             (b.ramp.empty() ? std::string("out") : b.ramp);
      r.origin = o;
      r.destination = d;
      if (!a.ramp.empty()) r.edges.push_back(a.ramp);
      for (std::size_t i = a.node; i < b.node; ++i) r.edges.push_back(l.mainline[i].id);
      if (!b.ramp.empty()) r.edges.push_back(b.ramp);
      out.push_back(std::move(r));
    }
  }
  return out;
}

std::vector<double> OdMultipliers(const NetworkSpec& spec, const Layout& l, int hour, bool hgv) {
  const std::size_t D = Destinations(l).size();
  const auto h = static_cast<std::size_t>(hour);
  std::vector<double> mass = {1.0};  // each origin's flow on the mainline, relative to q0
  std::vector<std::vector<double>> flow(1, std::vector<double>(D, 0.0));  // [origin][dest]
  std::size_t off = 0;  // destination index of the next off-ramp
  for (const RampEdge& r : l.ramps) {
    const RampShare& share = *spec.ramps[r.ramp].share;
    const double f = (hgv ? share.hgv_pct[h] : share.car_pct[h]) / 100.0;
    if (r.kind == RampKind::kOn) {
      mass.push_back(f * std::accumulate(mass.begin(), mass.end(), 0.0));
      flow.emplace_back(D, 0.0);
      continue;
    }
    for (std::size_t o = 0; o < mass.size(); ++o) {
      flow[o][off] = f * mass[o];
      mass[o] *= 1 - f;
    }
    ++off;
  }
  for (std::size_t o = 0; o < mass.size(); ++o) flow[o][D - 1] = mass[o];
  std::vector<double> out;
  for (const OdRoute& r : OdRoutes(l)) out.push_back(flow[r.origin][r.destination]);
  return out;
}

}  // namespace noisevsl::network
