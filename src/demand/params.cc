// The demand layer's parameter defaults and its description (demand/params.h).
#include "noisevsl/demand/params.h"

#include <fmt/core.h>

#include "noisevsl/common/embedded.h"

namespace noisevsl::demand {
namespace {

std::string BaseName(const std::string& file) { return file.substr(file.find_last_of("/:") + 1); }

std::string HourlyFileText(const DemandSpec& spec) {
  if (spec.bast_file == embedded::kBastDefaultName)
    return "BASt station 5651 (A 4, 2021, zst5651_2021.csv)";
  return "BASt hourly file " + BaseName(spec.bast_file);
}

std::string DaysText(const DemandSpec& spec) {
  return spec.day_group == DayGroup::kDate ? spec.date : std::string(DayGroupText(spec.day_group));
}

}  // namespace

std::string DemandSourceTitle(const DemandSpec& spec) {
  if (!spec.station.enabled()) return fmt::format("{}, {}", HourlyFileText(spec), spec.direction);
  const std::string base = BaseName(spec.station.file);
  const std::string year =
      base.rfind("Jawe", 0) == 0 && base.size() >= 8 ? fmt::format("{} ", base.substr(4, 4)) : "";
  return fmt::format(
      "BASt station {}{}, {} ({}annual statistics)", spec.station.number,
      spec.station.name.empty() ? std::string() : fmt::format(" {}", spec.station.name),
      spec.direction, year);
}

std::string DescribeDemandSource(const DemandSpec& spec) {
  std::string out;
  if (spec.station.enabled()) {
    const std::string base = BaseName(spec.station.file);
    std::string year;  // Jawe<year>...
    if (base.rfind("Jawe", 0) == 0 && base.size() >= 8)
      year = fmt::format(" {}", base.substr(4, 4));
    const StationSpec& st = spec.station;
    out = fmt::format(
        "BASt annual statistics{} ({}), station {}{}, direction {}: period means per class group "
        "(D/E/N from {:02d}/{:02d}/{:02d} h, an assumption), {}",
        year, base, st.number, st.name.empty() ? std::string() : fmt::format(" {}", st.name),
        spec.direction, st.day_start_h, st.evening_start_h, st.night_start_h,
        st.flat_shape ? std::string("flat within each period (every hour the period mean)")
                      : fmt::format("shaped within each period by the hourly counts of {}, {}",
                                    HourlyFileText(spec), DaysText(spec)));
  } else {
    out = fmt::format("{} hourly counts, direction {}, {}", HourlyFileText(spec), spec.direction,
                      DaysText(spec));
  }
  if (spec.stations.enabled()) {
    out += fmt::format(
        "; the road's entry flow; the ramps carry the changes of flow between {} stations along "
        "the road, each built alike ([demand.stations], docs/networks.md)",
        spec.stations.numbers.size());
  }
  if (spec.scale != 1.0) out += fmt::format(", scaled x{}", spec.scale);
  if (spec.heavy_share_pct >= 0)
    out += fmt::format(", heavy share set to {} %", spec.heavy_share_pct);
  return out;
}

std::map<std::string, std::string> DefaultClassMap() {
  return {{"Pkw", "1"}, {"Lfw", "1"}, {"PmA", "1"},  {"LoA", "2"},
          {"Bus", "2"}, {"Lzg", "3"}, {"Mot", "4b"}, {"Son", "share"}};
}

std::map<std::string, std::string> DefaultStationClassMap() {
  return {{"P", "1"}, {"L1", "2"}, {"L2", "3"}, {"K", "4b"}};
}

}  // namespace noisevsl::demand
