#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <pugixml.hpp>
#include <sstream>
#include <string>

#include "noisevsl/common/embedded.h"
#include "noisevsl/demand/bast.h"
#include "noisevsl/demand/profile.h"
#include "noisevsl/sim/sumo_files.h"  // first: the header compiles alone
#include "testing/fixtures.h"

namespace noisevsl::sim {
namespace {

namespace fs = std::filesystem;
using acoustics::Category;

config::Scenario TestScenario() {
  config::Scenario s;
  s.evaluation.start_h = 6;
  s.evaluation.duration_h = 25;
  s.demand.day_group = demand::DayGroup::kTueThu;  // station 5651 alone (the A 4 study)
  auto cls = [](Category c, const char* vclass, double len, double vmax, double acc, double dec) {
    traffic::VehicleClassSpec v;
    v.category = c;
    v.vclass = vclass;
    v.length_m = len;
    v.max_speed_kmh = vmax;
    v.accel_scale = acc;
    v.decel_scale = dec;
    return v;
  };
  s.fleet.classes = {cls(Category::k1, "passenger", 4.5, 200, 1, 1),
                     cls(Category::k2, "truck", 7.1, 80, 0.5, 0.9),
                     cls(Category::k3, "trailer", 16.5, 80, 0.4, 0.9),
                     cls(Category::k4b, "motorcycle", 2.2, 180, 1.2, 1)};
  auto prof = [](const char* name, double p, double sf, double dev, double tau, double gap,
                 double acc, double dec, double sigma, double lsg, double lkr, double lco,
                 double las) {
    traffic::DriverProfile d;
    d.name = name;
    d.probability = p;
    d.speed_factor_mean = sf;
    d.speed_factor_dev = dev;
    d.tau_s = tau;
    d.min_gap_m = gap;
    d.accel_mps2 = acc;
    d.decel_mps2 = dec;
    d.sigma = sigma;
    d.lc_speed_gain = lsg;
    d.lc_keep_right = lkr;
    d.lc_cooperative = lco;
    d.lc_assertive = las;
    return d;
  };
  s.fleet.profiles = {
      prof("conservative", 0.3, 0.95, 0.05, 1.6, 3.0, 2.0, 4.0, 0.6, 0.5, 2, 1, 0.8),
      prof("normal", 0.5, 1.02, 0.07, 1.2, 2.5, 2.6, 4.5, 0.5, 1, 1, 0.8, 1),
      prof("aggressive", 0.2, 1.12, 0.07, 1.0, 1.5, 3.2, 5.0, 0.3, 2, 0.3, 0.3, 1.5)};
  s.layout = config::LayoutOf(s);
  return s;
}

std::vector<std::array<double, 5>> RealFlows(const config::Scenario& s) {
  auto table = demand::LoadBast(std::string(embedded::kBastDefaultName), Env::Default());
  EXPECT_TRUE(table.ok());
  auto profile = demand::SelectProfile(*table, s.demand, nullptr);
  EXPECT_TRUE(profile.ok());
  return demand::HourlyFlows(*profile, s.evaluation.start_h, s.evaluation.duration_h);
}

class SumoFilesTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ::setenv("SUMO_HOME", "/usr/share/sumo", 0);
    root_.emplace("sumo_files");
  }
  static void TearDownTestSuite() { root_.reset(); }
  // A folder name inside the suite's temporary folder (WriteSumoFiles creates it).
  static std::string Dir(const std::string& name) { return root_->File(name); }
  static inline std::optional<test::TempDir> root_;
};

