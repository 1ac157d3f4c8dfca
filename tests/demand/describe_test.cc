// demand::DescribeDemandSource: the one line on where the demand comes from.
#include <gtest/gtest.h>

#include <string>

#include "noisevsl/common/embedded.h"
#include "noisevsl/demand/params.h"

namespace noisevsl::demand {
namespace {

TEST(DescribeDemandSource, NamesTheHourlyFileAlone) {
  DemandSpec d;
  d.bast_file = std::string(embedded::kBastDefaultName);
  d.day_group = DayGroup::kTueThu;
  EXPECT_EQ(DescribeDemandSource(d),
            "BASt station 5651 (A 4, 2021, zst5651_2021.csv) hourly counts, direction R1, Tue-Thu "
            "working days");
  d.bast_file = "/data/users/zst7781_2023.csv";  // the directory is not shown
  d.scale = 1.2;
  EXPECT_EQ(DescribeDemandSource(d),
            "BASt hourly file zst7781_2023.csv hourly counts, direction R1, Tue-Thu working days, "
            "scaled x1.2");
}

TEST(DescribeDemandSource, NamesTheStationStatisticsAndTheShape) {
  DemandSpec d;
  d.bast_file = std::string(embedded::kBastDefaultName);
  d.station.file = std::string(embedded::kStationsA66Name);
  d.station.number = 6912;
  d.station.name = "F - Miquelallee";
  EXPECT_EQ(DescribeDemandSource(d),
            "BASt annual statistics 2023 (Jawe2023_A66.csv), station 6912 F - Miquelallee, "
            "direction R1: period means per class group (D/E/N from 06/18/22 h, an assumption), "
            "shaped within each period by the hourly counts of BASt station 5651 (A 4, 2021, "
            "zst5651_2021.csv), all days");
  EXPECT_EQ(DemandSourceTitle(d), "BASt station 6912 F - Miquelallee, R1 (2023 annual statistics)");
  d.station.flat_shape = true;
  EXPECT_NE(DescribeDemandSource(d).find(
                "an assumption), flat within each period (every hour the period mean)"),
            std::string::npos);
}

}  // namespace
}  // namespace noisevsl::demand
