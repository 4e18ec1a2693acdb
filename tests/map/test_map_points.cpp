// The run folder's points.ply: exact round trip, and one-line errors for files it did not write.
#include <gtest/gtest.h>

#include <fstream>

#include "core/common/error.hpp"
#include "core/io/map_points.hpp"
#include "tests/support/test_support.hpp"

namespace vti::io {
namespace {

std::vector<MapPointRecord> sample_points() {
  std::vector<MapPointRecord> v(3);
  v[0].p_w = Vec3(1.5, -2.25, 0.125);
  v[0].t_ns = 12'340'000'000;
  v[0].keyframe = 7;
  v[0].camera = 2;
  v[0].modality = Modality::kThermal;
  v[0].counts = 9123;
  v[0].uv = Vec2(100.5, 200.25);
  v[0].uv_raw = Vec2(101.0, 199.75);
  v[0].inv_depth = 0.25;
  v[0].inv_depth_var = 1e-4;
  v[0].stereo = true;
  v[1].modality = Modality::kRgb;
  v[1].rgb = {10, 200, 33};
  v[1].inv_depth_var = std::numeric_limits<double>::quiet_NaN();
  v[2].keyframe = 123456;
  return v;
}

TEST(MapPointsPly, RoundTripKeepsEveryField) {
  const std::string path = vti::test::temp_dir("map_points_rt") + "/points.ply";
  const auto in = sample_points();
  write_map_points_ply(path, in);
  const auto out = read_map_points_ply(path);
  ASSERT_EQ(out.size(), in.size());
  for (size_t i = 0; i < in.size(); ++i) {
    EXPECT_LT((out[i].p_w - in[i].p_w).norm(), 1e-6);
    EXPECT_EQ(out[i].t_ns, in[i].t_ns);
    EXPECT_EQ(out[i].keyframe, in[i].keyframe);
    EXPECT_EQ(out[i].camera, in[i].camera);
    EXPECT_EQ(out[i].modality, in[i].modality);
    EXPECT_EQ(out[i].rgb, in[i].rgb);
    EXPECT_EQ(out[i].counts, in[i].counts);
    EXPECT_LT((out[i].uv - in[i].uv).norm(), 1e-4);
    EXPECT_LT((out[i].uv_raw - in[i].uv_raw).norm(), 1e-4);
    EXPECT_FLOAT_EQ(out[i].inv_depth, in[i].inv_depth);
    EXPECT_EQ(out[i].stereo, in[i].stereo);
  }
  EXPECT_FLOAT_EQ(out[0].inv_depth_var, 1e-4);
  EXPECT_TRUE(std::isnan(out[1].inv_depth_var)) << "unknown variance stays unknown";
}

TEST(MapPointsPly, EmptyFileRoundTrips) {
  const std::string path = vti::test::temp_dir("map_points_empty") + "/points.ply";
  write_map_points_ply(path, {});
  EXPECT_TRUE(read_map_points_ply(path).empty());
}

TEST(MapPointsPly, TruncatedBodyIsAnErrorNamingTheFile) {
  const std::string path = vti::test::temp_dir("map_points_trunc") + "/points.ply";
  write_map_points_ply(path, sample_points());
  std::string bytes;
  {
    std::ifstream f(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(f), {});
  }
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() - 10);
  try {
    read_map_points_ply(path);
    FAIL() << "a truncated file was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("2 of 3 points"), std::string::npos) << e.what();
  }
}

TEST(MapPointsPly, ForeignHeaderIsAnError) {
  const std::string path = vti::test::temp_dir("map_points_foreign") + "/points.ply";
  std::ofstream(path) << "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n";
  EXPECT_THROW(read_map_points_ply(path), Error);
  std::ofstream(path, std::ios::trunc) << "hello\n";
  EXPECT_THROW(read_map_points_ply(path), Error);
}

}  // namespace
}  // namespace vti::io
