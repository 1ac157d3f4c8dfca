// noisevsl emission --input FILE|-       one JSON case in, one JSON result out
// noisevsl emission --category C --speed V [--coefficients --surface --temperature]
//                                        a readable table for one vehicle
#include <fmt/core.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <iterator>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "cli/commands.h"
#include "noisevsl/acoustics/cnossos.h"
#include "noisevsl/acoustics/emission_case.h"
#include "noisevsl/acoustics/levels.h"
#include "noisevsl/common/env.h"
#include "noisevsl/common/text.h"

namespace noisevsl::cli {
namespace {

struct EmissionOptions {
  std::string input;
  std::string category;
  double speed_kmh = 0;
  std::string coefficients = "2015";
  std::string surface = "DEF";
  double temperature_c = 20;
};

constexpr std::string_view kCommand = "emission";

std::string Cell(double db) {
  return std::isfinite(db) ? fmt::format("{:8.2f}", db) : fmt::format("{:>8}", "-");
}

// Largest emission case read (JSON; a full case is a few kB).
constexpr std::size_t kMaxCaseBytes = 16 << 20;

int RunCase(const EmissionOptions& o) {
  std::string source;
  auto text = ReadCaseInput(o.input, kMaxCaseBytes, "an emission case", &source);
  if (!text.ok()) return Fail(kCommand, text.status());
  auto c = acoustics::ParseEmissionCase(*text, source);
  if (!c.ok()) return Fail(kCommand, c.status());
  auto result = acoustics::EvaluateEmissionCase(*c);
  if (!result.ok()) return Fail(kCommand, result.status().WithContext(source));
  const std::string out = acoustics::EmissionResultToJson(*result);  // whole output first
  fmt::print("{}", out);
  return exit_code::kOk;
}

int RunVehicle(const EmissionOptions& o) {
  auto cat = acoustics::ParseCategory(o.category);
  if (!cat)
    return Fail(kCommand, Status::InvalidInput(fmt::format(
                              "--category: expected 1, 2, 3, 4a or 4b, got \"{}\"", o.category)));
  if (!(o.speed_kmh > 0 && o.speed_kmh <= 300)) {
    return Fail(kCommand, Status::InvalidInput(fmt::format(
                              "--speed: expected a number in (0, 300] km/h, got {}", o.speed_kmh)));
  }
  auto set = acoustics::ParseCoefficientSet(o.coefficients);
  if (!set)
    return Fail(kCommand,
                Status::InvalidInput(fmt::format(
                    "--coefficients: expected 2015 or 2021, got \"{}\"", o.coefficients)));
  acoustics::RoadConditions road;
  road.surface = o.surface;
  road.temperature_c = o.temperature_c;
  auto model = acoustics::EmissionModel::Create(*set, road);
  if (!model.ok()) {
    // Name the command-line option rather than the JSON key.
    std::string msg = model.status().message();
    if (msg.rfind("surface:", 0) == 0) msg = "--" + msg;
    if (msg.rfind("temperature_c:", 0) == 0) msg = "--temperature:" + msg.substr(14);
    return Fail(kCommand, Status::InvalidInput(msg));
  }
  const auto spec = model->VehicleComponents(*cat, o.speed_kmh);
  std::string out = fmt::format(
      "CNOSSOS-EU {} set, category {}, {} km/h{}, surface {}, {} °C (single vehicle, dB re 1 pW)\n",
      acoustics::CoefficientSetName(*set), acoustics::CategoryName(*cat), o.speed_kmh,
      o.speed_kmh < 20 ? " (evaluated at 20 km/h)" : "", o.surface, o.temperature_c);
  if (!model->InSurfaceSpeedRange(std::max(o.speed_kmh, 20.0))) {
    out +=
        fmt::format("note: speed outside the surface's validity range {}..{} km/h (extrapolated)\n",
                    model->surface_vmin_kmh(), model->surface_vmax_kmh());
  }
  out += fmt::format("{:>7} {:>8} {:>8} {:>8} {:>8}\n", "band_hz", "rolling", "propuls", "total",
                     "A-wtd");
  for (int i = 0; i < acoustics::kBands; ++i) {
    out += fmt::format("{:>7} {} {} {} {}\n", acoustics::kBandCentresHz[i], Cell(spec.rolling[i]),
                       Cell(spec.propulsion[i]), Cell(spec.total[i]),
                       Cell(spec.total[i] + acoustics::kAWeightingDb[i]));
  }
  out += fmt::format("LW,A = {:.2f} dB(A)\n", model->VehicleLwA(*cat, o.speed_kmh));
  fmt::print("{}", out);
  return exit_code::kOk;
}

}  // namespace

Action AddEmissionCommand(CLI::App& root) {
  auto o = std::make_shared<EmissionOptions>();
  CLI::App* cmd = root.add_subcommand(
      "emission", "CNOSSOS-EU road source emission: one JSON case, or one vehicle");
  auto* input =
      cmd->add_option("--input", o->input, "JSON case file ('-' = stdin); result JSON on stdout");
  auto* category =
      cmd->add_option("--category", o->category, "one vehicle: category 1, 2, 3, 4a or 4b");
  auto* speed = cmd->add_option("--speed", o->speed_kmh, "one vehicle: speed in km/h");
  auto* coef = cmd->add_option("--coefficients", o->coefficients,
                               "one vehicle: coefficient set 2015 (default) or 2021");
  auto* surface = cmd->add_option("--surface", o->surface,
                                  "one vehicle: road surface DEF (default), NL01..NL14");
  auto* temp = cmd->add_option("--temperature", o->temperature_c,
                               "one vehicle: air temperature in °C (default 20)");
  input->excludes(category)->excludes(speed)->excludes(coef)->excludes(surface)->excludes(temp);
  category->needs(speed);
  speed->needs(category);
  return [o, input, category]() -> int {
    if (input->count() > 0) return RunCase(*o);
    if (category->count() > 0) return RunVehicle(*o);
    return Fail(kCommand, Status::InvalidInput("expected --input FILE, or --category C --speed V"));
  };
}

}  // namespace noisevsl::cli
