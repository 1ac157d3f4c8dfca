// The libsumo SimulatorBackend (sim/sumo_backend.h).
#include "noisevsl/sim/sumo_backend.h"

#include <fmt/core.h>

#include <cstdio>

#include "noisevsl/sim/network_xml.h"
#include "noisevsl/sim/sumo_files.h"
#include "noisevsl/sim/sumo_info.h"
#include "noisevsl/sim/sumo_simulator.h"

namespace noisevsl::sim {
namespace {

// Each gantry's zones as the adapter reads them (sim/network_xml.h names the junctions
// and loops as the network and detectors files have them).
std::vector<GantryZoneEdges> ZonesOf(const network::Layout& layout) {
  std::vector<GantryZoneEdges> out;
  for (std::size_t g = 0; g < layout.gantries.size(); ++g) {
    const network::GantryLayout& gl = layout.gantries[g];
    GantryZoneEdges z;
    z.e1 = gl.e1.edges;
    z.e2 = gl.e2.edges;
    for (std::size_t i = 1; i < gl.e1.edges.size(); ++i)
      z.e1_junctions.push_back(JunctionId(MainlineIndex(layout, gl.e1.edges[i])));
    z.gantry_junction = JunctionId(MainlineIndex(layout, gl.e2.edges.front()));
    z.end_loops = EndLoopIds(layout, g);
    out.push_back(std::move(z));
  }
  return out;
}

class SumoBackendImpl final : public SimulatorBackend {
 public:
  std::string Version() override { return LinkedSumoVersion(); }

  Result<SumoFiles> WriteInputs(const config::Scenario& scenario,
                                const std::vector<std::array<double, 5>>& hourly_vph,
                                const std::string& dir, Env* env) override {
    return WriteSumoFiles(scenario, hourly_vph, dir, env);
  }

  // libsumo (linked in) and netconvert (a child process) must be the same SUMO release,
  // and at least 1.15 (the version the adapter is written and measured against). The
  // netconvert release is the one the network file names (`netconvert --version` if none).
  Status CheckTools(const SumoFiles& files) override {
    const std::string linked = LinkedSumoVersion();  // "SUMO 1.15.0"
    const std::size_t digit = linked.find_first_of("0123456789");
    const std::string linked_number =
        linked.substr(digit == std::string::npos ? linked.size() : digit);
    int major = 0, minor = 0;
    if (std::sscanf(linked_number.c_str(), "%d.%d", &major, &minor) != 2 || major < 1 ||
        (major == 1 && minor < 15)) {
      return Status::External(
          fmt::format("noisevsl needs SUMO 1.15 or newer, but is linked against {}", linked));
    }
    auto tool = files.netconvert_version.empty() ? SumoToolVersion("netconvert")
                                                 : Result<std::string>(files.netconvert_version);
    if (!tool.ok()) return tool.status();
    if (tool.value() != linked_number) {
      return Status::External(fmt::format(
          "netconvert on PATH is SUMO {}, but noisevsl is linked against libsumo {}: install one "
          "SUMO release (Debian: apt-get install sumo) or put the matching netconvert first on "
          "PATH",
          tool.value(), linked_number));
    }
    return Status::Ok();
  }

  Result<std::unique_ptr<Simulator>> Start(const StartRequest& request) override {
    if (request.scenario == nullptr || request.files == nullptr)
      return Status::Internal("SumoBackend::Start: no scenario or no SUMO files");
    SumoStartOptions opts;
    opts.config_file = request.files->config_file;
    opts.gantries = ZonesOf(request.scenario->layout);
    for (const network::CountSection& c : request.scenario->layout.counts)
      opts.count_loops.push_back(CountLoopIds(c));
    if (request.scenario->layout.kind != network::NetworkKind::kCorridor)
      for (const network::MainlineEdge& e : request.scenario->layout.mainline)
        opts.mainline.push_back(e.id);
    opts.seed = request.seed;
    opts.step_length_s = request.scenario->evaluation.step_length_s;
    opts.groups = request.scenario->control.groups;
    opts.category_of = [](std::string_view id) { return CategoryFromTypeId(id); };
    opts.actuation = request.scenario->control.actuation;
    return StartSumo(opts);
  }
};

}  // namespace

SimulatorBackend& SumoBackend() {
  static SumoBackendImpl backend;
  return backend;
}

}  // namespace noisevsl::sim
