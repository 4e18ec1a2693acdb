#pragma once
// Pictures of SRW maps: the paper's Fig. 3 panel (RGB and TIR with their SRW maps and a
// difference-of-Gaussians response for comparison) and Fieldscale before/after strips.
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/srw/srw.hpp"

namespace vti::srw {

/// |G_sigma - G_(1.6 sigma)| of a [0,1] image: the blob/edge detector response SRW is compared to.
cv::Mat dog_response(const cv::Mat& unit, double sigma = 1.0);

/// A non-negative map -> BGR (inferno), scaled so its `percentile` maps to full colour.
cv::Mat colourise(const cv::Mat& map, double percentile = 99.0);

/// 8-bit grey or BGR image for display of any input (16-bit counts: min-max stretched).
cv::Mat display_image(const cv::Mat& raw);

struct Panel {
  cv::Mat image;       ///< BGR
  std::string label;
};

/// Panels on a grid (row-major, `columns` per row), each resized by `scale`, labelled.
cv::Mat compose_grid(const std::vector<Panel>& panels, int columns, double scale);

/// Fig. 3: row 1 RGB | SRW(RGB) | DoG(RGB); row 2 TIR (display image) | SRW(TIR) | DoG(TIR).
cv::Mat render_srw_figure(const cv::Mat& rgb_raw, const cv::Mat& tir_raw, const cv::Mat& tir_display8,
                          const SrwOptions& options, double scale);

}  // namespace vti::srw
