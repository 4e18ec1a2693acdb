// Counts <-> temperature through FLIR's Planck constants, and the calibration's radiometric block.
#include <gtest/gtest.h>

#include <fstream>

#include "core/common/error.hpp"
#include "core/geometry/radiometry.hpp"
#include "core/io/kalibr.hpp"
#include "sequences/render.hpp"
#include "sequences/rig.hpp"
#include "tests/support/test_support.hpp"

namespace vti {
namespace {

TEST(PlanckRadiometry, TemperatureInvertsCounts) {
  // The constants of the FLIR FFF metadata the generator copied (sequences/render.hpp), in FLIR's
  // form with R2 = 1, and a set with R2 != 1 to exercise both.
  for (const PlanckRadiometry r : {sequences::Radiometry{}.planck(), PlanckRadiometry{17096.453, 0.0125, 1428, 1, -7340}})
    for (double t = 240; t <= 420; t += 7.5) {
      const double c = r.counts(t);
      EXPECT_NEAR(r.temperature_k(c), t, 1e-9) << t;
    }
}

TEST(PlanckRadiometry, ReproducesTheGeneratorsCounts) {
  const sequences::Radiometry gen;
  const PlanckRadiometry r = gen.planck();
  for (double t : {250.0, 290.0, 330.0}) EXPECT_NEAR(r.counts(t), gen.signal(t) + gen.O, 1e-9);
  // Counts at or below O have no temperature.
  EXPECT_TRUE(std::isnan(r.temperature_k(r.O)));
  EXPECT_TRUE(std::isnan(r.temperature_k(r.O - 10)));
}

TEST(PlanckRadiometry, CalibrationBlockRoundTripsAndTheGeneratorWritesIt) {
  const std::string dir = vti::test::temp_dir("radiometric_rt");
  const Calibration calib = sequences::make_rig(1.0, sequences::ImuNoise{});
  ASSERT_TRUE(calib.camera("cam2").radiometric.has_value());
  EXPECT_FALSE(calib.camera("cam0").radiometric.has_value());
  io::write_kalibr(dir + "/camchain.yaml", dir + "/imu.yaml", calib);
  const Calibration back = io::read_kalibr(dir + "/camchain.yaml", dir + "/imu.yaml");
  for (const char* label : {"cam2", "cam3"}) {
    const auto& a = *calib.camera(label).radiometric;
    ASSERT_TRUE(back.camera(label).radiometric.has_value()) << label;
    const auto& b = *back.camera(label).radiometric;
    EXPECT_EQ(a.R1, b.R1);
    EXPECT_EQ(a.R2, b.R2);
    EXPECT_EQ(a.B, b.B);
    EXPECT_EQ(a.F, b.F);
    EXPECT_EQ(a.O, b.O);
  }
  EXPECT_FALSE(back.camera("cam1").radiometric.has_value());
}

std::string error_of(const std::string& yaml) {
  const std::string dir = vti::test::temp_dir("radiometric_bad");
  const Calibration calib = sequences::make_rig(1.0, sequences::ImuNoise{});
  io::write_kalibr(dir + "/camchain.yaml", dir + "/imu.yaml", calib);
  std::ofstream(dir + "/bad.yaml") << yaml;
  try {
    io::read_kalibr(dir + "/bad.yaml", dir + "/imu.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

const char* kCam =
    "cam0:\n  T_cam_imu: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]\n  camera_model: pinhole\n"
    "  intrinsics: [400, 400, 320, 256]\n  distortion_model: none\n  resolution: [640, 512]\n";

TEST(PlanckRadiometry, BadBlocksAreErrorsNamingTheField) {
  EXPECT_NE(error_of(std::string(kCam) + "  modality: tir\n  radiometric: {R1: 1, R2: 1, B: 1400, F: 1}\n")
                .find("cam0.radiometric.O"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kCam) + "  modality: rgb\n  radiometric: {R1: 1, R2: 1, B: 1400, F: 1, O: 0}\n")
                .find("only a TIR camera"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kCam) + "  modality: tir\n  radiometric: {R1: -1, R2: 1, B: 1400, F: 1, O: 0}\n")
                .find("must be positive"),
            std::string::npos);
  EXPECT_EQ(error_of(std::string(kCam) + "  modality: tir\n  radiometric: {R1: 5, R2: 1, B: 1400, F: 1, O: 0}\n"), "");
}

}  // namespace
}  // namespace vti
