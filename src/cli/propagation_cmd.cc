// noisevsl propagation --input FILE|-     one JSON propagation case in, one JSON result out
// (CNOSSOS-EU Annex II §2.5; acoustics/propagation_case.h).
#include <fmt/core.h>

#include <cstdio>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "noisevsl/acoustics/propagation_case.h"
#include "noisevsl/common/text.h"

namespace noisevsl::cli {
namespace {

// Largest case read: 10 000 terrain points and ground spans are well under 1 MiB.
constexpr std::size_t kMaxCaseBytes = 4 << 20;

constexpr std::string_view kCommand = "propagation";

int RunCase(const std::string& input) {
  std::string source;
  auto text = ReadCaseInput(input, kMaxCaseBytes, "a propagation case", &source);
  if (!text.ok()) return Fail(kCommand, text.status());
  auto c = acoustics::ParsePropagationCase(*text, source);
  if (!c.ok()) return Fail(kCommand, c.status());
  auto result = acoustics::EvaluatePropagationCase(*c);
  if (!result.ok()) return Fail(kCommand, result.status().WithContext(source));
  const std::string out = acoustics::PropagationResultToJson(*result);  // whole output first
  fmt::print("{}", out);
  return exit_code::kOk;
}

}  // namespace

Action AddPropagationCommand(CLI::App& root) {
  auto input = std::make_shared<std::string>();
  CLI::App* cmd = root.add_subcommand(
      "propagation",
      "CNOSSOS-EU propagation source -> receiver in a vertical plane: one JSON case");
  cmd->add_option("--input", *input, "JSON case file ('-' = stdin); result JSON on stdout")
      ->required();
  return [input]() -> int { return RunCase(*input); };
}

}  // namespace noisevsl::cli
