#pragma once
// A sequence on disk in the extended ASL layout (ARCHITECTURE.md, "Sequence format").
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/geometry/calibration.hpp"
#include "core/io/image_io.hpp"
#include "core/io/trajectory.hpp"
#include "core/io/types.hpp"

namespace vti::io {

/// What to do with image rows whose file is absent (e.g. EuRoC excerpts that keep the full
/// data.csv but only a few images).
enum class MissingImages { kKeep, kDrop, kError };

struct DatasetOptions {
  MissingImages missing_images = MissingImages::kKeep;  ///< kKeep: no file-system check at open
  bool require_imu = true;                              ///< imu0/data.csv must exist
};

/// What a camera's files must hold: its resolution, 8-bit for RGB (1 or 3 channels), 16-bit
/// single-channel for thermal counts.
ImageExpectation image_expectation(const CameraCalibration& cam);

class Dataset {
 public:
  /// Opens <root>: reads calib/ (or, failing that, mav0/cam*/sensor.yaml + defaults for the IMU),
  /// every mav0/cam*/data.csv, imu0, and ground truth when present. Errors name the file.
  static Dataset open(const std::string& root);
  static Dataset open(const std::string& root, const DatasetOptions& options);

  const std::string& root() const { return root_; }
  /// The mav0 folder (root/mav0, or root itself when it is the mav0 folder).
  const std::string& mav0_dir() const { return mav0_; }
  /// True when the calibration came from calib/*.yaml, false for the ASL sensor.yaml fallback.
  bool has_kalibr_calibration() const { return kalibr_calibration_; }
  const Calibration& calibration() const { return calibration_; }
  /// Camera labels present, sorted ("cam0", "cam1", ...).
  std::vector<std::string> camera_labels() const;
  const std::vector<ImageRecord>& frames(const std::string& label) const;
  /// Reads frame `index` of camera `label`, checked against image_expectation(): an image of the
  /// wrong size or bit depth is a vti::Error naming the file.
  cv::Mat read_frame(const std::string& label, size_t index) const;
  const std::vector<ImuSample>& imu() const { return imu_; }
  /// Exact ground truth (state_groundtruth_estimate0), empty if absent.
  const std::vector<GroundTruthState>& groundtruth() const { return groundtruth_; }
  /// mav0/lidar_gt/data.tum, if present.
  std::optional<std::string> lidar_gt_path() const;
  /// sequence.json, or an empty object.
  const nlohmann::json& info() const { return info_; }
  /// Depth map records for cam0/cam2 under mav0/depth/<label>/ (empty if none).
  std::vector<ImageRecord> depth_frames(const std::string& label) const;
  /// mav0/<label>/exposure.csv (empty if absent).
  std::vector<ExposureRecord> exposures(const std::string& label) const;
  /// mav0/<label>/nuc.csv: the thermal stream's NUC pauses (empty if absent).
  std::vector<NucEvent> nuc_events(const std::string& label) const;
  /// mav0/<label>/frozen.csv: stamps whose image repeats a frozen frame. Ground truth for
  /// evaluating freeze detection only; the estimator must not read it.
  std::vector<int64_t> frozen_stamps(const std::string& label) const;

 private:
  std::string root_;
  std::string mav0_;
  bool kalibr_calibration_ = false;
  Calibration calibration_;
  std::map<std::string, std::vector<ImageRecord>> frames_;
  std::vector<ImuSample> imu_;
  std::vector<GroundTruthState> groundtruth_;
  nlohmann::json info_ = nlohmann::json::object();
};

}  // namespace vti::io
