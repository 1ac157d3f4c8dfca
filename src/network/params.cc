#include "noisevsl/network/params.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string_view>

namespace noisevsl::network {

std::string_view NetworkKindName(NetworkKind kind) {
  switch (kind) {
    case NetworkKind::kCorridor:
      return "corridor";
    case NetworkKind::kRoad:
      return "road";
    case NetworkKind::kSumo:
      return "sumo";
  }
  return "?";
}

double RoadLengthM(const NetworkSpec& spec) {
  double sum = 0;
  for (const SectionSpec& s : spec.sections) sum += s.length_m;
  return spec.kind == NetworkKind::kRoad ? sum : 0;
}

namespace {

void Add(Problems* out, std::string key, std::string message) {
  out->push_back({std::move(key), std::move(message), -1});
}
// A problem of element `i` of the list `list` ("ramps[2].at_m").
void AddAt(Problems* out, std::string_view list, std::size_t i, std::string_view key,
           std::string message) {
  out->push_back({fmt::format("{}[{}].{}", list, i, key), std::move(message), static_cast<int>(i)});
}

// The kind's lists: what a corridor or a SUMO network must not have, what each needs.
void CheckKind(const NetworkSpec& s, Problems* out) {
  const bool road = s.kind == NetworkKind::kRoad, sumo = s.kind == NetworkKind::kSumo;
  if (s.kind == NetworkKind::kCorridor) {
    if (!s.sections.empty() || !s.ramps.empty() || !s.gantries.empty() || !s.route.empty() ||
        !s.net_file.empty()) {
      Add(out, "kind",
          "kind \"corridor\" is the [corridor] section's road with its one gantry: sections, "
          "ramps, gantries, net_file and route belong to kinds \"road\" and \"sumo\"");
    }
    return;
  }
  if (road && s.sections.empty()) Add(out, "sections", "kind \"road\" needs [[network.sections]]");
  if (road && (!s.net_file.empty() || !s.route.empty()))
    Add(out, "net_file", "net_file and route belong to kind \"sumo\"");
  if (sumo && !s.sections.empty())
    Add(out, "sections", "kind \"sumo\" takes its sections from net_file; remove them");
  if (sumo && s.net_file.empty()) Add(out, "net_file", "kind \"sumo\" needs net_file");
  if (sumo && s.route.empty()) Add(out, "route", "kind \"sumo\" needs route (the mainline edges)");
  if (s.gantries.empty()) Add(out, "gantries", "needs at least one [[network.gantries]]");
  if (RoadLengthM(s) > kMaxRoadM)
    Add(out, "sections",
        fmt::format("the road is {:g} m long, more than {:g} m", RoadLengthM(s), kMaxRoadM));
}

// Whether a ramp name keeps every id it becomes unique: its edge (mainline edges are
// "m<i>"), and the routes "<origin>_<destination>" (origins "in" and on-ramps,
// destinations off-ramps and "out").
bool RampNameFree(std::string_view name) {
  if (name == "in" || name == "out" || name.find('_') != std::string_view::npos) return false;
  if (name.size() < 2 || name.front() != 'm') return true;
  return !std::all_of(name.begin() + 1, name.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// Section boundaries strictly inside (a, b].
bool BoundaryInside(const NetworkSpec& s, double a, double b) {
  double x = 0;
  for (std::size_t i = 0; i + 1 < s.sections.size(); ++i) {
    x += s.sections[i].length_m;
    if (x > a && x <= b) return true;
  }
  return false;
}

// Where a ramp's auxiliary lane starts (a deceleration lane) or the ramp itself.
double AuxStart(const RampSpec& r) {
  return r.kind == RampKind::kOff ? r.at_m - r.decel_lane_m : r.at_m;
}

// An off-ramp's deceleration lane: after the previous ramp (and its acceleration lane),
// on the road, with no section boundary on it.
void CheckDecelLane(const NetworkSpec& s, std::size_t i, Problems* out) {
  const RampSpec& r = s.ramps[i];
  if (r.decel_lane_m <= 0) return;
  const double start_m = r.at_m - r.decel_lane_m;
  double prev_m = 0;
  if (i > 0) {
    const RampSpec& p = s.ramps[i - 1];
    prev_m = p.kind == RampKind::kOn ? p.at_m + p.accel_lane_m : p.at_m;
  }
  if (start_m <= prev_m) {
    AddAt(out, "ramps", i, "decel_lane_m",
          fmt::format("the deceleration lane starts at {:g} m, at or before the previous ramp "
                      "(or its acceleration lane) or the road's start ({:g} m)",
                      start_m, prev_m));
  } else if (BoundaryInside(s, start_m, r.at_m - 1e-6)) {
    AddAt(out, "ramps", i, "decel_lane_m",
          fmt::format("a section boundary lies on the deceleration lane [{:g}, {:g}] m: the "
                      "sections' lanes change only outside it",
                      start_m, r.at_m));
  }
}

void CheckRamps(const NetworkSpec& s, Problems* out) {
  const bool road = s.kind == NetworkKind::kRoad;
  const double length_m = RoadLengthM(s);
  std::set<std::string> names;
  for (std::size_t i = 0; i < s.ramps.size(); ++i) {
    const RampSpec& r = s.ramps[i];
    if (!names.insert(r.name).second)
      AddAt(out, "ramps", i, "name", fmt::format("ramp name {} given twice", r.name));
    if (!RampNameFree(r.name))
      AddAt(out, "ramps", i, "name",
            fmt::format("ramp name {}: a ramp's name is its SUMO edge and part of route ids "
                        "(\"<origin>_<destination>\"): no '_', not \"in\" or \"out\", not m "
                        "followed by digits (the mainline's edges)",
                        r.name));
    if (road && !r.edge.empty()) AddAt(out, "ramps", i, "edge", "edge belongs to kind \"sumo\"");
    if (!road && r.edge.empty())
      AddAt(out, "ramps", i, "edge", "kind \"sumo\": a ramp names its edge");
    if (!r.share && !s.ramp_flows_from_counts)
      AddAt(out, "ramps", i, "share_pct",
            "required: the ramp's flow as a share of the mainline flow upstream (%), unless "
            "[demand.stations] gives the ramps' flows");
    if (r.share && s.ramp_flows_from_counts)
      AddAt(out, "ramps", i, "share_pct",
            "not with [demand.stations]: the stations give the ramps' flows");
    if (!road) continue;
    if (!(r.at_m > 0 && r.at_m < length_m)) {
      AddAt(out, "ramps", i, "at_m",
            fmt::format("ramp beyond the road: expected a chainage in (0, {:g}) (the sections' "
                        "total length), got {:g}",
                        length_m, r.at_m));
      continue;
    }
    if (i > 0 && !(r.at_m > s.ramps[i - 1].at_m)) {
      AddAt(out, "ramps", i, "at_m",
            fmt::format(
                "ramps in driving order: expected a chainage > ramps[{}].at_m = {:g}, got {:g}",
                i - 1, s.ramps[i - 1].at_m, r.at_m));
    }
    if (r.kind == RampKind::kOff) {
      CheckDecelLane(s, i, out);
      continue;
    }
    const double end_m = r.at_m + r.accel_lane_m;
    const double next_m = i + 1 < s.ramps.size() ? AuxStart(s.ramps[i + 1]) : length_m;
    if (end_m >= next_m) {
      AddAt(out, "ramps", i, "accel_lane_m",
            fmt::format("the acceleration lane ends at {:g} m, at or beyond the next ramp or the "
                        "road's end ({:g} m)",
                        end_m, next_m));
    } else if (BoundaryInside(s, r.at_m, end_m)) {
      AddAt(out, "ramps", i, "accel_lane_m",
            fmt::format("a section boundary lies on the acceleration lane [{:g}, {:g}] m: the "
                        "sections' lanes change only outside it",
                        r.at_m, end_m));
    }
  }
}

void CheckGantries(const NetworkSpec& s, Problems* out) {
  const double length_m = s.kind == NetworkKind::kRoad ? RoadLengthM(s) : INFINITY;
  std::set<std::string> names;
  for (std::size_t i = 0; i < s.gantries.size(); ++i) {
    const GantrySpec& g = s.gantries[i];
    if (!names.insert(g.name).second)
      AddAt(out, "gantries", i, "name", fmt::format("gantry name {} given twice", g.name));
    const double e1_m = g.at_m - g.perception_m, e2_m = g.at_m + g.evaluation_m;
    if (e1_m < 0 || e2_m > length_m - kRunOutM) {
      AddAt(out, "gantries", i, "at_m",
            fmt::format("gantry off the route: its zones [{:g}, {:g}] m must lie on the road "
                        "[0, {:g}] m and end {:g} m before its end",
                        e1_m, e2_m, length_m, kRunOutM));
    }
    if (i == 0) continue;
    const GantrySpec& p = s.gantries[i - 1];
    if (!(g.at_m > p.at_m)) {
      AddAt(out, "gantries", i, "at_m",
            fmt::format("gantries in driving order: expected a chainage > gantries[{}].at_m = "
                        "{:g}, got {:g}",
                        i - 1, p.at_m, g.at_m));
    } else if (e1_m < p.at_m + p.evaluation_m) {
      AddAt(out, "gantries", i, "perception_m",
            fmt::format("overlaps gantry {}: its perception zone starts at {:g} m, before the end "
                        "of {}'s evaluation zone ({:g} m)",
                        g.name, e1_m, p.name, p.at_m + p.evaluation_m));
    }
  }
}

}  // namespace

Problems ValidateNetwork(const NetworkSpec& spec) {
  Problems out;
  CheckKind(spec, &out);
  if (spec.kind == NetworkKind::kCorridor) return out;
  CheckRamps(spec, &out);
  CheckGantries(spec, &out);
  if (spec.ramps.size() > kMaxRamps) Add(&out, "ramps", fmt::format("at most {} ramps", kMaxRamps));
  if (spec.gantries.size() > kMaxGantries)
    Add(&out, "gantries", fmt::format("at most {} gantries", kMaxGantries));
  if (spec.sections.size() > kMaxSections)
    Add(&out, "sections", fmt::format("at most {} sections", kMaxSections));
  return out;
}

}  // namespace noisevsl::network
