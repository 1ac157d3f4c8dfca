// libsumo adapter: the Simulator interface over an in-process SUMO 1.15 simulation.
#include "noisevsl/sim/sumo_simulator.h"

#include <fcntl.h>
#include <fmt/core.h>
#include <libsumo/libsumo.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <iostream>
#include <unordered_map>
#include <unordered_set>

namespace noisevsl::sim {

namespace {

using traffic::VehicleSample;

class SumoSimulator final : public Simulator {
 public:
  // lane_kmh: E1's lane limit as SUMO holds it (netconvert rounds the built speed to 0.01 m/s).
  SumoSimulator(const SumoStartOptions& o, double lane_kmh)
      : groups_(o.groups),
        category_of_(o.category_of),
        gantry_mode_(o.actuation.mode == control::ActuationMode::kGantry),
        hgv_cap_(o.actuation.hgv_limit == control::HgvLimitMode::kCap),
        lane_kmh_(lane_kmh),
        ts_(static_cast<double>(std::llround(o.step_length_s * 1000.0)) / 1000.0) {
    handle_of_.reserve(4096);
    for (const GantryZoneEdges& z : o.gantries) {
      Gantry g;
      g.zone = z;
      g.edges.insert(z.e1.begin(), z.e1.end());
      g.edges.insert(z.e2.begin(), z.e2.end());
      g.e2_edges.insert(z.e2.begin(), z.e2.end());
      g.e1_junctions.insert(z.e1_junctions.begin(), z.e1_junctions.end());
      g.e1_samples.reserve(512);
      g.ids_handles.reserve(512);
      g.prev_ids_handles.reserve(512);
      gantries_.push_back(std::move(g));
    }
    for (const std::string& edge : o.mainline) {
      MainlineEdgeLanes e{edge, {}};
      for (int k = 0; k < libsumo::Edge::getLaneNumber(edge); ++k)
        e.lanes.push_back(fmt::format("{}_{}", edge, k));
      mainline_.push_back(std::move(e));
    }
    for (const std::vector<std::string>& loops : o.count_loops) {
      CountSectionState c;
      c.loops = loops;
      c.prev.resize(loops.size());
      counts_.push_back(std::move(c));
    }
  }
  ~SumoSimulator() override {
    try {
      libsumo::Simulation::close();
    } catch (...) {  // closing a failed simulation: nothing to report
    }
  }

  Status Step() override {
    if (!deferred_.ok()) return deferred_;
    try {
      libsumo::Simulation::step();
      ++tick_;
      time_s_ = libsumo::Simulation::getTime();
      counters_.teleports += libsumo::Simulation::getStartingTeleportNumber();
      counters_.collisions += libsumo::Simulation::getCollidingVehiclesNumber();
      counters_.emergency_brakes += libsumo::Simulation::getEmergencyStoppingVehiclesNumber();
      counters_.inserted += libsumo::Simulation::getDepartedNumber();
      const int arrived = libsumo::Simulation::getArrivedNumber();
      counters_.arrived += arrived;
      if (arrived > 0) Arrivals();
      for (std::size_t g = 0; g < gantries_.size(); ++g) {
        ReadE1(g);
        ZoneEnd(g);
      }
      ReadCounts();
    } catch (const std::exception& e) {
      return Status::External(fmt::format("SUMO step at t = {} s: {}", time_s_, e.what()));
    }
    return Status::Ok();
  }

  // Per edge, the vehicle-weighted mean speed over its lanes with vehicles: not
  // Edge::getLastStepMeanSpeed, which weighs an empty lane as one vehicle at the lane's
  // limit (MSEdge::getMeanSpeed) and so biased the speed of edges with a mostly empty
  // acceleration or deceleration lane towards 100 km/h.
  void MainlineState(std::vector<EdgeState>* out) override {
    out->clear();
    try {
      for (const MainlineEdgeLanes& e : mainline_) {
        EdgeState s;
        double speed_sum = 0;
        for (const std::string& lane : e.lanes) {
          const int n = libsumo::Lane::getLastStepVehicleNumber(lane);
          if (n == 0) continue;
          s.vehicles += n;
          speed_sum += n * libsumo::Lane::getLastStepMeanSpeed(lane);
        }
        s.mean_speed_mps = s.vehicles > 0 ? speed_sum / s.vehicles : 0;
        s.co2_mg_per_s = s.vehicles > 0 ? libsumo::Edge::getCO2Emission(e.edge) : 0;
        out->push_back(s);
      }
    } catch (const std::exception& e) {  // the edges were checked at start: report later
      deferred_ = Status::External(fmt::format("SUMO mainline state: {}", e.what()));
    }
  }
  [[nodiscard]] std::size_t count_sections() const override { return counts_.size(); }
  void TakePassages(std::size_t section, std::vector<acoustics::Category>* out) override {
    out->clear();
    if (section < counts_.size()) std::swap(*out, counts_[section].passages);
  }

