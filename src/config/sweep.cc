// ParseSweep / ExpandSweep: a sweep file → the grid of validated point configurations
// (config/sweep.h, docs/sweeps.md).
#include "noisevsl/config/sweep.h"

#include <fmt/core.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>
#include <variant>

#include "config/toml_reader.h"
#include "noisevsl/common/embedded.h"
#include "noisevsl/common/paths.h"
#include "noisevsl/common/text.h"

namespace noisevsl::config {
namespace {

using internal::DescribeNode;
using internal::ErrorList;
using internal::TableReader;

using Scalar = std::variant<std::int64_t, double, bool, std::string>;

// One piece of a key path: a key and, optionally, an array index ("stages[2]").
struct Segment {
  std::string key;
  int index = -1;
};

bool IsBareKey(std::string_view k) {
  if (k.empty() || k.size() > 64) return false;
  return std::all_of(k.begin(), k.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-';
  });
}

// "" and the segments, or what is wrong with the key path.
std::string SplitKey(std::string_view key, std::vector<Segment>* out) {
  if (key.empty()) return "an empty key path";
  if (key.size() > kMaxKeyPathChars)
    return fmt::format("a key path longer than {} characters", kMaxKeyPathChars);
  std::size_t start = 0;
  while (start <= key.size()) {
    const std::size_t dot = std::min(key.find('.', start), key.size());
    std::string_view piece = key.substr(start, dot - start);
    Segment s;
    if (const std::size_t br = piece.find('['); br != std::string_view::npos) {
      if (piece.back() != ']' || br + 2 > piece.size() - 1 + 1) return "a malformed index [n]";
      const std::string_view digits = piece.substr(br + 1, piece.size() - br - 2);
      if (digits.empty() || digits.size() > 4 ||
          !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
        return "an index [n] must be 0 to 9999";
      s.index = std::stoi(std::string(digits));
      piece = piece.substr(0, br);
    }
    if (!IsBareKey(piece)) return "each part must be a bare TOML key (letters, digits, '_', '-')";
    s.key = std::string(piece);
    out->push_back(std::move(s));
    start = dot + 1;
  }
  return "";
}

std::string ScalarToml(const Scalar& v) {
  std::ostringstream os;
  std::visit(
      [&os](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        os << toml::value<T>(x);
      },
      v);
  return os.str();
}

std::string ScalarLabel(const Scalar& v) {
  if (const auto* s = std::get_if<std::string>(&v)) return *s;
  if (const auto* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  if (const auto* i = std::get_if<std::int64_t>(&v)) return fmt::format("{}", *i);
  return fmt::format("{}", std::get<double>(v));
}

// A scalar of the sweep file (a string at most kMaxQuotedChars long), or nullopt.
std::optional<Scalar> ReadScalar(const toml::node& n) {
  if (auto i = n.as_integer()) return Scalar(i->get());
  if (auto f = n.as_floating_point()) {
    if (!std::isfinite(f->get())) return std::nullopt;
    return Scalar(f->get());
  }
  if (auto b = n.as_boolean()) return Scalar(b->get());
  if (auto s = n.as_string()) {
    if (s->get().size() > kMaxQuotedChars) return std::nullopt;
    return Scalar(s->get());
  }
  return std::nullopt;
}

// The value node of AxisValue::toml (written by ScalarToml, so it parses).
Scalar ParseAxisToml(const std::string& toml_text) {
  const toml::table t = toml::parse("v = " + toml_text);
  return *ReadScalar(*t.get("v"));
}

void ReadValues(TableReader& a, SweepAxis* axis) {
  const bool has_values = a.Has("values"), has_range = a.Has("range");
  if (has_values == has_range) {
    a.Error("", "give either values = [...] or range = { start, stop, step }");
    return;
  }
  if (has_values) {
    const toml::array* arr = a.Array("values");
    if (arr == nullptr) return;
    if (arr->empty() || arr->size() > kMaxAxisValues) {
      a.ErrorAt(arr, "values",
                fmt::format("expected 1 to {} values, got {}", kMaxAxisValues, arr->size()));
      return;
    }
    std::set<std::string> seen;
    for (std::size_t i = 0; i < arr->size(); ++i) {
      const toml::node& n = *arr->get(i);
      std::optional<Scalar> v = ReadScalar(n);
      if (!v) {
        a.ErrorAt(&n, "values",
                  fmt::format("element {}: expected a number, a boolean or a string of at most {} "
                              "characters, got {}",
                              i, kMaxQuotedChars, DescribeNode(n)));
        return;
      }
      AxisValue av{ScalarToml(*v), ScalarLabel(*v)};
      if (!seen.insert(av.toml).second) {
        a.ErrorAt(&n, "values",
                  fmt::format("element {}: the value {} is listed twice", i, DescribeNode(n)));
        return;
      }
      axis->values.push_back(std::move(av));
    }
    return;
  }
  TableReader r = a.Sub("range");
  if (r.table() == nullptr) return;
  const toml::node* nodes[3] = {r.Get("start"), r.Get("stop"), r.Get("step")};
  const char* names[3] = {"start", "stop", "step"};
  double v[3] = {0, 0, 0};
  bool all_int = true;
  for (int k = 0; k < 3; ++k) {
    if (nodes[k] == nullptr) {
      r.Error(names[k], "required key missing: expected a number");
      return;
    }
    all_int = all_int && nodes[k]->is_integer();
    if (!r.Number(names[k], &v[k], internal::Range::Closed(-1e9, 1e9))) return;
  }
  r.Finish();
  if (!(v[2] > 0) || v[1] < v[0]) {
    r.Error("", fmt::format("expected step > 0 and stop >= start, got start = {}, stop = {}, "
                            "step = {}",
                            v[0], v[1], v[2]));
    return;
  }
  const double n = std::floor((v[1] - v[0]) / v[2] + 1e-9) + 1;
  if (n > static_cast<double>(kMaxAxisValues)) {
    r.Error("", fmt::format("{} values, more than {}", n, kMaxAxisValues));
    return;
  }
  for (int i = 0; i < static_cast<int>(n); ++i) {
    Scalar s;
    if (all_int) {
      s = static_cast<std::int64_t>(std::llround(v[0] + i * v[2]));
    } else {  // start + i·step, rounded to 12 significant digits (no 0.30000000000000004)
      s = std::stod(fmt::format("{:.12g}", v[0] + i * v[2]));
    }
    axis->values.push_back({ScalarToml(s), ScalarLabel(s)});
  }
}

// Sets `key` of `root` to `value`; tables are created, an index must exist. "" or what is
// wrong.
std::string SetKey(toml::table& root, const std::vector<Segment>& path, const Scalar& value) {
  toml::table* t = &root;
  for (std::size_t k = 0; k < path.size(); ++k) {
    const Segment& s = path[k];
    const bool last = k + 1 == path.size();
    if (s.index >= 0) {
      toml::array* arr = t->get_as<toml::array>(s.key);
      if (arr == nullptr || static_cast<std::size_t>(s.index) >= arr->size()) {
        return fmt::format(
            "{}[{}]: the base configuration has no such element (an index must "
            "name an element of an array the base configuration has)",
            s.key, s.index);
      }
      if (last) {
        std::visit([&](const auto& x) { arr->replace(arr->cbegin() + s.index, x); }, value);
        return "";
      }
      toml::table* next = arr->get_as<toml::table>(static_cast<std::size_t>(s.index));
      if (next == nullptr) return fmt::format("{}[{}]: not a table", s.key, s.index);
      t = next;
      continue;
    }
    if (last) {
      std::visit([&](const auto& x) { t->insert_or_assign(s.key, x); }, value);
      return "";
    }
    toml::node* n = t->get(s.key);
    if (n == nullptr) {
      t->insert_or_assign(s.key, toml::table{});
      n = t->get(s.key);
    }
    if (!n->is_table()) return fmt::format("{}: not a table in the base configuration", s.key);
    t = n->as_table();
  }
  return "";
}

}  // namespace

Result<SweepSpec> ParseSweep(std::string_view text, const std::string& source_name) {
  const std::string shown = EscapeInput(source_name, internal::kMaxPathChars);
  if (text.size() > kMaxSweepBytes) {
    return Status::InvalidInput(
        fmt::format("{}: longer than {} bytes: not a sweep file", shown, kMaxSweepBytes));
  }
  toml::table root;
  try {
    root = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    return Status::InvalidInput(fmt::format("{}:{}:{}: TOML syntax error: {}", shown,
                                            e.source().begin.line, e.source().begin.column,
                                            EscapeInput(e.description(), 200)));
  }
  ErrorList errors(source_name);
  TableReader r(&root, "", &errors);
  SweepSpec spec;
  spec.source_name = source_name;
  if (r.RequiredString("base", &spec.base) && spec.base != kBuiltinPaper) {
    if (std::string p = RelativePathProblem(spec.base); !p.empty())
      r.Error("base", p + " (a configuration in the sweep file's folder, or \"" +
                          std::string(kBuiltinPaper) + "\")");
  }
  r.Int("seeds", &spec.seeds, 1, 1000000);
  std::size_t count = 0;
  std::set<std::string> keys;
  double points = 1;
  r.Tables(
      "axis",
      [&](TableReader& a, int i) {
        if (static_cast<std::size_t>(i) >= kMaxAxes) {
          if (static_cast<std::size_t>(i) == kMaxAxes)
            a.Error("", fmt::format("more than {} axes", kMaxAxes));
          return;
        }
        SweepAxis axis;
        axis.line = a.Line();
        if (!a.RequiredString("key", &axis.key)) return;
        std::vector<Segment> path;
        if (std::string p = SplitKey(axis.key, &path); !p.empty()) {
          a.Error("key", fmt::format("{}: {}", QuoteInput(axis.key), p));
          return;
        }
        if (path.size() > 1 && path[0].key == "experiment" && path[1].key == "seeds") {
          a.Error("key", "the seeds are the grid's own dimension, not an axis (use seeds = N)");
          return;
        }
        if (path.back().key.find("file") != std::string::npos) {
          a.Error("key", fmt::format("{}: a file path cannot be an axis", QuoteInput(axis.key)));
          return;
        }
        if (!keys.insert(axis.key).second) {
          a.Error("key", fmt::format("{}: a second axis of this key", QuoteInput(axis.key)));
          return;
        }
        ReadValues(a, &axis);
        a.Finish();
        points *= static_cast<double>(std::max<std::size_t>(axis.values.size(), 1));
        spec.axes.push_back(std::move(axis));
      },
      &count);
  r.Finish();
  if (errors.empty() && spec.axes.empty()) errors.Add(0, "axis", "at least one [[axis]] required");
  if (errors.empty() && points > static_cast<double>(kMaxSweepPoints)) {
    errors.Add(0, "axis",
               fmt::format("{} points (the product of the axes' values), more than {}", points,
                           kMaxSweepPoints));
  }
  if (!errors.empty()) return Status::InvalidInput(errors.Join());
  return spec;
}

Result<SweepBase> LoadSweepBase(const SweepSpec& spec, const std::string& sweep_path, Env* env) {
  SweepBase base;
  base.name = spec.base;
  std::error_code ec;
  const std::filesystem::path sweep_dir =
      std::filesystem::absolute(sweep_path, ec).lexically_normal().parent_path();
  if (spec.base == kBuiltinPaper) {
    base.text = std::string(embedded::PaperConfigToml());
    base.dir = std::filesystem::current_path(ec).string();
    return base;
  }
  Result<std::string> path = JoinInside(sweep_dir.string(), spec.base);
  if (!path.ok()) return path.status();
  if (std::filesystem::file_size(*path, ec) > (std::uintmax_t{16} << 20) && !ec) {
    return Status::InvalidInput(fmt::format("{}: longer than 16 MiB: not a configuration",
                                            QuoteInput(*path, internal::kMaxPathChars)));
  }
  Result<std::string> text = env->ReadFile(*path);
  if (!text.ok()) {
    return Status::InvalidInput(
        fmt::format("{}: base: {}", EscapeInput(spec.source_name, internal::kMaxPathChars),
                    EscapeInput(text.status().message(), internal::kMaxPathChars + 100)));
  }
  base.text = std::move(*text);
  base.dir = std::filesystem::path(*path).parent_path().string();
  return base;
}

Result<std::vector<SweepPoint>> ExpandSweep(const SweepSpec& spec, const SweepBase& base,
                                            Env* env) {
  const std::string sweep = EscapeInput(spec.source_name, internal::kMaxPathChars);
  toml::table root;
  try {
    root = toml::parse(base.text, base.name);
  } catch (const toml::parse_error& e) {
    return Status::InvalidInput(fmt::format("{}: base {}:{}:{}: TOML syntax error: {}", sweep,
                                            EscapeInput(base.name, internal::kMaxPathChars),
                                            e.source().begin.line, e.source().begin.column,
                                            EscapeInput(e.description(), 200)));
  }
  std::vector<std::vector<Segment>> paths(spec.axes.size());
  for (std::size_t a = 0; a < spec.axes.size(); ++a) {
    if (std::string p = SplitKey(spec.axes[a].key, &paths[a]); !p.empty())
      return Status::InvalidInput(fmt::format("{}: axis[{}].key: {}", sweep, a, p));
  }
  // A configuration of `root` with the values `choice` (an index per axis; -1 = base).
  const auto build = [&](const std::vector<int>& choice, const std::string& name,
                         std::string* text) -> Result<Scenario> {
    toml::table t = root;
    for (std::size_t a = 0; a < spec.axes.size(); ++a) {
      if (choice[a] < 0) continue;
      const SweepAxis& axis = spec.axes[a];
      const AxisValue& v = axis.values[static_cast<std::size_t>(choice[a])];
      if (std::string p = SetKey(t, paths[a], ParseAxisToml(v.toml)); !p.empty()) {
        return Status::InvalidInput(fmt::format("{}:{}: axis[{}].key {}: {}", sweep, axis.line, a,
                                                QuoteInput(axis.key), p));
      }
    }
    std::ostringstream os;
    os << t << "\n";
    *text = os.str();
    return ParseScenario(*text, name, base.dir, env);
  };
  // Each value alone first: an error names its axis and value.
  for (std::size_t a = 0; a < spec.axes.size(); ++a) {
    const SweepAxis& axis = spec.axes[a];
    for (std::size_t k = 0; k < axis.values.size(); ++k) {
      std::vector<int> choice(spec.axes.size(), -1);
      choice[a] = static_cast<int>(k);
      std::string text;
      Result<Scenario> sc = build(choice, "(the base configuration with this value)", &text);
      if (!sc.ok()) {
        return Status::InvalidInput(
            fmt::format("{}:{}: axis[{}] {} = {}: the configuration "
                        "refuses this value:\n{}",
                        sweep, axis.line, a, QuoteInput(axis.key), QuoteInput(axis.values[k].label),
                        sc.status().message()));
      }
    }
  }
  std::size_t total = 1;
  for (const SweepAxis& axis : spec.axes) total *= axis.values.size();
  const int width = std::max(2, static_cast<int>(fmt::format("{}", total - 1).size()));
  std::vector<SweepPoint> points;
  std::vector<int> choice(spec.axes.size(), 0);
  for (std::size_t p = 0; p < total; ++p) {
    SweepPoint point;
    point.name = fmt::format("p{:0{}}", p, width);
    std::string assigned;
    for (std::size_t a = 0; a < spec.axes.size(); ++a) {
      point.labels.push_back(spec.axes[a].values[static_cast<std::size_t>(choice[a])].label);
      assigned += fmt::format("{}{} = {}", a ? ", " : "", spec.axes[a].key,
                              QuoteInput(point.labels.back()));
    }
    Result<Scenario> sc = build(choice, point.name + "/config.toml", &point.config_text);
    if (!sc.ok()) {
      return Status::InvalidInput(
          fmt::format("{}: point {} ({}): the configuration refuses "
                      "this combination:\n{}",
                      sweep, point.name, assigned, sc.status().message()));
    }
    point.scenario = std::move(*sc);
    point.calibration_key = CalibrationKey(point.scenario);
    points.push_back(std::move(point));
    for (std::size_t a = spec.axes.size(); a-- > 0;) {  // the last axis fastest
      if (++choice[a] < static_cast<int>(spec.axes[a].values.size())) break;
      choice[a] = 0;
    }
  }
  return points;
}

const std::vector<std::string_view>& ControllerOnlyKeys() {
  static const std::vector<std::string_view> keys = {"control.target.delta_l_db",
                                                     "control.persist_intervals"};
  return keys;
}

std::string CalibrationKey(const Scenario& scenario) {
  const std::string text = CanonicalText(scenario);
  std::string kept;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string_view line(text.data() + start, end - start);
    const std::string_view key = line.substr(0, line.find('='));
    const auto& skip = ControllerOnlyKeys();
    if (std::find(skip.begin(), skip.end(), key) == skip.end()) {
      kept += line;
      kept += '\n';
    }
    start = end + 1;
  }
  return Fnv1a64Hex(kept);
}

}  // namespace noisevsl::config
