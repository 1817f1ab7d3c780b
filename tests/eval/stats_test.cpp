// Tests for eval/src/stats.cpp
//
// Expected values are numpy 1.24 results (np.median, np.percentile with its
// default method="linear", np.max), written next to each check. The
// interpolation is a handful of floating operations on values of order 1-10,
// so 1e-12 is far above the rounding and far below any wrong answer.
#include "gauntlet/eval/stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace gauntlet::eval {
namespace {

constexpr double kTol = 1e-12;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(StatsTest, EvenCount) {
  const std::vector<double> v = {3, 1, 4, 1, 5, 9, 2, 6};
  EXPECT_NEAR(Median(v), 3.5, kTol);            // np.median -> 3.5
  EXPECT_NEAR(Percentile(v, 90.0), 6.9, kTol);  // np.percentile(v, 90) -> 6.9
  EXPECT_EQ(Max(v), 9.0);                       // np.max -> 9
}

TEST(StatsTest, OddCount) {
  const std::vector<double> v = {2, 7, 1};
  EXPECT_NEAR(Median(v), 2.0, kTol);            // np.median -> 2.0
  EXPECT_NEAR(Percentile(v, 90.0), 6.0, kTol);  // h = 1.8: 2 + 0.8 (7 − 2) -> 6.0
}

TEST(StatsTest, FiveSeeds) {
  const std::vector<double> v = {0.31, 0.734, 0.42, 0.5, 0.61};
  EXPECT_NEAR(Median(v), 0.5, kTol);               // np.median -> 0.5
  EXPECT_NEAR(Percentile(v, 90.0), 0.6844, kTol);  // np.percentile(v, 90) -> 0.6844
  const SeedSummary s = Summarize(v);
  EXPECT_NEAR(s.median, 0.5, kTol);
  EXPECT_NEAR(s.p90, 0.6844, kTol);
  EXPECT_EQ(s.max, 0.734);
}

TEST(StatsTest, EndsAndSingleValue) {
  const std::vector<double> v = {1.0, 2.0};
  EXPECT_EQ(Percentile(v, 0.0), 1.0);
  EXPECT_EQ(Percentile(v, 100.0), 2.0);
  EXPECT_NEAR(Percentile(v, 90.0), 1.9, kTol);  // np.percentile([1, 2], 90) -> 1.9
  EXPECT_EQ(Median({4.0}), 4.0);
  EXPECT_EQ(Percentile({4.0}, 90.0), 4.0);
}

TEST(StatsTest, EqualInfinitiesStayInfinite) {
  // +inf is an engine delay's "never": two seeds that never switch have a
  // median of +inf. (The interpolation x + f (y − x) alone gives inf − inf
  // = NaN there, and so does numpy.)
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(Median({inf, inf}), inf);
  EXPECT_EQ(Percentile({1.0, inf, inf}, 90.0), inf);
  EXPECT_EQ(Median({2.0, inf}), inf);  // 2 + 0.5 (inf − 2)
  EXPECT_EQ(Median({-inf, -inf, 1.0}), -inf);
}

TEST(StatsTest, NaNOrNothingGivesNaN) {
  // Unlike np.nanmedian, one seed whose metric could not be computed makes
  // the statistic NaN (np.median and np.percentile propagate NaN the same way).
  const std::vector<double> v = {1.0, kNaN, 3.0};
  EXPECT_TRUE(std::isnan(Median(v)));
  EXPECT_TRUE(std::isnan(Percentile(v, 90.0)));
  EXPECT_TRUE(std::isnan(Max(v)));
  EXPECT_TRUE(std::isnan(Median({})));
  EXPECT_TRUE(std::isnan(Max({})));
}

TEST(StatsTest, ReduceFollowsTheStat) {
  const std::vector<double> v = {3, 1, 4, 1, 5, 9, 2, 6};
  EXPECT_NEAR(Reduce(Stat::kMedian, v), 3.5, kTol);
  EXPECT_NEAR(Reduce(Stat::kP90, v), 6.9, kTol);
  EXPECT_EQ(Reduce(Stat::kMax, v), 9.0);
  EXPECT_THROW(Reduce(Stat::kPassRate, v), std::invalid_argument);
  EXPECT_THROW(Percentile(v, 101.0), std::invalid_argument);
}

}  // namespace
}  // namespace gauntlet::eval
