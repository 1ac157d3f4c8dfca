// CNOSSOS-EU propagation (acoustics/propagation.h): the ISO/TR 17534-4 cases TC01–TC03
// within 0.02 dB in every band for every quantity given (tests/golden/, PROVENANCE in
// data/cnossos/PROVENANCE.md), ISO 9613-1 air absorption, the mean plane, and properties of
// screens and terrain edges.
#include "noisevsl/acoustics/propagation.h"

#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "noisevsl/acoustics/propagation_case.h"
#include "testing/fixtures.h"

namespace noisevsl::acoustics {
namespace {

using nlohmann::json;

const json& Golden() {
  static const json kGolden = json::parse(
      test::ReadFile(std::string(NOISEVSL_TEST_DATA_DIR) + "/golden/iso17534_4_tc01_tc03.json"));
  return kGolden;
}

void ExpectBands(const json& expected, const BandLevels& got, double tol, const std::string& what) {
  ASSERT_EQ(expected.size(), static_cast<std::size_t>(kBands)) << what;
  for (int i = 0; i < kBands; ++i) {
    EXPECT_NEAR(got[i], expected[static_cast<std::size_t>(i)].get<double>(), tol)
        << what << " at " << kBandCentresHz[i] << " Hz";
  }
}

class Iso17534 : public ::testing::TestWithParam<int> {};

TEST_P(Iso17534, EveryQuantityWithinTolerance) {
  const json& c = Golden().at("cases").at(static_cast<std::size_t>(GetParam()));
  const double tol = Golden().at("provenance").at("tolerance_db").get<double>();
  ASSERT_DOUBLE_EQ(tol, 0.02);
  SCOPED_TRACE(c.at("id").get<std::string>());
  auto parsed = ParsePropagationCase(c.at("input").dump(), "case.json");
  ASSERT_TRUE(parsed.ok()) << parsed.status().message();
  auto r = EvaluatePropagationCase(*parsed);
  ASSERT_TRUE(r.ok()) << r.status().message();
  const json& e = c.at("expected");
  int checked = 0;
  for (const auto& [key, value] : e.items()) {
    if (key == "a_div_db")
      ExpectBands(value, r->attenuation.a_div_db, tol, key);
    else if (key == "a_atm_db")
      ExpectBands(value, r->attenuation.a_atm_db, tol, key);
    else if (key == "l_db")
      ExpectBands(value, r->levels.l_db, tol, key);
    else if (key == "la_dba")
      ExpectBands(value, r->levels.la_dba, tol, key);
    else if (key == "homogeneous" || key == "favourable") {
      const bool h = key == "homogeneous";
      for (const auto& [k2, v2] : value.items()) {
        if (k2 == "a_boundary_db") {
          ExpectBands(v2, h ? r->attenuation.a_boundary_h_db : r->attenuation.a_boundary_f_db, tol,
                      key + "." + k2);
        } else if (k2 == "l_db") {
          ExpectBands(v2, h ? r->levels.l_h_db : r->levels.l_f_db, tol, key + "." + k2);
        } else {
          ADD_FAILURE() << "unchecked expected quantity " << key << "." << k2;
        }
        ++checked;
      }
      continue;
    } else {
      ADD_FAILURE() << "unchecked expected quantity " << key;
    }
    ++checked;
  }
  EXPECT_EQ(checked, 8);
  // The JSON output carries the same numbers.
  const json out = json::parse(PropagationResultToJson(*r));
  EXPECT_NEAR(out.at("favourable").at("a_boundary_db").at(4).get<double>(),
              e.at("favourable").at("a_boundary_db").at(4).get<double>(), tol);
  EXPECT_EQ(out.at("bands_hz").size(), 8u);
}

INSTANTIATE_TEST_SUITE_P(Tc01To03, Iso17534, ::testing::Values(0, 1, 2),
                         [](const auto& info) { return "TC0" + std::to_string(info.param + 1); });

TEST(AirAbsorption, Iso9613AtTenDegreesSeventyPercent) {
  // README of the reference: α at 10 °C / 70 % at the exact mid-band frequencies.
  const BandLevels expected = {0.12, 0.41, 1.04, 1.93, 3.66, 9.66, 32.77, 116.88};
  const BandLevels got = AirAbsorptionDbPerKm(Atmosphere{10, 70, 101325});
  for (int i = 0; i < kBands; ++i) EXPECT_NEAR(got[i], expected[i], 0.005) << i;
  // ISO 9613-2 Table 2 (20 °C, 70 %, exact mid-band frequencies): 1 kHz 5.0 dB/km,
  // 4 kHz 22.9 dB/km, 8 kHz 76.6 dB/km (rounded there).
  const BandLevels warm = AirAbsorptionDbPerKm(Atmosphere{20, 70, 101325});
  EXPECT_NEAR(warm[4], 5.0, 0.05);
  EXPECT_NEAR(warm[6], 22.9, 0.05);
  EXPECT_NEAR(warm[7], 76.6, 0.05);
  // Exact and nominal frequencies differ at 8 kHz by more than a rounding.
  EXPECT_GT(AirAbsorptionDbPerKm(8000.0, Atmosphere{10, 70, 101325}) - got[7], 1.0);
}

TEST(AirAbsorption, ExactMidBandFrequencies) {
  const auto f = ExactMidBandHz();
  EXPECT_NEAR(f[0], 63.0957, 1e-3);
  EXPECT_DOUBLE_EQ(f[4], 1000.0);
  EXPECT_NEAR(f[7], 7943.28, 1e-2);
}

TEST(MeanPlane, ExactForLinesAndLeastSquaresForSteps) {
  const std::vector<ProfilePoint> line = {{0, 1}, {50, 6}, {100, 11}};
  MeanPlane m = FitMeanPlane(line, 0, 100);
  EXPECT_NEAR(m.slope, 0.1, 1e-12);
  EXPECT_NEAR(m.intercept, 1.0, 1e-10);
  // Clipped to [20, 60]: still the same line.
  m = FitMeanPlane(line, 20, 60);
  EXPECT_NEAR(m.Z(40), 5.0, 1e-10);
  // A step 0 → 2 at the middle of [0, 10]: the least-squares line of a step function,
  // slope 6·(2A − B·L)/L³ with A = ∫u z = 75, B = ∫z = 10 → 0.3, through the mean 1 at 5.
  const std::vector<ProfilePoint> step = {{0, 0}, {5, 0}, {5.000001, 2}, {10, 2}};
  m = FitMeanPlane(step, 0, 10);
  EXPECT_NEAR(m.slope, 0.3, 1e-5);
  EXPECT_NEAR(m.Z(5), 1.0, 1e-5);
}

TEST(Diffraction, FormulaAndBounds) {
  EXPECT_NEAR(DiffractionDb(0.0, 1.0, 1.0), 10 * std::log10(3.0), 1e-12);
  EXPECT_EQ(DiffractionDb(-0.05, 1.0, 1.0), 0.0);  // 40δ/λ = −2 − ε → 0
  EXPECT_NEAR(DiffractionDb(1.0, 0.34, 1.0), 10 * std::log10(3 + 40 / 0.34), 1e-12);
  EXPECT_DOUBLE_EQ(MultipleDiffractionFactor(1.0, 0.0), 1.0);
  EXPECT_NEAR(MultipleDiffractionFactor(0.01, 1000.0), 3.0, 1e-6);
}

TEST(Diffraction, CurvedLengthIsTheArcOverTheChord) {
  // Γ = max(1000, 8 d): 2000·asin(100/2000) = 100.0417 m.
  EXPECT_NEAR(CurvedLength(100, 100), 2000 * std::asin(0.05), 1e-9);
  EXPECT_GT(CurvedLength(100, 100), 100);
  EXPECT_NEAR(CurvedLength(100, 500), 8000 * std::asin(100.0 / 8000), 1e-9);  // Γ = 4000
  EXPECT_NEAR(CurvedLength(2000, 100), 1000 * std::numbers::pi, 1e-9);        // held at asin(1)
}

double Lambda63() { return kPropagationSoundSpeedMps / 63.0; }

PropagationPath Flat(double dr, double g, double zs = 0.05, double zr = 4) {
  PropagationPath p;
  p.source = {0, zs};
  p.receiver = {dr, zr};
  p.terrain = {{0, 0}, {dr, 0}};
  p.ground = {{0, dr, g}};
  return p;
}

TEST(Diffraction, PathDifferenceSign) {
  const ProfilePoint s{0, 1}, r{100, 4};
  const std::array<ProfilePoint, 1> above{ProfilePoint{50, 5}}, below{ProfilePoint{50, 1}};
  EXPECT_GT(PathDifference(s, above, r, false, 100), 0);
  EXPECT_LT(PathDifference(s, below, r, false, 100), 0);
  // On the line: zero, homogeneous; slightly negative favourable (the curved ray passes over).
  const std::array<ProfilePoint, 1> on{ProfilePoint{50, 2.5}};
  EXPECT_NEAR(PathDifference(s, on, r, false, 100), 0, 1e-12);
  EXPECT_LT(PathDifference(s, on, r, true, 100), 0);
  // Curved rays shorten the detour over a blocking edge.
  EXPECT_LT(PathDifference(s, above, r, true, 100), PathDifference(s, above, r, false, 100));
}

TEST(Screens, BlockingScreenDiffractsEveryBandAndAttenuates) {
  PropagationPath p = Flat(30, 1.0);
  auto free = ComputeAttenuation(p, Atmosphere{});
  ASSERT_TRUE(free.ok());
  EXPECT_EQ(free->edges, 0);
  p.screens = {{10, 4}};  // 4 m barrier at 10 m
  auto wall = ComputeAttenuation(p, Atmosphere{});
  ASSERT_TRUE(wall.ok()) << wall.status().message();
  EXPECT_EQ(wall->edges, 1);
  EXPECT_GT(wall->delta_h_m, 0);
  for (int i = 0; i < kBands; ++i) {
    EXPECT_TRUE(wall->diffracted_h[i]);
    EXPECT_GT(wall->a_boundary_h_db[i], free->a_boundary_h_db[i] + 3) << i;
    EXPECT_LE(wall->a_boundary_h_db[i], 25 + 3 + 3);
    EXPECT_DOUBLE_EQ(wall->a_div_db[i], free->a_div_db[i]);  // direct distance kept
  }
}

TEST(Screens, LowScreenFarBelowTheRayChangesNothing) {
  PropagationPath p = Flat(50, 0.5, 1, 4);
  auto free = ComputeAttenuation(p, Atmosphere{});
  p.screens = {{25, 0.2}};
  auto low = ComputeAttenuation(p, Atmosphere{});
  ASSERT_TRUE(free.ok() && low.ok());
  for (int i = 0; i < kBands; ++i) {
    EXPECT_FALSE(low->diffracted_h[i]);
    EXPECT_DOUBLE_EQ(low->a_boundary_h_db[i], free->a_boundary_h_db[i]);
    EXPECT_DOUBLE_EQ(low->a_boundary_f_db[i], free->a_boundary_f_db[i]);
  }
}

TEST(Terrain, FlatProfileWithManyVerticesEqualsTwoPoints) {
  // Intermediate vertices on flat ground never pass the Rayleigh criterion (δ′ = −δ).
  PropagationPath a = Flat(194.165, 0.5, 1, 4);
  PropagationPath b = a;
  b.terrain.clear();
  for (int i = 0; i <= 100; ++i) b.terrain.push_back({194.165 * i / 100, 0});
  auto ra = ComputeAttenuation(a, Atmosphere{10, 70, 101325});
  auto rb = ComputeAttenuation(b, Atmosphere{10, 70, 101325});
  ASSERT_TRUE(ra.ok() && rb.ok());
  for (int i = 0; i < kBands; ++i) {
    EXPECT_NEAR(ra->a_boundary_h_db[i], rb->a_boundary_h_db[i], 1e-9);
    EXPECT_NEAR(ra->a_boundary_f_db[i], rb->a_boundary_f_db[i], 1e-9);
  }
}

TEST(Terrain, HillBetweenIsAnEdgeAndSlopesMoveTheMeanPlane) {
  PropagationPath p = Flat(200, 0.0, 1, 4);
  p.terrain = {{0, 0}, {100, 10}, {200, 0}};
  auto r = ComputeAttenuation(p, Atmosphere{});
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->edges, 1);
  EXPECT_GT(r->delta_h_m, 0);
  EXPECT_GT(r->a_boundary_h_db[4], 5.0);
}

TEST(Terrain, RayleighCriterionDecidesPerBandBelowTheRay) {
  // A hump 0.2 m below the straight ray: unblocked (δ < 0). At 63 Hz δ > λ/4 − δ′ fails
  // (open-ground A_ground); at 250 Hz both conditions hold and the edge diffracts.
  PropagationPath p = Flat(100, 0.5, 1, 4);
  p.source_ground_g = 0.5;
  p.terrain = {{0, 0}, {40, 0}, {50, 2.3}, {60, 0}, {100, 0}};
  auto r = ComputeAttenuation(p, Atmosphere{});
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->edges, 0);
  EXPECT_LT(r->delta_h_m, 0);
  EXPECT_GT(r->delta_h_m, -Lambda63() / 20);
  EXPECT_LT(r->delta_f_m, r->delta_h_m);  // the curved ray passes higher
  EXPECT_FALSE(r->diffracted_h[0]);
  EXPECT_TRUE(r->diffracted_h[2]);
  EXPECT_TRUE(r->diffracted_f[2]);
  auto open = ComputeAttenuation(Flat(100, 0.5, 1, 4), Atmosphere{});
  EXPECT_NE(r->a_boundary_h_db[2], open->a_boundary_h_db[2]);
}

