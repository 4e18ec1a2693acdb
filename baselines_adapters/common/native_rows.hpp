#pragma once
// Reading the systems' own trajectory files. They are loose formats (comma or space separated,
// optional header, VINS-Fusion's trailing comma, ORB-SLAM3's float nanoseconds), so this reader
// is lenient about layout but strict about values: every number must parse and be finite, and
// a short or garbled row is an error naming file and line -- except the very last row, which a
// process killed mid-write leaves cut short; that one is dropped.
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/io/trajectory.hpp"

namespace vti::baselines {

struct NativeRow {
  int line = 0;                     ///< 1-based line in the file
  std::vector<std::string> fields;  ///< empty fields dropped
};

/// Non-empty rows of `path`, split on any character of `delims`. Lines starting with '#' or a
/// letter (a header such as OKVIS2's "timestamp, p_WS_W_x, ...") are skipped. A missing file is
/// a vti::Error. `ends_with_newline` reports whether the file ends cleanly.
std::vector<NativeRow> read_native_rows(const std::string& path, const std::string& delims,
                                        bool* ends_with_newline = nullptr);

/// A finite double; error names file, line and `field`.
double field_number(const NativeRow& row, size_t i, const std::string& path, const std::string& field);
/// Nanoseconds written as an integer or a fixed-point number ("1403636579763555584.000000").
int64_t field_ns(const NativeRow& row, size_t i, const std::string& path, const std::string& field);
/// Seconds as decimal text, converted to ns exactly.
int64_t field_seconds(const NativeRow& row, size_t i, const std::string& path, const std::string& field);

/// Applies `parse` to every row with at least `min_fields` fields. A row with fewer fields, or
/// one whose parse throws, is an error unless it is the last row (then it is dropped).
Trajectory parse_native_trajectory(const std::string& path, const std::string& delims, size_t min_fields,
                                   const std::function<StampedPose(const NativeRow&)>& parse);

/// Where a system's trajectory file keeps stamp, position and quaternion, and the names its
/// documentation gives those columns (used in error messages). One table per output format is
/// all an adapter needs to describe.
struct PoseColumns {
  enum class Time { kNanoseconds, kSeconds };
  Time time = Time::kSeconds;
  std::array<size_t, 8> index{0, 1, 2, 3, 4, 5, 6, 7};  ///< t, tx, ty, tz, qx, qy, qz, qw (Hamilton)
  std::array<const char*, 8> name{"timestamp [s]", "tx", "ty", "tz", "qx", "qy", "qz", "qw"};
};

/// TUM layout: "t[s] tx ty tz qx qy qz qw" (ov_eval, ORB-SLAM3's TUM, DM-VIO, ROVTIO).
inline const PoseColumns kTumColumns{};

/// The whole file through `columns` (see parse_native_trajectory for the row rules).
Trajectory parse_pose_table(const std::string& path, const std::string& delims, const PoseColumns& columns);

/// Pose from position and a Hamilton quaternion; a zero or non-finite quaternion is an error.
SE3 pose_from(double tx, double ty, double tz, double qx, double qy, double qz, double qw, const std::string& path,
              int line);

/// Body poses from camera poses of camera c: T_w_b = T_w_c * T_b_c^-1. The world frame stays
/// the system's own (the evaluation aligns it).
Trajectory camera_to_body(const Trajectory& T_w_c, const SE3& T_b_c);

}  // namespace vti::baselines
