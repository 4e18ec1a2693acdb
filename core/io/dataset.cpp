#include "core/io/dataset.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "core/common/error.hpp"
#include "core/io/asl.hpp"
#include "core/io/kalibr.hpp"

namespace fs = std::filesystem;

namespace vti::io {

namespace {

// "cam10" sorts after "cam2".
int label_index(const std::string& label) {
  // At most 6 digits: a longer number is no camera folder, and would overflow std::stoi.
  if (label.size() < 4 || label.size() > 9 || label.compare(0, 3, "cam") != 0) return -1;
  for (size_t i = 3; i < label.size(); ++i)
    if (!std::isdigit(static_cast<unsigned char>(label[i]))) return -1;
  return std::stoi(label.substr(3));
}

bool label_less(const std::string& a, const std::string& b) {
  const int ia = label_index(a), ib = label_index(b);
  return ia != ib ? ia < ib : a < b;
}

std::vector<std::string> camera_folders(const fs::path& mav0) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(mav0)) {
    const std::string name = e.path().filename().string();
    if (e.is_directory() && label_index(name) >= 0) out.push_back(name);
  }
  std::sort(out.begin(), out.end(), label_less);
  return out;
}

void apply_missing_policy(std::vector<ImageRecord>* records, MissingImages policy, const std::string& csv) {
  if (policy == MissingImages::kKeep) return;
  std::vector<ImageRecord> kept;
  for (size_t i = 0; i < records->size(); ++i) {
    const auto& r = (*records)[i];
    if (fs::is_regular_file(r.path)) {
      kept.push_back(r);
    } else if (policy == MissingImages::kError) {
      // Line numbers are not tracked past parsing; the stamp identifies the row uniquely.
      throw Error("image file '" + r.path + "' listed for timestamp " + std::to_string(r.t_ns) + " is missing",
                  {csv, 0, "filename"});
    }
  }
  *records = std::move(kept);
}

}  // namespace

ImageExpectation image_expectation(const CameraCalibration& cam) {
  ImageExpectation e;
  e.width = cam.model.width;
  e.height = cam.model.height;
  if (cam.modality == Modality::kThermal) {
    e.depth = CV_16U;
    e.channels = 1;
  } else {
    e.depth = cam.bit_depth > 8 ? CV_16U : CV_8U;
  }
  return e;
}

cv::Mat Dataset::read_frame(const std::string& label, size_t index) const {
  const auto& recs = frames(label);
  require(index < recs.size(), "frame index " + std::to_string(index) + " out of range (" +
                                   std::to_string(recs.size()) + " frames)", {root_, 0, label});
  return read_image(recs[index].path, image_expectation(calibration_.camera(label)));
}

Dataset Dataset::open(const std::string& root) { return open(root, DatasetOptions{}); }

