// Fuzz entry functions: one per parser of user input (configuration TOML, BASt CSV,
// emission-case and propagation-case JSON, live detector JSONL and CSV), shared by the libFuzzer
// targets in fuzz/ and by tests/common/fuzz_regression_test.cc, which replays fuzz/corpus/ and
// fuzz/regressions/. Header-only and SUMO-free: it needs nothing but noisevsl_core.
// docs/fuzzing.md.
//
// Each Run* function feeds `input` to the parser, exercises what a caller does next with
// a successful result (profile selection, evaluation, canonical text) and returns:
//   - the parser's own Status: OK, or an error that must be InvalidInput with a
//     non-empty message (the contract checked by Acceptable());
//   - Status::Internal("fuzz invariant: ...") when a successful result breaks an
//     invariant its header documents (a parser bug the fuzzer should report).
// The Fuzz* functions have the libFuzzer signature and abort() on an unacceptable Status.
#pragma once

#include <fmt/format.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "noisevsl/acoustics/emission_case.h"
#include "noisevsl/acoustics/propagation_case.h"
#include "noisevsl/common/embedded.h"
#include "noisevsl/common/env.h"
#include "noisevsl/common/paths.h"
#include "noisevsl/common/status.h"
#include "noisevsl/common/text.h"
#include "noisevsl/config/scenario.h"
#include "noisevsl/config/sweep.h"
#include "noisevsl/demand/bast.h"
#include "noisevsl/demand/profile.h"
#include "noisevsl/demand/station_stats.h"
#include "noisevsl/live/csv_records.h"
#include "noisevsl/live/line_reader.h"
#include "noisevsl/live/records.h"
#include "noisevsl/live/stream.h"
#include "noisevsl/report/figures.h"
#include "noisevsl/results/manifest.h"

