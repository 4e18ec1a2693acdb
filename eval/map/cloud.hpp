#pragma once
// The PCL side of the map: a point type with temperature, raw counts and RGB, voxel-grid
// downsampling, statistical outlier removal, binary PCD and PLY files.
#include <string>
#include <vector>

#include "eval/map/map.hpp"
#include "eval/map/map_data.hpp"

namespace vti::map {

struct FilterCounts {
  size_t input = 0, after_voxel = 0, after_outliers = 0;
};

/// Voxel grid (options.voxel_m) then statistical outlier removal; the points keep their
/// temperature, counts and colour (averaged per voxel).
std::vector<ColouredPoint> filter_cloud(const std::vector<ColouredPoint>& in, const MapOptions& options,
                                        FilterCounts* counts);

/// Writes `<stem>.pcd` (binary) and `<stem>.ply` (binary) with fields x y z rgb temperature intensity.
void write_cloud(const std::vector<ColouredPoint>& points, const std::string& stem);
/// Reads a PCD written by write_cloud (for tests and users' checks).
std::vector<ColouredPoint> read_cloud_pcd(const std::string& path);

}  // namespace vti::map
