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
  };
  struct KeyframeJob {
    PreparedFramePtr frame;
    SE3 T_w_b;
    double alpha = 0, b = 0;  ///< tracked affine relative to the reference keyframe
    int ref_kf_id = -1;
    bool bootstrap = false;
    Vec3 v_w = Vec3::Zero(), bg = Vec3::Zero();
  };

  PreparedFramePtr preprocess(const FrameSet& fs);
  void process_job(const KeyframeJob& job);          // backend
  void backend_loop();
  void submit(KeyframeJob job);
  std::shared_ptr<const Reference> reference() const;
  bool imu_predict(const Reference& ref, Timestamp t, SE3* T_w_b) const;
  std::vector<ImuSample> imu_copy(Timestamp t0, Timestamp t1) const;
  void mark_lost(Timestamp t, const std::string& why);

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
  double alpha_ = 0, b_ = 0, first_rmse_ = -1, last_good_rmse_ = -1;
  EstimatorStatus status_;
  bool bootstrap_pending_ = false;

  // Backend state.
  std::unique_ptr<SlidingWindow> window_;
  std::vector<StampedPose> marginalised_;
  int next_kf_id_ = 0;
  mutable std::mutex ref_mutex_;
  std::shared_ptr<const Reference> ref_;
  std::atomic<int> bootstrap_result_{0};  ///< 0 pending/none, 1 ok, -1 failed
  std::atomic<bool> corrupt_{false};  ///< a window solve produced non-finite states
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
