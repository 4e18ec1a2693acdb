// Circle-centre detection and the perspective-bias correction on a noise-free rendered board.
#include <gtest/gtest.h>

#include <cmath>

#include "eval/calib/bias.hpp"
#include "eval/calib/detect.hpp"
#include "sequences/calib_board.hpp"
#include "sequences/rgb_sensor.hpp"
#include "sequences/rig.hpp"

namespace vti::calib {
namespace {

constexpr double kDeg = M_PI / 180.0;

// The board centred on the optical axis at `distance`, tilted about its x axis.
SE3 board_pose(const io::CircleGridTarget& t, double distance, double tilt_deg) {
  const Mat3 R = Eigen::AngleAxisd(tilt_deg * kDeg, Vec3::UnitX()).toRotationMatrix();
  return SE3(R, Vec3(0, 0, distance) - R * Vec3(0.5 * t.width(), 0.5 * t.height(), 0));
}

// Mean distance of the detected centres (optionally bias-corrected) to the projected true centres.
struct Errors {
  double raw = 0, corrected = 0;
};
Errors centre_errors(const CameraCalibration& cam, const SE3& T_c_board) {
  const io::CircleGridTarget t;
  const sequences::BoardRenderer renderer(cam, 4);
  const cv::Mat radiance = renderer.render(t, sequences::BoardAppearance{}, T_c_board);
  cv::Mat img;
  radiance.convertTo(img, CV_8UC3, 255.0 / 0.1);  // white print at illumination 0.1 -> ~200
  std::string why;
  const auto d = detect_grid(img, Modality::kRgb, t, CalibOptions{}, &why);
  EXPECT_TRUE(d) << why;
  if (!d) return {};
  const std::vector<Vec2> bias = centre_bias(cam.model, T_c_board, t);
  Errors e;
  for (int i = 0; i < t.size(); ++i) {
    Vec2 proj;
    EXPECT_TRUE(cam.model.project(T_c_board * t.point(i), &proj));
    e.raw += (d->centres[i] - proj).norm() / t.size();
    e.corrected += (d->centres[i] - bias[i] - proj).norm() / t.size();
  }
  return e;
}

TEST(CalibBias, FrontoParallelCircleHasNoBias) {
  const CameraCalibration cam = sequences::make_rig(1.0).cameras[0];
  CameraModel pinhole = cam.model;
  pinhole.distortion = Distortion::kNone;
  const io::CircleGridTarget t;
  const auto bias = centre_bias(pinhole, board_pose(t, 1.0, 0.0), t);
  for (const auto& b : bias) EXPECT_LT(b.norm(), 1e-6);
}

TEST(CalibBias, CorrectionRemovesTheOffsetOfTiltedCircles) {
  const CameraCalibration cam = sequences::make_rig(1.0).cameras[0];
  const Errors e = centre_errors(cam, board_pose(io::CircleGridTarget{}, 0.7, 50.0));
  std::printf("mean centre error: raw %.4f px, bias-corrected %.4f px\n", e.raw, e.corrected);
  EXPECT_GT(e.raw, 0.05);
  EXPECT_LT(e.corrected, 0.5 * e.raw);
}

}  // namespace
}  // namespace vti::calib

namespace vti::calib {
namespace {

// Through the RGB sensor (vignetting, veil, noise, response curve) the refined centres of a near
// board must not drift outwards: the shading across each circle's window is modelled.
TEST(CalibBias, SensorShadingDoesNotShiftTheCentres) {
  const CameraCalibration cam = sequences::make_rig(1.0).cameras[0];
  const io::CircleGridTarget t;
  const SE3 T(Mat3::Identity(), Vec3(0.1, 0.05, 0.7) - Vec3(0.5 * t.width(), 0.5 * t.height(), 0));
  const cv::Mat radiance = sequences::BoardRenderer(cam, 4).render(t, sequences::BoardAppearance{}, T);
  const sequences::RgbSensorOptions ro;
  const sequences::RgbSensor sensor(cam.model, ro);
  sequences::Exposure e;
  for (int i = 0; i < 40; ++i) e = sequences::auto_exposure_step(e, sensor.predicted_mean(radiance, e), ro);
  std::string why;
  const auto d = detect_grid(sensor.capture(radiance, e, 7), Modality::kRgb, t, CalibOptions{}, &why);
  ASSERT_TRUE(d) << why;
  const std::vector<Vec2> bias = centre_bias(cam.model, T, t);
  double radial = 0;  // mean error along the direction away from the principal point
  for (int i = 0; i < t.size(); ++i) {
    Vec2 proj;
    ASSERT_TRUE(cam.model.project(T * t.point(i), &proj));
    radial += (d->centres[i] - bias[i] - proj).dot((proj - Vec2(cam.model.cx, cam.model.cy)).normalized()) / t.size();
  }
  std::printf("mean radial centre error through the sensor: %.4f px\n", radial);
  EXPECT_LT(std::abs(radial), 0.01);
}

}  // namespace
}  // namespace vti::calib
