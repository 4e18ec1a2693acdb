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

/// Per-camera affine brightness (a, b) of one frame (Keyframe::affine).
using Affines = std::array<std::array<double, 2>, 2>;

enum class Mode { kBlocking, kRealtime };

/// How the estimator started: metric depth at once (from a stereo pair, or from cross-spectral
/// priors), or the monocular path (visual bootstrap, then the IMU initialisation).
enum class StartKind { kNone, kStereo, kPriors, kMonocular };
inline const char* to_string(StartKind k) {
  switch (k) {
    case StartKind::kNone: return "none";
    case StartKind::kStereo: return "stereo";
    case StartKind::kPriors: return "priors";
    case StartKind::kMonocular: return "monocular";
  }
  return "?";
}

struct FrameEstimate {
  Timestamp t_ns = 0;
  bool valid = false;      ///< false: no pose (not initialised, or lost)
  SE3 T_w_b;
  bool keyframe = false;
  bool tracked = false;    ///< from image alignment (false: IMU coasting)
  double rmse = 0;
};

/// A matcher seed on its way to the tracer: a consistent RGB-TIR match whose depth is too
/// imprecise for a prior (far, small disparity) still bounds the inverse depth of the RGB pixel.
struct DepthSeed {
  int kf_id = -1;
  Vec2 uv = Vec2::Zero();  ///< host pixel, undistorted (pinhole) level 0 of camera 0
  double rho_min = 0, rho_max = 0;  ///< metric inverse-depth interval [1/m]
};

/// What became of the seeds (status.json "priors"."seeds"): received and sent are the backend's,
/// the rest the tracer's.
struct SeedCounters {
  int received = 0;     ///< seeds in the collected results
  int unusable = 0;     ///< inconsistent matches (epipolar, depth sign, reprojection), pixel outside, late, not metric
  int sent = 0;         ///< handed to the tracer
  int narrowed = 0;     ///< an immature point's interval intersected with the seed's
  int created = 0;      ///< a new immature point at the seed's pixel, with the seed's interval
  int disagreeing = 0;  ///< disjoint from the point's interval: the point keeps its own
  int host_gone = 0;    ///< the host keyframe was no longer traced

  /// Adds another stage's counts (each stage fills only its own fields).
  SeedCounters& operator+=(const SeedCounters& o) {
    received += o.received;
    unusable += o.unusable;
    sent += o.sent;
    narrowed += o.narrowed;
    created += o.created;
    disagreeing += o.disagreeing;
    host_gone += o.host_gone;
    return *this;
  }
};

/// What became of the priors (status.json "priors").
struct PriorCounters {
  int pairs_submitted = 0;     ///< keyframe pairs sent to the matcher
  int pairs_skipped = 0;       ///< keyframes without a live TIR image (NUC, freeze): not sent
  int results = 0;             ///< match results collected
  int results_late = 0;        ///< results for keyframes already marginalised (dropped)
  int queue_dropped = 0;       ///< requests the matcher's queue evicted
  int priors_received = 0;     ///< priors in the collected results
  int injected = 0;            ///< new RGB points created with their prior
  int attached = 0;            ///< priors given to an existing point at the matched pixel
  int dropped_marginalised = 0;  ///< priors of late results
  int dropped_not_metric = 0;    ///< priors that arrived before the window was metric
  int rejected_outside = 0;      ///< matched pixel outside the usable image
  int rejected_disagreeing = 0;  ///< disagreed with an existing point's photometric depth
  int rejected_after_solve = 0;  ///< removed after a solve put the point's depth far from the prior
  int start_priors = 0;          ///< points of the metric start's first keyframe (start "priors")
  SeedCounters seeds;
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
  /// Cross-spectral: frames tracked on RGB + IMU alone because the TIR image was missing (NUC)
  /// or frozen.
  int nuc_fallback_frames = 0;
  int frames_aligned_with_tir = 0;  ///< cross-spectral: frames whose alignment used the TIR camera too
  PriorCounters priors;
  /// Scale-aware marginalisation: keyframes marginalised out of order to keep prior hosts.
  int marginalised_out_of_order = 0;
  StartKind start = StartKind::kNone;
  std::string message;
};

/// Backend -> frontend: the newest keyframe's state and depth map, published after every job.
struct Reference {
  int kf_id = -1;
  Timestamp t_ns = 0;
  SE3 T_w_b;
  Vec3 v_w = Vec3::Zero(), bg = Vec3::Zero(), ba = Vec3::Zero();
  Affines affine{};  ///< per camera (a, b)
  std::shared_ptr<frontend::TrackingReference> tracking;
  /// Cross-spectral: the TIR camera's depth map, aligned with the host's (null: RGB alone).
  std::shared_ptr<frontend::TrackingReference> tracking_partner;
  PreparedFramePtr frame;
  // Traced points (mono, cross-spectral): the window's keyframe states (hosts of immature points)
  // and the newest keyframe's new immature points per camera (null: none); `epoch` counts frame
  // changes (1 = metric after the IMU initialisation, inverse depths divided by `epoch_scale`).
  struct Host {
    int kf_id;
    SE3 T_w_b;
    Affines affine;
  };
  std::vector<Host> hosts;
  std::vector<std::shared_ptr<const std::vector<frontend::ImmaturePoint>>> new_immature;
  std::vector<DepthSeed> seeds;  ///< cross-spectral: the matcher's seeds collected since the last reference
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
  bool partner_tracked = false;  ///< cross-spectral: the TIR camera was aligned too ...
  double alpha1 = 0, b1 = 0;     ///< ... with this affine relative to the reference keyframe
  int ref_kf_id = -1;
  /// The metric start's first keyframe (stereo, or cross-spectral priors): rejected with too few
  /// points.
  bool bootstrap = false;
  Vec3 v_w = Vec3::Zero(), bg = Vec3::Zero();
  // Mono:
  bool has_points = false;             ///< `points` are this keyframe's (bootstrap keyframe)
  std::vector<MapPoint> points;
  std::vector<std::pair<int, MapPoint>> activated;  ///< (host keyframe id, point) from tracing, any camera
  int epoch = 0;                       ///< frame of T_w_b (see Reference::epoch)
};

/// The backend's verdict on the metric start's first keyframe.
enum class BootstrapResult { kNone, kAccepted, kRejected };

}  // namespace vti::estimator
