// Tests of the sliding-window traffic-state estimator and aggregate conversion.
#include "noisevsl/traffic/estimator.h"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <limits>

namespace noisevsl::traffic {
namespace {

using acoustics::Category;
using acoustics::Index;

WindowEstimator Make(double window_s) {
  auto r = WindowEstimator::Create(window_s);
  EXPECT_TRUE(r.ok()) << r.status().ToString();
  return std::move(r).value();
}

TEST(WindowEstimator, CreateRejectsBadWindows) {
  EXPECT_FALSE(WindowEstimator::Create(0).ok());
  EXPECT_FALSE(WindowEstimator::Create(-5).ok());
  EXPECT_FALSE(WindowEstimator::Create(std::numeric_limits<double>::quiet_NaN()).ok());
  auto r = WindowEstimator::Create(std::numeric_limits<double>::infinity());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("control.window_s"), std::string::npos);
  EXPECT_TRUE(WindowEstimator::Create(60).ok());
}

TEST(WindowEstimator, EmptyWindowHasZeroFlowAndZeroSpeed) {
  auto e = Make(60);
  TrafficState s = e.Estimate(100);
  EXPECT_EQ(s.total_count, 0);
  EXPECT_DOUBLE_EQ(s.time_s, 100);
  EXPECT_DOUBLE_EQ(s.window_s, 60);
  for (const auto& c : s.categories) {
    EXPECT_EQ(c.count, 0);
    EXPECT_EQ(c.flow_vph, 0);
    EXPECT_EQ(c.mean_speed_kmh, 0);
  }
}

TEST(WindowEstimator, WindowEdgesAreOpenBelowClosedAbove) {
  auto e = Make(60);
  e.Add({40.0, Category::k1, 100});  // exactly now - window for now = 100: out
  e.Add({40.5, Category::k1, 90});   // in
  e.Add({100.0, Category::k1, 80});  // exactly now: in
  e.Add({100.5, Category::k1, 70});  // after now: not yet counted
  TrafficState s = e.Estimate(100);
  EXPECT_EQ(s.categories[0].count, 2);
  EXPECT_DOUBLE_EQ(s.categories[0].mean_speed_kmh, 85);
  // The later passage is counted once now passes it; the 40.5 one drops at now = 100.5.
  s = e.Estimate(100.5);
  EXPECT_EQ(s.categories[0].count, 2);
  EXPECT_DOUBLE_EQ(s.categories[0].mean_speed_kmh, 75);
  s = e.Estimate(200);
  EXPECT_EQ(s.total_count, 0);
  EXPECT_EQ(e.buffered(), 0u);
}

TEST(WindowEstimator, FlowArithmeticPerCategory) {
  auto e = Make(60);
  // 30 cars, 6 HGVs (cat 3), 1 motorbike (4b) within one minute.
  for (int i = 0; i < 30; ++i) e.Add({i * 2.0, Category::k1, 100.0 + (i % 3)});
  for (int i = 0; i < 6; ++i) e.Add({59.0 + i * 0.1, Category::k3, 80});
  e.Add({59.9, Category::k4b, 110});
  TrafficState s = e.Estimate(59.95);
  EXPECT_EQ(s.categories[Index(Category::k1)].count, 30);
  EXPECT_DOUBLE_EQ(s.categories[Index(Category::k1)].flow_vph, 1800);
  EXPECT_DOUBLE_EQ(s.categories[Index(Category::k1)].mean_speed_kmh, 101);
  EXPECT_DOUBLE_EQ(s.categories[Index(Category::k3)].flow_vph, 360);
  EXPECT_DOUBLE_EQ(s.categories[Index(Category::k4b)].flow_vph, 60);
  EXPECT_DOUBLE_EQ(s.categories[Index(Category::k2)].flow_vph, 0);
  EXPECT_EQ(s.total_count, 37);
}

TEST(WindowEstimator, NonMinuteWindowScalesFlow) {
  auto e = Make(90);
  for (int i = 0; i < 3; ++i) e.Add({10.0 * i, Category::k2, 85});
  TrafficState s = e.Estimate(50);
  EXPECT_DOUBLE_EQ(s.categories[Index(Category::k2)].flow_vph, 3 * 3600.0 / 90);
}

TEST(WindowEstimator, AnomaliesAreCountedNotSilentlyUsed) {
  auto e = Make(60);
  e.Add({10, Category::k1, -1});
  e.Add({std::numeric_limits<double>::quiet_NaN(), Category::k1, 50});
  e.Add({10, Category::k1, std::numeric_limits<double>::infinity()});
  EXPECT_EQ(e.invalid_count(), 3);
  e.Add({20, Category::k1, 100});
  e.Add({15, Category::k1, 100});  // out of order: kept at t = 20
  EXPECT_EQ(e.out_of_order_count(), 1);
  EXPECT_EQ(e.Estimate(21).categories[0].count, 2);
  EXPECT_EQ(e.Estimate(79.5).categories[0].count, 2);  // both at 20: still in
  EXPECT_EQ(e.Estimate(80).categories[0].count, 0);    // both at 20: now out
}

TEST(WindowEstimator, RingGrowsAndKeepsOrder) {
  auto e = Make(1000);
  for (int i = 0; i < 500; ++i) e.Add({i * 1.0, Category::k1, static_cast<double>(i % 50)});
  EXPECT_EQ(e.Estimate(499).categories[0].count, 500);
  EXPECT_EQ(e.Estimate(1100).categories[0].count, 399);  // (100, 1100]
  for (int i = 500; i < 1500; ++i) e.Add({i * 1.0, Category::k1, 10});
  EXPECT_EQ(e.Estimate(1499).categories[0].count, 1000);
}

// Property: the estimate equals a brute-force count over all passages.
RC_GTEST_PROP(WindowEstimatorProp, MatchesBruteForce, ()) {
  const double window = *rc::gen::inRange(1, 200);
  auto e = Make(window);
  const auto gaps = *rc::gen::container<std::vector<int>>(rc::gen::inRange(0, 20));
  const auto cats = *rc::gen::container<std::vector<int>>(gaps.size(), rc::gen::inRange(0, 5));
  std::vector<Observation> all;
  double t = 0, now = 0;
  for (std::size_t i = 0; i < gaps.size(); ++i) {
    t += gaps[i] * 0.5;
    Observation o{t, static_cast<Category>(cats[i]), 50.0 + cats[i]};
    e.Add(o);
    all.push_back(o);
    if (i % 7 == 0) {
      now = t + *rc::gen::inRange(0, 10) * 0.5;
      TrafficState s = e.Estimate(now);
      std::array<int, 5> want{};
      for (const auto& a : all) {
        if (a.time_s > now - window && a.time_s <= now) ++want[Index(a.category)];
      }
      for (int m = 0; m < 5; ++m) {
        RC_ASSERT(s.categories[m].count == want[m]);
        RC_ASSERT(s.categories[m].flow_vph == want[m] * 3600.0 / window);
      }
    }
  }
}

TEST(Aggregate, StateFromAggregate) {
  Aggregate a;
  a.start_s = 600;
  a.length_s = 30;
  a.count = {20, 1, 2, 0, 3};
  a.mean_speed_kmh = {98, 83, 79, 55, 105};
  ASSERT_TRUE(ValidateAggregate(a).ok());
  TrafficState s = StateFromAggregate(a);
  EXPECT_DOUBLE_EQ(s.time_s, 630);
  EXPECT_DOUBLE_EQ(s.window_s, 30);
  EXPECT_DOUBLE_EQ(s.categories[0].flow_vph, 2400);
  EXPECT_DOUBLE_EQ(s.categories[1].flow_vph, 120);
  EXPECT_DOUBLE_EQ(s.categories[2].flow_vph, 240);
  EXPECT_DOUBLE_EQ(s.categories[3].flow_vph, 0);
  EXPECT_DOUBLE_EQ(s.categories[3].mean_speed_kmh, 0);  // no vehicle: speed not carried
  EXPECT_DOUBLE_EQ(s.categories[4].mean_speed_kmh, 105);
  EXPECT_EQ(s.total_count, 26);
}

TEST(Aggregate, ValidationNamesTheField) {
  Aggregate a;
  a.length_s = 0;
  Status st = ValidateAggregate(a);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("length_s"), std::string::npos);
  a.length_s = 60;
  a.count[4] = -1;
  st = ValidateAggregate(a);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("count[4b]"), std::string::npos);
  a.count[4] = 0;
  a.count[2] = 4;
  a.mean_speed_kmh[2] = std::numeric_limits<double>::quiet_NaN();
  st = ValidateAggregate(a);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("mean_speed_kmh[3]"), std::string::npos);
  a.count[2] = 0;  // a NaN speed with no vehicle is irrelevant
  EXPECT_TRUE(ValidateAggregate(a).ok());
}

}  // namespace
}  // namespace noisevsl::traffic
