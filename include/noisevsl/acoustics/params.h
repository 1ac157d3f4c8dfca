// [acoustics]: the emission model's parameters (coefficient set and road conditions),
// owned by the acoustics layer. Ranges: RoadConditions' constants (cnossos.h), enforced by
// EmissionModel::Create and read with the same bounds by config.
#pragma once

#include "noisevsl/acoustics/cnossos.h"

namespace noisevsl::acoustics {

struct AcousticsSpec {
  CoefficientSet coefficients = CoefficientSet::k2015;
  RoadConditions road;  // surface, temperature_c, slope_percent, ...
};

}  // namespace noisevsl::acoustics