  [[nodiscard]] double TimeS() const override { return time_s_; }
  [[nodiscard]] std::size_t gantry_count() const override { return gantries_.size(); }

  void TakeE1Entries(std::size_t gantry, std::vector<traffic::Observation>* out) override {
    if (gantry >= gantries_.size()) return;
    Move(&gantries_[gantry].entries, out);
  }
  void TakeE1Exits(std::size_t gantry, std::vector<int>* out) override {
    if (gantry >= gantries_.size()) return;
    Move(&gantries_[gantry].exits, out);
  }
  void TakeE2Exits(std::size_t gantry, std::vector<int>* out) override {
    if (gantry >= gantries_.size()) return;
    Move(&gantries_[gantry].e2_exits, out);
  }
  [[nodiscard]] ZoneTotals zone_totals(std::size_t gantry) const override {
    return gantry < gantries_.size() ? gantries_[gantry].totals : ZoneTotals{};
  }

  void VehiclesOn(std::size_t gantry, Zone zone, std::vector<VehicleSample>* out) override {
    out->clear();
    if (gantry >= gantries_.size()) return;
    Gantry& g = gantries_[gantry];
    if (zone == Zone::kE1) {
      out->assign(g.e1_samples.begin(), g.e1_samples.end());
      return;
    }
    try {
      AccumulateZoneTotals(g);
      ++g.e2_tick;
      for (const std::string& edge : g.zone.e2) ReadE2Edge(gantry, edge, out);
      RestorePastTheZone(gantry, g);
    } catch (const std::exception& e) {
      if (deferred_.ok())
        deferred_ =
            Status::External(fmt::format("SUMO read of E2 at t = {} s: {}", time_s_, e.what()));
    }
  }

  Status SetLimits(std::size_t gantry, double pass_kmh, double hgv_kmh) override {
    if (gantry >= gantries_.size())
      return Status::InvalidInput(fmt::format("SetLimits: no gantry {}", gantry));
    if (!(pass_kmh > 0) || !(hgv_kmh > 0)) {
      return Status::InvalidInput(
          fmt::format("speed limits must be > 0, got {}/{} km/h", pass_kmh, hgv_kmh));
    }
    try {
      ApplyLimits(gantry, gantries_[gantry], pass_kmh, hgv_kmh);
    } catch (const std::exception& e) {
      return Status::External(fmt::format("SUMO: setting limits {}/{} km/h at t = {} s: {}",
                                          pass_kmh, hgv_kmh, time_s_, e.what()));
    }
    return Status::Ok();
  }

  [[nodiscard]] Counters counters() const override { return counters_; }
  [[nodiscard]] std::string VehicleName(int handle) const override {
    return handle >= 0 && static_cast<std::size_t>(handle) < names_.size()
               ? names_[static_cast<std::size_t>(handle)]
               : std::string();
  }

 private:
  struct Info {
    acoustics::Category category = acoustics::Category::k1;
    bool mapped = false, hgv = false, alive = true;
    double sf0 = 1, half_length_m = 0;
    std::uint64_t last_e1_tick = 0, last_e2_tick = 0;
    double last_speed_mps = 0;     // E1 speed read at speed_tick
    std::uint64_t speed_tick = 0;  // 0: never
    int entered = -1;              // the last gantry whose zone it entered (E1, or E2 first)
    bool e2_done = false;          // its exit from that gantry's E2 is reported
  };

