#include "eval/association.hpp"
#include "tests/support/test_support.hpp"

namespace vti::eval {

static TrajectoryData stamps(const std::vector<double>& t) {
  TrajectoryData d;
  d.format = "memory";
  for (double s : t) {
    d.t_s.push_back(s);
    d.t_ns.push_back(static_cast<int64_t>(s * 1e9));
    d.poses.push_back({});
  }
  return d;
}

TEST(EvalAssociation, NearestWithinMaxDiffNotOneToOne) {
  const auto gt = stamps({0.0, 0.1, 0.2, 0.3, 0.4, 0.5});
  const auto est = stamps({0.004, 0.006, 0.3091, 0.45});
  const Association a = associate(gt, est, {0.01, 0.0});
  // 0.004 -> 0.0; 0.006 -> 0.0 too (not one-to-one); 0.3091 -> 0.3; 0.45 is 0.05 away: dropped.
  ASSERT_EQ(a.size(), 3u);
  EXPECT_EQ(a.est_ids, (std::vector<size_t>{0, 1, 2}));
  EXPECT_EQ(a.gt_ids, (std::vector<size_t>{0, 0, 3}));
  EXPECT_EQ(a.max_pairs, 4u);
}

TEST(EvalAssociation, TiesTakeTheFirstIndexAndBoundaryIsInclusive) {
  std::vector<size_t> i1, i2;
  // 0.5 is equally far from 0.25 and 0.75 (exact binary fractions): argmin takes index 0.
  matching_time_indices({0.5}, {0.25, 0.75}, 0.3, 0.0, &i1, &i2);
  ASSERT_EQ(i2.size(), 1u);
  EXPECT_EQ(i2[0], 0u);
  // |dt| == max_diff is kept (evo: <=).
  matching_time_indices({1.0}, {1.25}, 0.25, 0.0, &i1, &i2);
  EXPECT_EQ(i2.size(), 1u);
  matching_time_indices({1.0}, {1.25}, 0.2499, 0.0, &i1, &i2);
  EXPECT_EQ(i2.size(), 0u);
  // Repeated stamps (public ground truth has them): the first of the equal ones, as argmin.
  matching_time_indices({1.0, 2.001}, {0.5, 1.0, 1.0, 2.0, 2.0}, 0.01, 0.0, &i1, &i2);
  EXPECT_EQ(i2, (std::vector<size_t>{1, 3}));
}

TEST(EvalAssociation, ShorterTrajectoryIsSearchedFrom) {
  // Ground truth shorter: each gt stamp picks its nearest estimate stamp.
  const auto gt = stamps({1.0, 2.0});
  const auto est = stamps({0.995, 0.999, 1.003, 1.998, 2.5});
  const Association a = associate(gt, est, {0.01, 0.0});
  EXPECT_EQ(a.gt_ids, (std::vector<size_t>{0, 1}));
  EXPECT_EQ(a.est_ids, (std::vector<size_t>{1, 3}));
  // Equal sizes: the estimate is the "short" side (evo: snd_longer is false).
  const auto g2 = stamps({1.0, 1.004});
  const auto e2 = stamps({1.003, 1.5});
  const Association b = associate(g2, e2, {0.01, 0.0});
  EXPECT_EQ(b.est_ids, (std::vector<size_t>{0}));
  EXPECT_EQ(b.gt_ids, (std::vector<size_t>{1}));
}

TEST(EvalAssociation, OffsetIsAddedToTheEstimate) {
  const auto gt = stamps({10.0, 10.1, 10.2, 10.3});
  const auto est = stamps({9.5, 9.6, 9.7});  // est clock 0.5 s behind
  EXPECT_EQ(associate(gt, est, {0.01, 0.0}).size(), 0u);
  const Association a = associate(gt, est, {0.01, 0.5});
  EXPECT_EQ(a.gt_ids, (std::vector<size_t>{0, 1, 2}));
  // Same when the estimate is the longer trajectory (the offset's sign flips inside, as in evo).
  const auto est_long = stamps({9.5, 9.6, 9.7, 9.8, 9.9});
  const Association b = associate(gt, est_long, {0.01, 0.5});
  EXPECT_EQ(b.est_ids, (std::vector<size_t>{0, 1, 2, 3}));
}

}  // namespace vti::eval
