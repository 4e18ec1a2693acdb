#pragma once
// Every estimator setting, one struct per module, loaded from configs/*.json through the config
// visit pattern. configs/default.json lists all defaults; sensor configurations override a few.
#include <string>
#include <vector>

#include "core/backend/marginalization.hpp"
#include "core/backend/state_prior_factor.hpp"
#include "core/estimator/health_options.hpp"
#include "core/frontend/coarse_tracker.hpp"
#include "core/frontend/epipolar_search.hpp"
#include "core/frontend/immature_point.hpp"
#include "core/frontend/keyframe_policy.hpp"
#include "core/imu/gravity_alignment.hpp"
#include "core/imu/imu_initializer.hpp"
#include "core/imu/preintegration.hpp"
#include "core/init/visual_bootstrap.hpp"
#include "core/matching/matching_options.hpp"
#include "core/photometric/intensity.hpp"
#include "core/photometric/pixel_selector.hpp"
#include "core/srw/srw_options.hpp"

namespace vti::estimator {

/// Which cameras feed the estimator, chosen by label (ARCHITECTURE.md's rig table).
struct SensorOptions {
  /// 1 = mono, 2 of one modality = stereo (left, right), RGB + TIR = cross-spectral.
  std::vector<std::string> cameras{"cam0", "cam1"};
  bool use_imu = true;
  template <class V>
  void visit(V& v) {
    v.field("cameras", cameras,
            "camera labels: one (mono), two of one modality (stereo: left, right) or RGB + TIR (cross-spectral: the "
            "first hosts the tracking)");
    v.field("use_imu", use_imu, "fuse the IMU (prediction, factors, gravity)");
  }
};

struct PhotometricOptions {
  double gradient_c = 50.0;  ///< gradient weight constant (DSO)
  double huber = 9.0;        ///< per-pixel Huber threshold in the window (DSO)
  double outlier_th_base = 26.0;   ///< energy threshold TH = (0.5 base + 0.5 * factor * e)^2 ...
  double outlier_th_factor = 1.5;  ///< ... with e the sqrt of the 70th percentile energy (DSO)
  /// Weight of the photometric and static stereo residuals in the window against the IMU factors:
  /// 1 / sigma^2 per pixel. The inlier RMS of window residuals is 4-5 grey levels on RGB and TIR
  /// alike (sigma^2 ~ 25), and the 8 pixels of a pattern, a few pixels apart on blurred images,
  /// are far from independent (taken as ~2 independent pixels per pattern, a factor 4): 1/100.
  /// Weighted as independent 1-grey-level pixels, vision would claim ~100x its information and
  /// the window would bend roll, pitch and the accel bias to absorb its systematic errors.
  double window_weight = 0.01;
  /// RGB only: window pattern pixels at or above this grey level (host or target) are dropped.
  /// A clipped pixel stays at 255 whatever the scene does, so its residual pulls the states
  /// (next to a bright opening, the accel bias) instead of measuring them. 0 = off.
  double saturation_level = 250.0;
  template <class V>
  void visit(V& v) {
    v.field("gradient_c", gradient_c, "gradient-dependent weight constant c", 1.0, 1000.0);
    v.field("huber", huber, "per-pixel Huber threshold of window residuals", 0.5, 1000.0);
    v.field("outlier_th_base", outlier_th_base, "base of the per-frame residual energy threshold", 1.0, 1000.0);
    v.field("outlier_th_factor", outlier_th_factor, "factor on the 70th-percentile energy", 0.0, 100.0);
    v.field("window_weight", window_weight, "weight of photometric residuals in the window vs the IMU factors", 1e-6, 1e6);
    v.field("saturation_level", saturation_level, "RGB: drop window pattern pixels at or above this grey level (0 = off)", 0.0, 1000.0);
  }
};

/// The cross-spectral configuration: an RGB host camera and a TIR cross-modal partner, each with
/// its own photometric stream in the window (points hosted in one camera are observed in the same
/// camera of the other keyframes), shared body states.
struct CrossOptions {
  /// Photometric residuals of TIR-hosted points. Off: the window is RGB + IMU, and the TIR camera
  /// only feeds the matcher's inverse-depth priors (the `cross-rgb-only` ablation).
  bool tir_residuals = true;
  template <class V>
  void visit(V& v) {
    v.field("tir_residuals", tir_residuals, "cross-spectral: photometric residuals of TIR-hosted points (off: TIR feeds only the priors)");
  }
};

/// The Spectral Reliability Weight on every photometric residual of the window:
/// w(u) = HNR(host frame) * xi(u) / median xi of the host keyframe's new points, clipped to
/// [0, max_point_weight], entering as sqrt(w) * r inside the Huber loss (core/srw/README.md).
struct SrwWeightOptions {
  bool enabled = false;
  /// HNR on RGB frames too. Off: RGB frames have frame weight 1. Noise raises the high-frequency
  /// energy HNR measures, so on dark, noisy RGB it rises instead of falling.
  bool rgb_hnr = false;
  double max_point_weight = 4.0;  ///< clip of the normalised point weight: one strong edge must not dominate
  srw::SrwOptions map;
  template <class V>
  void visit(V& v) {
    v.field("enabled", enabled, "weight every photometric residual by SRW = HNR(frame) * normalised xi(u)");
    v.field("rgb_hnr", rgb_hnr, "apply the frame weight HNR to RGB frames too (TIR always)");
    v.field("max_point_weight", max_point_weight, "largest normalised point weight xi/median(xi)", 0.0, 1e6);
    v.section("map", map, "SRW map options (core/srw/srw_options.hpp)");
  }
};

/// Metric inverse-depth priors from asynchronous RGB-TIR matches of each keyframe pair.
struct PriorOptions {
  bool enabled = false;
  /// Robust loss on r = (rho - rho_hat) / sigma_rho: Huber at this many sigmas, so one wrong
  /// match cannot pull its point (and the scale) arbitrarily far.
  double huber_sigmas = 2.0;
  /// After a solve, a prior further than this many sigmas from its point's photometric depth is
  /// removed (the point stays, without the prior).
  double max_disagreement_sigmas = 4.0;
  /// Floor on sigma_rho relative to rho_hat: the triangulation's disparity noise ignores the
  /// calibration's own error.
  double min_rel_sigma = 0.02;
  /// Seeds (consistent matches too imprecise to be priors: far points, small disparity) narrow
  /// the depth interval of the immature point at their pixel, or start one there.
  bool seeds = true;
  double seed_sigmas = 3.0;  ///< half width of a seed's inverse-depth interval [sigma_rho]
  matching::MatchingOptions matching;
  template <class V>
  void visit(V& v) {
    v.field("enabled", enabled, "cross-spectral: match each keyframe's RGB/TIR pair and add inverse-depth priors");
    v.field("huber_sigmas", huber_sigmas, "Huber threshold of the prior residual, in sigmas", 0.1, 1e6);
    v.field("max_disagreement_sigmas", max_disagreement_sigmas, "drop a prior this many sigmas from its point's solved depth", 0.1, 1e6);
    v.field("min_rel_sigma", min_rel_sigma, "floor of sigma_rho / rho_hat", 0.0, 10.0);
    v.field("seeds", seeds, "narrow immature points' depth intervals with the matcher's seeds");
    v.field("seed_sigmas", seed_sigmas, "half width of a seed's inverse-depth interval, in sigmas", 0.1, 100.0);
    v.section("matching", matching, "the RGB-TIR matcher and triangulation (configs/matching.json)");
  }
};

struct WindowOptions {
  int max_keyframes = 7;            ///< window size (DSO/DM-VIO 5-7)
  /// Active points hosted per keyframe: 7 x 200 = 1400 in the window, within DM-VIO's 800-2000.
  /// Cameras that host points (cross-spectral: RGB and TIR) share it; priors come on top.
  int max_points_per_keyframe = 200;
  /// "schur-lm": the window's own LM with the points Schur-eliminated (backend/schur_lm.hpp);
  /// "ceres": Ceres' DENSE_SCHUR LM on the same residuals, the reference it is tested against.
  std::string solver = "schur-lm";
  /// schur-lm: threads evaluating the residuals. The split is fixed by this number, not by the
  /// machine, so blocking mode stays bit-identical run to run; the helper inherits the window
  /// thread's lower priority, so tracking still preempts it.
  int solver_threads = 2;
  int max_iterations = 6;           ///< LM iterations per window solve
  /// Converged once an iteration lowers the cost by less than this fraction: most solves then
  /// stop after a few iterations instead of running into max_iterations for tiny gains.
  double function_tolerance = 1e-3;
  /// Time cap per solve, real-time mode: an iteration that would end past it (at the length of
  /// the longest one so far) is left out. 0.08 s keeps the backend near the camera rate.
  double max_solver_time_s = 0.08;
  /// Real-time mode: nice value of the window thread (Linux, per thread). The window is throughput
  /// work and the tracking thread is latency work on a 2-core budget: a lower priority lets the
  /// scheduler give tracking a core as soon as a frame arrives, instead of sharing it evenly.
  int backend_nice = 10;
  /// Real-time mode: run the window thread under SCHED_IDLE (Linux), so that any normal thread
  /// preempts it at once on wake-up. Off by default: the OpenCV/TBB workers the window starts
  /// inherit the idle policy and starve preprocessing's parallel loops, and on a machine shared
  /// with other work an idle-policy window gets only what is left (docs/experiments.md).
  bool backend_idle_policy = false;
  double affine_prior_sigma_a = 1.0;  ///< weak prior on each (a, b): fixes the brightness gauge
  double affine_prior_sigma_b = 50.0;
  bool marginalize = true;          ///< keep a Schur-complement prior of what leaves the window
  /// Scale-aware marginalisation: while the window holds fewer points with a metric inverse-depth
  /// prior than this, the oldest keyframes hosting priors (at most max_extra_keyframes of them)
  /// are kept and the oldest other keyframe leaves instead. 0 = off.
  int min_prior_landmarks = 20;
  int max_extra_keyframes = 2;
  /// An IMU factor spanning more than imu_gap_s (a stream without images: a thermal NUC, a
  /// dropout) has its covariance scaled by imu_gap_inflation, so that the keyframes after the gap
  /// re-anchor the motion instead of the accelerometer bias absorbing the coasting error. Off
  /// (1) by default: on quick NIGHT-OUT stereo-tir, x100 still ends TF (docs/estimator.md).
  double imu_gap_s = 1.0;
  double imu_gap_inflation = 1.0;
  backend::MarginalizationOptions marginalization;
  backend::StatePriorSigmas first_state_prior;
  template <class V>
  void visit(V& v) {
    v.field("max_keyframes", max_keyframes, "keyframes in the sliding window", 2, 30);
    v.field("max_points_per_keyframe", max_points_per_keyframe, "active points hosted per keyframe", 10, 5000);
    v.choice("solver", solver, "window solver: schur-lm (own, points eliminated) or ceres (DENSE_SCHUR reference)", {"schur-lm", "ceres"});
    v.field("solver_threads", solver_threads, "schur-lm: residual evaluation threads (fixed split: deterministic)", 1, 16);
    v.field("max_iterations", max_iterations, "LM iterations per window solve", 1, 100);
    v.field("function_tolerance", function_tolerance, "converged when the relative cost decrease is below this", 1e-12, 0.1);
    v.field("max_solver_time_s", max_solver_time_s, "time cap of one window solve in realtime mode [s]: no iteration starts that would end past it (blocking mode has none: determinism)", 0.001, 10.0);
    v.field("backend_nice", backend_nice, "realtime: nice value of the window thread (0 = same as tracking)", 0, 19);
    v.field("backend_idle_policy", backend_idle_policy, "realtime: run the window thread under SCHED_IDLE (Linux): tracking preempts it at once");
    v.field("affine_prior_sigma_a", affine_prior_sigma_a, "std of the weak prior on a", 1e-6, 1e6);
    v.field("affine_prior_sigma_b", affine_prior_sigma_b, "std of the weak prior on b", 1e-6, 1e6);
    v.field("marginalize", marginalize, "keep the marginalisation prior (off: drop old keyframes)");
    v.field("min_prior_landmarks", min_prior_landmarks, "keep prior-hosting keyframes while fewer prior points are in the window (0 = off)", 0, 100000);
    v.field("max_extra_keyframes", max_extra_keyframes, "prior-hosting keyframes kept out of marginalisation order at most", 0, 20);
    v.field("imu_gap_s", imu_gap_s, "an IMU factor longer than this spans a gap without images [s]", 0.01, 1000.0);
    v.field("imu_gap_inflation", imu_gap_inflation, "covariance factor of an IMU factor over a gap (1 = none)", 1.0, 1e12);
    v.section("marginalization", marginalization, "Schur-complement prior");
    v.section("first_state_prior", first_state_prior, "prior on the first keyframe (gauge, biases)");
  }
};

struct TrackingOptions {
  frontend::CoarseTrackerOptions coarse;
  int max_hypotheses = 6;             ///< IMU prediction, constant velocity, ... tried at most
  double hypothesis_accept_factor = 1.5;  ///< stop trying once RMSE < factor * last good RMSE
  double max_coast_s = 2.0;           ///< IMU-only pose output allowed for this long before TF
  int reference_max_points = 3000;    ///< depth points in the tracking reference
  /// Cross-spectral: the TIR camera's points join frame alignment once the newest keyframe sees
  /// this many of them.
  int min_partner_points = 50;
  double freeze_threshold = 0.01;     ///< mean |diff| of raw images under which a frame is frozen
  /// A camera repeating its image in more consecutive frame sets than this is a stuck stream, not
  /// a NUC freeze (those repeat at most 3 frames): TF. Counted in frames, not seconds, because a
  /// NUC's pause (no frames at all) may sit inside a freeze. Every modality is checked: a live
  /// sensor's noise never gives two identical frames.
  int max_frozen_frames = 12;
  /// Reject a tracked pose this far from the IMU prediction off the reference keyframe (at most
  /// max_interval_s old). The prediction's own error over 0.5 s is a few cm and a fraction of a
  /// degree (velocity, bias uncertainty); healthy smoke runs stay under 0.15 m and 0.5 deg.
  double max_imu_disagreement_m = 0.2;
  double max_imu_disagreement_deg = 2.0;
  double failure_window_s = 1.0;    ///< recent frames over which failed alignments are counted
  double max_failed_fraction = 0.5; ///< TF when more of them failed
  /// Mono: immature points created per keyframe (traced every frame; their cost grows with it).
  int max_immature_per_keyframe = 600;
  /// Real-time mode: the thread that feeds frames (and tracks them) runs under SCHED_FIFO at this
  /// priority, 0 = normal scheduling. Under the normal scheduler a waking tracker can wait for
  /// the window's time slice (docs/performance.md). Falls back to normal scheduling, with a
  /// warning, where the process may not use SCHED_FIFO.
  int fifo_priority = 1;
  frontend::ImmaturePointOptions immature;
  template <class V>
  void visit(V& v) {
    v.field("fifo_priority", fifo_priority, "real time: SCHED_FIFO priority of the tracking thread (0 = normal)", 0, 99);
    v.field("max_immature_per_keyframe", max_immature_per_keyframe, "mono: immature points created per keyframe", 0, 20000);
    v.section("immature", immature, "mono: immature-point tracing and activation");
    v.field("max_imu_disagreement_m", max_imu_disagreement_m, "reject tracking this far from the IMU prediction [m]", 0.0, 1000.0);
    v.field("max_imu_disagreement_deg", max_imu_disagreement_deg, "... or this far in rotation [deg]", 0.0, 180.0);
    v.field("failure_window_s", failure_window_s, "window over which failed alignments are counted [s]", 0.04, 60.0);
    v.field("max_failed_fraction", max_failed_fraction, "TF when more of the recent alignments failed", 0.0, 1.0);
    v.section("coarse", coarse, "coarse-to-fine direct tracker");
    v.field("max_hypotheses", max_hypotheses, "initial pose hypotheses tried per frame", 1, 40);
    v.field("hypothesis_accept_factor", hypothesis_accept_factor, "accept a hypothesis under factor * last RMSE", 1.0, 10.0);
    v.field("max_coast_s", max_coast_s, "IMU-only coasting allowed before tracking is lost [s]", 0.0, 60.0);
    v.field("reference_max_points", reference_max_points, "depth points used by the tracker", 50, 50000);
    v.field("min_partner_points", min_partner_points, "cross-spectral: TIR depth points needed to align the TIR camera too", 10, 50000);
    v.field("freeze_threshold", freeze_threshold, "mean abs difference (raw units) that marks a frozen frame", 0.0, 1000.0);
    v.field("max_frozen_frames", max_frozen_frames, "a camera repeating its image in more frames is stuck: TF", 1, 100000);
  }
};

struct InitOptions {
  double gravity_window_s = 0.5;  ///< accelerometer window before the first frame
  int refinement_keyframes = 5;   ///< keyframes of VI refinement before 'running'
  double max_wait_s = 10.0;       ///< IF when not initialised within this time of the first frame
  /// A metric start while the rig moves takes its attitude and gyro bias from the last static
  /// accelerometer window, carried to the start by the gyro, when that window is at most this old:
  /// the accelerometer mean of a moving rig tilts gravity by its acceleration (1 deg is 0.17
  /// m/s^2 of accelerometer bias for the window to absorb). 0: the window before the frame only.
  double static_attitude_carry_s = 30.0;
  int min_stereo_points = 60;     ///< stereo bootstrap needs this many matched points
  /// Cross-spectral: a metric start needs this many priors from one frame pair ...
  int min_prior_points = 20;
  /// ... and a pair is tried this often while the monocular path has not submitted its keyframes
  /// (each try is one synchronous match).
  double prior_probe_interval_s = 0.2;
  imu::GravityAlignmentOptions gravity;
  imu::ImuInitializerOptions mono_imu;
  double mono_initial_rho = 0.2;  ///< mono: median inverse depth the up-to-scale bootstrap map is given [1/m]
  int mono_min_points = 100;      ///< mono: first keyframe needs this many points traced from the two views
  /// Mono, visual-only phase: each first-keyframe point holds a prior of this relative std on its
  /// bootstrap inverse depth, which fixes the (unobservable) scale softly until the IMU gives it.
  double mono_depth_prior_rel = 0.1;
  /// Mono: the IMU initialisation uses the keyframes of this last span, those the visual window
  /// has marginalised included (with their poses at marginalisation), instead of the window's
  /// alone: DM-VIO's coarse initialiser also keeps all frames since its start. A longer span sees
  /// more change of velocity, which is what makes the scale observable. 0: the window only.
  double mono_imu_span_s = 4.0;
  init::VisualBootstrapOptions visual_bootstrap;
  template <class V>
  void visit(V& v) {
    v.field("gravity_window_s", gravity_window_s, "IMU window for gravity alignment [s]", 0.01, 10.0);
    v.field("refinement_keyframes", refinement_keyframes, "keyframes of visual-inertial refinement", 0, 100);
    v.field("max_wait_s", max_wait_s, "give up initialising after this long [s]", 0.1, 1000.0);
    v.field("static_attitude_carry_s", static_attitude_carry_s, "a moving start carries attitude and gyro bias from a static window at most this old [s] (0: off)", 0.0, 1000.0);
    v.field("min_stereo_points", min_stereo_points, "stereo matches needed for the first keyframe", 5, 10000);
    v.field("min_prior_points", min_prior_points, "cross-spectral: matcher priors needed for a metric first keyframe", 5, 10000);
    v.field("prior_probe_interval_s", prior_probe_interval_s, "cross-spectral: time between tries of a metric start from priors [s]", 0.0, 1000.0);
    v.section("gravity", gravity, "static test for gravity alignment");
    v.section("mono_imu", mono_imu, "mono IMU initialiser");
    v.field("mono_initial_rho", mono_initial_rho, "mono: median inverse depth of the up-to-scale bootstrap map [1/m]", 1e-3, 10.0);
    v.field("mono_min_points", mono_min_points, "mono: points the bootstrap keyframe needs", 5, 10000);
    v.field("mono_depth_prior_rel", mono_depth_prior_rel, "mono: relative std of the bootstrap depth priors (soft scale)", 1e-4, 100.0);
    v.field("mono_imu_span_s", mono_imu_span_s, "mono: IMU initialisation over the keyframes of this last span, marginalised ones included [s] (0: window only)", 0.0, 100.0);
    v.section("visual_bootstrap", visual_bootstrap, "mono: two-view visual bootstrap");
  }
};

struct EstimatorOptions {
  std::string name = "default";
  SensorOptions sensors;
  photometric::IntensityOptions intensity;
  photometric::PixelSelectorOptions selector;
  PhotometricOptions photometric;
  frontend::EpipolarSearchOptions stereo;
  TrackingOptions tracking;
  frontend::KeyframePolicyOptions keyframes;
  WindowOptions window;
  imu::PreintegrationOptions preintegration;
  InitOptions init;
  HealthOptions health;
  CrossOptions cross;
  SrwWeightOptions srw;
  PriorOptions priors;
  template <class V>
  void visit(V& v) {
    v.field("name", name, "configuration name");
    v.section("sensors", sensors, "cameras and IMU used");
    v.section("intensity", intensity, "raw image to intensity");
    v.section("selector", selector, "pixel selection");
    v.section("photometric", photometric, "photometric residuals");
    v.section("stereo", stereo, "epipolar depth search (stereo pair and immature points)");
    v.section("tracking", tracking, "frame tracking");
    v.section("keyframes", keyframes, "keyframe selection");
    v.section("window", window, "sliding-window optimisation");
    v.section("preintegration", preintegration, "IMU preintegration");
    v.section("init", init, "initialisation");
    v.section("health", health, "consistency checks that declare TF instead of emitting garbage");
    v.section("cross", cross, "cross-spectral configuration (RGB host + TIR partner)");
    v.section("srw", srw, "Spectral Reliability Weight on photometric residuals");
    v.section("priors", priors, "metric inverse-depth priors from RGB-TIR matches");
  }
};

}  // namespace vti::estimator
