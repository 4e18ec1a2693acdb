#pragma once
// Traced points (mono, cross-spectral): the immature points one camera of the window's keyframes
// hosts, traced along their epipolar lines in the same camera of every tracked frame (DSO) until
// their depth interval is narrow enough to activate them as window points. One per hosting camera.
#include <array>
#include <utility>
#include <vector>

#include "core/estimator/camera_stream.hpp"
#include "core/estimator/options.hpp"
#include "core/estimator/stage_data.hpp"

namespace vti::estimator {

class ImmatureTracer {
 public:
  /// `cam_index`: the camera's index in the rig (frames' and keyframes' camera order).
  ImmatureTracer(const CameraStream& camera, size_t cam_index, const EstimatorOptions& options)
      : cam_(camera), c_(cam_index), o_(options) {}

  /// Follows a new reference: host states from the window, hosts that left dropped, the newest
  /// keyframe's immature points added. Returns true when the reference moved to a new frame
  /// (the IMU initialisation: depths rescaled), which invalidates earlier frame poses.
  bool update_hosts(const Reference& ref);
  /// Traces every live immature point in a frame at T_w_b whose absolute affine brightness in
  /// this camera is `ab_frame`. Nothing when the frame has no live image in this camera.
  void trace(const PreparedFrame& frame, const SE3& T_w_b, const std::array<double, 2>& ab_frame);
  /// Removes the points ready for activation and returns them as (host keyframe id, point).
  std::vector<std::pair<int, MapPoint>> collect_activated();
  /// Narrows the host keyframes' immature points with the matcher's seeds (camera 0 only): the
  /// live point nearest the seed's pixel within `radius_px` gets the intersection of both
  /// intervals (kept as it is when they are disjoint); without one, a new point starts there.
  void apply_seeds(const std::vector<DepthSeed>& seeds, double radius_px = 1.5);
  /// The tracer's share of the seed counters (narrowed, created, disagreeing, host_gone).
  const SeedCounters& seed_counters() const { return seed_counters_; }
  size_t hosts() const { return hosts_.size(); }
  /// The immature points keyframe kf_id hosts in this camera (null: not a host).
  const std::vector<frontend::ImmaturePoint>* points_of(int kf_id) const;
  size_t camera_index() const { return c_; }

 private:
  struct Host {
    int kf_id = -1;
    SE3 T_w_b;
    std::array<double, 2> affine{0, 0};  ///< this camera's
    PreparedFramePtr frame;
    std::vector<frontend::ImmaturePoint> points;
  };
  const CameraStream& cam_;
  size_t c_;
  const EstimatorOptions& o_;
  std::vector<Host> hosts_;
  int epoch_ = 0;
  SeedCounters seed_counters_;
};

}  // namespace vti::estimator
