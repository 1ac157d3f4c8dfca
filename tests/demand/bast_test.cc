#include "noisevsl/demand/bast.h"  // first: the header compiles alone

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "noisevsl/acoustics/cnossos.h"
#include "noisevsl/common/embedded.h"
#include "noisevsl/demand/profile.h"
#include "testing/fixtures.h"

namespace noisevsl::demand {
namespace {

using acoustics::Category;
using acoustics::Index;

std::vector<std::string> Split(const std::string& line, char sep = ';') {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur.push_back(c);
    }
  }
  out.push_back(cur);
  for (auto& s : out) {
    while (!s.empty() && s.front() == ' ') s.erase(s.begin());
    while (!s.empty() && s.back() == ' ') s.pop_back();
  }
  return out;
}

// Independent, naive reading of the embedded file: one map column → value per row.
std::vector<std::map<std::string, std::string>> RawRows() {
  const std::string text(embedded::BastDefaultCsv());
  std::vector<std::map<std::string, std::string>> rows;
  std::vector<std::string> header;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) nl = text.size();
    const auto fields = Split(text.substr(pos, nl - pos));
    pos = nl + 1;
    if (header.empty()) {
      header = fields;
      continue;
    }
    if (fields.size() < header.size()) continue;
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size(); ++i) row[header[i]] = fields[i];
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string RealHeader() {
  const std::string_view text = embedded::BastDefaultCsv();
  std::string h(text.substr(0, text.find('\n')));
  if (!h.empty() && h.back() == '\r') h.pop_back();
  return h;
}

// Builds one data line in the real column order: every count 0 with flag '-', then the
// given overrides (column name → text), padded like the real file.
std::string Line(const std::map<std::string, std::string>& values) {
  const auto header = Split(RealHeader());
  std::string out;
  for (std::size_t i = 0; i < header.size(); ++i) {
    const std::string& name = header[i];
    std::string v;
    if (auto it = values.find(name); it != values.end()) {
      v = it->second;
    } else if (name == "Datum") {
      v = "210615";
    } else if (name == "Wotag") {
      v = "2";
    } else if (name == "Fahrtzw") {
      v = "w";
    } else if (name == "Stunde") {
      v = "01";
    } else if (name.rfind("K_", 0) == 0) {
      v = "-";
    } else {
      v = "0";
    }
    if (i) out += ';';
    out += std::string(v.size() < 5 ? 5 - v.size() : 0, ' ') + v;
  }
  return out;
}

// A full day (24 rows) of a given date with the given per-row overrides for all hours.
std::string Day(const std::string& datum, const std::string& wotag, const std::string& fz,
                std::map<std::string, std::string> values) {
  std::string out;
  for (int h = 1; h <= 24; ++h) {
    values["Datum"] = datum;
    values["Wotag"] = wotag;
    values["Fahrtzw"] = fz;
    std::string hour = std::to_string(h);
    if (hour.size() < 2) hour.insert(hour.begin(), '0');
    values["Stunde"] = hour;
    out += Line(values) + "\r\n";
  }
  return out;
}

DemandSpec Spec(DayGroup g = DayGroup::kTueThu) {
  DemandSpec s;
  s.day_group = g;
  return s;
}

double Total(const std::array<double, acoustics::kCategories>& q) {
  double t = 0;
  for (double x : q) t += x;
  return t;
}

TEST(BastTest, RealFileParses) {
  auto t = LoadBast(std::string(embedded::kBastDefaultName), Env::Default());
  ASSERT_TRUE(t.ok()) << t.status().ToString();
  EXPECT_EQ(t->rows.size(), 8760u);
  EXPECT_EQ(t->identity_failures, 0);
  for (bool p : t->present) EXPECT_TRUE(p);
  EXPECT_EQ(t->rows.front().hour, 1);
  EXPECT_EQ(t->rows.front().year, 2021);
  EXPECT_EQ(t->rows.back().month, 12);
  EXPECT_EQ(t->rows.back().day, 31);
  EXPECT_EQ(t->rows.back().hour, 24);
}

