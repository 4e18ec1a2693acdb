#include "core/geometry/rectify.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "core/common/error.hpp"

namespace vti {

namespace {

struct Box {
  double x0 = std::numeric_limits<double>::lowest(), x1 = std::numeric_limits<double>::max();
  double y0 = std::numeric_limits<double>::lowest(), y1 = std::numeric_limits<double>::max();
};

// Samples along the image border, as pixel centres, tagged by side (0 left, 1 right, 2 top, 3 bottom).
std::vector<std::pair<int, Vec2>> border_samples(const CameraModel& cam, int per_side = 64) {
  std::vector<std::pair<int, Vec2>> out;
  const double w = cam.width - 1.0, h = cam.height - 1.0;
  for (int i = 0; i <= per_side; ++i) {
    const double s = static_cast<double>(i) / per_side;
    out.push_back({0, Vec2(0.0, s * h)});
    out.push_back({1, Vec2(w, s * h)});
    out.push_back({2, Vec2(s * w, 0.0)});
    out.push_back({3, Vec2(s * w, h)});
  }
  return out;
}

// Largest normalised radius |(x, y)| of the image's undistorted border. Rays beyond it are not
// imaged; checking it keeps polynomial distortion from folding far-off rays back into the image.
double max_normalised_radius(const CameraModel& cam) {
  double r = 0;
  for (const auto& [side, uv] : border_samples(cam)) {
    Vec3 ray;
    if (cam.unproject(uv, &ray)) r = std::max(r, ray.head<2>().norm());
  }
  return r;
}

double mean_focal(const CameraModel& c) { return 0.5 * (c.fx + c.fy); }

}  // namespace

StereoRectification StereoRectification::compute(const CameraModel& cam_l, const SE3& T_b_cl,
                                                 const CameraModel& cam_r, const SE3& T_b_cr,
                                                 const RectifyOptions& options) {
  require(cam_l.width > 0 && cam_l.height > 0 && cam_r.width > 0 && cam_r.height > 0,
          "rectification needs cameras with a resolution");
  StereoRectification s;
  s.cam_[0] = cam_l;
  s.cam_[1] = cam_r;
  s.T_b_c_[0] = T_b_cl;
  s.T_b_c_[1] = T_b_cr;

  const SE3 T_cl_cr = T_b_cl.inverse() * T_b_cr;
  const Vec3 c_r = T_cl_cr.translation();  // right centre in the left camera frame
  s.baseline_ = c_r.norm();
  require(s.baseline_ > 1e-6, "stereo cameras share one optical centre; nothing to rectify");

  // Bouguet-like common orientation: x along the baseline, z the mean optical axis made
  // orthogonal to it, y completing a right-handed frame (pointing down like the cameras' y).
  const Vec3 e1 = c_r / s.baseline_;
  const Vec3 z_mean = Vec3::UnitZ() + T_cl_cr.rotation().col(2);
  Vec3 e2 = z_mean.cross(e1);
  require(e2.norm() > 1e-6, "the baseline is parallel to the viewing direction; cannot rectify");
  e2.normalize();
  const Vec3 e3 = e1.cross(e2);
  Mat3 R_cl_rl;
  R_cl_rl << e1, e2, e3;
  s.R_c_rc_[0] = R_cl_rl;
  s.R_c_rc_[1] = T_cl_cr.rotation().transpose() * R_cl_rl;

  // Shared focal length.
  double f = options.focal;
  if (f <= 0) {
    const double fl = mean_focal(cam_l), fr = mean_focal(cam_r);
    if (options.focal_policy == "min") f = std::min(fl, fr);
    else if (options.focal_policy == "max") f = std::max(fl, fr);
    else if (options.focal_policy == "mean") f = 0.5 * (fl + fr);
    else if (options.focal_policy == "left") f = fl;
    else if (options.focal_policy == "right") f = fr;
    else throw Error("unknown focal_policy '" + options.focal_policy + "'", {"", 0, "focal_policy"});
  }

  // Field of view of each camera in rectified normalised coordinates.
  const bool inner = options.region == "inner";
  if (!inner && options.region != "outer")
    throw Error("unknown region '" + options.region + "' (inner|outer)", {"", 0, "region"});
  Box common;
  if (!inner) common = Box{std::numeric_limits<double>::max(), std::numeric_limits<double>::lowest(),
                           std::numeric_limits<double>::max(), std::numeric_limits<double>::lowest()};
  for (int k = 0; k < 2; ++k) {
    Box box{std::numeric_limits<double>::lowest(), std::numeric_limits<double>::max(),
            std::numeric_limits<double>::lowest(), std::numeric_limits<double>::max()};
    for (const auto& [side, uv] : border_samples(s.cam_[k])) {
      Vec3 ray;
      if (!s.cam_[k].unproject(uv, &ray)) continue;
      const Vec3 r = s.R_c_rc_[k].transpose() * ray;
      if (r.z() <= 1e-6) continue;
      const double x = r.x() / r.z(), y = r.y() / r.z();
      if (inner) {
        // The inscribed box: the innermost point of each border curve.
        if (side == 0) box.x0 = std::max(box.x0, x);
        if (side == 1) box.x1 = std::min(box.x1, x);
        if (side == 2) box.y0 = std::max(box.y0, y);
        if (side == 3) box.y1 = std::min(box.y1, y);
      } else {
        common.x0 = std::min(common.x0, x);
        common.x1 = std::max(common.x1, x);
        common.y0 = std::min(common.y0, y);
        common.y1 = std::max(common.y1, y);
      }
    }
    if (inner) {
      common.x0 = std::max(common.x0, box.x0);
      common.x1 = std::min(common.x1, box.x1);
      common.y0 = std::max(common.y0, box.y0);
      common.y1 = std::min(common.y1, box.y1);
    }
  }
  require(common.x1 > common.x0 && common.y1 > common.y0,
          "the two cameras share no common field of view after rectification");

  // Size and principal point so that pixel 0 sits on the region's edge; capped against blow-ups.
  const double cap = options.max_size_factor * std::max({cam_l.width, cam_l.height, cam_r.width, cam_r.height});
  auto fit = [&](double lo, double hi, int* size, double* c) {
    double span = f * (hi - lo);
    double mid = 0.5 * (lo + hi);
    if (span > cap) span = cap;
    *size = std::max(1, static_cast<int>(std::floor(span)) + 1);
    *c = -f * mid + 0.5 * (*size - 1);
  };
  CameraModel rect;
  rect.fx = rect.fy = f;
  rect.distortion = Distortion::kNone;
  fit(common.x0, common.x1, &rect.width, &rect.cx);
  fit(common.y0, common.y1, &rect.height, &rect.cy);
  s.rect_ = rect;
  s.build_maps();
  return s;
}

SE3 StereoRectification::T_b_rc(StereoSide side) const {
  const int k = static_cast<int>(side);
  return T_b_c_[k] * SE3(R_c_rc_[k], Vec3::Zero());
}

bool StereoRectification::original_to_rectified(StereoSide side, const Vec2& uv, Vec2* uv_rect) const {
  const int k = static_cast<int>(side);
  Vec3 ray;
  if (!cam_[k].unproject(uv, &ray)) return false;
  return rect_.project(R_c_rc_[k].transpose() * ray, uv_rect);
}

bool StereoRectification::rectified_to_original(StereoSide side, const Vec2& uv_rect, Vec2* uv) const {
  const int k = static_cast<int>(side);
  const Vec3 ray_rc((uv_rect.x() - rect_.cx) / rect_.fx, (uv_rect.y() - rect_.cy) / rect_.fy, 1.0);
  return cam_[k].project(R_c_rc_[k] * ray_rc, uv);
}

void StereoRectification::build_maps() {
  for (int k = 0; k < 2; ++k) {
    const double r_max = 1.05 * max_normalised_radius(cam_[k]);
    cv::Mat mx(rect_.height, rect_.width, CV_32FC1), my(rect_.height, rect_.width, CV_32FC1);
    const CameraModel& cam = cam_[k];
    const Mat3& R = R_c_rc_[k];
    for (int v = 0; v < rect_.height; ++v) {
      float* px = mx.ptr<float>(v);
      float* py = my.ptr<float>(v);
      for (int u = 0; u < rect_.width; ++u) {
        const Vec3 p = R * Vec3((u - rect_.cx) / rect_.fx, (v - rect_.cy) / rect_.fy, 1.0);
        Vec2 uv;
        const bool ok = p.z() > 1e-6 && Vec2(p.x() / p.z(), p.y() / p.z()).norm() <= r_max && cam.project(p, &uv) &&
                        cam.in_image(uv, -0.5);
        px[u] = ok ? static_cast<float>(uv.x()) : -1.f;
        py[u] = ok ? static_cast<float>(uv.y()) : -1.f;
      }
    }
    map_x_[k] = mx;
    map_y_[k] = my;
  }
}

cv::Mat StereoRectification::rectify_image(StereoSide side, const cv::Mat& image) const {
  const int k = static_cast<int>(side);
  require(image.cols == cam_[k].width && image.rows == cam_[k].height,
          "image is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) + ", the camera is " +
              std::to_string(cam_[k].width) + "x" + std::to_string(cam_[k].height));
  cv::Mat out;
  cv::remap(image, out, map_x_[k], map_y_[k], cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
  return out;
}

}  // namespace vti
