// Kalibr camchain/imu YAML and ASL sensor.yaml: real files checked against their text,
// round trips, and the bad-input cases (missing field, unknown models, malformed values).
#include <gtest/gtest.h>

#include "core/io/kalibr.hpp"
#include "tests/io/io_test_util.hpp"
#include "tests/support/test_support.hpp"

namespace vti::io {
namespace {

using test::expect_error;
using test::write_text_file;

const char* kImuYaml = R"(imu0:
  accelerometer_noise_density: 2.0e-3
  accelerometer_random_walk: 3.0e-3
  gyroscope_noise_density: 1.6968e-04
  gyroscope_random_walk: 1.9393e-05
  rostopic: /imu0
  update_rate: 200.0
)";

// A standard Kalibr camchain (T_cam_imu) with one camera, parameterised for the bad cases.
std::string camchain(const std::string& model = "pinhole", const std::string& dist = "radtan",
                     const std::string& intrinsics = "intrinsics: [458.654, 457.296, 367.215, 248.375]") {
  return "cam0:\n"
         "  T_cam_imu:\n"
         "  - [0.0, 1.0, 0.0, 0.1]\n"
         "  - [-1.0, 0.0, 0.0, 0.2]\n"
         "  - [0.0, 0.0, 1.0, 0.3]\n"
         "  - [0.0, 0.0, 0.0, 1.0]\n"
         "  camera_model: " + model + "\n"
         "  distortion_coeffs: [-0.28, 0.07, 0.0002, 1.7e-05]\n"
         "  distortion_model: " + dist + "\n"
         "  " + intrinsics + "\n"
         "  resolution: [752, 480]\n"
         "  timeshift_cam_imu: 0.0025\n";
}

TEST(Kalibr, ReadsTheOpenVinsEurocFiles) {
  VTI_REQUIRE_SHARED_DATA(cams, "euroc/V1_01_gt_kalibr/kalibr_imucam_chain_euroc.yaml");
  VTI_REQUIRE_SHARED_DATA(imu, "euroc/V1_01_gt_kalibr/kalibr_imu_chain_euroc.yaml");
  const Calibration c = read_kalibr(cams, imu);
  ASSERT_EQ(c.cameras.size(), 2u);
  const auto& c0 = c.camera("cam0");
  const auto& c1 = c.camera("cam1");
  EXPECT_EQ(c0.model.width, 752);
  EXPECT_EQ(c0.model.height, 480);
  EXPECT_DOUBLE_EQ(c0.model.fx, 458.654);
  EXPECT_DOUBLE_EQ(c0.model.fy, 457.296);
  EXPECT_DOUBLE_EQ(c0.model.cx, 367.215);
  EXPECT_DOUBLE_EQ(c0.model.cy, 248.375);
  EXPECT_EQ(c0.model.distortion, Distortion::kRadtan);
  EXPECT_DOUBLE_EQ(c0.model.coeffs[0], -0.28340811);
  EXPECT_DOUBLE_EQ(c0.model.coeffs[3], 1.76187114e-05);
  EXPECT_DOUBLE_EQ(c1.model.cx, 379.999);
  EXPECT_DOUBLE_EQ(c1.model.coeffs[2], -0.00010473);
  // The file gives T_imu_cam (camera in IMU): its last column is the camera position.
  EXPECT_NEAR(c0.T_b_c.translation().x(), -0.0216401454975, 1e-12);
  EXPECT_NEAR(c0.T_b_c.translation().y(), -0.064676986768, 1e-12);
  EXPECT_NEAR(c1.T_b_c.translation().y(), 0.0453689425024, 1e-12);
  EXPECT_NEAR(c0.T_b_c.rotation()(0, 1), -0.999880929698, 1e-6);  // re-orthonormalised
  EXPECT_NEAR((c0.T_b_c.inverse() * c1.T_b_c).translation().norm(), 0.110, 0.001);  // EuRoC's 11 cm baseline
  EXPECT_DOUBLE_EQ(c.imu.accel_noise_density, 2.0e-3);
  EXPECT_DOUBLE_EQ(c.imu.accel_random_walk, 3.0e-3);
  EXPECT_DOUBLE_EQ(c.imu.gyro_noise_density, 1.6968e-04);
  EXPECT_DOUBLE_EQ(c.imu.gyro_random_walk, 1.9393e-05);
  EXPECT_DOUBLE_EQ(c.imu.rate_hz, 200.0);
}

TEST(Kalibr, AslSensorYamlAgreesWithTheKalibrFile) {
  VTI_REQUIRE_SHARED_DATA(sensor, "euroc/V1_01_micro/mav0/cam1/sensor.yaml");
  VTI_REQUIRE_SHARED_DATA(cams, "euroc/V1_01_gt_kalibr/kalibr_imucam_chain_euroc.yaml");
  VTI_REQUIRE_SHARED_DATA(imu, "euroc/V1_01_gt_kalibr/kalibr_imu_chain_euroc.yaml");
  const CameraCalibration asl = read_asl_camera_yaml(sensor, "cam1");
  const CameraCalibration kal = read_kalibr(cams, imu).camera("cam1");
  EXPECT_EQ(asl.label, "cam1");
  EXPECT_DOUBLE_EQ(asl.rate_hz, 20.0);
  EXPECT_EQ(asl.model.distortion, Distortion::kRadtan);  // "radial-tangential"
  EXPECT_DOUBLE_EQ(asl.model.fx, kal.model.fx);
  EXPECT_DOUBLE_EQ(asl.model.cy, kal.model.cy);
  for (int k = 0; k < 4; ++k) EXPECT_DOUBLE_EQ(asl.model.coeffs[k], kal.model.coeffs[k]);
  EXPECT_LT((asl.T_b_c.matrix() - kal.T_b_c.matrix()).norm(), 1e-12);
  VTI_REQUIRE_SHARED_DATA(imu_sensor, "euroc/V1_01_micro/mav0/imu0/sensor.yaml");
  const ImuCalibration i = read_asl_imu_yaml(imu_sensor);
  EXPECT_DOUBLE_EQ(i.gyro_noise_density, 1.6968e-04);
  EXPECT_DOUBLE_EQ(i.accel_random_walk, 3.0e-3);
  EXPECT_DOUBLE_EQ(i.rate_hz, 200.0);
}

TEST(Kalibr, StandardTCamImuIsInverted) {
  const std::string dir = test::temp_dir("kalibr_standard");
  const Calibration c = read_kalibr(write_text_file(dir + "/cam.yaml", camchain()), write_text_file(dir + "/imu.yaml", kImuYaml));
  const SE3& T_b_c = c.cameras[0].T_b_c;
  // p_c = R p_b + t  =>  camera centre in body = -R^T t.
  Mat3 R;
  R << 0, 1, 0, -1, 0, 0, 0, 0, 1;
  EXPECT_LT((T_b_c.translation() - (-R.transpose() * Vec3(0.1, 0.2, 0.3))).norm(), 1e-15);
  EXPECT_EQ(c.cameras[0].time_offset_ns, 2500000);
  EXPECT_EQ(c.cameras[0].modality, Modality::kRgb);  // defaults without our extension keys
  EXPECT_EQ(c.cameras[0].bit_depth, 8);
}

TEST(Kalibr, WriteReadRoundTripOfAFourCameraRig) {
  Calibration c;
  for (int i = 0; i < 4; ++i) {
    CameraCalibration cam;
    cam.label = "cam" + std::to_string(i);
    cam.model.width = i < 2 ? 1024 : 640;
    cam.model.height = i < 2 ? 768 : 512;
    cam.model.fx = 600.123456789 + i;
    cam.model.fy = 601.5 - i;
    cam.model.cx = 511.5 + 0.1 * i;
    cam.model.cy = 383.25;
    cam.model.distortion = i < 2 ? Distortion::kRadtan : Distortion::kEquidistant;
    cam.model.coeffs = {-0.1 * i, 0.01, 1e-4 * i, -2e-5};
    cam.T_b_c = SE3::exp((Vec6() << 0.1 * i, -0.3, 0.05, 1.2, -1.2, 1.2 + 0.01 * i).finished());
    cam.modality = i < 2 ? Modality::kRgb : Modality::kThermal;
    cam.bit_depth = i < 2 ? 8 : 14;
    cam.rate_hz = 25.0;
    cam.time_offset_ns = -1000 * i;
    c.cameras.push_back(cam);
  }
  c.imu.accel_noise_density = 3.99e-3;
  c.imu.gyro_random_walk = 3.56e-5;
  c.imu.rate_hz = 500;
  const std::string dir = test::temp_dir("kalibr_round_trip");
  write_kalibr(dir + "/camchain-imucam.yaml", dir + "/imu.yaml", c);
  const Calibration r = read_kalibr(dir + "/camchain-imucam.yaml", dir + "/imu.yaml");
  ASSERT_EQ(r.cameras.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    const auto& a = c.cameras[i];
    const auto& b = r.cameras[i];
    EXPECT_EQ(b.label, a.label);
    EXPECT_EQ(b.model.width, a.model.width);
    EXPECT_DOUBLE_EQ(b.model.fx, a.model.fx);
    EXPECT_DOUBLE_EQ(b.model.cx, a.model.cx);
    EXPECT_EQ(b.model.distortion, a.model.distortion);
    EXPECT_EQ(b.model.coeffs, a.model.coeffs);
    EXPECT_LT((b.T_b_c.matrix() - a.T_b_c.matrix()).norm(), 1e-12);
    EXPECT_EQ(b.modality, a.modality);
    EXPECT_EQ(b.bit_depth, a.bit_depth);
    EXPECT_EQ(b.time_offset_ns, a.time_offset_ns);
  }
  EXPECT_DOUBLE_EQ(r.imu.accel_noise_density, 3.99e-3);
  EXPECT_DOUBLE_EQ(r.imu.gyro_random_walk, 3.56e-5);
  EXPECT_DOUBLE_EQ(r.imu.rate_hz, 500);
  // The ASL per-camera file round-trips too.
  write_asl_camera_yaml(dir + "/cam3/sensor.yaml", c.cameras[3]);
  const CameraCalibration s = read_asl_camera_yaml(dir + "/cam3/sensor.yaml", "cam3");
  EXPECT_EQ(s.model.distortion, Distortion::kEquidistant);
  EXPECT_EQ(s.model.coeffs, c.cameras[3].model.coeffs);
  EXPECT_EQ(s.modality, Modality::kThermal);
  EXPECT_EQ(s.bit_depth, 14);
  EXPECT_LT((s.T_b_c.matrix() - c.cameras[3].T_b_c.matrix()).norm(), 1e-12);
}

TEST(KalibrBadInput, MissingFile) {
  const std::string dir = test::temp_dir("kalibr_missing");
  const std::string imu = write_text_file(dir + "/imu.yaml", kImuYaml);
  expect_error([&] { read_kalibr(dir + "/absent.yaml", imu); }, dir + "/absent.yaml");
  expect_error([&] { read_asl_camera_yaml(dir + "/sensor.yaml", "cam0"); }, dir + "/sensor.yaml");
}

TEST(KalibrBadInput, MissingFieldNamesTheKey) {
  const std::string dir = test::temp_dir("kalibr_missing_field");
  const std::string imu = write_text_file(dir + "/imu.yaml", kImuYaml);
  // cam1 without intrinsics.
  std::string two = camchain() + camchain().replace(0, 4, "cam1");
  const size_t pos = two.rfind("  intrinsics:");
  two.erase(pos, two.find('\n', pos) - pos + 1);
  const std::string cams = write_text_file(dir + "/cam.yaml", two);
  std::string msg = expect_error([&] { read_kalibr(cams, imu); }, cams, 0, "cam1.intrinsics");
  EXPECT_NE(msg.find("missing"), std::string::npos) << msg;
  // No extrinsics at all.
  std::string no_t = camchain();
  no_t.erase(no_t.find("  T_cam_imu:"), no_t.find("  camera_model") - no_t.find("  T_cam_imu:"));
  const std::string cams2 = write_text_file(dir + "/cam2.yaml", no_t);
  expect_error([&] { read_kalibr(cams2, imu); }, cams2, 0, "cam0.T_cam_imu");
  // imu.yaml without the gyroscope noise density.
  std::string imu_text = kImuYaml;
  imu_text.erase(imu_text.find("  gyroscope_noise_density"), std::string("  gyroscope_noise_density: 1.6968e-04\n").size());
  const std::string imu2 = write_text_file(dir + "/imu2.yaml", imu_text);
  const std::string cams_ok = write_text_file(dir + "/cam_ok.yaml", camchain());
  expect_error([&] { read_kalibr(cams_ok, imu2); }, imu2, 0, "imu0.gyroscope_noise_density");
}

TEST(KalibrBadInput, UnknownCameraAndDistortionModels) {
  const std::string dir = test::temp_dir("kalibr_models");
  const std::string imu = write_text_file(dir + "/imu.yaml", kImuYaml);
  const std::string omni = write_text_file(dir + "/omni.yaml", camchain("omni"));
  std::string msg = expect_error([&] { read_kalibr(omni, imu); }, omni, 0, "cam0.camera_model");
  EXPECT_NE(msg.find("omni"), std::string::npos) << msg;
  const std::string fov = write_text_file(dir + "/fov.yaml", camchain("pinhole", "fov"));
  expect_error([&] { read_kalibr(fov, imu); }, fov, 0, "cam0.distortion_model");
}

TEST(KalibrBadInput, MalformedValues) {
  const std::string dir = test::temp_dir("kalibr_malformed");
  const std::string imu = write_text_file(dir + "/imu.yaml", kImuYaml);
  const std::string three = write_text_file(dir + "/three.yaml", camchain("pinhole", "radtan", "intrinsics: [458.6, 457.3, 367.2]"));
  expect_error([&] { read_kalibr(three, imu); }, three, 0, "cam0.intrinsics");
  const std::string text = write_text_file(dir + "/text.yaml", camchain("pinhole", "radtan", "intrinsics: [458.6, abc, 367.2, 248.4]"));
  expect_error([&] { read_kalibr(text, imu); }, text, 0, "cam0.intrinsics[1]");
  std::string bad_rot = camchain();
  bad_rot.replace(bad_rot.find("[0.0, 1.0, 0.0, 0.1]"), 20, "[0.0, 2.0, 0.0, 0.1]");
  const std::string rot = write_text_file(dir + "/rot.yaml", bad_rot);
  expect_error([&] { read_kalibr(rot, imu); }, rot, 0, "cam0.T_cam_imu");
  const std::string syntax = write_text_file(dir + "/syntax.yaml", "cam0: [unclosed\n  x: {\n");
  expect_error([&] { read_kalibr(syntax, imu); }, syntax);
  std::string neg = kImuYaml;
  neg.replace(neg.find("200.0"), 5, "-5");
  const std::string imu_neg = write_text_file(dir + "/imu_neg.yaml", neg);
  const std::string cams_ok = write_text_file(dir + "/cam_ok.yaml", camchain());
  expect_error([&] { read_kalibr(cams_ok, imu_neg); }, imu_neg, 0, "imu0.update_rate");
}

}  // namespace
}  // namespace vti::io