TEST(BastTest, TueThuProfileMatchesRawData) {
  // Independent computation from the raw rows: mean daily KFZ per direction over
  // Tue–Thu (Wotag 2..4) working days including school holidays (Fahrtzw w or u).
  const auto raw = RawRows();
  std::set<std::string> days;
  double kfz_r1 = 0, kfz_r2 = 0, lzg_r1 = 0;
  for (const auto& r : raw) {
    const int wd = std::stoi(r.at("Wotag"));
    const std::string fz = r.at("Fahrtzw");
    if (wd < 2 || wd > 4 || (fz != "w" && fz != "u")) continue;
    days.insert(r.at("Datum"));
    kfz_r1 += std::stod(r.at("KFZ_R1"));
    kfz_r2 += std::stod(r.at("KFZ_R2"));
    lzg_r1 += std::stod(r.at("Lzg_R1"));
  }
  const double n = static_cast<double>(days.size());
  auto table = LoadBast(std::string(embedded::kBastDefaultName), Env::Default());
  ASSERT_TRUE(table.ok());
  DemandAnomalies an;
  auto r1 = SelectProfile(*table, Spec(), &an);
  ASSERT_TRUE(r1.ok()) << r1.status().ToString();
  auto spec2 = Spec();
  spec2.direction = "R2";
  auto r2 = SelectProfile(*table, spec2, nullptr);
  ASSERT_TRUE(r2.ok());
  EXPECT_EQ(r1->days_used, static_cast<int>(days.size()));
  double t1 = 0, t2 = 0, c3 = 0;
  for (int h = 0; h < 24; ++h) {
    t1 += Total(r1->flow_vph[h]);
    t2 += Total(r2->flow_vph[h]);
    c3 += r1->flow_vph[h][Index(Category::k3)];
  }
  EXPECT_NEAR(t1, kfz_r1 / n, 1e-6);  // every class mapped, Son shared: total = KFZ
  EXPECT_NEAR(t2, kfz_r2 / n, 1e-6);
  EXPECT_GT(c3, lzg_r1 / n);  // Lzg plus its share of Son
  // README: about 72,500/day both directions on Tue–Thu, one direction about half.
  EXPECT_GT(t1 + t2, 65000);
  EXPECT_LT(t1 + t2, 80000);
  EXPECT_NEAR(t1 / (t1 + t2), 0.5, 0.05);
  EXPECT_EQ(an.identity_failures, 0);
  EXPECT_EQ(an.unmapped_classes, 0);
  EXPECT_EQ(an.clock_change_hours, 0);  // 28 March 2021 is a Sunday
}

TEST(BastTest, DayGroupsOnRealFile) {
  const auto raw = RawRows();
  std::set<std::string> sat, sun, all;
  int z_rows = 0, z_values = 0;
  for (const auto& r : raw) {
    bool z = false;
    for (const char* c : {"Pkw", "Lfw", "PmA", "Mot", "Bus", "LoA", "Lzg", "Son"}) {
      if (r.at(std::string("K_") + c + "_R1") == "z") {
        z = true;
        ++z_values;
      }
    }
    z_rows += z;
    all.insert(r.at("Datum"));
    if (r.at("Fahrtzw") == "s") sun.insert(r.at("Datum"));
    if (r.at("Wotag") == "6" && r.at("Fahrtzw") != "s") sat.insert(r.at("Datum"));
  }
  auto table = LoadBast(std::string(embedded::kBastDefaultName), Env::Default());
  ASSERT_TRUE(table.ok());
  DemandAnomalies an;
  auto a = SelectProfile(*table, Spec(DayGroup::kAllDays), &an);
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(a->days_used, static_cast<int>(all.size()));
  // 28 March and 31 October hour 03, flag 'z' on every value.
  EXPECT_EQ(an.clock_change_hours, z_rows);
  EXPECT_EQ(an.flagged_values, z_values);
  EXPECT_EQ(z_rows, 2);
  auto s = SelectProfile(*table, Spec(DayGroup::kSaturday), nullptr);
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->days_used, static_cast<int>(sat.size()));
  auto su = SelectProfile(*table, Spec(DayGroup::kSundayHoliday), nullptr);
  ASSERT_TRUE(su.ok());
  EXPECT_EQ(su->days_used, static_cast<int>(sun.size()));

  auto d = Spec(DayGroup::kDate);
  d.date = "2021-06-15";
  auto one = SelectProfile(*table, d, nullptr);
  ASSERT_TRUE(one.ok());
  EXPECT_EQ(one->days_used, 1);
  double kfz = 0;
  for (const auto& r : raw) {
    if (r.at("Datum") == "210615" && r.at("Stunde") == "17") kfz = std::stod(r.at("KFZ_R1"));
  }
  EXPECT_NEAR(Total(one->flow_vph[16]), kfz, 1e-9);

  d.date = "2022-06-15";
  auto none = SelectProfile(*table, d, nullptr);
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.status().message().find("demand.day"), std::string::npos)
      << none.status().message();
  d.date = "15.06.2021";
  EXPECT_FALSE(SelectProfile(*table, d, nullptr).ok());
}

