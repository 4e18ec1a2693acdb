#pragma once
// Conversions between ROS messages and the sequence's records. Private to vti_bag: the only
// header of the module that includes ROS headers, included only by the module's .cpp files.
#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/Odometry.h>
#include <opencv2/core.hpp>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>

#include <string>

#include "core/io/trajectory.hpp"
#include "core/io/types.hpp"

namespace vti::bag {

inline const char* const kImageType = "sensor_msgs/Image";
inline const char* const kCompressedImageType = "sensor_msgs/CompressedImage";
inline const char* const kImuType = "sensor_msgs/Imu";
inline const char* const kPoseStampedType = "geometry_msgs/PoseStamped";
inline const char* const kOdometryType = "nav_msgs/Odometry";

/// Errors from the conversions carry this prefix; the caller adds the bag file.
struct MessageWhere {
  std::string bag, topic;
  size_t index = 0;
  std::string text() const { return "topic " + topic + ", message " + std::to_string(index); }
};

int64_t stamp_ns(const std_msgs::Header& header);
/// A header or bag time from ns; negative stamps and stamps past ROS's 32-bit seconds are errors.
ros::Time ros_time(int64_t t_ns, const std::string& what);

/// mono8/8UC1, mono16/16UC1 (either byte order), bgr8/8UC3, rgb8 -> 8-bit grey, 16-bit counts
/// or 8-bit BGR (the sequence's PNG forms).
cv::Mat image_from_msg(const sensor_msgs::Image& msg, const MessageWhere& where);
/// PNG or JPEG payload, decoded unchanged (colour as BGR, 16-bit PNG kept as counts).
cv::Mat image_from_msg(const sensor_msgs::CompressedImage& msg, const MessageWhere& where);
/// 8-bit grey -> mono8, 8-bit BGR -> bgr8, 16-bit grey -> mono16 (little endian).
sensor_msgs::Image image_msg(const cv::Mat& image, int64_t t_ns, const std::string& frame_id, uint32_t seq);

ImuSample imu_from_msg(const sensor_msgs::Imu& msg);
sensor_msgs::Imu imu_msg(const ImuSample& s, const std::string& frame_id, uint32_t seq);

StampedPose pose_from_msg(const geometry_msgs::Pose& pose, int64_t t_ns, const MessageWhere& where);
geometry_msgs::PoseStamped pose_msg(const StampedPose& p, const std::string& frame_id, uint32_t seq);

}  // namespace vti::bag
