// The origin–destination flows of a road whose ramps carry a share of the mainline flow
// (issue #25, docs/networks.md §Demand). The demand of [demand] enters at the start of
// the road; an on-ramp adds share_pct of the mainline flow just upstream of it; an
// off-ramp takes share_pct of it, drawn alike from every origin upstream (vehicles of all
// origins mix on the mainline). Everything is linear in the entry flow q0, so the result is
// one multiplier per (origin, destination): flow(o → d) = q0 · m[o][d].
#pragma once

#include <string>
#include <vector>

#include "noisevsl/network/layout.h"
#include "noisevsl/network/params.h"

namespace noisevsl::network {

// Origins: the road's start ("in"), then the on-ramps in driving order; destinations: the
// off-ramps in driving order, then the road's end ("out").
struct OdRoute {
  std::string id;  // "in_out", "in_off1", "on1_out", ...
  std::size_t origin = 0, destination = 0;
  std::vector<std::string> edges;  // the route through the network
};

// Every (origin, destination) pair a vehicle can drive (a destination downstream of its
// origin), in a fixed order: by origin, then destination.
std::vector<OdRoute> OdRoutes(const Layout& layout);

// The multipliers m[r] of OdRoutes(layout)[r] for clock hour `hour` (0..23) and limit group
// (hgv or not), from the ramps' share_pct. Σ over routes of one origin ≤ its multiplier.
std::vector<double> OdMultipliers(const NetworkSpec& spec, const Layout& layout, int hour,
                                  bool hgv);

}  // namespace noisevsl::network
