#pragma once
// The calibration's working data: per camera its detected views, per frame the board pose.
#include <map>
#include <string>
#include <vector>

#include "core/geometry/calibration.hpp"

namespace vti::calib {

struct View {
  int frame = 0;                 ///< frame index (same stamp in every camera)
  int64_t t_ns = 0;
  std::vector<Vec2> measured;    ///< detected centres (area centroids)
  std::vector<Vec2> obs;         ///< measured minus the perspective bias (the adjustment's input)
  SE3 T_c_board;                 ///< this camera's initial board pose (from its own intrinsics)
  bool used = true;
  std::string dropped;           ///< why the view was dropped (empty: used)
  double rms_px = 0;             ///< reprojection RMS after the last solve
  double tilt_deg = 0;           ///< board normal against the optical axis (initial estimate)
};

struct CameraData {
  std::string label;
  Modality modality = Modality::kRgb;
  Distortion model = Distortion::kRadtan;
  CameraModel estimate;          ///< width/height from the images; intrinsics estimated
  std::vector<View> views;       ///< detected views
  int frames = 0;                ///< frames the camera has
  std::map<std::string, int> rejected;  ///< detection failures by reason
  std::vector<std::pair<int64_t, std::string>> failures;  ///< stamp and reason of each failed frame
  SE3 T_c_ref;                   ///< pose relative to the reference camera (identity for it)
  double rms_px = 0;             ///< over used views
  int used_views() const;
};

/// Board poses in the reference camera, by frame.
using BoardPoses = std::map<int, SE3>;

}  // namespace vti::calib
