// The PCL side (filters, binary PCD/PLY) and the scoring geometry on synthetic cases.
#include <gtest/gtest.h>

#include <fstream>

#include "core/common/error.hpp"
#include "eval/map/cloud.hpp"
#include "eval/map/score.hpp"
#include "tests/support/test_support.hpp"

namespace vti::map {
namespace {

ColouredPoint pt(double x, double y, double z, float t, float counts = 0) {
  ColouredPoint p;
  p.p = Vec3(x, y, z);
  p.temperature_k = t;
  p.counts = counts;
  p.rgb = {200, 100, 50};
  p.has_rgb = true;
  return p;
}

TEST(MapCloud, PcdRoundTripKeepsTemperatureCountsAndColour) {
  const std::string stem = vti::test::temp_dir("map_cloud_rt") + "/map_tir";
  std::vector<ColouredPoint> in = {pt(1, 2, 3, 290.5f, 4000), pt(-1, 0.5, 2, 301.25f, 5000)};
  in[1].has_rgb = false;
  write_cloud(in, stem);
  const auto out = read_cloud_pcd(stem + ".pcd");
  ASSERT_EQ(out.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_LT((out[i].p - in[i].p).norm(), 1e-6);
    EXPECT_FLOAT_EQ(out[i].temperature_k, in[i].temperature_k);
    EXPECT_FLOAT_EQ(out[i].counts, in[i].counts);
    EXPECT_EQ(out[i].has_rgb, in[i].has_rgb);
  }
  EXPECT_EQ(out[0].rgb, in[0].rgb);
  std::ifstream pcd(stem + ".pcd");
  std::string header((std::istreambuf_iterator<char>(pcd)), {});
  EXPECT_NE(header.find("FIELDS x y z rgba temperature intensity"), std::string::npos);
  EXPECT_NE(header.find("DATA binary"), std::string::npos);
  std::ifstream ply(stem + ".ply");
  std::string ply_text((std::istreambuf_iterator<char>(ply)), {});
  EXPECT_NE(ply_text.find("format binary_little_endian"), std::string::npos);
  EXPECT_NE(ply_text.find("property float temperature"), std::string::npos);
}

TEST(MapCloud, VoxelGridAveragesAndOutlierRemovalDropsAStrayPoint) {
  std::vector<ColouredPoint> in;
  // A 1 m x 1 m wall of points 2 cm apart at 290 K, each 5 cm voxel holding several ...
  for (int i = 0; i < 50; ++i)
    for (int j = 0; j < 50; ++j) in.push_back(pt(0.02 * i + 0.001, 0.02 * j + 0.001, 5.0, 290.0f));
  // ... and one point far from it.
  in.push_back(pt(0.5, 0.5, 9.0, 400.0f));
  MapOptions o;
  o.voxel_m = 0.05;
  FilterCounts n;
  const auto out = filter_cloud(in, o, &n);
  EXPECT_EQ(n.input, in.size());
  EXPECT_LT(n.after_voxel, in.size() / 4) << "2 cm spacing in 5 cm voxels: several points per voxel";
  EXPECT_EQ(n.after_outliers, n.after_voxel - 1) << "only the stray point is removed";
  for (const auto& p : out) {
    EXPECT_NEAR(p.p.z(), 5.0, 1e-5);
    EXPECT_NEAR(p.temperature_k, 290.0, 1e-3);
  }
}

CameraCalibration pinhole_camera() {
  CameraCalibration c;
  c.label = "cam2";
  c.model.width = 64, c.model.height = 48;
  c.model.fx = c.model.fy = 50, c.model.cx = 32, c.model.cy = 24;
  return c;
}

TEST(MapScore, RayDistanceToAPlaneInTheDepthImage) {
  const CameraCalibration cam = pinhole_camera();
  cv::Mat depth(48, 64, CV_32F, cv::Scalar(4.0f));
  depth(cv::Rect(0, 0, 64, 10)).setTo(0.0f);  // sky in the top rows
  const SE3 T_cd_w;  // camera at the world origin
  // On the axis: 10 cm behind the plane.
  EXPECT_NEAR(*ray_distance(cam, T_cd_w, depth, Vec3(0, 0, 4.1)), 0.1, 1e-9);
  // Off the axis, 5 cm in front along the ray: Z 4 * (1 - 0.05 / |(x/z, y/z, 1)| * 4) ...
  const Vec3 dir = Vec3(0.2, 0.1, 1.0).normalized();
  const Vec3 surface = dir * (4.0 / dir.z());
  EXPECT_NEAR(*ray_distance(cam, T_cd_w, depth, surface - 0.05 * dir), -0.05, 1e-9);
  EXPECT_FALSE(ray_distance(cam, T_cd_w, depth, Vec3(0, -3, 4.0)).has_value()) << "sky pixel";
  EXPECT_FALSE(ray_distance(cam, T_cd_w, depth, Vec3(0, 0, -4.0)).has_value()) << "behind the camera";
  EXPECT_FALSE(ray_distance(cam, T_cd_w, depth, Vec3(40, 0, 4.0)).has_value()) << "outside the image";
  // A moved camera sees the same world point at the same distance.
  const SE3 T_w_c(Mat3::Identity(), Vec3(1, 0, 0));
  EXPECT_NEAR(*ray_distance(cam, T_w_c.inverse(), depth, Vec3(1, 0, 3.8)), -0.2, 1e-9);
}

TEST(MapScore, ErrorSummaryIsOfAbsoluteValuesWithASignedMedian) {
  const auto j = error_summary({-0.3, 0.1, 0.2, -0.05, 0.02});
  EXPECT_EQ(j["count"], 5);
  EXPECT_NEAR(j["median_abs"].get<double>(), 0.1, 1e-12);
  EXPECT_NEAR(j["p90_abs"].get<double>(), 0.3, 1e-12);
  EXPECT_NEAR(j["median_signed"].get<double>(), 0.02, 1e-12);
  EXPECT_EQ(error_summary({})["count"], 0);
}

}  // namespace
}  // namespace vti::map
