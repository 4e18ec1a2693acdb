#include "eval/matching/rectified_gt.hpp"

#include <cmath>
#include <vector>

#include "eval/matching/prior_scoring.hpp"

namespace vti::matching {

bool gt_rectified_match(const StereoRectifier& R, const SE3& T_r_l, const cv::Mat& depth, const Vec2& rect_left,
                        double right_border, Vec2* uv_left, Vec2* rect_right) {
  if (!R.rect_to_left(rect_left, uv_left) || !R.left().model.in_image(*uv_left)) return false;
  const double z = gt_depth_at(depth, *uv_left);
  Vec3 ray;
  Vec2 uv3;
  if (z <= 0 || !R.left().model.unproject(*uv_left, &ray)) return false;
  if (!R.right().model.project(T_r_l * (ray * (z / ray.z())), &uv3)) return false;
  if (right_border >= 0 && !R.right().model.in_image(uv3, right_border)) return false;
  return R.right_to_rect(uv3, rect_right);
}

cv::Mat gt_disparity_map(const StereoRectifier& R, const SE3& T_r_l, const cv::Mat& depth, cv::Size size) {
  cv::Mat d(size, CV_32F, cv::Scalar(NAN));
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      Vec2 uv, rr;
      if (gt_rectified_match(R, T_r_l, depth, Vec2(x, y), -1.0, &uv, &rr)) d.at<float>(y, x) = static_cast<float>(x - rr.x());
    }
  return d;
}

double gt_disparity_of_right_pixel(const cv::Mat& dmap, double x_r, int y, double d_min, double d_max) {
  if (y < 0 || y >= dmap.rows) return NAN;
  const float* row = dmap.ptr<float>(y);
  const int x0 = std::max(0, static_cast<int>(std::floor(x_r + d_min)));
  const int x1 = std::min(dmap.cols - 2, static_cast<int>(std::ceil(x_r + d_max)));
  double best = NAN;
  for (int x = x0; x <= x1; ++x) {
    const double a = row[x], b = row[x + 1];
    if (!std::isfinite(a) || !std::isfinite(b) || std::abs(a - b) > 1.0) continue;
    // f(x) = x - d(x) - x_r rises through 0 where the left pixel lands on x_r.
    const double fa = x - a - x_r, fb = x + 1 - b - x_r;
    if (fa != 0 && (fa > 0) == (fb > 0)) continue;
    const double t = fa == fb ? 0.0 : fa / (fa - fb);
    const double d = a + t * (b - a);
    if (!(d <= best)) best = d;  // the first one, or a nearer surface
  }
  return best;
}

double similarity_at(const PreparedImage& left, const PreparedImage& right, double x_l, double x_r, int y) {
  if (!left.subpixel_window_on_content(x_l, y) || !right.subpixel_window_on_content(x_r, y)) return NAN;
  const DenseDescriptor &l = *left.descriptor, &r = *right.descriptor;
  std::vector<float> a(l.size()), b(r.size());
  if (l.extract_subpixel(x_l, y, a.data()) <= 0 || r.extract_subpixel(x_r, y, b.data()) <= 0) return NAN;
  double s = 0;
  for (int i = 0; i < l.size(); ++i) s += double(a[i]) * b[i];
  return s;
}

}  // namespace vti::matching
