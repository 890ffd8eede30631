// The plots' history: time order, span, columns per pixel, ranges.
#include "apscr/widgets/model/time_series.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace apscr::widgets::model {
namespace {

TEST(TimeSeries, KeepsTheSpanRefusesOutOfOrderAndNonFiniteSamples) {
  TimeSeries s(10.0);
  EXPECT_FALSE(s.last().has_value());
  for (int i = 0; i <= 200; ++i) EXPECT_TRUE(s.append(0.1 * i, i));
  // 0 .. 20 s appended, a 10 s span kept: from 10 s on (101 samples).
  EXPECT_EQ(s.size(), 101u);
  EXPECT_EQ(*s.last(), 200.0);
  EXPECT_FALSE(s.append(5.0, 1.0)) << "older than the last";
  EXPECT_FALSE(s.append(21.0, std::numeric_limits<double>::quiet_NaN()));
  EXPECT_EQ(s.size(), 101u);
  EXPECT_EQ(*s.at(15.05), 150.0);
  EXPECT_FALSE(s.at(9.0).has_value());
}

TEST(TimeSeries, ColumnsHoldEachPixelsMinimumAndMaximumSoSpikesAreNeverLost) {
  TimeSeries s;
  for (int i = 0; i < 100000; ++i) s.append(i * 0.001, i == 54321 ? 50.0 : std::sin(i * 0.0001));
  const auto cols = s.columns(0.0, 100.0, 200);
  ASSERT_EQ(cols.size(), 200u);
  for (const auto& c : cols) EXPECT_TRUE(c.has);
  // The one spike at 54.321 s falls in column 108 (0.5 s each) and only there.
  EXPECT_EQ(cols[108].max, 50.0);
  EXPECT_LE(cols[107].max, 1.0);
  EXPECT_LE(cols[109].max, 1.0);
  EXPECT_NEAR(cols[0].min, 0.0, 1e-12);
  // An empty window and columns without samples.
  EXPECT_FALSE(s.columns(200.0, 300.0, 10)[0].has);
  EXPECT_FALSE(s.columns(1.0, 1.0, 10)[0].has);
  const auto r = s.range(54.0, 55.0);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->second, 50.0);
  EXPECT_FALSE(s.range(500.0, 600.0).has_value());
}

TEST(TimeSeries, NiceRangesHaveRoomNeverCollapseAndIncludeTheSetpoint) {
  const auto flat = niceRange(2.0, 2.0, 0.5);
  EXPECT_LT(flat.first, 1.75);
  EXPECT_GT(flat.second, 2.25);
  const auto with = niceRange(3.9, 4.1, 0.1, 6.0);  // a setpoint above the values
  EXPECT_LT(with.first, 3.9);
  EXPECT_GT(with.second, 6.0);
}

}  // namespace
}  // namespace apscr::widgets::model