TEST_F(SumoFilesTest, NetworkHasThreeEdges) {
  const auto s = TestScenario();
  auto files = WriteSumoFiles(s, RealFlows(s), Dir("net"), Env::Default());
  ASSERT_TRUE(files.ok()) << files.status().ToString();
  // The release named in netconvert's header comment is the one it reports itself.
  auto tool = SumoToolVersion("netconvert");
  ASSERT_TRUE(tool.ok()) << tool.status().ToString();
  EXPECT_EQ(files->netconvert_version, *tool);
  EXPECT_EQ(files->netconvert_version.rfind("1.", 0), 0u) << files->netconvert_version;
  for (const auto& f :
       {files->net_file, files->route_file, files->vtype_file, files->config_file}) {
    EXPECT_TRUE(fs::exists(f)) << f;
  }
  EXPECT_DOUBLE_EQ(files->e1_start_m, 1000);
  EXPECT_DOUBLE_EQ(files->e2_start_m, 2000);
  EXPECT_DOUBLE_EQ(files->e2_end_m, 3000);

  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_file(files->net_file.c_str()));
  std::map<std::string, pugi::xml_node> edges;
  for (auto e : doc.child("net").children("edge")) {
    if (std::string(e.attribute("function").as_string()) != "internal")
      edges[e.attribute("id").as_string()] = e;
  }
  ASSERT_EQ(edges.size(), 3u);
  double y_sum = 0;
  int lanes_seen = 0;
  const std::map<std::string, std::pair<double, double>> expect_x = {
      {"warmup", {0, 1000}}, {"E1", {1000, 2000}}, {"E2", {2000, 3000}}};
  for (const auto& [id, e] : edges) {
    ASSERT_TRUE(expect_x.count(id)) << id;
    int n = 0;
    for (auto lane : e.children("lane")) {
      ++n;
      EXPECT_NEAR(lane.attribute("length").as_double(), 1000.0, 1e-6) << id;
      EXPECT_NEAR(lane.attribute("speed").as_double(), 100 / 3.6, 0.01);
      EXPECT_NEAR(lane.attribute("width").as_double(), 3.5, 1e-9);
      double x0, y0, x1, y1;
      ASSERT_EQ(
          std::sscanf(lane.attribute("shape").as_string(), "%lf,%lf %lf,%lf", &x0, &y0, &x1, &y1),
          4);
      EXPECT_NEAR(x0, expect_x.at(id).first, 1e-6);
      EXPECT_NEAR(x1, expect_x.at(id).second, 1e-6);
      EXPECT_NEAR(y0, y1, 1e-9);
      y_sum += y0;
      ++lanes_seen;
    }
    EXPECT_EQ(n, 3) << id;
  }
  // The recorded centreline is the mean of the lane centre lines.
  EXPECT_NEAR(files->centreline_y_m, y_sum / lanes_seen, 1e-6);
  EXPECT_NEAR(files->centreline_y_m, -5.25, 1e-9);
}

TEST_F(SumoFilesTest, FlowsAndTypesMatchDemand) {
  const auto s = TestScenario();
  const auto flows = RealFlows(s);
  auto files = WriteSumoFiles(s, flows, Dir("flows"), Env::Default());
  ASSERT_TRUE(files.ok()) << files.status().ToString();

  pugi::xml_document vt;
  ASSERT_TRUE(vt.load_file(files->vtype_file.c_str()));
  int dists = 0;
  for (auto d : vt.child("additional").children("vTypeDistribution")) {
    ++dists;
    const auto cat = CategoryFromTypeId(d.attribute("id").as_string());
    ASSERT_TRUE(cat.has_value());
    double p = 0;
    for (auto t : d.children("vType")) {
      EXPECT_EQ(CategoryFromTypeId(t.attribute("id").as_string()), cat);
      EXPECT_STREQ(t.attribute("carFollowModel").as_string(), "Krauss");
      p += t.attribute("probability").as_double();
      if (*cat == Category::k3) {
        EXPECT_NEAR(t.attribute("maxSpeed").as_double(), 80 / 3.6, 1e-9);
      }
    }
    EXPECT_NEAR(p, 1.0, 1e-12);
  }
  EXPECT_EQ(dists, 4);
  const auto normal = vt.child("additional")
                          .find_child_by_attribute("vTypeDistribution", "id", "c2")
                          .find_child_by_attribute("vType", "id", "c2_normal");
  ASSERT_TRUE(normal);
  EXPECT_STREQ(normal.attribute("speedFactor").as_string(), "normc(1.02,0.07,0.2,2)");
  EXPECT_NEAR(normal.attribute("accel").as_double(), 2.6 * 0.5, 1e-12);

  pugi::xml_document rou;
  ASSERT_TRUE(rou.load_file(files->route_file.c_str()));
  std::array<double, 5> demand{}, written{};
  for (const auto& q : flows)
    for (int k = 0; k < 5; ++k) demand[k] += q[k];
  double last_begin = -1;
  for (auto f : rou.child("routes").children("flow")) {
    const auto cat = CategoryFromTypeId(f.attribute("type").as_string());
    ASSERT_TRUE(cat.has_value());
    written[acoustics::Index(*cat)] += f.attribute("number").as_int();
    EXPECT_GE(f.attribute("begin").as_double(), last_begin);  // sorted by departure
    last_begin = f.attribute("begin").as_double();
    EXPECT_LE(f.attribute("end").as_double(), 25 * 3600.0);
  }
  for (int k = 0; k < 5; ++k) {
    EXPECT_NEAR(written[k], demand[k], 0.5) << k;
    EXPECT_EQ(written[k], files->vehicles_per_category[k]);
  }
  // R1 Tue–Thu carries about 36,700 vehicles a day; 25 h are a day plus 06–07 h again.
  EXPECT_GT(written[0] + written[1] + written[2] + written[3] + written[4], 36000);
}

