// One CNOSSOS-EU propagation case as read by `noisevsl propagation --input FILE`: a source,
// a receiver and the vertical plane between them, and the computed attenuations and
// levels per band (Annex II §2.5; propagation.h, docs/propagation.md).
//
// Input JSON (heights absolute, distances along the path in m):
//   {"source": {"distance_m": 0, "z_m": 1}, "receiver": {"distance_m": 194.165, "z_m": 4},
//    "terrain": [[d_m, z_m], ...], "ground": [[from_m, to_m, G], ...],
//    "source_ground_g": G′s, "screens": [{"distance_m": d, "top_z_m": z}, ...],
//    "atmosphere": {"temperature_c": 15, "humidity_pct": 70, "pressure_pa": 101325},
//    "p_favourable": p, "lw_db": [8 band levels, dB re 1 pW]}
// Optional: "screens" (none), "atmosphere" and each of its keys (the values shown).
// Terrain and ground cover the path (ValidatePath); the diffraction edges are found from
// terrain and screens. Unknown keys, duplicate keys and out-of-range values are rejected
// with one message naming the key path (terrain[3][1]); input fragments are escaped.
#pragma once

#include <string>
#include <string_view>

#include "noisevsl/acoustics/propagation.h"
#include "noisevsl/common/status.h"

namespace noisevsl::acoustics {

struct PropagationCase {
  PropagationPath path;
  Atmosphere atmosphere;
  double p_favourable = 0.5;
  BandLevels lw_db{};
};

inline constexpr double kMinCaseLwDb = -100.0, kMaxCaseLwDb = 250.0;

// Parses and validates one case (including ValidatePath and ValidateAtmosphere). Errors are
// prefixed with source_name and name the key path or, for malformed JSON, line and column.
// Never throws.
Result<PropagationCase> ParsePropagationCase(std::string_view json_text,
                                             std::string_view source_name);

struct PropagationResult {
  PathAttenuation attenuation;
  PathLevels levels;
};
// Cannot fail on a parsed case.
Result<PropagationResult> EvaluatePropagationCase(const PropagationCase& c);

// {"bands_hz", "a_div_db", "a_atm_db", "homogeneous": {"a_boundary_db", "l_db"},
//  "favourable": {...}, "l_db", "la_dba"} (keys sorted), ending in '\n'.
std::string PropagationResultToJson(const PropagationResult& r);

}  // namespace noisevsl::acoustics
