#pragma once
// The --topics file of `vti import-bag`: which bag topic feeds which stream of the sequence.
#include <string>
#include <utility>
#include <vector>

namespace vti::bag {

/// Topic names; an empty string means the stream is not imported. Camera labels are the rig's
/// (ARCHITECTURE.md): cam0/cam1 RGB, cam2/cam3 TIR, each described by the camchain's entry of
/// the same label.
struct BagTopics {
  std::string cam0, cam1, cam2, cam3;
  std::string imu0;
  std::string groundtruth;      ///< geometry_msgs/PoseStamped or nav_msgs/Odometry
  std::string groundtruth_tum;  ///< or a TUM file (relative paths: to the topics file's folder)

  template <class V>
  void visit(V& v) {
    v.field("cam0", cam0, "topic of cam0 (sensor_msgs/Image or sensor_msgs/CompressedImage)");
    v.field("cam1", cam1, "topic of cam1");
    v.field("cam2", cam2, "topic of cam2");
    v.field("cam3", cam3, "topic of cam3");
    v.field("imu0", imu0, "topic of the IMU (sensor_msgs/Imu); required");
    v.field("groundtruth", groundtruth, "ground-truth topic (geometry_msgs/PoseStamped or nav_msgs/Odometry)");
    v.field("groundtruth_tum", groundtruth_tum, "ground truth from a TUM file instead of a topic");
  }

  /// (label, topic) of each camera that has a topic, in label order.
  std::vector<std::pair<std::string, std::string>> cameras() const;
};

/// Reads and checks a topics file: unknown keys, no camera, no IMU, or both ground-truth
/// sources are errors naming the file and key. groundtruth_tum comes back as a usable path.
BagTopics read_bag_topics(const std::string& path);

void write_bag_topics(const std::string& path, const BagTopics& topics);

}  // namespace vti::bag
