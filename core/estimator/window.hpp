#pragma once
// The sliding window over keyframes: pose, speed/bias and affine brightness per keyframe,
// inverse depth per point; photometric residuals between keyframes, static stereo residuals
// within a keyframe's pair, IMU factors between consecutive keyframes, weak affine priors, a
// prior on the first state, and the Schur-complement prior of everything marginalised.
#include <array>
#include <memory>
#include <utility>
#include <vector>

#include <ceres/loss_function.h>

#include "core/backend/imu_factor.hpp"
#include "core/backend/marginalization.hpp"
#include "core/backend/schur_lm.hpp"
#include "core/backend/parameter_blocks.hpp"
#include "core/common/log.hpp"
#include "core/estimator/keyframe.hpp"
#include "core/estimator/camera_stream.hpp"
#include "core/frontend/coarse_tracker.hpp"
#include "core/imu/imu_initializer.hpp"
#include "core/io/map_points.hpp"
#include "core/io/trajectory.hpp"

namespace vti::estimator {

struct WindowSolveStats {
  bool ok = false;
  int iterations = 0;
  int residual_blocks = 0;
  int points = 0;
  int outliers_removed = 0;
  double initial_cost = 0, final_cost = 0;
  // Health of the solution, read by the estimator's consistency checks (health.hpp).
  int photometric_residuals = 0;  ///< photometric + static stereo residual blocks evaluated after the solve
  int inlier_residuals = 0;       ///< of those, kept by the outlier rejection
  std::array<int, 2> camera_residuals{};  ///< temporal photometric residuals per hosting camera
  double inlier_rms = 0;          ///< RMS per pattern pixel of the kept residuals (0..255 scale)
  /// The newest keyframe interval, solution against the preintegrated IMU (< 0: no IMU factor):
  double imu_rotation_error_deg = -1;  ///< |Log(dR(b_g)^T R_i^T R_j)|
  double imu_position_error_m = -1;    ///< |r_p|, in keyframe i's body frame
  double imu_chi2 = -1;                ///< whitened squared norm of the 15-d IMU residual
};

class SlidingWindow {
 public:
  SlidingWindow(const Rig& rig, const EstimatorOptions& options, Logger* log);
  ~SlidingWindow();

  void add_keyframe(std::unique_ptr<Keyframe> kf);
  /// One window solve, then outlier rejection (DSO's per-frame energy threshold).
  WindowSolveStats optimize();
  /// Marginalises (or, with window.marginalize off, drops) keyframes until the window holds
  /// window.max_keyframes; returns their final poses. The oldest goes first (its prior touches
  /// only its successor), unless scale-aware marginalisation keeps it for its metric priors
  /// (window.min_prior_landmarks): then the oldest keyframe without priors goes, and the prior
  /// links its two neighbours.
  std::vector<StampedPose> marginalize();
  /// Points in the window holding a metric inverse-depth prior.
  int prior_landmarks() const;
  /// Keyframes marginalised out of order so far, to keep prior-hosting ones.
  int kept_for_priors() const { return kept_for_priors_; }

  bool empty() const { return kfs_.empty(); }
  size_t size() const { return kfs_.size(); }
  const Keyframe& newest() const { return *kfs_.back(); }
  Keyframe& newest() { return *kfs_.back(); }
  const Keyframe& at(size_t i) const { return *kfs_[i]; }
  Keyframe& at(size_t i) { return *kfs_[i]; }
  /// The window points hosted in camera `cam` projected into the newest keyframe's camera `cam`
  /// (for tracking).
  std::vector<frontend::DepthPoint> depth_points_in_newest(int max_points, size_t cam = 0) const;
  std::vector<StampedPose> poses() const;

