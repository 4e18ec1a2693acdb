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
#include "core/estimator/init_chain.hpp"
#include "core/estimator/camera_stream.hpp"
#include "core/estimator/health.hpp"
#include "core/estimator/imu_buffer.hpp"
#include "core/estimator/options.hpp"
#include "core/estimator/prior_service.hpp"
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
  /// The window is metric and gravity-aligned: stereo always; otherwise after a metric start
  /// from priors or the IMU initialisation.
  bool metric() const { return metric_; }
  /// Keyframes inserted into the window so far.
  int keyframes() const { return next_kf_id_; }
  /// After wait_idle(): every keyframe pose, marginalised ones included, in time order.
  std::vector<StampedPose> keyframe_poses() const;
  /// Cross-spectral: what became of the priors so far.
  PriorCounters prior_counters() const;
  /// Keyframes marginalised out of order to keep prior hosts (window.min_prior_landmarks).
  int marginalised_out_of_order() const { return out_of_order_; }
  /// After wait_idle(): the map's points (backend_export.cpp), marginalised ones and the window's
  /// remaining ones; the gathered points are handed over (a second call returns only new ones).
  std::vector<io::MapPointRecord> take_points();

 private:
  /// A new keyframe's points: selected with depth (stereo, priors, bootstrap) and immature.
  struct NewPoints {
    std::vector<MapPoint> points;
    std::vector<std::shared_ptr<const std::vector<frontend::ImmaturePoint>>> immature;  ///< per camera
    size_t candidates = 0;
  };
  void loop();
  void process(const KeyframeJob& job);
  /// The job's secondary cameras' pyramids (only keyframes use them).
  void build_pending_pyramids(const KeyframeJob& job) const;
  /// The points a new keyframe gets with their depth: the bootstrap's, stereo, or the priors of
  /// the metric start.
  NewPoints depth_points(const KeyframeJob& job, Keyframe* kf);
  /// Then, for a keyframe that joins the window: its immature points and every point's SRW.
  void add_traced_points(const KeyframeJob& job, Keyframe* kf, NewPoints* np);
  /// The metric start's verdict on its first keyframe's points (stereo or priors).
  bool accept_bootstrap(const Keyframe& kf, const NewPoints& np);
  /// Window solve, mono IMU initialisation, prior check, health.
  void solve_and_check(size_t new_points);
  /// The new keyframe's states: pose from the job, velocity and biases propagated from the
  /// newest window keyframe through the IMU, absolute affine brightness.
  std::unique_ptr<Keyframe> make_keyframe(const KeyframeJob& job) const;
  /// The metric start from priors: the first keyframe's RGB points at its pair's priors.
  std::vector<MapPoint> prior_start_points(const PreparedFrame& frame, int kf_id);
  /// New points: DSO pixel selection on the host camera, depth from the static stereo pair.
  std::vector<MapPoint> stereo_points(const PreparedFrame& frame, const Keyframe& kf, size_t* candidates) const;
  /// Traced rigs: the immature points camera c of a new keyframe hosts (traced by the frontend).
  std::vector<frontend::ImmaturePoint> new_immature_points(const PreparedFrame& frame, size_t c) const;
  /// The keyframe's SRW weighting per hosting camera (normalised over its new points and
  /// immature points), applied to the new points.
  void weight_new_points(Keyframe* kf, std::vector<MapPoint>* pts,
                         std::vector<std::vector<frontend::ImmaturePoint>>* immature) const;
  /// Cross-spectral: the priors of finished matches join their keyframes' RGB points
  /// (backend_priors.cpp).
  void inject_priors();
  /// Traced immature points join their hosts (grouped per host, in order); returns how many.
  size_t add_activated(std::vector<std::pair<int, MapPoint>> activated);
  void log_solve(const WindowSolveStats& st, size_t new_points) const;
  /// Mono: tries the IMU initialisation on the window's visual keyframes.
  void try_imu_init();
  void publish(std::vector<std::shared_ptr<const std::vector<frontend::ImmaturePoint>>> new_immature);
  /// Moves the window's exported points into points_ (metric ones only).
  void collect_exported_points();


  const StageContext ctx_;

  // Window-thread state (the caller's thread in blocking mode).
  SlidingWindow window_;
  HealthMonitor health_;
  std::vector<StampedPose> marginalised_;
  /// Mono, before the IMU initialisation: every keyframe's stamp and its preintegration from the
  /// keyframe before (init.mono_imu_span_s), kept when the visual window marginalises it.
  std::vector<InitLink> init_chain_;
  /// The keyframes the IMU initialisation uses, oldest first (false: not enough of them).
  bool imu_init_inputs(std::vector<imu::VisualKeyframe>* vk, std::vector<imu::Preintegration>* pre) const;
  std::vector<io::MapPointRecord> points_;  ///< the map export, in the order points left the window
  double metric_scale_ = 1.0;
  Mat3 metric_R_w_v_ = Mat3::Identity();
  int imu_init_attempts_ = 0;
  std::unique_ptr<PriorService> priors_;  ///< cross-spectral with priors.enabled
  std::vector<DepthSeed> pending_seeds_;  ///< collected seeds, handed to the tracer with the next reference

  // Read by the frontend.
  mutable std::mutex ref_mutex_;
  ReferencePtr ref_;
  std::atomic<BootstrapResult> bootstrap_result_{BootstrapResult::kNone};
  std::atomic<bool> corrupt_{false};
  std::atomic<int> next_kf_id_{0};  ///< also the count of keyframes inserted (status())
  std::atomic<int> metric_epoch_{0};
  std::atomic<bool> metric_{false};
  mutable std::mutex message_mutex_;
  std::string imu_init_message_;
  std::string inconsistent_;
  PriorCounters prior_counters_;  ///< under message_mutex_
  std::atomic<int> out_of_order_{0};

  // Real-time hand-off.
  BoundedQueue<KeyframeJob> queue_{kQueueCapacity};
  std::atomic<int> pending_{0};  ///< submitted and not yet processed
  Timestamp last_submit_t_ = -1;  ///< the submitting thread's
  std::mutex idle_mutex_;
  std::condition_variable idle_cv_;
  std::thread thread_;
};

}  // namespace vti::estimator
