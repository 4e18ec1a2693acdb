#include "eval/calib/collect.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <set>

#include <fmt/format.h>

#include "core/common/error.hpp"
#include "core/common/progress.hpp"
#include "eval/calib/detect.hpp"

namespace vti::calib {

int CameraData::used_views() const {
  int n = 0;
  for (const auto& v : views) n += v.used;
  return n;
}

double homography_tilt_deg(const std::vector<Vec2>& centres, const io::CircleGridTarget& t, int width, int height) {
  std::vector<cv::Point2d> board, image;
  for (int i = 0; i < t.size(); ++i) {
    board.emplace_back(t.point(i).x(), t.point(i).y());
    image.emplace_back(centres[i].x(), centres[i].y());
  }
  const cv::Mat Hm = cv::findHomography(board, image, 0);
  if (Hm.empty()) return 0;
  Eigen::Matrix3d H;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) H(r, c) = Hm.at<double>(r, c);
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  K(0, 0) = K(1, 1) = 0.9 * width, K(0, 2) = 0.5 * (width - 1), K(1, 2) = 0.5 * (height - 1);
  const Eigen::Matrix3d M = K.inverse() * H;
  const Vec3 n = M.col(0).normalized().cross(M.col(1).normalized()).normalized();
  return std::acos(std::min(1.0, std::abs(n.z()))) * 180.0 / M_PI;
}

std::vector<CameraData> detect_views(const io::Dataset& ds, const std::vector<std::string>& cameras,
                                     const std::vector<Distortion>& models, const io::CircleGridTarget& target,
                                     const CalibOptions& o, Logger& log, bool quiet) {
  std::vector<CameraData> out;
  // Frame index = position of the stamp in the first camera's list.
  std::map<int64_t, int> frame_of;
  const auto& ref_frames = ds.frames(cameras.front());
  for (size_t i = 0; i < ref_frames.size(); ++i) frame_of[ref_frames[i].t_ns] = static_cast<int>(i);
  for (size_t ci = 0; ci < cameras.size(); ++ci) {
    const CameraCalibration& cal = ds.calibration().camera(cameras[ci]);
    CameraData cam;
    cam.label = cameras[ci];
    cam.modality = cal.modality;
    cam.model = models[ci];
    cam.estimate.width = cal.model.width, cam.estimate.height = cal.model.height;
    const auto& frames = ds.frames(cam.label);
    cam.frames = static_cast<int>(frames.size());
    std::vector<std::optional<View>> found(frames.size());
    std::vector<std::string> why(frames.size());
    ProgressBar bar("detect " + cam.label, frames.size(), quiet);
    std::mutex m;
    size_t done = 0;
    cv::parallel_for_(cv::Range(0, static_cast<int>(frames.size())), [&](const cv::Range& r) {
      for (int k = r.start; k < r.end; ++k) {
        const cv::Mat img = ds.read_frame(cam.label, k);
        const auto d = detect_grid(img, cam.modality, target, o, &why[k]);
        if (d) {
          View v;
          v.t_ns = frames[k].t_ns;
          v.measured = d->centres;
          v.obs = d->centres;
          v.tilt_deg = homography_tilt_deg(d->centres, target, img.cols, img.rows);
          found[k] = v;
        }
        std::lock_guard<std::mutex> lock(m);
        bar.update(++done);
      }
    });
    bar.finish();
    for (size_t k = 0; k < frames.size(); ++k) {
      if (!found[k]) {
        cam.rejected[why[k]]++;
        cam.failures.emplace_back(frames[k].t_ns, why[k]);
        continue;
      }
      const auto it = frame_of.find(found[k]->t_ns);
      if (it == frame_of.end()) {
        cam.rejected["stamp not in " + cameras.front()]++;
        continue;
      }
      found[k]->frame = it->second;
      cam.views.push_back(*found[k]);
    }
    log.info("calibrate {}: grid found in {} of {} frames", cam.label, cam.views.size(), cam.frames);
    out.push_back(std::move(cam));
  }
  return out;
}

void check_views(const std::vector<CameraData>& cams, const CalibOptions& o, const std::string& seq) {
  for (const auto& c : cams) {
    std::string reasons;
    for (const auto& [why, n] : c.rejected) reasons += fmt::format("{}{}: {}", reasons.empty() ? "" : ", ", why, n);
    require(static_cast<int>(c.views.size()) >= o.min_views,
            fmt::format("circle grid found in {} of {} frames, need at least {} views{}", c.views.size(),
                        c.frames, o.min_views, reasons.empty() ? "" : " (" + reasons + ")"),
            {seq, 0, c.label});
    double max_tilt = 0;
    for (const auto& v : c.views) max_tilt = std::max(max_tilt, v.tilt_deg);
    require(max_tilt > o.min_tilt_deg,
            fmt::format("all {} views are within {:.1f} deg of fronto-parallel, need one tilted by more than {:.0f} "
                        "deg (the focal length is not observable otherwise)",
                        c.views.size(), max_tilt, o.min_tilt_deg),
            {seq, 0, c.label});
  }
  std::set<int> ref_frames;
  for (const auto& v : cams.front().views) ref_frames.insert(v.frame);
  for (size_t i = 1; i < cams.size(); ++i) {
    int shared = 0;
    for (const auto& v : cams[i].views) shared += ref_frames.count(v.frame);
    require(shared >= o.min_shared_views,
            fmt::format("shares {} views with {}, need at least {} for its relative pose", shared,
                        cams.front().label, o.min_shared_views),
            {seq, 0, cams[i].label});
  }
}

}  // namespace vti::calib
