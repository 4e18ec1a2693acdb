#include "tests/baselines/synthetic_sequence.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/io/asl.hpp"
#include "core/io/image_io.hpp"
#include "core/io/kalibr.hpp"
#include "core/io/tum.hpp"

namespace fs = std::filesystem;

namespace vti::test {

namespace {
CameraCalibration make_camera(const std::string& label, int k, bool tir) {
  CameraCalibration c;
  c.label = label;
  c.model.width = 64;
  c.model.height = 48;
  c.model.fx = 50.0 + 1.25 * k;
  c.model.fy = 51.0 + 1.5 * k;
  c.model.cx = 31.5 + 0.25 * k;
  c.model.cy = 23.5 - 0.125 * k;
  c.model.distortion = tir ? Distortion::kEquidistant : Distortion::kRadtan;
  c.model.coeffs = {-0.01 * (k + 1), 0.002 * (k + 1), 0.0003 * (k + 1), -0.0001 * (k + 1)};
  // Cameras look forward (z_c = x_b), mounted along y with a 0.3 m baseline per pair.
  Mat3 R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  const Mat3 tweak = so3::exp(Vec3(0.01 * k, -0.02 * k, 0.005 * k));
  c.T_b_c = SE3(R * tweak, Vec3(0.05 + 0.01 * k, (k % 2 ? -0.15 : 0.15), 0.02 * k));
  c.modality = tir ? Modality::kThermal : Modality::kRgb;
  c.bit_depth = tir ? 14 : 8;
  c.rate_hz = 25.0;
  c.time_offset_ns = 0;
  return c;
}

SE3 gt_pose(double t) {
  const Vec3 p(1.0 * t, 0.2 * std::sin(t), 0.05 * t);
  return SE3(so3::exp(Vec3(0.02 * std::sin(t), 0.0, 0.3 * t)), p);
}
}  // namespace

SyntheticSequence write_synthetic_sequence(const std::string& root, int frames) {
  SyntheticSequence s;
  s.root = root;
  fs::create_directories(root);
  const int64_t t0 = 1403636579763555584LL;
  const int64_t dt = 40'000'000;  // 25 Hz
  for (int k = 0; k < 4; ++k) s.calib.cameras.push_back(make_camera("cam" + std::to_string(k), k, k >= 2));
  s.calib.imu.accel_noise_density = 2.1e-3;
  s.calib.imu.accel_random_walk = 8.5e-5;
  s.calib.imu.gyro_noise_density = 1.7e-4;
  s.calib.imu.gyro_random_walk = 2.2e-5;
  s.calib.imu.rate_hz = 200.0;
  io::write_kalibr(root + "/calib/camchain-imucam.yaml", root + "/calib/imu.yaml", s.calib);

  for (int i = 0; i < frames; ++i) s.stamps.push_back(t0 + i * dt);
  for (int i = 0; i < frames; ++i)
    if (i != 10 && i != 11) s.tir_stamps.push_back(t0 + i * dt);

  for (int k = 0; k < 4; ++k) {
    const bool tir = k >= 2;
    const std::string dir = root + "/mav0/cam" + std::to_string(k);
    std::vector<ImageRecord> recs;
    for (const int64_t t : (tir ? s.tir_stamps : s.stamps)) {
      const int i = static_cast<int>((t - t0) / dt);
      cv::Mat img;
      if (tir) {
        img = cv::Mat(48, 64, CV_16UC1);
        for (int r = 0; r < 48; ++r)
          for (int c = 0; c < 64; ++c) img.at<uint16_t>(r, c) = static_cast<uint16_t>(7000 + 10 * c + 5 * r + 3 * ((i + k) % 7));
      } else {
        img = cv::Mat(48, 64, CV_8UC3);
        for (int r = 0; r < 48; ++r)
          for (int c = 0; c < 64; ++c) img.at<cv::Vec3b>(r, c) = cv::Vec3b((c * 4 + i) % 256, (r * 5) % 256, (c + r + k) % 256);
      }
      const std::string name = std::to_string(t) + ".png";
      io::write_png(dir + "/data/" + name, img);
      recs.push_back({t, dir + "/data/" + name});
    }
    io::write_camera_csv(dir + "/data.csv", recs);
  }

  std::vector<ImuSample> imu;
  for (int64_t t = t0 - 100'000'000; t <= s.stamps.back() + 100'000'000; t += 5'000'000) {
    ImuSample m;
    m.t_ns = t;
    m.gyro = Vec3(0.001, -0.002, 0.3);
    m.accel = Vec3(0.01 * std::sin(1e-9 * static_cast<double>(t - t0)), 0.02, 9.81);
    imu.push_back(m);
  }
  io::write_imu_csv(root + "/mav0/imu0/data.csv", imu);

  std::vector<GroundTruthState> gt;
  Trajectory lidar;
  for (const int64_t t : s.stamps) {
    GroundTruthState g;
    g.t_ns = t;
    g.T_w_b = gt_pose(1e-9 * static_cast<double>(t - t0));
    gt.push_back(g);
    lidar.push_back({t, g.T_w_b});
  }
  io::write_asl_groundtruth(root + "/mav0/state_groundtruth_estimate0/data.csv", gt);
  fs::create_directories(root + "/mav0/lidar_gt");
  io::write_tum(root + "/mav0/lidar_gt/data.tum", lidar);
  std::ofstream(root + "/sequence.json") << "{\"name\": \"SYNTH\"}\n";
  return s;
}

}  // namespace vti::test
