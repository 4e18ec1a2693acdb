#pragma once
// The map against the sequence's truth. Each exported point is taken into the ground-truth world
// through its host's ground-truth pose (the point as its host camera saw it, so trajectory drift
// does not enter), then into the nearest-in-time ground-truth depth image of its host camera:
// the distance from the point to the surface along that camera's ray through it. For TIR points
// with temperatures, the error against the generator's surface (surface_truth.hpp).
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "core/io/dataset.hpp"
#include "eval/map/map_data.hpp"
#include "eval/map/surface_truth.hpp"

namespace vti::map {

struct ScoreOptions {
  Timestamp max_depth_gap_ns = 120'000'000;  ///< a point's host and its depth image at most this apart
  int max_temperature_points = 3000;  ///< TIR points whose temperature is checked (evenly spread)
};

/// Scores every point that ground truth covers; `truth` may be null (no temperature scoring).
/// The JSON holds the counts and median, P90 (of |.|) and signed median of each error.
nlohmann::json score_points(const RunData& run, const io::Dataset& ds, const GroundTruth& gt,
                            const SurfaceTruth* truth, const ScoreOptions& options = {});

/// The signed distance along the depth camera's ray from world point p_w to the surface of its
/// Z-depth image (> 0: the point lies behind the surface); nullopt when the point projects outside
/// the image or onto a pixel with no surface (0 = sky). `*uv` receives the pixel when non-null.
/// `pixel_offset` reads the depth that many pixels from the nearest one (a neighbour's surface).
std::optional<double> ray_distance(const CameraCalibration& cam, const SE3& T_cd_w, const cv::Mat& depth,
                                   const Vec3& p_w, Vec2* uv = nullptr, const Vec2& pixel_offset = Vec2::Zero());

/// Median, 90th percentile and signed median of a list of signed errors (the JSON block above).
nlohmann::json error_summary(const std::vector<double>& signed_errors);

}  // namespace vti::map