// demand.arrivals = "poisson": every regular flow becomes flows with a per-second insertion
// probability of at most 0.1 whose expected count is the regular flow's number.
TEST_F(SumoFilesTest, PoissonArrivalsKeepTheExpectedCounts) {
  auto s = TestScenario();
  const auto flows = RealFlows(s);
  auto regular = WriteSumoFiles(s, flows, Dir("regular"), Env::Default());
  s.demand.arrivals = demand::Arrivals::kPoisson;
  auto poisson = WriteSumoFiles(s, flows, Dir("poisson"), Env::Default());
  ASSERT_TRUE(regular.ok() && poisson.ok());
  pugi::xml_document a, b;
  ASSERT_TRUE(a.load_file(regular->route_file.c_str()));
  ASSERT_TRUE(b.load_file(poisson->route_file.c_str()));
  std::map<std::string, double> expected;  // regular flow id → the random flows' expectation
  for (auto f : b.child("routes").children("flow")) {
    EXPECT_FALSE(f.attribute("number"));
    EXPECT_FALSE(f.attribute("period"));
    const double p = f.attribute("probability").as_double(-1);
    EXPECT_GT(p, 0.0);
    EXPECT_LE(p, 0.1);
    const std::string id = f.attribute("id").as_string();
    const double seconds = f.attribute("end").as_double() - f.attribute("begin").as_double();
    expected[id.substr(0, id.rfind('_'))] += p * seconds;
  }
  int n = 0;
  for (auto f : a.child("routes").children("flow")) {
    const std::string id = f.attribute("id").as_string();
    ASSERT_EQ(expected.count(id), 1u) << id;
    EXPECT_NEAR(expected[id], f.attribute("number").as_double(), 1e-6) << id;
    ++n;
  }
  EXPECT_EQ(static_cast<std::size_t>(n), expected.size());
  EXPECT_GT(n, 50);
  EXPECT_EQ(poisson->vehicles_per_category, regular->vehicles_per_category);
}

TEST_F(SumoFilesTest, Deterministic) {
  const auto s = TestScenario();
  const auto flows = RealFlows(s);
  auto a = WriteSumoFiles(s, flows, Dir("a"), Env::Default());
  auto b = WriteSumoFiles(s, flows, Dir("b"), Env::Default());
  ASSERT_TRUE(a.ok() && b.ok());
  for (const char* name : {"corridor.net.xml", "demand.rou.xml", "vtypes.add.xml",
                           "corridor.sumocfg", "corridor.nod.xml", "corridor.edg.xml"}) {
    const std::string fa = test::ReadFile(a->dir + "/" + name);
    EXPECT_FALSE(fa.empty()) << name;
    EXPECT_EQ(fa, test::ReadFile(b->dir + "/" + name)) << name;
  }
  EXPECT_EQ(test::ReadFile(a->net_file).find("generated on"), std::string::npos);
}

