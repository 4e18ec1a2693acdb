#pragma once
// The ROS topic names of a sequence's streams. One place for the Kalibr `rostopic` fields, the
// baseline adapters' exported configs and `vti export-bag`, so a bag and a config always agree.
#include <string>

namespace vti::io {

/// "/cam0/image_raw" for "cam0" (sensor_msgs/Image).
inline std::string camera_topic(const std::string& label) { return "/" + label + "/image_raw"; }

/// sensor_msgs/Imu.
inline const char* const kImuTopic = "/imu0";

/// geometry_msgs/PoseStamped: the body pose in the world frame (mav0/lidar_gt/data.tum).
inline const char* const kGroundTruthTopic = "/groundtruth/pose";

}  // namespace vti::io
