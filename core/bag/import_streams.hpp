#pragma once
// The receiving end of each imported stream: checks a message, converts it, keeps its record.
// Private to vti_bag (includes ROS headers).
#include <rosbag/message_instance.h>

#include <string>
#include <vector>

#include "core/bag/bag_summary.hpp"
#include "core/bag/ros_messages.hpp"
#include "core/geometry/calibration.hpp"
#include "core/io/trajectory.hpp"

namespace vti::bag {

/// Header stamps of one stream: set (non-zero) and strictly increasing.
class StampOrder {
 public:
  void check(int64_t t_ns, const MessageWhere& where);
  int64_t last() const { return last_; }

 private:
  int64_t last_ = -1;
};

/// Which of our camchain extension keys a camera's entry states; absent ones are inferred.
struct StatedKeys {
  bool modality = false, bit_depth = false, rate_hz = false;
};

class CameraSink {
 public:
  /// `cam` is the camera's calibration, completed here where the camchain left keys out.
  CameraSink(std::string topic, CameraCalibration* cam, StatedKeys stated, std::string mav0_dir);
  void add(const rosbag::MessageInstance& m, size_t index, const std::string& bag);
  /// Writes data.csv; a rate the camchain does not state becomes the measured one.
  void finish(const std::string& bag);
  const StreamSummary& summary() const { return summary_; }

 private:
  void check_image(const cv::Mat& image, const MessageWhere& where);

  CameraCalibration* cam_;
  StatedKeys stated_;
  std::string dir_;
  StampOrder order_;
  std::vector<ImageRecord> records_;
  StreamSummary summary_;
  bool first_ = true;
};

class ImuSink {
 public:
  ImuSink(std::string topic, double max_gap_s);
  void add(const rosbag::MessageInstance& m, size_t index, const std::string& bag);
  const std::vector<ImuSample>& samples() const { return samples_; }
  const StreamSummary& summary() const { return summary_; }

 private:
  int64_t max_gap_ns_;
  StampOrder order_;
  std::vector<ImuSample> samples_;
  StreamSummary summary_;
};

class PoseSink {
 public:
  explicit PoseSink(std::string topic);
  void add(const rosbag::MessageInstance& m, size_t index, const std::string& bag);
  const Trajectory& poses() const { return poses_; }
  const StreamSummary& summary() const { return summary_; }

 private:
  StampOrder order_;
  Trajectory poses_;
  StreamSummary summary_;
};

}  // namespace vti::bag
