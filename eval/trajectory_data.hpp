#pragma once
// The evaluation's view of a trajectory: poses as rotation matrix + translation (evo works on
// 4x4 matrices, so we do too, which keeps the arithmetic order close to evo's) and stamps in
// seconds exactly as evo's readers produce them from the same file.
#include <cstdint>
#include <string>
#include <vector>

#include "core/geometry/lie.hpp"
#include "core/io/trajectory.hpp"

namespace vti::eval {

struct PoseRt {
  Mat3 R = Mat3::Identity();
  Vec3 t = Vec3::Zero();
};

struct TrajectoryData {
  std::string path;    ///< source file ("" if built in memory)
  std::string format;  ///< "tum" | "asl" | "memory"
  std::vector<int64_t> t_ns;
  std::vector<double> t_s;  ///< seconds as evo parses them (see stamps_tum / stamps_asl)
  std::vector<PoseRt> poses;

  size_t size() const { return poses.size(); }
  bool empty() const { return poses.empty(); }
  std::vector<Vec3> positions() const;
  /// First and last stamp in seconds (0, 0 when empty).
  double t_begin_s() const { return t_s.empty() ? 0.0 : t_s.front(); }
  double t_end_s() const { return t_s.empty() ? 0.0 : t_s.back(); }
  /// Keeps only the given indices (in that order, repeats allowed), like evo's reduce_to_ids.
  TrajectoryData subset(const std::vector<size_t>& ids) const;
};

/// From a TUM-style trajectory: evo reads TUM seconds with float(text); the same double results
/// from parsing our exact decimal rendering of the integer nanoseconds.
TrajectoryData from_tum_trajectory(const Trajectory& traj, const std::string& path = "");
/// From ASL rows: evo reads the integer nanoseconds as a float and divides by 1e9.
TrajectoryData from_asl_trajectory(const Trajectory& traj, const std::string& path = "");

/// Back to the project's Trajectory type (for writers and plots).
Trajectory to_trajectory(const TrajectoryData& data);

struct LoadOptions {
  /// Public ground truth has them (TUM fr2_desk repeats 1311868229.5760 at line 10863). evo keeps
  /// both rows and its nearest-stamp search takes the first; with true we do the same and add a
  /// warning, with false a duplicate is an error naming the line. Unsorted stamps are always errors.
  bool allow_duplicate_stamps = false;
};

/// Reads a trajectory file, TUM or ASL ground-truth CSV, detected from its content (and the
/// extension when the content is ambiguous). Bad rows are errors naming file and line; tolerated
/// oddities are appended to `warnings` (if given).
TrajectoryData load_trajectory(const std::string& path, const LoadOptions& options = {},
                               std::vector<std::string>* warnings = nullptr);

/// "tum" or "asl" for a file, by content first, extension second.
std::string detect_trajectory_format(const std::string& path);

}  // namespace vti::eval
