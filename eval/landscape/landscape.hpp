#pragma once
// Photometric residual landscape over a yaw perturbation (the paper's Fig. 8).
//
// For each frame pair (host h, target t) with ground-truth body poses and the host's
// ground-truth Z-depth, points are selected on the host image, the target body pose is rotated
// about the world z axis (yaw, through the body origin) by each offset, and every point's
// DSO 8-pixel pattern is projected with the host point's depth (as DSO's PointFrameResidual does)
// into the target. Intensities are z-scored per image (zero mean, unit deviation on the
// full-scale [0,1] image), which removes a global gain/offset between frames and puts RGB and
// raw 14-bit TIR on one scale. Per point, e = mean over the pattern of Huber(r), r = I_t - I_h.
// Points are the estimator's: its raw-to-intensity mapping and DSO pixel selector on the host
// image, kept where the ground-truth depth exists. Four curves, each a weighted mean of e over all pairs' points:
//   rgb:   RGB points, uniform;     tir: TIR points, uniform;
//   naive: RGB + TIR points, uniform;
//   srw:   RGB + TIR points, weighted by SRW = HNR(host frame) * xi(point) of their own image.
// A point counts only if its whole pattern projects inside the target at every offset, so the
// point set does not change along the sweep.
#include <opencv2/core.hpp>

#include <string>
#include <vector>

#include "core/geometry/camera.hpp"
#include "core/geometry/lie.hpp"
#include "core/photometric/intensity.hpp"
#include "core/photometric/pixel_selector.hpp"
#include "core/srw/srw_options.hpp"

namespace vti::landscape {

struct LandscapeOptions {
  int pairs = 10;               ///< frame pairs spread over the sequence
  int frame_gap = 2;            ///< target = host + frame_gap (camera frames)
  double yaw_range_deg = 5.0;   ///< offsets span [-range, +range]
  int steps = 41;               ///< number of offsets (odd, so 0 is sampled)
  photometric::IntensityOptions intensity;     ///< raw -> intensity for selection, as the estimator
  photometric::PixelSelectorOptions selector;  ///< the estimator's DSO pixel selector
  double huber = 1.0;           ///< Huber threshold on z-scored residuals
  srw::SrwOptions srw;

  template <class V>
  void visit(V& v) {
    v.field("pairs", pairs, "number of frame pairs spread over the sequence", 1, 10000);
    v.field("frame_gap", frame_gap, "target frame index minus host frame index", 1, 100);
    v.field("yaw_range_deg", yaw_range_deg, "yaw offsets span [-range, range] degrees", 0.01, 90.0);
    v.field("steps", steps, "number of yaw offsets (odd so that 0 is one of them)", 3, 2001);
    v.section("intensity", intensity, "raw image to intensity for point selection (estimator's mapping)");
    v.section("selector", selector, "point selection (the estimator's pixel selector)");
    v.field("huber", huber, "Huber threshold of the per-pixel residual (z-scored intensity)", 1e-6, 100.0);
    v.section("srw", srw, "SRW weights for the srw curve");
  }
};

/// One camera's images for one pair.
struct ModalityView {
  CameraModel camera;
  SE3 T_b_c;              ///< camera in body
  int bit_depth = 8;      ///< 8 RGB, 14 TIR
  cv::Mat host_raw;       ///< raw host image (8-bit grey/BGR or 16-bit counts)
  cv::Mat target_raw;
  cv::Mat host_depth;     ///< CV_32F Z-depth of the host image [m], 0 = none
};

struct PairInput {
  SE3 T_w_bh;             ///< ground-truth host body pose
  SE3 T_w_bt;             ///< ground-truth target body pose
  ModalityView rgb, tir;
  int64_t host_t_ns = 0, target_t_ns = 0;
};

struct Curves {
  std::vector<double> yaw_deg;
  std::vector<double> rgb, tir, naive, srw;  ///< raw weighted means of the point energies
  int rgb_points = 0, tir_points = 0;        ///< points used, summed over pairs
  double rgb_weight = 0, tir_weight = 0;     ///< summed SRW weights per modality
};

struct CurveStats {
  double argmin_deg = 0;
  double curvature = 0;       ///< second difference at the minimum of the max-normalised curve [1/deg^2]
  double half_width_deg = 0;  ///< width of the basin at half height (full width), degrees
  double depth = 0;           ///< relative basin depth (max - min) / max; 0 for a flat curve
  bool bounded = true;        ///< false when the half height is not crossed on both sides
  double min = 0, max = 0;    ///< of the raw curve
};

/// Yaw offsets: steps values evenly over [-range, range].
std::vector<double> yaw_offsets(const LandscapeOptions& options);

/// Target body pose rotated by `yaw_rad` about the world z axis through the body origin.
SE3 perturb_yaw(const SE3& T_w_b, double yaw_rad);

/// Per-point energies of one modality of one pair: energies[k][i] for offset k and point i,
/// with points already filtered to those valid at every offset; weights[i] the SRW weight.
struct ViewEnergies {
  std::vector<std::vector<double>> energies;
  std::vector<double> srw_weights;
  double hnr = 0;
};
ViewEnergies evaluate_view(const ModalityView& view, const SE3& T_w_bh, const SE3& T_w_bt,
                           const std::vector<double>& yaw_rad, const LandscapeOptions& options);

/// Sweeps every pair and accumulates the four curves.
Curves sweep(const std::vector<PairInput>& pairs, const LandscapeOptions& options);

/// argmin, curvature and width of one curve sampled at yaw_deg.
CurveStats analyse_curve(const std::vector<double>& yaw_deg, const std::vector<double>& values);

}  // namespace vti::landscape