namespace noisevsl::fuzz {

// OK, or a user error (InvalidInput) with a message saying what was wrong.
inline bool Acceptable(const Status& s) {
  return s.ok() || (s.code() == StatusCode::kInvalidInput && !s.message().empty());
}

inline Status Invariant(std::string_view what) {
  return Status::Internal("fuzz invariant: " + std::string(what));
}

// The parser's error must be a user error prefixed as documented (source name first).
inline Status CheckedError(const Status& s, std::string_view prefix) {
  if (s.ok() || !Acceptable(s)) return s;
  if (!prefix.empty() && s.message().compare(0, prefix.size(), prefix) != 0) {
    return Invariant("error message does not start with \"" + std::string(prefix) +
                     "\": " + s.message());
  }
  return s;
}

// The names-to-files and names-to-gnuplot property for one name: accepted names are safe,
// the run folder built from one is a direct child of <out>/runs, every name's gnuplot
// literal is inert, and its message quote is one printable line.
inline Status CheckName(std::string_view name, bool must_be_safe = true) {
  const bool safe = IsSafeName(name);
  if (must_be_safe && !safe) return Invariant("an accepted configuration holds an unsafe name");
  if (safe) {
    auto joined = JoinInside("/out", "runs/" + std::string(name) + "_seed1");
    if (!joined.ok()) return Invariant("a safe name does not join inside the output folder");
    if (std::filesystem::path(*joined).lexically_normal().parent_path() != "/out/runs") {
      return Invariant("a safe name leaves <out>/runs");
    }
  }
  if (!report::IsInertGnuplotLiteral(report::GpStr(name)) ||
      !report::IsInertGnuplotLiteral(report::GpLabel(name))) {
    return Invariant("a gnuplot literal is not inert");
  }
  for (char c : QuoteInput(name)) {
    if (static_cast<unsigned char>(c) < 0x20)
      return Invariant("QuoteInput left a control character");
  }
  return Status::Ok();
}

// Names: any bytes as a scenario name (CheckName without the "accepted" premise), and as a
// relative path (JoinInside refuses what would leave the root). OK for a safe name, else
// the InvalidInput a configuration would give.
inline Status RunNames(std::string_view input) {
  NOISEVSL_RETURN_IF_ERROR(CheckName(input, false));
  auto joined = JoinInside("/out", input);
  if (joined.ok()) {
    for (std::size_t at = 0; (at = joined->find("/..", at)) != std::string::npos; ++at) {
      if (at + 3 == joined->size() || (*joined)[at + 3] == '/')
        return Invariant("JoinInside accepted a '..' component");
    }
  }
  // Like a parser: a name outside the pattern is a user error with a message.
  if (!IsSafeName(input)) return Status::InvalidInput(SafeNameProblem(input));
  return Status::Ok();
}

// Configuration: config::ParseScenario. Relative paths resolve against a directory that
// does not exist. The loader reads the file named by demand.bast_file; inputs that could
// name a device or kernel file (/dev/zero would never end) are skipped (docs/fuzzing.md).
inline Status RunConfig(std::string_view input) {
  for (std::string_view bad : {"dev/", "proc/", "sys/", "\\u", "\\U"}) {
    if (input.find(bad) != std::string_view::npos) return Status::Ok();
  }
  auto r =
      config::ParseScenario(input, "fuzz.toml", "/nonexistent/noisevsl-fuzz/base", Env::Default());
  if (!r.ok()) return CheckedError(r.status(), "fuzz.toml");
  const config::Scenario& s = *r;
  const auto& stages = s.control.stages;
  if (stages.empty() || stages.size() > static_cast<std::size_t>(control::kMaxStages)) {
    return Invariant("control.stages: count outside [1, kMaxStages]");
  }
  for (std::size_t i = 1; i < stages.size(); ++i) {
    if (stages[i].pass_kmh > stages[i - 1].pass_kmh || stages[i].hgv_kmh > stages[i - 1].hgv_kmh) {
      return Invariant("control.stages: limits increase from one stage to the next");
    }
  }
  const auto& periods = s.control.target.periods;
  for (std::size_t i = 0; i < periods.size(); ++i) {
    if (!(periods[i].start_h >= 0 && periods[i].start_h <= 24)) {
      return Invariant("control.target.periods: start_h outside [0, 24]");
    }
    if (i > 0 && !(periods[i].start_h > periods[i - 1].start_h)) {
      return Invariant("control.target.periods: start_h not strictly increasing");
    }
  }
  // Names that become paths, XML ids and plot text: an accepted configuration holds only
  // safe names, and each yields a run folder inside the output folder and inert gnuplot text.
  for (const auto& sc : s.scenarios) {
    if (Status st = CheckName(sc.name); !st.ok()) return st;
  }
  for (const auto& p : s.control.target.periods) {
    if (Status st = CheckName(p.name); !st.ok()) return st;
  }
  for (const auto& p : s.fleet.profiles) {
    if (Status st = CheckName(p.name); !st.ok()) return st;
  }
  if (s.hash.size() != 16) return Invariant("hash: not 16 hex digits");
  if (Fnv1a64Hex(config::CanonicalText(s)) != s.hash) {
    return Invariant("hash: CanonicalText is not deterministic");
  }
  return Status::Ok();
}

// BASt hourly file: demand::ParseBastCsv, then SelectProfile for several selections.
inline Status RunBast(std::string_view input) {
  auto r = demand::ParseBastCsv(input, "fuzz.csv");
  if (!r.ok()) return CheckedError(r.status(), "fuzz.csv");
  const demand::BastTable& t = *r;
  if (t.rows.empty()) return Invariant("ParseBastCsv: ok with no rows");
  for (const demand::BastRow& row : t.rows) {
    if (row.hour < 1 || row.hour > 24 || row.weekday < 1 || row.weekday > 7 || row.month < 1 ||
        row.month > 12 || row.day < 1 || row.day > 31) {
      return Invariant("BastRow: hour/weekday/date field out of range");
    }
    for (const auto& dir : row.dir) {
      for (const demand::BastValue& v : dir) {
        if (v.count < 0) return Invariant("BastRow: negative count");
      }
    }
  }
  const demand::BastRow& first = t.rows.front();
  for (int variant = 0; variant < 6; ++variant) {
    demand::DemandSpec spec;
    spec.direction = variant % 2 == 0 ? "R1" : "R2";
    spec.day_group = variant < 2   ? demand::DayGroup::kAllDays
                     : variant < 4 ? demand::DayGroup::kTueThu
                                   : demand::DayGroup::kDate;
    spec.date = fmt::format("{:04d}-{:02d}-{:02d}", first.year, first.month, first.day);
    spec.flagged = variant == 1   ? demand::FlaggedPolicy::kSkip
                   : variant == 5 ? demand::FlaggedPolicy::kFail
                                  : demand::FlaggedPolicy::kUse;
    if (variant == 3)
      spec.class_map = {{"Pkw", "1"}, {"Lzg", "3"}, {"Son", "none"}, {"Bus", "share"}};
    demand::DemandAnomalies an;
    auto p = demand::SelectProfile(t, spec, &an);
    if (!p.ok()) {
      Status e = CheckedError(p.status(), "");
      if (!Acceptable(e)) return e;
      continue;
    }
    if (p->days_used < 1) return Invariant("SelectProfile: ok with no day used");
    for (const auto& hour : p->flow_vph) {
      for (double q : hour) {
        if (!std::isfinite(q) || q < 0)
          return Invariant("SelectProfile: flow not finite or negative");
      }
    }
    if (demand::HourlyFlows(*p, 6, 25).size() != 25) return Invariant("HourlyFlows: count != 25");
  }
  return Status::Ok();
}

// BASt annual statistics (Jawe<year>.csv): demand::ParseStationStatsCsv, then per station
// StationInputs (R1, R2) and, for the first complete one, StationProfile on a one-day shape.
inline Status RunStations(std::string_view input) {
  auto r = demand::ParseStationStatsCsv(input, "fuzz.csv");
  if (!r.ok()) return CheckedError(r.status(), "fuzz.csv");
  const demand::StationTable& t = *r;
  if (t.rows.empty()) return Invariant("ParseStationStatsCsv: ok with no rows");
  if (t.rows.size() > demand::kMaxStationRows) return Invariant("more rows than the bound");
  static const demand::BastTable kShape = [] {
    // A flat shape: one Tuesday of the embedded hourly file would do, but keep the target
    // independent of the 2 MB file: build 24 rows by hand.
    demand::BastTable b;
    b.source_name = "shape";
    for (int h = 1; h <= 24; ++h) {
      demand::BastRow row;
      row.year = 2021;
      row.month = 6;
      row.day = 15;
      row.weekday = 2;
      row.hour = h;
      for (auto& dir : row.dir) {
        for (std::size_t c = 0; c < dir.size(); ++c)
          dir[c].count = static_cast<int>((h * 7 + c) % 13);
      }
      b.rows.push_back(row);
    }
    return b;
  }();
  bool profiled = false;
  for (const demand::StationRow& row : t.rows) {
    if (row.number <= 0) return Invariant("StationRow: number <= 0");
    for (const char* dir : {"R1", "R2"}) {
      auto in = demand::StationInputs(t, row, dir);
      if (!in.ok()) {
        Status e = CheckedError(in.status(), "fuzz.csv");
        if (!Acceptable(e)) return e;
        continue;
      }
      if (!(in->light_share >= 0 && in->light_share <= 1 && in->heavy_share >= 0 &&
            in->heavy_share <= 1)) {
        return Invariant("StationInputs: direction share outside [0, 1]");
      }
      if (profiled) continue;
      profiled = true;
      demand::DemandSpec spec;
      spec.direction = dir;
      spec.day_group = demand::DayGroup::kAllDays;
      auto p = demand::StationProfile(*in, kShape, spec, nullptr, nullptr);
      if (!p.ok()) return Invariant("StationProfile failed on complete inputs");
      for (const auto& hour : p->flow_vph) {
        for (double q : hour) {
          if (!std::isfinite(q) || q < 0)
            return Invariant("StationProfile: flow not finite or < 0");
        }
      }
    }
  }
  return Status::Ok();
}

// Emission case JSON: acoustics::ParseEmissionCase, then EvaluateEmissionCase (which the
// header says cannot fail on a parsed case) and EmissionResultToJson.
inline Status RunEmission(std::string_view input) {
  auto r = acoustics::ParseEmissionCase(input, "fuzz.json");
  if (!r.ok()) return CheckedError(r.status(), "fuzz.json");
  if (r->traffic.empty()) return Invariant("ParseEmissionCase: ok with no traffic");
  auto e = acoustics::EvaluateEmissionCase(*r);
  if (!e.ok())
    return Invariant("EvaluateEmissionCase failed on a parsed case: " + e.status().message());
  if (std::isnan(e->lw_line_dba)) return Invariant("EvaluateEmissionCase: lw_line_dba is NaN");
  for (const auto& c : e->categories) {
    if (!std::isfinite(c.lw_vehicle_dba))
      return Invariant("EvaluateEmissionCase: lw_vehicle_dba not finite");
    if (std::isnan(c.lw_line_dba)) return Invariant("EvaluateEmissionCase: lw_line_dba is NaN");
  }
  const std::string json = acoustics::EmissionResultToJson(*e);
  if (json.empty() || json.back() != '\n')
    return Invariant("EmissionResultToJson: not ending in '\\n'");
  return Status::Ok();
}

// Propagation case JSON: acoustics::ParsePropagationCase, then EvaluatePropagationCase (which
// the header says cannot fail on a parsed case): every attenuation and level finite, the
// long-term level between L_H and L_F, and PropagationResultToJson.
inline Status RunPropagation(std::string_view input) {
  auto r = acoustics::ParsePropagationCase(input, "fuzz.json");
  if (!r.ok()) return CheckedError(r.status(), "fuzz.json");
  auto e = acoustics::EvaluatePropagationCase(*r);
  if (!e.ok()) {
    return Invariant("EvaluatePropagationCase failed on a parsed case: " + e.status().message());
  }
  const auto& a = e->attenuation;
  const auto& l = e->levels;
  for (int i = 0; i < acoustics::kBands; ++i) {
    for (double v : {a.a_div_db[i], a.a_atm_db[i], a.a_boundary_h_db[i], a.a_boundary_f_db[i],
                     l.l_h_db[i], l.l_f_db[i], l.l_db[i], l.la_dba[i]}) {
      if (!std::isfinite(v)) return Invariant("EvaluatePropagationCase: a value not finite");
    }
    const double lo = std::min(l.l_h_db[i], l.l_f_db[i]), hi = std::max(l.l_h_db[i], l.l_f_db[i]);
    if (l.l_db[i] < lo - 1e-9 || l.l_db[i] > hi + 1e-9) {
      return Invariant("EvaluatePropagationCase: long-term level outside [L_H, L_F]");
    }
    if (a.a_atm_db[i] < 0) return Invariant("EvaluatePropagationCase: negative A_atm");
  }
  const std::string json = acoustics::PropagationResultToJson(*e);
  if (json.empty() || json.back() != '\n')
    return Invariant("PropagationResultToJson: not ending in '\\n'");
  return Status::Ok();
}

// The invariants of records.h for any parsed record (JSON or CSV).
inline Status CheckRecord(const live::Record& rec) {
  if (!(rec.time_s >= 0 && rec.time_s <= live::kMaxRecordTimeS)) {
    return Invariant("Record: time_s outside [0, kMaxRecordTimeS]");
  }
  if (!(rec.OrderTime() >= rec.time_s && rec.OrderTime() <= live::kMaxRecordTimeS)) {
    return Invariant("Record: OrderTime outside [time_s, kMaxRecordTimeS]");
  }
  if (rec.kind == live::RecordKind::kPassage) {
    if (rec.passage.time_s != rec.time_s) return Invariant("Record: passage.time_s != time_s");
    if (!(rec.passage.speed_kmh >= 0 && rec.passage.speed_kmh <= live::kMaxSpeedKmh)) {
      return Invariant("Record: passage speed outside [0, 400]");
    }
  } else if (rec.kind == live::RecordKind::kAggregate) {
    if (rec.aggregate.start_s != rec.time_s)
      return Invariant("Record: aggregate.start_s != time_s");
    if (!(rec.aggregate.length_s > 0 && rec.aggregate.length_s <= live::kMaxAggregateLengthS)) {
      return Invariant("Record: aggregate length outside (0, 86400]");
    }
    for (int i = 0; i < acoustics::kCategories; ++i) {
      const int n = rec.aggregate.count[static_cast<std::size_t>(i)];
      if (n < 0 || n > live::kMaxAggregateCount)
        return Invariant("Record: count outside [0, 10^6]");
      const double v = rec.aggregate.mean_speed_kmh[static_cast<std::size_t>(i)];
      if (!(v >= 0 && v <= live::kMaxSpeedKmh))
        return Invariant("Record: aggregate speed outside [0, 400]");
    }
  }
  return Status::Ok();
}

// Feeds a stream through the reader `noisevsl control` uses (live::LineSplitter, then
// live::StreamRecords: CR stripped, blank lines skipped, the CSV header first) and calls
// fn(line, taken) for every line that is not blank; stops at and returns the first non-OK
// Status of fn. A header that cannot be read ends the stream with its error.
template <typename Fn>
Status ForEachStreamLine(std::string_view input, live::StreamFormat format, Fn fn) {
  live::StreamRecords records(format);
  live::LineSplitter splitter;
  Status result;
  const live::LineSplitter::OnLine on_line = [&](const live::InputLine& l) {
    live::StreamLine taken = records.Take(l);
    if (taken.kind == live::StreamLine::Kind::kBlank) return true;
    if (taken.kind == live::StreamLine::Kind::kHeaderError) {
      result = taken.error;
      return false;
    }
    result = fn(l, taken, records);
    return result.ok();
  };
  if (splitter.Feed(input, on_line)) splitter.Finish(on_line);
  return result;
}

// The contract of a line the stream reader took: an error is InvalidInput with a message
// (the first one kept as "line N: ..." in *first_error), a record passes CheckRecord.
inline Status CheckTaken(const live::InputLine& l, const live::StreamLine& taken,
                         Status* first_error) {
  switch (taken.kind) {
    case live::StreamLine::Kind::kMalformed:
    case live::StreamLine::Kind::kTooLong:
      if (!Acceptable(taken.error)) return taken.error;
      if (first_error->ok())
        *first_error = taken.error.WithContext(fmt::format("line {}", l.number));
      return Status::Ok();
    case live::StreamLine::Kind::kRecord:
      return CheckRecord(taken.record);
    default:
      return Status::Ok();
  }
}

// Live detector stream (JSON lines), as `noisevsl control` reads stdin; lines not starting
// with '{' also to ParseIsoLocalTime (with the stream's context as it was).
// Returns the first line's error ("line N: ...") or OK; every line's error is checked.
inline Status RunLive(std::string_view input) {
  Status first_error;
  live::ParseContext before;  // the stream's context before the line
  NOISEVSL_RETURN_IF_ERROR(ForEachStreamLine(
      input, live::StreamFormat::kJsonLines,
      [&](const live::InputLine& l, const live::StreamLine& taken,
          const live::StreamRecords& records) -> Status {
        std::string_view line = l.text;
        if (!line.empty() && line.front() != '{' && !l.too_long) {
          live::ParseContext time_ctx = before;
          auto t = live::ParseIsoLocalTime(line, &time_ctx);
          if (!t.ok() && !Acceptable(t.status())) return t.status();
          if (t.ok() && !(*t >= 0 && *t <= live::kMaxRecordTimeS)) {
            return Invariant("ParseIsoLocalTime: time outside [0, kMaxRecordTimeS]");
          }
        }
        before = records.context();
        return CheckTaken(l, taken, &first_error);
      }));
  return first_error;
}

// Live detector stream as CSV (`noisevsl control --input csv`): the first non-blank line
// is the header, every later one a record of its layout. A parsed record's kind must match
// the header's layout. Returns the header's error, or the first line's error ("line N:
// ..."), or OK.
inline Status RunLiveCsv(std::string_view input) {
  Status first_error;
  NOISEVSL_RETURN_IF_ERROR(ForEachStreamLine(
      input, live::StreamFormat::kCsv,
      [&](const live::InputLine& l, const live::StreamLine& taken,
          const live::StreamRecords& records) -> Status {
        if (taken.kind == live::StreamLine::Kind::kRecord) {
          const bool aggregate = taken.record.kind == live::RecordKind::kAggregate;
          if (aggregate != (records.csv()->layout() == live::RecordKind::kAggregate))
            return Invariant("CsvRecordParser: record kind does not match the header's layout");
        }
        return CheckTaken(l, taken, &first_error);
      }));
  return first_error;
}

// Run manifest (results/manifest.h, `noisevsl run --manifest`): ParseManifest; an accepted
// manifest has rows 0, 1, ... whose run folders join inside the output folder, never
// above it, which wait only for earlier rows, and it writes back to text that reads the
// same; an error names the file and holds no control character.
inline Status RunManifest(std::string_view input) {
  auto r = results::ParseManifest(input, "fuzz.tsv");
  if (!r.ok()) {
    for (char c : r.status().message()) {
      if (static_cast<unsigned char>(c) < 0x20)
        return Invariant("ParseManifest: a control character in the message");
    }
    return CheckedError(r.status(), "fuzz.tsv");
  }
  const results::Manifest& m = *r;
  if (m.rows.empty()) return Invariant("ParseManifest: ok with no rows");
  for (std::size_t i = 0; i < m.rows.size(); ++i) {
    const results::ManifestRow& row = m.rows[i];
    if (row.index != i) return Invariant("ParseManifest: index is not the row number");
    auto joined = JoinInside("/out", row.run_dir);
    if (!joined.ok()) return Invariant("ParseManifest: run_dir does not join inside DIR");
    const std::string norm = std::filesystem::path(*joined).lexically_normal().string();
    if (norm.rfind("/out/", 0) != 0) return Invariant("ParseManifest: run_dir leaves DIR");
    if (row.Folder().size() + 4 > row.run_dir.size())
      return Invariant("ParseManifest: run_dir shorter than its folder");
    for (std::size_t w : row.waits_for) {
      if (w >= i) return Invariant("ParseManifest: a row waits for itself or a later row");
    }
    if (!IsSafeName(row.scenario)) return Invariant("ParseManifest: unsafe scenario name");
  }
  auto again = results::ParseManifest(results::ManifestTsv(m), "again.tsv");
  if (!again.ok()) return Invariant("ManifestTsv: not readable back: " + again.status().message());
  if (results::ManifestTsv(*again) != results::ManifestTsv(m))
    return Invariant("ManifestTsv: not the same text after a round trip");
  return Status::Ok();
}

// libFuzzer-shaped wrappers: abort (a finding) on anything but OK or a clear user error.
inline int CheckOrAbort(const char* target, const Status& s) {
  if (!Acceptable(s)) {
    std::fprintf(stderr, "%s: unacceptable status: %s\n", target, s.ToString().c_str());
    std::abort();
  }
  return 0;
}
inline std::string_view AsText(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}
inline int FuzzConfig(const std::uint8_t* data, std::size_t size) {
  return CheckOrAbort("config", RunConfig(AsText(data, size)));
}
inline int FuzzBast(const std::uint8_t* data, std::size_t size) {
  return CheckOrAbort("bast", RunBast(AsText(data, size)));
}
inline int FuzzEmission(const std::uint8_t* data, std::size_t size) {
  return CheckOrAbort("emission", RunEmission(AsText(data, size)));
}
inline int FuzzPropagation(const std::uint8_t* data, std::size_t size) {
  return CheckOrAbort("propagation", RunPropagation(AsText(data, size)));
}
inline int FuzzLive(const std::uint8_t* data, std::size_t size) {
  return CheckOrAbort("live", RunLive(AsText(data, size)));
}
inline int FuzzNames(const std::uint8_t* data, std::size_t size) {
  return CheckOrAbort("names", RunNames(AsText(data, size)));
}
inline int FuzzStations(const std::uint8_t* data, std::size_t size) {
  return CheckOrAbort("stations", RunStations(AsText(data, size)));
}
inline int FuzzManifest(const std::uint8_t* data, std::size_t size) {
  return CheckOrAbort("manifest", RunManifest(AsText(data, size)));
}
inline int FuzzLiveCsv(const std::uint8_t* data, std::size_t size) {
  return CheckOrAbort("live_csv", RunLiveCsv(AsText(data, size)));
}

// Sweep file (config/sweep.h, `noisevsl sweep`): ParseSweep; an accepted file has 1 to
// kMaxAxes axes of 1 to kMaxAxisValues values, at most kMaxSweepPoints points, a base that is
// the builtin or joins inside the sweep file's folder; small grids are expanded against the
// builtin paper.toml, and each point's configuration text parses back to the same hash; an
// error names the file and holds no control character.
inline Status RunSweepFile(std::string_view input) {
  auto r = config::ParseSweep(input, "fuzz.toml");
  const auto clean = [](const Status& s) -> Status {
    for (char c : s.message()) {
      if (static_cast<unsigned char>(c) < 0x20 && c != '\n')
        return Invariant("sweep: a control character in the message");
    }
    return s;
  };
  if (!r.ok()) {
    if (Status s = clean(r.status()); !s.ok() && s.code() == StatusCode::kInternal) return s;
    return CheckedError(r.status(), "fuzz.toml");
  }
  const config::SweepSpec& spec = *r;
  if (spec.axes.empty() || spec.axes.size() > config::kMaxAxes)
    return Invariant("ParseSweep: axes out of bounds");
  double points = 1, values = 0;
  for (const config::SweepAxis& a : spec.axes) {
    if (a.values.empty() || a.values.size() > config::kMaxAxisValues)
      return Invariant("ParseSweep: an axis with too few or too many values");
    points *= static_cast<double>(a.values.size());
    values += static_cast<double>(a.values.size());
  }
  if (points > static_cast<double>(config::kMaxSweepPoints))
    return Invariant("ParseSweep: more points than kMaxSweepPoints");
  if (spec.base != config::kBuiltinPaper && !JoinInside("/sweep", spec.base).ok())
    return Invariant("ParseSweep: a base outside the sweep file's folder");
  if (points > 4 || values > 8) return Status::Ok();  // bounded time per input
  config::SweepBase base{std::string(embedded::PaperConfigToml()), "/nonexistent",
                         config::kBuiltinPaper};
  auto pts = config::ExpandSweep(spec, base, Env::Default());
  if (!pts.ok()) {
    if (Status s = clean(pts.status()); !s.ok() && s.code() == StatusCode::kInternal) return s;
    return CheckedError(pts.status(), "fuzz.toml");
  }
  for (const config::SweepPoint& p : *pts) {
    auto again = config::ParseScenario(p.config_text, "again", "/nonexistent", Env::Default());
    if (!again.ok() || again->hash != p.scenario.hash)
      return Invariant("ExpandSweep: a point's configuration text does not read back");
    if (p.calibration_key.size() != 16) return Invariant("CalibrationKey: not 16 hex digits");
  }
  return Status::Ok();
}

inline int FuzzSweep(const std::uint8_t* data, std::size_t size) {
  return CheckOrAbort("sweep", RunSweepFile(AsText(data, size)));
}

// The targets by name (the folder names under fuzz/corpus/ and fuzz/regressions/).
struct Target {
  const char* name;
  Status (*run)(std::string_view);
};
inline constexpr Target kTargets[] = {{"config", &RunConfig},           {"bast", &RunBast},
                                      {"emission", &RunEmission},       {"live", &RunLive},
                                      {"live_csv", &RunLiveCsv},        {"names", &RunNames},
                                      {"stations", &RunStations},       {"manifest", &RunManifest},
                                      {"propagation", &RunPropagation}, {"sweep", &RunSweepFile}};

}  // namespace noisevsl::fuzz