  // One gantry's zones and what the adapter keeps of them between steps.
  struct Gantry {
    GantryZoneEdges zone;
    std::unordered_set<std::string> edges, e2_edges, e1_junctions;
    double pass_kmh = -1, hgv_kmh = -1, hgv_ratio = 1.0;  // the limits shown
    std::uint64_t e2_tick = 0;
    std::vector<int> e1_prev, e1_now, zone_hgv;
    std::vector<std::string> prev_ids;               // E1 list of the previous step
    std::vector<int> prev_ids_handles, ids_handles;  // handles of those ids, in list order
    std::vector<VehicleSample> e1_samples;
    std::vector<traffic::Observation> entries;
    std::vector<int> exits, e2_exits;
    ZoneTotals totals;
    double totals_time_s = 0;  // simulation time of the last zone-total reading
  };

  template <class T>
  static void Move(std::vector<T>* from, std::vector<T>* to) {
    to->insert(to->end(), from->begin(), from->end());
    from->clear();
  }

  // Arrived vehicles are forgotten; on the corridor (no end loops) an arrival is the exit
  // from the zone it entered last (routes end at the end of E2).
  void Arrivals() {
    for (const std::string& id : libsumo::Simulation::getArrivedIDList()) {
      auto it = handle_of_.find(id);
      if (it == handle_of_.end()) continue;
      Info& info = info_[static_cast<std::size_t>(it->second)];
      info.alive = false;
      if (info.entered >= 0 && !info.e2_done &&
          gantries_[static_cast<std::size_t>(info.entered)].zone.end_loops.empty()) {
        gantries_[static_cast<std::size_t>(info.entered)].e2_exits.push_back(it->second);
        info.e2_done = true;
      }
      handle_of_.erase(it);
    }
  }

  // A count section's loops: a vehicle crosses when it is on a loop and was not on it the
  // step before (a slow vehicle stays on a loop for several steps).
  struct CountSectionState {
    std::vector<std::string> loops;
    std::vector<std::vector<std::string>> prev;  // per loop: the ids of the previous step
    std::vector<acoustics::Category> passages;
  };

  void ReadCounts() {
    for (CountSectionState& c : counts_) {
      for (std::size_t k = 0; k < c.loops.size(); ++k) {
        std::vector<std::string> ids = libsumo::InductionLoop::getLastStepVehicleIDs(c.loops[k]);
        for (const std::string& id : ids) {
          if (std::find(c.prev[k].begin(), c.prev[k].end(), id) != c.prev[k].end()) continue;
          auto it = handle_of_.find(id);
          const int h = it == handle_of_.end() ? NewVehicle(id) : it->second;
          const Info& info = info_[static_cast<std::size_t>(h)];
          if (info.mapped) c.passages.push_back(info.category);
        }
        c.prev[k] = std::move(ids);
      }
    }
  }

  // A road's zone end: the vehicles of the gantry's zone its end loops saw.
  void ZoneEnd(std::size_t gi) {
    Gantry& g = gantries_[gi];
    for (const std::string& loop : g.zone.end_loops) {
      for (const std::string& id : libsumo::InductionLoop::getLastStepVehicleIDs(loop)) {
        auto it = handle_of_.find(id);
        if (it == handle_of_.end()) continue;
        Info& info = info_[static_cast<std::size_t>(it->second)];
        if (info.entered != static_cast<int>(gi) || info.e2_done) continue;
        info.e2_done = true;
        g.e2_exits.push_back(it->second);
      }
    }
  }

