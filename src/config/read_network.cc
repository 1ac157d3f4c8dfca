// [network]: kinds, sections, ramps, gantries (config/readers.h, docs/networks.md).
#include <fmt/core.h>
#include <toml++/toml.h>

#include <array>
#include <set>

#include "config/readers.h"
#include "config/toml_reader.h"
#include "noisevsl/common/text.h"
#include "noisevsl/network/params.h"

namespace noisevsl::config::readers {

namespace {

using network::GantrySpec;
using network::RampKind;
using network::RampShare;
using network::RampSpec;
using network::SectionSpec;

const Range kShareRange = Range::Closed(0, 100);

// share_pct of one group: a number for every hour, or 24 numbers (clock hours 0..23).
bool ReadHourly(const TableReader& r, const toml::node& n, const std::string& path,
                std::array<double, 24>* out) {
  if (auto v = n.value<double>()) {
    if (!kShareRange.Contains(*v)) {
      r.errors()->Add(
          &n, path,
          fmt::format("expected {}, got {}", kShareRange.Describe(), internal::DescribeNode(n)));
      return false;
    }
    out->fill(*v);
    return true;
  }
  const toml::array* a = n.as_array();
  if (a == nullptr || a->size() != 24) {
    r.errors()->Add(&n, path,
                    fmt::format("expected a share in % or an array of 24 (clock hours 0 to 23), "
                                "got {}",
                                internal::DescribeNode(n)));
    return false;
  }
  bool ok = true;
  for (std::size_t h = 0; h < 24; ++h) {
    auto v = (*a)[h].value<double>();
    if (!v || !kShareRange.Contains(*v)) {
      r.errors()->Add(&(*a)[h], fmt::format("{}[{}]", path, h),
                      fmt::format("expected {}, got {}", kShareRange.Describe(),
                                  internal::DescribeNode((*a)[h])));
      ok = false;
      continue;
    }
    (*out)[h] = *v;
  }
  return ok;
}

// share_pct: one value for both groups, or a table {car = …, hgv = …}.
std::optional<RampShare> ReadShare(TableReader& r) {
  const toml::node* n = r.Get("share_pct");
  if (n == nullptr) return std::nullopt;
  RampShare s;
  const std::string path = r.KeyPath("share_pct");
  if (const toml::table* t = n->as_table()) {
    TableReader sub = r.Sub("share_pct");
    bool ok = true;
    for (auto [key, out] : {std::pair{"car", &s.car_pct}, std::pair{"hgv", &s.hgv_pct}}) {
      const toml::node* g = sub.Get(key);
      if (g == nullptr) {
        sub.Error(key, "required (the share of this limit group, in %)");
        ok = false;
        continue;
      }
      ok = ReadHourly(r, *g, fmt::format("{}.{}", path, key), out) && ok;
    }
    sub.Finish();
    (void)t;
    return ok ? std::optional<RampShare>(s) : std::nullopt;
  }
  if (!ReadHourly(r, *n, path, &s.car_pct)) return std::nullopt;
  s.hgv_pct = s.car_pct;
  return s;
}

void ReadSections(TableReader& r, std::vector<SectionSpec>* out) {
  r.Tables("sections", [&](TableReader& t, int /*i*/) {
    SectionSpec s;
    t.RequiredNumber("length_m", &s.length_m, Range::Closed(network::kMinSectionM, 100000));
    double lanes = 0;
    if (t.RequiredNumber("lanes", &lanes, Range::Closed(1, 8)) && lanes != static_cast<int>(lanes))
      t.Error("lanes", "expected a whole number of lanes");
    s.lanes = static_cast<int>(lanes);
    t.Number("gradient_pct", &s.gradient_pct, Range::Closed(-10, 10));
    t.Finish();
    out->push_back(s);
  });
}

void ReadRamps(TableReader& r, std::vector<RampSpec>* out) {
  static constexpr std::array<std::string_view, 2> kKinds = {"on", "off"};
  r.Tables("ramps", [&](TableReader& t, int i) {
    RampSpec s;
    s.name = fmt::format("ramp{}", i);
    if (t.String("name", &s.name, true)) CheckName(t, "name", s.name);
    t.Number("at_m", &s.at_m, Range::Closed(0, network::kMaxRoadM));
    std::string kind;
    if (t.Choice("kind", &kind, kKinds))
      s.kind = kind == "on" ? RampKind::kOn : RampKind::kOff;
    else if (!t.Has("kind"))
      t.Error("kind", "required: \"on\" or \"off\"");
    t.Int("lanes", &s.lanes, 1, 3);
    if (t.Number("accel_lane_m", &s.accel_lane_m, Range::Closed(50, 2000)) &&
        s.kind != RampKind::kOn)
      t.Error("accel_lane_m", "only an on-ramp has an acceleration lane");
    if (t.Number("decel_lane_m", &s.decel_lane_m, Range::Closed(50, 2000)) &&
        s.kind != RampKind::kOff)
      t.Error("decel_lane_m", "only an off-ramp has a deceleration lane");
    t.Number("speed_kmh", &s.speed_kmh, kSpeedRange);
    if (t.String("edge", &s.edge, true) && !IsSafeName(s.edge))
      t.Error("edge", fmt::format("expected a SUMO edge id of letters, digits, '_', '-' or '.', "
                                  "got {}",
                                  QuoteInput(s.edge, 64)));
    s.share = ReadShare(t);
    t.Finish();
    out->push_back(s);
  });
}

void ReadGantries(TableReader& r, std::vector<GantrySpec>* out) {
  const Range zone = Range::Closed(50, 10000);
  r.Tables("gantries", [&](TableReader& t, int i) {
    GantrySpec g;
    g.name = fmt::format("g{}", i + 1);
    if (t.String("name", &g.name, true)) CheckName(t, "name", g.name);
    t.RequiredNumber("at_m", &g.at_m, Range::Closed(0, network::kMaxRoadM));
    t.Number("perception_m", &g.perception_m, zone);
    t.Number("evaluation_m", &g.evaluation_m, zone);
    t.Finish();
    out->push_back(g);
  });
}

void ReadRoute(TableReader& r, std::vector<std::string>* out) {
  const toml::array* a = r.Array("route");
  if (a == nullptr) return;
  if (a->size() > network::kMaxRouteEdges) {
    r.Error("route", fmt::format("at most {} edges", network::kMaxRouteEdges));
    return;
  }
  for (std::size_t i = 0; i < a->size(); ++i) {
    auto v = (*a)[i].value<std::string>();
    if (!v || !IsSafeName(*v)) {
      r.errors()->Add(&(*a)[i], fmt::format("{}[{}]", r.KeyPath("route"), i),
                      fmt::format("expected a SUMO edge id of letters, digits, '_', '-' or '.', "
                                  "got {}",
                                  internal::DescribeNode((*a)[i])));
      continue;
    }
    out->push_back(*v);
  }
}

}  // namespace

void ReadNetwork(TableReader r, network::NetworkSpec* n) {
  static constexpr std::array<std::string_view, 3> kKinds = {"corridor", "road", "sumo"};
  std::string kind;
  if (r.Choice("kind", &kind, kKinds)) {
    n->kind = kind == "road"   ? network::NetworkKind::kRoad
              : kind == "sumo" ? network::NetworkKind::kSumo
                               : network::NetworkKind::kCorridor;
  }
  r.Number("lane_width_m", &n->lane_width_m, Range::Closed(2, 10));
  r.Number("speed_kmh", &n->speed_kmh, kSpeedRange);
  r.String("net_file", &n->net_file, true);
  ReadRoute(r, &n->route);
  std::vector<int> section_lines, ramp_lines, gantry_lines;
  std::set<std::string> reported;
  ArrayElements(r, "sections", &section_lines, &reported);
  ArrayElements(r, "ramps", &ramp_lines, &reported);
  ArrayElements(r, "gantries", &gantry_lines, &reported);
  const std::size_t errors_before = r.errors()->size();
  ReadSections(r, &n->sections);
  ReadRamps(r, &n->ramps);
  ReadGantries(r, &n->gantries);
  r.Finish();
  if (r.errors()->size() != errors_before) return;  // checks between keys need every key
  // Each list's problems with the lines of that list's elements.
  Problems sections, ramps, gantries, rest;
  for (Problem& p : network::ValidateNetwork(*n)) {
    Problems* to = p.key.starts_with("ramps[")      ? &ramps
                   : p.key.starts_with("gantries[") ? &gantries
                   : p.key.starts_with("sections[") ? &sections
                                                    : &rest;
    to->push_back(std::move(p));
  }
  AddProblems(r, sections, section_lines, reported);
  AddProblems(r, ramps, ramp_lines, reported);
  AddProblems(r, gantries, gantry_lines, reported);
  AddProblems(r, rest, {}, reported);
}

}  // namespace noisevsl::config::readers
