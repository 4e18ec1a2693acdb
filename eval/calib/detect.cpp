#include "eval/calib/detect.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/thermal/fieldscale.hpp"

namespace vti::calib {

namespace {

cv::Mat grey_float(const cv::Mat& image) {
  cv::Mat g, f;
  if (image.channels() == 3) cv::cvtColor(image, g, cv::COLOR_BGR2GRAY);
  else g = image;
  g.convertTo(f, CV_32F);
  return f;
}

Vec2 apply_h(const cv::Matx33d& H, const Vec2& p) {
  const cv::Vec3d q = H * cv::Vec3d(p.x(), p.y(), 1.0);
  return Vec2(q[0] / q[2], q[1] / q[2]);
}

// Intensity-weighted centroid of circle i inside a window that is a disc on the board (mapped
// by H), against the background of the window's outer ring. RGB (`shaded`): a plane fitted to the
// ring, and weights relative to it (I / background - 1), so that vignetting and veil across the
// window neither pull the centroid towards the brighter side nor weight the circle unevenly.
// TIR: the ring's median, which the blurred tails of the neighbouring circles do not tilt.
// Weights are signed so that background noise averages out instead of pulling the centroid
// towards the window centre.
std::optional<Vec2> weighted_centroid(const cv::Mat& f, const cv::Matx33d& H, const cv::Matx33d& Hinv,
                                      const io::CircleGridTarget& t, int i, double sign, bool shaded) {
  const double R = 0.5 * t.diameter_m;
  const double nn = t.asymmetric ? std::sqrt(2.0) * t.spacing_m : t.spacing_m;
  const double rw = R + 0.45 * (nn - 2 * R), ring_in = R + 0.4 * (rw - R);
  const Vec2 X = t.point(i).head<2>();
  double u0 = 1e9, u1 = -1e9, v0 = 1e9, v1 = -1e9;
  for (int k = 0; k < 16; ++k) {
    const double a = 2 * M_PI * k / 16;
    const Vec2 p = apply_h(H, X + rw * Vec2(std::cos(a), std::sin(a)));
    u0 = std::min(u0, p.x()), u1 = std::max(u1, p.x()), v0 = std::min(v0, p.y()), v1 = std::max(v1, p.y());
  }
  const int ua = std::max(0, static_cast<int>(std::floor(u0))), ub = std::min(f.cols - 1, static_cast<int>(std::ceil(u1)));
  const int va = std::max(0, static_cast<int>(std::floor(v0))), vb = std::min(f.rows - 1, static_cast<int>(std::ceil(v1)));
  if (ua >= ub || va >= vb || ua == 0 || va == 0 || ub == f.cols - 1 || vb == f.rows - 1) return std::nullopt;
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Vec3 b = Vec3::Zero();
  std::vector<float> ring;
  std::vector<std::pair<Vec2, float>> inside;
  for (int v = va; v <= vb; ++v)
    for (int u = ua; u <= ub; ++u) {
      const double d = (apply_h(Hinv, Vec2(u, v)) - X).norm();
      if (d > rw) continue;
      const float val = f.at<float>(v, u);
      if (d >= ring_in) {
        const Vec3 x(1.0, u - u0, v - v0);  // relative to the window corner for conditioning
        A += x * x.transpose(), b += x * val;
        ring.push_back(val);
      }
      inside.emplace_back(Vec2(u, v), val);
    }
  if (ring.size() < 8) return std::nullopt;
  std::nth_element(ring.begin(), ring.begin() + ring.size() / 2, ring.end());
  const Vec3 plane = shaded ? Vec3(A.ldlt().solve(b)) : Vec3(ring[ring.size() / 2], 0.0, 0.0);
  Vec2 sum = Vec2::Zero();
  double wsum = 0;
  for (const auto& [p, val] : inside) {
    const double bg = plane.dot(Vec3(1.0, p.x() - u0, p.y() - v0));
    const double w = shaded ? (bg > 1e-6 ? val / bg - 1.0 : 0.0) : val - bg;
    sum += sign * w * p, wsum += sign * w;
  }
  if (wsum <= 0) return std::nullopt;
  return Vec2(sum / wsum);
}

}  // namespace

cv::Mat detector_image(const cv::Mat& image, Modality modality) {
  if (modality == Modality::kThermal) {
    thermal::Fieldscale fs;
    cv::Mat enhanced = fs.process(image), inverted;
    cv::bitwise_not(enhanced, inverted);  // warm circles -> dark blobs, as the blob detector expects
    return inverted;
  }
  cv::Mat g;
  if (image.channels() == 3) cv::cvtColor(image, g, cv::COLOR_BGR2GRAY);
  else g = image.clone();
  return g;
}

std::optional<Detection> detect_grid(const cv::Mat& image, Modality modality, const io::CircleGridTarget& t,
                                     const CalibOptions& o, std::string* why) {
  cv::Mat g = detector_image(image, modality);
  // Fieldscale stretches the noise of a plain background into speckle that the blob detector
  // would hand to the grid search (which slows down and fails with many false blobs).
  cv::GaussianBlur(g, g, cv::Size(0, 0), o.detector_blur_px);
  cv::SimpleBlobDetector::Params bp;
  bp.minArea = static_cast<float>(o.min_circle_area_px);
  bp.maxArea = static_cast<float>(0.05 * g.total());
  bp.minDistBetweenBlobs = 2.0f;
  bp.filterByCircularity = true;
  bp.minCircularity = 0.6f;  // an ellipse at 60 deg tilt is still above 0.8; speckle is not
  const auto blobs = cv::SimpleBlobDetector::create(bp);
  const cv::Size pattern(t.cols, t.rows);
  const int flags = t.asymmetric ? cv::CALIB_CB_ASYMMETRIC_GRID : cv::CALIB_CB_SYMMETRIC_GRID;
  std::vector<cv::Point2f> found;
  bool ok = cv::findCirclesGrid(g, pattern, found, flags, blobs);
  if (!ok) ok = cv::findCirclesGrid(g, pattern, found, flags | cv::CALIB_CB_CLUSTERING, blobs);
  if (!ok || static_cast<int>(found.size()) != t.size()) {
    *why = "grid not found";
    return std::nullopt;
  }
  std::vector<cv::Point2f> board;
  for (int i = 0; i < t.size(); ++i) board.emplace_back(static_cast<float>(t.point(i).x()), static_cast<float>(t.point(i).y()));
  const cv::Mat Hm = cv::findHomography(board, found, 0);
  if (Hm.empty()) {
    *why = "no homography through the grid";
    return std::nullopt;
  }
  const cv::Matx33d H(Hm), Hinv = H.inv();
  Detection d;
  double ss = 0;
  for (int i = 0; i < t.size(); ++i) {
    const Vec2 p = apply_h(H, t.point(i).head<2>());
    ss += (p - Vec2(found[i].x, found[i].y)).squaredNorm();
  }
  d.fit_rms_px = std::sqrt(ss / t.size());
  if (d.fit_rms_px > o.detection_fit_px) {
    *why = fmt::format("homography fit {:.2f} px > {:.2f} px (mis-ordered grid)", d.fit_rms_px, o.detection_fit_px);
    return std::nullopt;
  }
  // The board's printed face is seen from the front: the board-to-image map keeps orientation.
  const Vec2 c = apply_h(H, Vec2(0.5 * t.width(), 0.5 * t.height()));
  const Vec2 dx = apply_h(H, Vec2(0.5 * t.width() + 1e-3, 0.5 * t.height())) - c;
  const Vec2 dy = apply_h(H, Vec2(0.5 * t.width(), 0.5 * t.height() + 1e-3)) - c;
  if (dx.x() * dy.y() - dx.y() * dy.x() <= 0) {
    *why = "mirrored grid ordering";
    return std::nullopt;
  }
  const cv::Mat f = o.refine_centres ? grey_float(image) : cv::Mat();
  const double sign = modality == Modality::kThermal ? 1.0 : -1.0;  // warm circles / dark circles
  for (int i = 0; i < t.size(); ++i) {
    Vec2 p(found[i].x, found[i].y);
    if (o.refine_centres) {
      const auto w = weighted_centroid(f, H, Hinv, t, i, sign, modality == Modality::kRgb);
      if (!w) {
        *why = "a circle too close to the image border (or too small for its window)";
        return std::nullopt;
      }
      p = *w;
    }
    d.centres.push_back(p);
  }
  return d;
}

}  // namespace vti::calib
