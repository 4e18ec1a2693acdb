#include "core/bag/ros_messages.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/common/error.hpp"

namespace vti::bag {

namespace {

[[noreturn]] void fail(const MessageWhere& w, const std::string& message) {
  throw Error(w.text() + ": " + message, {w.bag});
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

struct PixelFormat {
  int cv_type = -1;
  bool swap_rb = false;
};

PixelFormat pixel_format(const std::string& encoding) {
  if (encoding == "mono8" || encoding == "8UC1") return {CV_8UC1};
  if (encoding == "mono16" || encoding == "16UC1") return {CV_16UC1};
  if (encoding == "bgr8" || encoding == "8UC3") return {CV_8UC3};
  if (encoding == "rgb8") return {CV_8UC3, true};
  return {};
}

}  // namespace

int64_t stamp_ns(const std_msgs::Header& header) { return static_cast<int64_t>(header.stamp.toNSec()); }

ros::Time ros_time(int64_t t_ns, const std::string& what) {
  constexpr int64_t kMaxNs = static_cast<int64_t>(std::numeric_limits<uint32_t>::max()) * 1000000000LL;
  require(t_ns >= 0 && t_ns <= kMaxNs, what + ": stamp " + std::to_string(t_ns) + " ns is outside ROS time");
  ros::Time t;
  t.fromNSec(static_cast<uint64_t>(t_ns));
  return t;
}

cv::Mat image_from_msg(const sensor_msgs::Image& msg, const MessageWhere& where) {
  const PixelFormat f = pixel_format(msg.encoding);
  if (f.cv_type < 0)
    fail(where, "unknown image encoding '" + msg.encoding + "' (supported: mono8, mono16, bgr8, rgb8, 8UC1, 16UC1, 8UC3)");
  const size_t row_bytes = static_cast<size_t>(msg.width) * CV_ELEM_SIZE(f.cv_type);
  if (msg.width == 0 || msg.height == 0) fail(where, "empty image");
  if (msg.step < row_bytes) fail(where, "step " + std::to_string(msg.step) + " is shorter than a row");
  if (msg.data.size() != static_cast<size_t>(msg.step) * msg.height)
    fail(where, "data holds " + std::to_string(msg.data.size()) + " bytes, step x height is " +
                    std::to_string(static_cast<size_t>(msg.step) * msg.height));
  // The message's buffer is only viewed here; the clone owns the pixels.
  const cv::Mat view(static_cast<int>(msg.height), static_cast<int>(msg.width), f.cv_type,
                     const_cast<uint8_t*>(msg.data.data()), msg.step);
  cv::Mat out = view.clone();
  if (f.cv_type == CV_16UC1 && msg.is_bigendian) {
    for (int r = 0; r < out.rows; ++r) {
      auto* row = out.ptr<uint16_t>(r);
      for (int c = 0; c < out.cols; ++c) row[c] = static_cast<uint16_t>((row[c] >> 8) | (row[c] << 8));
    }
  }
  if (f.swap_rb) cv::cvtColor(out, out, cv::COLOR_RGB2BGR);
  return out;
}

cv::Mat image_from_msg(const sensor_msgs::CompressedImage& msg, const MessageWhere& where) {
  const std::string format = lower(msg.format);
  if (format.find("compresseddepth") != std::string::npos)
    fail(where, "compressed format '" + msg.format + "' is not supported (supported: png, jpeg)");
  if (format.find("png") == std::string::npos && format.find("jpeg") == std::string::npos &&
      format.find("jpg") == std::string::npos)
    fail(where, "unknown compressed format '" + msg.format + "' (supported: png, jpeg)");
  cv::Mat out;
  try {
    out = cv::imdecode(msg.data, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    fail(where, std::string("cannot decode the ") + msg.format + " payload: " + e.what());
  }
  if (out.empty()) fail(where, "cannot decode the '" + msg.format + "' payload");
  if (out.type() != CV_8UC1 && out.type() != CV_8UC3 && out.type() != CV_16UC1)
    fail(where, "decoded image has " + std::to_string(out.channels()) + " channels of " +
                    std::to_string(8 * out.elemSize1()) + " bits (supported: 8-bit grey or colour, 16-bit grey)");
  return out;
}

sensor_msgs::Image image_msg(const cv::Mat& image, int64_t t_ns, const std::string& frame_id, uint32_t seq) {
  sensor_msgs::Image msg;
  msg.header.stamp = ros_time(t_ns, frame_id);
  msg.header.frame_id = frame_id;
  msg.header.seq = seq;
  msg.height = static_cast<uint32_t>(image.rows);
  msg.width = static_cast<uint32_t>(image.cols);
  if (image.type() == CV_8UC1) msg.encoding = "mono8";
  else if (image.type() == CV_8UC3) msg.encoding = "bgr8";
  else if (image.type() == CV_16UC1) msg.encoding = "mono16";
  else throw Error(frame_id + ": no ROS encoding for an image of type " + std::to_string(image.type()));
  msg.is_bigendian = 0;  // x86 and ARM hosts: the Mat's bytes are little endian
  msg.step = static_cast<uint32_t>(image.cols * image.elemSize());
  msg.data.resize(static_cast<size_t>(msg.step) * image.rows);
  for (int r = 0; r < image.rows; ++r)
    std::copy(image.ptr<uint8_t>(r), image.ptr<uint8_t>(r) + msg.step, msg.data.begin() + static_cast<size_t>(r) * msg.step);
  return msg;
}

ImuSample imu_from_msg(const sensor_msgs::Imu& msg) {
  ImuSample s;
  s.t_ns = stamp_ns(msg.header);
  s.gyro = Vec3(msg.angular_velocity.x, msg.angular_velocity.y, msg.angular_velocity.z);
  s.accel = Vec3(msg.linear_acceleration.x, msg.linear_acceleration.y, msg.linear_acceleration.z);
  return s;
}

sensor_msgs::Imu imu_msg(const ImuSample& s, const std::string& frame_id, uint32_t seq) {
  sensor_msgs::Imu msg;
  msg.header.stamp = ros_time(s.t_ns, frame_id);
  msg.header.frame_id = frame_id;
  msg.header.seq = seq;
  msg.orientation_covariance[0] = -1;  // the ROS convention for "no orientation estimate"
  msg.angular_velocity.x = s.gyro.x();
  msg.angular_velocity.y = s.gyro.y();
  msg.angular_velocity.z = s.gyro.z();
  msg.linear_acceleration.x = s.accel.x();
  msg.linear_acceleration.y = s.accel.y();
  msg.linear_acceleration.z = s.accel.z();
  return msg;
}

StampedPose pose_from_msg(const geometry_msgs::Pose& pose, int64_t t_ns, const MessageWhere& where) {
  const Vec3 p(pose.position.x, pose.position.y, pose.position.z);
  const Quat q(pose.orientation.w, pose.orientation.x, pose.orientation.y, pose.orientation.z);
  if (!p.allFinite() || !q.coeffs().allFinite()) fail(where, "NaN or Inf in the pose");
  // A pose topic's quaternion is unit up to rounding; far from it the message is no rotation.
  if (std::abs(q.norm() - 1.0) > 1e-3) fail(where, "orientation is not a unit quaternion (norm " + std::to_string(q.norm()) + ")");
  return {t_ns, SE3(q, p)};
}

geometry_msgs::PoseStamped pose_msg(const StampedPose& p, const std::string& frame_id, uint32_t seq) {
  geometry_msgs::PoseStamped msg;
  msg.header.stamp = ros_time(p.t_ns, frame_id);
  msg.header.frame_id = frame_id;
  msg.header.seq = seq;
  const Vec3& t = p.T_w_b.translation();
  const Quat& q = p.T_w_b.so3();
  msg.pose.position.x = t.x();
  msg.pose.position.y = t.y();
  msg.pose.position.z = t.z();
  msg.pose.orientation.w = q.w();
  msg.pose.orientation.x = q.x();
  msg.pose.orientation.y = q.y();
  msg.pose.orientation.z = q.z();
  return msg;
}

}  // namespace vti::bag
