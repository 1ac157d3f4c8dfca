// What more than one section reader uses (config/readers.h).
#include "config/readers.h"

#include <fmt/core.h>
#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <tuple>

#include "config/toml_reader.h"
#include "noisevsl/common/embedded.h"
#include "noisevsl/common/env.h"
#include "noisevsl/common/text.h"
#include "noisevsl/common/time_grid.h"
#include "noisevsl/control/target.h"
#include "noisevsl/demand/bast_header.h"
#include "noisevsl/demand/station_stats.h"

namespace noisevsl::config::readers {

std::vector<ScenarioSpec> PaperScenarios() {
  return {{"S1", "baseline, static 100/80 km/h", ScenarioKind::kStatic, {100, 80}},
          {"S2", "noise-aware VSL controller", ScenarioKind::kController, {}},
          {"S3", "static low, 60/60 km/h", ScenarioKind::kStatic, {60, 60}}};
}

// True if `k_value` is a whole multiple (≥ 1) of `unit` (common/time_grid.h: the run
// loop's rule and tolerance).
bool WholeMultiple(double k_value, double unit) { return WholeSteps(k_value, unit) > 0; }

// Adds an error if `name` is not a safe name (common/text.h): it becomes a folder name,
// an XML id or plot text.
void CheckName(TableReader& t, std::string_view key, const std::string& name) {
  if (!name.empty() && !IsSafeName(name)) t.Error(key, SafeNameProblem(name));
}

bool ValidSurface(std::string_view s) {
  if (s == "DEF") return true;
  if (s.size() != 4 || s.substr(0, 2) != "NL") return false;
  if (s[2] < '0' || s[2] > '9' || s[3] < '0' || s[3] > '9') return false;
  const int n = (s[2] - '0') * 10 + (s[3] - '0');
  return n >= 1 && n <= 14;
}

bool ValidDate(std::string_view d) {
  if (d.size() != 10 || d[4] != '-' || d[7] != '-') return false;
  for (int i : {0, 1, 2, 3, 5, 6, 8, 9}) {
    if (d[i] < '0' || d[i] > '9') return false;
  }
  const int y = std::stoi(std::string(d.substr(0, 4)));
  const int m = std::stoi(std::string(d.substr(5, 2)));
  const int day = std::stoi(std::string(d.substr(8, 2)));
  if (m < 1 || m > 12 || day < 1) return false;
  static constexpr std::array<int, 12> kDays = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const bool leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
  const int max_day = kDays[m - 1] + (m == 2 && leap ? 1 : 0);
  return day <= max_day;
}

// A CNOSSOS category given as "1".."4b" (or the integers 1, 2, 3).
std::optional<acoustics::Category> ReadCategory(const toml::node& n) {
  if (auto s = n.as_string()) return acoustics::ParseCategory(s->get());
  if (auto i = n.as_integer()) {
    if (i->get() >= 1 && i->get() <= 3) return static_cast<acoustics::Category>(i->get() - 1);
  }
  return std::nullopt;
}

CorridorSpec ReceiverRoad(const Scenario& s) {
  if (s.network.kind == network::NetworkKind::kCorridor) return s.corridor;
  CorridorSpec c = s.corridor;
  c.lane_width_m = s.network.lane_width_m;
  c.lanes = 1;
  for (const network::SectionSpec& sec : s.network.sections) c.lanes = std::max(c.lanes, sec.lanes);
  if (!s.network.gantries.empty()) c.e2_m = s.network.gantries.front().evaluation_m;
  return c;
}

// Adds a layer's problems (keys relative to the section `r` reads) to the error list, with
// the line of the array element's table (Problem::element, `element_lines`) or of the key.
// A problem on a key in `reported` (or inside a reported element "stages[3]") is dropped:
// the reader already reported that key (wrong type, missing) and left a placeholder value.
void AddProblems(const TableReader& r, const Problems& problems,
                 const std::vector<int>& element_lines, const std::set<std::string>& reported) {
  for (const Problem& p : problems) {
    bool dropped = false;
    for (const std::string& k : reported) {
      if (p.key == k || (p.key.size() > k.size() && p.key.compare(0, k.size(), k) == 0 &&
                         p.key[k.size()] == '.')) {
        dropped = true;
      }
    }
    if (dropped) continue;
    const std::size_t element = static_cast<std::size_t>(p.element);
    if (p.element >= 0 && element < element_lines.size()) {
      r.errors()->Add(element_lines[element], r.path().empty() ? p.key : r.path() + "." + p.key,
                      p.message);
    } else {
      r.Error(p.key, p.message);
    }
  }
}

// The elements of an array of tables `key` that are not tables (the reader reported them:
// "expected a table"), as "key[i]", and their count; `lines` gets one line per element.
std::size_t ArrayElements(const TableReader& r, std::string_view key, std::vector<int>* lines,
                          std::set<std::string>* reported) {
  const toml::node* n = r.table() != nullptr ? r.table()->get(key) : nullptr;
  const toml::array* arr = n != nullptr ? n->as_array() : nullptr;
  if (arr == nullptr) {
    reported->insert(std::string(key));  // absent is handled by the caller; else a type error
    return 0;
  }
  lines->clear();
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const toml::node& el = (*arr)[i];
    lines->push_back(internal::LineOf(&el));
    if (!el.is_table()) reported->insert(fmt::format("{}[{}]", key, i));
  }
  return arr->size();
}

}  // namespace noisevsl::config::readers
