// CNOSSOS-EU road source coefficient tables (Directive 2002/49/EC Annex II Appendix F,
// Tables F-1 to F-4; sets of Commission Directive (EU) 2015/996 and Commission Delegated
// Directive (EU) 2021/1226), parsed from data/cnossos/coefficients.json into flat arrays.
//
// Units: dB (AR, AP, alpha, CR, CP, a), dB per decade of v/vref (BR, beta, b), dB per
// (v - vref)/vref (BP), dB/°C (K), km/h (speeds). Band index 0..7 = 63..8000 Hz.
// The embedded file is parsed once (static, thread-safe) by EmbeddedCnossosCoefficients();
// EmissionModel::Create resolves these tables into per-model constants.
#pragma once

#include <array>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "noisevsl/acoustics/cnossos.h"
#include "noisevsl/common/status.h"

namespace noisevsl::acoustics {

// Table F-1 row of one vehicle category (one coefficient set).
struct VehicleCoefficients {
  BandLevels ar{}, br{}, ap{}, bp{};
  // Table F-3 acceleration coefficients: index 0 crossing (k = 1), 1 roundabout (k = 2).
  std::array<double, 2> cr{}, cp{};
};

// Table F-4 road surface correction: alpha per band per category, beta per category,
// and the speed range (km/h) for which the correction was derived.
struct SurfaceCoefficients {
  std::string name;         // "DEF", "NL01".."NL14", "FR_R2"
  std::string description;  // e.g. "1-layer ZOAB"
  double vmin_kmh = 0, vmax_kmh = 0;
  std::array<BandLevels, kCategories> alpha{};
  std::array<double, kCategories> beta{};
  bool in_directive = true;  // false for FR_R2 (Cerema 2016, not an Appendix F surface)
};

struct CoefficientSetTables {
  std::string label;
  std::array<VehicleCoefficients, kCategories> vehicles{};
  std::vector<SurfaceCoefficients> surfaces;  // file order: DEF, NL01..NL14, FR_R2
};

struct CnossosCoefficients {
  BandLevels a_weighting_db{};
  double reference_speed_kmh = 70.0;
  double reference_temperature_c = 20.0;
  double minimum_speed_kmh = 20.0;
  std::array<double, kCategories> temperature_k{};  // K_m, dB/°C
  BandLevels studded_a{}, studded_b{};              // Table F-2 (category 1)
  double studded_vmin_kmh = 50.0, studded_vmax_kmh = 90.0;
  std::array<CoefficientSetTables, 2> sets;  // index = static_cast<int>(CoefficientSet)

  [[nodiscard]] const CoefficientSetTables& Set(CoefficientSet s) const {
    return sets[static_cast<int>(s)];
  }
  // nullptr when the surface does not exist in the set.
  [[nodiscard]] const SurfaceCoefficients* FindSurface(CoefficientSet s,
                                                       std::string_view name) const;
};

// Parses a coefficient file laid out like data/cnossos/coefficients.json. Errors name the
// key path (e.g. "set_2015.vehicles.3.AR: expected an array of 8 numbers").
Result<CnossosCoefficients> ParseCnossosCoefficients(std::string_view json_text);

// The embedded data/cnossos/coefficients.json, parsed on first use (thread-safe).
// An error here is an internal error (the shipped file is broken).
const Result<CnossosCoefficients>& EmbeddedCnossosCoefficients();

// Names accepted by EmissionModel::Create for the "surface" key: "DEF", "NL01".."NL14".
std::span<const std::string_view> DirectiveSurfaceNames();

}  // namespace noisevsl::acoustics
