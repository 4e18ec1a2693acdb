// `vti map` end to end on synthetic run folders: the files it writes, and one-line errors.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include "core/io/kalibr.hpp"
#include "core/io/map_points.hpp"
#include "core/io/tum.hpp"
#include "sequences/rig.hpp"
#include "tests/support/test_support.hpp"

namespace fs = std::filesystem;

namespace vti::map {
namespace {

int run(const std::string& cmd, std::string* out) {
  std::unique_ptr<FILE, int (*)(FILE*)> p(popen((cmd + " 2>&1").c_str(), "r"), pclose);
  char buf[4096];
  out->clear();
  while (size_t n = fread(buf, 1, sizeof(buf), p.get())) out->append(buf, n);
  return WEXITSTATUS(pclose(p.release()));
}

/// A run folder as vti run writes it, with `n` points of the given modality on a warm wall.
std::string make_run(const std::string& name, int n, Modality modality, bool radiometric = true) {
  const std::string dir = vti::test::temp_dir(name);
  Calibration calib = sequences::make_rig(1.0);
  if (!radiometric)
    for (auto& c : calib.cameras) c.radiometric.reset();
  io::write_kalibr(dir + "/calibration/camchain-imucam.yaml", dir + "/calibration/imu.yaml", calib);
  Trajectory traj;
  for (int i = 0; i < 20; ++i) traj.push_back({i * 100'000'000LL, SE3(Mat3::Identity(), Vec3(0.1 * i, 0.01 * i * i, 0))});
  io::write_tum(dir + "/trajectory.tum", traj);
  std::vector<io::MapPointRecord> pts(n);
  const PlanckRadiometry r = *calib.camera("cam2").radiometric;
  for (int i = 0; i < n; ++i) {
    auto& p = pts[i];
    p.p_w = Vec3(0.03 * (i % 40), 5.0, 0.03 * (i / 40));
    p.modality = modality;
    p.camera = modality == Modality::kThermal ? 2 : 0;
    p.counts = static_cast<uint16_t>(std::lround(r.counts(290.0 + (i % 40) * 0.25)));
    p.rgb = {100, 120, 140};
    p.inv_depth = 0.2;
  }
  io::write_map_points_ply(dir + "/points.ply", pts);
  return dir;
}

class MapCli : public ::testing::Test {
 protected:
  void SetUp() override {
    vti = vti::test::vti_binary();
    if (!fs::exists(vti)) GTEST_SKIP() << "vti program not built: " << vti;
  }
  std::string vti;
  std::string out;
};

TEST_F(MapCli, WritesCloudsRenderAndSummary) {
  const std::string run_dir = make_run("map_cli_ok", 800, Modality::kThermal);
  const std::string dst = vti::test::temp_dir("map_cli_ok_out");
  ASSERT_EQ(run(vti + " map --run " + run_dir + " --out " + dst + " --voxel 0.05", &out), 0) << out;
  for (const char* f : {"map_tir.pcd", "map_tir.ply", "map.png", "map.json"}) EXPECT_TRUE(fs::exists(dst + "/" + f)) << f;
  EXPECT_FALSE(fs::exists(dst + "/map_rgb.pcd")) << "no RGB-hosted points";
  EXPECT_NE(out.find("apparent temperature [K]"), std::string::npos) << out;
  EXPECT_NE(out.find("\"tir_points\": 800"), std::string::npos) << out;
}

TEST_F(MapCli, WithoutRadiometryTheMapCarriesCountsAndSaysSo) {
  const std::string run_dir = make_run("map_cli_counts", 300, Modality::kThermal, false);
  ASSERT_EQ(run(vti + " map --run " + run_dir + " --out " + run_dir + "/map", &out), 0) << out;
  EXPECT_NE(out.find("raw counts (no radiometric calibration)"), std::string::npos) << out;
}

// Each bad input: exit 1 and one line that names the problem.
void expect_one_line_error(const std::string& output, const std::string& words) {
  EXPECT_NE(output.find(words), std::string::npos) << output;
  EXPECT_EQ(std::count(output.begin(), output.end(), '\n'), 1) << output;
}

TEST_F(MapCli, BadInputIsAOneLineError) {
  ASSERT_EQ(run(vti + " map --run /nonexistent/run --out /tmp/x", &out), 1) << out;
  expect_one_line_error(out, "run folder not found");
  const std::string empty = make_run("map_cli_empty", 0, Modality::kThermal);
  ASSERT_EQ(run(vti + " map --run " + empty + " --out " + empty + "/map", &out), 1) << out;
  expect_one_line_error(out, "no points");
  const std::string rgb = make_run("map_cli_rgb", 100, Modality::kRgb);
  ASSERT_EQ(run(vti + " map --run " + rgb + " --out " + rgb + "/map", &out), 1) << out;
  expect_one_line_error(out, "no TIR points");
  const std::string bad = make_run("map_cli_bad", 10, Modality::kThermal);
  std::ofstream(bad + "/points.ply", std::ios::trunc) << "not a cloud\n";
  ASSERT_EQ(run(vti + " map --run " + bad + " --out " + bad + "/map", &out), 1) << out;
  expect_one_line_error(out, "not a PLY file");
  ASSERT_EQ(run(vti + " map --run " + bad + " --out " + bad + "/map --voxel 0", &out), 1) << out;
  expect_one_line_error(out, "--voxel");
}

}  // namespace
}  // namespace vti::map
