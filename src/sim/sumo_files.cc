#include "noisevsl/sim/sumo_files.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include <fmt/format.h>

#include "noisevsl/common/env.h"

extern char** environ;

namespace noisevsl::sim {
namespace {

constexpr const char* kNodes = "corridor.nod.xml";
constexpr const char* kEdges = "corridor.edg.xml";
constexpr const char* kNet = "corridor.net.xml";
constexpr const char* kRoutes = "demand.rou.xml";
constexpr const char* kVtypes = "vtypes.add.xml";
constexpr const char* kConfig = "corridor.sumocfg";
constexpr const char* kReplayVss = "replay_vss.add.xml";
constexpr const char* kReplayConfig = "replay.sumocfg";

std::string Join(const std::string& dir, const char* name) {
  if (dir.empty()) return name;
  return dir.back() == '/' ? dir + name : dir + "/" + name;
}

// corridor.sumocfg and replay.sumocfg: file names relative to the folder.
std::string ConfigXml(const char* name, const std::string& additional_files, double end_s, double step_length_s) {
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
      name, kNet, additional_files, kRoutes, end_s, step_length_s);
}

bool ValidId(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

// Runs argv[0] (PATH search) with stdout+stderr captured; returns the exit status.
Result<int> RunCapture(const std::vector<std::string>& args, std::string& output) {
  int fds[2];
  if (::pipe(fds) != 0) return Status::IoError(fmt::format("pipe: {}", std::strerror(errno)));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], 1);
  posix_spawn_file_actions_adddup2(&actions, fds[1], 2);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  posix_spawn_file_actions_addclose(&actions, fds[1]);
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  // The child gets SUMO_HOME if the caller has none (netconvert looks for its schemas there).
  std::vector<std::string> env_store;
  std::vector<char*> envp;
  for (char** e = environ; e && *e; ++e) envp.push_back(*e);
  if (std::getenv("SUMO_HOME") == nullptr) {
    env_store.emplace_back("SUMO_HOME=/usr/share/sumo");
    envp.push_back(env_store.back().data());
  }
  envp.push_back(nullptr);
  pid_t pid = 0;
  const int rc = ::posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[1]);
  if (rc != 0) {
    ::close(fds[0]);
    return Status::External(fmt::format("cannot run {}: {} (is SUMO installed and on PATH?)", args[0],
                                        std::strerror(rc)));
  }
  char buf[4096];
  while (true) {
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n > 0) {
      output.append(buf, static_cast<std::size_t>(n));
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else {
      break;
    }
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return Status::External(fmt::format("waitpid {}: {}", args[0], std::strerror(errno)));
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

// Removes netconvert's "<!-- generated on <date> ... -->" header (date and paths).
// "1.15.0" from "... Eclipse SUMO netconvert Version 1.15.0 ..."; empty if absent.
std::string VersionIn(std::string_view text) {
  const std::string_view key = " Version ";
  const std::size_t at = text.find(key);
  if (at == std::string_view::npos) return {};
  std::size_t end = at + key.size();
  while (end < text.size() && (std::isdigit(static_cast<unsigned char>(text[end])) != 0 || text[end] == '.')) ++end;
  return std::string(text.substr(at + key.size(), end - at - key.size()));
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

Result<SumoFiles> WriteSumoFiles(const config::Scenario& scenario,
                                 const std::vector<std::array<double, 5>>& hourly_flows_vph,
                                 const std::string& dir, const std::string& netconvert_program) {
  const config::CorridorSpec& c = scenario.corridor;
  const config::FleetSpec& fleet = scenario.fleet;
  const config::EvaluationSpec& ev = scenario.evaluation;

  // Checks the few things the SUMO files need beyond the config loader's invariants.
  if (fleet.profiles.empty()) return Status::InvalidInput("fleet.profiles: at least one driver profile is required");
  for (std::size_t i = 0; i < fleet.profiles.size(); ++i) {
    if (!ValidId(fleet.profiles[i].name)) {
      return Status::InvalidInput(fmt::format(
          "fleet.profiles[{}].name: expected letters, digits, '_' or '-', got \"{}\"", i, fleet.profiles[i].name));
    }
  }
  std::array<const config::VehicleClassSpec*, acoustics::kCategories> by_cat{};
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
    return Status::Internal(fmt::format("WriteSumoFiles: {} hourly flows for {} h", hours, ev.duration_h));
  }
  for (std::size_t k = 0; k < acoustics::kCategories; ++k) {
    double total = 0;
    for (const auto& q : hourly_flows_vph) {
      if (!(q[k] >= 0) || !std::isfinite(q[k])) {
        return Status::InvalidInput(fmt::format("demand: flow of category {} is not a non-negative number",
                                                acoustics::CategoryName(acoustics::kAllCategories[k])));
      }
      total += q[k];
    }
    if (total > 0 && by_cat[k] == nullptr) {
      return Status::InvalidInput(fmt::format(
          "fleet.classes: no vehicle class for CNOSSOS category {}, which has demand ({:.0f} vehicles)",
          acoustics::CategoryName(acoustics::kAllCategories[k]), total));
    }
  }

  Env* env = Env::Default();
  NOISEVSL_RETURN_IF_ERROR(env->CreateDirs(dir));
  SumoFiles out;
  out.dir = dir;
  out.net_file = Join(dir, kNet);
  out.route_file = Join(dir, kRoutes);
  out.vtype_file = Join(dir, kVtypes);
  out.config_file = Join(dir, kConfig);
  out.e1_start_m = c.warmup_m;
  out.e2_start_m = c.warmup_m + c.e1_m;
  out.e2_end_m = c.warmup_m + c.e1_m + c.e2_m;
  out.lanes = c.lanes;
  out.centreline_y_m = -0.5 * c.lanes * c.lane_width_m;
  out.end_s = end_s;

  // Network: plain XML, then netconvert.
  const double speed_mps = c.entry_speed_kmh / 3.6;
  std::string nodes = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<nodes>\n";
  const std::array<double, 4> xs = {0, out.e1_start_m, out.e2_start_m, out.e2_end_m};
  for (std::size_t i = 0; i < xs.size(); ++i) {
    nodes += fmt::format("    <node id=\"n{}\" x=\"{}\" y=\"0\" type=\"priority\"/>\n", i, xs[i]);
  }
  nodes += "</nodes>\n";
  std::string edges = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<edges>\n";
  const std::array<const std::string*, 3> ids = {&out.ids.warmup_edge, &out.ids.e1_edge, &out.ids.e2_edge};
  const std::array<double, 3> lengths = {c.warmup_m, c.e1_m, c.e2_m};
  for (std::size_t i = 0; i < 3; ++i) {
    edges += fmt::format(
        "    <edge id=\"{}\" from=\"n{}\" to=\"n{}\" priority=\"1\" numLanes=\"{}\" speed=\"{}\" width=\"{}\" "
        "length=\"{}\"/>\n",
        *ids[i], i, i + 1, c.lanes, speed_mps, c.lane_width_m, lengths[i]);
  }
  edges += "</edges>\n";
  NOISEVSL_RETURN_IF_ERROR(env->WriteFileAtomic(Join(dir, kNodes), nodes));
  NOISEVSL_RETURN_IF_ERROR(env->WriteFileAtomic(Join(dir, kEdges), edges));
  const std::string tmp_net = out.net_file + ".netconvert.tmp";
  std::string log;
  auto rc = RunCapture({netconvert_program, "--node-files", Join(dir, kNodes), "--edge-files", Join(dir, kEdges),
                        "--output-file", tmp_net, "--no-turnarounds", "true", "--offset.disable-normalization",
                        "true"},
                       log);
  if (!rc.ok()) return rc.status();
  if (*rc != 0) {
    (void)env->RemoveFile(tmp_net);
    return Status::External(fmt::format("{} failed (exit {}) building {}: {}", netconvert_program, *rc,
                                        out.net_file, log));
  }
  auto net = env->ReadFile(tmp_net);
  if (!net.ok()) return net.status();
  (void)env->RemoveFile(tmp_net);
  {  // The header comment names the netconvert release: no extra `netconvert --version` spawn.
    const std::size_t c = net->find("<!-- generated on");
    if (c != std::string::npos) out.netconvert_version = VersionIn(std::string_view(*net).substr(c, 200));
  }
  NOISEVSL_RETURN_IF_ERROR(env->WriteFileAtomic(out.net_file, StripGeneratedComment(std::move(*net))));

  // Vehicle types: one distribution per category of the fleet, one vType per profile.
  std::string vt = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!-- noisevsl fleet: one vTypeDistribution per CNOSSOS "
                   "category, one Krauss vType per driver profile (assumptions, docs/demand.md) -->\n<additional>\n";
  for (const acoustics::Category cat : acoustics::kAllCategories) {
    const auto* cls = by_cat[static_cast<std::size_t>(acoustics::Index(cat))];
    if (cls == nullptr) continue;
    vt += fmt::format("    <vTypeDistribution id=\"{}\">\n", DistributionId(cat));
    for (const config::DriverProfile& p : fleet.profiles) {
      vt += fmt::format(
          "        <vType id=\"{}\" probability=\"{}\" vClass=\"{}\" length=\"{}\" maxSpeed=\"{}\" "
          "carFollowModel=\"Krauss\" speedFactor=\"normc({},{},0.2,2)\" tau=\"{}\" minGap=\"{}\" accel=\"{}\" "
          "decel=\"{}\" sigma=\"{}\" lcSpeedGain=\"{}\" lcKeepRight=\"{}\" lcCooperative=\"{}\" "
          "lcAssertive=\"{}\"/>\n",
          TypeId(cat, p.name), p.probability, cls->vclass, cls->length_m, cls->max_speed_kmh / 3.6,
          p.speed_factor_mean, p.speed_factor_dev, p.tau_s, p.min_gap_m, p.accel_mps2 * cls->accel_scale,
          p.decel_mps2 * cls->decel_scale, p.sigma, p.lc_speed_gain, p.lc_keep_right, p.lc_cooperative,
          p.lc_assertive);
    }
    vt += "    </vTypeDistribution>\n";
  }
  vt += "</additional>\n";
  NOISEVSL_RETURN_IF_ERROR(env->WriteFileAtomic(out.vtype_file, vt));

  // Demand: per simulated hour and category `number` vehicles evenly spaced; rounding
  // carries the remainder so the cumulative count tracks the cumulative demand.
  std::string rou = fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!-- noisevsl demand: simulation second 0 = {:02d}:{:02d} local "
      "time; one flow per hour and CNOSSOS category -->\n<routes>\n    <route id=\"corridor\" edges=\"{} {} {}\"/>\n",
      static_cast<int>(std::floor(ev.start_h)) % 24, static_cast<int>(std::lround((ev.start_h - std::floor(ev.start_h)) * 60)) % 60,
      out.ids.warmup_edge, out.ids.e1_edge, out.ids.e2_edge);
  out.vehicles_per_category.assign(acoustics::kCategories, 0);
  std::array<double, acoustics::kCategories> cumulative{};
  for (std::size_t h = 0; h < hours; ++h) {
    const double begin = static_cast<double>(h) * 3600.0;
    if (begin >= end_s - 1e-9) break;
    const double end = std::min(begin + 3600.0, end_s);
    for (const acoustics::Category cat : acoustics::kAllCategories) {
      const auto k = static_cast<std::size_t>(acoustics::Index(cat));
      cumulative[k] += hourly_flows_vph[h][k] * (end - begin) / 3600.0;
      const long target = std::lround(cumulative[k]);
      const int number = static_cast<int>(target - out.vehicles_per_category[k]);
      if (number <= 0) continue;
      out.vehicles_per_category[k] += number;
      rou += fmt::format(
          "    <flow id=\"h{:02d}_{}\" type=\"{}\" route=\"corridor\" begin=\"{}\" end=\"{}\" number=\"{}\" "
          "departLane=\"best\" departSpeed=\"max\"/>\n",
          h, DistributionId(cat), DistributionId(cat), begin, end, number);
    }
  }
  rou += "</routes>\n";
  NOISEVSL_RETURN_IF_ERROR(env->WriteFileAtomic(out.route_file, rou));

  out.step_length_s = ev.step_length_s;
  const std::string cfg = ConfigXml(kConfig, kVtypes, end_s, ev.step_length_s);
  NOISEVSL_RETURN_IF_ERROR(env->WriteFileAtomic(out.config_file, cfg));
  return out;
}

