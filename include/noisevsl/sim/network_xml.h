// The plain XML netconvert builds a road's SUMO network from (SUMO netconvert, "Plain XML
// networks"): nodes along y = 0 at each mainline cut point (z from the sections'
// gradients), the mainline edges and ramp edges of a network::Layout, and for roads the
// lane connections that make the merges explicit: an on-ramp's lanes continue as the
// acceleration lanes, which end without a connection (vehicles must merge before their
// end); an off-ramp leaves from the rightmost lanes; where a section has fewer lanes the
// leftmost lanes merge into the next one at a zipper node. docs/networks.md.
// Units: m (SUMO network coordinates, x = chainage), m/s in the files.
#pragma once

#include <string>
#include <vector>

#include "noisevsl/network/layout.h"

namespace noisevsl::sim {

// A ramp's far end lies this far before (on) or after (off) its mainline node, and this
// far right of the road's edge.
inline constexpr double kRampLengthM = 300;
inline constexpr double kRampOffsetM = 50;

std::string NodesXml(const network::Layout& layout);
std::string EdgesXml(const network::Layout& layout);
// Empty for the corridor (netconvert's own connections are the paper's network).
std::string ConnectionsXml(const network::Layout& layout);

// The mainline node of a ramp's far end ("r_<name>").
std::string RampNodeId(const network::RampEdge& ramp);
// The mainline node between mainline[i − 1] and mainline[i] ("n<i>").
std::string JunctionId(std::size_t i);
// The index in layout.mainline of the edge `id` (mainline.size() if none).
std::size_t MainlineIndex(const network::Layout& layout, const std::string& id);

// Roads: an induction loop 1 m before the end of every lane of each gantry's last E2 edge
// ("<gantry>_end_<lane>"), which reports the vehicles leaving the zone; the corridor needs
// none (its routes end at the end of E2). detectors.add.xml holds them (no output file).
std::vector<std::string> EndLoopIds(const network::Layout& layout, std::size_t gantry);
// A count section's loops, one per lane ("<name>_<lane>"), also in detectors.add.xml.
std::vector<std::string> CountLoopIds(const network::CountSection& section);
std::string DetectorsXml(const network::Layout& layout);  // "" for the corridor

}  // namespace noisevsl::sim
