#pragma once
// `vti match-eval`: run the matcher on keyframe-rate RGB/TIR pairs of a generated sequence and
// compare each triangulated point with the ground-truth depth (mav0/depth/cam0/*.exr, Z-depth in
// metres, 0 = no surface). Writes <out>/match_eval.json, <out>/match_priors.csv
// and <out>/match_eval.png (the pair with the most priors).
#include <nlohmann/json.hpp>
#include <string>

#include "core/common/log.hpp"
#include "core/matching/matching_options.hpp"

namespace vti::matching {

struct MatchEvalOptions {
  int every = 1;         ///< every Nth pair among the frames that have ground-truth depth
  int first_pair = 0;    ///< start at this pair among them (0-based; a stretch of a long route)
  int max_pairs = 0;     ///< 0 = all
  double inlier_rel = 0.05;  ///< |rho_hat - rho_gt| / rho_gt below this is an inlier
  int spread_grid = 4;   ///< spread = the largest fraction of priors in one cell of a g x g grid
  bool quiet = false;
};

/// Returns the JSON it wrote. Errors (missing folders, sizes) name the file.
nlohmann::json run_match_eval(const std::string& sequence_dir, const std::string& out_dir,
                              const MatchingOptions& options, const MatchEvalOptions& eval, Logger& log);

}  // namespace vti::matching
