#pragma once
// `vti export-bag`: a sequence's cameras, IMU and ground truth as a ROS1 bag, on the topics the
// baseline adapters' exported configs name (core/io/ros_topics.hpp; docs/bags.md).
#include <cstdint>
#include <string>
#include <vector>

#include "core/bag/bag_summary.hpp"

namespace vti::bag {

enum class BagCompression { kNone, kLz4, kBz2 };

/// "none", "lz4", "bz2"; anything else is a vti::Error.
BagCompression parse_bag_compression(const std::string& name);

struct BagExportRequest {
  std::string sequence;  ///< the sequence folder (extended ASL)
  std::string out;       ///< the .bag file to write
  /// Cameras to export, in order; empty = all, each on its own label's topic. Given, the i-th
  /// goes out on /cam<i>/image_raw, as the adapters number a set-up's cameras (cam2,cam3 for a
  /// stereo-TIR baseline become its cam0, cam1).
  std::vector<std::string> cameras;
  std::string topics_out;  ///< optional: write the matching `vti import-bag --topics` file here
  BagCompression compression = BagCompression::kNone;
  /// Leave out image rows whose file is absent (EuRoC excerpts keep the full data.csv) instead
  /// of an error naming the first one.
  bool skip_missing_images = false;
  bool quiet = false;
};

struct BagExportResult {
  std::vector<StreamSummary> streams;
  uint64_t bytes = 0;
  double wall_s = 0;
};

/// Header stamps and bag times are the sequence's ns stamps. Errors name the file.
BagExportResult export_bag(const BagExportRequest& request);

}  // namespace vti::bag
