#pragma once
// The Estimator facade: fed IMU samples and frame sets in time order, it returns a pose for
// every frame it can (body frame, camera stamp).
//
// Threads: the caller's thread preprocesses and tracks (the "frontend"); keyframes go to the
// window (the "backend"). In kBlocking mode the window runs in the caller's thread right after
// the keyframe decision, so the output is deterministic. In kRealtime mode it runs on its own
// thread behind a queue of plain keyframe jobs; tracking never waits for it and uses the latest
// reference it published.
#include <atomic>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "core/common/latency_stats.hpp"
#include "core/common/log.hpp"
#include "core/estimator/health.hpp"
#include "core/estimator/options.hpp"
#include "core/estimator/rig.hpp"
#include "core/estimator/window.hpp"
#include "core/frontend/immature_point.hpp"
#include "core/init/visual_bootstrap.hpp"
#include "core/init/init_state_machine.hpp"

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

class Estimator {
 public:
  Estimator(const Calibration& calib, const EstimatorOptions& options, Mode mode, Logger* log,
            LatencyRegistry* latency);
  ~Estimator();
  Estimator(const Estimator&) = delete;
  Estimator& operator=(const Estimator&) = delete;

  /// IMU samples in time order, at least up to each frame's stamp before that frame is added.
  void add_imu(const ImuSample& s);
  FrameEstimate add_frame(const FrameSet& frames);
  /// Waits for the backend, then returns every keyframe pose (marginalised ones included).
  std::vector<StampedPose> finish();
  EstimatorStatus status() const;
  const Rig& rig() const { return rig_; }

 private:
  /// What the window publishes for tracking: the newest keyframe's state and depth map.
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
  struct KeyframeJob {
    PendingFramePtr frame;  ///< secondary pyramids built by process_job
    SE3 T_w_b;
    double alpha = 0, b = 0;  ///< tracked affine relative to the reference keyframe
    int ref_kf_id = -1;
    bool bootstrap = false;
    Vec3 v_w = Vec3::Zero(), bg = Vec3::Zero();
    // Mono:
    bool has_points = false;             ///< `points` are this keyframe's (bootstrap keyframe)
    std::vector<MapPoint> points;
    std::vector<std::pair<int, MapPoint>> activated;  ///< (host keyframe id, point) from tracing
    int epoch = 0;                       ///< frame of T_w_b (see Reference::epoch)
  };
  /// Mono frontend: one keyframe's immature points, traced in every tracked frame.
  struct ImmatureHost {
    int kf_id = -1;
    SE3 T_w_b;
    std::array<double, 2> affine0{0, 0};
    PreparedFramePtr frame;
    std::vector<frontend::ImmaturePoint> points;
  };

  PendingFramePtr preprocess(const FrameSet& fs);
  /// Intensity, undistortion and pyramid of camera c's raw image.
  photometric::ImagePyramid build_pyramid(size_t c, const cv::Mat& raw) const;
  /// Builds the pyramids preprocess left to the keyframe stage.
  void build_pending_pyramids(PreparedFrame& frame) const;
  void process_job(const KeyframeJob& job);          // backend
  /// Makes the window's newest keyframe the tracking reference.
  void publish_reference(std::shared_ptr<std::vector<frontend::ImmaturePoint>> new_immature);  // backend
  void backend_loop();
  void submit(KeyframeJob job);
  std::shared_ptr<const Reference> reference() const;
  bool imu_predict(const Reference& ref, Timestamp t, SE3* T_w_b) const;
  std::vector<ImuSample> imu_copy(Timestamp t0, Timestamp t1) const;
  void mark_lost(Timestamp t, const std::string& why);
  // Mono (estimator_mono.cpp).
  void mono_bootstrap(const PendingFramePtr& pf, Timestamp t);
  void mono_update_hosts(const Reference& ref);
  void mono_trace(const Reference& ref, const PreparedFrame& pf, const SE3& T_w_b, double alpha, double b);
  std::vector<std::pair<int, MapPoint>> mono_collect_activated();
  std::vector<frontend::ImmaturePoint> mono_new_immature(const PreparedFrame& frame) const;  // backend
  void mono_try_imu_init();                                                                 // backend

  const EstimatorOptions o_;
  const Mode mode_;
  Logger* log_;
  LatencyRegistry* lat_;
  Rig rig_;
  init::InitStateMachine init_;

  mutable std::mutex imu_mutex_;
  std::vector<ImuSample> imu_;

  // Frontend state (caller thread).
  std::vector<cv::Mat> last_raw_;
  Timestamp first_frame_t_ = -1;
  Timestamp coast_start_t_ = -1;
  int frozen_run_ = 0;  ///< consecutive frame sets in which a camera repeated its image
  std::deque<std::pair<Timestamp, bool>> recent_alignments_;  ///< (stamp, failed) of recent usable frames
  Timestamp last_kf_submit_t_ = -1;
  std::optional<StampedPose> last_pose_, prev_pose_;
  int tracked_ref_id_ = -1;
  bool awaiting_reanchor_ = false;  ///< tracking failed against the current reference; a new one is due
  double alpha_ = 0, b_ = 0, first_rmse_ = -1, last_good_rmse_ = -1;
  EstimatorStatus status_;
  bool bootstrap_pending_ = false;
  // Mono frontend state.
  std::unique_ptr<init::VisualBootstrap> vbs_;
  PendingFramePtr vbs_first_;
  SE3 vbs_T_w_b0_;
  Vec3 vbs_bg_ = Vec3::Zero();
  std::vector<ImmatureHost> immature_;
  int immature_epoch_ = 0;
  int init_kf_id_ = -1;  ///< reference keyframe id at the IMU initialisation
  std::string bootstrap_note_;  ///< why the visual bootstrap has not succeeded yet (for the IF message)

  // Backend state.
  std::unique_ptr<SlidingWindow> window_;
  std::vector<StampedPose> marginalised_;
  int next_kf_id_ = 0;
  mutable std::mutex ref_mutex_;
  std::shared_ptr<const Reference> ref_;
  std::atomic<int> bootstrap_result_{0};  ///< 0 pending/none, 1 ok, -1 failed
  std::atomic<bool> corrupt_{false};
  // Mono backend state: the IMU initialisation's outcome for the frontend.
  std::atomic<int> metric_epoch_{0};
  double metric_scale_ = 1.0;
  Mat3 metric_R_w_v_ = Mat3::Identity();
  mutable std::mutex imu_init_mutex_;
  std::string imu_init_message_;  ///< last success summary or failure reason
  int imu_init_attempts_ = 0;  ///< a window solve produced non-finite states
  HealthMonitor health_;
  mutable std::mutex health_mutex_;
  std::string inconsistent_;  ///< set by the backend when the window solution fails a health test

  // Real-time hand-off.
  std::thread backend_;
  std::mutex queue_mutex_;
  std::condition_variable queue_cv_, idle_cv_;
  std::deque<KeyframeJob> queue_;
  bool stop_ = false, busy_ = false;
};

}  // namespace vti::estimator
