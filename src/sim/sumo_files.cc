#include "noisevsl/sim/sumo_files.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "noisevsl/common/clock.h"
#include "noisevsl/common/env.h"
#include "noisevsl/common/subprocess.h"
#include "noisevsl/network/od.h"
#include "noisevsl/sim/network_xml.h"

namespace noisevsl::sim {
namespace {

constexpr const char* kNodes = "corridor.nod.xml";
constexpr const char* kEdges = "corridor.edg.xml";
constexpr const char* kConnections = "corridor.con.xml";
constexpr const char* kNet = "corridor.net.xml";
constexpr const char* kRoutes = "demand.rou.xml";
constexpr const char* kVtypes = "vtypes.add.xml";
constexpr const char* kDetectors = "detectors.add.xml";
constexpr const char* kConfig = "corridor.sumocfg";
constexpr const char* kReplayVss = "replay_vss.add.xml";
constexpr const char* kReplayConfig = "replay.sumocfg";
// demand.arrivals = "poisson": the largest per-second insertion probability of one flow.
constexpr double kMaxArrivalProbability = 0.1;

std::string Join(const std::string& dir, const char* name) {
  if (dir.empty()) return name;
  return dir.back() == '/' ? dir + name : dir + "/" + name;
}

// corridor.sumocfg and replay.sumocfg: file names relative to the folder.
// `inputs`: where the network, routes and fleet are, relative to the folder of the .sumocfg
// ("" = the same folder, "../../../sumo/" for a run's replay of an experiment's files).
std::string ConfigXml(const char* name, const std::string& inputs,
                      const std::string& additional_files, double end_s, double step_length_s) {
  return fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<!-- noisevsl corridor; view with: sumo-gui -c {} (SUMO_HOME=/usr/share/sumo) -->\n"
      "<configuration>\n"
      "    <input>\n"
      "        <net-file value=\"{}\"/>\n"
      "        <additional-files value=\"{}\"/>\n"
      "        <route-files value=\"{}\"/>\n"
      "    </input>\n"
      "    <time>\n"
      "        <begin value=\"0\"/>\n"
      "        <end value=\"{}\"/>\n"
      "        <step-length value=\"{}\"/>\n"
      "    </time>\n"
      "</configuration>\n",
      name, inputs + kNet, additional_files, inputs + kRoutes, end_s, step_length_s);
}

// The additional files of a .sumocfg: the fleet, and a road's detectors; `inputs` as in
// ConfigXml.
std::string AdditionalFiles(const SumoFiles& files, const std::string& inputs) {
  return files.detectors ? fmt::format("{}{},{}{}", inputs, kVtypes, inputs, kDetectors)
                         : inputs + kVtypes;
}

bool ValidId(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

// Runs argv[0] (PATH search) with stdout+stderr captured (bounded), under the tool time
// limit and interruptible (common/subprocess.h); returns the exit status.
Result<int> RunCapture(const std::vector<std::string>& args, std::string& output,
                       const std::string& cwd = "") {
  ToolRun run;
  run.argv = args;
  run.cwd = cwd;
  // The child gets SUMO_HOME if the caller has none (netconvert looks for its schemas there).
  run.default_env = {"SUMO_HOME=/usr/share/sumo"};
  run.not_found_hint = "(is SUMO installed and on PATH?)";
  Result<ToolResult> r = RunTool(run);
  if (!r.ok()) return r.status();
  output = std::move(r->output);
  return r->exit_code;
}

// A private folder for netconvert's output inside `dir` (mkdtemp: a new name, mode 0700),
// so netconvert never writes through a name someone could plant in a shared folder.
Result<std::string> PrivateTempDir(const std::string& dir) {
  std::string tmpl = Join(dir, ".netconvert-XXXXXX");
  if (::mkdtemp(tmpl.data()) == nullptr) {
    return Status::IoError(
        fmt::format("{}: cannot create a temporary folder: {}", dir, std::strerror(errno)));
  }
  return tmpl;
}

void RemoveTempDir(Env* env, const std::string& tmp_dir) { (void)env->RemoveTree(tmp_dir); }

// Removes netconvert's "<!-- generated on <date> ... -->" header (date and paths).
// "1.15.0" from "... Eclipse SUMO netconvert Version 1.15.0 ..."; empty if absent.
std::string VersionIn(std::string_view text) {
  const std::string_view key = " Version ";
  const std::size_t at = text.find(key);
  if (at == std::string_view::npos) return {};
  std::size_t end = at + key.size();
  while (end < text.size() &&
         (std::isdigit(static_cast<unsigned char>(text[end])) != 0 || text[end] == '.'))
    ++end;
  return std::string(text.substr(at + key.size(), end - at - key.size()));
}

// The folder `files_dir` as a prefix of file names in a .sumocfg in `dir`: "" when they are
// the same, else the relative path with a trailing '/' (an absolute one if none exists).
std::string InputsSeenFrom(const std::string& files_dir, const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const auto norm = [&ec](const std::string& p) {
    fs::path n = fs::absolute(p, ec).lexically_normal();
    return n.has_filename() ? n : n.parent_path();  // "a/b/" → "a/b"
  };
  const fs::path from = norm(dir), to = norm(files_dir);
  if (ec || from == to) return "";
  fs::path rel = to.lexically_relative(from);
  std::string out = rel.empty() ? to.string() : rel.string();
  if (!out.empty() && out.back() != '/') out += '/';
  return out;
}

std::string StripGeneratedComment(std::string net) {
  const auto start = net.find("<!-- generated on");
  if (start == std::string::npos) return net;
  const auto end = net.find("-->", start);
  if (end == std::string::npos) return net;
  std::size_t stop = end + 3;
  while (stop < net.size() && (net[stop] == '\n' || net[stop] == '\r')) ++stop;
  net.erase(start, stop - start);
  return net;
}

}  // namespace

std::optional<acoustics::Category> CategoryFromTypeId(std::string_view id) {
  if (id.size() < 2 || id[0] != 'c') return std::nullopt;
  std::size_t end = 1;
  while (end < id.size() && id[end] != '_' && id[end] != '@') ++end;
  const std::string_view name = id.substr(1, end - 1);
  if (name == "1") return acoustics::Category::k1;
  if (name == "2") return acoustics::Category::k2;
  if (name == "3") return acoustics::Category::k3;
  if (name == "4a") return acoustics::Category::k4a;
  if (name == "4b") return acoustics::Category::k4b;
  return std::nullopt;
}

std::string DistributionId(acoustics::Category category) {
  return fmt::format("c{}", acoustics::CategoryName(category));
}

std::string TypeId(acoustics::Category category, std::string_view profile) {
  return fmt::format("c{}_{}", acoustics::CategoryName(category), profile);
}

namespace {

// The few things the SUMO files need beyond the config loader's invariants; the vehicle
// class of each CNOSSOS category (nullptr: none, and then no demand of it).
using ClassByCategory = std::array<const traffic::VehicleClassSpec*, acoustics::kCategories>;
Result<ClassByCategory> CheckSumoInputs(
    const config::Scenario& scenario, const std::vector<std::array<double, 5>>& hourly_flows_vph) {
  const traffic::FleetSpec& fleet = scenario.fleet;
  const config::EvaluationSpec& ev = scenario.evaluation;
  if (fleet.profiles.empty())
    return Status::InvalidInput("fleet.profiles: at least one driver profile is required");
  for (std::size_t i = 0; i < fleet.profiles.size(); ++i) {
    if (!ValidId(fleet.profiles[i].name)) {
      return Status::InvalidInput(
          fmt::format("fleet.profiles[{}].name: expected letters, digits, '_' or '-', got \"{}\"",
                      i, fleet.profiles[i].name));
    }
  }
  ClassByCategory by_cat{};
  for (std::size_t i = 0; i < fleet.classes.size(); ++i) {
    const auto k = static_cast<std::size_t>(acoustics::Index(fleet.classes[i].category));
    if (by_cat[k] != nullptr) {
      return Status::InvalidInput(fmt::format("fleet.classes[{}]: category {} defined twice", i,
                                              acoustics::CategoryName(fleet.classes[i].category)));
    }
    by_cat[k] = &fleet.classes[i];
  }
  const double end_s = ev.duration_h * 3600.0;
  const std::size_t hours = hourly_flows_vph.size();
  if (static_cast<double>(hours) * 3600.0 < end_s - 1e-6) {
    return Status::Internal(
        fmt::format("WriteSumoFiles: {} hourly flows for {} h", hours, ev.duration_h));
  }
  for (std::size_t k = 0; k < acoustics::kCategories; ++k) {
    double total = 0;
    for (const auto& q : hourly_flows_vph) {
      if (!(q[k] >= 0) || !std::isfinite(q[k])) {
        return Status::InvalidInput(
            fmt::format("demand: flow of category {} is not a non-negative number",
                        acoustics::CategoryName(acoustics::kAllCategories[k])));
      }
      total += q[k];
    }
    if (total > 0 && by_cat[k] == nullptr) {
      return Status::InvalidInput(
          fmt::format("fleet.classes: no vehicle class for CNOSSOS category {}, which has demand "
                      "({:.0f} vehicles)",
                      acoustics::CategoryName(acoustics::kAllCategories[k]), total));
    }
  }

  return by_cat;
}

// The study's network: plain XML nodes, edges and (roads) connections (sim/network_xml.h),
// then netconvert into a private temporary folder and the net file moved into place (its
// generated comment stripped).
Status WriteNetwork(const network::Layout& layout, const std::string& dir, Env* env,
                    const std::string& netconvert_program, SumoFiles& out) {
  const std::string nodes = NodesXml(layout), edges = EdgesXml(layout);
  const std::string connections = ConnectionsXml(layout);
  NOISEVSL_RETURN_IF_ERROR(env->WriteFileAtomic(Join(dir, kNodes), nodes));
  NOISEVSL_RETURN_IF_ERROR(env->WriteFileAtomic(Join(dir, kEdges), edges));
  if (!connections.empty())
    NOISEVSL_RETURN_IF_ERROR(env->WriteFileAtomic(Join(dir, kConnections), connections));
  Result<std::string> tmp_dir = PrivateTempDir(dir);
  if (!tmp_dir.ok()) return tmp_dir.status();
  const std::string tmp_net = Join(*tmp_dir, kNet);
  std::string log;
  // netconvert runs in `dir` and gets file names relative to it: its --node-files and
  // --edge-files are comma-separated lists, so a ',' in the output folder's path (the user's
  // --out) would split a path in two. The names below are fixed and comma-free.
  const std::string program = netconvert_program.find('/') == std::string::npos
                                  ? netconvert_program
                                  : std::filesystem::absolute(netconvert_program).string();
  const std::string tmp_rel = std::filesystem::path(*tmp_dir).filename().string() + "/" + kNet;
  std::vector<std::string> args = {program, "--node-files",
                                   kNodes,  "--edge-files",
                                   kEdges,  "--output-file",
                                   tmp_rel, "--no-turnarounds",
                                   "true",  "--offset.disable-normalization",
                                   "true"};
  if (!connections.empty()) args.insert(args.end(), {"--connection-files", kConnections});
  auto rc = RunCapture(args, log, dir);
  if (!rc.ok()) {
    RemoveTempDir(env, *tmp_dir);
    return rc.status();
  }
  if (*rc != 0) {
    RemoveTempDir(env, *tmp_dir);
    return Status::External(fmt::format("{} failed (exit {}) building {}: {}", netconvert_program,
                                        *rc, out.net_file, ToolOutputForMessage(log)));
  }
  auto net = env->ReadFile(tmp_net);
  RemoveTempDir(env, *tmp_dir);
  if (!net.ok()) return net.status();
  {  // The header comment names the netconvert release: no extra `netconvert --version` spawn.
    const std::size_t c = net->find("<!-- generated on");
    if (c != std::string::npos)
      out.netconvert_version = VersionIn(std::string_view(*net).substr(c, 200));
  }
  NOISEVSL_RETURN_IF_ERROR(
      env->WriteFileAtomic(out.net_file, StripGeneratedComment(std::move(*net))));

  return Status::Ok();
}

// Vehicle types: one distribution per category of the fleet, one vType per profile.
std::string VtypesXml(const traffic::FleetSpec& fleet, const ClassByCategory& by_cat) {
  std::string vt =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!-- noisevsl fleet: one vTypeDistribution per "
      "CNOSSOS "
      "category, one Krauss vType per driver profile (assumptions, docs/demand.md) "
      "-->\n<additional>\n";
  for (const acoustics::Category cat : acoustics::kAllCategories) {
    const auto* cls = by_cat[static_cast<std::size_t>(acoustics::Index(cat))];
    if (cls == nullptr) continue;
    vt += fmt::format("    <vTypeDistribution id=\"{}\">\n", DistributionId(cat));
    for (const traffic::DriverProfile& p : traffic::EffectiveProfiles(fleet)) {
      vt += fmt::format(
          "        <vType id=\"{}\" probability=\"{}\" vClass=\"{}\" length=\"{}\" maxSpeed=\"{}\" "
          "carFollowModel=\"Krauss\" speedFactor=\"normc({},{},0.2,2)\" tau=\"{}\" minGap=\"{}\" "
          "accel=\"{}\" "
          "decel=\"{}\" sigma=\"{}\" lcSpeedGain=\"{}\" lcKeepRight=\"{}\" lcCooperative=\"{}\" "
          "lcAssertive=\"{}\" emissionClass=\"{}\"/>\n",
          TypeId(cat, p.name), p.probability, cls->vclass, cls->length_m, cls->max_speed_kmh / 3.6,
          p.speed_factor_mean, p.speed_factor_dev, p.tau_s, p.min_gap_m,
          p.accel_mps2 * cls->accel_scale, p.decel_mps2 * cls->decel_scale, p.sigma,
          p.lc_speed_gain, p.lc_keep_right, p.lc_cooperative, p.lc_assertive,
          cls->emission_class.empty() ? traffic::DefaultEmissionClass(cat)
                                      : std::string_view(cls->emission_class));
    }
    vt += "    </vTypeDistribution>\n";
  }
  vt += "</additional>\n";
  return vt;
}

// The routes of the demand and, per route, its multiplier of the entry demand in one
// clock hour and limit group: the corridor's one route (1), or a road's origin–destination
// routes (network/od.h).
struct DemandRoutes {
  std::vector<network::OdRoute> routes;
  bool corridor = true;
};

DemandRoutes RoutesOf(const config::Scenario& scenario) {
  DemandRoutes d;
  const network::Layout& l = scenario.layout;
  d.corridor = l.kind == network::NetworkKind::kCorridor;
  if (!d.corridor) {
    d.routes = network::OdRoutes(l);
    return d;
  }
  network::OdRoute r;
  r.id = "corridor";
  for (const network::MainlineEdge& e : l.mainline) r.edges.push_back(e.id);
  d.routes.push_back(r);
  return d;
}

// One flow (or `parts` Poisson flows) of `number` vehicles of `cat` on `route` in the hour
// [begin, end) of simulated hour h. The corridor's flow ids carry no route ("h00_c1").
std::string FlowXml(const config::Scenario& scenario, std::size_t h, acoustics::Category cat,
                    const std::string& route, bool corridor, int number, double begin, double end) {
  const std::string id = corridor ? fmt::format("h{:02d}_{}", h, DistributionId(cat))
                                  : fmt::format("h{:02d}_{}_{}", h, DistributionId(cat), route);
  if (scenario.demand.arrivals != demand::Arrivals::kPoisson) {
    return fmt::format(
        "    <flow id=\"{}\" type=\"{}\" route=\"{}\" begin=\"{}\" end=\"{}\" "
        "number=\"{}\" "
        "departLane=\"best\" departSpeed=\"max\"/>\n",
        id, DistributionId(cat), route, begin, end, number);
  }
  // Random arrivals with the same expected count: `parts` flows, each inserting with
  // probability p ≤ kMaxArrivalProbability per second, so the hour's count is binomial
  // with variance ≥ 0.9 × its mean (Poisson: = the mean). Not SUMO's period="exp(..)":
  // SUMO 1.15 stalls on it (docs/demand.md §SUMO files).
  const double rate = static_cast<double>(number) / (end - begin);
  const auto parts = static_cast<int>(std::ceil(rate / kMaxArrivalProbability));
  std::string out;
  for (int j = 0; j < parts; ++j) {
    out += fmt::format(
        "    <flow id=\"{}_{}\" type=\"{}\" route=\"{}\" begin=\"{}\" "
        "end=\"{}\" probability=\"{:.17g}\" departLane=\"best\" departSpeed=\"max\"/>\n",
        id, j, DistributionId(cat), route, begin, end, rate / parts);
  }
  return out;
}

// The clock hour (0..23) simulated hour h starts in.
int ClockHourOf(const config::EvaluationSpec& ev, std::size_t h) {
  const double clock_s = (ev.start_h + static_cast<double>(h)) * 3600.0 + kClockToleranceS;
  return static_cast<int>(SecondOfDay(clock_s) / 3600.0) % 24;
}

// Demand: per simulated hour, category and route `number` vehicles evenly spaced; rounding
// carries the remainder so the cumulative count tracks the cumulative demand (Poisson
// arrivals: probability flows of the same expected count). Counts into
// out.vehicles_per_category.
std::string RoutesXml(const config::Scenario& scenario,
                      const std::vector<std::array<double, 5>>& hourly_flows_vph, SumoFiles& out) {
  const config::EvaluationSpec& ev = scenario.evaluation;
  const double end_s = out.end_s;
  const std::size_t hours = hourly_flows_vph.size();
  const DemandRoutes d = RoutesOf(scenario);
  std::string rou = fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!-- noisevsl demand: simulation second 0 = "
      "{:02d}:{:02d} local "
      "time; one flow per hour and CNOSSOS category{} -->\n<routes>\n",
      static_cast<int>(std::floor(ev.start_h)) % 24,
      static_cast<int>(std::lround((ev.start_h - std::floor(ev.start_h)) * 60)) % 60,
      d.corridor ? "" : " and route (origin_destination, docs/networks.md)");
  for (const network::OdRoute& r : d.routes) {
    std::string edges;
    for (const std::string& e : r.edges) edges += (edges.empty() ? "" : " ") + e;
    rou += fmt::format("    <route id=\"{}\" edges=\"{}\"/>\n", r.id, edges);
  }
  out.vehicles_per_category.assign(acoustics::kCategories, 0);
  // Cumulative demand and vehicles written per route and category (carried rounding).
  std::vector<std::array<double, acoustics::kCategories>> cumulative(d.routes.size());
  std::vector<std::array<long, acoustics::kCategories>> written(d.routes.size());
  for (std::size_t h = 0; h < hours; ++h) {
    const double begin = static_cast<double>(h) * 3600.0;
    if (begin >= end_s - 1e-9) break;
    const double end = std::min(begin + 3600.0, end_s);
    std::array<std::vector<double>, 2> m;  // multipliers per route: cars, HGVs
    for (int g = 0; g < 2; ++g) {
      m[static_cast<std::size_t>(g)] =
          d.corridor ? std::vector<double>{1.0}
                     : network::OdMultipliers(scenario.network, scenario.layout, ClockHourOf(ev, h),
                                              g == 1);
    }
    for (const acoustics::Category cat : acoustics::kAllCategories) {
      const auto k = static_cast<std::size_t>(acoustics::Index(cat));
      const bool hgv = scenario.control.groups[k] == traffic::LimitGroup::kHgv;
      for (std::size_t r = 0; r < d.routes.size(); ++r) {
        cumulative[r][k] += hourly_flows_vph[h][k] * m[hgv ? 1 : 0][r] * (end - begin) / 3600.0;
        const long target = std::lround(cumulative[r][k]);
        const int number = static_cast<int>(target - written[r][k]);
        if (number <= 0) continue;
        written[r][k] += number;
        out.vehicles_per_category[k] += number;
        rou += FlowXml(scenario, h, cat, d.routes[r].id, d.corridor, number, begin, end);
      }
    }
  }
  rou += "</routes>\n";
  return rou;
}

}  // namespace