Result<std::string> WriteReplayFiles(const SumoFiles& files, const std::vector<LaneLimitStep>& steps) {
  Env* env = Env::Default();
  if (steps.empty()) return Status::InvalidInput("WriteReplayFiles: no limit steps (t = 0 at least)");
  std::string lanes;
  for (const std::string* edge : {&files.ids.e1_edge, &files.ids.e2_edge}) {
    for (int i = 0; i < files.lanes; ++i) lanes += fmt::format("{}{}_{}", lanes.empty() ? "" : " ", *edge, i);
  }
  std::string add = fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<!-- noisevsl replay: the lane limit of E1 and E2 as the run set it (limits.csv), as variable speed "
      "signs. Not replayed: an HGV limit below the lane limit (noisevsl lowers those HGVs' speed factor "
      "instead; docs/simulation.md). -->\n"
      "<additional>\n    <variableSpeedSign id=\"noisevsl_limits\" lanes=\"{}\">\n",
      lanes);
  for (const LaneLimitStep& st : steps) {
    // {} prints the shortest string that parses back to the same double: SUMO gets exactly
    // the m/s value noisevsl passes to Edge::setMaxSpeed.
    add += fmt::format("        <step time=\"{:.1f}\" speed=\"{}\"/>\n", st.time_s, st.speed_kmh / 3.6);
  }
  add += "    </variableSpeedSign>\n</additional>\n";
  NOISEVSL_RETURN_IF_ERROR(env->WriteFileAtomic(Join(files.dir, kReplayVss), add));
  const std::string config = Join(files.dir, kReplayConfig);
  NOISEVSL_RETURN_IF_ERROR(env->WriteFileAtomic(
      config, ConfigXml(kReplayConfig, fmt::format("{},{}", kVtypes, kReplayVss), files.end_s, files.step_length_s)));
  return config;
}

Result<std::string> SumoToolVersion(const std::string& program) {
  std::string out;
  auto rc = RunCapture({program, "--version"}, out);
  if (!rc.ok()) return rc.status();
  std::string version = VersionIn(out);
  if (*rc != 0 || version.empty()) {
    return Status::External(fmt::format("{} --version: no SUMO version in its output (exit {})", program, *rc));
  }
  return version;
}

}  // namespace noisevsl::sim
