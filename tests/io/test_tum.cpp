// TUM trajectories: exact nanosecond round trip, the real fr2_desk file, and bad rows.
#include <gtest/gtest.h>

#include "core/io/tum.hpp"
#include "tests/io/io_test_util.hpp"
#include "tests/support/test_support.hpp"

namespace vti::io {
namespace {

using test::expect_error;
using test::write_text_file;

TEST(Tum, RoundTripKeepsNanosecondsExactly) {
  Trajectory t;
  for (int i = 0; i < 50; ++i) {
    StampedPose p;
    p.t_ns = 1403715273262142976LL + i * 33333333LL + (i % 7);  // stamps a double cannot hold
    p.T_w_b = SE3::exp((Vec6() << 0.1 * i, -2.0, 3.5, 0.01 * i, 0.3, -0.7).finished());
    t.push_back(p);
  }
  const std::string f = test::temp_dir("tum_round_trip") + "/traj.tum";
  write_tum(f, t);
  const Trajectory r = read_tum(f);
  ASSERT_EQ(r.size(), t.size());
  for (size_t i = 0; i < t.size(); ++i) {
    EXPECT_EQ(r[i].t_ns, t[i].t_ns);
    EXPECT_LT((r[i].T_w_b.translation() - t[i].T_w_b.translation()).norm(), 2e-9);
    EXPECT_LT(so3::angle(r[i].T_w_b.rotation().transpose() * t[i].T_w_b.rotation()), 1e-8);
  }
}

TEST(Tum, ReadsTheRealFr2DeskGroundTruth) {
  VTI_REQUIRE_SHARED_DATA(f, "trajectories/tum_fr2_desk/fr2_desk_groundtruth.txt");
  // The file repeats one stamp (1311868229.5760, lines 10862-10863): strict reading refuses it,
  // the tolerant mode keeps the first row.
  expect_error([&] { read_tum(f); }, f, 10863, "timestamp");
  TumReadOptions tolerant;
  tolerant.drop_duplicate_stamps = true;
  const Trajectory t = read_tum(f, tolerant);
  EXPECT_EQ(t.size(), 20956u);  // MANIFEST: 20957 rows, one a repeated stamp
  EXPECT_DOUBLE_EQ(t[10858].T_w_b.translation().x(), 1.4054);
  VTI_REQUIRE_SHARED_DATA(e, "trajectories/tum_fr2_desk/fr2_desk_ORB.txt");
  const Trajectory orb = read_tum(e);
  EXPECT_EQ(orb.size(), 2893u);
  EXPECT_EQ(orb[0].t_ns, 1311868164363181000LL);
  EXPECT_LT(so3::angle(orb[0].T_w_b.rotation()), 1e-12);
}

TEST(TumBadInput, RowsAndStamps) {
  const std::string dir = test::temp_dir("tum_bad");
  expect_error([&] { read_tum(dir + "/none.txt"); }, dir + "/none.txt");
  const std::string cols = write_text_file(dir + "/cols.txt", "# t\n1.0 0 0 0 0 0 0 1\n2.0 0 0 0 0 0 1\n");
  expect_error([&] { read_tum(cols); }, cols, 3);
  const std::string nan = write_text_file(dir + "/nan.txt", "1.0 0 nan 0 0 0 0 1\n");
  expect_error([&] { read_tum(nan); }, nan, 1);
  const std::string dup = write_text_file(dir + "/dup.txt", "1.0 0 0 0 0 0 0 1\n1.000000000 0 0 0 0 0 0 1\n");
  expect_error([&] { read_tum(dup); }, dup, 2, "timestamp");
  const std::string back = write_text_file(dir + "/back.txt", "2.0 0 0 0 0 0 0 1\n1.0 0 0 0 0 0 0 1\n");
  expect_error([&] { read_tum(back); }, back, 2, "timestamp");
  const std::string empty = write_text_file(dir + "/empty.txt", "# nothing\n");
  expect_error([&] { read_tum(empty); }, empty);
}

}  // namespace
}  // namespace vti::io