TEST(Levels, LongTermIsBetweenHomogeneousAndFavourable) {
  PropagationPath p = Flat(194.165, 0.5, 1, 4);
  auto r = ComputeAttenuation(p, Atmosphere{10, 70, 101325});
  ASSERT_TRUE(r.ok());
  BandLevels lw;
  lw.fill(93);
  const PathLevels h = ReceiverLevels(lw, *r, 0.0), f = ReceiverLevels(lw, *r, 1.0);
  const PathLevels m = ReceiverLevels(lw, *r, 0.5);
  const BandLevels att = LongTermAttenuationDb(*r, 0.5);
  for (int i = 0; i < kBands; ++i) {
    EXPECT_DOUBLE_EQ(h.l_db[i], h.l_h_db[i]);
    EXPECT_NEAR(f.l_db[i], f.l_f_db[i], 1e-12);
    EXPECT_GE(m.l_db[i], std::min(m.l_h_db[i], m.l_f_db[i]) - 1e-12);
    EXPECT_LE(m.l_db[i], std::max(m.l_h_db[i], m.l_f_db[i]) + 1e-12);
    EXPECT_NEAR(93 - att[i], m.l_db[i], 1e-9);
  }
}

TEST(Validation, NamesTheKey) {
  PropagationPath p = Flat(30, 0.5);
  p.ground = {{0, 10, 0.5}, {12, 30, 0.5}};
  auto r = ComputeAttenuation(p, Atmosphere{});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message().rfind("ground[1]:", 0), 0u) << r.status().message();
  p = Flat(30, 0.5);
  p.terrain = {{0, 0}, {20, 0}};
  r = ComputeAttenuation(p, Atmosphere{});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message().rfind("terrain: must cover", 0), 0u) << r.status().message();
  p = Flat(30, 0.5);
  p.screens = {{30, 5}};
  r = ComputeAttenuation(p, Atmosphere{});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message().rfind("screens[0].distance_m", 0), 0u);
  r = ComputeAttenuation(Flat(30, 0.5), Atmosphere{60, 70, 101325});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message().rfind("atmosphere.temperature_c", 0), 0u);
}

