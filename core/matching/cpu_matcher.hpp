#pragma once
// The built-in CPU cross-spectral matcher. Sparse: candidates are the strongest-gradient pixel
// of each grid cell of the rectified RGB image; each is searched along its row of the rectified
// TIR image over the disparity range implied by the depth range, with a modality-robust dense
// descriptor (dense_descriptor.hpp), parabolic sub-pixel refinement, a uniqueness ratio and a
// left-right consistency check.
#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/matching/dense_descriptor.hpp"
#include "core/matching/matcher.hpp"
#include "core/matching/sgm_guide.hpp"

namespace vti::matching {

struct CpuMatcherOptions {
  std::string descriptor = "ngf2";  // chosen by measurement, see core/matching/README.md
  double ngf_eps = 4.0;             // NGF edge scale (0..255 gradient units)
  double ngf2_coarse_weight = 1.0;  // ngf2: weight of the coarse half against the fine half
  int grid_cell_px = 8;             // one candidate per cell of the rectified RGB image
  double min_gradient = 6.0;        // candidate gradient floor (0..255 scale, Sobel/8)
  double min_score = 0.55;          // cosine similarity floor of the best match
  double uniqueness_ratio = 1.8;    // second-best cost / best cost, cost = 1 - similarity
  bool uniqueness_basin = false;    // runner-up from outside the best's basin (else: >= 2 px away)
  double min_margin = 0.0;          // best minus runner-up similarity (at least 2 px away)
  double lr_tolerance_px = 0.3;     // left-right consistency on sub-pixel disparities
  double split_tolerance_px = 0.5;  // half-window disparity agreement (depth edges); 0 = off
  double split_rel = 0.0;           // ... or within this fraction of the disparity, whichever is larger
  double min_energy = 0.0;          // descriptor energy floor on both sides; 0 = off
  double coarse_tolerance_px = 1.5; // half-resolution search must agree within this [px]; 0 = off
  int coarse_levels = 1;            // pyramid levels of the coarse check (tolerance doubles per level)
  int min_support = 4;              // neighbouring matches at a compatible disparity required; 0 = off
  double support_radius_px = 40.0;  // neighbourhood of the support check (rectified RGB) [px]
  double support_slope = 0.15;      // allowed disparity change per pixel of distance (slanted surfaces)
  double min_tir_gradient = 4.0;    // TIR gradient floor at the matched centre (0..255 scale); 0 = off
  double tir_candidate_gradient = 8.0;  // TIR-side candidates: the TIR gradient a candidate needs (0..255 scale)
  double max_orientation_diff_deg = 25.0;  // RGB/TIR edge orientation agreement at the centre
  double subpixel_step = 0.125;       // fine search step on interpolated descriptors [px]; 0 = parabola only
  int guide_level = 0;              // SGM disparity guide on this pyramid level (2 = quarter size); 0 = off
  double guide_radius_px = 6.0;     // the fine search looks this far either side of the guide [px]
  double guide_edge_rel = 0.0;      // reject where the guide's 3x3 range exceeds max(1 px, this * d); 0 = off
  SgmGuideOptions guide;            // the guide's penalties and checks
  double destripe_px = 8.0;         // TIR column-pattern removal: high-pass scale [px]; 0 = off
  // Sensor-aware checks (README "Noise, clipping and cost curvature"). Each image's pixel noise
  // sigma is estimated from the image itself (estimate_noise_sigma).
  double noise_snr_rgb = 10.0;      // candidate RGB gradient >= this * the RGB noise sigma; 0 = off
  double noise_snr_tir = 0.0;       // TIR gradient at the match >= this * the TIR noise sigma; 0 = off
  double max_clipped_fraction = 0.05;  // clipped (>= clip_level) share of either descriptor window; 1 = off
  double clip_level = 250.0;        // grey level counted as clipped (saturated) in both 8-bit images
  double min_curvature = 0.02;      // fine cost's second derivative at its minimum [1/px^2]; 0 = off
  double min_depth_m = 1.0;         // nearest searched depth; 0 = from PairGeometry (README: gross errors at d > 200 px)
  double max_depth_m = 0.0;         // 0 = from PairGeometry
  bool tir_candidates = true;       // also pick candidates in the TIR image and search the RGB row for them
  int tir_grid_cell_px = 0;         // the TIR-side candidates' grid cell [px]; 0 = grid_cell_px
  // A second view (README "A second TIR view"), for the RGB-side candidates when the request
  // carries the second camera's image (cam2, the other TIR camera; or cam1, the other RGB one) and
  // the geometry its rectification: "average" their cost against cam3 with their cost against the
  // second camera over one depth before the search picks its best (multi-baseline stereo), or
  // require the two pairs' own bests to "agree" within second_view_tolerance_px.
  std::string second_view = "off";
  double second_view_tolerance_px = 1.0;  // "agree": the two bests' difference, in cam3's disparity [px]
  bool uses_second_view() const { return second_view != "off"; }
  // Growing from the accepted matches (README "Growing from the accepted matches"): candidates
  // the full-range search left ambiguous are searched again, only near the disparity their
  // accepted neighbours agree on.
  int grow_rounds = 1;              // rounds of growing (each from the matches of the round before); 0 = off
  double grow_radius_px = 24.0;     // accepted matches within this distance predict a candidate's disparity [px]
  int grow_min_neighbours = 3;      // ... at least this many, all within grow_window_px of their median
  double grow_window_px = 2.0;      // the search window around the prediction: +- this [px]
  double grow_uniqueness = 3.0;     // uniqueness ratio inside the window (runner-up >= 2 px from the best)
  int grow_grid_cell_px = 4;        // the growing pass's candidate grid, both sides [px]; 0 = the first pass's
  int grow_max_searches = 300;      // windowed searches per side and round at most (spread sample); 0 = no bound

