#include "sequences/rig.hpp"

#include <cmath>

#include "sequences/render.hpp"

namespace vti::sequences {

namespace {
constexpr double kDeg = M_PI / 180.0;

CameraCalibration camera(const std::string& label, Modality modality, const Vec3& offset_c0,
                         const Vec3& small_rot_deg, double image_scale) {
  CameraCalibration c;
  c.label = label;
  c.modality = modality;
  c.bit_depth = modality == Modality::kRgb ? 8 : 14;
  c.rate_hz = 25.0;
  CameraModel m;
  if (modality == Modality::kRgb) {
    // Blackfly-class 640x512 with a 70 deg horizontal field of view and mild barrel distortion.
    m.width = kRgbWidth, m.height = kRgbHeight;
    m.fx = 458.0, m.fy = 457.2;
    m.cx = 321.3 + (label == "cam1" ? -1.1 : 0.0), m.cy = 254.1 + (label == "cam1" ? 0.8 : 0.0);
    m.distortion = Distortion::kRadtan;
    m.coeffs = {-0.062, 0.011, 2.1e-4, -1.4e-4};
  } else {
    // FLIR A65 (640x512, 17 um pitch) with a 13 mm lens: 45 x 37 deg, modelled as equidistant.
    m.width = kTirWidth, m.height = kTirHeight;
    m.fx = 763.0, m.fy = 763.0;
    m.cx = 318.2 + (label == "cam3" ? 1.4 : 0.0), m.cy = 257.3 + (label == "cam3" ? -0.9 : 0.0);
    m.distortion = Distortion::kEquidistant;
    m.coeffs = {0.021, -0.004, 0.0, 0.0};
    c.radiometric = Radiometry{}.planck();
  }
  c.model = image_scale == 1.0 ? m : m.scaled(image_scale);
  c.model.width = static_cast<int>(std::lround(m.width * image_scale));
  c.model.height = static_cast<int>(std::lround(m.height * image_scale));

  // Camera axes in the body frame: optical axis z along body x (forward), x right, y down.
  Mat3 R_b_cnom;
  R_b_cnom << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  const Mat3 R_small = (Eigen::AngleAxisd(small_rot_deg.z() * kDeg, Vec3::UnitZ()) *
                        Eigen::AngleAxisd(small_rot_deg.y() * kDeg, Vec3::UnitY()) *
                        Eigen::AngleAxisd(small_rot_deg.x() * kDeg, Vec3::UnitX()))
                           .toRotationMatrix();
  const Vec3 p_b_c0(0.10, 0.15, 0.05);  // cam0 sits left of and slightly above the IMU
  c.T_b_c = SE3(R_b_cnom * R_small, p_b_c0 + R_b_cnom * offset_c0);
  return c;
}
}  // namespace

Calibration make_rig(double image_scale, const ImuNoise& noise) {
  Calibration calib;
  calib.cameras.push_back(camera("cam0", Modality::kRgb, Vec3(0, 0, 0), Vec3(0.0, 0.0, 0.0), image_scale));
  calib.cameras.push_back(camera("cam1", Modality::kRgb, Vec3(0.30, 0, 0), Vec3(0.21, -0.34, 0.12), image_scale));
  calib.cameras.push_back(camera("cam2", Modality::kThermal, Vec3(-0.15, -0.26, 0), Vec3(-0.45, 0.28, -0.17),
                                 image_scale));
  calib.cameras.push_back(camera("cam3", Modality::kThermal, Vec3(0.15, -0.26, 0), Vec3(0.33, 0.52, 0.24),
                                 image_scale));
  calib.imu.gyro_noise_density = noise.gyro_noise_density;
  calib.imu.gyro_random_walk = noise.gyro_random_walk;
  calib.imu.accel_noise_density = noise.accel_noise_density;
  calib.imu.accel_random_walk = noise.accel_random_walk;
  calib.imu.rate_hz = noise.rate_hz;
  calib.imu.gravity_magnitude = noise.gravity;
  return calib;
}

}  // namespace vti::sequences
