#include "noisevsl/results/manifest.h"

#include <fmt/core.h>

#include <charconv>
#include <utility>

#include "noisevsl/common/fields.h"
#include "noisevsl/common/paths.h"
#include "noisevsl/common/text.h"

namespace noisevsl::results {
namespace {

constexpr const char* kColumns =
    "index\tscenario\tseed\tsweep_point\trun_dir\twaits_for\tconfig_hash";
constexpr std::size_t kFields = 7;
constexpr std::size_t kMaxConfigBaseChars = 4096;

bool ParseIndex(std::string_view s, std::uint64_t max, std::uint64_t* out) {
  if (s.empty() || s.size() > 10 || (s.size() > 1 && s[0] == '0')) return false;
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || v > max) return false;
  *out = v;
  return true;
}

bool IsHash(std::string_view s) {
  if (s.size() != 16) return false;
  for (char c : s) {
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  }
  return true;
}

std::vector<std::string_view> Split(std::string_view line, char sep) {
  std::vector<std::string_view> out;
  SplitPlainFields(line, sep, &out);
  return out;
}

// One data row (fields already split), the expected_index-th.
Status ParseRow(const std::vector<std::string_view>& f, std::size_t expected_index,
                ManifestRow* row) {
  std::uint64_t v = 0;
  if (!ParseIndex(f[0], kMaxManifestRows, &v) || v != expected_index) {
    return Status::InvalidInput(
        fmt::format("index: expected {}, got {}", expected_index, QuoteInput(f[0])));
  }
  row->index = expected_index;
  if (!IsSafeName(f[1])) return Status::InvalidInput("scenario: " + SafeNameProblem(f[1]));
  row->scenario = std::string(f[1]);
  if (!ParseIndex(f[2], kMaxManifestSeed, &v)) {
    return Status::InvalidInput(fmt::format("seed: expected an integer in 0..{}, got {}",
                                            kMaxManifestSeed, QuoteInput(f[2])));
  }
  row->seed = static_cast<std::uint32_t>(v);
  if (!f[3].empty() && !IsSafeName(f[3]))
    return Status::InvalidInput("sweep_point: " + SafeNameProblem(f[3]));
  row->sweep_point = std::string(f[3]);
  // The run folder: inside DIR, ending in runs/<scenario>_seed<seed>.
  if (std::string p = RelativePathProblem(f[4]); !p.empty())
    return Status::InvalidInput("run_dir: " + p);
  const std::string tail = fmt::format("runs/{}_seed{}", row->scenario, row->seed);
  const std::string_view dir = f[4];
  if (dir.size() < tail.size() || dir.substr(dir.size() - tail.size()) != tail ||
      (dir.size() > tail.size() && dir[dir.size() - tail.size() - 1] != '/')) {
    return Status::InvalidInput(
        fmt::format("run_dir: expected a path ending in {}, got {}", tail, QuoteInput(dir)));
  }
  row->run_dir = std::string(dir);
  row->waits_for.clear();
  if (!f[5].empty()) {
    for (std::string_view item : Split(f[5], ',')) {
      if (!ParseIndex(item, kMaxManifestRows, &v) || v >= expected_index ||
          (!row->waits_for.empty() && v <= row->waits_for.back())) {
        return Status::InvalidInput(
            fmt::format("waits_for: expected ascending indices of earlier rows (below {}), got {}",
                        expected_index, QuoteInput(item)));
      }
      row->waits_for.push_back(static_cast<std::size_t>(v));
    }
  }
  if (!IsHash(f[6])) {
    return Status::InvalidInput(
        fmt::format("config_hash: expected 16 hex digits, got {}", QuoteInput(f[6])));
  }
  row->config_hash = std::string(f[6]);
  return Status::Ok();
}

}  // namespace

std::string ManifestRow::Folder() const {
  const std::string tail = fmt::format("runs/{}_seed{}", scenario, seed);
  if (run_dir.size() < tail.size()) return "";
  return run_dir.substr(0, run_dir.size() - tail.size());
}