  template <class V>
  void visit(V& v) {
    v.choice("descriptor", descriptor, "modality-robust descriptor", descriptor_kind_names());
    v.field("ngf_eps", ngf_eps,
            "NGF edge scale: gradients well above it count fully, weaker ones (texture, noise) less (0..255 scale)", 0.1, 255.0);
    v.field("ngf2_coarse_weight", ngf2_coarse_weight, "ngf2: weight of the coarse (twice-smoothed, 9-px cell) half", 0.0, 10.0);
    v.field("grid_cell_px", grid_cell_px, "candidate grid cell size in the rectified RGB image [px]", 4, 128);
    v.field("min_gradient", min_gradient, "minimum RGB gradient of a candidate (0..255 scale)", 0.0, 255.0);
    v.field("min_score", min_score, "minimum descriptor similarity of an accepted match", -1.0, 1.0);
    v.field("uniqueness_ratio", uniqueness_ratio, "second-best cost over best cost must reach this", 1.0, 10.0);
    v.field("uniqueness_basin", uniqueness_basin,
            "take the second-best from outside the best's basin (costs rising monotonically from it) instead of >= 2 px away");
    v.field("min_margin", min_margin, "the runner-up (at least 2 px away) must be this much less similar than the best", 0.0, 1.0);
    v.field("lr_tolerance_px", lr_tolerance_px, "left-right consistency tolerance on sub-pixel disparities [px]", 0.0, 10.0);
    v.field("split_tolerance_px", split_tolerance_px,
            "each half of the descriptor window (left/right/top/bottom) must find the disparity within this [px]; 0 = off",
            0.0, 10.0);
    v.field("split_rel", split_rel,
            "half-window agreement relative to the disparity: the tolerance is max(split_tolerance_px, split_rel * d)", 0.0, 1.0);
    v.field("subpixel_step", subpixel_step,
            "sub-pixel refinement: search step on interpolated descriptors over +-1 px; 0 = parabola on the integer costs",
            0.0, 0.5);
    v.field("min_tir_gradient", min_tir_gradient,
            "the TIR gradient at the matched pixel must reach this (0..255 scale, like min_gradient); 0 = off", 0.0, 255.0);
    v.field("tir_candidate_gradient", tir_candidate_gradient,
            "TIR-side candidates (tir_candidates): the TIR gradient floor of a candidate (0..255 scale, like min_gradient)",
            0.0, 255.0);
    v.field("max_orientation_diff_deg", max_orientation_diff_deg,
            "RGB and TIR edge orientations (mod 180) at the match must agree within this [deg] (with min_tir_gradient)",
            0.0, 90.0);
    v.field("coarse_tolerance_px", coarse_tolerance_px,
            "multi-scale check: the best disparity at half resolution (x2) must agree within this [px]; 0 = off", 0.0, 50.0);
    v.field("coarse_levels", coarse_levels,
            "pyramid levels the coarse check runs on (level l: tolerance coarse_tolerance_px * 2^(l-1))", 1, 5);
    v.field("min_support", min_support, "other matches within support_radius_px at a compatible disparity a match needs; 0 = off", 0, 100);
    v.field("support_radius_px", support_radius_px, "radius of the neighbour-support check [px]", 1.0, 1000.0);
    v.field("support_slope", support_slope, "compatible: |d_i - d_j| <= 1 px + slope * distance [px/px]", 0.0, 10.0);
    v.field("min_energy", min_energy, "descriptor energy floor (before normalisation) in both images; 0 = off", 0.0, 1e6);
    v.field("guide_level", guide_level,
            "semi-global disparity guide on this pyramid level (1 = half, 2 = quarter size); candidates search only near it; "
            "0 = off (search the whole range)",
            0, 4);
    v.field("guide_radius_px", guide_radius_px, "half-width of the search window around the guide's disparity [px]", 1.0, 100.0);
    v.field("guide_edge_rel", guide_edge_rel,
            "depth-edge check on the guide: its disparity range over the 3x3 guide pixels around a candidate must stay "
            "within max(1 px, this * d); 0 = off",
            0.0, 10.0);
    v.field("guide_p1", guide.p1, "SGM penalty for a +-1 disparity step (cost = 1 - cosine)", 0.0, 2.0);
    v.field("guide_p2", guide.p2, "SGM penalty for a larger disparity jump", 0.0, 10.0);
    v.field("guide_uniqueness", guide.uniqueness, "aggregated second-best / best cost the guide needs at a pixel", 1.0, 10.0);
    v.field("guide_lr_px", guide.lr_tolerance, "left-right check of the guide on its level [px]; 0 = off", 0.0, 10.0);
    v.field("destripe_px", destripe_px,
            "remove the TIR column pattern (per-column median of a horizontal high-pass of this sigma) before matching; 0 = off",
            0.0, 1000.0);
    v.field("noise_snr_rgb", noise_snr_rgb,
            "candidate floor relative to the RGB image's own noise: its ranked gradient must reach this times the "
            "estimated pixel noise sigma (grey levels); 0 = off",
            0.0, 1000.0);
    v.field("noise_snr_tir", noise_snr_tir,
            "the TIR gradient at the match must reach this times the TIR image's estimated pixel noise sigma (part of the "
            "TIR centre check, so only with min_tir_gradient > 0); 0 = off",
            0.0, 1000.0);
    v.field("max_clipped_fraction", max_clipped_fraction,
            "largest share of clipped pixels (>= clip_level) in the descriptor window of either image; 1 = off", 0.0, 1.0);
    v.field("clip_level", clip_level, "grey level (8-bit) at or above which a pixel counts as clipped", 1.0, 255.0);
    v.field("min_curvature", min_curvature,
            "sharpness of the cost minimum: second derivative of the fine (sub-pixel) cost at its minimum must reach this "
            "[1/px^2]; 0 = off",
            0.0, 100.0);
    v.field("min_depth_m", min_depth_m, "nearest searched depth [m]; 0 = the pipeline's depth range", 0.0, 1000.0);
    v.field("max_depth_m", max_depth_m, "farthest searched depth [m]; 0 = the pipeline's depth range", 0.0, 10000.0);
    v.choice("second_view", second_view,
             "the RGB-side candidates' second view (MatchingOptions::second_view_camera): off, "
             "average (its cost averaged in over one depth), agree (its own best must agree with the cam3 search's)",
             {"off", "average", "agree"});
    v.field("second_view_tolerance_px", second_view_tolerance_px,
            "second_view agree: largest difference of the two bests, in the cam0/cam3 pair's disparity [px]", 0.0, 100.0);
    v.field("tir_candidates", tir_candidates,
            "also pick candidates in the rectified TIR image (same grid and checks, roles swapped) and search the RGB row; "
            "matches within 2 px of an RGB-side one are dropped");
    v.field("tir_grid_cell_px", tir_grid_cell_px, "grid cell of the TIR-side candidates [px]; 0 = grid_cell_px", 0, 128);
    v.field("grow_rounds", grow_rounds,
            "rounds of growing from the accepted matches: unmatched candidates searched only near the disparity of their "
            "accepted neighbours; 0 = off",
            0, 20);
    v.field("grow_radius_px", grow_radius_px, "growing: accepted matches within this distance predict a candidate's disparity [px]",
            1.0, 1000.0);
    v.field("grow_min_neighbours", grow_min_neighbours,
            "growing: accepted neighbours a candidate needs, all within grow_window_px of their median disparity", 1, 100);
    v.field("grow_window_px", grow_window_px, "growing: search +- this around the predicted disparity [px]", 1.0, 50.0);
    v.field("grow_uniqueness", grow_uniqueness, "growing: uniqueness ratio inside the window (runner-up >= 2 px away)", 1.0, 10.0);
    v.field("grow_grid_cell_px", grow_grid_cell_px,
            "growing: candidate grid cell of both sides [px] (denser than the first pass's: the window makes them affordable); "
            "0 = grid_cell_px / tir_grid_cell_px",
            0, 128);
    v.field("grow_max_searches", grow_max_searches,
            "growing: at most this many windowed searches per side and round, the candidates with a prediction evenly "
            "thinned (bounds the cost on dense texture); 0 = no bound",
            0, 1000000);
  }
};

/// A match in the rectified pair: right.x = left.x - disparity, right.y = left.y.
struct RectifiedMatch {
  Vec2 left = Vec2::Zero();
  Vec2 right = Vec2::Zero();
  double disparity = 0;
  double score = 0;
  double uniqueness = 0;
  bool tir_side = false;  // found by the TIR-side search (candidate picked in the TIR image)
  bool grown = false;     // found by growing from the accepted matches (grow_rounds)
};

/// Why a candidate did not become a match (or that it did), in the order the checks run.
enum class CandidateFate {
  kAccepted = 0, kNoDescriptor, kNoGuide, kGuideEdge, kRangeEdge, kScore, kUniqueness, kMargin, kSecondView, kClipped, kCurvature, kEnergy,
  kTirCentre, kSplit, kLeftRight, kCoarse, kSupport, kCount
};
const char* candidate_fate_name(CandidateFate f);

/// One candidate's path through match_rectified (diagnostics: which check rejects what).
struct CandidateTrace {
  Vec2 left = Vec2::Zero();
  double disparity = NAN;  // the best (sub-pixel once refined) disparity when one was found
  CandidateFate fate = CandidateFate::kNoDescriptor;
  // The check values computed before the candidate's fate was decided (NaN = not reached).
  double score = NAN, uniqueness = NAN, split_dev = NAN, lr_diff = NAN, coarse_diff = NAN, gradient = NAN;
  double guide = NAN;  // the guide's disparity at the candidate (guide_level > 0)
  double tir_gradient = NAN;  // |grad| of the TIR at the match (0..255 scale)
  double rgb_gradient = NAN;  // |grad| of the RGB at the candidate
  double curvature = NAN;     // second derivative of the fine cost at its minimum [1/px^2]
  double fine_cost = NAN;     // the fine cost at its minimum
  double noise_left = NAN, noise_right = NAN;  // each image's noise sigma (estimate_noise_sigma)
  double rgb_sat = NAN, tir_sat = NAN;    // fraction of the descriptor window at >= 250 (clipped)
  double rgb_dark = NAN, tir_dark = NAN;  // ... at <= 5
  int support = -1;
  /// The search's strongest local minima (integer disparity, similarity), best first, up to
  /// kTraceMinima of them, for candidates past the similarity check: what a joint
  /// (neighbour-consistent) choice could pick from.
  static constexpr int kTraceMinima = 4;
  double minima_d[kTraceMinima] = {NAN, NAN, NAN, NAN}, minima_score[kTraceMinima] = {NAN, NAN, NAN, NAN};
};

/// How much a trace records: the fates alone (and the check values that decide them), what the
/// matcher's own rejection histogram needs, or also the diagnostics beside them (window
/// saturation and darkness, the TIR gradient at the match, the cost minima) that cost time.
enum class TraceDetail { kFates, kFull };

/// Robust pixel-noise standard deviation of an 8-bit image (grey levels), from the image itself:
/// Immerkaer's Laplacian-difference mask (blind to linear intensity ramps) with a median of its
/// absolute response instead of the mean, so edges do not count as noise. `valid` (optional,
/// CV_8U) restricts it to image content.
double estimate_noise_sigma(const cv::Mat& img, const cv::Mat& valid = cv::Mat());

/// One rectified 8-bit image prepared for matching: what match_rectified needs of it that does not
/// depend on the other image. The TIR-side search (tir_candidates) runs on the mirrored pair and
/// takes mirrored() views of the two prepared images instead of preparing mirrored images anew.
struct PreparedImage {
  cv::Mat image;                 ///< CV_8UC1
  cv::Mat valid;                 ///< CV_8U where the image has content (empty: everywhere)
  cv::Mat inner;                 ///< CV_8U: the whole descriptor window (and gradient support) lies on content
  cv::Mat gx, gy;                ///< CV_32F Sobel/8 of the sigma-1 image (candidate ranking, centre check)
  double noise_sigma = NAN;      ///< estimate_noise_sigma over the content
  std::shared_ptr<const DenseDescriptor> descriptor;
  /// The coarse check's descriptors of the image's pyramid levels 1..coarse_levels (pyrDown of
  /// the level above; empty when the check is off).
  std::vector<std::shared_ptr<const DenseDescriptor>> coarse;
  /// Integral image (CV_32S) of the pixels at or above clipped_level (the clipped-window
  /// check; empty when it is off).
  cv::Mat clipped_integral;
  double clipped_level = NAN;
  std::string descriptor_kind;   ///< what it was built with: match_rectified checks them against its options
  double ngf_eps = 0, ngf2_coarse_weight = 0;

