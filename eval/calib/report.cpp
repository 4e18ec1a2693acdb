#include "eval/calib/report.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>

#include "core/io/image_io.hpp"
#include "eval/calib/detect.hpp"

namespace vti::calib {

namespace {

// Undistorted pixel (same fx fy cx cy, no distortion) of a raw pixel.
Vec2 undistort_px(const CameraModel& m, const Vec2& uv) {
  Vec2 xn;
  if (!m.undistort(Vec2((uv.x() - m.cx) / m.fx, (uv.y() - m.cy) / m.fy), &xn)) xn = Vec2(1e6, 1e6);
  return Vec2(m.fx * xn.x() + m.cx, m.fy * xn.y() + m.cy);
}

// Line a u + b v + c = 0 in the TIR camera's undistorted pixels for an RGB undistorted pixel.
Vec3 epipolar_line(const CameraModel& mr, const SE3& T_r_ref, const CameraModel& mt, const SE3& T_t_ref, const Vec2& ur) {
  const SE3 T_t_r = T_t_ref * T_r_ref.inverse();
  const Vec3 t = T_t_r.translation();
  Mat3 tx;
  tx << 0, -t.z(), t.y(), t.z(), 0, -t.x(), -t.y(), t.x(), 0;
  const Mat3 E = tx * T_t_r.rotation();
  const Vec3 xr((ur.x() - mr.cx) / mr.fx, (ur.y() - mr.cy) / mr.fy, 1.0);
  const Vec3 l = E * xr;  // in normalised TIR coordinates
  const Mat3 Kt = mt.K();
  return Kt.inverse().transpose() * l;
}

double line_distance(const Vec3& l, const Vec2& p) { return std::abs(l.x() * p.x() + l.y() * p.y() + l.z()) / l.head<2>().norm(); }

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const size_t k = static_cast<size_t>(q * (v.size() - 1));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

const CameraData* find_cam(const std::vector<CameraData>& cams, const std::string& label) {
  for (const auto& c : cams)
    if (c.label == label) return &c;
  return nullptr;
}

const View* find_view(const CameraData& c, int frame) {
  for (const auto& v : c.views)
    if (v.frame == frame && v.used) return &v;
  return nullptr;
}

cv::Mat undistort_image(const cv::Mat& img, const CameraModel& m) {
  cv::Mat mx(img.rows, img.cols, CV_32F), my(img.rows, img.cols, CV_32F);
  for (int v = 0; v < img.rows; ++v)
    for (int u = 0; u < img.cols; ++u) {
      const Vec2 xd = m.distort(Vec2((u - m.cx) / m.fx, (v - m.cy) / m.fy));
      mx.at<float>(v, u) = static_cast<float>(m.fx * xd.x() + m.cx);
      my.at<float>(v, u) = static_cast<float>(m.fy * xd.y() + m.cy);
    }
  cv::Mat out;
  cv::remap(img, out, mx, my, cv::INTER_LINEAR);
  return out;
}

}  // namespace

RigGeometry estimated_geometry(const std::vector<CameraData>& cams) {
  RigGeometry g;
  for (const auto& c : cams) g[c.label] = {c.estimate, c.T_c_ref};
  return g;
}

RigGeometry calibration_geometry(const Calibration& calib, const std::vector<std::string>& labels) {
  RigGeometry g;
  const SE3 T_b_ref = calib.camera(labels.front()).T_b_c;
  for (const auto& l : labels) g[l] = {calib.camera(l).model, calib.camera(l).T_b_c.inverse() * T_b_ref};
  return g;
}

nlohmann::json epipolar_errors(const std::vector<CameraData>& cams, const RigGeometry& rig) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& r : cams)
    for (const auto& t : cams) {
      if (r.modality != Modality::kRgb || t.modality != Modality::kThermal) continue;
      const auto& [mr, Tr] = rig.at(r.label);
      const auto& [mt, Tt] = rig.at(t.label);
      std::vector<double> d;
      for (const auto& vr : r.views) {
        const View* vt = vr.used ? find_view(t, vr.frame) : nullptr;
        if (!vt) continue;
        for (size_t i = 0; i < vr.obs.size(); ++i) {
          const Vec3 l = epipolar_line(mr, Tr, mt, Tt, undistort_px(mr, vr.obs[i]));
          d.push_back(line_distance(l, undistort_px(mt, vt->obs[i])));
        }
      }
      double ss = 0, sum = 0;
      for (double x : d) ss += x * x, sum += x;
      out[r.label + "-" + t.label] = {{"points", d.size()},
                                      {"mean_px", d.empty() ? 0.0 : sum / d.size()},
                                      {"median_px", quantile(d, 0.5)},
                                      {"p90_px", quantile(d, 0.9)},
                                      {"rms_px", d.empty() ? 0.0 : std::sqrt(ss / d.size())}};
    }
  return out;
}