TEST(BastTest, ColumnsFoundByName) {
  // Reverse the column order of a small file: same result.
  const std::string normal =
      RealHeader() + "\r\n" +
      Day("210615", "2", "w", {{"Pkw_R1", "100"}, {"PLZ_R1", "100"}, {"KFZ_R1", "100"}});
  std::string reversed;
  std::size_t pos = 0;
  while (pos < normal.size()) {
    std::size_t nl = normal.find('\n', pos);
    auto f = Split(normal.substr(pos, nl - pos));
    pos = nl + 1;
    std::string line;
    for (std::size_t i = f.size(); i-- > 0;) line += f[i] + (i ? ";" : "");
    reversed += line + "\n";
  }
  auto a = ParseBastCsv(normal, "a.csv");
  auto b = ParseBastCsv(reversed, "b.csv");
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  ASSERT_TRUE(b.ok()) << b.status().ToString();
  auto pa = SelectProfile(*a, Spec(), nullptr);
  auto pb = SelectProfile(*b, Spec(), nullptr);
  ASSERT_TRUE(pa.ok() && pb.ok());
  EXPECT_EQ(pa->flow_vph, pb->flow_vph);
  EXPECT_DOUBLE_EQ(pa->flow_vph[5][0], 100);
}

TEST(BastTest, ErrorPaths) {
  const std::string header = RealHeader();
  // Wrong separator.
  std::string commas = header;
  for (auto& c : commas)
    if (c == ';') c = ',';
  auto r = ParseBastCsv(commas + "\n", "x.csv");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidInput);
  EXPECT_NE(r.status().message().find("x.csv:1: expected a ';'-separated"), std::string::npos)
      << r.status().message();
  EXPECT_NE(r.status().message().find("','"), std::string::npos);
  // Missing column.
  std::string no_lzg = header;
  no_lzg.replace(no_lzg.find("Lzg_R1;"), 7, "Xyz_R1;");
  r = ParseBastCsv(no_lzg + "\n", "x.csv");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("missing column(s) Lzg_R1"), std::string::npos)
      << r.status().message();
  // Short row.
  std::string line = Line({});
  r = ParseBastCsv(header + "\n" + line.substr(0, line.size() / 2) + "\n", "x.csv");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("x.csv:2: expected 57 ';'-separated fields, got"),
            std::string::npos)
      << r.status().message();
  // Non-numeric count on line 3.
  r = ParseBastCsv(header + "\r\n" + Line({}) + "\r\n" + Line({{"Lzg_R1", "x1"}}) + "\r\n",
                   "dir/zst.csv");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message(),
            "zst.csv:3: column Lzg_R1: expected an integer count, got \"x1\"");
  // Negative count, bad hour, bad weekday, bad date, bad day type, empty file.
  EXPECT_FALSE(ParseBastCsv(header + "\n" + Line({{"Pkw_R2", "-3"}}) + "\n", "x.csv").ok());
  EXPECT_FALSE(ParseBastCsv(header + "\n" + Line({{"Stunde", "25"}}) + "\n", "x.csv").ok());
  EXPECT_FALSE(ParseBastCsv(header + "\n" + Line({{"Wotag", "8"}}) + "\n", "x.csv").ok());
  EXPECT_FALSE(ParseBastCsv(header + "\n" + Line({{"Datum", "211315"}}) + "\n", "x.csv").ok());
  EXPECT_FALSE(ParseBastCsv(header + "\n" + Line({{"Fahrtzw", "q"}}) + "\n", "x.csv").ok());
  EXPECT_FALSE(ParseBastCsv("", "x.csv").ok());
  EXPECT_FALSE(ParseBastCsv(header + "\n", "x.csv").ok());
  // Missing file.
  auto missing = LoadBast("/nonexistent/zst.csv", Env::Default());
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), StatusCode::kNotFound);
}

