// Tests of ParseEmissionCase / EvaluateEmissionCase / EmissionResultToJson.
#include "noisevsl/acoustics/emission_case.h"

#include <fmt/core.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "noisevsl/acoustics/levels.h"

namespace noisevsl::acoustics {
namespace {

using ::testing::HasSubstr;

std::string Error(std::string_view text) {
  auto r = ParseEmissionCase(text, "case.json");
  EXPECT_FALSE(r.ok()) << text;
  return r.ok() ? std::string() : r.status().message();
}

TEST(EmissionCase, DefaultsAndFullCase) {
  auto c = ParseEmissionCase(
      R"({"traffic": [{"category": "1", "flow_vph": 1000, "speed_kmh": 70}]})", "x");
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  EXPECT_EQ(c->coefficients, CoefficientSet::k2015);
  EXPECT_EQ(c->road.surface, "DEF");
  EXPECT_EQ(c->road.junction, JunctionType::kNone);
  EXPECT_EQ(c->road.studded_months, 0.0);
  ASSERT_EQ(c->traffic.size(), 1u);

  auto f = ParseEmissionCase(
      R"({"coefficients": "2021", "surface": "NL05", "temperature_c": 5, "slope_percent": -3,
    "two_way": true, "junction": {"type": "roundabout", "distance_m": 30},
    "studded_tyres": {"months": 4, "fraction": 0.5},
    "traffic": [{"category": "4b", "flow_vph": 20, "speed_kmh": 100}, {"category": "3", "flow_vph": 0, "speed_kmh": 80}]})",
      "x");
  ASSERT_TRUE(f.ok()) << f.status().ToString();
  EXPECT_EQ(f->coefficients, CoefficientSet::k2021);
  EXPECT_EQ(f->road.junction, JunctionType::kRoundabout);
  EXPECT_EQ(f->road.slope_direction, SlopeDirection::kTwoWay);
  EXPECT_DOUBLE_EQ(f->road.studded_fraction, 0.5);
  EXPECT_EQ(f->traffic[1].category, Category::k3);
}

TEST(EmissionCase, EvaluateMatchesModel) {
  auto c = ParseEmissionCase(
      R"({"surface": "NL01", "traffic": [{"category": "1", "flow_vph": 1000, "speed_kmh": 70},
    {"category": "4b", "flow_vph": 20, "speed_kmh": 10}]})",
      "x");
  ASSERT_TRUE(c.ok());
  auto r = EvaluateEmissionCase(*c);
  ASSERT_TRUE(r.ok());
  RoadConditions road;
  road.surface = "NL01";
  auto m = EmissionModel::Create(CoefficientSet::k2015, road);
  ASSERT_TRUE(m.ok());
  EXPECT_DOUBLE_EQ(r->lw_line_dba, m->LineLwATotal(c->traffic));
  EXPECT_DOUBLE_EQ(r->categories[0].lw_vehicle_dba, m->VehicleLwA(Category::k1, 70));
  EXPECT_DOUBLE_EQ(r->categories[1].speed_used_kmh, 20.0);
  EXPECT_FALSE(r->categories[1].in_surface_speed_range);  // NL01: 50..130
  const auto j = nlohmann::json::parse(EmissionResultToJson(*r));
  EXPECT_EQ(j.at("bands_hz").size(), 8u);
  EXPECT_DOUBLE_EQ(j.at("lw_line_dba").get<double>(), r->lw_line_dba);
  EXPECT_DOUBLE_EQ(j.at("categories").at("4b").at("lw_line_db")[3].get<double>(),
                   r->categories[1].lw_line_db[3]);
}

TEST(EmissionCase, ZeroFlowWritesNull) {
  auto c =
      ParseEmissionCase(R"({"traffic": [{"category": "2", "flow_vph": 0, "speed_kmh": 80}]})", "x");
  ASSERT_TRUE(c.ok());
  auto r = EvaluateEmissionCase(*c);
  ASSERT_TRUE(r.ok());
  const auto j = nlohmann::json::parse(EmissionResultToJson(*r));
  EXPECT_TRUE(j.at("lw_line_dba").is_null());
  EXPECT_TRUE(j.at("categories").at("2").at("lw_vehicle_dba").is_number());
}

