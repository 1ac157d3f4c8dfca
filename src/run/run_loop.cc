// The SUMO-independent run loop of one (scenario, seed): see run_loop.h for the phases.
#include "noisevsl/run/run_loop.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>

#include "noisevsl/acoustics/levels.h"
#include "noisevsl/common/time_grid.h"
#include "noisevsl/control/controller.h"
#include "noisevsl/control/target.h"
#include "noisevsl/run/cancel.h"
#include "noisevsl/run/limit_policy.h"
#include "noisevsl/traffic/estimator.h"

namespace noisevsl::run {

acoustics::ReceiverPosition ReceiverAtE2Midpoint(const sim::CorridorGeometry& geometry,
                                                 double offset_m, double height_m) {
  return {0.5 * (geometry.e2_start_m + geometry.e2_end_m), geometry.centreline_y_m - offset_m,
          height_m};
}

std::vector<LoopReceiver> ReceiversOf(const config::Scenario& sc,
                                      const sim::CorridorGeometry& geometry) {
  std::vector<LoopReceiver> out;
  for (config::ReceiverSpec rs : config::EvaluationReceivers(sc.evaluation)) {
    // The midpoint as ReceiverAtE2Midpoint computes it (same bits as the paper's receiver).
    const double x_m = rs.along_m ? geometry.e2_start_m + *rs.along_m
                                  : 0.5 * (geometry.e2_start_m + geometry.e2_end_m);
    if (!rs.along_m) rs.along_m = 0.5 * (geometry.e2_end_m - geometry.e2_start_m);
    LoopReceiver r;
    r.position = {x_m, geometry.centreline_y_m - rs.offset_m, rs.height_m};
    r.mirror = rs.left;
    r.mirror_y_m = geometry.centreline_y_m;
    r.spec = rs;
    out.push_back(r);
  }
  return out;
}

acoustics::RoadSite RoadSiteOf(const config::Scenario& sc, const sim::CorridorGeometry& geometry) {
  acoustics::RoadSite road;
  road.site = sc.acoustics.propagation;
  const int lanes = sc.layout.gantries.front().lanes;  // the first gantry's, as the receivers
  const double w = sc.layout.lane_width_m;
  for (int k = 0; k < lanes; ++k) {
    road.lane_y_m.push_back(geometry.centreline_y_m + (k + 0.5 - 0.5 * lanes) * w);
  }
  road.road_edge_y_m = geometry.centreline_y_m - 0.5 * lanes * w;
  road.x_min_m = geometry.e2_start_m - kRoadSiteMarginM;
  road.x_max_m = geometry.e2_end_m + kRoadSiteMarginM;
  return road;
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kProgressEveryS = 600;
// The gantry beside whose E2 the receivers stand, and whose zone the run-level metrics
// (run.json's top level, stability_e1.csv) are: the first.
constexpr std::size_t kFirstGantry = 0;

// Per-vehicle state for the mobility accounting, by simulator handle (handles are dense
// small integers in both simulators; a handle outside [0, kMaxHandles) is ignored).
class MobilityTracker {
 public:
  static constexpr std::size_t kMaxHandles = 1 << 24;
  // Accounts into `zone` (its mobility sized P + 1) for a zone of length_m (E1 + E2).
  MobilityTracker(double length_m, const control::ControlSpec& control, ZoneAccounts* zone)
      : groups_(control.groups), zone_(zone) {
    const control::StageSpec s0 = control.stages.front();
    zone->free_flow_s = {length_m / (s0.pass_kmh / 3.6),
                         length_m / (std::min(s0.pass_kmh, s0.hgv_kmh) / 3.6)};
  }
  // Vehicles seen now (E1 every step, E2 at samples): first sight on E1, stops.
  void Observe(double t, const std::vector<traffic::VehicleSample>& vehicles) {
    for (const traffic::VehicleSample& v : vehicles) {
      if (v.handle < 0 || static_cast<std::size_t>(v.handle) >= kMaxHandles) continue;
      const auto h = static_cast<std::size_t>(v.handle);
      if (h >= state_.size()) state_.resize(std::max(h + 1, state_.size() * 2));
      State& s = state_[h];
      if (s.group < 0) {
        s.group = groups_[acoustics::Index(v.category)] == traffic::LimitGroup::kHgv ? kGroupHgv
                                                                                     : kGroupCar;
        s.first_s = t;  // first seen: on E1 for every vehicle that entered the zone on E1
      }
      const bool below = v.speed_mps * 3.6 < kStopSpeedKmh;
      if (below && !s.below) ++s.stops;
      s.below = below;
    }
  }
  // Vehicles that left E2 at time t.
  void Exits(double t, const std::vector<int>& handles, bool evaluated, std::size_t period,
             double discard_s) {
    const std::size_t P = zone_->mobility.size() - 1;
    for (int hi : handles) {
      if (hi < 0 || static_cast<std::size_t>(hi) >= state_.size()) continue;
      State& s = state_[static_cast<std::size_t>(hi)];
      if (s.group < 0 || s.done) continue;
      s.done = true;
      if (!evaluated) continue;
      const bool passage = s.first_s >= discard_s;
      const double tt = t - s.first_s;
      const double delay = tt - zone_->free_flow_s[static_cast<std::size_t>(s.group)];
      for (std::size_t q : {period, P}) {
        for (int g : {s.group, kGroupAll}) {
          MobilityAcc& m = zone_->mobility[q][static_cast<std::size_t>(g)];
          ++m.exits;
          if (!passage) continue;
          ++m.passages;
          m.travel_time_sum_s += tt;
          m.delay_sum_s += delay;
          m.travel_times_s.push_back(tt);
          m.stops += s.stops;
        }
      }
    }
  }

 private:
  struct State {
    double first_s = 0;
    std::int32_t stops = 0;
    std::int32_t group = -1;  // -1: not seen
    bool below = false, done = false;
  };
  traffic::LimitGroups groups_;
  ZoneAccounts* zone_;
  std::vector<State> state_;
};

// The loop's time grid in steps (checked at load: config's time-grid check,
// common/time_grid.h).
struct Grid {
  double dt_s = 0, discard_s = 0, clock0_s = 0;
  std::int64_t sample_steps = 0, control_steps = 0, progress_steps = 0, end_steps = 0;
  std::size_t window_samples = 0;
};

Result<Grid> GridOf(const config::Scenario& sc) {
  const config::EvaluationSpec& ev = sc.evaluation;
  Grid g;
  g.dt_s = ev.step_length_s;
  g.sample_steps = WholeSteps(ev.sample_interval_s, g.dt_s);
  g.control_steps = WholeSteps(sc.control.interval_s, g.dt_s);
  g.progress_steps = std::max<std::int64_t>(1, WholeSteps(kProgressEveryS, g.dt_s));
  const std::int64_t window = WholeSteps(ev.leq_window_s, ev.sample_interval_s);
  if (g.sample_steps == 0 || g.control_steps == 0 || window == 0) {
    return Status::Internal(fmt::format(
        "RunLoop: a time grid LoadScenario refuses (evaluation.step_length_s = {}, "
        "evaluation.sample_interval_s = {}, control.interval_s = {}, evaluation.leq_window_s = {})",
        g.dt_s, ev.sample_interval_s, sc.control.interval_s, ev.leq_window_s));
  }
  g.window_samples = static_cast<std::size_t>(window);
  g.end_steps = static_cast<std::int64_t>(std::llround(ev.duration_h * 3600.0 / g.dt_s));
  g.discard_s = ev.discard_h * 3600.0;
  g.clock0_s = ev.start_h * 3600.0;
  return g;
}

// The control parameters with L̄_p resolved (spec.period_means_dba over the configuration),
// and the target when every period has its mean.
struct Target {
  control::ControlSpec control;
  std::optional<std::vector<double>> means;
  std::optional<control::TargetProfile> profile;
};

Result<Target> TargetOf(const LoopSpec& spec) {
  Target out{spec.scenario->control, std::nullopt, std::nullopt};
  std::vector<control::PeriodSpec>& periods = out.control.target.periods;
  if (!spec.period_means_dba.empty()) {
    if (spec.period_means_dba.size() != periods.size()) {
      return Status::InvalidInput(
          fmt::format("period means: expected {} values (one per control.target.periods), got {}",
                      periods.size(), spec.period_means_dba.size()));
    }
    for (std::size_t p = 0; p < periods.size(); ++p)
      periods[p].mean_level_dba = spec.period_means_dba[p];
  }
  std::vector<double> means;
  for (const control::PeriodSpec& p : periods) {
    if (!p.mean_level_dba) break;
    means.push_back(*p.mean_level_dba);
  }
  if (means.size() != periods.size()) {
    if (spec.run->kind != config::ScenarioKind::kController) return out;
    return Status::InvalidInput(fmt::format(
        "scenario {}: the controller needs a mean level L̄_p for every period of "
        "control.target.periods "
        "(give mean_level_dba in the configuration, --period-means, or run the calibration first)",
        spec.run->name));
  }
  auto profile = control::TargetProfile::Create(out.control.target, means);
  if (!profile.ok()) return profile.status();
  out.profile = std::move(profile).value();
  out.means = std::move(means);
  return out;
}

// One receiver as the loop samples it.
struct ReceiverState {
  acoustics::Receiver receiver;
  bool mirror = false;
  acoustics::SlidingLeq window;  // the moving Leq of the series (evaluation.leq_window_s)
};

// One gantry: what it senses, decides and shows.
struct GantryState {
  std::unique_ptr<LimitPolicy> policy;
  traffic::WindowEstimator estimator;
  Aspect shown;
};

// One gantry's zone as the loop accounts it (into GantryTrack::zone).
struct ZoneState {
  ZoneState(const traffic::LimitGroups& groups, double length_m, const control::ControlSpec& c,
            ZoneAccounts* accounts)
      : stability(groups), mobility(length_m, c, accounts) {}
  traffic::StabilityTracker stability;
  MobilityTracker mobility;
  sim::ZoneTotals prev{};
  std::array<MeanAcc, 3> interval_speed{};  // E2 speeds of the current control interval
};

class Loop {
 public:
  Loop(sim::Simulator* sim, const LoopSpec& spec, Grid grid, Target target)
      : sim_(sim),
        spec_(spec),
        sc_(*spec.scenario),
        grid_(grid),
        target_(std::move(target)),
        P_(target_.control.target.periods.size()) {}

  Status Prepare();
  Result<RunResult> Run();

 private:
  [[nodiscard]] std::size_t PeriodAt(double clock_s) const {
    return static_cast<std::size_t>(control::PeriodIndex(target_.control.target, clock_s));
  }
  [[nodiscard]] int GroupOf(acoustics::Category c) const {
    return target_.control.groups[acoustics::Index(c)] == traffic::LimitGroup::kHgv ? kGroupHgv
                                                                                    : kGroupCar;
  }
  Status PrepareReceivers();
  Status PrepareGantries();
  void InitResult();
  void Sense();
  void AccountE1(std::size_t g, double t, bool evaluated, std::size_t period);
  void AccountSample(std::size_t g, double t, bool evaluated, std::size_t period);
  void AccountReceivers(double t, bool evaluated, std::size_t period);
  void AccountAir(std::size_t g, bool evaluated, std::size_t period);
  void AccountCounts(double t);
  void AccountRoad(double t, bool evaluated, std::size_t period);
  Status Control(double t, bool evaluated);
  ControlRow Row(const traffic::TrafficState& state, double t, double clock_s) const;
  Status Actuate(std::size_t gantry, const Aspect& aspect, double t, double clock_s);
  void Finish();

  sim::Simulator* sim_;
  const LoopSpec& spec_;
  const config::Scenario& sc_;
  Grid grid_;
  Target target_;
  std::size_t P_;
  RunResult rec_;
  std::vector<LoopReceiver> loop_receivers_;
  std::vector<ReceiverState> receivers_;
  bool any_mirror_ = false;
  double mirror_y_m_ = 0;
  std::vector<GantryState> gantries_;
  std::vector<ZoneState> zones_;  // by gantry
  // Buffers reused every step.
  std::vector<traffic::Observation> entries_;
  std::vector<acoustics::Category> passages_;
  std::vector<sim::EdgeState> edges_;
  // The space–time interval being summed: per edge Σ vehicles and Σ vehicles × speed.
  std::vector<double> st_vehicles_, st_vehicle_speed_;
  int st_samples_ = 0;
  double st_interval_s_ = kSpaceTimeIntervalS, st_next_s_ = kSpaceTimeIntervalS;
  std::vector<int> exits_, e2_exits_;
  std::vector<traffic::VehicleSample> on_e1_, on_e2_;
  std::vector<acoustics::PointSource> sources_, mirrored_;
};

Status Loop::PrepareReceivers() {
  loop_receivers_ = spec_.receivers;
  if (loop_receivers_.empty()) {
    LoopReceiver paper;
    paper.spec.name = "paper";
    paper.position = spec_.receiver;
    loop_receivers_.push_back(paper);
  }
  const config::EvaluationSpec& ev = sc_.evaluation;
  const bool cnossos = sc_.acoustics.propagation.model == acoustics::ReceiverModel::kCnossos;
  for (const LoopReceiver& lr : loop_receivers_) {
    auto r = cnossos ? acoustics::Receiver::CreateCnossos(*spec_.model, lr.position,
                                                          ev.source_height_m, spec_.road)
                     : acoustics::Receiver::Create(*spec_.model, lr.position, ev.source_height_m);
    if (!r.ok()) return r.status();
    receivers_.push_back(
        {std::move(r).value(), lr.mirror, acoustics::SlidingLeq(grid_.window_samples)});
    any_mirror_ = any_mirror_ || lr.mirror;
  }
  mirror_y_m_ = loop_receivers_.front().mirror_y_m;  // the centreline, alike for all
  return Status::Ok();
}

// One gantry per gantry of the layout, each with its own estimator and policy.
Status Loop::PrepareGantries() {
  const std::vector<network::GantryLayout>& layout = sc_.layout.gantries;
  if (layout.empty() || layout.size() != sim_->gantry_count()) {
    return Status::Internal(fmt::format("RunLoop: the layout has {} gantries, the simulator {}",
                                        layout.size(), sim_->gantry_count()));
  }
  for (const network::GantryLayout& gl : layout) {
    auto est = traffic::WindowEstimator::Create(target_.control.window_s);
    if (!est.ok()) return est.status();
    auto policy =
        MakeLimitPolicy(*spec_.run, target_.control, *spec_.model, target_.profile, gl.lanes);
    if (!policy.ok()) return policy.status();
    GantryState g{std::move(policy).value(), std::move(est).value(), {}};
    g.shown = g.policy->Initial(grid_.clock0_s);
    gantries_.push_back(std::move(g));
  }
  return Status::Ok();
}

void Loop::InitResult() {
  const control::ControlSpec& control = target_.control;
  rec_.scenario_name = spec_.run->name;
  rec_.controller = spec_.run->kind == config::ScenarioKind::kController;
  rec_.num_stages = static_cast<int>(control.stages.size());
  for (const auto& p : control.target.periods) rec_.period_names.push_back(p.name);
  rec_.period_means_dba = target_.means;
  rec_.receiver_model = receivers_.front().receiver.model();
  const bool paper_too = rec_.receiver_model != acoustics::ReceiverModel::kPaper;
  const auto rows = static_cast<std::size_t>(grid_.end_steps / grid_.sample_steps + 1);
  for (const LoopReceiver& lr : loop_receivers_) {
    rec_.receiver_specs.push_back(lr.spec);
    ReceiverTrack tr;
    tr.rows.reserve(rows);
    tr.leq.assign(P_ + 1, {});
    if (paper_too) tr.leq_paper.assign(P_ + 1, {});
    rec_.receivers.push_back(std::move(tr));
  }
  rec_.per_gantry = sc_.layout.kind != network::NetworkKind::kCorridor;
  for (std::size_t g = 0; g < gantries_.size(); ++g) {
    GantryTrack tr;
    tr.name = sc_.layout.gantries[g].name;
    tr.control.reserve(static_cast<std::size_t>(grid_.end_steps / grid_.control_steps + 1));
    tr.stage_intervals.assign(
        P_, std::vector<std::int64_t>(static_cast<std::size_t>(rec_.num_stages), 0));
    tr.transitions.assign(P_, 0);
    tr.zone.speed_kmh.assign(P_ + 1, {});
    tr.zone.mobility.assign(P_ + 1, {});
    tr.zone.air.assign(P_ + 1, {});
    rec_.gantries.push_back(std::move(tr));
  }
  zones_.reserve(gantries_.size());  // they point into rec_.gantries, complete now
  for (std::size_t g = 0; g < gantries_.size(); ++g) {
    const network::GantryLayout& gl = sc_.layout.gantries[g];
    zones_.emplace_back(target_.control.groups, gl.e1.length_m + gl.e2.length_m, target_.control,
                        &rec_.gantries[g].zone);
  }
  const auto hours = static_cast<std::size_t>(
      std::ceil(static_cast<double>(grid_.end_steps) * grid_.dt_s / 3600.0 - 1e-9));
  for (const network::CountSection& c : sc_.layout.counts)
    rec_.counts.push_back(
        {c.name, c.at_m, std::vector<std::int64_t>(hours, 0), std::vector<std::int64_t>(hours, 0)});
  if (rec_.per_gantry) {
    rec_.road.assign(P_ + 1, {});
    st_interval_s_ = std::max(kSpaceTimeIntervalS, sc_.evaluation.sample_interval_s);
    st_next_s_ = st_interval_s_;
    st_vehicles_.assign(sc_.layout.mainline.size(), 0.0);
    st_vehicle_speed_.assign(sc_.layout.mainline.size(), 0.0);
  }
  rec_.sample_interval_s = sc_.evaluation.sample_interval_s;
  rec_.indicators = sc_.evaluation.indicators;
  rec_.evaluated_s.assign(P_ + 1, 0.0);
  entries_.reserve(256);
  exits_.reserve(64);
  on_e1_.reserve(512);
  on_e2_.reserve(512);
  sources_.reserve(512);
}

Status Loop::Prepare() {
  NOISEVSL_RETURN_IF_ERROR(PrepareReceivers());
  NOISEVSL_RETURN_IF_ERROR(PrepareGantries());
  InitResult();
  // The initial aspect of every gantry (t = 0).
  for (std::size_t g = 0; g < gantries_.size(); ++g) {
    const Aspect a = gantries_[g].shown;
    NOISEVSL_RETURN_IF_ERROR(sim_->SetLimits(g, a.limits.pass_kmh, a.limits.hgv_kmh));
    rec_.gantries[g].limit_changes.push_back(
        {0.0, grid_.clock0_s, a.stage, a.limits.pass_kmh, a.limits.hgv_kmh});
  }
  return Status::Ok();
}

// sense: passages at each gantry's E1 entrance, into that gantry's estimator.
void Loop::Sense() {
  for (std::size_t g = 0; g < gantries_.size(); ++g) {
    entries_.clear();
    sim_->TakeE1Entries(g, &entries_);
    for (const traffic::Observation& o : entries_) gantries_[g].estimator.Add(o);
  }
}

// account: stability and mobility on a gantry's E1 (every step), passages out of its E2.
void Loop::AccountE1(std::size_t g, double t, bool evaluated, std::size_t period) {
  ZoneState& z = zones_[g];
  sim_->VehiclesOn(g, sim::Zone::kE1, &on_e1_);
  z.stability.Observe(t, on_e1_);
  z.mobility.Observe(t, on_e1_);
  e2_exits_.clear();
  sim_->TakeE2Exits(g, &e2_exits_);
  z.mobility.Exits(t, e2_exits_, evaluated, period, grid_.discard_s);
  exits_.clear();
  sim_->TakeE1Exits(g, &exits_);
  for (int h : exits_) z.stability.Finish(h, z.stability.EntryTime(h) >= grid_.discard_s);
  z.stability.DropStale();
}

// account: a gantry's E2 speeds (every sample_interval_s); beside the first, every receiver.
void Loop::AccountSample(std::size_t g, double t, bool evaluated, std::size_t period) {
  ZoneState& z = zones_[g];
  sim_->VehiclesOn(g, sim::Zone::kE2, &on_e2_);
  z.mobility.Observe(t, on_e2_);
  if (g == kFirstGantry) AccountReceivers(t, evaluated, period);
  if (!evaluated) return;
  ZoneAccounts& acc = rec_.gantries[g].zone;
  for (const traffic::VehicleSample& v : on_e2_) {
    const double kmh = v.speed_mps * 3.6;
    if (g == kFirstGantry && kmh < acoustics::kCnossosSpeedFloorKmh) ++rec_.clamped_speeds;
    const int k = GroupOf(v.category);
    for (std::size_t q : {period, P_}) {
      acc.speed_kmh[q][k].Add(kmh);
      acc.speed_kmh[q][kGroupAll].Add(kmh);
    }
    z.interval_speed[k].Add(kmh);
    z.interval_speed[kGroupAll].Add(kmh);
  }
}

// account: every receiver, from the first gantry's E2 vehicles of this sample (on_e2_).
void Loop::AccountReceivers(double t, bool evaluated, std::size_t period) {
  sources_.clear();
  for (const traffic::VehicleSample& v : on_e2_)
    sources_.push_back({v.category, v.x_m, v.y_m, v.speed_mps});
  if (any_mirror_) {
    mirrored_ = sources_;
    for (acoustics::PointSource& m : mirrored_) m.y_m = 2 * mirror_y_m_ - m.y_m;
  }
  const double clock = grid_.clock0_s + t;
  for (std::size_t i = 0; i < receivers_.size(); ++i) {
    ReceiverState& r = receivers_[i];
    const acoustics::ReceiverSample s = r.receiver.Sample(r.mirror ? mirrored_ : sources_);
    r.window.Add(s.lp_dba);
    if (!evaluated) continue;
    ReceiverTrack& tr = rec_.receivers[i];
    tr.rows.push_back({t, clock, s.lp_dba, r.window.LeqDb(), s.vehicles});
    for (std::size_t q : {period, P_}) {
      tr.leq[q].Add(s.lp_dba);
      if (!tr.leq_paper.empty()) tr.leq_paper[q].Add(s.lp_paper_dba);
    }
  }
}

// account: a gantry's air (the simulator's E1 + E2 totals; SUMO reads them with the E2
// samples); the evaluated time once per step (with the first gantry).
void Loop::AccountAir(std::size_t g, bool evaluated, std::size_t period) {
  ZoneState& zs = zones_[g];
  const sim::ZoneTotals z = sim_->zone_totals(g);
  if (evaluated) {
    for (std::size_t q : {period, P_}) {
      AirAcc& a = rec_.gantries[g].zone.air[q];
      a.co2_mg += z.co2_mg - zs.prev.co2_mg;
      a.nox_mg += z.nox_mg - zs.prev.nox_mg;
      a.pm10_mg += z.pm10_mg - zs.prev.pm10_mg;
      a.vehicle_m += z.vehicle_m - zs.prev.vehicle_m;
      if (g == kFirstGantry) rec_.evaluated_s[q] += grid_.dt_s;
    }
  }
  zs.prev = z;
}

// The observed part of a control row: flows, the indicator at the observed speeds, target.
// account: the vehicles crossing each count section in the step that ended at t, into the
// simulated hour of that step.
void Loop::AccountCounts(double t) {
  const auto hour = static_cast<std::size_t>((t - 0.5 * grid_.dt_s) / 3600.0);
  for (std::size_t c = 0; c < rec_.counts.size() && c < sim_->count_sections(); ++c) {
    sim_->TakePassages(c, &passages_);
    results::SectionCount& sc = rec_.counts[c];
    if (hour >= sc.car.size()) continue;
    for (const acoustics::Category cat : passages_) {
      const bool hgv = target_.control.groups[static_cast<std::size_t>(acoustics::Index(cat))] ==
                       traffic::LimitGroup::kHgv;
      ++(hgv ? sc.hgv : sc.car)[hour];
    }
  }
}

// account: a road's mainline at a sample, into the space–time interval and, evaluated, the
// road-wide totals of the period and of the 24 h.
void Loop::AccountRoad(double t, bool evaluated, std::size_t period) {
  sim_->MainlineState(&edges_);
  const double dt = sc_.evaluation.sample_interval_s;
  for (std::size_t e = 0; e < edges_.size() && e < st_vehicles_.size(); ++e) {
    const sim::EdgeState& s = edges_[e];
    st_vehicles_[e] += s.vehicles;
    st_vehicle_speed_[e] += s.vehicles * s.mean_speed_mps;
    if (!evaluated) continue;
    for (const std::size_t p : {period, P_}) {
      rec_.road[p].vehicle_m += s.vehicles * s.mean_speed_mps * dt;
      rec_.road[p].vehicle_s += s.vehicles * dt;
      rec_.road[p].co2_mg += s.co2_mg_per_s * dt;
    }
  }
  ++st_samples_;
  if (t + 1e-9 < st_next_s_) return;
  for (std::size_t e = 0; e < st_vehicles_.size(); ++e) {
    const double n = st_vehicles_[e];
    const network::MainlineEdge& edge = sc_.layout.mainline[e];
    rec_.spacetime.push_back({t, grid_.clock0_s + t, edge.start_m, edge.end_m, n / st_samples_,
                              n > 0 ? 3.6 * st_vehicle_speed_[e] / n : kNaN});
    st_vehicles_[e] = st_vehicle_speed_[e] = 0;
  }
  st_samples_ = 0;
  st_next_s_ += st_interval_s_;
}

ControlRow Loop::Row(const traffic::TrafficState& state, double t, double clock_s) const {
  ControlRow row{};
  row.time_s = t;
  row.clock_s = clock_s;
  row.period = static_cast<int>(PeriodAt(clock_s));
  std::array<acoustics::CategoryFlow, acoustics::kCategories> flows{};
  std::size_t nf = 0;
  for (acoustics::Category c : acoustics::kAllCategories) {
    const traffic::CategoryState& cs = state.categories[acoustics::Index(c)];
    row.flow_vph[acoustics::Index(c)] = cs.flow_vph;
    if (cs.count > 0) flows[nf++] = {c, cs.flow_vph, cs.mean_speed_kmh};
  }
  row.indicator_obs_dba = spec_.model->LineLwATotal(std::span(flows.data(), nf));
  row.target_dba = target_.profile ? target_.profile->TargetDba(clock_s) : kNaN;
  return row;
}

// actuate: the simulator and limits.csv follow a gantry's aspect when it changes.
Status Loop::Actuate(std::size_t gantry, const Aspect& aspect, double t, double clock_s) {
  NOISEVSL_RETURN_IF_ERROR(sim_->SetLimits(gantry, aspect.limits.pass_kmh, aspect.limits.hgv_kmh));
  rec_.gantries[gantry].limit_changes.push_back(
      {t, clock_s, aspect.stage, aspect.limits.pass_kmh, aspect.limits.hgv_kmh});
  gantries_[gantry].shown = aspect;
  return Status::Ok();
}

// estimate → decide → actuate, every control interval, for every gantry.
Status Loop::Control(double t, bool evaluated) {
  const double clock = grid_.clock0_s + t;
  for (std::size_t g = 0; g < gantries_.size(); ++g) {
    GantryState& gs = gantries_[g];
    const traffic::TrafficState state = gs.estimator.Estimate(t);
    ControlRow row = Row(state, t, clock);
    const PolicyDecision d = gs.policy->Decide(state, t, clock);
    row.indicator_dba = d.indicator_dba;
    row.desired_stage = d.desired_stage;
    row.active_stage = d.aspect.stage;
    row.persistence_count = d.persistence_count;
    row.reason = d.reason;
    row.pass_kmh = d.aspect.limits.pass_kmh;
    row.hgv_kmh = d.aspect.limits.hgv_kmh;
    for (std::size_t k = 0; k < 3; ++k) row.speed_e2_kmh[k] = zones_[g].interval_speed[k].Mean();
    zones_[g].interval_speed = {};
    const bool changed = AspectChanged(d.aspect, gs.shown);
    if (changed) NOISEVSL_RETURN_IF_ERROR(Actuate(g, d.aspect, t, clock));
    if (!evaluated) continue;
    GantryTrack& tr = rec_.gantries[g];
    const auto p = static_cast<std::size_t>(row.period);
    if (row.active_stage >= 0) ++tr.stage_intervals[p][static_cast<std::size_t>(row.active_stage)];
    if (changed) ++tr.transitions[p];
    tr.control.push_back(row);
  }
  const sim::Counters c = sim_->counters();
  if (c.teleports > sc_.experiment.max_teleports) {
    return Status::External(fmt::format(
        "teleport storm: {} teleports by t = {:.0f} s, more than experiment.max_teleports = {} "
        "(demand too high for the corridor, or a broken network)",
        c.teleports, t, sc_.experiment.max_teleports));
  }
  return Status::Ok();
}

void Loop::Finish() {
  rec_.counters = sim_->counters();
  for (std::size_t g = 0; g < zones_.size(); ++g) {
    ZoneAccounts& acc = rec_.gantries[g].zone;
    acc.stability_car = zones_[g].stability.Summary(traffic::LimitGroup::kPassenger);
    acc.stability_hgv = zones_[g].stability.Summary(traffic::LimitGroup::kHgv);
  }
  // The run level: the first gantry's zone (its per-vehicle stability records too).
  const ZoneAccounts& first = rec_.gantries[kFirstGantry].zone;
  rec_.stability = zones_[kFirstGantry].stability.records();
  rec_.stability_names.reserve(rec_.stability.size());
  for (const traffic::VehicleStability& v : rec_.stability)
    rec_.stability_names.push_back(sim_->VehicleName(v.handle));
  rec_.stability_car = first.stability_car;
  rec_.stability_hgv = first.stability_hgv;
  rec_.speed_kmh = first.speed_kmh;
  rec_.mobility = first.mobility;
  rec_.air = first.air;
  rec_.free_flow_s = first.free_flow_s;
  rec_.sim_time_s = static_cast<double>(grid_.end_steps) * grid_.dt_s;
}

Result<RunResult> Loop::Run() {
  for (std::int64_t n = 1; n <= grid_.end_steps; ++n) {
    NOISEVSL_RETURN_IF_ERROR(sim_->Step());
    const double t = static_cast<double>(n) * grid_.dt_s;
    const bool evaluated = t > grid_.discard_s + 1e-9;
    const std::size_t period = PeriodAt(grid_.clock0_s + t);
    Sense();
    const bool sample = n % grid_.sample_steps == 0;
    for (std::size_t g = 0; g < gantries_.size(); ++g) {
      AccountE1(g, t, evaluated, period);
      if (sample) AccountSample(g, t, evaluated, period);
      AccountAir(g, evaluated, period);
    }
    if (sample && rec_.per_gantry) AccountRoad(t, evaluated, period);
    AccountCounts(t);
    if (n % grid_.control_steps == 0) NOISEVSL_RETURN_IF_ERROR(Control(t, evaluated));
    if (n % grid_.progress_steps == 0) {
      if (spec_.progress) spec_.progress(t / 3600.0);
      if (CancelRequested()) {
        return Status::Cancelled(fmt::format("run stopped by a signal at t = {:.0f} s", t));
      }
    }
  }
  Finish();
  return std::move(rec_);
}

}  // namespace

double MeanAcc::Mean() const { return n > 0 ? sum / static_cast<double>(n) : kNaN; }

Result<RunResult> RunLoop(sim::Simulator& simulator, const LoopSpec& spec) {
  auto grid = GridOf(*spec.scenario);
  if (!grid.ok()) return grid.status();
  auto target = TargetOf(spec);
  if (!target.ok()) return target.status();
  Loop loop(&simulator, spec, *grid, std::move(target).value());
  NOISEVSL_RETURN_IF_ERROR(loop.Prepare());
  return loop.Run();
}

}  // namespace noisevsl::run
