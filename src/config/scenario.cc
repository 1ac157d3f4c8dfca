// ParseScenario / LoadScenario: TOML → validated Scenario (docs/configuration.md).
#include "noisevsl/config/scenario.h"

#include <fmt/core.h>
#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <tuple>

#include "config/readers.h"
#include "config/toml_reader.h"
#include "noisevsl/common/embedded.h"
#include "noisevsl/common/env.h"
#include "noisevsl/common/text.h"
#include "noisevsl/common/time_grid.h"
#include "noisevsl/control/target.h"
#include "noisevsl/demand/bast_header.h"
#include "noisevsl/demand/station_stats.h"

namespace noisevsl::config {

using namespace readers;  // NOLINT: scenario.cc composes the section readers

namespace {

void ReadExperiment(TableReader r, ExperimentSpec* e) {
  if (const toml::array* seeds = r.Array("seeds")) {
    e->seeds.clear();
    std::set<std::int64_t> seen;
    if (seeds->empty()) r.Error("seeds", "expected a non-empty array of integers");
    for (std::size_t i = 0; i < seeds->size(); ++i) {
      const toml::node& n = (*seeds)[i];
      const std::string path = fmt::format("{}[{}]", r.KeyPath("seeds"), i);
      auto v = n.as_integer();
      if (v == nullptr || v->get() < 0 || v->get() > 2147483647) {
        r.errors()->Add(&n, path,
                        fmt::format("expected an integer in [0, 2147483647], got {}",
                                    internal::DescribeNode(n)));
        continue;
      }
      if (!seen.insert(v->get()).second) {
        r.errors()->Add(&n, path, fmt::format("duplicate seed {}", v->get()));
        continue;
      }
      e->seeds.push_back(static_cast<std::uint32_t>(v->get()));
    }
  }
  if (r.String("calibration_scenario", &e->calibration_scenario, true)) {
    CheckName(r, "calibration_scenario", e->calibration_scenario);
  }
  r.Int("max_teleports", &e->max_teleports, 0, 1000000000);
  r.Number("tool_timeout_s", &e->tool_timeout_s, Range::Closed(0, 604800));
  r.Number("run_timeout_s", &e->run_timeout_s, Range::Closed(0, 31536000));
  r.Finish();
}

// `st`'s code with another message.
Status WithMessage(const Status& st, std::string message) {
  switch (st.code()) {
    case StatusCode::kNotFound:
      return Status::NotFound(std::move(message));
    case StatusCode::kIoError:
      return Status::IoError(std::move(message));
    case StatusCode::kInvalidInput:
      return Status::InvalidInput(std::move(message));
    default:
      return Status::Internal(std::move(message));
  }
}

}  // namespace

network::Layout LayoutOf(const Scenario& s) {
  if (s.network.kind == network::NetworkKind::kRoad) return network::RoadLayout(s.network);
  const CorridorSpec& c = s.corridor;
  return network::CorridorLayout(c.warmup_m, c.e1_m, c.e2_m, c.lanes, c.lane_width_m,
                                 c.entry_speed_kmh);
}

std::string_view ScenarioKindName(ScenarioKind kind) {
  switch (kind) {
    case ScenarioKind::kStatic:
      return "static";
    case ScenarioKind::kController:
      return "controller";
    case ScenarioKind::kSchedule:
      return "schedule";
    case ScenarioKind::kTraffic:
      return "traffic";
  }
  return "static";
}

const ScenarioSpec* FindScenario(const Scenario& scenario, std::string_view name) {
  for (const ScenarioSpec& s : scenario.scenarios) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

bool IsScenarioOfKind(const Scenario& scenario, std::string_view name, ScenarioKind kind) {
  const ScenarioSpec* s = FindScenario(scenario, name);
  return s != nullptr && s->kind == kind;
}

std::vector<ReceiverSpec> EvaluationReceivers(const EvaluationSpec& e) {
  if (!e.receivers.empty()) return e.receivers;
  ReceiverSpec paper;
  paper.name = "paper";
  paper.offset_m = e.receiver_offset_m;
  paper.height_m = e.receiver_height_m;
  return {paper};
}

Result<Scenario> ParseScenario(std::string_view toml_text, const std::string& source_name,
                               const std::string& base_dir, Env* env) {
  toml::table root;
  try {
    root = toml::parse(toml_text, source_name);
  } catch (const toml::parse_error& e) {
    // toml++'s description may quote the input (a key, a bad byte): escape and bound it.
    return Status::InvalidInput(fmt::format(
        "{}:{}:{}: TOML syntax error: {}", EscapeInput(source_name, internal::kMaxPathChars),
        e.source().begin.line, e.source().begin.column, EscapeInput(e.description(), 200)));
  }
  ErrorList errors(source_name);
  TableReader r(&root, "", &errors);
  Scenario s;
  s.source_name = source_name;
  ReadAcoustics(r.Sub("acoustics"), &s.acoustics);
  ReadControl(r.Sub("control"), &s.control);
  ReadCorridor(r.Sub("corridor"), &s.corridor);
  {  // the ramps' flows come from [demand.stations] when it is given (stations.cc)
    const toml::node* st = root.at_path("demand.stations").node();
    s.network.ramp_flows_from_counts = st != nullptr;
  }
  ReadNetwork(r.Sub("network"), &s.network);
  if (s.network.kind != network::NetworkKind::kCorridor && r.Has("corridor")) {
    r.Error("corridor", fmt::format("describes the road of network.kind = \"corridor\"; with "
                                    "kind \"{}\" the road is [network]: remove [corridor]",
                                    network::NetworkKindName(s.network.kind)));
  }
  ReadDemand(r.Sub("demand"), &s.demand, base_dir, env);
  ReadFleet(r.Sub("fleet"), &s.fleet);
  ReadEvaluation(r.Sub("evaluation"), &s.evaluation, ReceiverRoad(s));
  ReadScenarios(r, &s.scenarios);
  ReadExperiment(r.Sub("experiment"), &s.experiment);
  r.Finish();
  if (errors.empty()) CheckTimeGrid(s, root, &errors);
  if (errors.empty()) CrossChecks(s, r, &errors);
  if (errors.empty()) ResolveStations(s, r, env);
  if (errors.empty() && s.network.kind == network::NetworkKind::kSumo) {
    // Every configuration accepted here runs: reading a user's .net.xml is not built yet.
    r.Sub("network").Error(
        "kind",
        "\"sumo\": not runnable yet: reading a SUMO network file is not built yet "
        "(issue #25, docs/networks.md); describe the road with kind \"road\"");
  }
  if (!errors.empty()) return Status::InvalidInput(errors.Join());
  s.layout = LayoutOf(s);
  s.hash = Fnv1a64Hex(CanonicalText(s));
  return s;
}

Result<LoadedConfig> LoadConfig(const std::string& path, Env* env) {
  LoadedConfig out;
  std::error_code ec;
  if (path.empty()) {
    out.text = std::string(embedded::PaperConfigToml());
    out.base_dir = std::filesystem::current_path(ec).string();
    auto s = ParseScenario(out.text, "builtin:paper.toml", out.base_dir, env);
    if (!s.ok()) return s.status();
    out.scenario = std::move(s).value();
    return out;
  }
  {  // Bounded: a configuration is a few kB; a huge file is refused unread.
    constexpr std::uintmax_t kMaxConfigBytes = 16 << 20;
    if (std::filesystem::is_regular_file(path, ec) &&
        std::filesystem::file_size(path, ec) > kMaxConfigBytes) {
      return Status::InvalidInput(
          fmt::format("{}: longer than {} bytes: not a noisevsl configuration",
                      EscapeInput(path, internal::kMaxPathChars), kMaxConfigBytes));
    }
  }
  auto text = env->ReadFile(path);
  if (!text.ok()) {  // the message repeats the path as given: escape it
    return WithMessage(text.status(),
                       EscapeInput(text.status().message(), internal::kMaxPathChars + 100));
  }
  out.text = std::move(text).value();
  out.base_dir = std::filesystem::absolute(std::filesystem::path(path), ec)
                     .lexically_normal()
                     .parent_path()
                     .string();
  auto s = ParseScenario(out.text, path, out.base_dir, env);
  if (!s.ok()) return s.status();
  out.scenario = std::move(s).value();
  return out;
}

Result<Scenario> LoadScenario(const std::string& path, Env* env) {
  auto c = LoadConfig(path, env);
  if (!c.ok()) return c.status();
  return std::move(c->scenario);
}

}  // namespace noisevsl::config