Result<SumoFiles> WriteSumoFiles(const config::Scenario& scenario,
                                 const std::vector<std::array<double, 5>>& hourly_flows_vph,
                                 const std::string& dir, Env* env,
                                 const std::string& netconvert_program) {
  const config::EvaluationSpec& ev = scenario.evaluation;
  Result<ClassByCategory> by_cat = CheckSumoInputs(scenario, hourly_flows_vph);
  if (!by_cat.ok()) return by_cat.status();

  NOISEVSL_RETURN_IF_ERROR(env->CreateDirs(dir));
  SumoFiles out;
  out.dir = dir;
  out.net_file = Join(dir, kNet);
  out.route_file = Join(dir, kRoutes);
  out.vtype_file = Join(dir, kVtypes);
  out.config_file = Join(dir, kConfig);
  // The first gantry's zones (the receivers stand beside its E2).
  const network::GantryLayout& first = scenario.layout.gantries.front();
  out.e1_start_m = first.e1.start_m;
  out.e2_start_m = first.e2.start_m;
  out.e2_end_m = first.e2.end_m;
  out.lanes = first.lanes;
  out.centreline_y_m = -0.5 * first.lanes * scenario.layout.lane_width_m;
  out.end_s = ev.duration_h * 3600.0;
  NOISEVSL_RETURN_IF_ERROR(WriteNetwork(scenario.layout, dir, env, netconvert_program, out));
  NOISEVSL_RETURN_IF_ERROR(
      env->WriteFileAtomic(out.vtype_file, VtypesXml(scenario.fleet, *by_cat)));
  NOISEVSL_RETURN_IF_ERROR(
      env->WriteFileAtomic(out.route_file, RoutesXml(scenario, hourly_flows_vph, out)));
  out.step_length_s = ev.step_length_s;
  const std::string detectors = DetectorsXml(scenario.layout);
  if (!detectors.empty())
    NOISEVSL_RETURN_IF_ERROR(env->WriteFileAtomic(Join(dir, kDetectors), detectors));
  out.detectors = !detectors.empty();
  const std::string cfg =
      ConfigXml(kConfig, "", AdditionalFiles(out, ""), out.end_s, ev.step_length_s);
  NOISEVSL_RETURN_IF_ERROR(env->WriteFileAtomic(out.config_file, cfg));
  return out;
}

