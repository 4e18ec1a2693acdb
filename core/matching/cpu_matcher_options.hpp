#pragma once
// The CPU matcher's options (configs/matching.json "cpu"). docs/matching.md explains each check.
namespace vti::matching {

struct CpuMatcherOptions {
  double ngf_eps = 4.0;             // NGF edge scale (0..255 gradient units)
  double ngf2_coarse_weight = 1.0;  // weight of the descriptor's coarse half against the fine half
  int grid_cell_px = 8;             // one candidate per cell of the rectified RGB image
  double min_gradient = 6.0;        // candidate gradient floor (0..255 scale, Sobel/8)
  double min_score = 0.55;          // cosine similarity floor of the best match
  double uniqueness_ratio = 1.8;    // second-best cost (>= 2 px away) / best cost, cost = 1 - similarity
  double lr_tolerance_px = 0.3;     // left-right consistency on sub-pixel disparities
  double split_tolerance_px = 0.5;  // half-window disparity agreement (depth edges); 0 = off
  double coarse_tolerance_px = 1.5; // half-resolution search must agree within this [px]; 0 = off
  int coarse_levels = 1;            // pyramid levels of the coarse check (tolerance doubles per level)
  int min_support = 4;              // neighbouring matches at a compatible disparity required; 0 = off
  double support_radius_px = 40.0;  // neighbourhood of the support check (rectified RGB) [px]
  double support_slope = 0.15;      // allowed disparity change per pixel of distance (slanted surfaces)
  double min_tir_gradient = 4.0;    // TIR gradient floor at the matched centre (0..255 scale); 0 = off
  double tir_candidate_gradient = 8.0;     // TIR-side candidates: the TIR gradient a candidate needs
  double max_orientation_diff_deg = 25.0;  // RGB/TIR edge orientation agreement at the centre
  double subpixel_step = 0.125;     // fine search step on interpolated descriptors [px]; 0 = parabola only
  double destripe_px = 8.0;         // TIR column-pattern removal: high-pass scale [px]; 0 = off
  double noise_snr_rgb = 10.0;      // RGB gradient >= this * the RGB noise sigma (candidates, TIR side's centre); 0 = off
  double max_clipped_fraction = 0.05;  // clipped (>= clip_level) share of either descriptor window; 1 = off
  double clip_level = 250.0;        // grey level counted as clipped (saturated) in both 8-bit images
  double min_curvature = 0.02;      // fine cost's second derivative at its minimum [1/px^2]; 0 = off
  double min_depth_m = 1.0;         // nearest searched depth; 0 = from PairGeometry
  double max_depth_m = 0.0;         // farthest searched depth; 0 = from PairGeometry
  bool tir_candidates = true;       // also pick candidates in the TIR image and search the RGB row for them
  int tir_grid_cell_px = 0;         // the TIR-side candidates' grid cell [px]; 0 = grid_cell_px
  // Growing: candidates the full-range search left unmatched are searched again, only near the
  // disparity their accepted neighbours agree on.
  int grow_rounds = 1;              // rounds of growing (each from the matches of the round before); 0 = off
  double grow_radius_px = 24.0;     // accepted matches within this distance predict a candidate's disparity [px]
  int grow_min_neighbours = 3;      // ... at least this many, all within grow_window_px of their median
  double grow_window_px = 2.0;      // the search window around the prediction: +- this [px]
  double grow_uniqueness = 3.0;     // uniqueness ratio inside the window (runner-up >= 2 px from the best)
  int grow_grid_cell_px = 4;        // the growing pass's candidate grid, both sides [px]; 0 = the first pass's
  int grow_max_searches = 300;      // windowed searches per side and round at most (spread sample); 0 = no bound

