// The CALIB sequence: files, target description, determinism.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/io/calib_target.hpp"
#include "core/io/dataset.hpp"
#include "sequences/calib_board.hpp"
#include "sequences/rig.hpp"
#include "tests/calib/calib_test_data.hpp"

namespace fs = std::filesystem;

namespace vti::calib {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

TEST(CalibSequence, WritesEveryCameraTheTargetAndTheTruth) {
  const std::string dir = test::make_calib_sequence("calib_seq_files", test::tiny_profile(4));
  io::DatasetOptions o;
  o.require_imu = false;
  const io::Dataset ds = io::Dataset::open(dir, o);
  for (const char* cam : {"cam0", "cam1", "cam2", "cam3"}) {
    ASSERT_EQ(ds.frames(cam).size(), 4u) << cam;
    const cv::Mat img = ds.read_frame(cam, 0);
    EXPECT_EQ(img.cols, 320);
  }
  const io::CircleGridTarget t = io::read_circle_grid_target(dir + "/calib/target.yaml");
  EXPECT_EQ(t.cols, 4);
  EXPECT_EQ(t.rows, 11);
  EXPECT_TRUE(t.asymmetric);
  EXPECT_TRUE(fs::exists(dir + "/mav0/board_gt/data.csv"));
}

TEST(CalibSequence, SameSeedSameBytesOtherSeedOtherPoses) {
  const auto p = test::tiny_profile(2);
  const std::string a = test::make_calib_sequence("calib_seq_a", p, 7);
  const std::string b = test::make_calib_sequence("calib_seq_b", p, 7);
  const std::string c = test::make_calib_sequence("calib_seq_c", p, 8);
  for (const char* f : {"/mav0/cam0/data/1000000000.png", "/mav0/cam2/data/1200000000.png", "/mav0/board_gt/data.csv"})
    EXPECT_EQ(slurp(a + f), slurp(b + f)) << f;
  EXPECT_NE(slurp(a + "/mav0/board_gt/data.csv"), slurp(c + "/mav0/board_gt/data.csv"));
}

TEST(CalibSequence, HeatSpreadBlursTheThermalRim) {
  const io::CircleGridTarget t;
  const double R = 0.5 * t.diameter_m;
  EXPECT_NEAR(sequences::nearest_circle_distance(t, t.point(5).x() + R, t.point(5).y()), R, 1e-12);
  // The rendered TIR signal across a rim changes over a few heat-spread widths, not in one step.
  sequences::BoardAppearance look;
  const CameraCalibration cam = sequences::make_rig(1.0).cameras[2];
  const sequences::BoardRenderer r(cam, 1);
  const SE3 T(Mat3::Identity(), Vec3(-t.point(21).x(), -t.point(21).y(), 0.3));  // circle 21 on the axis
  const cv::Mat s = r.render(t, look, T);
  const int cy = static_cast<int>(std::lround(cam.model.cy));
  const double px_per_m = cam.model.fx / 0.3;
  const int cx = static_cast<int>(std::lround(cam.model.cx));
  const float centre = s.at<float>(cy, cx);
  const float rim_in = s.at<float>(cy, cx + static_cast<int>((R - 2 * look.heat_spread_m) * px_per_m));
  const float rim = s.at<float>(cy, cx + static_cast<int>(R * px_per_m));
  const float board = s.at<float>(cy, cx + static_cast<int>((R + 4 * look.heat_spread_m) * px_per_m));
  EXPECT_GT(centre, rim);
  EXPECT_LT(rim_in, centre);
  EXPECT_GT(rim, board);
  EXPECT_GT(rim_in, rim);
}

}  // namespace
}  // namespace vti::calib
