// One CNOSSOS-EU emission case as read by `noisevsl emission --input FILE`: the road
// conditions and the traffic per category, and the computed single-vehicle and line-source
// levels (Directive 2002/49/EC Annex II §2.2; paper §II-C Eq. 1–3).
//
// Input JSON (every key but "traffic" optional):
//   {"coefficients": "2015"|"2021", "surface": "DEF"|"NL01".."NL14", "temperature_c": 20,
//    "slope_percent": 0, "two_way": false,
//    "junction": {"type": "none"|"crossing"|"roundabout", "distance_m": 50},  (absent: none)
//    "studded_tyres": {"months": 4, "fraction": 0.5},                    (absent: none)
//    "traffic": [{"category": "1", "flow_vph": 1000, "speed_kmh": 70}, ...]}
// Units: flow veh/h, speed km/h, levels dB re 1 pW (per metre for line sources).
// Unknown keys, duplicate keys and duplicate categories are rejected. Ranges of the road
// conditions are the model's own (cnossos.h: kMinTemperatureC, kMinSlopePercent, ...);
// distance_m is required unless the type is "none". Input fragments in messages are quoted
// and escaped (common/text.h).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "noisevsl/acoustics/cnossos.h"
#include "noisevsl/common/status.h"

namespace noisevsl::acoustics {

struct EmissionCase {
  CoefficientSet coefficients = CoefficientSet::k2015;
  RoadConditions road;
  std::vector<CategoryFlow> traffic;  // at least one entry, categories distinct
};

// Parses and validates one case (including EmissionModel::Create's checks). Errors are
// prefixed with source_name and name the key path ("traffic[1].speed_kmh") or, for
// malformed JSON, the line and column. Never throws.
Result<EmissionCase> ParseEmissionCase(std::string_view json_text, std::string_view source_name);

struct CategoryEmission {
  Category category;
  double speed_used_kmh;  // max(speed, 20): the speed of both the power and the flow term
  bool in_surface_speed_range;
  BandLevels lw_vehicle_db;
  double lw_vehicle_dba;
  BandLevels lw_line_db;  // -inf for zero flow
  double lw_line_dba;
};

struct EmissionResult {
  CoefficientSet coefficients;
  std::string surface;
  double surface_vmin_kmh, surface_vmax_kmh;
  BandLevels lw_line_db;  // all categories, energetic sum per band
  double lw_line_dba;
  std::vector<CategoryEmission> categories;  // input order
};

Result<EmissionResult> EvaluateEmissionCase(const EmissionCase& c);

// The result as JSON text (keys of the CLI contract; -inf written as null), ending in '\n'.
std::string EmissionResultToJson(const EmissionResult& r);

}  // namespace noisevsl::acoustics
