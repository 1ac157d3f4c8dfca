// A Scenario with the paper's control and evaluation settings, built in code (no TOML),
// for the sim/experiment tests.
#pragma once

#include <string>

#include "noisevsl/config/scenario.h"

namespace noisevsl::testing {

inline config::Scenario PaperLikeScenario() {
  config::Scenario s;
  s.control.stages = {{100, 80}, {90, 80}, {80, 80}, {70, 70}, {60, 60}};
  s.control.target.periods = {
      {"day", 7, std::nullopt}, {"evening", 19, std::nullopt}, {"night", 23, std::nullopt}};
  s.scenarios = {{"S1", "baseline", config::ScenarioKind::kStatic, {100, 80}},
                 {"S2", "dynamic VSL", config::ScenarioKind::kController, {}},
                 {"S3", "static low", config::ScenarioKind::kStatic, {60, 60}}};
  s.hash = "testhash";
  s.source_name = "test";
  s.layout = config::LayoutOf(s);
  return s;
}

}  // namespace noisevsl::testing
