#pragma once
// The backend stage: inserts keyframe jobs into the sliding window, solves it, checks the
// solution's health, marginalises, and publishes the newest keyframe as the tracking reference.
// In kBlocking mode submit() processes the job at once on the caller's thread (deterministic
// output); in kRealtime mode jobs cross a BoundedQueue to the window thread, and the frontend
// never waits for them.
#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/common/bounded_queue.hpp"
#include "core/common/latency_stats.hpp"
#include "core/common/log.hpp"
#include "core/estimator/camera_stream.hpp"
#include "core/estimator/health.hpp"
#include "core/estimator/imu_buffer.hpp"
#include "core/estimator/options.hpp"
#include "core/estimator/stage_context.hpp"
#include "core/estimator/stage_data.hpp"
#include "core/estimator/window.hpp"

namespace vti::estimator {

/// The backend as the frontend and the Initializer use it (the Backend, or a test double).
class KeyframeSink {
 public:
  virtual ~KeyframeSink() = default;
  virtual void submit(KeyframeJob job) = 0;
  /// The newest published reference; null before the first keyframe.
  virtual ReferencePtr reference() const = 0;
  virtual BootstrapResult bootstrap_result() const = 0;
  virtual void clear_bootstrap_result() = 0;
  /// Mono: the last IMU initialisation attempt's summary or failure reason.
  virtual std::string imu_init_message() const = 0;
  /// No job queued or running: a new keyframe may be submitted without waiting.
  virtual bool idle() const = 0;
  /// Stamp of the last submitted job's frame (-1 before the first).
  virtual Timestamp last_submit_t() const = 0;
};

class Backend final : public KeyframeSink {
 public:
  /// Jobs waiting beyond the one running. The frontend submits only while the backend is idle
  /// (the monocular bootstrap submits its two keyframes at once), so push() never waits.
  static constexpr size_t kQueueCapacity = 4;

  explicit Backend(const StageContext& ctx);
  ~Backend() override;
  Backend(const Backend&) = delete;
  Backend& operator=(const Backend&) = delete;

  void submit(KeyframeJob job) override;
  ReferencePtr reference() const override;
  BootstrapResult bootstrap_result() const override { return bootstrap_result_; }
  void clear_bootstrap_result() override { bootstrap_result_ = BootstrapResult::kNone; }
  std::string imu_init_message() const override;

  bool idle() const override { return pending_ == 0; }
  Timestamp last_submit_t() const override { return last_submit_t_; }
  void wait_idle();
  /// A window solve produced a non-finite state (or the window thread threw).
  bool corrupt() const { return corrupt_; }
  /// Why the window solution failed a health test; empty while consistent.
  std::string inconsistency() const;
  /// Mono: the IMU initialisation made the window metric.
  bool metric() const { return metric_epoch_ > 0; }
  /// Keyframes inserted into the window so far.
  int keyframes() const { return next_kf_id_; }
  /// After wait_idle(): every keyframe pose, marginalised ones included, in time order.
  std::vector<StampedPose> keyframe_poses() const;
  /// After wait_idle(): the map's points (backend_export.cpp), marginalised ones and the window's
  /// remaining ones; the gathered points are handed over (a second call returns only new ones).
  std::vector<io::MapPointRecord> take_points();

 private:
  void loop();
  void process(const KeyframeJob& job);
  /// The new keyframe's states: pose from the job, velocity and biases propagated from the
  /// newest window keyframe through the IMU, absolute affine brightness.
  std::unique_ptr<Keyframe> make_keyframe(const KeyframeJob& job) const;
  /// New points: DSO pixel selection on the host camera, depth from the static stereo pair.
  std::vector<MapPoint> stereo_points(const PreparedFrame& frame, const Keyframe& kf, size_t* candidates) const;
  /// Mono: the immature points a new keyframe hosts (traced by the frontend).
  std::vector<frontend::ImmaturePoint> new_immature_points(const PreparedFrame& frame) const;
  /// Traced immature points join their hosts (grouped per host, in order); returns how many.
  size_t add_activated(std::vector<std::pair<int, MapPoint>> activated);
  void log_solve(const WindowSolveStats& st, size_t new_points) const;
  /// Mono: tries the IMU initialisation on the window's visual keyframes.
  void try_imu_init();
  void publish(std::shared_ptr<std::vector<frontend::ImmaturePoint>> new_immature);
  /// Moves the window's exported points into points_ (metric ones only).
  void collect_exported_points();


  const StageContext ctx_;

  // Window-thread state (the caller's thread in blocking mode).
  SlidingWindow window_;
  HealthMonitor health_;
  std::vector<StampedPose> marginalised_;
  std::vector<io::MapPointRecord> points_;  ///< the map export, in the order points left the window
  double metric_scale_ = 1.0;
  Mat3 metric_R_w_v_ = Mat3::Identity();
  int imu_init_attempts_ = 0;

  // Read by the frontend.
  mutable std::mutex ref_mutex_;
  ReferencePtr ref_;
  std::atomic<BootstrapResult> bootstrap_result_{BootstrapResult::kNone};
  std::atomic<bool> corrupt_{false};
  std::atomic<int> next_kf_id_{0};  ///< also the count of keyframes inserted (status())
  std::atomic<int> metric_epoch_{0};
  mutable std::mutex message_mutex_;
  std::string imu_init_message_;
  std::string inconsistent_;

  // Real-time hand-off.
  BoundedQueue<KeyframeJob> queue_{kQueueCapacity};
  std::atomic<int> pending_{0};  ///< submitted and not yet processed
  Timestamp last_submit_t_ = -1;  ///< the submitting thread's
  std::mutex idle_mutex_;
  std::condition_variable idle_cv_;
  std::thread thread_;
};

}  // namespace vti::estimator
