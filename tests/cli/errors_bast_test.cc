// Broken BASt demand files through `noisevsl run` (docs/errors.md §2): the configuration's
// demand.bast_file names a small file written by the test (one real day of the shipped
// station 5651 file, then damaged). `run` reads the demand before starting any SUMO tool,
// so a bad file ends with exit 2 and one message naming file, line and column; PATH is
// emptied so that an accepted file stops at the missing netconvert (exit 4) instead of
// running a simulation: that exit proves the demand was accepted.
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "cli/errors_exec.h"

namespace noisevsl::errors_test {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out(1);
  for (char c : line) {
    if (c == ';') {
      out.emplace_back();
    } else if (c != '\r') {
      out.back() += c;
    }
  }
  return out;
}

std::string Join(const std::vector<std::string>& f, char sep = ';') {
  std::string s;
  for (std::size_t i = 0; i < f.size(); ++i) s += (i ? std::string(1, sep) : "") + f[i];
  return s;
}

// Header and the 24 rows of Tuesday 2021-06-15 of the shipped file, as fields.
struct BastDay {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  static BastDay Load() {
    BastDay d;
    std::istringstream in(
        test::ReadFile(std::string(NOISEVSL_SOURCE_DIR) + "/data/bast/zst5651_2021.csv"));
    std::string line;
    while (std::getline(in, line)) {
      auto f = Split(line);
      if (d.header.empty()) {
        d.header = f;
      } else if (f.size() > 5 && f[5] == "210615") {
        d.rows.push_back(f);
      }
    }
    return d;
  }
  std::size_t Col(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return i;
    }
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
  void Set(std::size_t row, const std::string& col, const std::string& v) {
    rows.at(row).at(Col(col)) = v;
  }
  void FlagAllClasses(std::size_t row, const std::string& flag) {
    for (const char* c : {"Pkw", "Lfw", "PmA", "Mot", "Bus", "LoA", "Lzg", "Son"})
      Set(row, std::string("K_") + c + "_R1", flag);
  }
  std::string Text() const {
    std::string s = Join(header) + "\r\n";
    for (const auto& r : rows) s += Join(r) + "\r\n";
    return s;
  }
};

class BastErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!HasSubcommand("run")) GTEST_SKIP() << "built without SUMO: noisevsl run is absent";
    dir_ = scratch_.emplace("errors_bast").path();
    day_ = BastDay::Load();
    ASSERT_EQ(day_.rows.size(), 24u);
  }
  // Writes b.csv and a configuration naming it (relative: resolved against the config's folder).
  Proc Run(const std::string& bast_text,
           const std::string& demand_keys = "day = \"2021-06-15\"\n") {
    test::WriteFile(dir_ / "b.csv", bast_text);
    test::WriteFile(dir_ / "b.toml", "[demand]\nbast_file = \"b.csv\"\n" + demand_keys);
    ExecOptions o;
    o.env = {"PATH=/nonexistent-noisevsl-path", "SUMO_HOME=/usr/share/sumo"};
    // A fresh folder per call: each damaged file is another configuration (hash), and a
    // folder of another configuration is refused (docs/errors.md, configuration guard).
    return Exec({"run", "--scenario", "S1", "--seed", "1", "--out", Out(++runs_).string(),
                 "--config", (dir_ / "b.toml").string(), "--quiet"},
                o);
  }
  fs::path Out(int n) const { return dir_ / ("out" + std::to_string(n)); }
  int runs_ = 0;
  // A file that is not BASt hourly data is refused when the configuration is loaded
  // (also by `config check`): a configuration error naming demand.bast_file, no --out.
  void ExpectRefusedAtLoad(const Proc& r, const std::string& message) {
    ExpectOneMessage(r, 2, "b.toml:2: demand.bast_file: not a BASt hourly file: " + message);
    EXPECT_FALSE(fs::exists(Out(runs_)));
    const Proc check = Exec({"config", "check", (dir_ / "b.toml").string()});
    ExpectOneMessage(check, 2, "b.toml:2: demand.bast_file: not a BASt hourly file: " + message);
  }
  // A failed run leaves run.json with "ok": false and no result CSV.
  void ExpectFailedRunFolder() {
    const fs::path run =
        dir_ / ("out" + std::to_string(runs_)) / "runs" / "S1_seed1";  // of the last Run()
    const std::string json = test::ReadFile(run / "run.json");
    EXPECT_THAT(json, HasSubstr("\"ok\": false"));
    for (const char* f : {"receiver_10s.csv", "control_60s.csv", "stability_e1.csv"})
      EXPECT_FALSE(fs::exists(run / f)) << f;
  }
  std::optional<test::TempDir> scratch_;
  fs::path dir_;
  BastDay day_;
};

TEST_F(BastErrors, ShippedDayIsAcceptedAndStopsOnlyAtMissingNetconvert) {
  const Proc r = Run(day_.Text());
  ExpectOneMessage(r, 4, "cannot run netconvert");
  EXPECT_THAT(r.err, HasSubstr("is SUMO installed and on PATH?"));
  ExpectFailedRunFolder();
}