TEST(BastTest, Latin1Bytes) {
  const std::string header = RealHeader();
  // A Latin-1 byte in an unused column parses; in a count it is quoted as UTF-8.
  auto ok = ParseBastCsv(header + "\n" + Line({{"Land", "\xC4"}}) + "\n", "x.csv");
  EXPECT_TRUE(ok.ok()) << ok.status().ToString();
  auto bad = ParseBastCsv(header + "\n" + Line({{"Pkw_R1", "1\xE9"}}) + "\n", "x.csv");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("got \"1\xC3\xA9\""), std::string::npos)
      << bad.status().message();
}

TEST(BastTest, AggregateIdentities) {
  const std::string header = RealHeader();
  auto good = ParseBastCsv(header + "\n" +
                               Line({{"Pkw_R1", "10"},
                                     {"Mot_R1", "1"},
                                     {"PLZ_R1", "11"},
                                     {"Lzg_R1", "5"},
                                     {"Lkw_R1", "5"},
                                     {"PmA_R1", "2"},
                                     {"Son_R1", "1"},
                                     {"KFZ_R1", "19"}}) +
                               "\n",
                           "x.csv");
  ASSERT_TRUE(good.ok());
  EXPECT_EQ(good->identity_failures, 0);
  auto bad =
      ParseBastCsv(header + "\n" + Line({{"Pkw_R1", "10"}, {"PLZ_R1", "10"}, {"KFZ_R1", "11"}}) +
                       "\n" + Line({{"Bus_R2", "3"}}) + "\n",
                   "x.csv");
  ASSERT_TRUE(bad.ok());
  EXPECT_EQ(bad->identity_failures, 2);
}

TEST(BastTest, FlagPolicies) {
  // Day 1: 100 cars every hour; day 2: 200 cars every hour except hour 03, which is the
  // clock-change hour (zero counts, flag 'z'); hour 05 of day 2 is 's' (estimated, real data).
  std::string text = RealHeader() + "\r\n" + Day("210615", "2", "w", {{"Pkw_R1", "100"}});
  for (int h = 1; h <= 24; ++h) {
    std::map<std::string, std::string> v = {{"Datum", "210616"},
                                            {"Wotag", "3"},
                                            {"Fahrtzw", "u"},
                                            {"Stunde", std::to_string(h)},
                                            {"Pkw_R1", "200"}};
    if (h == 3) {
      v["Pkw_R1"] = "0";
      for (const char* c : {"Pkw", "Lfw", "PmA", "Mot", "Bus", "LoA", "Lzg", "Son"})
        v[std::string("K_") + c + "_R1"] = "z";
    }
    if (h == 5) v["K_Pkw_R1"] = "s";
    if (h == 6) v["K_Lzg_R1"] = "u";
    text += Line(v) + "\r\n";
  }
  auto table = ParseBastCsv(text, "f.csv");
  ASSERT_TRUE(table.ok()) << table.status().ToString();

  auto spec = Spec();
  DemandAnomalies an;
  auto use = SelectProfile(*table, spec, &an);
  ASSERT_TRUE(use.ok());
  EXPECT_EQ(use->days_used, 2);
  EXPECT_DOUBLE_EQ(use->flow_vph[2][0], 50);   // (100 + 0) / 2
  EXPECT_DOUBLE_EQ(use->flow_vph[4][0], 150);  // 's' used
  EXPECT_DOUBLE_EQ(use->flow_vph[5][0], 150);  // 'u' used
  EXPECT_EQ(an.flagged_values, 8);
  EXPECT_EQ(an.clock_change_hours, 1);
  EXPECT_EQ(an.skipped_hours, 0);

  spec.flagged = FlaggedPolicy::kSkip;
  auto skip = SelectProfile(*table, spec, &an);
  ASSERT_TRUE(skip.ok());
  EXPECT_DOUBLE_EQ(skip->flow_vph[2][0], 100);  // only day 1 for that hour
  EXPECT_DOUBLE_EQ(skip->flow_vph[3][0], 150);
  EXPECT_EQ(an.skipped_hours, 1);

  spec.flagged = FlaggedPolicy::kFail;
  auto fail = SelectProfile(*table, spec, &an);
  ASSERT_FALSE(fail.ok());
  EXPECT_NE(fail.status().message().find("f.csv:28: column K_Pkw_R1: flagged value 'z'"),
            std::string::npos)
      << fail.status().message();

  // Skipping every instance of an hour leaves it empty: an error, not a zero.
  auto only2 = Spec(DayGroup::kDate);
  only2.date = "2021-06-16";
  only2.flagged = FlaggedPolicy::kSkip;
  auto empty_hour = SelectProfile(*table, only2, nullptr);
  ASSERT_FALSE(empty_hour.ok());
  EXPECT_NE(empty_hour.status().message().find("hour 03"), std::string::npos)
      << empty_hour.status().message();
}

