// [corridor] and [evaluation] (receivers, indicators) (config/readers.h).
#include <fmt/core.h>
#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <tuple>

#include "config/readers.h"
#include "config/toml_reader.h"
#include "noisevsl/common/embedded.h"
#include "noisevsl/common/env.h"
#include "noisevsl/common/text.h"
#include "noisevsl/common/time_grid.h"
#include "noisevsl/control/target.h"
#include "noisevsl/demand/bast_header.h"
#include "noisevsl/demand/station_stats.h"

namespace noisevsl::config::readers {

void ReadCorridor(TableReader r, CorridorSpec* c) {
  r.Number("warmup_m", &c->warmup_m, kSectionRange);
  r.Number("e1_m", &c->e1_m, kSectionRange);
  r.Number("e2_m", &c->e2_m, kSectionRange);
  r.Int("lanes", &c->lanes, 1, 8);
  r.Number("lane_width_m", &c->lane_width_m,
           Range::Closed(2, 10));  // a vehicle is up to 2.55 m wide
  r.Number("entry_speed_kmh", &c->entry_speed_kmh, kSpeedRange);
  r.Finish();
}

namespace {

// One receiver's position checks (its key path in `r`).
void CheckReceiver(TableReader& r, const ReceiverSpec& rs, const EvaluationSpec& e,
                   const CorridorSpec& corridor, bool offset_given) {
  const double half_width = corridor.lanes * corridor.lane_width_m / 2;
  if (offset_given && rs.offset_m <= half_width) {
    r.Error("offset_m",
            fmt::format("receiver inside the road: expected a number > {} (lanes x lane_width_m "
                        "/ 2), got {}",
                        half_width, rs.offset_m));
  }
  if (rs.height_m == e.source_height_m) {
    r.Error("height_m", fmt::format("must differ from evaluation.source_height_m ({}): a receiver "
                                    "at the source height on its line has zero distance",
                                    e.source_height_m));
  }
  if (rs.along_m && *rs.along_m > corridor.e2_m) {
    r.Error("along_m", fmt::format("expected a position on E2, in [0, corridor.e2_m = {}], got {}",
                                   corridor.e2_m, *rs.along_m));
  }
}

// [[evaluation.receivers]] or receivers_preset (docs/indicators.md §Receivers).
void ReadReceivers(TableReader& r, EvaluationSpec* e, const CorridorSpec& corridor) {
  static constexpr std::array<std::string_view, 1> kPresets = {"line"};
  std::string preset;
  const bool has_preset = r.Choice("receivers_preset", &preset, kPresets);
  if (has_preset && r.Has("receivers")) {
    r.Error("receivers_preset",
            "give either receivers_preset or [[evaluation.receivers]], not both");
    return;
  }
  if (has_preset) {
    for (double d : kLinePresetOffsetsM) {
      ReceiverSpec rs;
      rs.name = fmt::format("r{}m", static_cast<int>(d));
      rs.offset_m = d;
      rs.height_m = e->receiver_height_m;
      e->receivers.push_back(rs);
    }
    return;
  }
  std::size_t count = 0;
  r.Tables(
      "receivers",
      [&](TableReader& t, int) {
        ReceiverSpec rs;
        rs.offset_m = e->receiver_offset_m;
        rs.height_m = e->receiver_height_m;
        if (t.RequiredString("name", &rs.name)) {
          CheckName(t, "name", rs.name);
          if (rs.name == "10s") {  // receiver_10s.csv is the first receiver's series
            t.Error("name", "\"10s\" is reserved (receiver_10s.csv): choose another name");
          }
          for (const ReceiverSpec& other : e->receivers) {
            if (other.name == rs.name) {
              t.Error("name", fmt::format("duplicate receiver name \"{}\"", rs.name));
            }
          }
        }
        double along = 0;
        if (t.Number("along_m", &along, Range::NonNegative())) rs.along_m = along;
        const bool offset_given =
            t.Number("offset_m", &rs.offset_m, Range::OpenClosed(0, kMaxReceiverOffsetM));
        t.Number("height_m", &rs.height_m, kReceiverHeightRange);
        static constexpr std::array<std::string_view, 2> kSides = {"right", "left"};
        std::string side;
        if (t.Choice("side", &side, kSides)) rs.left = side == "left";
        CheckReceiver(t, rs, *e, corridor, offset_given);
        t.Finish();
        e->receivers.push_back(rs);
      },
      &count);
  if (r.Has("receivers") && count == 0) {
    r.Error("receivers", "expected at least one [[evaluation.receivers]] table");
  } else if (count > kMaxReceivers) {
    r.Error("receivers", fmt::format("at most {} receivers, got {}", kMaxReceivers, count));
  }
}

// [evaluation.indicators] (acoustics/indicators.h).
void ReadIndicators(TableReader r, acoustics::IndicatorSpec* spec) {
  const bool d = r.Int("day_start_h", &spec->day_start_h, 0, 23);
  const bool ev = r.Int("evening_start_h", &spec->evening_start_h, 0, 23);
  const bool n = r.Int("night_start_h", &spec->night_start_h, 0, 23);
  const int ld = (spec->evening_start_h - spec->day_start_h + 24) % 24;
  const int le = (spec->night_start_h - spec->evening_start_h + 24) % 24;
  if ((d || ev || n) && (ld == 0 || le == 0 || ld + le >= 24)) {
    r.Error(ev ? "evening_start_h" : (n ? "night_start_h" : "day_start_h"),
            fmt::format("expected day_start_h, evening_start_h and night_start_h in that cyclic "
                        "order with every period at least 1 h long, got {}, {}, {}",
                        spec->day_start_h, spec->evening_start_h, spec->night_start_h));
  }
  r.Number("event_threshold_dba", &spec->event_threshold_dba, Range::OpenClosed(0, 200));
  r.Number("event_separation_s", &spec->event_separation_s, Range::Closed(0, 3600));
  r.Number("ir_k_db", &spec->ir_k_db, Range::Closed(0, 30));
  r.Finish();
}

}  // namespace

void ReadEvaluation(TableReader r, EvaluationSpec* e, const CorridorSpec& corridor) {
  const bool offset_given = r.Number("receiver_offset_m", &e->receiver_offset_m,
                                     Range::OpenClosed(0, kMaxReceiverOffsetM));
  const bool height_ok = !r.Has("receiver_height_m") ||
                         r.Number("receiver_height_m", &e->receiver_height_m, kReceiverHeightRange);
  const bool source_ok = !r.Has("source_height_m") ||
                         r.Number("source_height_m", &e->source_height_m, kSourceHeightRange);
  r.Number("sample_interval_s", &e->sample_interval_s, kSampleIntervalRange);
  r.Number("leq_window_s", &e->leq_window_s, kLeqWindowRange);
  r.Number("start_h", &e->start_h, Range::ClosedOpen(0, 24));
  r.Number("duration_h", &e->duration_h, Range::OpenClosed(0, 24 * 14));
  r.Number("discard_h", &e->discard_h, Range::NonNegative());
  r.Number("step_length_s", &e->step_length_s, kStepRange);
  const double half_width = corridor.lanes * corridor.lane_width_m / 2;
  if (e->receiver_offset_m <= half_width) {
    r.Error(
        "receiver_offset_m",
        fmt::format(
            "receiver inside the road: expected a number > {} (lanes x lane_width_m / 2), got {}{}",
            half_width, e->receiver_offset_m, offset_given ? "" : " (default)"));
  }
  if (height_ok && source_ok && e->receiver_height_m == e->source_height_m) {
    r.Error("receiver_height_m",
            fmt::format("must differ from source_height_m ({}): a receiver at the source "
                        "height on its line has zero distance",
                        e->source_height_m));
  }
  if (e->discard_h >= e->duration_h) {
    r.Error("discard_h",
            fmt::format("must be < duration_h ({}), got {}", e->duration_h, e->discard_h));
  }
  ReadReceivers(r, e, corridor);
  ReadIndicators(r.Sub("indicators"), &e->indicators);
  r.Finish();
}

}  // namespace noisevsl::config::readers