  /// The same image mirrored (x -> cols - 1 - x): every field flipped, g_x negated.
  PreparedImage mirrored() const;
  /// A descriptor at the sub-pixel column x of row y (interpolated between floor(x) and the next
  /// column) has both columns' full windows on image content.
  bool subpixel_window_on_content(double x, int y) const {
    const int x0 = static_cast<int>(std::floor(x));
    return descriptor->valid(x0, y) && descriptor->valid(x0 + 1, y) && inner.at<uint8_t>(y, x0) && inner.at<uint8_t>(y, x0 + 1);
  }
};
/// `valid` (CV_8U, optional): where the image has content.
PreparedImage prepare_image(const cv::Mat& image, const cv::Mat& valid, const CpuMatcherOptions& options);

/// A per-candidate search window: the candidate at (x, y) of the left image searches only
/// centre(x, y) +- radius_px (its left-right and coarse checks too); NaN skips it (fate kNoGuide).
/// Without `centre` only the candidate list is given, and every candidate searches the range.
struct CandidateWindow {
  std::function<double(int x, int y)> centre;
  double radius_px = 2.0;
  const std::vector<cv::Point>* candidates = nullptr;  ///< select_candidates' list, when known (else selected anew)
};

/// The candidates of the left image: in each grid cell the pixel with the strongest gradient
/// across the row (above the floors of `options`), in row order.
std::vector<cv::Point> select_candidates(const PreparedImage& left, const CpuMatcherOptions& options);

/// A second camera seeing the left image's candidates (multi-baseline stereo, Okutomi and
/// Kanade): cam0 against cam2 (or cam1), rectified in a frame of its own. Over one depth the two
/// pairs share the truth's minimum, while the rival minima of repeated structure, whose
/// disparity period follows each baseline's length and direction, fall apart: the costs are
/// averaged or the two bests must agree (CpuMatcherOptions::second_view).
struct SecondView {
  std::shared_ptr<const PreparedImage> left;   ///< cam0 in the second pair's rectified frame
  std::shared_ptr<const PreparedImage> right;  ///< the second camera (cam2 or cam1) in it
  Mat3 R_b_a = Mat3::Identity();         ///< first pair's rectified cam0 frame -> the second's
  CameraModel rect_a, rect_b;            ///< the two rectified pinholes
  double fb_a = 0, fb_b = 0;             ///< f * B of each pair [px m]
  /// The first pair's rectified pixel (x, y) in the second pair's frame, and the ratio of the
  /// two disparities of one depth there (d_b = scale * d_a); false when it does not map.
  bool map(double x, double y, Vec2* xy_b, double* scale) const;
  /// The geometry of two pairs sharing their left camera (the images are left unset).
  static SecondView between(const StereoRectifier& first, const StereoRectifier& second);
};

/// match_rectified on prepared images (their descriptors built with `options`' descriptor settings).
/// `second` (optional): a second view of the left image's candidates (SecondView).
std::vector<RectifiedMatch> match_prepared(const PreparedImage& left, const PreparedImage& right, double d_min, double d_max,
                                           const CpuMatcherOptions& options, int* candidates = nullptr,
                                           std::vector<CandidateTrace>* trace = nullptr,
                                           TraceDetail detail = TraceDetail::kFull, const CandidateWindow* window = nullptr,
                                           const SecondView* second = nullptr);

/// The matching core on an already rectified 8-bit pair, disparities in [d_min, d_max] (may be
/// negative: used on the registered LLVIP pairs, where the truth is 0). `valid_left` /
/// `valid_right` (CV_8U, optional): where each image has content; a descriptor window must lie
/// wholly inside it.
std::vector<RectifiedMatch> match_rectified(const cv::Mat& left, const cv::Mat& right, double d_min, double d_max,
                                            const CpuMatcherOptions& options, int* candidates = nullptr,
                                            const cv::Mat& valid_left = cv::Mat(),
                                            const cv::Mat& valid_right = cv::Mat(),
                                            std::vector<CandidateTrace>* trace = nullptr);

/// match_rectified, then (options.tir_candidates) the TIR-side matches not within 2 px of an
/// RGB-side one appended: candidates picked in the rectified TIR image (`right`) and searched
/// along the RGB row, with the sensor checks following the modality. `candidates` counts both
/// sides; `tir_trace` gets the TIR side's fates (a trace entry's `left` is the TIR candidate
/// pixel).
std::vector<RectifiedMatch> match_rectified_both_sides(const cv::Mat& left, const cv::Mat& right, double d_min, double d_max,
                                                       const CpuMatcherOptions& options, int* candidates = nullptr,
                                                       const cv::Mat& valid_left = cv::Mat(),
                                                       const cv::Mat& valid_right = cv::Mat(),
                                                       std::vector<CandidateTrace>* trace = nullptr,
                                                       std::vector<CandidateTrace>* tir_trace = nullptr,
                                                       TraceDetail detail = TraceDetail::kFull);

/// match_rectified_both_sides on images prepared with `options` (prepare_image); the TIR side
/// takes their mirrored() views.
std::vector<RectifiedMatch> match_prepared_both_sides(const PreparedImage& left, const PreparedImage& right, double d_min,
                                                      double d_max, const CpuMatcherOptions& options, int* candidates = nullptr,
                                                      std::vector<CandidateTrace>* trace = nullptr,
                                                      std::vector<CandidateTrace>* tir_trace = nullptr,
                                                      TraceDetail detail = TraceDetail::kFull,
                                                      const SecondView* second = nullptr);

/// What the CPU matcher searches: the rectified RGB (left) and TIR (right, destriped first when
/// configured) images and the disparity range of the configured depths.
struct RectifiedPair {
  cv::Mat left, right;
  double d_min = 0, d_max = 0;
};

/// A request as the CPU matcher searches it: the rectified pair, both images prepared, and the
/// second view when one is configured and given.
struct PreparedPair {
  RectifiedPair rectified;
  PreparedImage left, right;
  std::optional<SecondView> second;
};

class CpuMatcher : public Matcher {
 public:
  explicit CpuMatcher(CpuMatcherOptions options = {}) : options_(std::move(options)) {}
  std::string name() const override { return "cpu-" + options_.descriptor; }
  MatchSet match(const MatchRequest& request, const PairGeometry& geometry) override {
    return match_traced(request, geometry, nullptr);
  }
  /// match() with every candidate's fate in rectified coordinates (diagnostics, bench_matcher
  /// gates); `tir_trace` (optional) gets the TIR-side candidates' (`left` = the TIR pixel). The
  /// traces are TraceDetail::kFull when the caller asks for either, else fates only.
  MatchSet match_traced(const MatchRequest& request, const PairGeometry& geometry, std::vector<CandidateTrace>* trace,
                        std::vector<CandidateTrace>* tir_trace = nullptr) const;
  /// match_traced on a request already prepared (keyframe id and time left unset).
  MatchSet match_traced(const PreparedPair& pair, const PairGeometry& geometry, std::vector<CandidateTrace>* trace,
                        std::vector<CandidateTrace>* tir_trace = nullptr) const;
  /// The request as match() searches it (bench_matcher gates scores the GT on these images). Its
  /// second view: prepared cam0 / second camera images of the geometry's second pair (a thermal
  /// one destriped as cam3 is); none when second_view is off, the geometry has no second pair or
  /// the request no second image.
  PreparedPair prepare(const MatchRequest& request, const PairGeometry& geometry) const;

  const CpuMatcherOptions& options() const { return options_; }

 private:
  RectifiedPair rectify(const MatchRequest& request, const PairGeometry& geometry) const;
  std::optional<SecondView> second_view(const MatchRequest& request, const PairGeometry& geometry) const;
  /// The 8-bit TIR image with its column pattern removed (destripe_px; else `tir` itself).
  cv::Mat destriped(const cv::Mat& tir) const;

  CpuMatcherOptions options_;
};

}  // namespace vti::matching
