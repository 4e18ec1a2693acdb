#pragma once
// Monocular visual bootstrap: an up-to-scale relative pose between the first frame and a later
// one. Corners of the first frame are tracked frame to frame (pyramidal Lucas-Kanade); the
// rotation between the two views comes from the gyro, so only the translation direction is
// unknown. Each correspondence gives one linear constraint t . ((R x0) x x1) = 0; two of them
// fix t, so a 2-point RANSAC finds it, and the sign is the one that puts the points in front of
// both cameras. It is ready once the rotation-compensated median flow (the parallax) is large
// enough for depth; the estimator then traces its pixels along the epipolar lines of that pose.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/common/time.hpp"
#include "core/geometry/camera.hpp"
#include "core/geometry/lie.hpp"

namespace vti::init {

struct VisualBootstrapOptions {
  int max_corners = 400;             ///< corners detected in the first frame
  double corner_quality = 0.01;      ///< Shi-Tomasi quality level (relative to the best corner)
  double min_corner_distance_px = 10.0;
  int lk_window_px = 21;             ///< Lucas-Kanade window side
  int lk_levels = 3;                 ///< Lucas-Kanade pyramid levels above the image
  /// Restart when fewer corners survive (at 320x256 about 50 of the first frame's corners are
  /// left by the time a forward motion has the parallax).
  int min_tracked = 30;
  /// Median rotation-compensated flow needed for a two-view pose, as an angle (flow / focal
  /// length) so one value suits every resolution. A forward-moving camera builds parallax slowly:
  /// 15 px (1.9 deg at f = 458 px) took 2.1 s on quick DAY-OUT, past the acceleration the IMU
  /// initialisation needs for scale; 10 px (1.25 deg) took 1.8 s.
  double min_parallax_deg = 1.25;
  int ransac_iterations = 200;
  double ransac_threshold_px = 1.0;  ///< epipolar distance of an inlier
  double min_inlier_fraction = 0.7;  ///< of the tracked corners
  double max_duration_s = 3.0;       ///< restart from a new first frame after this long
  template <class V>
  void visit(V& v) {
    v.field("max_corners", max_corners, "corners detected in the first frame", 10, 10000);
    v.field("corner_quality", corner_quality, "Shi-Tomasi quality level", 1e-4, 1.0);
    v.field("min_corner_distance_px", min_corner_distance_px, "minimum distance between corners [px]", 1.0, 100.0);
    v.field("lk_window_px", lk_window_px, "Lucas-Kanade window side [px]", 5, 101);
    v.field("lk_levels", lk_levels, "Lucas-Kanade pyramid levels", 0, 8);
    v.field("min_tracked", min_tracked, "restart when fewer corners are tracked", 8, 10000);
    v.field("min_parallax_deg", min_parallax_deg, "median rotation-compensated flow for the two-view pose [deg]", 0.01, 30.0);
    v.field("ransac_iterations", ransac_iterations, "2-point RANSAC iterations", 1, 100000);
    v.field("ransac_threshold_px", ransac_threshold_px, "inlier epipolar distance [px]", 0.1, 50.0);
    v.field("min_inlier_fraction", min_inlier_fraction, "inliers needed, fraction of the tracked corners", 0.0, 1.0);
    v.field("max_duration_s", max_duration_s, "restart the bootstrap after this long [s]", 0.1, 100.0);
  }
};

/// Translation direction (unit, sign by cheirality) of the second camera given the rotation
/// R_1_0 and normalised image points x0 (first view), x1 (second view): x1 ~ R_1_0 x0 / z + t.
/// `inliers` receives the RANSAC inlier mask. False when no consistent direction is found.
bool translation_from_known_rotation(const std::vector<Vec2>& x0, const std::vector<Vec2>& x1, const Mat3& R_1_0,
                                     double focal_px, const VisualBootstrapOptions& o, Vec3* t_1_0,
                                     std::vector<bool>* inliers);

class VisualBootstrap {
 public:
  VisualBootstrap(const CameraModel& K, const VisualBootstrapOptions& o) : K_(K), o_(o) {}
  enum class State { kIdle, kTracking, kReady };
  struct Result {
    State state = State::kIdle;
    SE3 T_1_0;                 ///< current camera from first camera, |t| = 1 (when kReady)
    int tracked = 0, inliers = 0;
    double parallax_px = 0;
    /// Inverse depths (unit baseline) of the inlier corners: the range to search along the lines.
    std::vector<double> rho;
    std::string message;
  };
  /// Starts from a new first frame (8-bit or float grey, undistorted pinhole).
  void start(const cv::Mat& image, Timestamp t_ns);
  /// Tracks the corners into the next frame; R_1_0 is the gyro rotation from the first camera.
  Result add_frame(const cv::Mat& image, const Mat3& R_1_0);
  bool started() const { return started_; }
  void stop() { started_ = false; }
  Timestamp start_t() const { return t0_; }

 private:
  CameraModel K_;
  VisualBootstrapOptions o_;
  bool started_ = false;
  Timestamp t0_ = 0;
  cv::Mat prev_;
  std::vector<cv::Point2f> first_, current_;
};

}  // namespace vti::init
