#pragma once
// `vti map`: the temperature-aware 3D map of a run (docs/map.md). Reads the run folder's
// points.ply, turns TIR counts into temperature through the run calibration's radiometric block,
// filters with PCL (voxel grid, statistical outlier removal), writes binary PCD and PLY clouds,
// renders top and oblique views, and with a sequence scores the points against its truth.
#include <nlohmann/json.hpp>
#include <string>

namespace vti::map {

struct MapOptions {
  double voxel_m = 0.05;         ///< voxel-grid leaf size
  int outlier_neighbours = 20;   ///< statistical outlier removal: neighbours per point
  double outlier_std = 2.0;      ///< ... and the threshold in standard deviations of their mean distance
  int image_width = 1600;        ///< width of the rendered PNG (two views side by side)
  /// Points farther from their host camera are left out: a 0.3 m stereo baseline's depth error
  /// grows with the square of the distance, and one far point widens the voxel grid's extent.
  double max_depth_m = 40.0;
  template <class V>
  void visit(V& v) {
    v.field("voxel_m", voxel_m, "voxel-grid leaf size [m]", 0.001, 10.0);
    v.field("outlier_neighbours", outlier_neighbours, "neighbours of the statistical outlier removal", 2, 200);
    v.field("outlier_std", outlier_std, "outlier threshold in standard deviations", 0.1, 20.0);
    v.field("image_width", image_width, "rendered PNG width [px]", 400, 8000);
    v.field("max_depth_m", max_depth_m, "points farther from their host camera are left out [m]", 0.5, 1e4);
  }
};

struct MapRequest {
  std::string run_dir;
  std::string out_dir;
  std::string sequence_dir;  ///< empty: no ground truth drawn, no scoring
  MapOptions options;
};

/// Builds, writes and renders the map; returns the summary written as map.json. Throws
/// vti::Error (one line, naming the file) for bad input: no points, no TIR point, unreadable files.
nlohmann::json build_map(const MapRequest& request);

/// Only the render, into `png_path` (the benchmark's per-sequence figure); the same checks.
void render_map_png(const std::string& run_dir, const std::string& sequence_dir, const std::string& png_path,
                    const MapOptions& options = {});

}  // namespace vti::map