  // E1 of one gantry, every step: entries, exits, stability samples.
  void ReadE1(std::size_t gi) {
    Gantry& g = gantries_[gi];
    g.e1_samples.clear();
    g.e1_now.clear();
    g.ids_handles.clear();
    std::vector<std::string> ids = E1Ids(g);
    std::size_t cursor = 0;
    for (const std::string& id : ids) {
      int h = HandleFromPreviousList(g, id, &cursor);
      if (h < 0) {
        auto it = handle_of_.find(id);
        h = it == handle_of_.end() ? NewVehicle(id) : it->second;
      }
      g.ids_handles.push_back(h);
      Info& info = info_[static_cast<std::size_t>(h)];
      info.last_e1_tick = tick_;
      const bool entry = info.entered < static_cast<int>(gi);
      if (entry) EnterZone(gi, h, id);
      if (!info.mapped) continue;
      VehicleSample s;
      s.handle = h;
      s.category = info.category;
      s.speed_mps = libsumo::Vehicle::getSpeed(id);
      // SUMO's acceleration is SPEED2ACCEL(v(t) − v(t − dt)) = Δv / TS (MSVehicle::updateState):
      // with the speed read one step earlier it is that quotient, bit for bit; SUMO is asked
      // only on the first step on E1 (or after a gap).
      s.accel_mps2 = info.speed_tick != 0 && info.speed_tick + 1 == tick_
                         ? (s.speed_mps - info.last_speed_mps) / ts_
                         : libsumo::Vehicle::getAcceleration(id);
      info.last_speed_mps = s.speed_mps;
      info.speed_tick = tick_;
      if (entry) g.entries.push_back({time_s_, info.category, s.speed_mps * 3.6});
      g.e1_samples.push_back(s);
      g.e1_now.push_back(h);
    }
    for (int h : g.e1_prev) {
      const Info& info = info_[static_cast<std::size_t>(h)];
      if (info.last_e1_tick == tick_ || !info.alive) continue;
      // On E2, on the internal junction edge between E1 and E2 (":n2_0"), or still in E1 on
      // an internal edge between two of its edges (then checked again next step).
      const std::string road = libsumo::Vehicle::getRoadID(names_[static_cast<std::size_t>(h)]);
      const std::string junction = JunctionOf(road);
      if (g.e1_junctions.count(junction) != 0) {
        g.e1_now.push_back(h);
      } else if (g.e2_edges.count(road) != 0 || junction == g.zone.gantry_junction) {
        g.exits.push_back(h);
      }
    }
    std::swap(g.e1_prev, g.e1_now);
    std::swap(g.prev_ids, ids);  // the next step's hint (no copy)
    std::swap(g.prev_ids_handles, g.ids_handles);
  }

  // The vehicle ids on the gantry's E1 edges, in edge order.
  static std::vector<std::string> E1Ids(const Gantry& g) {
    if (g.zone.e1.size() == 1) return libsumo::Edge::getLastStepVehicleIDs(g.zone.e1.front());
    std::vector<std::string> ids;
    for (const std::string& edge : g.zone.e1) {
      std::vector<std::string> more = libsumo::Edge::getLastStepVehicleIDs(edge);
      ids.insert(ids.end(), std::make_move_iterator(more.begin()),
                 std::make_move_iterator(more.end()));
    }
    return ids;
  }

  // ":n2_0" → "n2"; "" for a normal edge.
  static std::string JunctionOf(const std::string& road) {
    if (road.empty() || road.front() != ':') return {};
    const std::size_t us = road.rfind('_');
    return road.substr(1, us == std::string::npos ? std::string::npos : us - 1);
  }

  void ReadE2Edge(std::size_t gi, const std::string& edge, std::vector<VehicleSample>* out) {
    Gantry& g = gantries_[gi];
    for (const std::string& id : libsumo::Edge::getLastStepVehicleIDs(edge)) {
      auto it = handle_of_.find(id);
      const int h = it == handle_of_.end() ? NewVehicle(id) : it->second;
      Info& info = info_[static_cast<std::size_t>(h)];
      if (info.entered < static_cast<int>(gi)) EnterZone(gi, h, id);  // on E2 without E1
      info.last_e2_tick = g.e2_tick;
      if (!info.mapped) continue;
      const libsumo::TraCIPosition p = libsumo::Vehicle::getPosition(id);
      VehicleSample s;
      s.handle = h;
      s.category = info.category;
      s.x_m = p.x - info.half_length_m;  // front bumper → centre (road along +x)
      s.y_m = p.y;
      s.speed_mps = libsumo::Vehicle::getSpeed(id);
      out->push_back(s);
    }
  }

