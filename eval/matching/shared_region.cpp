#include "eval/matching/shared_region.hpp"

#include <algorithm>
#include <cmath>

namespace vti::matching {

cv::Rect2d shared_region_rgb(const CameraCalibration& cam0, const CameraCalibration& cam3, double depth_m, int step_px) {
  // cam3 <- cam0 through the body frame.
  const SE3 T_c3_c0 = cam3.T_b_c.inverse() * cam0.T_b_c;
  double u0 = INFINITY, v0 = INFINITY, u1 = -INFINITY, v1 = -INFINITY;
  const int step = std::max(1, step_px);
  for (int v = 0; v < cam0.model.height; v += step)
    for (int u = 0; u < cam0.model.width; u += step) {
      Vec3 ray;
      if (!cam0.model.unproject(Vec2(u, v), &ray) || !(ray.z() > 0)) continue;
      Vec2 uv3;
      if (!cam3.model.project(T_c3_c0 * (ray * (depth_m / ray.z())), &uv3) || !cam3.model.in_image(uv3)) continue;
      u0 = std::min<double>(u0, u);
      v0 = std::min<double>(v0, v);
      u1 = std::max<double>(u1, u);
      v1 = std::max<double>(v1, v);
    }
  if (!(u1 >= u0)) return {};
  return {u0, v0, u1 - u0 + 1, v1 - v0 + 1};
}

int spread_cell(const Vec2& uv, const cv::Rect2d& region, int image_width, int image_height, int g) {
  const cv::Rect2d r = region.area() > 0 ? region : cv::Rect2d(0, 0, image_width, image_height);
  const int cx = std::clamp(static_cast<int>(std::floor((uv.x() - r.x) * g / r.width)), 0, g - 1);
  const int cy = std::clamp(static_cast<int>(std::floor((uv.y() - r.y) * g / r.height)), 0, g - 1);
  return cy * g + cx;
}

}  // namespace vti::matching
