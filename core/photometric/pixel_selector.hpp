#pragma once
// DSO-style gradient-adaptive pixel selection (PixelSelector2): per 32x32 block a threshold of
// median gradient + 7, smoothed over 3x3 blocks; three nested cell sizes, each falling back to a
// coarser pyramid level at 0.75x the threshold, so that weakly textured areas still get points.
#include <vector>

#include "core/photometric/image_pyramid.hpp"

namespace vti::photometric {

struct PixelSelectorOptions {
  int block_size = 32;            ///< side of the blocks the threshold is computed over
  double threshold_offset = 7.0;  ///< added to the block's median gradient magnitude
  double fallback_factor = 0.75;  ///< threshold factor per coarser fallback level
  int target_points = 1500;       ///< desired number of candidates per keyframe
  int iterations = 3;             ///< re-runs adjusting the cell size towards the target
  template <class V>
  void visit(V& v) {
    v.field("block_size", block_size, "block side for the adaptive gradient threshold [px]", 8, 128);
    v.field("threshold_offset", threshold_offset, "added to the block median gradient", 0.0, 100.0);
    v.field("fallback_factor", fallback_factor, "threshold factor for each coarser fallback level", 0.1, 1.0);
    v.field("target_points", target_points, "candidate points per keyframe", 10, 20000);
    v.field("iterations", iterations, "cell-size adaptation passes", 1, 10);
  }
};

struct SelectedPixel {
  int x = 0, y = 0;    ///< level-0 pixel
  int level = 0;       ///< 0, 1 or 2: the level at which it beat the threshold (DSO's "type")
  float grad = 0;      ///< gradient magnitude at level 0
};

/// Selects pixels on level 0 of `pyr` (at least `border` px from the edge).
std::vector<SelectedPixel> select_pixels(const ImagePyramid& pyr, const PixelSelectorOptions& options,
                                         int border = 4);

/// The smoothed per-block threshold map (for tests and pictures): thresholds[by * nbx + bx].
std::vector<float> block_thresholds(const GradientImage& level0, int block_size, double offset, int* nbx, int* nby);

}  // namespace vti::photometric
