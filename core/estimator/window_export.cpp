// The sliding window's map export: live points as io::MapPointRecord (docs/map.md).
#include <cmath>
#include <limits>

#include <opencv2/core.hpp>

#include "core/estimator/window.hpp"

namespace vti::estimator {

namespace {
// "cam2" -> 2; labels are fixed by the rig table (ARCHITECTURE.md).
int camera_number(const std::string& label) {
  return label.size() > 3 && label.compare(0, 3, "cam") == 0 ? std::atoi(label.c_str() + 3) : 0;
}

// The raw image's value at the nearest pixel (colour stays colour; grey is repeated).
void sample_raw(const cv::Mat& raw, const Vec2& uv, io::MapPointRecord* r) {
  if (raw.empty()) return;
  const int x = static_cast<int>(std::lround(uv.x())), y = static_cast<int>(std::lround(uv.y()));
  if (x < 0 || y < 0 || x >= raw.cols || y >= raw.rows) return;
  if (raw.type() == CV_16UC1) {
    r->counts = raw.at<uint16_t>(y, x);
  } else if (raw.type() == CV_8UC3) {
    const cv::Vec3b bgr = raw.at<cv::Vec3b>(y, x);
    r->rgb = {bgr[2], bgr[1], bgr[0]};
  } else if (raw.type() == CV_8UC1) {
    const uint8_t g = raw.at<uint8_t>(y, x);
    r->rgb = {g, g, g};
  }
}
}  // namespace

void SlidingWindow::export_points(const Keyframe& kf, const backend::MarginalizationInfo* info) {
  for (const MapPoint& p : kf.points) {
    if (p.dropped || !(p.rho > 0) || !std::isfinite(p.rho)) continue;
    const CameraStream& cam = rig_.cams[p.cam];
    const Vec3 ray((p.patch.uv.x() - cam.K.cx) / cam.K.fx, (p.patch.uv.y() - cam.K.cy) / cam.K.fy, 1.0);
    io::MapPointRecord r;
    r.p_w = kf.T_w_b() * (cam.T_b_c * (ray / p.rho));
    r.t_ns = kf.t_ns;
    r.keyframe = kf.id;
    r.camera = camera_number(cam.label);
    r.modality = cam.modality;
    r.uv = p.patch.uv;
    r.uv_raw = cam.undistorter.distorted_pixel(p.patch.uv);
    if (static_cast<size_t>(p.cam) < kf.frame->cams.size()) sample_raw(kf.frame->cams[p.cam].source, r.uv_raw, &r);
    r.inv_depth = p.rho;
    const double h = info ? info->point_information(&p.rho) : 0.0;
    r.inv_depth_var = h > 0 ? 1.0 / h : std::numeric_limits<double>::quiet_NaN();
    r.stereo = p.from_stereo;
    exported_.push_back(r);
  }
}

void SlidingWindow::export_remaining() {
  if (kfs_.empty()) return;
  backend::SchurLmProblem problem;
  std::vector<std::unique_ptr<ceres::CostFunction>> costs;
  std::vector<Residual> residuals;
  build(&problem, &costs, &residuals, -1);
  std::vector<double*> points;
  for (auto& kf : kfs_)
    for (auto& p : kf->points)
      if (problem.has_block(&p.rho)) points.push_back(&p.rho);
  // Linearises at the final state and eliminates the points one by one: each one's H_rho_rho.
  backend::MarginalizationInfo info(o_.window.marginalization);
  info.add_from_problem(problem, points);
  info.marginalize(points);
  for (const auto& kf : kfs_) export_points(*kf, &info);
}

}  // namespace vti::estimator
