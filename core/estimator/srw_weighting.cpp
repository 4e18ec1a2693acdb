#include "core/estimator/srw_weighting.hpp"

#include <algorithm>
#include <cmath>

#include "core/photometric/pattern.hpp"
#include "core/srw/srw.hpp"

namespace vti::estimator {

namespace {
float sample(const cv::Mat& m, double x, double y) {
  const int xi = std::clamp(static_cast<int>(std::lround(x)), 0, m.cols - 1);
  const int yi = std::clamp(static_cast<int>(std::lround(y)), 0, m.rows - 1);
  return m.at<float>(yi, xi);
}
}  // namespace

PatchWeighting make_patch_weighting(const CameraStream& cam, const cv::Mat& raw, const SrwWeightOptions& o) {
  PatchWeighting w;
  if (!o.enabled || raw.empty()) return w;
  const srw::SrwMap m = srw::compute_srw(raw, cam.bit_depth, o.map);
  w.enabled = true;
  // xi lives on the raw (distorted) grid; the points on the undistorted pinhole one.
  w.xi = cam.undistorter.apply(m.xi);
  w.hnr = cam.modality == Modality::kThermal || o.rgb_hnr ? m.hnr : 1.0;
  return w;
}

void PatchWeighting::normalise(const std::vector<const photometric::HostPatch*>& patches) {
  if (!enabled || patches.empty()) return;
  std::vector<float> v;
  v.reserve(patches.size());
  for (const auto* p : patches) v.push_back(sample(xi, p->uv.x(), p->uv.y()));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  xi_median = v[v.size() / 2];
}

double PatchWeighting::weight(const Vec2& uv, int k, double max_point_weight) const {
  if (!enabled) return 1.0;
  // No normaliser (no textured point): the frame weight alone.
  if (!(xi_median > 0)) return hnr;
  const double x = uv.x() + photometric::kPattern[k][0], y = uv.y() + photometric::kPattern[k][1];
  return hnr * std::clamp(sample(xi, x, y) / xi_median, 0.0, max_point_weight);
}

void PatchWeighting::apply(photometric::HostPatch* patch, double max_point_weight) const {
  if (!enabled) return;
  for (int k = 0; k < photometric::kPatternSize; ++k)
    patch->sqrt_weight[k] *= std::sqrt(weight(patch->uv, k, max_point_weight));
}

}  // namespace vti::estimator