std::string ManifestTsv(const Manifest& m) {
  std::string out =
      fmt::format("{}\n# config_base\t{}\n{}\n", kManifestMagic, m.config_base, kColumns);
  for (const ManifestRow& r : m.rows) {
    std::string waits;
    for (std::size_t w : r.waits_for) waits += fmt::format("{}{}", waits.empty() ? "" : ",", w);
    out += fmt::format("{}\t{}\t{}\t{}\t{}\t{}\t{}\n", r.index, r.scenario, r.seed, r.sweep_point,
                       r.run_dir, waits, r.config_hash);
  }
  return out;
}

Result<Manifest> ParseManifest(std::string_view text, const std::string& name) {
  if (text.size() > kMaxManifestBytes) {
    return Status::InvalidInput(fmt::format("{}: larger than {} bytes ({} bytes); not a manifest",
                                            name, kMaxManifestBytes, text.size()));
  }
  Manifest m;
  std::size_t pos = 0, line_no = 0;
  bool at_end = false, header_seen = false;
  while (!at_end) {
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) {
      nl = text.size();
      at_end = true;
    }
    std::string_view line = text.substr(pos, nl - pos);
    pos = nl + 1;
    ++line_no;
    if (at_end && line.empty()) break;  // the final line break
    const auto fail = [&](const std::string& what) {
      return Status::InvalidInput(fmt::format("{}:{}: {}", name, line_no, what));
    };
    if (line.size() > kMaxManifestLineBytes)
      return fail(fmt::format("line longer than {} bytes", kMaxManifestLineBytes));
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line_no == 1) {
      if (line != kManifestMagic) {
        return fail(fmt::format("expected {} (a manifest written by noisevsl plan), got {}",
                                QuoteInput(kManifestMagic), QuoteInput(line)));
      }
      continue;
    }
    if (line_no == 2) {
      constexpr std::string_view kKey = "# config_base\t";
      if (line.substr(0, kKey.size()) != kKey)
        return fail(fmt::format("expected \"# config_base<TAB>...\", got {}", QuoteInput(line)));
      const std::string_view base = line.substr(kKey.size());
      if (!base.empty() && (base.front() != '/' || base.size() > kMaxConfigBaseChars ||
                            EscapeInput(base, kMaxConfigBaseChars) != base)) {
        return fail(fmt::format(
            "config_base: expected empty or an absolute folder of printable characters, got {}",
            QuoteInput(base)));
      }
      m.config_base = std::string(base);
      continue;
    }
    if (line_no == 3) {
      header_seen = true;
      if (line != kColumns) {
        return fail(fmt::format("expected the column header {}, got {}", QuoteInput(kColumns, 100),
                                QuoteInput(line)));
      }
      continue;
    }
    if (m.rows.size() >= kMaxManifestRows)
      return fail(fmt::format("more than {} rows", kMaxManifestRows));
    const std::vector<std::string_view> fields = Split(line, '\t');
    if (fields.size() != kFields) {
      return fail(fmt::format("expected {} tab-separated fields, got {}", kFields, fields.size()));
    }
    ManifestRow row;
    if (Status st = ParseRow(fields, m.rows.size(), &row); !st.ok()) return fail(st.message());
    m.rows.push_back(std::move(row));
  }
  if (!header_seen) {
    return Status::InvalidInput(fmt::format("{}: truncated: no column header", name));
  }
  if (m.rows.empty()) return Status::InvalidInput(fmt::format("{}: no rows", name));
  return m;
}

std::string IndexRanges(const std::vector<std::size_t>& v) {
  std::string out;
  for (std::size_t i = 0; i < v.size();) {
    std::size_t j = i;
    while (j + 1 < v.size() && v[j + 1] == v[j] + 1) ++j;
    if (!out.empty()) out += ',';
    out += j == i ? fmt::format("{}", v[i]) : fmt::format("{}-{}", v[i], v[j]);
    i = j + 1;
  }
  return out;
}

}  // namespace noisevsl::results
