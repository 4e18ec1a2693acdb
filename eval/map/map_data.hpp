#pragma once
// What the map is built from: a run folder's points, calibration and trajectory, and (optional)
// the sequence's ground-truth poses.
#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/geometry/calibration.hpp"
#include "core/io/dataset.hpp"
#include "core/io/map_points.hpp"
#include "core/io/trajectory.hpp"
#include "core/io/types.hpp"

namespace vti::map {

/// A point of the map as the cloud, the renders and the writers see it.
struct ColouredPoint {
  Vec3 p = Vec3::Zero();
  float temperature_k = std::numeric_limits<float>::quiet_NaN();  ///< TIR with a radiometric block
  float counts = 0;                                                ///< TIR: raw counts
  std::array<uint8_t, 3> rgb{};
  bool has_rgb = false;
};

struct RunData {
  std::vector<io::MapPointRecord> points;
  /// Per point: its rgb holds a colour (RGB hosts; TIR points coloured by colour_from_rgb_camera).
  std::vector<char> coloured;
  Calibration calib;
  Trajectory trajectory;  ///< estimated body poses, every frame
};

/// Reads points.ply, calibration/ and trajectory.tum; errors name the missing or bad file.
RunData load_run(const std::string& run_dir);

/// TIR records -> map points with their temperature [K] from the host camera's radiometric block,
/// or their counts when that camera has none (`*calibrated` says which; mixed is an error).
/// Points deeper than `max_depth_m` in their host camera are counted in `*too_far` and left out.
std::vector<ColouredPoint> thermal_points(const RunData& run, double max_depth_m, bool* calibrated, size_t* too_far);

/// Colours the TIR points from the sequence's RGB camera `rgb_label` at their host's stamp: the
/// point in the host camera goes through the rig's extrinsics into the RGB camera (the same
/// instant, so no pose enters) and takes the raw image's pixel. Points that camera does not see,
/// or whose stamp has no RGB frame, stay uncoloured; returns how many were coloured.
size_t colour_from_rgb_camera(const io::Dataset& ds, const std::string& rgb_label, RunData* run);

/// Body poses of ground truth, interpolated (linear position, slerp rotation) at any stamp inside.
class GroundTruth {
 public:
  explicit GroundTruth(std::vector<GroundTruthState> states);
  bool covers(Timestamp t) const;
  SE3 T_w_b(Timestamp t) const;
  const std::vector<GroundTruthState>& states() const { return s_; }

 private:
  std::vector<GroundTruthState> s_;
};

/// The SE(3) that maps the estimate's world into ground truth's (Umeyama on positions at the
/// trajectory's stamps); identity with fewer than 3 matched poses.
SE3 align_estimate_to_truth(const Trajectory& est, const GroundTruth& gt);

}  // namespace vti::map