TEST(BastTest, ClassMappingAndSonShare) {
  const std::string text = RealHeader() + "\n" +
                           Day("210615", "2", "w",
                               {{"Pkw_R1", "50"},
                                {"Lfw_R1", "5"},
                                {"PmA_R1", "5"},
                                {"LoA_R1", "20"},
                                {"Bus_R1", "10"},
                                {"Lzg_R1", "10"},
                                {"Sat_R1", "8"},
                                {"Son_R1", "10"},
                                {"Mot_R1", "4"}});
  auto table = ParseBastCsv(text, "m.csv");
  ASSERT_TRUE(table.ok());
  DemandAnomalies an;
  auto p = SelectProfile(*table, Spec(), &an);
  ASSERT_TRUE(p.ok());
  // Categories 1..3 before sharing: 60, 30, 10 → Son 10 adds 10 %.
  EXPECT_DOUBLE_EQ(p->flow_vph[0][Index(Category::k1)], 66);
  EXPECT_DOUBLE_EQ(p->flow_vph[0][Index(Category::k2)], 33);
  EXPECT_DOUBLE_EQ(p->flow_vph[0][Index(Category::k3)], 11);
  EXPECT_DOUBLE_EQ(p->flow_vph[0][Index(Category::k4a)], 0);
  EXPECT_DOUBLE_EQ(p->flow_vph[0][Index(Category::k4b)], 4);  // Mot; Sat not counted twice

  // A map without Mot: counted as unmapped, vehicles dropped; "none" drops silently.
  auto spec = Spec();
  spec.class_map = DefaultClassMap();
  spec.class_map.erase("Mot");
  spec.class_map["Son"] = "none";
  spec.scale = 2;
  p = SelectProfile(*table, spec, &an);
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(an.unmapped_classes, 1);
  EXPECT_DOUBLE_EQ(an.dropped_vehicles, 24 * (4 + 10));
  EXPECT_DOUBLE_EQ(p->flow_vph[0][Index(Category::k1)], 120);
  EXPECT_DOUBLE_EQ(p->flow_vph[0][Index(Category::k4b)], 0);

  spec.class_map["Xyz"] = "1";
  EXPECT_FALSE(SelectProfile(*table, spec, &an).ok());
  spec.class_map.erase("Xyz");
  spec.class_map["Pkw"] = "5";
  auto bad = SelectProfile(*table, spec, &an);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("demand.class_map.Pkw"), std::string::npos);
  spec.class_map["Pkw"] = "1";
  spec.direction = "R3";
  EXPECT_FALSE(SelectProfile(*table, spec, &an).ok());
}

TEST(BastTest, HourlyFlowsWrap) {
  DailyProfile p;
  for (int h = 0; h < 24; ++h) p.flow_vph[h][0] = h;
  const auto f = HourlyFlows(p, 6, 25);
  ASSERT_EQ(f.size(), 25u);
  EXPECT_EQ(f[0][0], 6);
  EXPECT_EQ(f[17][0], 23);
  EXPECT_EQ(f[18][0], 0);
  EXPECT_EQ(f[24][0], 6);
  EXPECT_EQ(HourlyFlows(p, 23, 2).size(), 2u);
  EXPECT_EQ(HourlyFlows(p, 23, 1.5).back()[0], 0);
  EXPECT_TRUE(HourlyFlows(p, 0, 0).empty());
}

control::TargetSpec Periods() {
  control::TargetSpec t;
  t.periods = {
      {"day", 7, std::nullopt}, {"evening", 19, std::nullopt}, {"night", 23, std::nullopt}};
  return t;
}

