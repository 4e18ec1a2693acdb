#include "core/estimator/camera_stream.hpp"

#include <algorithm>

#include <opencv2/imgproc.hpp>

#include "core/common/error.hpp"
#include "core/photometric/intensity.hpp"

namespace vti::estimator {

const char* to_string(CameraRole r) {
  switch (r) {
    case CameraRole::kHost: return "host";
    case CameraRole::kStereoPartner: return "stereo_partner";
    case CameraRole::kCrossModalPartner: return "cross_modal_partner";
  }
  return "?";
}

photometric::ImagePyramid CameraStream::pyramid(const cv::Mat& raw, const photometric::IntensityWindow& window) const {
  const cv::Mat img = photometric::to_intensity(raw, modality, bit_depth, intensity, window);
  return photometric::ImagePyramid::build(undistorter.apply(img));
}

photometric::IntensityWindow CameraStream::fixed_window(const cv::Mat& raw) const {
  if (modality != Modality::kThermal || intensity.tir_mapping != "fixed" || raw.depth() != CV_16U) return {};
  return photometric::thermal_window(raw, bit_depth, intensity);
}

cv::Mat CameraStream::matching_image(const cv::Mat& raw, thermal::Fieldscale& fieldscale) const {
  if (modality == Modality::kThermal) return fieldscale.process(raw);
  cv::Mat grey = raw;
  if (grey.channels() == 3) cv::cvtColor(grey, grey, cv::COLOR_BGR2GRAY);
  if (grey.depth() != CV_8U) grey.convertTo(grey, CV_8U, bit_depth > 8 ? 1.0 / (1 << (bit_depth - 8)) : 1.0);
  return grey;
}

bool RepeatDetector::repeats(const cv::Mat& raw) {
  if (!last_.empty() && last_.size() == raw.size() && last_.type() == raw.type()) {
    cv::Mat d;
    cv::absdiff(raw, last_, d);
    const cv::Scalar m = cv::mean(d);
    double mean = 0;
    for (int k = 0; k < raw.channels(); ++k) mean += m[k];
    if (mean / raw.channels() <= threshold_) return true;
  }
  last_ = raw;
  return false;
}

namespace {
ErrorContext cameras_key() { return {"", 0, "sensors.cameras"}; }
}  // namespace

Rig make_rig(const Calibration& calib, const SensorOptions& sensors, const photometric::IntensityOptions& intensity,
             double noise_scale, bool partner_residuals) {
  const auto& labels = sensors.cameras;
  require(!labels.empty() && labels.size() <= 4, "sensors.cameras must list 1 to 4 camera labels", cameras_key());
  Rig rig;
  for (size_t i = 0; i < labels.size(); ++i) {
    const auto& label = labels[i];
    require(calib.has_camera(label), "the calibration has no camera '" + label + "'", cameras_key());
    require(std::count(labels.begin(), labels.end(), label) == 1, "camera '" + label + "' is listed twice",
            cameras_key());
    const auto& c = calib.camera(label);
    CameraStream s;
    s.label = label;
    s.role = i == 0                               ? CameraRole::kHost
             : c.modality == rig.cams[0].modality ? CameraRole::kStereoPartner
                                                  : CameraRole::kCrossModalPartner;
    s.hosts_points = s.role == CameraRole::kHost || (s.role == CameraRole::kCrossModalPartner && partner_residuals);
    s.undistorter = photometric::Undistorter(c.model);
    s.K = s.undistorter.pinhole();
    s.T_b_c = c.T_b_c;
    s.modality = c.modality;
    s.bit_depth = c.bit_depth;
    s.intensity = intensity;
    rig.cams.push_back(std::move(s));
  }
  // What the estimator runs: a host alone (mono), with its same-modality stereo partner, or an
  // RGB host with a TIR partner (cross-spectral).
  require(rig.cams.size() <= 2, "this estimator runs one camera, a same-modality stereo pair or an RGB-TIR pair; " +
                                    std::to_string(rig.cams.size()) + " cameras are listed",
          cameras_key());
  require(rig.cams.size() == 1 || rig.cams[1].role == CameraRole::kStereoPartner ||
              rig.cams[0].modality == Modality::kRgb,
          "camera '" + rig.cams[0].label + "' is thermal: a cross-spectral pair lists the RGB camera first (it hosts the tracking)",
          cameras_key());
  rig.noise = imu::ImuNoise::from_calibration(calib.imu);
  rig.noise.gyro_noise_density *= noise_scale;
  rig.noise.accel_noise_density *= noise_scale;
  return rig;
}

}  // namespace vti::estimator
