// vti calibrate end to end on a small CALIB sequence, and its one-line errors on bad input.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>

#include "core/common/error.hpp"
#include "core/io/image_io.hpp"
#include "core/io/kalibr.hpp"
#include "eval/calib/calibrate.hpp"
#include "tests/calib/calib_test_data.hpp"

namespace fs = std::filesystem;

namespace vti::calib {
namespace {

CalibRequest request(const std::string& seq, const std::string& out) {
  CalibRequest q;
  q.sequence_dir = seq;
  q.out_dir = out;
  q.check_calib = seq + "/calib/camchain-imucam.yaml";
  q.quiet = true;
  return q;
}

std::string error_of(const CalibRequest& q) {
  Logger& log = Logger::silent();
  try {
    calibrate(q, log);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(CalibEndToEnd, RecoversTheTrueRig) {
  const std::string seq = test::make_calib_sequence("calib_e2e", test::tiny_profile(16));
  const std::string out = vti::test::temp_dir("calib_e2e_out");
  Logger& log = Logger::silent();
  const CalibResult r = calibrate(request(seq, out), log);
  EXPECT_TRUE(fs::exists(out + "/camchain.yaml"));
  EXPECT_TRUE(fs::exists(out + "/report.json"));
  EXPECT_TRUE(fs::exists(out + "/epipolar_cam0_cam2.png"));
  // The written camchain is the estimate and reads back.
  const Calibration back = io::read_kalibr(out + "/camchain.yaml", out + "/imu.yaml");
  const Calibration truth = io::read_kalibr(seq + "/calib/camchain-imucam.yaml", seq + "/calib/imu.yaml");
  for (const auto& cam : truth.cameras) {
    const CameraModel& e = back.camera(cam.label).model;
    EXPECT_NEAR(e.fx / cam.model.fx, 1.0, 0.002) << cam.label;
    EXPECT_NEAR(e.cx, cam.model.cx, 1.0) << cam.label;
    const SE3 dT = back.camera(cam.label).T_b_c.inverse() * cam.T_b_c;
    EXPECT_LT(dT.translation().norm(), 0.003) << cam.label;
  }
  // cam0 keeps the input camera-IMU extrinsic.
  EXPECT_LT((back.camera("cam0").T_b_c.translation() - truth.camera("cam0").T_b_c.translation()).norm(), 1e-9);
  // The strict criteria are for the quick profile (docs/calibration.md); this small sequence gets
  // looser rotation bounds, and the verdict must be the conjunction of the items.
  bool all = true;
  for (const auto& item : r.report["check"]["items"]) {
    if (!item.contains("pass")) continue;
    all &= item["pass"].get<bool>();
    const std::string name = item["item"];
    if (name.find("rotation") != std::string::npos) EXPECT_LT(item["value"].get<double>(), 0.2) << name;
    else if (name.find("RMS") != std::string::npos) EXPECT_TRUE(item["pass"].get<bool>()) << name;
  }
  EXPECT_EQ(all, r.check_passed);
  // Checking the written camchain later gives the same items.
  const CalibResult again = check_existing(out, seq + "/calib/camchain-imucam.yaml");
  ASSERT_EQ(again.report["check"]["items"].size(), r.report["check"]["items"].size());
  for (size_t i = 0; i < again.report["check"]["items"].size(); ++i)
    EXPECT_NEAR(again.report["check"]["items"][i]["value"].get<double>(),
                r.report["check"]["items"][i]["value"].get<double>(), 1e-6)
        << again.report["check"]["items"][i]["item"];
  EXPECT_EQ(again.check_passed, r.check_passed);
  const auto& epi = r.report["epipolar"]["cam0-cam2"];
  EXPECT_GT(epi["points"].get<int>(), 0);
  EXPECT_LT(epi["mean_px"].get<double>(), 0.3);
}

TEST(CalibEndToEnd, BoardNeverFoundInOneCamera) {
  const std::string seq = test::make_calib_sequence("calib_blind", test::tiny_profile(10));
  // cam3 sees a uniform scene: a lens cap.
  for (const auto& f : fs::directory_iterator(seq + "/mav0/cam3/data"))
    io::write_png(f.path().string(), cv::Mat(256, 320, CV_16U, cv::Scalar(3000)), 1);
  const std::string msg = error_of(request(seq, vti::test::temp_dir("calib_blind_out")));
  EXPECT_NE(msg.find("field 'cam3': circle grid found in 0 of 10 frames, need at least 8 views"), std::string::npos) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos);
}

TEST(CalibEndToEnd, CliPrintsOneLineAndExitsWithOne) {
  const std::string vti = vti::test::vti_binary();
  if (!fs::exists(vti)) GTEST_SKIP() << "vti program not built: " << vti;
  const std::string seq = test::make_calib_sequence("calib_cli_few", test::tiny_profile(3));
  const std::string cmd = vti + " calibrate --quiet --log-level off --sequence " + seq + " --out " +
                          vti::test::temp_dir("calib_cli_out") + " 2>&1";
  std::unique_ptr<FILE, int (*)(FILE*)> p(popen(cmd.c_str(), "r"), pclose);
  std::string out;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof(buf), p.get())) out.append(buf, n);
  EXPECT_EQ(WEXITSTATUS(pclose(p.release())), 1) << out;
  EXPECT_EQ(out.find('\n'), out.size() - 1) << out;
  EXPECT_NE(out.find("circle grid found in"), std::string::npos) << out;
}

TEST(CalibEndToEnd, TooFewViews) {
  const std::string seq = test::make_calib_sequence("calib_few", test::tiny_profile(5));
  const std::string msg = error_of(request(seq, vti::test::temp_dir("calib_few_out")));
  EXPECT_NE(msg.find("of 5 frames, need at least 8 views"), std::string::npos) << msg;
}

TEST(CalibEndToEnd, AllFrontoParallel) {
  auto p = test::tiny_profile(10);
  p.max_tilt_deg = 0;
  p.max_offset_deg = 0;
  const std::string seq = test::make_calib_sequence("calib_flat", p);
  CalibRequest q = request(seq, vti::test::temp_dir("calib_flat_out"));
  q.options.min_views = 5;
  const std::string msg = error_of(q);
  EXPECT_NE(msg.find("field 'cam0': all "), std::string::npos) << msg;
  EXPECT_NE(msg.find("of fronto-parallel, need one tilted by more than 10 deg"), std::string::npos) << msg;
}

TEST(CalibEndToEnd, UnknownModelNamesTheValue) {
  try {
    parse_model("pinhole-fov");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("pinhole-fov"), std::string::npos);
  }
}

}  // namespace
}  // namespace vti::calib
