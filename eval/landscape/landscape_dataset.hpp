#pragma once
// Frame pairs from a sequence on disk (ARCHITECTURE.md format): cam0 (RGB) and cam2 (TIR)
// images, their ground-truth Z-depth (mav0/depth/cam0, cam2; written every few frames) and the
// exact ground-truth body poses (state_groundtruth_estimate0), interpolated at the stamps.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/common/log.hpp"
#include "core/io/dataset.hpp"
#include "eval/landscape/landscape.hpp"

namespace vti::landscape {

/// Body pose at t_ns by linear/slerp interpolation of the ground truth; throws outside it.
SE3 interpolate_groundtruth(const std::vector<GroundTruthState>& gt, int64_t t_ns);

/// Up to options.pairs pairs spread evenly over the usable hosts: a host is a cam0 frame with
/// depth for cam0 and cam2 and a cam2 frame at its stamp; its target is the cam0 frame
/// frame_gap later, which needs a live (not NUC-lost, not frozen per frozen.csv) cam2 frame too.
std::vector<PairInput> load_pairs(const io::Dataset& dataset, const LandscapeOptions& options, Logger& log);

/// The whole command: loads pairs, sweeps, writes landscape.csv/json/png under out_dir.
/// Returns the JSON written.
nlohmann::json run_landscape(const std::string& sequence_dir, const std::string& out_dir,
                             const LandscapeOptions& options, Logger& log);

/// Writes csv/json/png of already swept curves (also used for the synthetic demo).
nlohmann::json write_landscape(const Curves& curves, const std::string& out_dir, const std::string& title,
                               nlohmann::json meta);

}  // namespace vti::landscape