// Properties over random flat sites (G, heights, distance) and screens.
rc::Gen<PropagationPath> FlatSite() {
  return rc::gen::map(rc::gen::tuple(rc::gen::inRange(0, 101), rc::gen::inRange(5, 400),
                                     rc::gen::inRange(1, 3000), rc::gen::inRange(0, 101)),
                      [](const std::tuple<int, int, int, int>& t) {
                        const auto [g, zs_cm, dr_dm, gs] = t;
                        PropagationPath p = Flat(5 + dr_dm / 10.0, g / 100.0, zs_cm / 100.0, 4.0);
                        p.source_ground_g = gs / 100.0;
                        return p;
                      });
}

RC_GTEST_PROP(PropagationProperties, FiniteAndDeterministic, ()) {
  PropagationPath p = *FlatSite();
  const double at = *rc::gen::inRange(1, 99) / 100.0;
  const double top = *rc::gen::inRange(0, 1500) / 100.0;
  p.screens = {{p.receiver.d_m * at, top}};
  auto a = ComputeAttenuation(p, Atmosphere{});
  auto b = ComputeAttenuation(p, Atmosphere{});
  RC_ASSERT(a.ok());
  for (int i = 0; i < kBands; ++i) {
    RC_ASSERT(std::isfinite(a->a_boundary_h_db[i]));
    RC_ASSERT(std::isfinite(a->a_boundary_f_db[i]));
    RC_ASSERT(a->a_boundary_h_db[i] == b->a_boundary_h_db[i]);
    RC_ASSERT(a->a_boundary_f_db[i] == b->a_boundary_f_db[i]);
  }
}

