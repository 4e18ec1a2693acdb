#pragma once
// Fieldscale (Gil, Jeon, Kim, RA-L 2024): locality-aware rescaling of raw 14-bit thermal images
// to 8 bits through smooth min/max fields. This is the matching stream of the dual-stream
// thermal design; tracking keeps the raw counts. Steps (FACTS.md D):
//   1. min and max of each cell of a grid (8x8) over the raw image;
//   2. local-extremum suppression: a cell that is the extremum of its (2d+1)^2 neighbourhood
//      and lies more than T beyond the neighbours' mean is pulled to mean +- T;
//   3. message passing, N iterations: each cell takes the 3x3 mean and keeps the max of
//      (mean, itself) for the max field, the min for the min field (Jacobi updates);
//   4. bilinear upsampling of both fields to full resolution;
//   5. clip(I, min, max) -> (I - min)/(max - min) * 255;
//   6. gamma 1.5; 7. CLAHE (clip 2, 8x8 tiles).
// Video mode smooths the fields in time: field = 0.1 new + 0.9 previous.
//
// Two deliberate differences from the public python/fieldscale.py: its min-suppression pass is
// applied to the max grid (so the min grid is never suppressed); here each grid gets its own
// pass. And the temporal smoothing is applied to the 8x8 grids before upsampling, which is
// identical (bilinear resizing is linear) and 4000x cheaper.
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace vti::thermal {

struct FieldscaleOptions {
  int grid = 8;                 ///< cells per side
  double max_diff = 100.0;      ///< T for the max field (counts); paper: 100, repository: 400
  double min_diff = 100.0;      ///< T for the min field (counts)
  int suppression_distance = 2; ///< neighbourhood radius d of the suppression (5x5)
  int iterations = 7;           ///< message-passing iterations
  double gamma = 1.5;           ///< applied to the 8-bit rescaled image; 0 disables
  bool clahe = true;
  double clahe_clip = 2.0;
  int clahe_tiles = 8;
  bool video = false;           ///< temporal smoothing of the fields
  double video_new_weight = 0.1;

  template <class V>
  void visit(V& v) {
    v.field("grid", grid, "grid cells per side for the min/max fields", 1, 64);
    v.field("max_diff", max_diff, "local-extremum suppression threshold T of the max field (raw counts)", 0.0, 65535.0);
    v.field("min_diff", min_diff, "local-extremum suppression threshold T of the min field (raw counts)", 0.0, 65535.0);
    v.field("suppression_distance", suppression_distance, "neighbourhood radius of the suppression (cells)", 0, 8);
    v.field("iterations", iterations, "message-passing iterations", 0, 100);
    v.field("gamma", gamma, "gamma applied after rescaling to 8 bits (0 disables)", 0.0, 10.0);
    v.field("clahe", clahe, "apply CLAHE after the gamma");
    v.field("clahe_clip", clahe_clip, "CLAHE clip limit", 0.0, 100.0);
    v.field("clahe_tiles", clahe_tiles, "CLAHE tiles per side", 1, 64);
    v.field("video", video, "smooth the fields over time (video mode)");
    v.field("video_new_weight", video_new_weight, "weight of the new fields in video mode", 0.0, 1.0);
  }
};

/// The fields of the last processed frame (grids before upsampling, as CV_64F).
struct FieldscaleFields {
  cv::Mat min_grid, max_grid;
};

class Fieldscale {
 public:
  explicit Fieldscale(const FieldscaleOptions& options = {});

  /// Raw single-channel image (CV_16U counts, or CV_8U/CV_32F) -> CV_8U. In video mode the
  /// result depends on the frames seen before; reset() forgets them.
  cv::Mat process(const cv::Mat& raw);
  void reset();

  const FieldscaleFields& fields() const { return fields_; }
  const FieldscaleOptions& options() const { return options_; }

 private:
  FieldscaleOptions options_;
  FieldscaleFields fields_;
  bool has_previous_ = false;
  cv::Ptr<cv::CLAHE> clahe_;
  cv::Mat gamma_lut_;
};

/// The steps, exposed for tests. Grids are CV_64F, grid x grid.
void grid_min_max(const cv::Mat& raw_f64, int grid, cv::Mat* min_grid, cv::Mat* max_grid);
void suppress_local_extrema(cv::Mat& grid, int distance, double threshold, bool maxima);
void message_passing(cv::Mat& grid, int iterations, bool increase);
/// clip(I, lo, hi) -> (I - lo)/(hi - lo) * 255, with lo/hi the upsampled fields; CV_8U.
cv::Mat rescale_with_fields(const cv::Mat& raw_f64, const cv::Mat& min_grid, const cv::Mat& max_grid);

}  // namespace vti::thermal
