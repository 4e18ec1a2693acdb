#include "core/photometric/undistorter.hpp"

#include <opencv2/imgproc.hpp>

namespace vti::photometric {

Undistorter::Undistorter(const CameraModel& cam) {
  distorted_ = cam;
  pinhole_ = cam;
  pinhole_.distortion = Distortion::kNone;
  pinhole_.coeffs = {0, 0, 0, 0};
  identity_ = cam.distortion == Distortion::kNone;
  if (identity_) return;
  map_x_.create(cam.height, cam.width, CV_32FC1);
  map_y_.create(cam.height, cam.width, CV_32FC1);
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const Vec2 xn((x - cam.cx) / cam.fx, (y - cam.cy) / cam.fy);
      const Vec2 xd = cam.distort(xn);
      map_x_.at<float>(y, x) = static_cast<float>(cam.fx * xd.x() + cam.cx);
      map_y_.at<float>(y, x) = static_cast<float>(cam.fy * xd.y() + cam.cy);
    }
}

bool Undistorter::to_pinhole(const Vec2& raw_px, Vec2* out) const {
  const Vec2 xd((raw_px.x() - pinhole_.cx) / pinhole_.fx, (raw_px.y() - pinhole_.cy) / pinhole_.fy);
  Vec2 xn = xd;
  if (!identity_ && !distorted_.undistort(xd, &xn)) return false;
  *out = Vec2(pinhole_.fx * xn.x() + pinhole_.cx, pinhole_.fy * xn.y() + pinhole_.cy);
  return true;
}

Vec2 Undistorter::distorted_pixel(const Vec2& uv) const {
  if (identity_) return uv;
  const auto& c = distorted_;
  const Vec2 xd = c.distort(Vec2((uv.x() - c.cx) / c.fx, (uv.y() - c.cy) / c.fy));
  return Vec2(c.fx * xd.x() + c.cx, c.fy * xd.y() + c.cy);
}

cv::Mat Undistorter::apply(const cv::Mat& img) const {
  if (identity_) return img;
  cv::Mat out;
  cv::remap(img, out, map_x_, map_y_, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return out;
}

}  // namespace vti::photometric
