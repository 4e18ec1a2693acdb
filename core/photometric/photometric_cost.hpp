#pragma once
// Ceres cost functions for DSO's photometric residual of one point's 8-pixel pattern.
//
//   r_k = sqrt(w_k) * (I_t[pi(T_ct_ch * X_k(rho))] - (a_th * I_h[p_k] + b_th)),   k = 1..8
//
// then the per-pixel Huber transform (affine.hpp). X_k(rho) = K_h^-1 [p_k, 1] / rho is the host
// camera point of pattern pixel p_k at inverse depth rho (1/z in the host camera). w_k is the
// gradient weight of the host pixel (c = 50), fixed at construction. Pattern pixels whose
// projection leaves the target image contribute r = 0 with zero Jacobian (DSO drops them).
//
// Parameter blocks (see core/backend/parameter_blocks.hpp):
//   PhotometricCost:   T_w_bh (7), T_w_bt (7), rho (1), ab_host (2), ab_target (2)
//   StaticStereoCost:  rho (1), ab_host (2), ab_target (2); host and target are two cameras of the
//                      rig at the same instant, so only the fixed extrinsic T_ct_ch enters.
// Pose Jacobians are computed for the right perturbation T * Exp(delta) and lifted to the
// 7-vector by the left inverse of the manifold's PlusJacobian.
#include <ceres/sized_cost_function.h>

#include <array>
#include <memory>

#include "core/backend/tangent_cost.hpp"
#include "core/geometry/camera.hpp"
#include "core/photometric/gradient_image.hpp"
#include "core/photometric/pattern.hpp"

namespace vti::photometric {

/// What the host image contributes: fixed once the point is created.
struct HostPatch {
  Vec2 uv = Vec2::Zero();                        ///< pattern centre, level-0 pinhole pixel
  std::array<double, kPatternSize> intensity{};  ///< I_h at the pattern pixels
  std::array<double, kPatternSize> sqrt_weight{};  ///< sqrt of the gradient weight w_k: what the residual multiplies by
};

/// Reads the host patch (intensities and gradient weights) around uv.
HostPatch make_host_patch(const GradientImage& host, const Vec2& uv, double gradient_c);

/// Fixed settings of one residual.
struct PhotometricResidualSettings {
  double huber = 9.0;           ///< per-pixel Huber threshold (0..255 scale)
  double exposure_ratio = 1.0;  ///< t_target / t_host; 1 when unknown (thermal)
  bool exact_gradient = false;  ///< see interpolate(); tests only
  double border = 2.0;          ///< pixels from the image edge a projection must keep
  /// Pattern pixels whose host or target intensity is at or above this are dropped: a clipped
  /// (saturated) sensor value follows no brightness model. 0 = off (thermal: no clipping level).
  double saturation = 0.0;
};

/// Remembers where a residual's pattern centre last projected into its target image and, on
/// request, prefetches the image rows the pattern will read there. The window's evaluation is
/// bound by these scattered reads, and LM moves a projection by a fraction of a pixel per
/// iteration, so the last position is a good address a few residuals ahead.
class PatchPrefetcher {
 public:
  /// Records the pattern centre's target pixel (evaluate_pattern computes it anyway).
  void record(double u, double v) const {
    u_ = static_cast<float>(u);
    v_ = static_cast<float>(v);
  }
  void prefetch(const IntensityImage& target) const;
  /// The last recorded centre (-1, -1 before any): for tests and diagnostics.
  Vec2 last_centre() const { return Vec2(u_, v_); }

