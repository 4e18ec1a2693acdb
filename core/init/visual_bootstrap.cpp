#include "core/init/visual_bootstrap.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

namespace vti::init {

namespace {
cv::Mat to_u8(const cv::Mat& im) {
  if (im.type() == CV_8UC1) return im;
  cv::Mat out;
  im.convertTo(out, CV_8UC1);
  return out;
}

// Epipolar distance of x1 from the line of x0 for E = [t]x R, in normalised units.
double epipolar_distance(const Vec3& t, const Vec3& Rx0, const Vec2& x1) {
  const Vec3 l = t.cross(Rx0);  // line in the second image: l . (x1, 1) = 0
  const double n = std::hypot(l.x(), l.y());
  return n > 1e-12 ? std::fabs(l.dot(Vec3(x1.x(), x1.y(), 1.0))) / n : 1e9;
}

// Depths along the rays for x1 * z1 = R x0 * z0 + t (least squares on the two unknowns).
bool triangulate_depths(const Vec3& Rx0, const Vec3& x1h, const Vec3& t, double* z0, double* z1) {
  Eigen::Matrix<double, 3, 2> A;
  A.col(0) = Rx0;
  A.col(1) = -x1h;
  const Eigen::Matrix2d AtA = A.transpose() * A;
  if (std::fabs(AtA.determinant()) < 1e-12) return false;
  const Eigen::Vector2d z = AtA.ldlt().solve(-A.transpose() * t);
  *z0 = z[0];
  *z1 = z[1];
  return true;
}
}  // namespace

bool translation_from_known_rotation(const std::vector<Vec2>& x0, const std::vector<Vec2>& x1, const Mat3& R,
                                     double focal_px, const VisualBootstrapOptions& o, Vec3* t_out,
                                     std::vector<bool>* inliers) {
  const size_t n = x0.size();
  if (n < 8 || x1.size() != n) return false;
  std::vector<Vec3> a(n), Rx0(n);
  for (size_t i = 0; i < n; ++i) {
    Rx0[i] = R * Vec3(x0[i].x(), x0[i].y(), 1.0);
    a[i] = Rx0[i].cross(Vec3(x1[i].x(), x1[i].y(), 1.0));
  }
  const double th = o.ransac_threshold_px / focal_px;
  std::mt19937 rng(12345);  // fixed seed: blocking mode is deterministic
  std::uniform_int_distribution<size_t> pick(0, n - 1);
  Vec3 best_t = Vec3::Zero();
  size_t best_count = 0;
  for (int it = 0; it < o.ransac_iterations; ++it) {
    const size_t i = pick(rng), j = pick(rng);
    if (i == j) continue;
    Vec3 t = a[i].cross(a[j]);
    if (t.norm() < 1e-12) continue;
    t.normalize();
    size_t count = 0;
    for (size_t k = 0; k < n; ++k) count += epipolar_distance(t, Rx0[k], x1[k]) < th;
    if (count > best_count) {
      best_count = count;
      best_t = t;
    }
  }
  if (best_count < 8) return false;
  // Least squares over the inliers: t is the smallest right singular vector of their rows.
  inliers->assign(n, false);
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  for (size_t k = 0; k < n; ++k)
    if (epipolar_distance(best_t, Rx0[k], x1[k]) < th) {
      (*inliers)[k] = true;
      M += a[k] * a[k].transpose();
    }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(M);
  Vec3 t = es.eigenvectors().col(0).normalized();
  // Sign: most inliers in front of both cameras.
  int front = 0, back = 0;
  for (size_t k = 0; k < n; ++k) {
    if (!(*inliers)[k]) continue;
    double z0, z1;
    if (!triangulate_depths(Rx0[k], Vec3(x1[k].x(), x1[k].y(), 1.0), t, &z0, &z1)) continue;
    if (z0 > 0 && z1 > 0) ++front;
    if (z0 < 0 && z1 < 0) ++back;
  }
  if (back > front) t = -t;
  if (std::max(front, back) < 0.8 * best_count) return false;  // cheirality does not decide
  *t_out = t;
  return true;
}

void VisualBootstrap::start(const cv::Mat& image, Timestamp t_ns) {
  prev_ = to_u8(image);
  t0_ = t_ns;
  first_.clear();
  cv::goodFeaturesToTrack(prev_, first_, o_.max_corners, o_.corner_quality, o_.min_corner_distance_px);
  current_ = first_;
  started_ = static_cast<int>(first_.size()) >= o_.min_tracked;
}

VisualBootstrap::Result VisualBootstrap::add_frame(const cv::Mat& image, const Mat3& R) {
  Result res;
  if (!started_) return res;
  const cv::Mat img = to_u8(image);
  std::vector<cv::Point2f> next;
  std::vector<unsigned char> ok;
  std::vector<float> err;
  cv::calcOpticalFlowPyrLK(prev_, img, current_, next, ok, err, cv::Size(o_.lk_window_px, o_.lk_window_px),
                           o_.lk_levels);
  // Back-track check: a corner must come back to where it started (rejects drift on edges).
  std::vector<cv::Point2f> back;
  std::vector<unsigned char> ok_back;
  cv::calcOpticalFlowPyrLK(img, prev_, next, back, ok_back, err, cv::Size(o_.lk_window_px, o_.lk_window_px),
                           o_.lk_levels);
  std::vector<cv::Point2f> f, c;
  for (size_t i = 0; i < next.size(); ++i) {
    const bool inside = next[i].x >= 2 && next[i].y >= 2 && next[i].x < img.cols - 3 && next[i].y < img.rows - 3;
    const double fb = std::hypot(back[i].x - current_[i].x, back[i].y - current_[i].y);
    if (ok[i] && ok_back[i] && inside && fb < 0.5) {
      f.push_back(first_[i]);
      c.push_back(next[i]);
    }
  }
  first_ = f;
  current_ = c;
  prev_ = img;
  res.tracked = static_cast<int>(c.size());
  if (res.tracked < o_.min_tracked) {
    started_ = false;
    res.state = State::kIdle;
    res.message = fmt::format("only {} corners tracked", res.tracked);
    return res;
  }
  res.state = State::kTracking;
  std::vector<Vec2> x0(c.size()), x1(c.size());
  std::vector<double> flow(c.size());
  for (size_t i = 0; i < c.size(); ++i) {
    x0[i] = Vec2((f[i].x - K_.cx) / K_.fx, (f[i].y - K_.cy) / K_.fy);
    x1[i] = Vec2((c[i].x - K_.cx) / K_.fx, (c[i].y - K_.cy) / K_.fy);
    const Vec3 q = R * Vec3(x0[i].x(), x0[i].y(), 1.0);
    const Vec2 u(K_.fx * q.x() / q.z() + K_.cx, K_.fy * q.y() / q.z() + K_.cy);
    flow[i] = (u - Vec2(c[i].x, c[i].y)).norm();
  }
  std::nth_element(flow.begin(), flow.begin() + flow.size() / 2, flow.end());
  res.parallax_px = flow[flow.size() / 2];
  if (res.parallax_px < K_.fx * std::tan(o_.min_parallax_deg * M_PI / 180.0)) return res;
  Vec3 t;
  std::vector<bool> inl;
  if (!translation_from_known_rotation(x0, x1, R, K_.fx, o_, &t, &inl)) {
    res.message = "no consistent translation direction";
    return res;
  }
  for (size_t i = 0; i < inl.size(); ++i) {
    if (!inl[i]) continue;
    ++res.inliers;
    double z0, z1;
    if (triangulate_depths(R * Vec3(x0[i].x(), x0[i].y(), 1.0), Vec3(x1[i].x(), x1[i].y(), 1.0), t, &z0, &z1) &&
        z0 > 0 && z1 > 0)
      res.rho.push_back(1.0 / z0);
  }
  if (res.inliers < o_.min_inlier_fraction * res.tracked) {
    res.message = fmt::format("only {} of {} corners fit one translation", res.inliers, res.tracked);
    return res;
  }
  res.T_1_0 = SE3(R, t);
  res.state = State::kReady;
  res.message = fmt::format("{} of {} corners fit, parallax {:.1f} px", res.inliers, res.tracked, res.parallax_px);
  return res;
}

}  // namespace vti::init
