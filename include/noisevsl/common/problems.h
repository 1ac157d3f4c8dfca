// Problems: what a layer's Validate...(params) finds wrong in its parameters, each with a
// key path relative to the layer's section ("stages[2].hgv_kmh"), so that the caller
// (config: "control." + key, with the TOML line) or a direct user (Controller::Create:
// one Status) can place and report it. docs/configuration.md (who owns which section).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "noisevsl/common/status.h"

namespace noisevsl {

struct Problem {
  std::string key;      // relative to the layer's section; "" = the section itself
  std::string message;  // input fragments already quoted (common/text.h)
  int element = -1;     // index of the array-of-tables element the key lies in, or -1
};
using Problems = std::vector<Problem>;

// "<prefix><key>: <message>" per problem, one per line; Ok when there is none.
Status ProblemsStatus(const Problems& problems, std::string_view prefix);

}  // namespace noisevsl