  template <class V>
  void visit(V& v) {
    v.field("ngf_eps", ngf_eps,
            "NGF edge scale: gradients well above it count fully, weaker ones (texture, noise) less (0..255 scale)", 0.1, 255.0);
    v.field("ngf2_coarse_weight", ngf2_coarse_weight, "weight of the descriptor's coarse (twice-smoothed, 9-px cell) half",
            0.0, 10.0);
    v.field("grid_cell_px", grid_cell_px, "candidate grid cell size in the rectified RGB image [px]", 4, 128);
    v.field("min_gradient", min_gradient, "minimum RGB gradient of a candidate (0..255 scale)", 0.0, 255.0);
    v.field("min_score", min_score, "minimum descriptor similarity of an accepted match", -1.0, 1.0);
    v.field("uniqueness_ratio", uniqueness_ratio, "second-best cost (at least 2 px away) over best cost must reach this", 1.0,
            10.0);
    v.field("lr_tolerance_px", lr_tolerance_px, "left-right consistency tolerance on sub-pixel disparities [px]", 0.0, 10.0);
    v.field("split_tolerance_px", split_tolerance_px,
            "each half of the descriptor window (left/right/top/bottom) must find the disparity within this [px]; 0 = off",
            0.0, 10.0);
    v.field("subpixel_step", subpixel_step,
            "sub-pixel refinement: search step on interpolated descriptors over +-1 px; 0 = parabola on the integer costs",
            0.0, 0.5);
    v.field("min_tir_gradient", min_tir_gradient,
            "the TIR gradient at the matched pixel must reach this (0..255 scale, like min_gradient); 0 = off", 0.0, 255.0);
    v.field("tir_candidate_gradient", tir_candidate_gradient,
            "TIR-side candidates (tir_candidates): the TIR gradient floor of a candidate (0..255 scale, like min_gradient)",
            0.0, 255.0);
    v.field("max_orientation_diff_deg", max_orientation_diff_deg,
            "RGB and TIR edge orientations (mod 180) at the match must agree within this [deg] (with min_tir_gradient)",
            0.0, 90.0);
    v.field("coarse_tolerance_px", coarse_tolerance_px,
            "multi-scale check: the best disparity at half resolution (x2) must agree within this [px]; 0 = off", 0.0, 50.0);
    v.field("coarse_levels", coarse_levels,
            "pyramid levels the coarse check runs on (level l: tolerance coarse_tolerance_px * 2^(l-1))", 1, 5);
    v.field("min_support", min_support, "other matches within support_radius_px at a compatible disparity a match needs; 0 = off", 0, 100);
    v.field("support_radius_px", support_radius_px, "radius of the neighbour-support check [px]", 1.0, 1000.0);
    v.field("support_slope", support_slope, "compatible: |d_i - d_j| <= 1 px + slope * distance [px/px]", 0.0, 10.0);
    v.field("destripe_px", destripe_px,
            "remove the TIR column pattern (per-column median of a horizontal high-pass of this sigma) before matching; 0 = off",
            0.0, 1000.0);
    v.field("noise_snr_rgb", noise_snr_rgb,
            "RGB floor relative to the image's own noise: an RGB-side candidate's ranked gradient, and the RGB gradient at a "
            "TIR-side match, must reach this times the estimated pixel noise sigma (grey levels); 0 = off",
            0.0, 1000.0);
    v.field("max_clipped_fraction", max_clipped_fraction,
            "largest share of clipped pixels (>= clip_level) in the descriptor window of either image; 1 = off", 0.0, 1.0);
    v.field("clip_level", clip_level, "grey level (8-bit) at or above which a pixel counts as clipped", 1.0, 255.0);
    v.field("min_curvature", min_curvature,
            "sharpness of the cost minimum: second derivative of the fine (sub-pixel) cost at its minimum must reach this "
            "[1/px^2]; 0 = off",
            0.0, 100.0);
    v.field("min_depth_m", min_depth_m, "nearest searched depth [m]; 0 = the pipeline's depth range", 0.0, 1000.0);
    v.field("max_depth_m", max_depth_m, "farthest searched depth [m]; 0 = the pipeline's depth range", 0.0, 10000.0);
    v.field("tir_candidates", tir_candidates,
            "also pick candidates in the rectified TIR image (same grid and checks, roles swapped) and search the RGB row; "
            "matches within 2 px of an RGB-side one are dropped");
    v.field("tir_grid_cell_px", tir_grid_cell_px, "grid cell of the TIR-side candidates [px]; 0 = grid_cell_px", 0, 128);
    v.field("grow_rounds", grow_rounds,
            "rounds of growing from the accepted matches: unmatched candidates searched only near the disparity of their "
            "accepted neighbours; 0 = off",
            0, 20);
    v.field("grow_radius_px", grow_radius_px, "growing: accepted matches within this distance predict a candidate's disparity [px]",
            1.0, 1000.0);
    v.field("grow_min_neighbours", grow_min_neighbours,
            "growing: accepted neighbours a candidate needs, all within grow_window_px of their median disparity", 1, 100);
    v.field("grow_window_px", grow_window_px, "growing: search +- this around the predicted disparity [px]", 1.0, 50.0);
    v.field("grow_uniqueness", grow_uniqueness, "growing: uniqueness ratio inside the window (runner-up >= 2 px away)", 1.0, 10.0);
    v.field("grow_grid_cell_px", grow_grid_cell_px,
            "growing: candidate grid cell of both sides [px] (denser than the first pass's: the window makes them affordable); "
            "0 = grid_cell_px / tir_grid_cell_px",
            0, 128);
    v.field("grow_max_searches", grow_max_searches,
            "growing: at most this many windowed searches per side and round, the candidates with a prediction evenly "
            "thinned (bounds the cost on dense texture); 0 = no bound",
            0, 1000000);
  }
};

}  // namespace vti::matching
