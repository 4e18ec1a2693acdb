#pragma once
// The Estimator facade: fed IMU samples and frame sets in time order, it returns a pose for
// every frame it can (body frame, camera stamp). It wires three stages that exchange plain data
// (stage_data.hpp; ARCHITECTURE.md, "Estimator data flow"):
// - Frontend (caller's thread): preprocessing, tracking against the latest reference, keyframe
//   decisions;
// - Backend (its own thread in kRealtime mode, behind a BoundedQueue of keyframe jobs; inline in
//   kBlocking mode, so the output is deterministic): window insert, solve, marginalisation, and
//   the reference it publishes for tracking;
// - Initializer (caller's thread): the start's state machine and every transition.
#include <memory>
#include <vector>

#include "core/common/latency_stats.hpp"
#include "core/common/log.hpp"
#include "core/estimator/backend.hpp"
#include "core/estimator/camera_stream.hpp"
#include "core/estimator/frontend.hpp"
#include "core/estimator/imu_buffer.hpp"
#include "core/estimator/initializer.hpp"
#include "core/estimator/options.hpp"
#include "core/estimator/stage_data.hpp"

namespace vti::estimator {

class Estimator {
 public:
  Estimator(const Calibration& calib, const EstimatorOptions& options, Mode mode, Logger* log,
            LatencyRegistry* latency);
  ~Estimator();
  Estimator(const Estimator&) = delete;
  Estimator& operator=(const Estimator&) = delete;

  /// IMU samples in time order, at least up to each frame's stamp before that frame is added.
  void add_imu(const ImuSample& s) { imu_.add(s); }
  FrameEstimate add_frame(const FrameSet& frames);
  /// Waits for the backend, then returns every keyframe pose (marginalised ones included).
  std::vector<StampedPose> finish();
  /// After finish(): the map's points (io/map_points.hpp); empty for a mono run that never became
  /// metric.
  std::vector<io::MapPointRecord> take_points() { return backend_->take_points(); }
  EstimatorStatus status() const;
  const Rig& rig() const { return rig_; }

 private:
  /// Ends the track (TF) when the backend's solution or a stream went bad; true if it did.
  bool check_health(Timestamp t);
  /// Ends the track (TF) when the IMU stream has a hole between the previous frame and `t`.
  bool check_imu_gap(Timestamp t);

  const EstimatorOptions o_;
  const Mode mode_;
  Logger* log_;
  const Rig rig_;
  ImuBuffer imu_;
  const StageContext ctx_;  ///< the above, as the stages see them
  Timestamp last_frame_t_ = -1;  ///< check_imu_gap: the previous frame's stamp
  EstimatorStatus status_;  ///< frontend and initializer counters and verdicts (caller's thread)
  Initializer init_;
  Frontend frontend_;
  std::unique_ptr<Backend> backend_;  ///< last: its thread stops first
};

}  // namespace vti::estimator