TEST(EmissionCase, Errors) {
  EXPECT_THAT(Error("{\n  \"traffic\": [\n    {\"category\": \"1\",,}]}"),
              HasSubstr("case.json:3:22: malformed JSON"));
  EXPECT_THAT(
      Error(
          R"({"traffic": [{"category": "1", "flow_vph": 1, "speed_kmh": 50}, {"category": "2", "flow_vph": 1, "sped_kmh": 3}]})"),
      HasSubstr("case.json: traffic[1].sped_kmh: unknown key"));
  EXPECT_THAT(Error(R"({"junction": {"type": "crossing", "distance": 3}, "traffic": []})"),
              HasSubstr("junction.distance: unknown key"));
  EXPECT_THAT(Error(R"({"surfase": "DEF"})"), HasSubstr("surfase: unknown key"));
  EXPECT_THAT(
      Error(
          R"({"surface": "NL99", "traffic": [{"category": "1", "flow_vph": 1, "speed_kmh": 50}]})"),
      HasSubstr("surface: \"NL99\" is unknown; expected one of DEF, NL01"));
  EXPECT_THAT(Error(R"({"traffic": [{"category": "5", "flow_vph": 1, "speed_kmh": 50}]})"),
              HasSubstr("traffic[0].category"));
  EXPECT_THAT(Error(R"({"traffic": [{"category": "1", "flow_vph": 1, "speed_kmh": 0}]})"),
              HasSubstr("traffic[0].speed_kmh"));
  EXPECT_THAT(Error(R"({"traffic": [{"category": "1", "flow_vph": -1, "speed_kmh": 50}]})"),
              HasSubstr("traffic[0].flow_vph"));
  EXPECT_THAT(Error(R"({"traffic": [{"category": "1", "flow_vph": "many", "speed_kmh": 50}]})"),
              HasSubstr("traffic[0].flow_vph"));
  EXPECT_THAT(Error(R"({"traffic": [{"category": "1", "speed_kmh": 50}]})"),
              HasSubstr("traffic[0].flow_vph: missing"));
  EXPECT_THAT(
      Error(
          R"({"traffic": [{"category": "1", "flow_vph": 1, "speed_kmh": 50}, {"category": "1", "flow_vph": 2, "speed_kmh": 60}]})"),
      HasSubstr("traffic[1].category: duplicate category \"1\" (also traffic[0])"));
  EXPECT_THAT(Error(R"({"traffic": []})"), HasSubstr("traffic: expected a non-empty array"));
  EXPECT_THAT(Error(R"({})"), HasSubstr("traffic: missing"));
  EXPECT_THAT(Error(R"([1])"), HasSubstr("expected a JSON object"));
  EXPECT_THAT(
      Error(
          R"({"temperature_c": 99, "traffic": [{"category": "1", "flow_vph": 1, "speed_kmh": 50}]})"),
      HasSubstr("temperature_c"));
  EXPECT_THAT(
      Error(
          R"({"studded_tyres": {"months": 13, "fraction": 0.5}, "traffic": [{"category": "1", "flow_vph": 1, "speed_kmh": 50}]})"),
      HasSubstr("studded_tyres.months"));
  EXPECT_THAT(
      Error(
          R"({"junction": {"type": "crossing", "distance_m": -5}, "traffic": [{"category": "1", "flow_vph": 1, "speed_kmh": 50}]})"),
      HasSubstr("junction.distance_m"));
  EXPECT_THAT(
      Error(
          R"({"junction": {"type": "tunnel", "distance_m": 5}, "traffic": [{"category": "1", "flow_vph": 1, "speed_kmh": 50}]})"),
      HasSubstr("junction.type"));
  EXPECT_THAT(
      Error(
          R"({"coefficients": "2019", "traffic": [{"category": "1", "flow_vph": 1, "speed_kmh": 50}]})"),
      HasSubstr("coefficients"));
  EXPECT_THAT(
      Error(R"({"two_way": 1, "traffic": [{"category": "1", "flow_vph": 1, "speed_kmh": 50}]})"),
      HasSubstr("two_way"));
  EXPECT_THAT(
      Error(R"({"traffic": [{"category": "1", "flow_vph": 1, "speed_kmh": 50, "speed_kmh": 60}]})"),
      HasSubstr("duplicate key \"speed_kmh\""));
  EXPECT_THAT(Error(""), HasSubstr("malformed JSON"));
}

// The JSON's ranges are the model's (cnossos.h), boundary accepted, first beyond rejected.
TEST(EmissionCase, SharedRangesAndJunctionNone) {
  const std::string row = R"("traffic": [{"category": "1", "flow_vph": 1, "speed_kmh": 50}]})";
  for (double t : {kMinTemperatureC, kMaxTemperatureC}) {
    EXPECT_TRUE(ParseEmissionCase(fmt::format(R"({{"temperature_c": {}, {})", t, row), "x").ok())
        << t;
  }
  for (double sl : {kMinSlopePercent, kMaxSlopePercent}) {
    EXPECT_TRUE(ParseEmissionCase(fmt::format(R"({{"slope_percent": {}, {})", sl, row), "x").ok())
        << sl;
  }
  EXPECT_THAT(Error(fmt::format(R"({{"slope_percent": {}, {})", kMaxSlopePercent + 0.5, row)),
              HasSubstr("slope_percent: expected a number in [-100, 100], got 100.5"));
  EXPECT_THAT(Error(fmt::format(R"({{"temperature_c": {}, {})", kMinTemperatureC - 0.5, row)),
              HasSubstr("temperature_c: expected a number in [-30, 60], got -30.5"));
  auto none = ParseEmissionCase(R"({"junction": {"type": "none"}, )" + row, "x");
  ASSERT_TRUE(none.ok()) << none.status().message();
  EXPECT_EQ(none->road.junction, JunctionType::kNone);
}

TEST(EmissionCase, EchoedKeysAndValuesAreEscaped) {
  EXPECT_THAT(Error("{\"a\\nb\": 1}"), HasSubstr("case.json: \"a\\nb\": unknown key"));
  EXPECT_THAT(
      Error(
          R"({"traffic": [{"category": "1", "flow_vph": 1, "speed_kmh": 50, "speed_kmh": 60}], "\u001b": 1})"),
      HasSubstr("duplicate key \"speed_kmh\""));
  EXPECT_THAT(Error(R"({"coefficients": "\u001b[31m", "traffic": []})"),
              HasSubstr("got \"\\x1B[31m\""));
  const std::string msg = Error("{\"x\": \x01}");
  for (unsigned char c : msg) EXPECT_GE(c, 0x20) << msg;
}

}  // namespace
}  // namespace noisevsl::acoustics