  // HGVs (gantry mode: every vehicle) that left the zone for good get their own speed
  // factor back, unless they entered the next gantry's zone meanwhile (its factor stays).
  void RestorePastTheZone(std::size_t gi, Gantry& g) {
    std::size_t keep = 0;
    for (int h : g.zone_hgv) {
      Info& info = info_[static_cast<std::size_t>(h)];
      if (!info.alive || info.entered != static_cast<int>(gi)) continue;
      const std::string& name = names_[static_cast<std::size_t>(h)];
      if (info.last_e1_tick != tick_ && info.last_e2_tick != g.e2_tick && PastTheZone(g, name)) {
        libsumo::Vehicle::setSpeedFactor(name, info.sf0);
        continue;
      }
      g.zone_hgv[keep++] = h;
    }
    g.zone_hgv.resize(keep);
  }

  void ApplyLimits(std::size_t gi, Gantry& g, double pass_kmh, double hgv_kmh) {
    if (gantry_mode_) {  // the sign shows the limits; vehicles take them at the sign (EnterZone)
      g.pass_kmh = pass_kmh;
      g.hgv_kmh = hgv_kmh;
      return;
    }
    if (pass_kmh != g.pass_kmh)
      ForZoneEdges(
          g, [&](const std::string& edge) { libsumo::Edge::setMaxSpeed(edge, pass_kmh / 3.6); });
    if (hgv_cap_) {  // lane mode, HGVs capped: min(sf0 · pass, hgv) = pass · min(sf0, hgv/pass)
      const bool changed = pass_kmh != g.pass_kmh || hgv_kmh != g.hgv_kmh;
      g.pass_kmh = pass_kmh;
      g.hgv_kmh = hgv_kmh;
      if (changed) RefactorZoneHgvs(gi, g, [&](const Info& info) { return CapFactor(g, info); });
      return;
    }
    g.pass_kmh = pass_kmh;
    const double ratio = std::min(1.0, hgv_kmh / pass_kmh);
    if (ratio != g.hgv_ratio) {
      g.hgv_ratio = ratio;
      RefactorZoneHgvs(gi, g, [&](const Info& info) { return info.sf0 * ratio; });
    }
  }

  // Calls fn(edge) for E1's then E2's edges, in driving order (no copy of the lists).
  template <class Fn>
  static void ForZoneEdges(const Gantry& g, Fn fn) {
    for (const std::vector<std::string>* edges : {&g.zone.e1, &g.zone.e2})
      for (const std::string& edge : *edges) fn(edge);
  }

  template <class Factor>
  void RefactorZoneHgvs(std::size_t gi, Gantry& g, Factor factor) {
    std::size_t keep = 0;
    for (int h : g.zone_hgv) {
      const Info& info = info_[static_cast<std::size_t>(h)];
      if (!info.alive || info.entered != static_cast<int>(gi)) continue;
      libsumo::Vehicle::setSpeedFactor(names_[static_cast<std::size_t>(h)], factor(info));
      g.zone_hgv[keep++] = h;
    }
    g.zone_hgv.resize(keep);
  }

  // SUMO lists E1's vehicles lane by lane in the same order from one step to the next,
  // bar entries, exits and lane changes: try the previous step's list just ahead of
  // *cursor before the hash map (a short string compare instead of a hash per vehicle).
  static int HandleFromPreviousList(const Gantry& g, const std::string& id, std::size_t* cursor) {
    const std::size_t end = std::min(g.prev_ids.size(), *cursor + kHintWindow);
    for (std::size_t j = *cursor; j < end; ++j) {
      if (g.prev_ids[j] == id) {
        *cursor = j + 1;
        return g.prev_ids_handles[j];
      }
    }
    return -1;
  }
  static constexpr std::size_t kHintWindow = 4;

  // Zone totals, read with the E2 samples (every evaluation.sample_interval_s) rather than
  // every step (docs/simulation.md §Emissions, docs/performance.md): SUMO's edge sums of its
  // per-vehicle emission rates (mg/s, the vehicle type's HBEFA class) and the distance rate
  // (mean edge speed x vehicles) of this step, times the time since the previous reading.
  void AccumulateZoneTotals(Gantry& g) {
    const double span_s = time_s_ - g.totals_time_s;
    g.totals_time_s = time_s_;
    if (!(span_s > 0)) return;
    ForZoneEdges(g, [&](const std::string& edge) {
      const int n = libsumo::Edge::getLastStepVehicleNumber(edge);
      if (n <= 0) return;
      g.totals.co2_mg += libsumo::Edge::getCO2Emission(edge) * span_s;
      g.totals.nox_mg += libsumo::Edge::getNOxEmission(edge) * span_s;
      g.totals.pm10_mg += libsumo::Edge::getPMxEmission(edge) * span_s;
      g.totals.vehicle_m += libsumo::Edge::getLastStepMeanSpeed(edge) * n * span_s;
    });
  }

