// The written sequence: format, 14-bit thermal, NUC gaps and frozen frames, determinism.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/common/log.hpp"
#include "core/io/asl.hpp"
#include "core/io/dataset.hpp"
#include "core/io/image_io.hpp"
#include "core/io/kalibr.hpp"
#include "sequences/motion_blur.hpp"
#include "sequences/tir_sensor.hpp"
#include "sequences/generate.hpp"
#include "sequences/rig.hpp"
#include "tests/support/test_support.hpp"

namespace fs = std::filesystem;

namespace vti::sequences {
namespace {

Profile tiny_profile() {
  Profile p;
  p.name = "test";
  p.image_scale = 0.125;  // 80x64
  p.target_length_m = 3.0;
  p.turn_scale = 0.3;
  p.static_s = 0.5;
  p.ramp_s = 1.0;
  p.depth_every = 5;
  p.nuc_startup_s = {0.6, 2.2};
  p.nuc_period_s = 1e9;
  p.nuc_in_fast_turn = false;
  p.contact_sheet_times = 2;
  return p;
}

std::string generate_tiny(const std::string& dir, uint64_t seed, const std::string& name = "NIGHT-OUT") {
  return generate(sequence_spec(name), tiny_profile(), test::temp_dir(dir), seed, Logger::silent(), true).path;
}

using vti::test::slurp;

std::vector<std::pair<int64_t, int64_t>> read_nuc_csv(const fs::path& p) {
  std::ifstream f(p);
  std::string line;
  std::vector<std::pair<int64_t, int64_t>> out;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto comma = line.find(',');
    out.emplace_back(std::stoll(line.substr(0, comma)), std::stoll(line.substr(comma + 1)));
  }
  return out;
}

TEST(Output, ThermalIsFourteenBitAndNucGapsHaveTheirDurations) {
  const fs::path root = generate_tiny("seq_nuc", 5);
  const auto cam0 = io::read_camera_csv((root / "mav0/cam0/data.csv").string());
  const auto cam2 = io::read_camera_csv((root / "mav0/cam2/data.csv").string());
  const auto cam3 = io::read_camera_csv((root / "mav0/cam3/data.csv").string());
  ASSERT_GT(cam0.size(), 100u);
  EXPECT_EQ(cam2.size(), cam3.size());
  EXPECT_LT(cam2.size(), cam0.size());
  const auto nucs = read_nuc_csv(root / "mav0/cam2/nuc.csv");
  ASSERT_EQ(nucs.size(), 2u);  // the two start-up NUCs of the profile
  const auto info = nlohmann::json::parse(slurp(root / "sequence.json"));
  ASSERT_EQ(info["nuc_events"].size(), nucs.size());
  size_t missing = 0;
  for (size_t i = 0; i < nucs.size(); ++i) {
    const auto [s, e] = nucs[i];
    EXPECT_EQ(info["nuc_events"][i]["start_ns"].get<int64_t>(), s);
    const double dur = (e - s) * 1e-9;
    EXPECT_GE(dur, 0.5);
    EXPECT_LE(dur, 1.5);
    // No thermal frame inside the pause; RGB keeps running.
    int64_t before = -1, after = -1;
    for (const auto& r : cam2) {
      EXPECT_FALSE(r.t_ns >= s && r.t_ns < e) << "thermal frame inside NUC at " << r.t_ns;
      if (r.t_ns < s) before = r.t_ns;
      if (r.t_ns >= e && after < 0) after = r.t_ns;
    }
    int rgb_inside = 0;
    for (const auto& r : cam0) rgb_inside += r.t_ns >= s && r.t_ns < e;
    missing += rgb_inside;
    EXPECT_NEAR(rgb_inside * 0.04, dur, 0.041);
    ASSERT_GT(before, 0);
    ASSERT_GT(after, 0);
    // The gap in the thermal stream is the pause, to within one frame period.
    EXPECT_NEAR((after - before) * 1e-9, dur, 0.081);
  }
  EXPECT_EQ(cam2.size() + missing, cam0.size());
  // 16-bit PNGs holding 14-bit counts, with a real spread of values.
  for (size_t i = 0; i < cam2.size(); i += 10) {
    const cv::Mat img = io::read_image(cam2[i].path, {80, 64, CV_16U, 1});
    double lo, hi;
    cv::minMaxLoc(img, &lo, &hi);
    EXPECT_LT(hi, 16384.0);
    EXPECT_GT(hi - lo, 100.0);
  }
  // Frozen frames repeat the last image before their NUC byte for byte.
  std::ifstream frozen(root / "mav0/cam2/frozen.csv");
  std::string line;
  while (std::getline(frozen, line)) {
    if (line.empty() || line[0] == '#') continue;
    const int64_t t = std::stoll(line);
    int64_t prev = -1;
    for (const auto& r : cam2) if (r.t_ns < t) prev = r.t_ns;
    ASSERT_GT(prev, 0);
    EXPECT_EQ(slurp(root / "mav0/cam2/data" / (std::to_string(t) + ".png")).size() > 0, true);
    const cv::Mat a = io::read_image((root / "mav0/cam2/data" / (std::to_string(t) + ".png")).string());
    const cv::Mat b = io::read_image((root / "mav0/cam2/data" / (std::to_string(prev) + ".png")).string());
    EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  }
}

TEST(Output, CamchainStatesTheThermalLagAsTheTirTimeOffset) {
  const fs::path root = generate_tiny("seq_shift", 5);
  const Calibration c = io::read_kalibr((root / "calib/camchain-imucam.yaml").string(), (root / "calib/imu.yaml").string());
  const auto expected = static_cast<int64_t>(std::llround(TimeKernel::exponential(TirSensorOptions().time_constant_s).centroid() * 1e9));
  for (const auto& cam : c.cameras)
    EXPECT_EQ(cam.time_offset_ns, cam.modality == Modality::kThermal ? expected : 0) << cam.label;
}

TEST(Output, DatasetReaderOpensIt) {
  const fs::path root = generate_tiny("seq_read", 5, "INOUT-TRANS");
  const io::Dataset ds = io::Dataset::open(root.string());
  ASSERT_EQ(ds.camera_labels().size(), 4u);
  const auto& calib = ds.calibration();
  EXPECT_EQ(calib.camera("cam2").modality, Modality::kThermal);
  EXPECT_EQ(calib.camera("cam0").bit_depth, 8);
  EXPECT_EQ(calib.camera("cam3").bit_depth, 14);
  auto baseline = [&](const char* a, const char* b) {
    return (calib.camera(a).T_b_c.translation() - calib.camera(b).T_b_c.translation()).norm();
  };
  EXPECT_NEAR(baseline("cam0", "cam1"), 0.30, 0.005);
  EXPECT_NEAR(baseline("cam2", "cam3"), 0.30, 0.005);
  EXPECT_NEAR(baseline("cam0", "cam3"), 0.30, 0.005);
  EXPECT_GT(ds.imu().size(), 800u);
  EXPECT_EQ(ds.imu().size(), ds.groundtruth().size());
  ASSERT_TRUE(ds.lidar_gt_path().has_value());
  EXPECT_EQ(ds.info()["name"], "INOUT-TRANS");
  EXPECT_FALSE(ds.depth_frames("cam0").empty());
  const cv::Mat depth = io::read_exr_depth(ds.depth_frames("cam0").front().path);
  EXPECT_EQ(depth.cols, 80);
  double lo, hi;
  cv::minMaxLoc(depth, &lo, &hi);
  EXPECT_GE(lo, 0.0);
  EXPECT_GT(hi, 1.0);
  EXPECT_TRUE(fs::exists(root / "contact_sheet.png"));
  // IMU calibration is what the simulator used.
  EXPECT_DOUBLE_EQ(calib.imu.accel_random_walk, ImuNoise().accel_random_walk);
}

TEST(Output, SameSeedSameBytesOtherSeedDifferent) {
  const fs::path a = generate_tiny("seq_det_a", 42), b = generate_tiny("seq_det_b", 42), c = generate_tiny("seq_det_c", 43);
  size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), a);
    ASSERT_TRUE(fs::exists(b / rel)) << rel;
    EXPECT_EQ(slurp(e.path()), slurp(b / rel)) << rel;
    ++files;
  }
  EXPECT_GT(files, 400u);
  EXPECT_NE(slurp(a / "mav0/imu0/data.csv"), slurp(c / "mav0/imu0/data.csv"));
  const auto cam0 = io::read_camera_csv((a / "mav0/cam0/data.csv").string());
  const std::string img = "mav0/cam0/data/" + fs::path(cam0[60].path).filename().string();
  EXPECT_NE(slurp(a / img), slurp(c / img));
}

}  // namespace
}  // namespace vti::sequences
