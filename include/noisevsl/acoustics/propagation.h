// CNOSSOS-EU sound propagation from one point source to one receiver in a vertical plane
// (Directive 2002/49/EC Annex II §2.5 as replaced by Commission Directive (EU) 2015/996
// and amended by Commission Delegated Directive (EU) 2021/1226): geometric divergence
// A_div (eq. 2.5.12), atmospheric absorption A_atm (eq. 2.5.13, α from ISO 9613-1),
// ground attenuation A_ground in homogeneous (eqs. 2.5.14–2.5.18) and favourable
// conditions (eqs. 2.5.19–2.5.20) over the least-squares mean plane of the terrain,
// diffraction A_dif over thin screens and terrain edges (eqs. 2.5.21–2.5.33: path
// differences, Rayleigh criterion, curved rays in favourable conditions) and the
// long-term level with the probability p of favourable conditions (eqs. 2.5.8–2.5.11).
// docs/propagation.md gives every equation with its clause.
//
// Geometry: a profile of (distance_m along the path, z_m absolute height), source and
// receiver by their distance and absolute height, source before receiver. Units: m, °C,
// %, Pa, dB. Octave bands 63 Hz–8 kHz (kBands, band index 0..7) as the source model.
// No lateral paths, no reflections on vertical walls.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "noisevsl/acoustics/cnossos.h"
#include "noisevsl/common/status.h"

