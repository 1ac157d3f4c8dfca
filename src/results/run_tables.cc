#include "noisevsl/results/run_tables.h"

#include <fmt/core.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <iterator>

#include "noisevsl/results/csv.h"

namespace noisevsl::results {
namespace {

constexpr const char* kFlowNames[kFlowColumns] = {"flow_1_vph", "flow_2_vph", "flow_3_vph",
                                                  "flow_4a_vph", "flow_4b_vph"};
constexpr const char* kSpeedNames[3] = {"speed_car_e2_kmh", "speed_hgv_e2_kmh", "speed_all_e2_kmh"};

// Fixed decimals; NaN / ±inf as an empty field.
void AppendLevel(std::string* out, double v, int decimals = 4) {
  if (std::isfinite(v)) *out += fmt::format("{:.{}f}", v, decimals);
}
// An integer; NaN or negative (no stage) as an empty field.
void AppendStage(std::string* out, double v) {
  if (std::isfinite(v) && v >= 0) {
    *out += fmt::format("{}", static_cast<long long>(v));
  }
}
long long Int(double v) { return static_cast<long long>(v); }

// Reads the columns of one table: `required` (empty: all) must be there, the others are
// read if present.
class ColumnReader {
 public:
  ColumnReader(const CsvTable& table, const Columns& required)
      : table_(table), required_(required) {}
  Status Number(std::string_view column, std::vector<double>* out, bool allow_empty) {
    if (!Needed(column)) return Status::Ok();
    return table_.NumberColumn(column, out, allow_empty);
  }
  Status String(std::string_view column, std::vector<std::string>* out) {
    if (!Needed(column)) return Status::Ok();
    return table_.StringColumn(column, out);
  }

