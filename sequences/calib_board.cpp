#include "sequences/calib_board.hpp"

#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <cmath>

#include "sequences/render.hpp"

namespace vti::sequences {

double nearest_circle_distance(const io::CircleGridTarget& t, double x, double y) {
  const double s = t.spacing_m;
  const int r0 = static_cast<int>(std::lround(y / s));
  double best = 1e9;
  for (int r = std::max(0, r0 - 1); r <= std::min(t.rows - 1, r0 + 1); ++r) {
    const int offset = t.asymmetric ? r % 2 : 0;
    const double pitch = t.asymmetric ? 2.0 : 1.0;
    const int c = std::clamp(static_cast<int>(std::lround((x / s - offset) / pitch)), 0, t.cols - 1);
    const double dx = x - (pitch * c + offset) * s, dy = y - r * s;
    best = std::min(best, std::hypot(dx, dy));
  }
  return best;
}

BoardRenderer::BoardRenderer(const CameraCalibration& cam, int samples)
    : cam_(cam), samples_(std::max(1, samples)), w_(cam.model.width), h_(cam.model.height) {
  rays_.resize(static_cast<size_t>(w_) * h_);
  for (int v = 0; v < h_; ++v)
    for (int u = 0; u < w_; ++u) {
      Vec3 ray(0, 0, 1);
      cam_.model.unproject(Vec2(u, v), &ray);
      rays_[static_cast<size_t>(v) * w_ + u] = ray.head<2>();
    }
}

Vec2 BoardRenderer::ray_at(double u, double v) const {
  const int i = std::clamp(static_cast<int>(std::floor(u)), 0, w_ - 2);
  const int j = std::clamp(static_cast<int>(std::floor(v)), 0, h_ - 2);
  const double fu = u - i, fv = v - j;  // outside [0, 1] at the border: linear extrapolation
  const Vec2* r = &rays_[static_cast<size_t>(j) * w_ + i];
  return (1 - fv) * ((1 - fu) * r[0] + fu * r[1]) + fv * ((1 - fu) * r[w_] + fu * r[w_ + 1]);
}

cv::Mat BoardRenderer::render(const io::CircleGridTarget& t, const BoardAppearance& look, const SE3& T_c_board) const {
  const bool thermal = cam_.modality == Modality::kThermal;
  cv::Mat out(h_, w_, thermal ? CV_32F : CV_32FC3);
  const Mat3 R = T_c_board.rotation();
  const Vec3 n = R.col(2), o = T_c_board.translation();
  const Mat3 Rt = R.transpose();
  const double radius = 0.5 * t.diameter_m;
  const double x_lo = -look.margin_m, x_hi = t.width() + look.margin_m;
  const double y_lo = -look.margin_m, y_hi = t.height() + look.margin_m;
  const Radiometry radiometry;
  const double s_board = radiometry.signal(look.board_k), s_wall = radiometry.signal(look.wall_k);
  const int n_s = samples_;
  const double inv = 1.0 / (n_s * n_s);
  cv::parallel_for_(cv::Range(0, h_), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v)
      for (int u = 0; u < w_; ++u) {
        Vec3 rgb = Vec3::Zero();
        double signal = 0;
        for (int a = 0; a < n_s; ++a)
          for (int b = 0; b < n_s; ++b) {
            const Vec2 r2 = ray_at(u + (b + 0.5) / n_s - 0.5, v + (a + 0.5) / n_s - 0.5);
            const Vec3 ray(r2.x(), r2.y(), 1.0);
            const double denom = n.dot(ray);
            bool on_board = false;
            Vec3 pb(0, 0, 0);
            if (std::abs(denom) > 1e-9) {
              const double s = n.dot(o) / denom;
              if (s > 0) {
                pb = Rt * (s * ray - o);
                on_board = pb.x() >= x_lo && pb.x() <= x_hi && pb.y() >= y_lo && pb.y() <= y_hi;
              }
            }
            if (!on_board) {
              // A plain wall with a gentle left-right fall-off of light and temperature.
              const double g = 1.0 + 0.15 * std::clamp(r2.x(), -1.0, 1.0);
              if (thermal) signal += s_wall + 0.3 * (g - 1.0) * radiometry.slope(look.wall_k);
              else rgb += look.illumination * g * look.wall_rgb;
              continue;
            }
            const double d = nearest_circle_distance(t, pb.x(), pb.y());
            if (thermal) {
              const double share = 0.5 * std::erfc((d - radius) / (std::sqrt(2.0) * look.heat_spread_m));
              signal += share > 1e-6 ? radiometry.signal(look.board_k + share * (look.circle_k - look.board_k)) : s_board;
            } else {
              rgb += look.illumination * (d < radius ? look.circle_rgb : look.print_rgb);
            }
          }
        if (thermal) {
          out.at<float>(v, u) = static_cast<float>(signal * inv);
        } else {
          // Linear RGB in the renderer's channel order (R, G, B), as RgbSensor::capture expects.
          out.at<cv::Vec3f>(v, u) = cv::Vec3f(static_cast<float>(rgb.x() * inv), static_cast<float>(rgb.y() * inv),
                                              static_cast<float>(rgb.z() * inv));
        }
      }
  });
  return out;
}

}  // namespace vti::sequences