Dataset Dataset::open(const std::string& root, const DatasetOptions& options) {
  require(fs::is_directory(root), "sequence folder not found", {root});
  Dataset ds;
  ds.root_ = root;
  fs::path mav0 = fs::path(root) / "mav0";
  fs::path seq_dir = root;
  if (!fs::is_directory(mav0)) {
    // Also accept the mav0 folder itself (EuRoC excerpts are often passed that way).
    if (fs::is_directory(fs::path(root) / "imu0") || !camera_folders(root).empty()) {
      mav0 = root;
      seq_dir = fs::path(root).parent_path();
    } else {
      throw Error("no mav0/ folder in the sequence", {root});
    }
  }
  ds.mav0_ = mav0.string();

  // Calibration: Kalibr files first; the ASL per-sensor yamls are the fallback for plain EuRoC.
  const fs::path camchain = seq_dir / "calib" / "camchain-imucam.yaml";
  const fs::path imu_yaml = seq_dir / "calib" / "imu.yaml";
  if (fs::is_regular_file(camchain)) {
    require(fs::is_regular_file(imu_yaml), "calib/camchain-imucam.yaml is present but imu.yaml is not", {imu_yaml.string()});
    ds.calibration_ = read_kalibr(camchain.string(), imu_yaml.string());
    ds.kalibr_calibration_ = true;
  } else {
    for (const auto& label : camera_folders(mav0)) {
      const fs::path sensor = mav0 / label / "sensor.yaml";
      if (fs::is_regular_file(sensor)) ds.calibration_.cameras.push_back(read_asl_camera_yaml(sensor.string(), label));
    }
    const fs::path imu_sensor = mav0 / "imu0" / "sensor.yaml";
    if (fs::is_regular_file(imu_sensor)) ds.calibration_.imu = read_asl_imu_yaml(imu_sensor.string());
  }

  for (const auto& label : camera_folders(mav0)) {
    const fs::path csv = mav0 / label / "data.csv";
    if (!fs::is_regular_file(csv)) continue;
    if (!ds.calibration_.has_camera(label))
      throw Error("camera folder " + label + " has no calibration (neither calib/camchain-imucam.yaml nor " + label +
                      "/sensor.yaml describes it)",
                  {csv.string()});
    auto records = read_camera_csv(csv.string());
    apply_missing_policy(&records, options.missing_images, csv.string());
    ds.frames_[label] = std::move(records);
  }
  require(!ds.frames_.empty(), "no camera streams (mav0/camN/data.csv)", {mav0.string()});

  const fs::path imu_csv = mav0 / "imu0" / "data.csv";
  if (fs::is_regular_file(imu_csv)) {
    ds.imu_ = read_imu_csv(imu_csv.string());
  } else if (options.require_imu) {
    throw Error("file not found", {imu_csv.string()});
  }

  const fs::path gt_csv = mav0 / "state_groundtruth_estimate0" / "data.csv";
  if (fs::is_regular_file(gt_csv)) ds.groundtruth_ = read_asl_groundtruth(gt_csv.string());

  const fs::path info = seq_dir / "sequence.json";
  if (fs::is_regular_file(info)) {
    std::ifstream in(info);
    try {
      ds.info_ = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {  // syntax, or a number past any type (406)
      throw Error(std::string("invalid JSON: ") + e.what(), {info.string()});
    }
    require(ds.info_.is_object(), "sequence.json must hold an object", {info.string()});
  }
  return ds;
}

std::vector<std::string> Dataset::camera_labels() const {
  std::vector<std::string> out;
  for (const auto& kv : frames_) out.push_back(kv.first);
  std::sort(out.begin(), out.end(), label_less);
  return out;
}

const std::vector<ImageRecord>& Dataset::frames(const std::string& label) const {
  const auto it = frames_.find(label);
  if (it == frames_.end()) throw Error("sequence has no camera stream '" + label + "'", {root_});
  return it->second;
}

std::optional<std::string> Dataset::lidar_gt_path() const {
  const fs::path p = fs::path(mav0_) / "lidar_gt" / "data.tum";
  if (fs::is_regular_file(p)) return p.string();
  return std::nullopt;
}

std::vector<ImageRecord> Dataset::depth_frames(const std::string& label) const {
  const fs::path dir = fs::path(mav0_) / "depth" / label;
  const fs::path csv = dir / "data.csv";
  if (!fs::is_regular_file(csv)) return {};
  std::vector<ImageRecord> records = read_camera_csv(csv.string());
  // Depth maps may sit in data/ like images, or next to data.csv.
  if (!fs::is_directory(dir / "data"))
    for (auto& r : records) r.path = (dir / fs::path(r.path).filename()).string();
  return records;
}

std::vector<ExposureRecord> Dataset::exposures(const std::string& label) const {
  const fs::path p = fs::path(mav0_) / label / "exposure.csv";
  return fs::is_regular_file(p) ? read_exposure_csv(p.string()) : std::vector<ExposureRecord>{};
}

std::vector<NucEvent> Dataset::nuc_events(const std::string& label) const {
  const fs::path p = fs::path(mav0_) / label / "nuc.csv";
  return fs::is_regular_file(p) ? read_nuc_csv(p.string()) : std::vector<NucEvent>{};
}

std::vector<int64_t> Dataset::frozen_stamps(const std::string& label) const {
  const fs::path p = fs::path(mav0_) / label / "frozen.csv";
  return fs::is_regular_file(p) ? read_stamp_csv(p.string()) : std::vector<int64_t>{};
}

}  // namespace vti::io