  // Whether a vehicle of the zone that is on no edge of it has left the zone for good: it is
  // on a normal edge other than the zone's, which lies downstream (it entered the zone on
  // E1 or E2 and routes run forward). Not yet while its front is on an internal junction
  // edge (":n2_0" between E1 and E2, 0.1 m: a sample can find it there, and its next step
  // is on E2), nor while it teleports (no road: it reappears on its route, possibly on E2).
  // On the corridor vehicles arrive at the end of E2, so they keep the capped factor to the
  // end and leave zone_hgv at arrival.
  [[nodiscard]] static bool PastTheZone(const Gantry& g, const std::string& id) {
    const std::string road = libsumo::Vehicle::getRoadID(id);
    return !road.empty() && road.front() != ':' && g.edges.count(road) == 0;
  }

  // Lane mode with HGV cap: the factor against the lane (passenger) limit that gives
  // min(sf0 · pass, hgv).
  [[nodiscard]] static double CapFactor(const Gantry& g, const Info& info) {
    return std::min(info.sf0, g.hgv_kmh / g.pass_kmh);
  }

  // First sight of a vehicle (on an E1, or on an E2 without passing its E1): cache what
  // never changes.
  int NewVehicle(const std::string& id) {
    const int h = static_cast<int>(info_.size());
    Info info;
    const std::optional<acoustics::Category> c =
        category_of_ ? category_of_(libsumo::Vehicle::getTypeID(id)) : std::nullopt;
    if (c) {
      info.mapped = true;
      info.category = *c;
      info.hgv = groups_[acoustics::Index(*c)] == config::LimitGroup::kHgv;
    } else {
      ++counters_.unmapped_classes;
    }
    info.sf0 = libsumo::Vehicle::getSpeedFactor(id);
    info.half_length_m = 0.5 * libsumo::Vehicle::getLength(id);
    info_.push_back(info);
    names_.push_back(id);
    handle_of_.emplace(id, h);
    return h;
  }

  // A vehicle enters gantry gi's zone: it takes the gantry's limits (gantry mode: every
  // mapped vehicle as a speed factor against the unchanged lane limit; lane mode: HGVs'
  // factor against the lane limit) and is restored past the zone.
  void EnterZone(std::size_t gi, int h, const std::string& id) {
    Gantry& g = gantries_[gi];
    Info& info = info_[static_cast<std::size_t>(h)];
    info.entered = static_cast<int>(gi);
    info.e2_done = false;
    if (gantry_mode_) {
      if (info.mapped && g.pass_kmh > 0) {
        const double desired_kmh = !info.hgv  ? info.sf0 * g.pass_kmh
                                   : hgv_cap_ ? std::min(info.sf0 * g.pass_kmh, g.hgv_kmh)
                                              : info.sf0 * std::min(g.pass_kmh, g.hgv_kmh);
        libsumo::Vehicle::setSpeedFactor(id, desired_kmh / lane_kmh_);
        g.zone_hgv.push_back(h);  // restored past the zone like HGVs in lane mode
      }
      return;
    }
    if (!info.hgv) return;
    if (hgv_cap_) {
      if (g.pass_kmh > 0 && CapFactor(g, info) != info.sf0)
        libsumo::Vehicle::setSpeedFactor(id, CapFactor(g, info));
    } else if (g.hgv_ratio != 1.0) {
      libsumo::Vehicle::setSpeedFactor(id, info.sf0 * g.hgv_ratio);
    }
    g.zone_hgv.push_back(h);
  }

