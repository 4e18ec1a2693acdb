#pragma once
// Monocular frontend: the immature points of the window's keyframes, traced along their
// epipolar lines in every tracked frame (DSO) until their depth interval is narrow enough to
// activate them as window points.
#include <array>
#include <utility>
#include <vector>

#include "core/estimator/camera_stream.hpp"
#include "core/estimator/options.hpp"
#include "core/estimator/stage_data.hpp"

namespace vti::estimator {

class ImmatureTracer {
 public:
  ImmatureTracer(const CameraStream& host_camera, const EstimatorOptions& options)
      : cam_(host_camera), o_(options) {}

  /// Follows a new reference: host states from the window, hosts that left dropped, the newest
  /// keyframe's immature points added. Returns true when the reference moved to a new frame
  /// (the IMU initialisation: depths rescaled), which invalidates earlier frame poses.
  bool update_hosts(const Reference& ref);
  /// Traces every live immature point in a frame tracked at T_w_b with relative affine (alpha, b).
  void trace(const Reference& ref, const PreparedFrame& frame, const SE3& T_w_b, double alpha, double b);
  /// Removes the points ready for activation and returns them as (host keyframe id, point).
  std::vector<std::pair<int, MapPoint>> collect_activated();
  size_t hosts() const { return hosts_.size(); }

 private:
  struct Host {
    int kf_id = -1;
    SE3 T_w_b;
    std::array<double, 2> affine0{0, 0};
    PreparedFramePtr frame;
    std::vector<frontend::ImmaturePoint> points;
  };
  const CameraStream& cam_;
  const EstimatorOptions& o_;
  std::vector<Host> hosts_;
  int epoch_ = 0;
};

}  // namespace vti::estimator
