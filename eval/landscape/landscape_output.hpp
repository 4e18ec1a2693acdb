#pragma once
// landscape.csv, landscape.json and the plot (OpenCV drawing, in the style of the paper's Fig. 8).
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>

#include "eval/landscape/landscape.hpp"

namespace vti::landscape {

/// Curve names in column order: rgb, tir, naive, srw.
const std::vector<std::string>& curve_names();
const std::vector<double>& curve(const Curves& c, const std::string& name);

/// Columns yaw_deg,rgb,tir,naive,srw; each curve divided by its maximum over the sweep.
void write_csv(const std::string& path, const Curves& curves);

/// {"curves": {name: {argmin_deg, curvature, half_width_deg, bounded, min, max}}, ...}
nlohmann::json stats_json(const Curves& curves);

/// 900x560 BGR plot of the max-normalised curves with axes, ticks and a legend.
cv::Mat render_plot(const Curves& curves, const std::string& title);

}  // namespace vti::landscape