 private:
  // Written by the cost's evaluations only (the solvers never evaluate one residual in two
  // threads at once); a stale or torn value only prefetches the wrong lines.
  mutable float u_ = -1, v_ = -1;
};

/// Evaluates the pattern for a given host->target camera transform. Shared by both costs and by
/// energy evaluation outside Ceres. Outputs the 8 residuals; if `J_p` is non-null, d r_k / d p_ct
/// (8x3, one row per pixel, zero rows for dropped pixels) and d r / d rho, d r / d ab (8x2 each).
/// Returns the number of pattern pixels that projected inside. A non-null `centre` records the
/// pattern centre's target pixel for prefetching. A non-null `p_ct` receives each pixel's point in the
/// target camera (zero rows for dropped pixels), from which the pose Jacobians follow.
/// `Image` is GradientImage or IntensityImage (the same values; see gradient_image.hpp).
using PatternJacobian3 = Eigen::Matrix<double, 8, 3, Eigen::RowMajor>;
using PatternJacobian2 = Eigen::Matrix<double, 8, 2, Eigen::RowMajor>;
template <class Image>
int evaluate_pattern(const HostPatch& patch, const CameraModel& K_host, const CameraModel& K_target, const Image& target,
                     const SE3& T_ct_ch, double rho, const double* ab_host, const double* ab_target,
                     const PhotometricResidualSettings& s, double* residuals, PatternJacobian3* J_p, double* J_rho,
                     PatternJacobian2* J_ab_host, PatternJacobian2* J_ab_target, const PatchPrefetcher* centre = nullptr,
                     PatternJacobian3* p_ct = nullptr);


/// What every PhotometricCost between one host camera and one target camera shares. Held once per
/// camera pairing rather than in each residual: the window evaluates ~10k residuals per pass and
/// each one's own data then stays within four cache lines.
struct PhotometricCameraPair {
  CameraModel K_host, K_target;
  SE3 T_b_ch;  ///< host camera in its body frame
  SE3 T_ct_b;  ///< body frame in the target camera
  PhotometricResidualSettings settings;
  static std::shared_ptr<const PhotometricCameraPair> make(const CameraModel& K_host, const CameraModel& K_target,
                                                           const SE3& T_b_ch, const SE3& T_b_ct,
                                                           const PhotometricResidualSettings& settings);
};

/// The same for StaticStereoCost: two cameras of the rig at one instant.
struct StereoCameraPair {
  CameraModel K_host, K_target;
  SE3 T_ct_ch;
  PhotometricResidualSettings settings;
};

class PhotometricCost : public ceres::SizedCostFunction<8, 7, 7, 1, 2, 2>, public backend::TangentJacobianCost {
 public:
  /// Host camera h of body frame bh, target camera t of body frame bt. Images are pinhole.
  PhotometricCost(const HostPatch& patch, const CameraModel& K_host, const CameraModel& K_target,
                  const IntensityImage& target, const SE3& T_b_ch, const SE3& T_b_ct,
                  const PhotometricResidualSettings& settings);
  PhotometricCost(const HostPatch& patch, std::shared_ptr<const PhotometricCameraPair> cameras,
                  const IntensityImage& target);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  /// Pose Jacobians 8x6 (tangent) instead of 8x7.
  bool EvaluateTangent(double const* const* parameters, double* residuals, double** jacobians) const override;
  void Prefetch() const override { prefetcher_.prefetch(target_); }
  int FootprintBytes() const override { return sizeof(*this); }
  /// The residual sees the poses only through T_bt_bh: d r / d target = -(d r / d host) Adj(T_bh_bt).
  bool HasRelativePoseMap() const override { return true; }
  void RelativePoseMap(const double* pose_host, const double* pose_target, double* M) const override;
  const PatchPrefetcher& prefetcher() const { return prefetcher_; }

 private:
  bool evaluate(double const* const* parameters, double* residuals, double** jacobians, bool tangent) const;
  HostPatch patch_;
  std::shared_ptr<const PhotometricCameraPair> cams_;
  IntensityImage target_;
  PatchPrefetcher prefetcher_;
};

class StaticStereoCost : public ceres::SizedCostFunction<8, 1, 2, 2>, public backend::TangentJacobianCost {
 public:
  StaticStereoCost(const HostPatch& patch, const CameraModel& K_host, const CameraModel& K_target,
                   const IntensityImage& target, const SE3& T_ct_ch, const PhotometricResidualSettings& settings);
  StaticStereoCost(const HostPatch& patch, std::shared_ptr<const StereoCameraPair> cameras, const IntensityImage& target);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  /// No pose blocks: the tangent Jacobians are the ambient ones.
  bool EvaluateTangent(double const* const* parameters, double* residuals, double** jacobians) const override {
    return Evaluate(parameters, residuals, jacobians);
  }
  void Prefetch() const override { prefetcher_.prefetch(target_); }
  int FootprintBytes() const override { return sizeof(*this); }

 private:
  HostPatch patch_;
  std::shared_ptr<const StereoCameraPair> cams_;
  IntensityImage target_;
  PatchPrefetcher prefetcher_;
};

/// Tangent (right-perturbation) Jacobian r x 6 -> ambient r x 7 for a [t, q xyzw] pose block:
/// multiplies by the left inverse of PlusJacobian = [[R, 0], [0, 0.5 * Q(q) * [I; 0]]].
void lift_pose_jacobian_rows(const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>>& tangent,
                             const double* pose, double* ambient_rowmajor);

}  // namespace vti::photometric
