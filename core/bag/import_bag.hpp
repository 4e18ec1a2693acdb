#pragma once
// `vti import-bag`: a ROS1 bag (cameras, IMU, ground truth) into the extended ASL sequence
// layout that `vti run` reads (ARCHITECTURE.md, "Sequence format"; docs/bags.md).
#include <string>
#include <vector>

#include "core/bag/bag_summary.hpp"
#include "core/bag/bag_topics.hpp"
#include "core/common/log.hpp"

namespace vti::bag {

struct BagImportOptions {
  /// The estimator's health.max_imu_gap_s: a longer hole would end its run as TF anyway, so the
  /// import says so at once, naming the message.
  double max_imu_gap_s = 0.1;

  template <class V>
  void visit(V& v) {
    v.field("max_imu_gap_s", max_imu_gap_s, "longest allowed interval between IMU stamps [s]", 1e-6, 1e6);
  }
};

struct BagImportRequest {
  std::string bag;       ///< the .bag file
  BagTopics topics;      ///< read_bag_topics()
  std::string camchain;  ///< Kalibr camchain-imucam.yaml
  std::string imu_yaml;  ///< Kalibr imu.yaml
  std::string out;       ///< the sequence folder to create (absent or empty)
  BagImportOptions options;
  bool quiet = false;    ///< no progress output
};

struct BagImportResult {
  std::vector<StreamSummary> streams;
  double wall_s = 0;
};

/// Reads every message of the mapped topics once, in bag order. Errors (a missing topic, a
/// wrong message type, an unknown encoding, a stamp not after the previous one, an IMU gap, an
/// image that disagrees with the camchain) name the bag, the topic and the message's index.
BagImportResult import_bag(const BagImportRequest& request, Logger& log);

}  // namespace vti::bag
