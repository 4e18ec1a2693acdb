#pragma once
// Ray casting of the scene for one camera. Rays come from the camera model's own unproject
// (so distortion matches the estimator exactly); primitives are culled and binned per 16x16
// tile each frame by their bounds in normalised image coordinates, and tested nearest-first.
#include <opencv2/core.hpp>
#include <vector>

#include "core/geometry/calibration.hpp"
#include "sequences/materials.hpp"
#include "sequences/scene.hpp"

namespace vti::sequences {

/// What one camera saw at one instant, before the sensor model.
struct RenderOutput {
  cv::Mat radiance;  ///< CV_32FC3 linear RGB (RGB cameras) or CV_32FC1 radiometric signal (TIR)
  cv::Mat depth;     ///< CV_32F Z-depth [m] along the optical axis of the pixel centre; 0 = sky
  cv::Mat prim;      ///< CV_32S primitive index per pixel centre (-1 ground, -2 sky)
  int supersampled_pixels = 0;
};

/// FLIR-style Planck response: signal = R / (exp(B / T) - F) (without the offset O).
struct Radiometry {
  double R = 364058.0, B = 1428.0, F = 1.0, O = -228.0;  ///< from the FFF in ../shared/data
  double signal(double t_k) const { return R / (std::exp(B / t_k) - F); }
  /// d(signal)/dT [counts/K]
  double slope(double t_k) const {
    const double e = std::exp(B / t_k);
    return R * B * e / (t_k * t_k * (e - F) * (e - F));
  }
  /// The same model in FLIR's form (R1 = R, R2 = 1), as the calibration states it: TirSensor's
  /// counts are signal + O before gain, offset patterns and noise.
  PlanckRadiometry planck() const { return {R, 1.0, B, F, O}; }
};

class CameraRenderer {
 public:
  explicit CameraRenderer(const CameraCalibration& cam);

  /// Renders at pose T_w_c. RGB cameras get adaptive 2x2 supersampling at edges when asked.
  void render(const Scene& scene, const LightingContext& lighting, const SE3& T_w_c, bool supersample,
              RenderOutput* out) const;

  /// Casts one ray (camera frame direction with z = 1) and returns the nearest hit, testing every
  /// primitive (no binning): the reference for tests.
  static bool trace_brute(const Scene& scene, const Vec3& o_w, const Vec3& d_w, Hit* hit);

  const CameraCalibration& camera() const { return cam_; }
  static constexpr int kTile = 16;

 private:
  struct FrameBins;
  void bin(const Scene& scene, const SE3& T_w_c, FrameBins* bins) const;
  Vec2 ray_at(double u, double v) const;  // bilinear in the ray table

  CameraCalibration cam_;
  bool thermal_;
  int w_, h_, tiles_x_, tiles_y_;
  std::vector<float> rx_, ry_;                  // normalised ray per pixel (z = 1)
  std::vector<Eigen::Vector4f> tile_rect_;      // xmin, xmax, ymin, ymax of each tile's rays
  Eigen::Vector4f image_rect_{1e9f, -1e9f, 1e9f, -1e9f};  // their union
};

/// Intersects one primitive; true with hit->t in (t_min, hit->t) updated when nearer.
bool intersect(const Primitive& p, const Vec3& o, const Vec3& d, double t_min, Hit* hit);

}  // namespace vti::sequences
