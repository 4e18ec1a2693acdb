#pragma once
// Per-stream counts and rates, printed at the end of `vti import-bag` and `vti export-bag`.
#include <cstdint>
#include <string>
#include <vector>

namespace vti::bag {

struct StreamSummary {
  std::string stream;  ///< "cam0" .. "cam3", "imu0", "groundtruth"
  std::string topic;   ///< empty for a TUM file
  std::string type;    ///< ROS message type, or "TUM file"
  size_t messages = 0;
  int64_t first_ns = 0, last_ns = 0;

  /// Mean rate over the stream's span; 0 with fewer than two messages.
  double rate_hz() const;
  void add(int64_t t_ns);
};

/// One line per stream: name, topic, type, count, rate, span in seconds.
std::string format_summary(const std::vector<StreamSummary>& streams);

}  // namespace vti::bag
