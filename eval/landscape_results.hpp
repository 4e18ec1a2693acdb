#pragma once
// The batch run's residual landscapes, results/<profile>/landscapes/<SEQ>[.seed<N>]/landscape.json
// (written by `vti landscape`), gathered for the tables and the claims: per sequence and curve
// the basin width, curvature and argmin, and one figure with a panel per sequence.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "eval/cells.hpp"

namespace vti::eval {

/// File that marks results/<profile>/landscapes, so gather_results never takes it for a config.
constexpr const char* kLandscapesMarker = ".vti-landscapes";

struct CurveSummary {
  std::optional<double> argmin_deg, curvature, half_width_deg, depth;
  bool bounded = false;  ///< the half height is crossed on both sides of the minimum
};

/// A basin at the truth: bounded, and the minimum within half the basin's width of zero yaw.
bool has_basin(const CurveSummary& curve);

struct LandscapeRecord {
  std::string sequence, dir;
  uint64_t seed = 1;
  std::map<std::string, CurveSummary> curves;  ///< rgb, tir, naive, srw
};

struct LandscapeSet {
  std::vector<LandscapeRecord> records;
  std::vector<std::string> warnings;
  std::vector<const LandscapeRecord*> find_all(const std::string& sequence) const;
  std::vector<std::string> sequences() const;  ///< paper order
};

/// Reads every <dir>/<SEQ>/landscape.json; a missing `dir` gives an empty set, a malformed file
/// a warning.
LandscapeSet gather_landscapes(const std::string& dir);

/// Quantity "half_width_deg", "curvature", "argmin_deg" or "depth" of one curve, over seeds.
CellStats landscape_cell(const LandscapeSet& set, const std::string& sequence, const std::string& curve,
                         const std::string& quantity);

/// Markdown table: per sequence and curve, basin width, curvature, argmin, depth, bounded.
std::string render_landscape_markdown(const LandscapeSet& set, int precision = 3);

/// Tiles the default seed's landscape.png of each sequence into one image (two columns);
/// returns false when there is none.
bool write_landscape_figure(const LandscapeSet& set, const std::string& path);

}  // namespace vti::eval
