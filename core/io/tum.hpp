#pragma once
// TUM trajectory format: "timestamp tx ty tz qx qy qz qw", timestamp in seconds, '#' comments.
#include <string>

#include "core/io/trajectory.hpp"

namespace vti::io {

struct TumReadOptions {
  bool require_sorted = true;      ///< strictly increasing stamps, else an error with the line number
  bool allow_empty = false;
  /// Keep the first of rows with equal stamps and drop the rest, instead of an error. The real
  /// TUM fr2_desk ground truth has one such pair; evo's nearest-stamp association (argmin) picks
  /// the first of them too, so dropping the later row changes no metric.
  bool drop_duplicate_stamps = false;
};

/// Reads a TUM file. Malformed rows, NaN/Inf values, unsorted or duplicate stamps are errors
/// naming the file and line. Seconds are parsed to integer ns exactly.
Trajectory read_tum(const std::string& path, const TumReadOptions& options = {});

/// Writes seconds from integer ns without float round-off, and 9 significant decimals for poses.
void write_tum(const std::string& path, const Trajectory& trajectory);

}  // namespace vti::io
