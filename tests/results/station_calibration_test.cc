// results/station_calibration.h: the GEH per station, clock hour and group, and its file.
#include "noisevsl/results/station_calibration.h"

#include <gtest/gtest.h>

#include <cmath>

namespace noisevsl::results {
namespace {

TEST(Geh, TheDmrbStatistic) {
  EXPECT_DOUBLE_EQ(Geh(100, 100), 0);
  EXPECT_DOUBLE_EQ(Geh(0, 0), 0);
  EXPECT_NEAR(Geh(1100, 1000), std::sqrt(2.0 * 100 * 100 / 2100), 1e-12);  // ≈ 3.09
  EXPECT_GT(Geh(1200, 1000), 4.2);
  EXPECT_DOUBLE_EQ(Geh(50, 100), Geh(100, 50));
}

// One station seen by two runs of 4 simulated hours from 06:00 (the first discarded).
TEST(CalibrateStations, MeanOverRunsOfTheEvaluatedHoursAtTheirClockHour) {
  network::CountPointSpec p;
  p.name = "st7";
  p.station = 7;
  for (int h = 0; h < 24; ++h) {
    p.observed_vph[0][static_cast<std::size_t>(h)] = 1000;
    p.observed_vph[1][static_cast<std::size_t>(h)] = 100;
  }
  RunSummary a, b, none;
  a.counts = {{"st7", 10, {5, 900, 1000, 1100}, {1, 100, 100, 100}}};
  b.counts = {{"st7", 10, {5, 1100, 1000, 1300}, {1, 100, 100, 300}}};
  const StationCalibration c = CalibrateStations({p}, {&a, &b, &none}, "S1", 6, 1, 4);
  EXPECT_EQ(c.runs, 2);
  ASSERT_EQ(c.rows.size(), 9u);  // clock hours 7, 8, 9 × car, hgv, all
  EXPECT_EQ(c.rows[0].hour, 7);
  EXPECT_EQ(c.rows[0].group, "car");
  EXPECT_DOUBLE_EQ(c.rows[0].simulated_vph, 1000);
  EXPECT_DOUBLE_EQ(c.rows[0].geh, 0);
  EXPECT_EQ(c.rows[8].hour, 9);
  EXPECT_EQ(c.rows[8].group, "all");
  EXPECT_DOUBLE_EQ(c.rows[8].simulated_vph, 1200 + 200);
  EXPECT_DOUBLE_EQ(c.rows[8].observed_vph, 1100);
  EXPECT_NEAR(c.rows[8].geh, Geh(1400, 1100), 1e-12);
  EXPECT_NEAR(GehAcceptableShare(c, "all"), 2.0 / 3.0, 1e-12);  // GEH(1400, 1100) ≈ 8.5
  EXPECT_TRUE(std::isnan(GehAcceptableShare(StationCalibration{}, "all")));
}

TEST(CalibrationStationsCsv, WrittenAndReadBackAndRefusedWhenMalformed) {
  StationCalibration c;
  c.rows = {{6902, 7, "car", 2470.366, 2471, 0.013}, {6902, 7, "all", 2641.04, 2642, 0.019}};
  const std::string text = CalibrationStationsCsv(c);
  EXPECT_EQ(text.substr(0, text.find('\n')), "station,hour,group,observed_vph,simulated_vph,geh");
  auto back = ParseCalibrationStationsCsv(text, "calibration_stations.csv");
  ASSERT_TRUE(back.ok()) << back.status().message();
  ASSERT_EQ(back->rows.size(), 2u);
  EXPECT_EQ(back->rows[1].group, "all");
  EXPECT_NEAR(back->rows[0].observed_vph, 2470.366, 1e-9);
  for (const char* bad : {"station,hour,group,observed_vph,simulated_vph,geh\n1,24,car,1,1,0\n",
                          "station,hour,group,observed_vph,simulated_vph,geh\n1,3,bus,1,1,0\n",
                          "station,hour,group,observed_vph,simulated_vph,geh\n1,3,car,-1,1,0\n",
                          "station,hour,group\n1,3,car\n"}) {
    EXPECT_FALSE(ParseCalibrationStationsCsv(bad, "c.csv").ok()) << bad;
  }
}

}  // namespace
}  // namespace noisevsl::results
