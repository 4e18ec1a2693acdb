#include "eval/landscape/synthetic_pair.hpp"

#include <cmath>
#include <random>
#include <vector>

namespace vti::landscape {

namespace {

// Sum of random plane waves over the wall coordinates (s, t) [m]: smooth, multi-scale texture.
struct Texture {
  struct Wave {
    double ks, kt, phase, amp;
  };
  std::vector<Wave> waves;
  Texture(std::mt19937& rng, int n, double min_wavelength, double max_wavelength) {
    std::uniform_real_distribution<double> u(0, 1);
    for (int i = 0; i < n; ++i) {
      const double lambda = min_wavelength * std::pow(max_wavelength / min_wavelength, u(rng));
      const double dir = 2 * M_PI * u(rng);
      const double k = 2 * M_PI / lambda;
      waves.push_back({k * std::cos(dir), k * std::sin(dir), 2 * M_PI * u(rng), std::sqrt(lambda)});
    }
  }
  double operator()(double s, double t) const {
    double v = 0, norm = 0;
    for (const Wave& w : waves) {
      v += w.amp * std::sin(w.ks * s + w.kt * t + w.phase);
      norm += w.amp;
    }
    return v / norm * 2.5;  // roughly [-1, 1]
  }
};

// Wall: body-x = d + 0.15 * body-y, in the world (host body = world).
struct Wall {
  double d;
  bool intersect(const Vec3& origin, const Vec3& dir, Vec3* p) const {
    // n . X = d with n = (1, -0.15, 0)
    const Vec3 n(1.0, -0.15, 0.0);
    const double den = n.dot(dir);
    if (std::abs(den) < 1e-9) return false;
    const double t = (d - n.dot(origin)) / den;
    if (t <= 0) return false;
    *p = origin + t * dir;
    return true;
  }
};

SE3 forward_camera(const Vec3& t_b_c) {
  // Camera z along body x, camera x along -body y, camera y along -body z.
  Mat3 R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return SE3(R, t_b_c);
}

void render(const CameraModel& cam, const SE3& T_w_c, const Wall& wall, const Texture& tex, double offset,
            double gain, double noise, std::mt19937& rng, int type, cv::Mat* image, cv::Mat* depth) {
  std::normal_distribution<double> n(0.0, noise);
  *image = cv::Mat(cam.height, cam.width, type);
  if (depth) *depth = cv::Mat(cam.height, cam.width, CV_32F, cv::Scalar(0));
  const SE3 T_c_w = T_w_c.inverse();
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      Vec3 ray;
      cam.unproject(Vec2(u, v), &ray);
      Vec3 p;
      double value = offset;
      if (wall.intersect(T_w_c.translation(), T_w_c.so3() * ray, &p)) {
        value = offset + gain * tex(p.y(), p.z());
        if (depth) depth->at<float>(v, u) = static_cast<float>((T_c_w * p).z());
      }
      value += n(rng);
      if (type == CV_8U) image->at<uint8_t>(v, u) = cv::saturate_cast<uint8_t>(value);
      else image->at<uint16_t>(v, u) = cv::saturate_cast<uint16_t>(value);
    }
}

}  // namespace

PairInput make_synthetic_pair(const SyntheticPairOptions& o) {
  std::mt19937 rng(o.seed);
  CameraModel cam;
  cam.width = o.width;
  cam.height = o.height;
  cam.fx = cam.fy = o.focal;
  cam.cx = (o.width - 1) / 2.0;
  cam.cy = (o.height - 1) / 2.0;
  const Texture rgb_tex(rng, 40, 0.04, 1.0);
  const Texture tir_tex(rng, 25, 0.12, 2.0);  // thermal: smoother, blobbier
  const Wall wall{o.wall_distance};
  PairInput pair;
  pair.T_w_bh = SE3();
  pair.T_w_bt = SE3(Quat(Eigen::AngleAxisd(o.target_yaw_deg * M_PI / 180.0, Vec3::UnitZ())), o.target_translation);
  pair.target_t_ns = 80'000'000;
  pair.rgb.camera = pair.tir.camera = cam;
  pair.rgb.T_b_c = forward_camera(Vec3(0, 0, 0));
  pair.tir.T_b_c = forward_camera(Vec3(0, -0.3, 0));
  pair.rgb.bit_depth = 8;
  pair.tir.bit_depth = 14;
  // The target RGB frame is 10% brighter: the z-scoring must absorb it.
  render(cam, pair.T_w_bh * pair.rgb.T_b_c, wall, rgb_tex, 125, 80, o.rgb_noise, rng, CV_8U, &pair.rgb.host_raw,
         &pair.rgb.host_depth);
  render(cam, pair.T_w_bt * pair.rgb.T_b_c, wall, rgb_tex, 137, 88, o.rgb_noise, rng, CV_8U, &pair.rgb.target_raw,
         nullptr);
  const double tir_gain = o.tir_noise_only ? 0.0 : o.tir_contrast_counts;
  render(cam, pair.T_w_bh * pair.tir.T_b_c, wall, tir_tex, o.tir_mean_counts, tir_gain, o.tir_noise_counts, rng,
         CV_16U, &pair.tir.host_raw, &pair.tir.host_depth);
  render(cam, pair.T_w_bt * pair.tir.T_b_c, wall, tir_tex, o.tir_mean_counts + 30, tir_gain, o.tir_noise_counts,
         rng, CV_16U, &pair.tir.target_raw, nullptr);
  return pair;
}

}  // namespace vti::landscape
