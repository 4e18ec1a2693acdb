#pragma once
// Outputs of the calibration: the RGB-TIR epipolar error, the epipolar-line figure (the paper's
// Fig. 5), the camchain, and the comparison with a true calibration.
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/geometry/calibration.hpp"
#include "core/io/dataset.hpp"
#include "eval/calib/types.hpp"

namespace vti::calib {

/// A rig to evaluate epipolar geometry under: per label its model and pose relative to the reference.
using RigGeometry = std::map<std::string, std::pair<CameraModel, SE3>>;
RigGeometry estimated_geometry(const std::vector<CameraData>& cams);
/// The same from a calibration file's cameras, relative to `ref`.
RigGeometry calibration_geometry(const Calibration& calib, const std::vector<std::string>& labels);

/// Distances [px, in the TIR camera's undistorted image] of TIR grid points to the epipolar lines of
/// their RGB counterparts, over every used view both cameras saw; per RGB-TIR pair.
nlohmann::json epipolar_errors(const std::vector<CameraData>& cams, const RigGeometry& rig);

/// Writes the RGB image and the TIR image (Fieldscale) of one shared view side by side, both
/// undistorted, with the RGB grid points and their epipolar lines in the TIR image. Returns the
/// view's stamp, or -1 when the pair shares no view.
int64_t write_epipolar_figure(const std::string& png, const io::Dataset& ds, const std::vector<CameraData>& cams,
                              const RigGeometry& rig, const std::string& rgb, const std::string& tir);

/// The input calibration with the estimated intrinsics, and each camera's T_b_c re-derived from
/// the reference camera's input T_b_c and the estimated relative pose (the camera-IMU extrinsic
/// of the rig is not observable from the board and keeps its input value).
Calibration output_calibration(const Calibration& input, const std::vector<CameraData>& cams);

/// The tolerances: focal 0.2 %, principal point 1 px, baseline 2 mm, relative rotation
/// 0.05 deg, RMS 0.3 px (RGB) / 0.5 px (TIR). rms: per label. *passed: every item passed.
nlohmann::json check_calibration(const Calibration& estimate, const std::map<std::string, double>& rms,
                                 const Calibration& truth, const std::vector<std::string>& labels, bool* passed);

}  // namespace vti::calib
