#pragma once
// vti calibrate: cross-spectral rig calibration from a heated circle-grid sequence
// (docs/calibration.md). Detection (detect.hpp), checks (collect.hpp), per-camera intrinsics and
// the joint adjustment (adjust.hpp) with the perspective-bias correction of the circle centres
// (bias.hpp), then the outputs (report.hpp): camchain.yaml, report.json, the epipolar figure.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/common/log.hpp"
#include "core/geometry/calibration.hpp"
#include "eval/calib/calib_options.hpp"

namespace vti::calib {

enum class CameraModelChoice { kByModality, kRadtan, kEquidistant };

/// "pinhole-radtan", "pinhole-equi"; throws vti::Error naming the value otherwise.
CameraModelChoice parse_model(const std::string& name);

struct CalibRequest {
  std::string sequence_dir;              ///< holds calib/target.yaml and the images
  std::string out_dir;
  std::vector<std::string> cameras;      ///< the first is the reference; empty = every camera
  CameraModelChoice model = CameraModelChoice::kByModality;  ///< by modality: radtan RGB, equidistant TIR
  std::string check_calib;               ///< a true camchain to compare with (empty: none)
  CalibOptions options;
  bool quiet = false;
};

struct CalibResult {
  Calibration calibration;  ///< as written to camchain.yaml
  nlohmann::json report;    ///< as written to report.json
  bool check_passed = true; ///< every check item passed (true when no check was asked)
};

CalibResult calibrate(const CalibRequest& request, Logger& log);

/// --check without --sequence: compares <out_dir>/camchain.yaml (with the RMS and cameras of
/// <out_dir>/report.json) against the truth and adds the items to report.json.
CalibResult check_existing(const std::string& out_dir, const std::string& truth_camchain);

}  // namespace vti::calib