  // Monocular start (window_mono.cpp).
  /// Off: the window is visual-only (no speed/bias blocks, no IMU factors; first pose fixed).
  void set_imu_enabled(bool on) { imu_enabled_ = on; }
  bool imu_on() const { return o_.sensors.use_imu && imu_enabled_; }
  /// Appends points to keyframe `kf_id` (up to `cap` live points per camera), weighted by the keyframe's SRW
  /// in their camera; returns how many joined (0 when the keyframe left the window).
  int add_points(int kf_id, std::vector<MapPoint> points, int cap);
  /// After a solve: removes each metric prior further than max_sigmas from its point's depth
  /// once the window's common scale ratio is factored out (a wrong match must not hold a point
  /// the images disagree with; a scale error is what the priors are there to correct); returns
  /// how many.
  int check_metric_priors(double max_sigmas);
  /// Fewer priors than this in the window: no common ratio, each is judged as it is.
  static constexpr int kMinPriorConsensus = 5;
  /// The keyframe with this id, or null when it left the window.
  const Keyframe* find(int kf_id) const;
  Keyframe* find(int kf_id) { return const_cast<Keyframe*>(std::as_const(*this).find(kf_id)); }
  /// Moves the up-to-scale visual window into the metric, gravity-aligned world of a successful
  /// IMU initialisation (poses, velocities, biases, inverse depths), drops the visual-frame
  /// marginalisation prior and the depth priors, and switches the IMU factors on.
  void apply_metric(const imu::ImuInitResult& r);

  // Map export (window_export.cpp): every live point leaves the window as a record when its host
  // keyframe is marginalised, and the rest when the run ends.
  /// The records gathered since the last call.
  std::vector<io::MapPointRecord> take_exported_points() { return std::move(exported_); }
  /// Exports the points of every keyframe still in the window, their inverse-depth variance from
  /// the final window's Hessian; the window itself is left as it was.
  void export_remaining();

 private:
  /// Appends kf's live points; `info` (may be null) holds their Hessian.
  void export_points(const Keyframe& kf, const backend::MarginalizationInfo* info);
  struct Residual {
    enum class Kind { kPhoto, kStereo } kind;
    size_t host, target;  // keyframe indices (target == host for stereo)
    size_t point;
    int problem_index;  // its position among the problem's residuals
  };
  /// Adds every factor (only < 0) or those touching keyframe index `only` (its marginalisation).
  void build(backend::SchurLmProblem* problem, std::vector<std::unique_ptr<ceres::CostFunction>>* costs,
             std::vector<Residual>* residuals, int only);
  /// Which keyframe leaves next (see marginalize()).
  size_t marginalisation_index() const;
  void marginalize_keyframe(size_t k);
  /// window.solver: "schur-lm" (backend/schur_lm.hpp) or "ceres" (DENSE_SCHUR, the reference);
  /// both fill the solve fields of `st` (ok, iterations, costs).
  void solve_with_schur_lm(backend::SchurLmProblem& problem, WindowSolveStats* st) const;
  void solve_with_ceres(const backend::SchurLmProblem& problem, WindowSolveStats* st) const;
  bool projects_inside(const Keyframe& host, const MapPoint& p, const Keyframe& target) const;

  const Rig& rig_;
  const EstimatorOptions& o_;
  Logger* log_;
  backend::PoseManifold pose_manifold_;
  std::unique_ptr<ceres::LossFunction> photo_loss_;  ///< photometric.window_weight, null when 1
  std::unique_ptr<ceres::LossFunction> prior_loss_;  ///< metric inverse-depth priors (priors.huber_sigmas)
  std::vector<std::unique_ptr<Keyframe>> kfs_;
  bool first_prior_active_ = true;
  /// The first keyframe's prior holds the state it had when the prior took effect (the start's
  /// gravity, rest velocity and gyro bias; after the mono IMU initialisation, its result), not the
  /// latest estimate: centred anew at every solve it would only damp each step, and the biases
  /// would walk off over a window's solves.
  struct PriorMean {
    int kf_id = -1;
    SE3 T_w_b;
    Vec3 v_w = Vec3::Zero(), bg = Vec3::Zero(), ba = Vec3::Zero();
  };
  PriorMean first_prior_mean_;
  bool imu_enabled_ = true;
  std::unique_ptr<backend::MarginalizationFactor> marg_factor_;
  std::vector<double*> marg_blocks_;
  int kept_for_priors_ = 0;
  std::vector<io::MapPointRecord> exported_;
};

}  // namespace vti::estimator
