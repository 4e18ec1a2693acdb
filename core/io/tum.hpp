#pragma once
// TUM trajectory format: "timestamp tx ty tz qx qy qz qw", timestamp in seconds, '#' comments.
#include <string>

#include "core/io/trajectory.hpp"

namespace vti::io {

struct TumReadOptions {
  bool require_sorted = true;      ///< strictly increasing stamps, else an error with the line number
  bool allow_empty = false;
};

/// Reads a TUM file. Malformed rows, NaN/Inf values, unsorted or duplicate stamps are errors
/// naming the file and line. Seconds are parsed to integer ns exactly.
Trajectory read_tum(const std::string& path, const TumReadOptions& options = {});

/// Writes seconds from integer ns without float round-off, and 9 significant decimals for poses.
void write_tum(const std::string& path, const Trajectory& trajectory);

}  // namespace vti::io