TEST_F(SumoFilesTest, SumoRunsAndInsertsVehicles) {
  const auto s = TestScenario();
  const auto flows = RealFlows(s);
  auto files = WriteSumoFiles(s, flows, Dir("run"), Env::Default());
  ASSERT_TRUE(files.ok()) << files.status().ToString();
  const std::string stats = files->dir + "/stats.xml";
  const std::string cmd =
      "cd '" + files->dir +
      "' && SUMO_HOME=/usr/share/sumo sumo -c corridor.sumocfg --end 600 --no-step-log "
      "--statistic-output stats.xml > sumo.log 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << test::ReadFile(files->dir + "/sumo.log");
  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_file(stats.c_str())) << test::ReadFile(files->dir + "/sumo.log");
  const auto veh = doc.child("statistics").child("vehicles");
  const int inserted = veh.attribute("inserted").as_int();
  // 06:00–06:10 demand on R1 is about 2,000 veh/h: some 300 vehicles in 600 s.
  double expected = 0;
  for (double q : flows[0]) expected += q * 600 / 3600;
  EXPECT_GT(inserted, 0.8 * expected) << test::ReadFile(stats);
  EXPECT_LT(inserted, 1.2 * expected + 5) << test::ReadFile(stats);
  EXPECT_EQ(doc.child("statistics").child("teleports").attribute("total").as_int(), 0);
  EXPECT_EQ(test::ReadFile(files->dir + "/sumo.log").find("Error"), std::string::npos)
      << test::ReadFile(files->dir + "/sumo.log");
}

TEST_F(SumoFilesTest, Errors) {
  auto s = TestScenario();
  const auto flows = RealFlows(s);
  auto missing =
      WriteSumoFiles(s, flows, Dir("missing"), Env::Default(), "netconvert-does-not-exist");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), StatusCode::kExternal);
  EXPECT_NE(missing.status().message().find("netconvert-does-not-exist"), std::string::npos);

  auto bad = s;
  bad.corridor.lanes = 0;  // netconvert rejects a zero-lane edge: its message is passed on
  bad.layout = config::LayoutOf(bad);
  auto failed = WriteSumoFiles(bad, flows, Dir("fail"), Env::Default());
  ASSERT_FALSE(failed.ok());
  EXPECT_EQ(failed.status().code(), StatusCode::kExternal);
  EXPECT_NE(failed.status().message().find("Error"), std::string::npos)
      << failed.status().message();

  auto no_moto = s;
  no_moto.fleet.classes.pop_back();
  auto r = WriteSumoFiles(no_moto, flows, Dir("moto"), Env::Default());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidInput);
  EXPECT_NE(r.status().message().find("category 4b"), std::string::npos) << r.status().message();
}

TEST(CategoryFromTypeIdTest, Parses) {
  EXPECT_EQ(CategoryFromTypeId("c1_normal"), Category::k1);
  EXPECT_EQ(CategoryFromTypeId("c3_aggressive"), Category::k3);
  EXPECT_EQ(CategoryFromTypeId("c4b_conservative"), Category::k4b);
  EXPECT_EQ(CategoryFromTypeId("c4a"), Category::k4a);
  EXPECT_EQ(CategoryFromTypeId("c2_normal@h03_c2.17"), Category::k2);
  EXPECT_FALSE(CategoryFromTypeId("DEFAULT_VEHTYPE").has_value());
  EXPECT_FALSE(CategoryFromTypeId("c5_normal").has_value());
  EXPECT_FALSE(CategoryFromTypeId("c").has_value());
  EXPECT_FALSE(CategoryFromTypeId("").has_value());
  EXPECT_EQ(TypeId(Category::k4b, "normal"), "c4b_normal");
  EXPECT_EQ(DistributionId(Category::k1), "c1");
}

}  // namespace
}  // namespace noisevsl::sim
