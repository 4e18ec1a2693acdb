#pragma once
// From correspondences to labelled metric points. Each match is triangulated in the rectified
// pair to an inverse depth rho_hat = 1/z in cam0 with sigma_rho from the disparity noise
// (rho = d / (f B) in the rectified frame, ../shared/FACTS.md F), then gated. Passing every gate
// makes a prior; failing any makes a seed carrying the first reason that failed.
#include <vector>

#include "core/matching/matcher.hpp"

namespace vti::matching {

struct TriangulationOptions {
  double max_epipolar_px = 1.5;      // |dy| in the rectified pair
  double min_disparity_px = 1.0;     // below this, depth is noise
  double max_disparity_px = 0.0;     // 0 = derived from min_depth_m
  double min_depth_m = 0.5;
  double max_depth_m = 80.0;
  double max_reprojection_px = 1.0;  // in each raw image
  double sigma_disparity_px = 0.5;   // matcher's disparity noise, for sigma_rho
  double max_rel_sigma = 0.05;       // precision gate: sigma_rho / rho = sigma_d / d at most this; 0 = off

  template <class V>
  void visit(V& v) {
    v.field("max_epipolar_px", max_epipolar_px, "epipolar gate: vertical offset in the rectified pair [px]", 0.0, 50.0);
    v.field("min_disparity_px", min_disparity_px, "smallest accepted rectified disparity [px]", 0.0, 100.0);
    v.field("max_disparity_px", max_disparity_px, "largest accepted disparity [px]; 0 = f*B/min_depth_m", 0.0, 10000.0);
    v.field("min_depth_m", min_depth_m, "nearest accepted depth along cam0's axis [m]", 0.01, 1000.0);
    v.field("max_depth_m", max_depth_m, "farthest accepted depth along cam0's axis [m]", 0.01, 10000.0);
    v.field("max_reprojection_px", max_reprojection_px, "reprojection gate in each raw image [px]", 0.0, 50.0);
    v.field("sigma_disparity_px", sigma_disparity_px, "disparity standard deviation used for sigma_rho [px]", 0.01, 20.0);
    v.field("max_rel_sigma", max_rel_sigma,
            "precision gate: a match whose relative inverse-depth sigma (sigma_disparity_px / d) exceeds this is a seed "
            "(reason disparity_range); 0 = off",
            0.0, 10.0);
  }
};

/// Triangulates and gates one correspondence.
MatchPoint triangulate_match(const Correspondence& c, const StereoRectifier& rect, const TriangulationOptions& opt);

/// Splits a match set into priors and seeds.
void triangulate_matches(const MatchSet& set, const StereoRectifier& rect, const TriangulationOptions& opt,
                         std::vector<MatchPoint>* priors, std::vector<MatchPoint>* seeds);

}  // namespace vti::matching
