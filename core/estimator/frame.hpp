#pragma once
// Frames as the estimator sees them: the input frame set (raw images of the cameras in use at
// one trigger instant) and its preprocessed form (intensity pyramids on undistorted pinhole
// images), shared read-only between the tracking and the window threads.
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "core/common/time.hpp"
#include "core/photometric/image_pyramid.hpp"
#include "core/photometric/intensity.hpp"

namespace vti::estimator {

/// Raw images in the order of SensorOptions::cameras (8- or 16-bit; grey or colour, colour is
/// converted to grey in preprocessing; `vti run` delivers grey); an empty Mat = no image from
/// that camera (a thermal frame lost to a NUC).
struct FrameSet {
  Timestamp t_ns = 0;
  std::vector<cv::Mat> images;
};

struct PreparedCamera {
  bool valid = false;   ///< false: missing or frozen image
  bool frozen = false;  ///< the image repeated the previous one (NUC freeze)
  /// Built for camera 0 on the tracking thread; for the other cameras only when the frame becomes
  /// a keyframe, on the window thread (only keyframes use them), from `raw`.
  photometric::ImagePyramid pyramid;
  cv::Mat raw;  ///< the raw image while its pyramid is still to be built
  photometric::IntensityWindow window;  ///< the stream's fixed TIR window the pyramid uses (unset: per frame)
  /// The raw image itself, kept for what a keyframe derives from it besides the pyramid (SRW
  /// weights, the matcher's pair, the map export's host pixels); it shares the decoder's buffer.
  cv::Mat source;
  bool pyramid_pending() const { return valid && !raw.empty(); }
};

struct PreparedFrame {
  Timestamp t_ns = 0;
  std::vector<PreparedCamera> cams;
  bool usable() const { return !cams.empty() && cams[0].valid; }
  bool stereo_usable() const { return cams.size() > 1 && cams[0].valid && cams[1].valid; }
  /// Camera c has a live image (not missing, not frozen).
  bool valid(size_t c) const { return c < cams.size() && cams[c].valid; }
};

using PreparedFramePtr = std::shared_ptr<const PreparedFrame>;
/// A frame whose secondary cameras' pyramids may still be built (see PreparedCamera::raw).
using PendingFramePtr = std::shared_ptr<PreparedFrame>;

}  // namespace vti::estimator
