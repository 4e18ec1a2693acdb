#include "eval/matching/prior_scoring.hpp"

#include <algorithm>
#include <cmath>

#include "eval/matching/shared_region.hpp"

namespace vti::matching {

double gt_depth_at(const cv::Mat& depth, const Vec2& uv) {
  const int x = static_cast<int>(std::lround(uv.x())), y = static_cast<int>(std::lround(uv.y()));
  if (x < 0 || y < 0 || x >= depth.cols || y >= depth.rows) return 0;
  const float zn = depth.at<float>(y, x);
  if (!std::isfinite(zn) || !(zn > 0)) return 0;
  // Matches sit at sub-pixel positions: on one surface the inverse depth of the four
  // neighbours is interpolated (affine on a plane); across a depth edge the nearest pixel wins.
  const int x0 = static_cast<int>(std::floor(uv.x())), y0 = static_cast<int>(std::floor(uv.y()));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= depth.cols || y0 + 1 >= depth.rows) return zn;
  double inv[4], lo = INFINITY, hi = 0;
  for (int k = 0; k < 4; ++k) {
    const float z = depth.at<float>(y0 + k / 2, x0 + k % 2);
    if (!std::isfinite(z) || !(z > 0)) return zn;
    inv[k] = 1.0 / z;
    lo = std::min(lo, inv[k]);
    hi = std::max(hi, inv[k]);
  }
  // A plane keeps the 2x2 in a narrow band (bilinear inverse depth is then exact); a wider
  // spread is a depth edge.
  if (hi > 1.1 * lo || std::abs(inv[0] + inv[3] - inv[1] - inv[2]) > 0.01 * lo) return zn;
  const double fx = uv.x() - x0, fy = uv.y() - y0;
  const double r = (1 - fy) * ((1 - fx) * inv[0] + fx * inv[1]) + fy * ((1 - fx) * inv[2] + fx * inv[3]);
  return 1.0 / r;
}

bool on_depth_edge(const cv::Mat& depth, const Vec2& uv, double rel) {
  const int x0 = static_cast<int>(std::lround(uv.x())), y0 = static_cast<int>(std::lround(uv.y()));
  if (x0 < 1 || y0 < 1 || x0 + 1 >= depth.cols || y0 + 1 >= depth.rows) return true;
  double inv[3][3];
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      const float z = depth.at<float>(y0 - 1 + j, x0 - 1 + i);
      if (!(z > 0) || !std::isfinite(z)) return true;
      inv[j][i] = 1.0 / z;
    }
  // Inverse depth is affine in the image on a plane, so its second differences vanish there
  // (a slanted road is no edge); a depth discontinuity makes them jump.
  double worst = 0;
  for (int k = 0; k < 3; ++k) {
    worst = std::max(worst, std::abs(inv[k][0] - 2 * inv[k][1] + inv[k][2]));
    worst = std::max(worst, std::abs(inv[0][k] - 2 * inv[1][k] + inv[2][k]));
  }
  return worst > rel * inv[1][1];
}

PriorScore score_priors(const std::vector<MatchPoint>& priors, const cv::Mat& depth_gt, const CameraModel& cam0,
                        const PriorScoringOptions& opt) {
  PriorScore s;
  s.priors = priors.size();
  const int g = std::max(1, opt.spread_grid);
  std::vector<int> cells(static_cast<size_t>(g) * g, 0);
  std::vector<int> cells_image(cells);
  s.per_prior_rel.assign(priors.size(), NAN);
  s.per_prior_rho_gt.assign(priors.size(), NAN);
  s.per_prior_edge.assign(priors.size(), 0);
  for (size_t i = 0; i < priors.size(); ++i) {
    const MatchPoint& p = priors[i];
    s.tir_side += p.tir_side;
    s.grown += p.grown;
    ++cells[spread_cell(p.uv_rgb, opt.spread_region, cam0.width, cam0.height, g)];
    ++cells_image[spread_cell(p.uv_rgb, cv::Rect2d(), cam0.width, cam0.height, g)];
    const double z = gt_depth_at(depth_gt, p.uv_rgb);
    if (z <= 0 || !(p.rho_hat > 0)) continue;
    const double rho_gt = 1.0 / z;
    const double e = std::abs(p.rho_hat - rho_gt) / rho_gt;
    const bool inlier = e < opt.inlier_rel;
    s.per_prior_rel[i] = e;
    s.per_prior_rho_gt[i] = rho_gt;
    s.rel.push_back(e);
    s.signed_rel.push_back(p.rho_hat / rho_gt - 1.0);
    // rho is proportional to the rectified disparity along one ray, so d_gt = d * rho_gt / rho_hat.
    s.disparity_error_px.push_back(p.disparity_px * (1.0 - rho_gt / p.rho_hat));
    ++s.with_gt;
    if (inlier) ++s.inliers;
    if (p.tir_side) {
      ++s.tir_side_with_gt;
      if (inlier) ++s.tir_side_inliers;
    }
    if (p.grown) {
      ++s.grown_with_gt;
      if (inlier) ++s.grown_inliers;
    }
    if (on_depth_edge(depth_gt, p.uv_rgb, opt.edge_rel)) {
      ++s.on_depth_edge;
      s.per_prior_edge[i] = 1;
    } else {
      ++s.with_gt_off_edge;
      if (inlier) ++s.inliers_off_edge;
    }
  }
  s.spread_max_cell_fraction =
      priors.empty() ? NAN : *std::max_element(cells.begin(), cells.end()) / static_cast<double>(priors.size());
  s.spread_max_cell_fraction_image =
      priors.empty() ? NAN : *std::max_element(cells_image.begin(), cells_image.end()) / static_cast<double>(priors.size());
  return s;
}

}  // namespace vti::matching