  std::array<config::LimitGroup, acoustics::kCategories> groups_;
  std::function<std::optional<acoustics::Category>(std::string_view)> category_of_;
  bool gantry_mode_ = false, hgv_cap_ = false;  // control::ActuationSpec
  double lane_kmh_;                             // E1/E2 lane limit as SUMO built it (gantry mode)
  double ts_;                                   // SUMO's TS: DELTA_T (integer ms) / 1000
  double time_s_ = 0;
  std::uint64_t tick_ = 0;
  std::vector<Gantry> gantries_;
  std::vector<CountSectionState> counts_;
  struct MainlineEdgeLanes {
    std::string edge;
    std::vector<std::string> lanes;
  };
  std::vector<MainlineEdgeLanes> mainline_;
  std::unordered_map<std::string, int> handle_of_;  // vehicles from first sight to arrival
  std::vector<Info> info_;                          // by handle
  std::vector<std::string> names_;                  // by handle
  Counters counters_;
  Status deferred_;
};

}  // namespace

Result<std::unique_ptr<Simulator>> StartSumo(const SumoStartOptions& o) {
  // SUMO resolves the files a .sumocfg names against the configuration's absolute path and
  // then splits list options at ',': a ',' anywhere in the output folder's path would break
  // them. So SUMO is started from the configuration's folder with relative names, and the
  // working directory is restored at once (SUMO reads every input file during start; the
  // configuration names no output file).
  const std::filesystem::path config_path(o.config_file);
  const int cwd_fd = ::open(".", O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (cwd_fd < 0)
    return Status::IoError(std::string("cannot open the working directory: ") +
                           std::strerror(errno));
  const std::string config_dir = config_path.parent_path().string();
  if (!config_dir.empty() && ::chdir(config_dir.c_str()) != 0) {
    const int err = errno;
    ::close(cwd_fd);
    return Status::IoError(fmt::format("{}: cannot enter: {}", config_dir, std::strerror(err)));
  }
  struct RestoreCwd {
    int fd;
    ~RestoreCwd() {
      if (::fchdir(fd) != 0) std::abort();  // the process would write in the wrong place
      ::close(fd);
    }
  } restore{cwd_fd};
  std::vector<std::string> args = {"sumo",
                                   "-c",
                                   config_path.filename().string(),
                                   "--seed",
                                   std::to_string(o.seed),
                                   "--step-length",
                                   fmt::format("{}", o.step_length_s),
                                   "--no-step-log",
                                   "true",
                                   "--no-warnings",
                                   "true",
                                   "--duration-log.disable",
                                   "true",
                                   "--xml-validation",
                                   "never"};
  args.insert(args.end(), o.extra_args.begin(), o.extra_args.end());
  std::ios saved(nullptr);
  saved.copyfmt(std::cout);
  double lane_kmh = 0;
  try {
    libsumo::Simulation::start(args);
    std::cout.copyfmt(saved);
    if (o.gantries.empty()) throw libsumo::TraCIException("no gantry zones given");
    for (const GantryZoneEdges& z : o.gantries) {
      if (z.e1.empty() || z.e2.empty()) throw libsumo::TraCIException("a gantry without E1 or E2");
      for (const std::string& edge : z.e1) libsumo::Edge::getLaneNumber(edge);
      for (const std::string& edge : z.e2) libsumo::Edge::getLaneNumber(edge);
      for (const std::string& loop : z.end_loops) libsumo::InductionLoop::getPosition(loop);
    }
    for (const std::vector<std::string>& loops : o.count_loops)
      for (const std::string& loop : loops) libsumo::InductionLoop::getPosition(loop);
    for (const std::string& edge : o.mainline) libsumo::Edge::getLaneNumber(edge);  // ctor reads
    lane_kmh = libsumo::Lane::getMaxSpeed(o.gantries.front().e1.front() + "_0") * 3.6;
  } catch (const std::exception& e) {
    std::cout.copyfmt(saved);
    try {
      libsumo::Simulation::close();
    } catch (...) {
    }
    return Status::External(
        fmt::format("SUMO failed to start with {}: {}", o.config_file, e.what()));
  }
  return std::unique_ptr<Simulator>(std::make_unique<SumoSimulator>(o, lane_kmh));
}

}  // namespace noisevsl::sim
