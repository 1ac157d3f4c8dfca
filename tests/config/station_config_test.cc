// [demand.station] and [control.actuation]: values, errors by key path, and the hash of the
// default configuration unchanged by their absence (docs/configuration.md).
#include <gtest/gtest.h>

#include <string>

#include "config/parse.h"
#include "noisevsl/common/embedded.h"
#include "noisevsl/config/scenario.h"

namespace noisevsl::config {
namespace {

using test_parse::Errors;
using test_parse::Parse;

TEST(StationConfig, BuiltinStationParsesWithDefaults) {
  auto s = Parse("[demand.station]\nnumber = 6912\n");
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  EXPECT_TRUE(s->demand.station.enabled());
  EXPECT_EQ(s->demand.station.file, embedded::kStationsA66Name);
  EXPECT_EQ(s->demand.station.number, 6912);
  EXPECT_EQ(s->demand.station.day_start_h, 6);
  EXPECT_EQ(s->demand.station.class_map.at("L2"), "3");
  EXPECT_NE(CanonicalText(*s).find("demand.station.number=6912\n"), std::string::npos);
  EXPECT_FALSE(s->demand.station.flat_shape);
  // shape: "hourly" (the default, the same hash) or "flat"; anything else names the key.
  auto hourly = Parse("[demand.station]\nnumber = 6912\nshape = \"hourly\"\n");
  auto flat = Parse("[demand.station]\nnumber = 6912\nshape = \"flat\"\n");
  ASSERT_TRUE(hourly.ok() && flat.ok());
  EXPECT_EQ(hourly->hash, s->hash);
  EXPECT_TRUE(flat->demand.station.flat_shape);
  EXPECT_NE(flat->hash, s->hash);
  EXPECT_NE(
      Errors("[demand.station]\nnumber = 6912\nshape = \"peaky\"\n").find("demand.station.shape"),
      std::string::npos);
}

// The default (issue #24) is the A 66 station in gantry mode; the sections written out with
// their defaults are the same study. The pre-#13 behaviour (hourly file, lane, factor)
// writes no station and no actuation keys, so its configurations keep their hash.
TEST(StationConfig, AbsentSectionsAreTheDefault) {
  auto empty = Parse("");
  auto paper = LoadScenario("", Env::Default());
  ASSERT_TRUE(empty.ok() && paper.ok());
  EXPECT_EQ(empty->hash, paper->hash);
  EXPECT_NE(CanonicalText(*empty).find("demand.station"), std::string::npos);
  EXPECT_NE(CanonicalText(*empty).find("control.actuation"), std::string::npos);
  auto written = Parse(
      "[control.actuation]\nmode = \"gantry\"\nhgv_limit = \"factor\"\n[demand]\nsource = "
      "\"station\"\n[demand.station]\nnumber = 6912\n");
  ASSERT_TRUE(written.ok());
  EXPECT_EQ(written->hash, empty->hash);
  auto legacy = Parse("[control.actuation]\nmode = \"lane\"\n[demand]\nsource = \"hourly\"\n");
  ASSERT_TRUE(legacy.ok());
  EXPECT_NE(legacy->hash, empty->hash);
  EXPECT_EQ(CanonicalText(*legacy).find("demand.station"), std::string::npos);
  EXPECT_EQ(CanonicalText(*legacy).find("control.actuation"), std::string::npos);
  EXPECT_EQ(legacy->control.actuation.mode, control::ActuationMode::kLane);
}

TEST(StationConfig, ArrivalsOption) {
  auto regular = Parse("[demand]\narrivals = \"regular\"\n");
  auto empty = Parse("");
  auto poisson = Parse("[demand]\narrivals = \"poisson\"\n");
  ASSERT_TRUE(regular.ok() && empty.ok() && poisson.ok());
  EXPECT_EQ(regular->hash, empty->hash);
  EXPECT_NE(poisson->hash, empty->hash);
  EXPECT_EQ(poisson->demand.arrivals, demand::Arrivals::kPoisson);
  EXPECT_NE(Errors("[demand]\narrivals = \"random\"\n").find("demand.arrivals"), std::string::npos);
}

TEST(StationConfig, ErrorsNameTheKeyPath) {
  // An empty [demand.station] is the default station (every key optional).
  EXPECT_TRUE(test_parse::Parse("[demand.station]\n").ok());
  const std::string empty_station = Errors("[demand.station]\nnumber = 6896\n");
  EXPECT_NE(empty_station.find("demand.station.number: Jawe2023_A66.csv:"), std::string::npos)
      << empty_station;
  EXPECT_NE(empty_station.find("station 6896 (Schiersteiner Kreuz (O)) has no value"),
            std::string::npos)
      << empty_station;
  EXPECT_NE(Errors("[demand.station]\nnumber = 1\n").find("no station 1"), std::string::npos);
  EXPECT_NE(Errors("[demand.station]\nnumber = 6912\nevening_start_h = 17\n")
                .find("demand.station.evening_start_h: D, E and N last 12, 4 and 8 h"),
            std::string::npos);
  EXPECT_NE(Errors("[demand.station]\nnumber = 6912\n[demand.station.class_map]\nP = \"9\"\n")
                .find("demand.station.class_map.P"),
            std::string::npos);
  EXPECT_NE(Errors("[demand.station]\nnumber = 6912\n[demand.station.class_map]\nX = \"1\"\n")
                .find("demand.station.class_map.X"),
            std::string::npos);
  EXPECT_NE(Errors("[demand.station]\nnumber = 6912\nfile = \"nope.csv\"\n")
                .find("demand.station.file: cannot read the station statistics file"),
            std::string::npos);
  EXPECT_NE(Errors("[control.actuation]\nmode = \"sign\"\n").find("control.actuation.mode"),
            std::string::npos);
  EXPECT_NE(Errors("[control.actuation]\nhgv_limit = 1\n").find("control.actuation.hgv_limit"),
            std::string::npos);
}

// The A 66 is the default (issue #24): configs/a66.toml sets nothing and is the default;
// configs/a4_5651.toml is the former default, with its hash of that time.
TEST(StationConfig, ShippedA66IsTheDefaultAndA4KeepsItsHash) {
  auto a66 = LoadScenario(std::string(NOISEVSL_SOURCE_DIR) + "/configs/a66.toml", Env::Default());
  ASSERT_TRUE(a66.ok()) << a66.status().ToString();
  auto def = LoadScenario("", Env::Default());
  ASSERT_TRUE(def.ok()) << def.status().ToString();
  EXPECT_EQ(a66->demand.station.number, 6912);
  EXPECT_EQ(def->demand.station.number, 6912);
  EXPECT_EQ(a66->hash, def->hash);
  EXPECT_EQ(def->control.actuation.mode, control::ActuationMode::kGantry);
  auto a4 =
      LoadScenario(std::string(NOISEVSL_SOURCE_DIR) + "/configs/a4_5651.toml", Env::Default());
  ASSERT_TRUE(a4.ok()) << a4.status().ToString();
  EXPECT_FALSE(a4->demand.station.enabled());
  EXPECT_TRUE(a4->control.actuation.is_legacy());
  EXPECT_EQ(a4->hash, "d5326f057bff1c12");  // the default's hash before issue #24
}

TEST(StationConfig, HourlySourceRefusesAStationTable) {
  EXPECT_NE(Errors("[demand]\nsource = \"hourly\"\n[demand.station]\nnumber = 6912\n")
                .find("demand.station"),
            std::string::npos);
  EXPECT_NE(Errors("[demand]\nsource = \"file\"\n").find("demand.source"), std::string::npos);
}

}  // namespace
}  // namespace noisevsl::config