// Over flat reflecting ground (G = 0), a screen that blocks the line of sight never makes it
// louder than the open path: A_dif ≥ 10·lg 3 − 3 − 3 > −3 dB = A_ground,H. (Over porous
// ground this does not hold for low grazing screens: eqs. 2.5.31–2.5.33 then remove part of
// a strong ground dip; docs/propagation.md gives the worst case found.)
RC_GTEST_PROP(PropagationProperties, BlockingScreenNeverLouderOverHardGround, ()) {
  PropagationPath p = *FlatSite();
  p.ground[0].g = 0;
  auto free = ComputeAttenuation(p, Atmosphere{});
  RC_ASSERT(free.ok());
  const double at = *rc::gen::inRange(5, 95) / 100.0;
  const double d = p.receiver.d_m * at;
  const double line = p.source.z_m + at * (p.receiver.z_m - p.source.z_m);
  p.screens = {{d, line + *rc::gen::inRange(1, 1000) / 100.0}};
  auto wall = ComputeAttenuation(p, Atmosphere{});
  RC_ASSERT(wall.ok());
  RC_ASSERT(wall->edges == 1);
  RC_ASSERT(wall->delta_h_m > 0);
  for (int i = 0; i < kBands; ++i) {
    RC_ASSERT(wall->diffracted_h[i]);
    RC_ASSERT(wall->a_boundary_h_db[i] >= free->a_boundary_h_db[i] - 1e-9);
  }
}

