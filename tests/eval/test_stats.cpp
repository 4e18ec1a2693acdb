#include <cmath>
#include <numeric>

#include "core/common/error.hpp"
#include "eval/stats.hpp"
#include "tests/support/test_support.hpp"

namespace vti::eval {

TEST(EvalStats, KnownValues) {
  const ErrorStats s = compute_stats({1.0, 2.0, 3.0, 4.0});
  EXPECT_EQ(s.count, 4u);
  EXPECT_DOUBLE_EQ(s.sse, 30.0);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(7.5));
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);  // even count: mean of the middle two, as np.median
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));  // population std (np.std, ddof 0)
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 4.0);
  EXPECT_DOUBLE_EQ(compute_stats({5.0, 1.0, 3.0}).median, 3.0);
}

TEST(EvalStats, EmptyIsAnError) { EXPECT_THROW(compute_stats({}), Error); }

TEST(EvalStats, PairwiseSumMatchesExactSumAndNumpyOrder) {
  std::vector<double> v(1000);
  for (size_t i = 0; i < v.size(); ++i) v[i] = 0.1 * static_cast<double>(i % 17) + 1e-3 * static_cast<double>(i);
  const long double exact = std::accumulate(v.begin(), v.end(), 0.0L);
  EXPECT_NEAR(pairwise_sum(v.data(), v.size()), static_cast<double>(exact), 1e-10);
  // Below 8 elements numpy adds left to right: (1e16 + 1) + -1e16 == 0 in doubles.
  const double tricky[3] = {1e16, 1.0, -1e16};
  EXPECT_EQ(pairwise_sum(tricky, 3), 0.0);
  // With 8 elements numpy sums lanes as a tree: ((a0+a1)+(a2+a3))+((a4+a5)+(a6+a7)).
  const double lanes[8] = {1e16, 1.0, 1.0, 1.0, -1e16, 1.0, 1.0, 1.0};
  const double tree = ((lanes[0] + lanes[1]) + (lanes[2] + lanes[3])) + ((lanes[4] + lanes[5]) + (lanes[6] + lanes[7]));
  EXPECT_EQ(pairwise_sum(lanes, 8), tree);
}

}  // namespace vti::eval
