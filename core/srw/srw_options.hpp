#pragma once
// Options of the Spectral Reliability Weight, SRW(x) = HNR(frame) * xi(x).
//
// Intensity convention (matters because E_low uses the 4th power): every image is first mapped
// to [0,1] by dividing by the sensor's full scale 2^B - 1 (8-bit RGB: /255, 14-bit TIR: /16383),
// never by the frame's own range. Both modalities then share one scale, the gradient mask and the
// entropy quantisation mean the same physical thing, and the 2^B factor in HNR compensates for a
// 14-bit thermal scene using only a small band of its range (its [0,1] details are small).
//
// kappa calibration (`bench_srw --calibrate`): on the 50 consecutive real raw frames of
// ../shared/data/thermal_raw/fieldscale/video (outdoor, textured, B = 14) the unclipped score
// s = E_high/(E_low+eps)*2^B spans 1.6e-2..2.0e-2 (median 1.75e-2). kappa = 25 puts that scene
// at HNR 0.40-0.49, mid-range, so better and worse frames stay distinguishable instead of saturating
// at 1 (FACTS.md E expected 10-50). The same kappa gives: flat + the same sensor noise 0.02,
// pure column-stripe FPN 0.015, the low-contrast FLIR Duo frame 1.6e-4, and the four LLVIP
// visible frames (B = 8) 0.03-0.41. Numbers are printed by the bench and in the report.
//
// eps is not only a division guard: E_low ~ mean^4 collapses for dark frames, where sensor
// noise alone would then drive HNR to 1. eps = 0.4096 = (2^3 * 0.1)^4 is E_low of a uniform
// frame at 10% of full scale for L = 3, so darker frames are scored as if they were that bright.
// tau_H and the entropy quantisation (FACTS.md E). Kim et al. threshold 3x3 8-bit entropy at
// 0.01 bits, i.e. only perfectly constant windows. On raw 14-bit counts noise makes every window
// distinct, so the entropy is taken on the [0,1] image quantised to 256 levels over full scale:
// exact grey levels for 8-bit RGB, 64-count bins for 14-bit TIR, wide against the ~9-count
// sensor noise of the real frames. tau_H = 0.6 bits sits between the two lowest non-zero 3x3
// values, 0.503 (one stray value) and 0.764 (a 7/2 split): a flat window survives one noisy
// pixel, while a step edge (6/3, 0.918 bits) is never penalised. Two bin grids offset by half a
// bin (entropy_two_phase) handle flat regions that sit on a bin edge. With a 3x3 patch, at most
// 256 levels and tau_H < 0.764, the indicator needs no entropy at all (flat_mask.hpp); other
// settings are exact too but pay for the entropy.
namespace vti::srw {

struct SrwOptions {
  // Frame weight HNR.
  double kappa = 25.0;      ///< gain of the HNR score (calibrated, see above)
  double eps = 0.4096;      ///< added to E_low ([0,1] units^4): a dark-frame floor, see above
  int haar_levels = 3;      ///< L: approximation level whose 4th power is E_low
  // Point weight xi.
  double grad_mask_ratio = 0.01;  ///< keep Gamma >= ratio * E[Gamma] (Kim et al.: 1%)
  int entropy_patch = 3;          ///< odd side of the local-entropy window
  int entropy_levels = 256;       ///< quantisation of the [0,1] image for the entropy (bins over full scale)
  double tau_h = 0.6;             ///< bits; <= tau_h is "no information" (penalised)
  bool entropy_two_phase = true;  ///< min entropy over two bin grids offset by half a bin

  template <class V>
  void visit(V& v) {
    v.field("kappa", kappa, "HNR gain; unclipped score * kappa is clipped to [0,1]", 0.0, 1e9);
    v.field("eps", eps, "added to E_low (units of the [0,1] image to the 4th power)", 0.0, 1e6);
    v.field("haar_levels", haar_levels, "Haar DWT levels L (E_low uses the level-L approximation)", 1, 8);
    v.field("grad_mask_ratio", grad_mask_ratio, "gradient kept when >= ratio * mean gradient", 0.0, 1.0);
    v.field("entropy_patch", entropy_patch, "odd side length of the local entropy window (pixels)", 3, 15);
    v.field("entropy_levels", entropy_levels, "grey levels over the sensor's full scale for the entropy", 2, 65536);
    v.field("tau_h", tau_h,
            "entropy (bits) at or below which a pixel counts as flat/saturated; 0.6 also catches a "
            "3x3 window with one stray value (0.503 bits)",
            0.0, 16.0);
    v.field("entropy_two_phase", entropy_two_phase,
            "take the lower entropy of two quantisation grids offset by half a bin, so flat "
            "regions on a bin edge still count as flat");
  }
};

}  // namespace vti::srw