namespace noisevsl::acoustics {

// Sound speed of the ground and diffraction formulas (k = 2πf/c, λ = c/f with the nominal
// band frequency): 340 m/s as the Directive fixes it.
inline constexpr double kPropagationSoundSpeedMps = 340.0;
// Exact base-10 mid-band frequencies 1000·10^(0.3k), k = −4..3 (IEC 61260), for α only.
std::array<double, kBands> ExactMidBandHz();

// Atmosphere of ISO 9613-1. Accepted ranges (closed): the standard's own.
struct Atmosphere {
  double temperature_c = 15.0;
  double humidity_pct = 70.0;  // relative humidity
  double pressure_pa = 101325.0;
};
inline constexpr double kMinAtmTemperatureC = -20.0, kMaxAtmTemperatureC = 50.0;
inline constexpr double kMinHumidityPct = 10.0, kMaxHumidityPct = 100.0;
inline constexpr double kMinPressurePa = 50000.0, kMaxPressurePa = 120000.0;
Status ValidateAtmosphere(const Atmosphere& a);  // messages name atmosphere.<key>

// Pure-tone attenuation coefficient α (dB/km) of ISO 9613-1:1993 eqs. (3)–(5) and B.1.
double AirAbsorptionDbPerKm(double frequency_hz, const Atmosphere& a);
// α per band at the exact mid-band frequencies (dB/km).
BandLevels AirAbsorptionDbPerKm(const Atmosphere& a);

struct ProfilePoint {
  double d_m = 0, z_m = 0;
};
// Ground factor G (0 hard .. 1 porous) on the interval [from_m, to_m) of the path.
struct GroundSpan {
  double from_m = 0, to_m = 0, g = 0;
};
// A thin vertical screen standing on the terrain at distance_m, its top at top_z_m.
struct Screen {
  double distance_m = 0, top_z_m = 0;
};

// Limits of a path (validated by ValidatePath, the CLI and the configuration).
inline constexpr std::size_t kMaxTerrainPoints = 10000;
inline constexpr std::size_t kMaxGroundSpans = 10000;
inline constexpr std::size_t kMaxScreens = 64;
inline constexpr double kMaxAbsDistanceM = 1e5;         // |distance| of every point
inline constexpr double kMaxAbsHeightM = 1e4;           // |z| of every point
inline constexpr double kMinPathLengthM = 0.1;          // receiver − source distance
inline constexpr double kMinHeightAboveGroundM = 0.01;  // source and receiver over terrain

struct PropagationPath {
  ProfilePoint source, receiver;      // absolute heights; source.d_m < receiver.d_m
  std::vector<ProfilePoint> terrain;  // strictly increasing d_m, covers [source, receiver]
  std::vector<GroundSpan> ground;     // ascending, contiguous, covers [source, receiver]
  double source_ground_g = 0;         // G′s, the ground factor under the source (eq. 2.5.14)
  std::vector<Screen> screens;        // strictly between source and receiver
};
// One clear message naming the key (source.z_m, terrain[3], ground[1].g, screens[0]...).
Status ValidatePath(const PropagationPath& p);

// The least-squares line z = slope·d + intercept through a terrain profile between d0 and
// d1 (the integral of the squared height difference, exact for the piecewise-linear
// profile; Annex II §2.5.6, "mean plane"). d1 − d0 < 1 cm: horizontal through the mean.
struct MeanPlane {
  double slope = 0, intercept = 0;
  [[nodiscard]] double Z(double d) const { return slope * d + intercept; }
};
MeanPlane FitMeanPlane(std::span<const ProfilePoint> terrain, double d0, double d1);
// Terrain height at d (linear between points, held at the ends).
double TerrainZ(std::span<const ProfilePoint> terrain, double d);

// Curved ray length in favourable conditions: 2Γ·asin(x/(2Γ)), Γ = max(1000, 8·d_sr)
// (eqs. 2.5.24–2.5.25); the argument is held at 1 for x > 2Γ.
double CurvedLength(double chord_m, double d_sr_m);
// Path difference δ (m) of the ray s → edges → r (eqs. 2.5.22–2.5.26): positive when the
// edges block the straight line, −(SO + OR − SR) for one edge below it; favourable uses
// curved rays (d_sr_m fixes Γ), with 2·SÂ + 2·ÂR − SÔ − ÔR − SR̂ for one edge below the
// straight line (A on SR above the edge). Intermediate edge-to-edge lengths are straight.
double PathDifference(ProfilePoint s, std::span<const ProfilePoint> edges, ProfilePoint r,
                      bool favourable, double d_sr_m);
// Δdif = 10·lg(3 + 40/λ·C″·δ) when 40/λ·C″·δ ≥ −2, else 0 (eq. 2.5.21, Ch = 1).
double DiffractionDb(double delta_m, double lambda_m, double c_second);
// C″ of multiple diffraction, e the edge-to-edge length (eq. 2.5.21); 1 for e = 0.
double MultipleDiffractionFactor(double lambda_m, double e_m);

// Attenuations of one path per band (dB). a_boundary is A_ground without diffraction and
// A_dif with it (decided per band: a blocked path always diffracts, an unblocked one when
// the Rayleigh criterion holds).
struct PathAttenuation {
  double distance_m = 0;  // direct source–receiver distance
  BandLevels a_div_db{}, a_atm_db{};
  BandLevels a_boundary_h_db{}, a_boundary_f_db{};
  // Diagnostics of the direct path.
  double g_path = 0, g_path_prime = 0;
  int edges = 0;                        // diffraction edges of the blocked path (0: line of sight)
  double delta_h_m = 0, delta_f_m = 0;  // path differences (0 without an edge candidate)
  std::array<bool, kBands> diffracted_h{}, diffracted_f{};
};
// Validates (ValidatePath, ValidateAtmosphere) and computes. Deterministic, no NaN.
Result<PathAttenuation> ComputeAttenuation(const PropagationPath& p, const Atmosphere& a);

// Levels at the receiver from a point source of power lw_db per band.
struct PathLevels {
  BandLevels l_h_db{}, l_f_db{};  // L_H, L_F = Lw − A_div − A_atm − A_boundary (eq. 2.5.8/9)
  BandLevels l_db{};              // long term, 10·lg(p·10^(L_F/10) + (1−p)·10^(L_H/10))
  BandLevels la_dba{};            // l_db + A-weighting per band
};
PathLevels ReceiverLevels(const BandLevels& lw_db, const PathAttenuation& a, double p_favourable);
// Total attenuation per band of the long-term level for p: Lw − l_db (independent of Lw).
BandLevels LongTermAttenuationDb(const PathAttenuation& a, double p_favourable);

}  // namespace noisevsl::acoustics
