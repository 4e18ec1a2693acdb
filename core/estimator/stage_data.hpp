#pragma once
// The plain data that crosses between the estimator's stages (ARCHITECTURE.md, "Estimator data
// flow"): keyframe jobs from the frontend to the backend, the reference the backend publishes
// for tracking, and what the facade reports per frame and per run.
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/estimator/frame.hpp"
#include "core/estimator/keyframe.hpp"
#include "core/frontend/coarse_tracker.hpp"
#include "core/frontend/immature_point.hpp"

namespace vti::estimator {

enum class Mode { kBlocking, kRealtime };

struct FrameEstimate {
  Timestamp t_ns = 0;
  bool valid = false;      ///< false: no pose (not initialised, or lost)
  SE3 T_w_b;
  bool keyframe = false;
  bool tracked = false;    ///< from image alignment (false: IMU coasting)
  double rmse = 0;
};

struct EstimatorStatus {
  bool initialised = false;
  std::optional<double> init_time_s;   ///< since the first frame
  bool tracking_lost = false;
  std::optional<double> lost_time_s;   ///< since the first frame
  bool init_failed = false;
  int frames = 0, keyframes = 0, tracking_failures = 0, coasted_frames = 0, frozen_frames = 0;
  /// Real-time mode: frames tracked while the window thread had a keyframe job (queued or
  /// running), i.e. the evidence that tracking does not wait for the backend.
  int frames_tracked_while_window_busy = 0;
  std::string message;
};

/// Backend -> frontend: the newest keyframe's state and depth map, published after every job.
struct Reference {
  int kf_id = -1;
  Timestamp t_ns = 0;
  SE3 T_w_b;
  Vec3 v_w = Vec3::Zero(), bg = Vec3::Zero(), ba = Vec3::Zero();
  std::array<double, 2> affine0{0, 0};
  std::shared_ptr<frontend::TrackingReference> tracking;
  PreparedFramePtr frame;
  // Mono: the window's keyframe states (hosts of immature points) and the newest keyframe's
  // new immature points; `epoch` counts frame changes (1 = metric after the IMU initialisation,
  // inverse depths divided by `epoch_scale`).
  struct Host {
    int kf_id;
    SE3 T_w_b;
    std::array<double, 2> affine0;
  };
  std::vector<Host> hosts;
  std::shared_ptr<const std::vector<frontend::ImmaturePoint>> new_immature;
  bool metric = true;  ///< states are metric and gravity-aligned (stereo: always)
  int epoch = 0;
  double epoch_scale = 1.0;
};
using ReferencePtr = std::shared_ptr<const Reference>;

/// Frontend -> backend: a frame to insert as a keyframe, with its tracked state.
struct KeyframeJob {
  PendingFramePtr frame;  ///< secondary pyramids built by the backend
  SE3 T_w_b;
  double alpha = 0, b = 0;  ///< tracked affine relative to the reference keyframe
  int ref_kf_id = -1;
  bool bootstrap = false;   ///< the stereo start's first keyframe: rejected with too few stereo points
  Vec3 v_w = Vec3::Zero(), bg = Vec3::Zero();
  // Mono:
  bool has_points = false;             ///< `points` are this keyframe's (bootstrap keyframe)
  std::vector<MapPoint> points;
  std::vector<std::pair<int, MapPoint>> activated;  ///< (host keyframe id, point) from tracing
  int epoch = 0;                       ///< frame of T_w_b (see Reference::epoch)
};

/// The backend's verdict on the stereo start's first keyframe.
enum class BootstrapResult { kNone, kAccepted, kRejected };

}  // namespace vti::estimator