std::vector<ReplayZone> ReplayZonesOf(const network::Layout& layout,
                                      std::vector<std::vector<LaneLimitStep>> steps) {
  std::vector<ReplayZone> out;
  const bool corridor = layout.kind == network::NetworkKind::kCorridor;
  for (std::size_t g = 0; g < layout.gantries.size() && g < steps.size(); ++g) {
    const network::GantryLayout& gl = layout.gantries[g];
    ReplayZone z;
    z.id = corridor ? "noisevsl_limits" : "noisevsl_limits_" + gl.name;
    for (const std::vector<std::string>* edges : {&gl.e1.edges, &gl.e2.edges}) {
      for (const std::string& edge : *edges) {
        const std::size_t i = MainlineIndex(layout, edge);
        const int lanes = i < layout.mainline.size() ? layout.mainline[i].lanes : 0;
        for (int k = 0; k < lanes; ++k) z.lanes.push_back(fmt::format("{}_{}", edge, k));
      }
    }
    z.steps = std::move(steps[g]);
    out.push_back(std::move(z));
  }
  return out;
}

Result<std::string> WriteReplayFiles(const SumoFiles& files, const std::vector<ReplayZone>& zones,
                                     const std::string& dir, Env* env) {
  if (zones.empty() || zones.front().steps.empty())
    return Status::InvalidInput("WriteReplayFiles: no limit steps (t = 0 at least)");
  std::string add =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<!-- noisevsl replay: the lane limit of E1 and E2 as the run set it (limits.csv), as "
      "variable speed "
      "signs. Not replayed: an HGV limit below the lane limit (noisevsl lowers those HGVs' speed "
      "factor "
      "instead; docs/simulation.md). -->\n"
      "<additional>\n";
  for (const ReplayZone& z : zones) {
    std::string lanes;
    for (const std::string& lane : z.lanes) lanes += (lanes.empty() ? "" : " ") + lane;
    add += fmt::format("    <variableSpeedSign id=\"{}\" lanes=\"{}\">\n", z.id, lanes);
    for (const LaneLimitStep& st : z.steps) {
      // {} prints the shortest string that parses back to the same double: SUMO gets exactly
      // the m/s value noisevsl passes to Edge::setMaxSpeed.
      add += fmt::format("        <step time=\"{:.1f}\" speed=\"{}\"/>\n", st.time_s,
                         st.speed_kmh / 3.6);
    }
    add += "    </variableSpeedSign>\n";
  }
  add += "</additional>\n";
  const std::string inputs = InputsSeenFrom(files.dir, dir);
  NOISEVSL_RETURN_IF_ERROR(env->CreateDirs(dir));
  NOISEVSL_RETURN_IF_ERROR(env->WriteFileAtomic(Join(dir, kReplayVss), add));
  const std::string config = Join(dir, kReplayConfig);
  NOISEVSL_RETURN_IF_ERROR(env->WriteFileAtomic(
      config, ConfigXml(kReplayConfig, inputs,
                        fmt::format("{},{}", AdditionalFiles(files, inputs), kReplayVss),
                        files.end_s, files.step_length_s)));
  return config;
}

Result<std::string> SumoToolVersion(const std::string& program) {
  std::string out;
  auto rc = RunCapture({program, "--version"}, out);
  if (!rc.ok()) return rc.status();
  std::string version = VersionIn(out);
  if (*rc != 0 || version.empty()) {
    return Status::External(
        fmt::format("{} --version: no SUMO version in its output (exit {})", program, *rc));
  }
  return version;
}

}  // namespace noisevsl::sim
