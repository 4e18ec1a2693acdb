#pragma once
// The cameras in use as streams: each has its label, modality, bit depth and role in the
// configuration, its pinhole model after undistortion and its extrinsics, and owns how its raw
// images become what the estimator consumes (the tracking pyramid; an 8-bit image for matching).
// The rig is immutable once built and shared by the frontend and the window thread.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/estimator/options.hpp"
#include "core/geometry/calibration.hpp"
#include "core/imu/preintegration.hpp"
#include "core/photometric/image_pyramid.hpp"
#include "core/photometric/undistorter.hpp"
#include "core/thermal/fieldscale.hpp"

namespace vti::estimator {

/// What a camera does in the configuration. The first camera listed hosts the map; a second one
/// of the same modality is its static stereo partner, one of the other modality a cross-modal
/// partner (RGB-TIR), which gives no photometric stereo residual.
enum class CameraRole { kHost, kStereoPartner, kCrossModalPartner };
const char* to_string(CameraRole r);

struct CameraStream {
  std::string label;
  CameraRole role = CameraRole::kHost;
  /// Hosts window points (photometric residuals in this camera): the host always, a cross-modal
  /// partner unless its residuals are off; a stereo partner is only a static-stereo target.
  bool hosts_points = true;
  CameraModel K;  ///< pinhole, level 0
  SE3 T_b_c;
  Modality modality = Modality::kRgb;
  int bit_depth = 8;
  photometric::Undistorter undistorter;
  photometric::IntensityOptions intensity;

  /// The tracking image: RGB grey intensity or TIR counts (photometric::to_intensity, through
  /// `window` when it is set), undistorted, as a pyramid. Const and thread-safe.
  photometric::ImagePyramid pyramid(const cv::Mat& raw, const photometric::IntensityWindow& window = {}) const;
  /// The stream's fixed TIR window from this frame (unset for RGB or a per-frame mapping).
  photometric::IntensityWindow fixed_window(const cv::Mat& raw) const;
  /// The matcher's 8-bit image of a raw frame: thermal counts through the stream's Fieldscale
  /// (the caller keeps one per stream: it holds the fields' state), RGB as grey.
  cv::Mat matching_image(const cv::Mat& raw, thermal::Fieldscale& fieldscale) const;
};

/// Frame-to-frame repetition of one stream's raw image. A thermal camera repeats its last frame
/// during a NUC, and a stuck driver repeats any camera's: an (almost) identical image is not a
/// new measurement and must not pull the pose towards "no motion". One per stream, owned by the
/// thread that feeds frames.
class RepeatDetector {
 public:
  explicit RepeatDetector(double threshold) : threshold_(threshold) {}
  /// True when `raw` repeats the last new image (mean |diff| per channel <= threshold); a new image
  /// becomes the reference for the next call.
  bool repeats(const cv::Mat& raw);

 private:
  double threshold_;
  cv::Mat last_;
};

struct Rig {
  std::vector<CameraStream> cams;
  imu::ImuNoise noise;
  /// A same-modality stereo partner at index 1 (static stereo residuals, stereo start).
  bool stereo() const { return cams.size() > 1 && cams[1].role == CameraRole::kStereoPartner; }
  /// A cross-modal partner at index 1 (RGB host + TIR): two photometric streams, metric priors.
  bool cross() const { return cams.size() > 1 && cams[1].role == CameraRole::kCrossModalPartner; }
  /// Monocular photometry: the window's new points are immature points traced over later frames
  /// (no same-modality stereo partner), in every camera that hosts points.
  bool traced() const { return !stereo(); }
  /// Cameras that host window points: each one's share of window.max_points_per_keyframe.
  int hosting_cameras() const {
    int n = 0;
    for (const auto& c : cams) n += c.hosts_points;
    return n;
  }
  /// T_c1_c0: the second camera seen from the host camera.
  SE3 T_c1_c0() const { return cams[1].T_b_c.inverse() * cams[0].T_b_c; }
};

/// Builds the streams named by `sensors.cameras` (any of the calibration's cameras, 1 to 4) and
/// gives each its role. Runs: one camera, a same-modality pair, or an RGB host with a TIR partner.
/// Throws a vti::Error naming `sensors.cameras` for a missing camera or a configuration this
/// estimator cannot run.
/// `partner_residuals` off: a cross-modal partner hosts no points (cross.tir_residuals).
Rig make_rig(const Calibration& calib, const SensorOptions& sensors, const photometric::IntensityOptions& intensity,
             double noise_scale = 1.0, bool partner_residuals = true);

}  // namespace vti::estimator
