#pragma once
// A textured plane rendered exactly by ray casting: gives image pairs with known depth and pose.
#include <opencv2/core.hpp>

#include "core/geometry/camera.hpp"
#include "tests/photometric/synthetic_images.hpp"

namespace vti::test {

struct PlaneScene {
  Vec3 n_w = Vec3(0.1, -0.05, 1.0).normalized();  ///< plane n . X = d in the world
  double d = 5.0;
  double tex_scale = 30.0;

  /// Renders the camera at T_w_c; `depth` (optional, CV_32F) receives z in the camera.
  cv::Mat render(const CameraModel& K, const SE3& T_w_c, cv::Mat* depth = nullptr) const {
    cv::Mat img(K.height, K.width, CV_32FC1);
    if (depth) depth->create(K.height, K.width, CV_32FC1);
    const Mat3 R = T_w_c.rotation();
    const Vec3 o = T_w_c.translation();
    for (int y = 0; y < K.height; ++y)
      for (int x = 0; x < K.width; ++x) {
        const Vec3 ray((x - K.cx) / K.fx, (y - K.cy) / K.fy, 1.0);
        const Vec3 dir = R * ray;
        const double s = (d - n_w.dot(o)) / n_w.dot(dir);
        const Vec3 P = o + s * dir;
        img.at<float>(y, x) = static_cast<float>(texture_value(P.x() * tex_scale, P.y() * tex_scale, 7));
        if (depth) depth->at<float>(y, x) = static_cast<float>(s);
      }
    return img;
  }
};

inline CameraModel test_camera(int w = 320, int h = 256) {
  CameraModel K;
  K.width = w;
  K.height = h;
  K.fx = K.fy = 250;
  K.cx = w / 2.0 - 0.5;
  K.cy = h / 2.0 - 0.5;
  return K;
}

}  // namespace vti::test
