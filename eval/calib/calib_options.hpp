#pragma once
// Options of the circle-grid calibration (vti calibrate, docs/calibration.md).
namespace vti::calib {

struct CalibOptions {
  int min_views = 8;               ///< detected views a camera needs for its intrinsics
  int min_shared_views = 4;        ///< views a camera must share with cam0 for its pose
  double min_tilt_deg = 10.0;      ///< the most tilted view must exceed this (focal length observable)
  int bias_iterations = 3;         ///< rounds of perspective-bias correction of the circle centres
  double huber_px = 1.0;           ///< Huber threshold of the reprojection residuals
  double outlier_factor = 4.0;     ///< a view is dropped when its RMS exceeds this times the camera's median
  double outlier_min_px = 0.5;     ///< ... and this absolute RMS
  double detection_fit_px = 3.0;   ///< a detection whose homography fit RMS exceeds this is rejected
  int max_iterations = 100;        ///< Ceres iterations per solve
  double min_circle_area_px = 6.0; ///< blob detector's smallest circle area
  double detector_blur_px = 1.0;   ///< Gaussian sigma on the 8-bit detector image (not on the refinement)
  bool refine_centres = true;      ///< intensity-weighted centroids instead of the blob centres

  template <class V>
  void visit(V& v) {
    v.field("min_views", min_views, "detected views a camera needs for its intrinsics", 3, 100000);
    v.field("min_shared_views", min_shared_views, "views a camera must share with cam0 for its relative pose", 1, 100000);
    v.field("min_tilt_deg", min_tilt_deg, "the most tilted view must exceed this tilt [deg]", 0.0, 89.0);
    v.field("bias_iterations", bias_iterations, "rounds of perspective-bias correction of circle centres", 0, 20);
    v.field("huber_px", huber_px, "Huber threshold of the reprojection residuals [px]", 0.01, 100.0);
    v.field("outlier_factor", outlier_factor, "drop a view whose RMS exceeds this times the camera's median", 1.0, 1000.0);
    v.field("outlier_min_px", outlier_min_px, "... and this absolute RMS [px]", 0.0, 1000.0);
    v.field("detection_fit_px", detection_fit_px, "reject a detection whose homography fit RMS exceeds this [px]", 0.1, 1000.0);
    v.field("max_iterations", max_iterations, "Ceres iterations per solve", 1, 10000);
    v.field("min_circle_area_px", min_circle_area_px, "smallest circle area the blob detector accepts [px^2]", 1.0, 10000.0);
    v.field("detector_blur_px", detector_blur_px, "Gaussian sigma on the detector image [px]", 0.1, 20.0);
    v.field("refine_centres", refine_centres, "intensity-weighted circle centroids instead of the blob centres");
  }
};

}  // namespace vti::calib
