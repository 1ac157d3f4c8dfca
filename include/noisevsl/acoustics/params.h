// [acoustics]: the emission model's parameters (coefficient set and road conditions) and
// the receiver's propagation model ([acoustics.propagation]), owned by the acoustics layer.
// Ranges: RoadConditions' constants (cnossos.h), enforced by EmissionModel::Create, and the
// propagation constants below (ValidatePropagationSite), read with the same bounds by
// config.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

#include "noisevsl/acoustics/cnossos.h"
#include "noisevsl/acoustics/propagation.h"
#include "noisevsl/common/status.h"

namespace noisevsl::acoustics {

// The receiver's propagation: the paper's Eq. 5 (free field, the default) or CNOSSOS-EU
// Annex II §2.5 over the site below (propagation.h).
enum class ReceiverModel : std::uint8_t { kPaper, kCnossos };
std::string_view ReceiverModelName(ReceiverModel m);  // "paper" / "cnossos"

// A straight road on flat ground: the carriageway (ground factor road_g, also G′s: the
// source stands on it), the verge from the near road edge to the receiver (verge_g), an
// optional thin noise barrier parallel to the road, barrier_from_road_edge_m beyond the
// near edge and barrier_height_m high, the probability p of favourable conditions and
// the atmosphere of ISO 9613-1.
struct PropagationSiteSpec {
  ReceiverModel model = ReceiverModel::kPaper;
  double road_g = 0.0;
  double verge_g = 1.0;
  std::optional<double> barrier_from_road_edge_m;  // with barrier_height_m
  double barrier_height_m = 0.0;
  double p_favourable = 0.5;
  Atmosphere atmosphere;  // 15 °C, 70 %, 101 325 Pa
};
inline constexpr double kMaxBarrierFromRoadEdgeM = 1000.0;  // (0, 1000] m
inline constexpr double kMaxBarrierHeightM = 30.0;          // (0, 30] m
// Ranges of every field; messages name acoustics.propagation.<key>.
Status ValidatePropagationSite(const PropagationSiteSpec& s);

struct AcousticsSpec {
  CoefficientSet coefficients = CoefficientSet::k2015;
  RoadConditions road;  // surface, temperature_c, slope_percent, ...
  PropagationSiteSpec propagation;
};

}  // namespace noisevsl::acoustics