int64_t write_epipolar_figure(const std::string& png, const io::Dataset& ds, const std::vector<CameraData>& cams,
                              const RigGeometry& rig, const std::string& rgb, const std::string& tir) {
  const CameraData* r = find_cam(cams, rgb);
  const CameraData* t = find_cam(cams, tir);
  if (!r || !t) return -1;
  // The shared view with the median board distance: a typical pair, not the easiest.
  std::vector<std::pair<double, const View*>> shared;
  for (const auto& v : r->views)
    if (v.used && find_view(*t, v.frame)) shared.emplace_back(v.T_c_board.translation().norm(), &v);
  if (shared.empty()) return -1;
  std::sort(shared.begin(), shared.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  const View& vr = *shared[shared.size() / 2].second;
  const View& vt = *find_view(*t, vr.frame);
  const auto& [mr, Tr] = rig.at(rgb);
  const auto& [mt, Tt] = rig.at(tir);
  size_t ir = 0, it = 0;
  for (size_t k = 0; k < ds.frames(rgb).size(); ++k) if (ds.frames(rgb)[k].t_ns == vr.t_ns) ir = k;
  for (size_t k = 0; k < ds.frames(tir).size(); ++k) if (ds.frames(tir)[k].t_ns == vt.t_ns) it = k;
  cv::Mat left = undistort_image(ds.read_frame(rgb, ir), mr);
  if (left.channels() == 1) cv::cvtColor(left, left, cv::COLOR_GRAY2BGR);
  cv::Mat right;
  cv::cvtColor(undistort_image(detector_image(ds.read_frame(tir, it), Modality::kThermal), mt), right, cv::COLOR_GRAY2BGR);
  cv::bitwise_not(right, right);  // back to warm = bright
  const int cols = static_cast<int>(vr.obs.size());
  for (int i = 0; i < cols; ++i) {
    cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(static_cast<int>(170.0 * i / cols), 255, 255)), bgr;
    cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
    const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
    const cv::Scalar colour(c[0], c[1], c[2]);
    const Vec2 ur = undistort_px(mr, vr.obs[i]);
    cv::circle(left, cv::Point2d(ur.x(), ur.y()), 3, colour, 1, cv::LINE_AA);
    const Vec3 l = epipolar_line(mr, Tr, mt, Tt, ur);
    if (std::abs(l.y()) > 1e-12) {
      const double u0 = 0, u1 = right.cols - 1;
      cv::line(right, cv::Point2d(u0, -(l.z() + l.x() * u0) / l.y()), cv::Point2d(u1, -(l.z() + l.x() * u1) / l.y()),
               colour, 1, cv::LINE_AA);
    }
    const Vec2 ut = undistort_px(mt, vt.obs[i]);
    cv::circle(right, cv::Point2d(ut.x(), ut.y()), 3, colour, 1, cv::LINE_AA);
  }
  if (right.rows != left.rows) cv::resize(right, right, cv::Size(right.cols * left.rows / right.rows, left.rows));
  cv::Mat fig;
  cv::hconcat(left, right, fig);
  cv::putText(fig, fmt::format("{} (grid points) -> {} (epipolar lines), t = {} ns", rgb, tir, vr.t_ns), {8, 18},
              cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 255, 255), 1, cv::LINE_AA);
  io::write_png(png, fig, 3);
  return vr.t_ns;
}

Calibration output_calibration(const Calibration& input, const std::vector<CameraData>& cams) {
  Calibration out = input;
  const SE3 T_b_ref = input.camera(cams.front().label).T_b_c;
  for (auto& c : out.cameras)
    for (const auto& e : cams)
      if (e.label == c.label) {
        c.model = e.estimate;
        c.T_b_c = T_b_ref * e.T_c_ref.inverse();
      }
  return out;
}

nlohmann::json check_calibration(const Calibration& est, const std::map<std::string, double>& rms,
                                 const Calibration& truth, const std::vector<std::string>& labels, bool* passed) {
  nlohmann::json items = nlohmann::json::array();
  *passed = true;
  auto item = [&](const std::string& name, double value, double limit, const std::string& unit) {
    const bool ok = std::isfinite(value) && value <= limit;
    *passed &= ok;
    items.push_back({{"item", name}, {"value", value}, {"limit", limit}, {"unit", unit}, {"pass", ok}});
  };
  const std::string& ref = labels.front();
  const SE3 T_ref_b_est = est.camera(ref).T_b_c.inverse(), T_ref_b_true = truth.camera(ref).T_b_c.inverse();
  for (const auto& l : labels) {
    const CameraModel& me = est.camera(l).model;
    const CameraModel& mt = truth.camera(l).model;
    item(l + " fx", 100.0 * std::abs(me.fx / mt.fx - 1.0), 0.2, "%");
    item(l + " fy", 100.0 * std::abs(me.fy / mt.fy - 1.0), 0.2, "%");
    item(l + " principal point", std::hypot(me.cx - mt.cx, me.cy - mt.cy), 1.0, "px");
    if (rms.count(l))
      item(l + " reprojection RMS", rms.at(l), est.camera(l).modality == Modality::kThermal ? 0.5 : 0.3, "px");
    if (l == ref) continue;
    const SE3 Te = T_ref_b_est * est.camera(l).T_b_c, Tt = T_ref_b_true * truth.camera(l).T_b_c;  // T_ref_c
    item(ref + "-" + l + " baseline", 1000.0 * std::abs(Te.translation().norm() - Tt.translation().norm()), 2.0, "mm");
    // The full translation error is reported beside the baseline but is not one of the criteria.
    items.push_back({{"item", ref + "-" + l + " translation (info)"},
                     {"value", 1000.0 * (Te.translation() - Tt.translation()).norm()},
                     {"unit", "mm"}});
    const Eigen::AngleAxisd dR(Te.so3() * Tt.so3().inverse());
    item(ref + "-" + l + " rotation", std::abs(dR.angle()) * 180.0 / M_PI, 0.05, "deg");
  }
  return items;
}

}  // namespace vti::calib