 private:
  bool Needed(std::string_view column) const {
    if (table_.HasColumn(column) || required_.empty()) return true;
    return std::find(required_.begin(), required_.end(), column) != required_.end();
  }
  const CsvTable& table_;
  const Columns& required_;
};

}  // namespace

std::string ReceiverCsv(const ReceiverSeries& s) {
  std::string out = "time_s,clock_s,lp_dba,leq60_dba,vehicles_e2\n";
  out.reserve(out.size() + s.time_s.size() * 48);
  for (std::size_t i = 0; i < s.time_s.size(); ++i) {
    out += fmt::format("{:.1f},{:.1f},", s.time_s[i], s.clock_s[i]);
    AppendLevel(&out, s.lp_dba[i]);
    out += ',';
    AppendLevel(&out, s.leq60_dba[i]);
    out += fmt::format(",{}\n", Int(s.vehicles_e2[i]));
  }
  return out;
}

double WrittenLevel(double v) {
  if (!std::isfinite(v)) return v;
  std::string text;
  AppendLevel(&text, v);
  double out = 0;
  std::from_chars(text.data(), text.data() + text.size(), out);
  return out;
}

Result<ReceiverSeries> ParseReceiverCsv(std::string_view text, const std::string& name,
                                        const Columns& required) {
  auto table = CsvTable::Parse(text, name);
  if (!table.ok()) return table.status();
  ColumnReader c(*table, required);
  ReceiverSeries s;
  NOISEVSL_RETURN_IF_ERROR(c.Number("time_s", &s.time_s, false));
  NOISEVSL_RETURN_IF_ERROR(c.Number("clock_s", &s.clock_s, false));
  NOISEVSL_RETURN_IF_ERROR(c.Number("lp_dba", &s.lp_dba, true));
  NOISEVSL_RETURN_IF_ERROR(c.Number("leq60_dba", &s.leq60_dba, true));
  NOISEVSL_RETURN_IF_ERROR(c.Number("vehicles_e2", &s.vehicles_e2, false));
  return s;
}

std::string ControlCsv(const ControlSeries& s) {
  std::string out =
      "time_s,clock_s,period,flow_1_vph,flow_2_vph,flow_3_vph,flow_4a_vph,flow_4b_vph,indicator_"
      "obs_dba";
  for (int k = 0; k < s.num_stages; ++k) out += fmt::format(",indicator_stage{}_dba", k);
  out +=
      ",target_dba,desired_stage,active_stage,persistence_count,reason,pass_kmh,hgv_kmh,"
      "speed_car_e2_kmh,speed_hgv_e2_kmh,speed_all_e2_kmh\n";
  for (std::size_t i = 0; i < s.time_s.size(); ++i) {
    out += fmt::format("{:.1f},{:.1f},{}", s.time_s[i], s.clock_s[i], s.period[i]);
    for (const auto& f : s.flow_vph) out += fmt::format(",{:.3f}", f[i]);
    out += ',';
    AppendLevel(&out, s.indicator_obs_dba[i]);
    for (int k = 0; k < s.num_stages; ++k) {
      out += ',';
      AppendLevel(&out, s.indicator_stage_dba[static_cast<std::size_t>(k)][i]);
    }
    out += ',';
    AppendLevel(&out, s.target_dba[i]);
    out += ',';
    AppendStage(&out, s.desired_stage[i]);
    out += ',';
    AppendStage(&out, s.active_stage[i]);
    out += fmt::format(",{},{},{:.1f},{:.1f}", Int(s.persistence_count[i]), s.reason[i],
                       s.pass_kmh[i], s.hgv_kmh[i]);
    for (const auto& v : s.speed_e2_kmh) {
      out += ',';
      AppendLevel(&out, v[i], 3);
    }
    out += '\n';
  }
  return out;
}

Result<ControlSeries> ParseControlCsv(std::string_view text, const std::string& name,
                                      const Columns& required) {
  auto table = CsvTable::Parse(text, name);
  if (!table.ok()) return table.status();
  ColumnReader c(*table, required);
  ControlSeries s;
  NOISEVSL_RETURN_IF_ERROR(c.Number("time_s", &s.time_s, false));
  NOISEVSL_RETURN_IF_ERROR(c.Number("clock_s", &s.clock_s, false));
  NOISEVSL_RETURN_IF_ERROR(c.String("period", &s.period));
  for (int f = 0; f < kFlowColumns; ++f) {
    NOISEVSL_RETURN_IF_ERROR(c.Number(kFlowNames[f], &s.flow_vph[f], false));
  }
  NOISEVSL_RETURN_IF_ERROR(c.Number("indicator_obs_dba", &s.indicator_obs_dba, true));
  while (table->HasColumn(fmt::format("indicator_stage{}_dba", s.num_stages))) {
    s.indicator_stage_dba.emplace_back();
    NOISEVSL_RETURN_IF_ERROR(table->NumberColumn(fmt::format("indicator_stage{}_dba", s.num_stages),
                                                 &s.indicator_stage_dba.back(), true));
    ++s.num_stages;
  }
  NOISEVSL_RETURN_IF_ERROR(c.Number("target_dba", &s.target_dba, true));
  NOISEVSL_RETURN_IF_ERROR(c.Number("desired_stage", &s.desired_stage, true));
  // Empty when the limits shown are no stage (a static or comparator scenario off the table).
  NOISEVSL_RETURN_IF_ERROR(c.Number("active_stage", &s.active_stage, true));
  NOISEVSL_RETURN_IF_ERROR(c.Number("persistence_count", &s.persistence_count, false));
  NOISEVSL_RETURN_IF_ERROR(c.String("reason", &s.reason));
  NOISEVSL_RETURN_IF_ERROR(c.Number("pass_kmh", &s.pass_kmh, true));
  NOISEVSL_RETURN_IF_ERROR(c.Number("hgv_kmh", &s.hgv_kmh, true));
  for (int k = 0; k < 3; ++k) {
    NOISEVSL_RETURN_IF_ERROR(c.Number(kSpeedNames[k], &s.speed_e2_kmh[k], true));
  }
  return s;
}

std::string StabilityCsv(const StabilitySeries& s) {
  std::string out = "vehicle,category,group,entry_time_s,speed_sd_mps,max_decel_mps2,reversals\n";
  out.reserve(out.size() + s.vehicle.size() * 56);
  for (std::size_t i = 0; i < s.vehicle.size(); ++i) {
    out +=
        fmt::format("{},{},{},{:.1f},{:.4f},{:.4f},{}\n", s.vehicle[i], s.category[i], s.group[i],
                    s.entry_time_s[i], s.speed_sd_mps[i], s.max_decel_mps2[i], Int(s.reversals[i]));
  }
  return out;
}

Result<StabilitySeries> ParseStabilityCsv(std::string_view text, const std::string& name,
                                          const Columns& required) {
  auto table = CsvTable::Parse(text, name);
  if (!table.ok()) return table.status();
  ColumnReader c(*table, required);
  StabilitySeries s;
  NOISEVSL_RETURN_IF_ERROR(c.String("vehicle", &s.vehicle));
  NOISEVSL_RETURN_IF_ERROR(c.String("category", &s.category));
  NOISEVSL_RETURN_IF_ERROR(c.String("group", &s.group));
  NOISEVSL_RETURN_IF_ERROR(c.Number("entry_time_s", &s.entry_time_s, false));
  NOISEVSL_RETURN_IF_ERROR(c.Number("speed_sd_mps", &s.speed_sd_mps, false));
  NOISEVSL_RETURN_IF_ERROR(c.Number("max_decel_mps2", &s.max_decel_mps2, false));
  NOISEVSL_RETURN_IF_ERROR(c.Number("reversals", &s.reversals, false));
  return s;
}

std::string LimitsCsv(const LimitsSeries& s) {
  const bool named = !s.gantry.empty();
  std::string out = named ? "gantry," : "";
  out += "time_s,clock_s,stage,pass_kmh,hgv_kmh\n";
  for (std::size_t i = 0; i < s.time_s.size(); ++i) {
    if (named) out += s.gantry[i] + ",";  // safe names (config: CheckName)
    out += fmt::format("{:.1f},{:.1f},", s.time_s[i], s.clock_s[i]);
    AppendStage(&out, s.stage[i]);
    out += fmt::format(",{:.1f},{:.1f}\n", s.pass_kmh[i], s.hgv_kmh[i]);
  }
  return out;
}

std::string SpaceTimeCsv(const SpaceTimeSeries& s) {
  std::string out = "time_s,clock_s,start_m,end_m,vehicles,speed_kmh\n";
  for (std::size_t i = 0; i < s.time_s.size(); ++i) {
    out += fmt::format("{:.1f},{:.1f},{:.1f},{:.1f},{:.3f},", s.time_s[i], s.clock_s[i],
                       s.start_m[i], s.end_m[i], s.vehicles[i]);
    if (std::isfinite(s.speed_kmh[i])) out += fmt::format("{:.2f}", s.speed_kmh[i]);
    out += "\n";
  }
  return out;
}

Result<SpaceTimeSeries> ParseSpaceTimeCsv(std::string_view text, const std::string& name,
                                          const Columns& required) {
  auto table = CsvTable::Parse(text, name);
  if (!table.ok()) return table.status();
  ColumnReader c(*table, required);
  SpaceTimeSeries s;
  NOISEVSL_RETURN_IF_ERROR(c.Number("time_s", &s.time_s, false));
  NOISEVSL_RETURN_IF_ERROR(c.Number("clock_s", &s.clock_s, false));
  NOISEVSL_RETURN_IF_ERROR(c.Number("start_m", &s.start_m, false));
  NOISEVSL_RETURN_IF_ERROR(c.Number("end_m", &s.end_m, false));
  NOISEVSL_RETURN_IF_ERROR(c.Number("vehicles", &s.vehicles, false));
  NOISEVSL_RETURN_IF_ERROR(c.Number("speed_kmh", &s.speed_kmh, true));
  return s;
}

Result<LimitsSeries> ParseLimitsCsv(std::string_view text, const std::string& name,
                                    const Columns& required) {
  auto table = CsvTable::Parse(text, name);
  if (!table.ok()) return table.status();
  ColumnReader c(*table, required);
  LimitsSeries s;
  if (table->HasColumn("gantry")) NOISEVSL_RETURN_IF_ERROR(c.String("gantry", &s.gantry));
  NOISEVSL_RETURN_IF_ERROR(c.Number("time_s", &s.time_s, false));
  NOISEVSL_RETURN_IF_ERROR(c.Number("clock_s", &s.clock_s, false));
  NOISEVSL_RETURN_IF_ERROR(c.Number("stage", &s.stage, true));
  NOISEVSL_RETURN_IF_ERROR(c.Number("pass_kmh", &s.pass_kmh, false));
  NOISEVSL_RETURN_IF_ERROR(c.Number("hgv_kmh", &s.hgv_kmh, false));
  return s;
}

std::string DemandHourlyCsv(const DemandSeries& s) {
  std::string out =
      "hour,clock_h,flow_1_vph,flow_2_vph,flow_3_vph,flow_4a_vph,flow_4b_vph,total_vph,hgv_share_"
      "pct\n";
  for (std::size_t i = 0; i < s.hour.size(); ++i) {
    out +=
        fmt::format("{},{:.0f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f}\n", Int(s.hour[i]),
                    s.clock_h[i], s.flow_vph[0][i], s.flow_vph[1][i], s.flow_vph[2][i],
                    s.flow_vph[3][i], s.flow_vph[4][i], s.total_vph[i], s.hgv_share_pct[i]);
  }
  return out;
}

Result<DemandSeries> ParseDemandCsv(std::string_view text, const std::string& name,
                                    const Columns& required) {
  auto table = CsvTable::Parse(text, name);
  if (!table.ok()) return table.status();
  ColumnReader c(*table, required);
  DemandSeries s;
  NOISEVSL_RETURN_IF_ERROR(c.Number("hour", &s.hour, false));
  NOISEVSL_RETURN_IF_ERROR(c.Number("clock_h", &s.clock_h, false));
  for (int f = 0; f < kFlowColumns; ++f) {
    NOISEVSL_RETURN_IF_ERROR(c.Number(kFlowNames[f], &s.flow_vph[f], false));
  }
  NOISEVSL_RETURN_IF_ERROR(c.Number("total_vph", &s.total_vph, false));
  NOISEVSL_RETURN_IF_ERROR(c.Number("hgv_share_pct", &s.hgv_share_pct, true));
  return s;
}

}  // namespace noisevsl::results
