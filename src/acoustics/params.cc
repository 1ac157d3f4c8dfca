// [acoustics.propagation] validation (params.h).
#include "noisevsl/acoustics/params.h"

#include <fmt/core.h>

#include <cmath>

namespace noisevsl::acoustics {

std::string_view ReceiverModelName(ReceiverModel m) {
  return m == ReceiverModel::kCnossos ? "cnossos" : "paper";
}

Status ValidatePropagationSite(const PropagationSiteSpec& s) {
  auto in = [](double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; };
  auto bad = [](std::string_view key, std::string_view range, double v) {
    return Status::InvalidInput(
        fmt::format("acoustics.propagation.{}: expected a number in {}, got {}", key, range, v));
  };
  if (!in(s.road_g, 0, 1)) return bad("road_g", "[0, 1]", s.road_g);
  if (!in(s.verge_g, 0, 1)) return bad("verge_g", "[0, 1]", s.verge_g);
  if (!in(s.p_favourable, 0, 1)) return bad("p_favourable", "[0, 1]", s.p_favourable);
  if (s.barrier_from_road_edge_m) {
    const double b = *s.barrier_from_road_edge_m;
    if (!(in(b, 0, kMaxBarrierFromRoadEdgeM) && b > 0)) {
      return bad("barrier_from_road_edge_m", fmt::format("(0, {}]", kMaxBarrierFromRoadEdgeM), b);
    }
    if (!(in(s.barrier_height_m, 0, kMaxBarrierHeightM) && s.barrier_height_m > 0)) {
      return bad("barrier_height_m", fmt::format("(0, {}]", kMaxBarrierHeightM),
                 s.barrier_height_m);
    }
  }
  Status a = ValidateAtmosphere(s.atmosphere);
  if (!a.ok()) return Status::InvalidInput("acoustics.propagation." + a.message());
  return Status::Ok();
}

}  // namespace noisevsl::acoustics