TEST_F(BastErrors, WrongSeparator) {
  std::string text = day_.Text();
  for (char& c : text) c = c == ';' ? ',' : c;
  ExpectRefusedAtLoad(
      Run(text), "b.csv:1: expected a ';'-separated BASt header (found ',': wrong separator?)");
}

TEST_F(BastErrors, Utf16EncodingIsNotABastHeader) {
  const std::string latin1 = day_.Text();
  std::string utf16 = "\xFF\xFE";
  for (char c : latin1) {
    utf16 += c;
    utf16 += '\0';
  }
  ExpectRefusedAtLoad(Run(utf16), "b.csv:1: missing column(s) Datum, Wotag");
}

TEST_F(BastErrors, Latin1ByteInACountIsQuotedAsUtf8) {
  day_.Set(3, "Pkw_R1", "1\xE9");
  const Proc r = Run(day_.Text());
  ExpectOneMessage(r, 2, "b.csv:5: column Pkw_R1: expected an integer count, got \"1\xC3\xA9\"");
}

TEST_F(BastErrors, Utf8ByteOrderMarkIsTolerated) {
  const Proc r = Run("\xEF\xBB\xBF" + day_.Text());
  ExpectOneMessage(r, 4, "cannot run netconvert");  // demand accepted
}

TEST_F(BastErrors, MissingColumn) {
  day_.header[day_.Col("Lzg_R1")] = "Xyz_R1";
  ExpectRefusedAtLoad(Run(day_.Text()), "b.csv:1: missing column(s) Lzg_R1");
}

TEST_F(BastErrors, ShortRow) {
  day_.rows[3].resize(20);
  const Proc r = Run(day_.Text());
  ExpectOneMessage(r, 2, "b.csv:5: expected 57 ';'-separated fields, got 20");
}

TEST_F(BastErrors, NonNumericAndNegativeCounts) {
  day_.Set(9, "Lzg_R1", "x1");
  ExpectOneMessage(Run(day_.Text()), 2,
                   "b.csv:11: column Lzg_R1: expected an integer count, got \"x1\"");
  day_.Set(9, "Lzg_R1", "-4");
  ExpectOneMessage(Run(day_.Text()), 2, "b.csv:11: column Lzg_R1:");
}

TEST_F(BastErrors, EmptyFileAndHeaderOnly) {
  ExpectRefusedAtLoad(Run(""), "b.csv: empty file, expected a BASt header line");
  ExpectRefusedAtLoad(Run("\r\n\r\n"), "b.csv: empty file");
  const Proc r = Run(Join(day_.header) + "\r\n");  // a header, no data: refused by the run
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(Lines(r.err), 1) << r.err;
}

// The clock-change hour (flag z, all zeros): used and counted by default, an error naming
// line and flag column with demand.flagged = "fail".
TEST_F(BastErrors, ClockChangeHour) {
  day_.FlagAllClasses(2, "z");
  for (const char* c : {"Pkw_R1", "Lfw_R1", "Lzg_R1"}) day_.Set(2, c, "0");
  ExpectOneMessage(Run(day_.Text()), 4, "cannot run netconvert");  // "use": accepted
  ExpectOneMessage(Run(day_.Text(), "day = \"2021-06-15\"\nflagged = \"fail\"\n"), 2,
                   "b.csv:4: column K_Pkw_R1: flagged value 'z'");
  ExpectOneMessage(Run(day_.Text(), "day = \"2021-06-15\"\nflagged = \"skip\"\n"), 2, "hour 03");
}

// Every row flagged: "skip" leaves no data for any hour, an error naming demand.flagged.
TEST_F(BastErrors, AllFlaggedDay) {
  for (std::size_t i = 0; i < day_.rows.size(); ++i) day_.FlagAllClasses(i, "a");
  const Proc r = Run(day_.Text(), "day = \"all\"\nflagged = \"skip\"\n");
  ExpectOneMessage(r, 2, "demand.flagged");
  ExpectFailedRunFolder();
}

TEST_F(BastErrors, DaySelectionMatchingNothing) {
  ExpectOneMessage(Run(day_.Text(), "day = \"2021-06-20\"\n"), 2,
                   "demand.day: no day in b.csv matches date 2021-06-20");
  ExpectOneMessage(Run(day_.Text(), "day = \"saturday\"\n"), 2,
                   "demand.day: no day in b.csv matches Saturdays");
}

TEST_F(BastErrors, MissingFileIsAConfigurationError) {
  test::WriteFile(dir_ / "b.toml", "[demand]\nbast_file = \"gone.csv\"\n");
  const Proc r = Exec({"run", "--scenario", "S1", "--seed", "1", "--out", (dir_ / "out").string(),
                       "--config", (dir_ / "b.toml").string(), "--quiet"});
  ExpectOneMessage(r, 2, "b.toml:2: demand.bast_file: cannot read the demand file");
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

}  // namespace
}  // namespace noisevsl::errors_test