TEST(BastTest, PeriodOfHour) {
  const auto t = Periods();
  EXPECT_EQ(PeriodOfHour(t, 0), 2);
  EXPECT_EQ(PeriodOfHour(t, 6), 2);
  EXPECT_EQ(PeriodOfHour(t, 7), 0);
  EXPECT_EQ(PeriodOfHour(t, 18), 0);
  EXPECT_EQ(PeriodOfHour(t, 19), 1);
  EXPECT_EQ(PeriodOfHour(t, 22), 1);
  EXPECT_EQ(PeriodOfHour(t, 23), 2);
}

TEST(BastTest, CalibrationIsExact) {
  auto table = LoadBast(std::string(embedded::kBastDefaultName), Env::Default());
  ASSERT_TRUE(table.ok());
  auto profile = SelectProfile(*table, Spec(), nullptr);
  ASSERT_TRUE(profile.ok());
  auto model = acoustics::EmissionModel::Create(acoustics::CoefficientSet::k2015, {});
  ASSERT_TRUE(model.ok()) << model.status().ToString();
  const control::StageSpec s0{100, 80};
  const std::array<traffic::LimitGroup, acoustics::kCategories> groups = {
      traffic::LimitGroup::kPassenger, traffic::LimitGroup::kHgv, traffic::LimitGroup::kHgv,
      traffic::LimitGroup::kPassenger, traffic::LimitGroup::kPassenger};
  const std::map<std::string, double> targets = {
      {"day", 89.54}, {"evening", 88.10}, {"night", 80.01}};
  const auto periods = Periods();
  auto cal = CalibrateProfile(*profile, periods, targets, *model, s0, groups);
  ASSERT_TRUE(cal.ok()) << cal.status().ToString();
  std::array<double, 3> sum{};
  std::array<int, 3> n{};
  for (int h = 0; h < 24; ++h) {
    const int p = PeriodOfHour(periods, h);
    sum[p] += HourIndicatorDba(cal->flow_vph[h], *model, s0, groups);
    ++n[p];
    // Every category of the hour scaled by the same factor: shares unchanged.
    const double s = Total(cal->flow_vph[h]) / Total(profile->flow_vph[h]);
    for (int k = 0; k < acoustics::kCategories; ++k) {
      EXPECT_NEAR(cal->flow_vph[h][k], profile->flow_vph[h][k] * s,
                  1e-9 * (1 + cal->flow_vph[h][k]));
    }
  }
  EXPECT_EQ(n[0], 12);
  EXPECT_EQ(n[1], 4);
  EXPECT_EQ(n[2], 8);
  EXPECT_THAT(sum[0] / n[0], test::DbNear(89.54, 1e-9));
  EXPECT_THAT(sum[1] / n[1], test::DbNear(88.10, 1e-9));
  EXPECT_THAT(sum[2] / n[2], test::DbNear(80.01, 1e-9));

  // Only the night: other hours unchanged.
  auto night = CalibrateProfile(*profile, periods, {{"night", 75.0}}, *model, s0, groups);
  ASSERT_TRUE(night.ok());
  EXPECT_EQ(night->flow_vph[12], profile->flow_vph[12]);
  EXPECT_NE(night->flow_vph[2], profile->flow_vph[2]);

  // Unknown period; a period with an empty hour.
  auto bad = CalibrateProfile(*profile, periods, {{"noon", 80.0}}, *model, s0, groups);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("demand.calibrate_to_dba.noon"), std::string::npos);
  DailyProfile empty = *profile;
  empty.flow_vph[3] = {};
  EXPECT_FALSE(CalibrateProfile(empty, periods, {{"night", 80.0}}, *model, s0, groups).ok());
}

TEST(BastTest, CalibrationWithFakeIndicator) {
  DailyProfile p;
  for (int h = 0; h < 24; ++h) p.flow_vph[h] = {100.0 + 10 * h, 5, 20, 0, 1};
  const auto indicator = [](const std::array<double, acoustics::kCategories>& q) {
    return 10 * std::log10(q[0] + 3 * q[1] + 10 * q[2] + 2 * q[4]) + 40;
  };
  auto cal = CalibrateProfileWith(p, Periods(), {{"day", 70.0}}, indicator);
  ASSERT_TRUE(cal.ok());
  double mean = 0;
  for (int h = 7; h < 19; ++h) mean += indicator(cal->flow_vph[h]) / 12;
  EXPECT_THAT(mean, test::DbNear(70.0, 1e-9));
}

}  // namespace
}  // namespace noisevsl::demand