// Raising a blocking screen by 10 µm changes A_dif by little (continuity above the ray), and
// a higher screen gives a larger path difference. Near grazing A_dif is steep (at 8 kHz,
// d A_dif / d delta = 10 lg e · 40 / (3 lambda) ≈ 1.4 dB per mm of path difference), so the
// step is small against it: a 1 mm step exceeded 0.2 dB in about 1 of 20 runs of 100 cases.
RC_GTEST_PROP(PropagationProperties, ContinuousInScreenHeight, ()) {
  PropagationPath p = *FlatSite();
  const double at = *rc::gen::inRange(5, 95) / 100.0;
  const double line = p.source.z_m + at * (p.receiver.z_m - p.source.z_m);
  const double top = line + *rc::gen::inRange(1, 1000) / 100.0;
  p.screens = {{p.receiver.d_m * at, top}};
  auto a = ComputeAttenuation(p, Atmosphere{});
  p.screens[0].top_z_m = top + 1e-5;
  auto b = ComputeAttenuation(p, Atmosphere{});
  RC_ASSERT(a.ok() && b.ok());
  RC_ASSERT(b->delta_h_m > a->delta_h_m);
  for (int i = 0; i < kBands; ++i) {
    RC_ASSERT(std::abs(b->a_boundary_h_db[i] - a->a_boundary_h_db[i]) < 0.05);
    RC_ASSERT(std::abs(b->a_boundary_f_db[i] - a->a_boundary_f_db[i]) < 0.05);
  }
}

// Ground: A_ground,H is −3 dB on hard ground (G_path = 0) and never below −3(1 − G′path);
// A_ground,F never below −9 dB (its lower bound at most triples).
RC_GTEST_PROP(PropagationProperties, GroundBounds, ()) {
  PropagationPath p = *FlatSite();
  auto r = ComputeAttenuation(p, Atmosphere{});
  RC_ASSERT(r.ok());
  for (int i = 0; i < kBands; ++i) {
    if (r->g_path == 0) {
      RC_ASSERT(r->a_boundary_h_db[i] == -3.0);
    } else {
      RC_ASSERT(r->a_boundary_h_db[i] >= -3.0 * (1 - r->g_path_prime) - 1e-12);
    }
    RC_ASSERT(r->a_boundary_f_db[i] >= -9.0);
  }
}

}  // namespace
}  // namespace noisevsl::acoustics
