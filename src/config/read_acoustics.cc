// [acoustics] and [acoustics.propagation] (config/readers.h).
#include <fmt/core.h>
#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <tuple>

#include "config/readers.h"
#include "config/toml_reader.h"
#include "noisevsl/common/embedded.h"
#include "noisevsl/common/env.h"
#include "noisevsl/common/text.h"
#include "noisevsl/common/time_grid.h"
#include "noisevsl/control/target.h"
#include "noisevsl/demand/bast_header.h"
#include "noisevsl/demand/station_stats.h"

namespace noisevsl::config::readers {

namespace {

// [acoustics.propagation]: the receiver model and its site (acoustics/params.h). The
// barrier's position against the receiver is checked with [evaluation] (CrossChecks).
void ReadPropagation(TableReader r, acoustics::PropagationSiteSpec* p) {
  static constexpr std::array<std::string_view, 2> kModels = {"paper", "cnossos"};
  std::string model;
  if (r.Choice("model", &model, kModels)) {
    p->model =
        model == "cnossos" ? acoustics::ReceiverModel::kCnossos : acoustics::ReceiverModel::kPaper;
  }
  r.Number("road_g", &p->road_g, Range::Closed(0, 1));
  r.Number("verge_g", &p->verge_g, Range::Closed(0, 1));
  r.Number("p_favourable", &p->p_favourable, Range::Closed(0, 1));
  const bool has_offset = r.Has("barrier_from_road_edge_m");
  const bool has_height = r.Has("barrier_height_m");
  double offset = 0;
  if (r.Number("barrier_from_road_edge_m", &offset,
               Range::OpenClosed(0, acoustics::kMaxBarrierFromRoadEdgeM))) {
    p->barrier_from_road_edge_m = offset;
  }
  r.Number("barrier_height_m", &p->barrier_height_m,
           Range::OpenClosed(0, acoustics::kMaxBarrierHeightM));
  if (has_offset != has_height) {
    r.Error(has_offset ? "barrier_height_m" : "barrier_from_road_edge_m",
            "a barrier needs both barrier_from_road_edge_m and barrier_height_m");
  }
  TableReader at = r.Sub("atmosphere");
  at.Number("temperature_c", &p->atmosphere.temperature_c,
            Range::Closed(acoustics::kMinAtmTemperatureC, acoustics::kMaxAtmTemperatureC));
  at.Number("humidity_pct", &p->atmosphere.humidity_pct,
            Range::Closed(acoustics::kMinHumidityPct, acoustics::kMaxHumidityPct));
  at.Number("pressure_pa", &p->atmosphere.pressure_pa,
            Range::Closed(acoustics::kMinPressurePa, acoustics::kMaxPressurePa));
  at.Finish();
  r.Finish();
}

}  // namespace

void ReadAcoustics(TableReader r, AcousticsSpec* a) {
  static constexpr std::array<std::string_view, 2> kSets = {"2015", "2021"};
  std::string set;
  if (r.Choice("coefficients", &set, kSets)) a->coefficients = *acoustics::ParseCoefficientSet(set);
  std::string surface;
  if (r.String("surface", &surface)) {
    if (ValidSurface(surface)) {
      a->road.surface = surface;
    } else {
      r.Error("surface",
              fmt::format("expected \"DEF\" or \"NL01\"..\"NL14\", got {}", QuoteInput(surface)));
    }
  }
  // The emission model's own ranges (acoustics/cnossos.h), shared with the emission JSON.
  r.Number("temperature_c", &a->road.temperature_c,
           Range::Closed(acoustics::kMinTemperatureC, acoustics::kMaxTemperatureC));
  r.Number("slope_percent", &a->road.slope_percent,
           Range::Closed(acoustics::kMinSlopePercent, acoustics::kMaxSlopePercent));
  bool two_way = a->road.slope_direction == acoustics::SlopeDirection::kTwoWay;
  if (r.Bool("two_way", &two_way)) {
    a->road.slope_direction =
        two_way ? acoustics::SlopeDirection::kTwoWay : acoustics::SlopeDirection::kOneWay;
  }
  static constexpr std::array<std::string_view, 3> kJunctions = {"none", "crossing", "roundabout"};
  std::string junction;
  if (r.Choice("junction", &junction, kJunctions)) {
    a->road.junction = junction == "none"       ? acoustics::JunctionType::kNone
                       : junction == "crossing" ? acoustics::JunctionType::kCrossing
                                                : acoustics::JunctionType::kRoundabout;
  }
  r.Number("junction_distance_m", &a->road.junction_distance_m,
           Range::Closed(0, acoustics::kMaxJunctionDistanceM));
  TableReader st = r.Sub("studded_tyres");
  st.Number("months", &a->road.studded_months, Range::Closed(0, acoustics::kMaxStuddedMonths));
  st.Number("fraction", &a->road.studded_fraction,
            Range::Closed(0, acoustics::kMaxStuddedFraction));
  st.Finish();
  ReadPropagation(r.Sub("propagation"), &a->propagation);
  r.Finish();
}

}  // namespace noisevsl::config::readers
