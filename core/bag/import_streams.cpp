#include "core/bag/import_streams.hpp"

#include <fmt/format.h>

#include <opencv2/core.hpp>

#include "core/common/error.hpp"
#include "core/io/asl.hpp"
#include "core/io/image_io.hpp"

namespace vti::bag {

namespace {

[[noreturn]] void fail(const MessageWhere& w, const std::string& message) {
  throw Error(w.text() + ": " + message, {w.bag});
}

std::string type_name(const cv::Mat& m) {
  return std::to_string(m.channels()) + "-channel " + std::to_string(8 * m.elemSize1()) + "-bit";
}

}  // namespace

void StampOrder::check(int64_t t_ns, const MessageWhere& where) {
  if (t_ns <= 0) fail(where, "header stamp is 0 (unset by the publisher); the import uses header stamps");
  if (t_ns <= last_)
    fail(where, "header stamp " + std::to_string(t_ns) + " ns is not after the previous message's " +
                    std::to_string(last_) + " ns");
  last_ = t_ns;
}

CameraSink::CameraSink(std::string topic, CameraCalibration* cam, StatedKeys stated, std::string mav0_dir)
    : cam_(cam), stated_(stated), dir_(std::move(mav0_dir) + "/" + cam->label) {
  summary_.stream = cam->label;
  summary_.topic = std::move(topic);
}

void CameraSink::check_image(const cv::Mat& image, const MessageWhere& where) {
  if (first_ && !stated_.modality) {
    // Without our modality key the first image decides: 16-bit grey is thermal counts.
    const bool tir = image.type() == CV_16UC1;
    cam_->modality = tir ? Modality::kThermal : Modality::kRgb;
    if (!stated_.bit_depth) cam_->bit_depth = tir ? 14 : 8;
  }
  first_ = false;
  const auto& m = cam_->model;
  if (image.cols != m.width || image.rows != m.height)
    fail(where, std::to_string(image.cols) + "x" + std::to_string(image.rows) + " image, the camchain's " +
                    cam_->label + ".resolution is " + std::to_string(m.width) + "x" + std::to_string(m.height));
  const bool tir = cam_->modality == Modality::kThermal;
  if (tir && image.type() != CV_16UC1)
    fail(where, type_name(image) + " image for " + cam_->label + ", a TIR camera (16-bit grey counts expected)");
  if (!tir && image.depth() != CV_8U)
    fail(where, type_name(image) + " image for " + cam_->label + ", an RGB camera (8-bit expected)");
  if (tir && cam_->bit_depth < 16) {
    double lo = 0, hi = 0;
    cv::minMaxLoc(image, &lo, &hi);
    const double top = static_cast<double>((1 << cam_->bit_depth) - 1);
    if (hi > top)
      fail(where, "count " + std::to_string(static_cast<int>(hi)) + " exceeds " + cam_->label + ".bit_depth " +
                      std::to_string(cam_->bit_depth) + (stated_.bit_depth ? "" : " (the TIR default; state bit_depth in the camchain)"));
  }
}

void CameraSink::add(const rosbag::MessageInstance& m, size_t index, const std::string& bag) {
  const MessageWhere where{bag, summary_.topic, index};
  cv::Mat image;
  int64_t t_ns = 0;
  if (auto raw = m.instantiate<sensor_msgs::Image>()) {
    t_ns = stamp_ns(raw->header);
    order_.check(t_ns, where);
    image = image_from_msg(*raw, where);
  } else if (auto packed = m.instantiate<sensor_msgs::CompressedImage>()) {
    t_ns = stamp_ns(packed->header);
    order_.check(t_ns, where);
    image = image_from_msg(*packed, where);
  } else {
    fail(where, "message of type " + m.getDataType() + " (expected " + kImageType + " or " + kCompressedImageType + ")");
  }
  check_image(image, where);
  if (summary_.type.empty()) summary_.type = m.getDataType();
  const std::string path = dir_ + "/data/" + std::to_string(t_ns) + ".png";
  io::write_png(path, image, io::kPngFast);
  records_.push_back({t_ns, path});
  summary_.add(t_ns);
}

void CameraSink::finish(const std::string& bag) {
  require(!records_.empty(), "topic " + summary_.topic + " (" + cam_->label + ") has no messages", {bag});
  if (!stated_.rate_hz && summary_.rate_hz() > 0) cam_->rate_hz = summary_.rate_hz();
  io::write_camera_csv(dir_ + "/data.csv", records_);
}

ImuSink::ImuSink(std::string topic, double max_gap_s) : max_gap_ns_(static_cast<int64_t>(max_gap_s * 1e9)) {
  summary_.stream = "imu0";
  summary_.topic = std::move(topic);
  summary_.type = kImuType;
}

void ImuSink::add(const rosbag::MessageInstance& m, size_t index, const std::string& bag) {
  const MessageWhere where{bag, summary_.topic, index};
  auto msg = m.instantiate<sensor_msgs::Imu>();
  if (!msg) fail(where, "message of type " + m.getDataType() + " (expected " + kImuType + ")");
  const ImuSample s = imu_from_msg(*msg);
  const int64_t previous = order_.last();
  order_.check(s.t_ns, where);
  if (previous > 0 && s.t_ns - previous > max_gap_ns_)
    fail(where, fmt::format("IMU gap of {:.3f} s after the previous message (max_imu_gap_s {:g})",
                            (s.t_ns - previous) * 1e-9, max_gap_ns_ * 1e-9));
  if (!s.gyro.allFinite() || !s.accel.allFinite()) fail(where, "NaN or Inf in the IMU sample");
  samples_.push_back(s);
  summary_.add(s.t_ns);
}

PoseSink::PoseSink(std::string topic) {
  summary_.stream = "groundtruth";
  summary_.topic = std::move(topic);
}

void PoseSink::add(const rosbag::MessageInstance& m, size_t index, const std::string& bag) {
  const MessageWhere where{bag, summary_.topic, index};
  int64_t t_ns = 0;
  const geometry_msgs::Pose* pose = nullptr;
  auto stamped = m.instantiate<geometry_msgs::PoseStamped>();
  auto odometry = stamped ? nullptr : m.instantiate<nav_msgs::Odometry>();
  if (stamped) {
    t_ns = stamp_ns(stamped->header);
    pose = &stamped->pose;
  } else if (odometry) {
    t_ns = stamp_ns(odometry->header);
    pose = &odometry->pose.pose;
  } else {
    fail(where, "message of type " + m.getDataType() + " (expected " + kPoseStampedType + " or " + kOdometryType + ")");
  }
  order_.check(t_ns, where);
  if (summary_.type.empty()) summary_.type = m.getDataType();
  poses_.push_back(pose_from_msg(*pose, t_ns, where));
  summary_.add(t_ns);
}

}  // namespace vti::bag
